//! The speed-against-accuracy chart: time per frame (criterion's estimates) against the error of
//! each method relative to the float64 literal eq. (7), on the synthetic scene at 128 × 128.
//!
//! ```sh
//! cargo bench -p waveslice-benches            # writes target/criterion/…
//! tests/firmware/run.sh variants             # optional: out/m4_variants.csv
//! cargo run --release -p waveslice-benches --bin speed_accuracy
//! ```
//!
//! Writes `benches/out/speed_accuracy.png`, `benches/out/m4_accuracy.png` (the core variants'
//! Cortex-M4 instructions against their error, when `out/m4_variants.csv` exists),
//! `benches/out/speed_accuracy.csv` and
//! `benches/out/flash_stride.csv` and prints the tables. Accuracy: at 8 clocks τ, every method
//! reconstructs with the line frames the K = 256 core chose at that τ (`Surge::line_frame`),
//! and is compared per cell with `reference::heights_for_frames` on those frames; max |error|,
//! p99.9 of |error| and RMS (over all cells and clocks) are in units of the wave height
//! H = `SyntheticWave::wave_height()`. A core variant's column "own ref" compares it with the
//! literal eq. (7) at its *own* settings (window, K, inserted, frames): its quantisation alone.
//! Cortex-M4 instructions per frame come from `out/m4_variants.csv` (written by
//! `tests/firmware/run.sh variants`), empty where not measured.
mod chart;
mod flash;

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::FontStyle;
use waveslice_bake::blob_info::reference_params;
use waveslice_bake::reference::{self, ReferenceParams};
use waveslice_benches::speed_refs::FftOcean;
use waveslice_benches::{
    BakedProfiles, CORE_VARIANTS, CoreVariant, SIDE, ZWindows, accuracy_clocks, core_frame, core_heights_m,
    ghost_inserted_shortcut, halved_line_frames, ids, normalise_first_shortcut, parse, quantile, scene,
    separable,
};
use waveslice_core::blob::{HeaderFields, blob_len};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings, Surge};
use waveslice_frames::FrameSequence;
use waveslice_frames::synthetic::SyntheticWave;

const N: usize = SIDE;
/// Where an error of exactly 0 is drawn on the log axis.
const ZERO_FLOOR: f64 = 1e-17;
/// The accuracy target: H / 2000.
const TARGET_ERROR: f64 = 1.0 / 2000.0;
/// The speed target: 30 µs per frame.
const TARGET_US: f64 = 30.0;
/// The issue's Cortex-M4 budget for the paper-sized surging frame, instructions.
const TARGET_M4: f64 = 600_000.0;

/// What a chart's x axis shows.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Axis {
    /// Criterion's mean time per frame on the host, µs.
    HostMicros,
    /// Instructions per frame on the Cortex-M4 model (`out/m4_variants.csv`).
    M4Instructions,
}

impl Axis {
    fn value(self, m: &Method) -> Option<f64> {
        match self {
            Axis::HostMicros => m.micros,
            Axis::M4Instructions => m.m4.map(|n| n as f64),
        }
    }
    fn target(self) -> f64 {
        match self {
            Axis::HostMicros => TARGET_US,
            Axis::M4Instructions => TARGET_M4,
        }
    }
    fn show(self, v: f64) -> String {
        match self {
            Axis::HostMicros => format!("{v:.0} µs"),
            Axis::M4Instructions => format!("{:.0} k instr.", v / 1000.0),
        }
    }
}
/// The flash question's error bound: H / 1000.
const FLASH_ERROR: f64 = 1.0 / 1000.0;
/// The flash question's budget: 1 MiB.
const FLASH_BUDGET: usize = 1 << 20;

/// What a row of the table is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// A float64 method (the reference and its separable forms).
    Float,
    /// A fixed-point core variant.
    Core,
    /// Wrong on purpose.
    Wrong,
    /// Speed only: another problem, no accuracy (drawn as a vertical line).
    SpeedRef,
}

/// Error statistics over all cells and clocks, in m.
#[derive(Debug, Default)]
struct Errors {
    abs: Vec<f64>,
}

impl Errors {
    fn add(&mut self, got: &[f64], expected: &[f64]) {
        assert_eq!(got.len(), expected.len(), "fields of different sizes");
        self.abs.extend(got.iter().zip(expected).map(|(a, b)| (a - b).abs()));
    }
    fn max(&self) -> f64 {
        self.abs.iter().copied().fold(0.0, f64::max)
    }
    fn rms(&self) -> f64 {
        (self.abs.iter().map(|e| e * e).sum::<f64>() / self.abs.len().max(1) as f64).sqrt()
    }
    fn p999(&self) -> f64 {
        quantile(&mut self.abs.clone(), 0.999)
    }
}

