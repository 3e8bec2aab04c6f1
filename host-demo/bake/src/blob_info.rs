//! Reading a blob on the host: its header as words, its memory budget, and the float64 view
//! of its settings that the reference needs.

use std::fmt::Write as _;

use waveslice_core::Blob;
use waveslice_core::blob::{HeaderFields, Scene, ripple_scale};
use waveslice_core::fixed_point::{from_q14, from_q15, from_q16};
use waveslice_core::limits::CLOCK_AND_SPEED_LIMIT;
use waveslice_core::noise::NoiseLookup;

use waveslice_frames::SurfaceFrame;

use crate::fbm::NoiseTable;
use crate::reference::{self, ReferenceField, ReferenceParams};

/// The end of the clock range that shows new simulation frames: the clock, in noise rows, at
/// which slice 0's centre frame reaches the last stored frame `S − 1` at the blob's speed `A`
/// (frames per noise row), `(S − 1) / A`, within the clock's range. Later clocks only show
/// what the frame policy does past the end of the sequence.
#[must_use]
pub fn last_frame_clock<T: AsRef<[u8]>>(blob: &Blob<T>) -> f64 {
    let f = blob.fields();
    let clock_max = f64::from(CLOCK_AND_SPEED_LIMIT - 1);
    ((f64::from(f.frames) - 1.0) / from_q16(f.speed_q16)).clamp(0.0, clock_max)
}

/// The float64 reference's parameters for a blob's settings (the dyadic fixed-point values
/// are exact in f64, so both paths see the same F, A, σ and windows).
pub fn reference_params(fields: &HeaderFields) -> ReferenceParams {
    ReferenceParams {
        columns: fields.columns as usize,
        rows: fields.rows as usize,
        slices: fields.slices as usize,
        inserted: fields.inserted,
        length_x: fields.length_x,
        length_z: fields.length_z,
        sigma: from_q16(fields.sigma_q16),
        window_x: from_q16(fields.window_x_q16),
        window_z: from_q16(fields.window_z_q16),
        fluctuation: from_q14(fields.fluctuation_q14.into()),
        speed: from_q16(fields.speed_q16),
        policy: fields.policy,
        rest_level: fields.rest_level,
    }
}

/// The blob's stored (Q1.14) noise table as float64.
pub fn noise_table<T: AsRef<[u8]>>(blob: &Blob<T>) -> NoiseTable {
    let f = blob.fields();
    NoiseTable {
        rows: f.noise_rows as usize,
        slices: f.slices as usize,
        values: blob.noise_values().iter().map(|v| from_q14(v.get().into())).collect(),
    }
}

/// Every noise table of the blob (one per ripple direction, otherwise one) as float64.
pub fn noise_tables<T: AsRef<[u8]>>(blob: &Blob<T>) -> Vec<NoiseTable> {
    let f = blob.fields();
    (0..f.scene.noise_tables())
        .filter_map(|d| blob.noise_table(d))
        .map(|values| NoiseTable {
            rows: f.noise_rows as usize,
            slices: f.slices as usize,
            values: values.iter().map(|v| from_q14(v.get().into())).collect(),
        })
        .collect()
}

/// The float64 reference of `blob`'s scene over the particles of `frames` at clock `tau`
/// (noise rows): the literal eq. (7) for a surge, [`reference::ripple_heights`] or
/// [`reference::whirlpool_heights`] for the other scenes, with the blob's settings and noise
/// tables (not its whirlpool map: the reference computes its own).
pub fn reference_heights<T: AsRef<[u8]>>(
    blob: &Blob<T>,
    frames: &[SurfaceFrame],
    tau: f64,
) -> ReferenceField {
    let fields = blob.fields();
    let params = reference_params(fields);
    let tables = noise_tables(blob);
    match fields.scene {
        Scene::Surge => reference::heights(frames, &noise_table(blob), tau, &params),
        Scene::Ripple { .. } => {
            reference::ripple_heights(frames, &tables, fields.scene.angles_deg(), tau, &params)
        }
        Scene::Whirlpool { spiral_a, spiral_b } => {
            let plane = ReferenceParams { rows: params.slices, ..params };
            reference::whirlpool_heights(
                frames,
                &noise_table(blob),
                tau,
                &plane,
                spiral_a,
                spiral_b,
                params.columns,
                params.rows,
            )
        }
    }
}

