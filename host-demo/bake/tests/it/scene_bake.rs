//! Ripple and whirlpool bakes (SPEC §7, `docs/decisions.md` "Ripple and whirlpool"): the
//! scene block, one noise table per ripple direction, the output lengths, and the whirlpool's
//! per-cell map checked against the forward spiral.

use std::f64::consts::TAU;

use waveslice_bake::animation::{AngleList, AnimationSettings, SceneKind, SceneSettings};
use waveslice_bake::baker::{BakeError, NoiseGrid, bake, bake_sequence, noise_params};
use waveslice_bake::fbm::{NoiseParams, synthesize};
use waveslice_bake::presets::synthetic_scene;
use waveslice_core::Blob;
use waveslice_core::blob::{OUTSIDE_ANNULUS, Scene, ripple_scale};
use waveslice_core::noise::to_q14;

fn ripple(angles: &[f64]) -> SceneSettings {
    SceneSettings {
        kind: SceneKind::Ripple,
        directions: Some(angles.len() as u32),
        angles_deg: Some(AngleList::new(angles)),
        ..SceneSettings::default()
    }
}

fn whirlpool(a: f64, b: f64) -> SceneSettings {
    SceneSettings {
        kind: SceneKind::Whirlpool,
        spiral_a: Some(a),
        spiral_b: Some(b),
        ..SceneSettings::default()
    }
}

#[test]
fn a_ripple_bake_writes_one_table_per_direction_seeded_seed_plus_d() {
    let (sequence, mut settings) = synthetic_scene();
    settings.slices.count = 64;
    settings.noise.cutoff = 32.0;
    let angles = [15.0, -15.0, 5.0];
    settings.scene = ripple(&angles);
    let (bytes, report) = bake_sequence(&sequence, &settings).expect("a ripple bakes");
    let blob = Blob::new_checked(&bytes[..]).expect("the core reads it");
    assert_eq!(blob.scene(), &settings.scene.scene());
    assert_eq!(blob.scene().angles_deg(), &angles);

    let tables: Vec<Vec<i16>> =
        (0..3).map(|d| blob.noise_table(d).expect("table d").iter().map(|v| v.get()).collect()).collect();
    assert!(blob.noise_table(3).is_none());
    assert_ne!(tables[0], tables[1]);
    assert_ne!(tables[1], tables[2]);
    assert_ne!(tables[0], tables[2]);
    // Direction d's table is the fBm of seed + d, quantised.
    let params = noise_params(&settings);
    for (d, table) in tables.iter().enumerate() {
        let expected = synthesize(&NoiseParams { seed: params.seed + d as u64, ..params }).unwrap();
        let expected: Vec<i16> = expected.values.iter().map(|&v| to_q14(v)).collect();
        assert_eq!(table, &expected, "table {d}");
    }
    assert!(report.monotonicity.within_one_row);
}

#[test]
fn a_ripple_blob_has_the_output_lengths_and_the_surge_profiles() {
    let (sequence, mut settings) = synthetic_scene();
    settings.slices.count = 64;
    settings.noise.cutoff = 32.0;
    let lx = sequence.scales.length_x;
    for length_z in [None, Some(0.75 * lx)] {
        settings.mesh.length_z = length_z;
        settings.scene = SceneSettings::default();
        let (surge, _) = bake_sequence(&sequence, &settings).expect("surge");
        let surge = Blob::new_checked(&surge[..]).unwrap();
        let angles = [15.0, -15.0];
        settings.scene = ripple(&angles);
        let (bytes, _) = bake_sequence(&sequence, &settings).expect("ripple");
        let blob = Blob::new_checked(&bytes[..]).unwrap();
        let (sx, sz) = (surge.fields().length_x, surge.fields().length_z);
        let s = ripple_scale(&angles, sx, sz);
        assert!(s < 0.9, "{s}: the test needs a scale away from 1");
        assert_eq!(blob.fields().length_x, s * sx, "{length_z:?}");
        assert_eq!(blob.fields().length_z, s * sz, "{length_z:?}");
        // The profiles are built over the simulated length (each direction's local grid).
        for frame in [0, surge.fields().frames / 2] {
            let (a, b) = (surge.profile(frame).unwrap(), blob.profile(frame).unwrap());
            for n in 0..surge.fields().columns as usize {
                assert_eq!((a.den(n), a.height(n)), (b.den(n), b.height(n)), "frame {frame} column {n}");
            }
        }
    }
}