/// One method's row of the table.
#[derive(Debug)]
struct Method {
    label: String,
    id: String,
    note: String,
    kind: Kind,
    errors: Errors,
    /// Core variants: against the literal eq. (7) at the variant's own settings.
    own: Option<Errors>,
    micros: Option<f64>,
    flash_bytes: Option<usize>,
    ram_bytes: Option<usize>,
    m4: Option<u64>,
}

impl Method {
    fn new(label: &str, id: &str, note: &str, kind: Kind) -> Self {
        Method {
            label: label.to_string(),
            id: id.to_string(),
            note: note.to_string(),
            kind,
            errors: Errors::default(),
            own: None,
            micros: None,
            flash_bytes: None,
            ram_bytes: None,
            m4: None,
        }
    }
}

/// A core animator at one of the two K the chart instantiates.
enum Core<'a> {
    K256(Box<Surge<'a, N, N, 256>>),
    K128(Box<Surge<'a, N, N, 128>>),
}

impl<'a> Core<'a> {
    fn new(blob: Blob<&'a [u8]>) -> Result<Self, waveslice_core::SettingsError> {
        let settings = Settings::from_blob(&blob);
        Ok(match blob.fields().slices {
            256 => Core::K256(Box::new(Surge::new(blob, settings)?)),
            128 => Core::K128(Box::new(Surge::new(blob, settings)?)),
            k => panic!("K = {k} has no Surge instance in the chart"),
        })
    }
    /// The z-weight bits the core chose.
    fn z_bits(&self) -> u32 {
        match self {
            Core::K256(a) => a.z_weight_bits(),
            Core::K128(a) => a.z_weight_bits(),
        }
    }
    /// RAM of the animator, bytes.
    fn ram(&self) -> usize {
        match self {
            Core::K256(_) => size_of::<Surge<'a, N, N, 256>>(),
            Core::K128(_) => size_of::<Surge<'a, N, N, 128>>(),
        }
    }
    /// One frame at `tau` into `field`; returns the frame of every slice line.
    fn frame(&mut self, tau: U16F16, field: &mut [[i16; N]]) -> Vec<usize> {
        match self {
            Core::K256(a) => {
                core_frame(a, tau, field);
                (0..2 * 256 - 1).map(|j| a.line_frame(j).unwrap_or(0) as usize).collect()
            }
            Core::K128(a) => {
                core_frame(a, tau, field);
                (0..2 * 128 - 1).map(|j| a.line_frame(j).unwrap_or(0) as usize).collect()
            }
        }
    }
}

/// `CARGO_TARGET_DIR`, else `<workspace>/target`.
fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("target"),
    }
}

/// Every `…/new/benchmark.json` under `dir`: criterion's `full_id` → mean time per iteration (ns).
fn criterion_means(dir: &Path, found: &mut Vec<(String, f64)>) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            criterion_means(&path, found);
        } else if path.file_name().is_some_and(|n| n == "benchmark.json")
            && path.parent().and_then(Path::file_name).is_some_and(|n| n == "new")
        {
            let read = |p: &Path| -> Option<serde_json::Value> {
                serde_json::from_str(&fs::read_to_string(p).ok()?).ok()
            };
            let (Some(bench), Some(estimates)) = (read(&path), read(&path.with_file_name("estimates.json")))
            else {
                continue;
            };
            if let (Some(id), Some(mean)) =
                (bench["full_id"].as_str(), estimates["mean"]["point_estimate"].as_f64())
            {
                found.push((id.to_string(), mean));
            }
        }
    }
}

/// `out/m4_variants.csv` (`criterion_id,m4_instructions_per_frame`), if the firmware script ran.
fn m4_counts(path: &Path) -> Vec<(String, u64)> {
    let Ok(text) = fs::read_to_string(path) else { return Vec::new() };
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let (id, count) = line.rsplit_once(',')?;
            Some((id.trim_matches('"').to_string(), count.trim().parse().ok()?))
        })
        .collect()
}