/// Bytes of RAM the host's player for `blob` takes (`size_of` the core animator it plays the
/// blob with), or for a size the host does not play, the surging animator's
/// [`animator_ram_bytes`].
pub fn player_ram_bytes<T: AsRef<[u8]>>(blob: &Blob<T>) -> usize {
    let f = blob.fields();
    Blob::new_checked(blob.as_bytes())
        .ok()
        .and_then(|view| waveslice_player::player(view, waveslice_core::Settings::from_blob(&view)).ok())
        .map_or_else(|| animator_ram_bytes(f.columns as usize, f.slices as usize), |p| p.ram_bytes())
}

/// Bytes of RAM the core's animator takes for `(N, K)`: its line frames (`4 K`), z kernel and
/// bookkeeping (N does not enter). Matches `size_of::<Surge<N, M, K>>()` for the sizes
/// the host instantiates (checked by a test).
pub fn animator_ram_bytes(_columns: usize, slices: usize) -> usize {
    // Two slices: whole 8-byte units, so no padding hides in the difference. The surge keeps
    // no per-column state (its row sums stay in registers), only its line frames.
    let fixed = std::mem::size_of::<waveslice_core::Surge<'static, 2, 1, 2>>() - 4 * 2;
    fixed + 4 * slices
}

/// The whirlpool's annulus in output cells from the domain centre, `(a · N, a e^{2πb} · N)`
/// (the unit domain spans N cells along x), or `None` for other scenes.
pub fn annulus_cells(scene: &Scene, columns: u16) -> Option<(f64, f64)> {
    match *scene {
        Scene::Whirlpool { spiral_a, .. } => {
            let outer = scene.outer_radius()?;
            Some((spiral_a * f64::from(columns), outer * f64::from(columns)))
        }
        _ => None,
    }
}

/// The scene and its parameters, in words (one line, no newline).
pub fn describe_scene(fields: &HeaderFields) -> String {
    let scene = &fields.scene;
    match *scene {
        Scene::Surge => "surge (straight slices along x)".to_string(),
        Scene::Ripple { directions, .. } => {
            let angles: Vec<String> = scene.angles_deg().iter().map(|a| format!("{a} deg")).collect();
            // The blob's lengths are the output domain, s times each local grid's (the ratio
            // Lz / Lx, and so s, is the same for both).
            let s = ripple_scale(scene.angles_deg(), fields.length_x, fields.length_z);
            format!(
                "ripple, D = {directions} directions at {}; output domain s = {s:.4} of each local grid ({} m x {} m)",
                angles.join(", "),
                fields.length_x / s,
                fields.length_z / s
            )
        }
        Scene::Whirlpool { spiral_a, spiral_b } => {
            let (inner, outer) = annulus_cells(scene, fields.columns).unwrap_or((0.0, 0.0));
            let mut line = format!(
                "whirlpool, r = a e^(bt) with a = {spiral_a}, b = {spiral_b} (unit domain): annulus {inner:.2} to {outer:.2} cells from the centre"
            );
            if fields.rows != fields.columns {
                let rows = f64::from(fields.rows) / f64::from(fields.columns);
                let _ = write!(line, " along x, {:.2} to {:.2} along z", inner * rows, outer * rows);
            }
            line
        }
    }
}

/// Instructions per frame (`set_clock` and every row) measured on the QEMU Cortex-M4 model by
/// `tests/firmware/run.sh`, which prints each under the name in the first column and writes
/// it to `tests/firmware/m4_counts.csv`; the test `m4_counts` (tests/tests/it) fails when this
/// table no longer quotes that file: (name, scene, N, M, K, instructions).
///
/// Measured on the firmware's fixtures (the tiny fixtures; the synthetic scene's 256 frames
/// baked at the paper's sizes), at their own F and A: lines that show the same frame are
/// cheaper, so another blob of the same size costs about as much, not exactly as much (the
/// paper-sized surge with no shared frames is `paper_surge_fast`).
pub const CORTEX_M4_INSTRUCTIONS: [(&str, &str, u16, u16, u16, u64); 7] = [
    ("instructions_per_frame", "surge", 16, 16, 32, 17_440),
    ("ripple_instructions_per_frame", "ripple", 16, 16, 32, 78_200),
    ("whirlpool_instructions_per_frame", "whirlpool", 16, 16, 32, 33_800),
    ("paper_surge_instructions_per_frame", "surge", 128, 128, 256, 901_280),
    ("paper_ripple_instructions_per_frame", "ripple", 128, 128, 256, 3_285_280),
    ("paper_whirlpool_instructions_per_frame", "whirlpool", 128, 128, 128, 1_173_720),
    ("paper_surge_fast_instructions_per_frame", "surge, no shared frames", 128, 128, 256, 1_709_480),
];