#[test]
fn the_ripple_scale_is_checked_at_bake_time_when_length_z_is_set() {
    let (sequence, mut settings) = synthetic_scene();
    settings.slices.count = 64;
    settings.noise.cutoff = 32.0;
    settings.mesh.length_z = Some(sequence.scales.length_x / 4.0);
    settings.scene = ripple(&[90.0]);
    settings.validate().expect("the lengths' ratio is unknown at parse");
    // A quarter as deep as long: the domain's shape, named by its shorter side, the key the
    // file gave (90° covers a square domain whole).
    match bake_sequence(&sequence, &settings) {
        Err(e @ BakeError::Scene(waveslice_core::BlobError::OutOfRange { field: "length_z", .. })) => {
            assert!(e.to_string().contains("mesh.length_z = "), "{e}");
        }
        other => panic!("expected the core's length_z refusal, got {other:?}"),
    }
}

fn grid(rows: usize, slices: usize, values: &[f64]) -> NoiseGrid<'_> {
    NoiseGrid { rows, slices, values }
}

#[test]
fn the_baker_wants_one_table_per_direction_and_reports_the_worst() {
    let (sequence, mut settings) = synthetic_scene();
    let (rows, k) = (4usize, 8usize);
    settings.slices.count = k as u32;
    settings.noise.rows = rows as u32;
    settings.noise.cutoff = 4.0;
    settings.sampling.fluctuation = 1.0;
    let calm = vec![0.25; rows * k];
    // Rows alternate +1 / −1: a drop of 2 between rows, F · drop = 2 > 1.
    let rough: Vec<f64> = (0..rows * k).map(|i| if (i / k) % 2 == 0 { 1.0 } else { -1.0 }).collect();
    let (frames, scales) = (&sequence.frames, &sequence.scales);

    let (_, calm_alone) = bake(frames, scales, &settings, &[grid(rows, k, &calm)]).unwrap();
    assert!(calm_alone.monotonicity.monotone);
    settings.scene = ripple(&[10.0, -10.0]);
    match bake(frames, scales, &settings, &[grid(rows, k, &calm)]) {
        Err(BakeError::NoiseTables { expected: 2, got: 1 }) => {}
        other => panic!("{other:?}"),
    }
    let (_, both) = bake(frames, scales, &settings, &[grid(rows, k, &calm), grid(rows, k, &rough)]).unwrap();
    assert!(!both.monotonicity.monotone, "the second table goes backwards: {:?}", both.monotonicity);
    settings.scene = SceneSettings::default();
    let (_, rough_alone) = bake(frames, scales, &settings, &[grid(rows, k, &rough)]).unwrap();
    assert_eq!(both.monotonicity, rough_alone.monotonicity);
}

/// The paper's whirlpool on the synthetic frames: 128 × 128, K = 128.
fn whirlpool_blob(a: f64, b: f64) -> Vec<u8> {
    let (sequence, mut settings) = synthetic_scene();
    settings.slices.count = 128;
    settings.noise.cutoff = 64.0;
    settings.scene = whirlpool(a, b);
    bake_sequence(&sequence, &settings).expect("a whirlpool bakes").0
}

const A: f64 = 15.0 / 128.0;
const B: f64 = 25.0 / 128.0;