/// A CSV field: quoted text.
fn quoted(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "'"))
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (wave, sequence) = scene();
    let frames = &sequence.frames;
    let height = wave.wave_height();

    let variant_bytes: Vec<Vec<u8>> = CORE_VARIANTS.iter().map(|v| v.blob(&sequence)).collect();
    let blobs: Vec<Blob<&[u8]>> = variant_bytes.iter().map(|b| parse(b)).collect();
    let mut cores = blobs.iter().map(|&b| Core::new(b)).collect::<Result<Vec<_>, _>>()?;
    let variant_params: Vec<ReferenceParams> = blobs.iter().map(|b| reference_params(b.fields())).collect();
    assert_eq!(CORE_VARIANTS[0], CoreVariant::PAPER, "the first variant is the paper's (the frames' source)");
    let params = variant_params[0];
    let k128 = CORE_VARIANTS.iter().position(|v| v.slices == 128).expect("a K = 128 variant");
    let profiles = BakedProfiles::new(frames, &params);
    let (z, z_k128) = (ZWindows::new(&params), ZWindows::new(&variant_params[k128]));

    let mut methods = vec![
        Method::new(
            "f64 literal eq. (7)",
            ids::REFERENCE_LITERAL,
            "the paper's naive method and the yardstick; error exactly 0 by definition",
            Kind::Float,
        ),
        Method::new(
            "f64 separable (reference)",
            ids::REFERENCE_SEPARABLE,
            "profiles built per call",
            Kind::Float,
        ),
        Method::new("f64 separable, baked profiles", ids::SEPARABLE_BAKED, "plain sums", Kind::Float),
        Method::new(
            "normalise-first shortcut (wrong)",
            ids::NORMALISE_FIRST,
            "SPEC 3: not eq. (7)",
            Kind::Wrong,
        ),
        Method::new("ghost inserted slices (wrong)", ids::GHOST_INSERTED, "SPEC 5: ghosts", Kind::Wrong),
    ];
    let first_core = methods.len();
    for (v, (bytes, core)) in CORE_VARIANTS.iter().zip(variant_bytes.iter().zip(&cores)) {
        let f = parse(bytes).fields().to_owned();
        let bits = format!("q_x={}, q_z={}", f.weight_bits_x, core.z_bits());
        let note = match (v.slices, v.stride) {
            (128, _) => format!(
                "{bits}; error: f64 separable at K=128 on the K=256 frames of the lines at the same z"
            ),
            (_, 1) => bits,
            (_, s) => format!("{bits}, {} frames, A/{s}", f.frames),
        };
        let mut m = Method::new(v.label, v.id, &note, Kind::Core);
        m.own = Some(Errors::default());
        m.flash_bytes = Some(bytes.len());
        m.ram_bytes = Some(core.ram());
        methods.push(m);
    }

    let mut field = vec![[0i16; N]; N];
    for tau in accuracy_clocks() {
        let lines = cores[0].frame(tau, &mut field);
        let expected = reference::heights_for_frames(frames, &lines, &params).heights;
        let results = [
            expected.clone(),
            reference::heights_separable(frames, &lines, &params).heights,
            separable(&profiles, &z, &lines),
            normalise_first_shortcut(&profiles, &z, &lines),
            ghost_inserted_shortcut(&profiles, &z, &lines),
        ];
        for (method, got) in methods.iter_mut().zip(&results) {
            method.errors.add(got, &expected);
        }
        for (i, (v, core)) in CORE_VARIANTS.iter().zip(cores.iter_mut()).enumerate() {
            let own_lines: Vec<usize> = core.frame(tau, &mut field).iter().map(|&s| s * v.stride).collect();
            if !v.inserted {
                for k in 0..256 {
                    assert_eq!(
                        own_lines[2 * k],
                        lines[2 * k],
                        "no inserted slices: slice {k} shows another frame"
                    );
                }
            }
            let f = blobs[i].fields();
            let got = core_heights_m(&field, f.rest_level, f.height_quantum);
            // The reference's lines: every doubled index with inserted slices, the even ones without.
            let reference_lines: Vec<usize> =
                own_lines.iter().step_by(if v.inserted { 1 } else { 2 }).copied().collect();
            let own_reference =
                reference::heights_for_frames(frames, &reference_lines, &variant_params[i]).heights;
            let m = &mut methods[first_core + i];
            if v.slices == 128 {
                // The lost z resolution, on the K = 256 frames of the lines at the same z.
                m.errors.add(&separable(&profiles, &z_k128, &halved_line_frames(&lines)), &expected);
            } else {
                m.errors.add(&got, &expected);
            }
            if let Some(own) = &mut m.own {
                own.add(&got, &own_reference);
            }
        }
    }

    let mut ocean = Method::new(
        "FFT ocean (speed only)",
        ids::FFT_OCEAN,
        "Tessendorf height-only, one 128x128 complex f32 inverse FFT; another problem, no accuracy",
        Kind::SpeedRef,
    );
    ocean.ram_bytes = Some(FftOcean::new(N, 100.0, 20.0, 1e-3, 1).buffer_bytes());
    let mut ripple = Method::new(
        "integer ripple effect (speed only)",
        ids::INTEGER_RIPPLE,
        "two i16 height buffers, (4 neighbours)/2 - previous, damped; another problem, no accuracy",
        Kind::SpeedRef,
    );
    ripple.ram_bytes = Some(2 * N * N * size_of::<i16>());
    methods.push(ripple);
    methods.push(ocean);

    let criterion_dir = target_dir().join("criterion");
    let mut means = Vec::new();
    criterion_means(&criterion_dir, &mut means);
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("out");
    let m4 = m4_counts(&out.join("m4_variants.csv"));
    for method in &mut methods {
        method.micros = means.iter().find(|(id, _)| *id == method.id).map(|&(_, ns)| ns / 1000.0);
        method.m4 = m4.iter().find(|(id, _)| *id == method.id).map(|&(_, n)| n);
        if method.micros.is_none() {
            eprintln!(
                "warning: no criterion estimate for `{}` under {} (run `cargo bench -p waveslice-benches`)",
                method.id,
                criterion_dir.display()
            );
        }
    }

    let mut table = String::new();
    writeln!(
        table,
        "| method | µs per frame | max error / H | p99.9 / H | RMS / H | own ref max / H | flash B | RAM B | M4 instr./frame | note |"
    )?;
    writeln!(table, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")?;
    let mut csv = String::from(
        "method,criterion_id,us_per_frame,max_error_over_h,p999_error_over_h,rms_error_over_h,\
         own_ref_max_error_over_h,flash_bytes,ram_bytes,m4_instructions_per_frame,note\n",
    );
    for m in &methods {
        let micros = m.micros.map_or("n/a".to_string(), |us| format!("{us:.1}"));
        let accuracy = m.kind != Kind::SpeedRef;
        let e = |v: f64| if accuracy { format!("{:.2e}", v / height) } else { "–".to_string() };
        let own = m.own.as_ref().map_or("–".to_string(), |o| format!("{:.2e}", o.max() / height));
        writeln!(
            table,
            "| {} | {micros} | {} | {} | {} | {own} | {} | {} | {} | {} |",
            m.label,
            e(m.errors.max()),
            e(m.errors.p999()),
            e(m.errors.rms()),
            m.flash_bytes.map_or("–".to_string(), |b| b.to_string()),
            m.ram_bytes.map_or("–".to_string(), |b| b.to_string()),
            m.m4.map_or("–".to_string(), |b| b.to_string()),
            m.note
        )?;
        let ce = |v: f64| if accuracy { format!("{:e}", v / height) } else { String::new() };
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            quoted(&m.label),
            quoted(&m.id),
            opt(m.micros),
            ce(m.errors.max()),
            ce(m.errors.p999()),
            ce(m.errors.rms()),
            m.own.as_ref().map_or(String::new(), |o| format!("{:e}", o.max() / height)),
            opt(m.flash_bytes),
            opt(m.ram_bytes),
            opt(m.m4),
            quoted(&m.note)
        )?;
    }
    println!("H = {height} m, {} clocks, 128 x 128 cells each", accuracy_clocks().len());
    print!("{table}");
    println!("errors of exactly 0 are drawn at {ZERO_FLOOR:e} on the chart");

    let flash = flash::flash_study()?;
    print!("{}", flash.0);

    fs::create_dir_all(&out)?;
    fs::write(out.join("speed_accuracy.csv"), csv)?;
    fs::write(out.join("flash_stride.csv"), flash.1)?;
    let png = out.join("speed_accuracy.png");
    chart::chart(&png, &methods, height, Axis::HostMicros)?;
    let m4_png = out.join("m4_accuracy.png");
    if methods.iter().any(|m| m.m4.is_some()) {
        chart::chart(&m4_png, &methods, height, Axis::M4Instructions)?;
        println!("wrote {}", m4_png.display());
    }
    println!(
        "wrote {}, {} and {}",
        png.display(),
        out.join("speed_accuracy.csv").display(),
        out.join("flash_stride.csv").display()
    );
    Ok(())
}