/// The Cortex-M4 figure of [`CORTEX_M4_INSTRUCTIONS`] for a blob's scene and sizes, if the
/// firmware measures that size: `(instructions, no-shared-frames worst case if measured)`.
pub fn cortex_m4_instructions(fields: &HeaderFields) -> Option<(u64, Option<u64>)> {
    let sizes = (fields.columns, fields.rows, fields.slices);
    let find = |scene: &str| {
        CORTEX_M4_INSTRUCTIONS
            .iter()
            .find(|&&(_, s, n, m, k, _)| s == scene && (n, m, k) == sizes)
            .map(|&(.., instructions)| instructions)
    };
    let scene = fields.scene.name();
    let worst = if scene == "surge" { find("surge, no shared frames") } else { None };
    find(scene).map(|typical| (typical, worst))
}

/// A human-readable description of a blob's header and memory budget.
pub fn describe<T: AsRef<[u8]>>(blob: &Blob<T>) -> String {
    let f = blob.fields();
    let mut s = String::new();
    let _ = writeln!(s, "waveslice blob, format version {}", f.version());
    let _ = writeln!(s, "  scene           {}", describe_scene(f));
    let _ = writeln!(
        s,
        "  mesh            N x M = {} x {} over {} m x {} m",
        f.columns, f.rows, f.length_x, f.length_z
    );
    let _ = writeln!(
        s,
        "  slices          K = {} ({} inserted slices)",
        f.slices,
        if f.inserted { f.slices - 1 } else { 0 }
    );
    let _ = writeln!(
        s,
        "  frames          S = {} every {} s ({:.3} s of simulation)",
        f.frames,
        f.frame_dt,
        f.frames as f64 * f.frame_dt
    );
    let _ = writeln!(s, "  splashes        {} particles", f.splash_total);
    let _ = writeln!(
        s,
        "  rest level      {} m, height quantum {:.3e} m, x-weight bits {}",
        f.rest_level, f.height_quantum, f.weight_bits_x
    );
    let filter = f.noise_filter.name();
    let tables = f.scene.noise_tables();
    let seeds = if tables > 1 {
        format!(
            "seeds {} to {} (one table per direction)",
            f.noise_seed,
            f.noise_seed.wrapping_add(u64::from(tables) - 1)
        )
    } else {
        format!("seed {}", f.noise_seed)
    };
    let _ = writeln!(
        s,
        "  noise           T x K = {} x {}, beta {}, gamma {}, cutoff {} ({filter}), {seeds}",
        f.noise_rows, f.slices, f.noise_beta, f.noise_gamma, f.noise_cutoff
    );
    let _ = writeln!(
        s,
        "  filter          sigma {} cells, window {} x {} cells",
        from_q16(f.sigma_q16),
        from_q16(f.window_x_q16),
        from_q16(f.window_z_q16)
    );
    let speed = from_q16(f.speed_q16);
    let _ = writeln!(
        s,
        "  sampling        F = {}, A = {} frames per noise row, policy {:?}",
        from_q14(f.fluctuation_q14.into()),
        speed,
        f.policy
    );
    for d in 0..tables {
        let Some(lookup) = blob.noise_table(d).and_then(|v| NoiseLookup::new(v, f.noise_rows, f.slices))
        else {
            continue;
        };
        let m = lookup.monotonicity(f.fluctuation_q14);
        let label =
            if tables > 1 { format!("  monotonicity {d}  ") } else { "  monotonicity    ".to_string() };
        let _ = writeln!(
            s,
            "{label}max drop {:.4}, F * max drop = {:.4}: frames {}",
            from_q15(m.max_drop_q15),
            from_q14(f.fluctuation_q14.into()) * from_q15(m.max_drop_q15),
            if m.monotone { "never go backwards" } else { "can go backwards (F * max drop > 1)" }
        );
    }
    let end = last_frame_clock(blob);
    let _ = writeln!(s, "  playback        the last frame is reached at tau = {end:.2} noise rows");
    let _ = writeln!(s, "memory budget");
    let _ = writeln!(s, "  flash (blob)    {} bytes", blob.as_bytes().len());
    let _ = writeln!(
        s,
        "  RAM (animator)  {} bytes for the {} animator, plus the caller's row buffer of {} bytes (or {} bytes for a whole field)",
        player_ram_bytes(blob),
        f.scene.name(),
        2 * f.columns as usize,
        2 * f.columns as usize * f.rows as usize
    );
    match cortex_m4_instructions(f) {
        Some((typical, worst)) => {
            let worst = worst.map_or(String::new(), |w| format!(", {w} when no two lines share a frame"));
            let _ = writeln!(
                s,
                "  Cortex-M4       {typical} instructions per frame measured at these sizes{worst} \
                 (QEMU model, tests/firmware/run.sh; {:.1} ms at 168 MHz if one per cycle)",
                typical as f64 / 168e3
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  Cortex-M4       not measured at {} x {} x {} (tests/firmware/run.sh measures 16 x 16 x 32 \
                 and the paper's sizes)",
                f.columns, f.rows, f.slices
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::size_of;
    use waveslice_core::Surge;

    #[test]
    fn the_papers_annulus_spans_15_to_51_cells() {
        let scene = Scene::Whirlpool { spiral_a: 15.0 / 128.0, spiral_b: 25.0 / 128.0 };
        let (inner, outer) = annulus_cells(&scene, 128).unwrap();
        assert!((inner - 15.0).abs() < 1e-12, "{inner}");
        // 15 e^(2π · 25/128) = 51.19 cells (SPEC §7: "15 to 51.2 cells").
        assert!((outer - 15.0 * (std::f64::consts::TAU * 25.0 / 128.0).exp()).abs() < 1e-9, "{outer}");
        assert!((outer - 51.2).abs() < 0.05, "{outer}");
        assert_eq!(annulus_cells(&Scene::Surge, 128), None);
    }

    #[test]
    fn inspect_quotes_the_cortex_m4_figure_of_the_measured_sizes_only() {
        let (sequence, settings) = crate::presets::paper_fixture(crate::animation::SceneKind::Surge);
        let (bytes, _) = crate::baker::bake_sequence(&sequence, &settings).unwrap();
        let blob = Blob::new_checked(&bytes[..]).unwrap();
        let (typical, worst) = cortex_m4_instructions(blob.fields()).expect("the paper's sizes are measured");
        assert!(worst.is_some_and(|w| w >= typical), "{typical} {worst:?}");
        assert!(describe(&blob).contains(&format!("{typical} instructions per frame")));
        let mut other = *blob.fields();
        other.columns = 96;
        assert_eq!(cortex_m4_instructions(&other), None);
    }

    #[test]
    fn the_ram_formula_matches_size_of_for_the_documented_sizes() {
        assert_eq!(animator_ram_bytes(128, 256), size_of::<Surge<'static, 128, 128, 256>>());
        assert_eq!(animator_ram_bytes(128, 128), size_of::<Surge<'static, 128, 128, 128>>());
        assert_eq!(animator_ram_bytes(16, 32), size_of::<Surge<'static, 16, 16, 32>>());
        assert_eq!(animator_ram_bytes(64, 128), size_of::<Surge<'static, 64, 64, 128>>());
        // The budget: at most 4 KiB for 128 × 128 × 256 when streaming rows.
        assert!(size_of::<Surge<'static, 128, 128, 256>>() <= 4096);
        println!(
            "size_of Surge: 128x128x256 {} B, 128x128x128 {} B, 16x16x32 {} B",
            size_of::<Surge<'static, 128, 128, 256>>(),
            size_of::<Surge<'static, 128, 128, 128>>(),
            size_of::<Surge<'static, 16, 16, 32>>()
        );
    }
}