#[test]
fn the_whirlpool_map_is_outside_the_annulus_and_clamped_at_its_inner_end() {
    // At 128 cells no cell centre lies within the clamped band t < π/N of the paper's a
    // (15 cells: 4r² would have to be 906, not a sum of two odd squares), so a is set just
    // inside cell (79, 64)'s centre, 15.5 cells along x and 0.5 along z from the centre.
    let a = 15.5f64.hypot(0.5) / 128.0 * (1.0 - 1e-9);
    let bytes = whirlpool_blob(a, B);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    assert_eq!(blob.scene(), &Scene::Whirlpool { spiral_a: a, spiral_b: B });
    let f = blob.fields();
    let (n_cols, m_rows, k) = (f.columns as usize, f.rows as usize, f.slices as f64);
    let map = blob.whirlpool_map();
    assert_eq!(map.len(), 2 * n_cols * m_rows);
    let outer = a * (TAU * B).exp();
    let (mut inside, mut outside, mut at_inner_end) = (0, 0, 0);
    for m in 0..m_rows {
        for n in 0..n_cols {
            let x = (n as f64 + 0.5) / n_cols as f64 - 0.5;
            let z = (m as f64 + 0.5) / m_rows as f64 - 0.5;
            let r = x.hypot(z);
            let i = 2 * (m * n_cols + n);
            let (c, kappa) = (map[i].get(), map[i + 1].get());
            if r < a * (1.0 - 1e-12) || r > outer * (1.0 + 1e-12) {
                assert_eq!((c, kappa), (OUTSIDE_ANNULUS, OUTSIDE_ANNULUS), "cell ({n}, {m}), r = {r}");
                outside += 1;
                continue;
            }
            inside += 1;
            assert_ne!(c, OUTSIDE_ANNULUS, "cell ({n}, {m}), r = {r}");
            assert!(c <= ((n_cols as u32 - 1) << 16) && kappa < (k as u32) << 16, "({n}, {m}): {c} {kappa}");
            // Near t = 0 (r = a) the column N(1 − t/2π) − ½ exceeds N − 1 and is clamped there,
            // and κ is θ's share of the turn.
            let t = (r / a).ln() / B;
            if t < 0.5 * TAU / n_cols as f64 {
                assert_eq!(c, (n_cols as u32 - 1) << 16, "({n}, {m}): t = {t}");
                let expected = (z.atan2(x) - t).rem_euclid(TAU) * k / TAU;
                let stored = kappa as f64 / 65536.0;
                let wrapped = (stored - expected + k / 2.0).rem_euclid(k) - k / 2.0;
                assert!(wrapped.abs() <= 0.5 / 65536.0 + 1e-9, "({n}, {m}): {stored} vs {expected}");
                at_inner_end += 1;
            }
        }
    }
    // The eight cells at (±15.5, ±0.5) and (±0.5, ±15.5) cells from the centre.
    assert!(inside > 1000 && outside > 1000 && at_inner_end >= 4, "{inside} {outside} {at_inner_end}");
}

#[test]
fn the_forward_spiral_takes_the_stored_coordinates_back_to_the_cell_centre() {
    let bytes = whirlpool_blob(A, B);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let f = blob.fields();
    let (n_cols, m_rows, k) = (f.columns as usize, f.rows as usize, f.slices as f64);
    let map = blob.whirlpool_map();
    let half_lsb = 0.5 / 65536.0;
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut checked = 0;
    while checked < 500 {
        // A SplitMix-style step: a fixed, seeded choice of cells.
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let z = (state ^ (state >> 31)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        let (n, m) = ((z >> 40) as usize % n_cols, (z >> 20) as usize % m_rows);
        let i = 2 * (m * n_cols + n);
        let (c, kappa) = (map[i].get(), map[i + 1].get());
        if c == OUTSIDE_ANNULUS {
            continue;
        }
        let c = c as f64 / 65536.0;
        let kappa = kappa as f64 / 65536.0;
        if c <= 0.5 || c >= n_cols as f64 - 1.5 {
            continue; // clamped at an end of the spiral
        }
        let t = TAU * (1.0 - (c + 0.5) / n_cols as f64);
        let r = A * (B * t).exp();
        let theta = t + TAU * kappa / k;
        let (x, z) = (r * theta.cos(), r * theta.sin());
        let cx = (n as f64 + 0.5) / n_cols as f64 - 0.5;
        let cz = (m as f64 + 0.5) / m_rows as f64 - 0.5;
        // Rounding c and κ by half an LSB moves t by 2π·δ/N and θ by that plus 2π·δ/K: the
        // point moves by at most r·b·δt radially and r·δθ around (first order).
        let dt = TAU * half_lsb / n_cols as f64;
        let dtheta = dt + TAU * half_lsb / k;
        let tolerance = 1.01 * (r * B * dt + r * dtheta) + 1e-12;
        let error = (x - cx).hypot(z - cz);
        assert!(error <= tolerance, "cell ({n}, {m}): off by {error:e} > {tolerance:e}");
        checked += 1;
    }
}

#[test]
fn the_scene_settings_reach_the_blob_from_toml() {
    let (sequence, base) = synthetic_scene();
    let text = "[slices]\ncount = 64\n[noise]\ncutoff = 32\n[scene]\nkind = \"ripple\"\n";
    let mut settings = AnimationSettings::from_toml_str(text, "test").unwrap();
    settings.sampling = base.sampling;
    let (bytes, _) = bake_sequence(&sequence, &settings).unwrap();
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    // The defaults: two directions at ±15°.
    assert_eq!(blob.scene().angles_deg(), &[15.0, -15.0]);
    assert_eq!(blob.fields().version(), waveslice_core::blob::FORMAT_VERSION);
}
