//! The speed-against-accuracy chart: time per frame (criterion's estimates) against the error of
//! each method relative to the float64 literal eq. (7), on the synthetic scene at 128 × 128.
//!
//! ```sh
//! cargo bench -p waveslice-benches            # writes target/criterion/…
//! cargo run --release -p waveslice-benches --bin speed_accuracy
//! ```
//!
//! Writes `benches/out/speed_accuracy.png` and `benches/out/speed_accuracy.csv` and prints the
//! table. Accuracy: at 8 clocks τ, every method reconstructs with the line frames the K = 256
//! core chose at that τ (`Animator::line_frame`), and is compared per cell with
//! `reference::heights_for_frames` on those frames; max |error| and RMS (over all cells and
//! clocks) are in units of the wave height H = `SyntheticWave::wave_height()`.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::FontStyle;
use waveslice_bake::blob_info::reference_params;
use waveslice_bake::reference;
use waveslice_benches::{
    BakedProfiles, SIDE, ZWindows, accuracy_clocks, core_frame, core_heights_m, error_stats,
    ghost_inserted_shortcut, halved_line_frames, ids, normalise_first_shortcut, parse, scene, separable,
    surging_blob,
};
use waveslice_core::{Animator, Settings};

const N: usize = SIDE;
/// Where an error of exactly 0 is drawn on the log axis.
const ZERO_FLOOR: f64 = 1e-17;
/// The accuracy target: H / 2000.
const TARGET_ERROR: f64 = 1.0 / 2000.0;
/// The speed target: 30 µs per frame.
const TARGET_US: f64 = 30.0;

/// One method's row of the table.
#[derive(Debug)]
struct Method {
    label: &'static str,
    id: &'static str,
    note: &'static str,
    max_error: f64,
    sum_sq: f64,
    cells: usize,
    micros: Option<f64>,
}

impl Method {
    fn new(label: &'static str, id: &'static str, note: &'static str) -> Self {
        Method { label, id, note, max_error: 0.0, sum_sq: 0.0, cells: 0, micros: None }
    }

    fn add(&mut self, got: &[f64], expected: &[f64]) {
        let (max, rms) = error_stats(got, expected);
        self.max_error = self.max_error.max(max);
        self.sum_sq += rms * rms * got.len() as f64;
        self.cells += got.len();
    }

    fn rms(&self) -> f64 {
        (self.sum_sq / self.cells.max(1) as f64).sqrt()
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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (wave, sequence) = scene();
    let frames = &sequence.frames;
    let height = wave.wave_height();

    let full_bytes = surging_blob(&sequence, 256, true);
    let no_inserted_bytes = surging_blob(&sequence, 256, false);
    let k128_bytes = surging_blob(&sequence, 128, true);
    let (full, no_inserted, k128) = (parse(&full_bytes), parse(&no_inserted_bytes), parse(&k128_bytes));
    let mut core = Box::new(Animator::<N, N, 256>::new(full, Settings::from_blob(&full))?);
    let mut core_no_inserted =
        Box::new(Animator::<N, N, 256>::new(no_inserted, Settings::from_blob(&no_inserted))?);
    let mut core_k128 = Box::new(Animator::<N, N, 128>::new(k128, Settings::from_blob(&k128))?);
    let params = reference_params(full.fields());
    let params_k128 = reference_params(k128.fields());
    let profiles = BakedProfiles::new(frames, &params);
    let (z, z_k128) = (ZWindows::new(&params), ZWindows::new(&params_k128));

    let mut methods = vec![
        Method::new(
            "f64 literal eq. (7)",
            ids::REFERENCE_LITERAL,
            "the yardstick; error exactly 0 by definition",
        ),
        Method::new("f64 separable (reference)", ids::REFERENCE_SEPARABLE, "profiles built per call"),
        Method::new("f64 separable, baked profiles", ids::SEPARABLE_BAKED, "plain sums"),
        Method::new("core K=256", ids::CORE, "the shipped method"),
        Method::new("core K=256, no inserted slices", ids::CORE_NO_INSERTED, "fixed point"),
        Method::new(
            "core K=128",
            ids::CORE_K128,
            "error: f64 separable at K=128 on the K=256 frames of the lines at the same z",
        ),
        Method::new("normalise-first shortcut (wrong)", ids::NORMALISE_FIRST, "SPEC 3: not eq. (7)"),
        Method::new("ghost inserted slices (wrong)", ids::GHOST_INSERTED, "SPEC 5: ghosts"),
    ];
    // Quantisation part of the K = 128 core: the core against the literal reference at K = 128 on
    // the core's own frames (the resolution part is what the row above reports).
    let mut k128_quantisation = Method::new("core K=128 vs f64 K=128", "", "");

    let mut field = vec![[0i16; N]; N];
    let mut field_k128 = vec![[0i16; N]; N];
    let to_m = |f: &waveslice_core::blob::HeaderFields, field: &[[i16; N]]| {
        core_heights_m(field, f.rest_level, f.height_quantum)
    };
    for tau in accuracy_clocks() {
        core_frame(&mut core, tau, &mut field);
        let lines: Vec<usize> = (0..2 * 256 - 1).map(|j| core.line_frame(j).unwrap_or(0) as usize).collect();
        let expected = reference::heights_for_frames(frames, &lines, &params).heights;
        let core_m = to_m(full.fields(), &field);

        core_frame(&mut core_no_inserted, tau, &mut field);
        for k in 0..256 {
            let (a, b) = (core_no_inserted.line_frame(2 * k), core.line_frame(2 * k));
            assert_eq!(a, b, "the core without inserted slices picked another frame for slice {k}");
        }
        let no_inserted_m = to_m(no_inserted.fields(), &field);

        core_frame(&mut core_k128, tau, &mut field_k128);
        let own: Vec<usize> =
            (0..2 * 128 - 1).map(|j| core_k128.line_frame(j).unwrap_or(0) as usize).collect();
        let own_reference = reference::heights_for_frames(frames, &own, &params_k128).heights;
        k128_quantisation.add(&to_m(k128.fields(), &field_k128), &own_reference);

        let results = [
            expected.clone(),
            reference::heights_separable(frames, &lines, &params).heights,
            separable(&profiles, &z, &lines),
            core_m,
            no_inserted_m,
            separable(&profiles, &z_k128, &halved_line_frames(&lines)),
            normalise_first_shortcut(&profiles, &z, &lines),
            ghost_inserted_shortcut(&profiles, &z, &lines),
        ];
        for (method, got) in methods.iter_mut().zip(&results) {
            method.add(got, &expected);
        }
    }

    let criterion_dir = target_dir().join("criterion");
    let mut means = Vec::new();
    criterion_means(&criterion_dir, &mut means);
    for method in &mut methods {
        method.micros = means.iter().find(|(id, _)| id == method.id).map(|&(_, ns)| ns / 1000.0);
        if method.micros.is_none() {
            eprintln!(
                "warning: no criterion estimate for `{}` under {} (run `cargo bench -p waveslice-benches`)",
                method.id,
                criterion_dir.display()
            );
        }
    }

    let mut table = String::new();
    writeln!(table, "| method | µs per frame | max error / H | RMS error / H | note |")?;
    writeln!(table, "|---|---:|---:|---:|---|")?;
    let mut csv = String::from("method,criterion_id,us_per_frame,max_error_over_h,rms_error_over_h,note\n");
    for m in &methods {
        let micros = m.micros.map_or("n/a".to_string(), |us| format!("{us:.1}"));
        writeln!(
            table,
            "| {} | {micros} | {:.2e} | {:.2e} | {} |",
            m.label,
            m.max_error / height,
            m.rms() / height,
            m.note
        )?;
        writeln!(
            csv,
            "\"{}\",\"{}\",{},{:e},{:e},\"{}\"",
            m.label,
            m.id,
            m.micros.map_or(String::new(), |us| format!("{us}")),
            m.max_error / height,
            m.rms() / height,
            m.note
        )?;
    }
    let quantisation = format!(
        "core K=128 against the f64 literal reference at K=128 on its own frames (quantisation only): \
         max {:.2e} H, RMS {:.2e} H",
        k128_quantisation.max_error / height,
        k128_quantisation.rms() / height
    );
    println!("H = {height} m, {} clocks, 128 x 128 cells each", accuracy_clocks().len());
    print!("{table}");
    println!("{quantisation}");
    println!("errors of exactly 0 are drawn at {ZERO_FLOOR:e} on the chart");

    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("out");
    fs::create_dir_all(&out)?;
    fs::write(out.join("speed_accuracy.csv"), csv)?;
    let png = out.join("speed_accuracy.png");
    chart(&png, &methods, height)?;
    println!("wrote {} and {}", png.display(), out.join("speed_accuracy.csv").display());
    Ok(())
}

/// The log–log scatter: x = µs per frame, y = max error / H, with the two target lines.
fn chart(path: &Path, methods: &[Method], height: f64) -> Result<(), Box<dyn std::error::Error>> {
    plotters::style::register_font(
        "sans-serif",
        FontStyle::Normal,
        include_bytes!("../../assets/DejaVuSans.ttf"),
    )
    .map_err(|_| "the embedded DejaVu Sans does not parse")?;
    let points: Vec<(&Method, f64, f64)> = methods
        .iter()
        .filter_map(|m| m.micros.map(|us| (m, us, (m.max_error / height).max(ZERO_FLOOR))))
        .collect();
    let (mut x_lo, mut x_hi) = (TARGET_US, TARGET_US);
    for &(_, us, _) in &points {
        x_lo = x_lo.min(us);
        x_hi = x_hi.max(us);
    }
    let (x_lo, x_hi) = (x_lo / 3.0, x_hi * 20.0);
    let (y_lo, y_hi) = (ZERO_FLOOR / 10.0, 1.0);

    let (width_px, height_px) = (1200u32, 800u32);
    let mut pixels = vec![0u8; (width_px * height_px * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width_px, height_px)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "waveslice: speed against accuracy (128 × 128, surging, synthetic scene)",
                ("sans-serif", 24),
            )
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x_lo..x_hi).log_scale(), (y_lo..y_hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("time per frame, µs (criterion mean, one thread)")
            .y_desc("max |error| / H against the f64 literal eq. (7)")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 15))
            .draw()?;

        let red = RGBColor(200, 40, 40);
        let green = RGBColor(30, 140, 60);
        chart
            .draw_series(LineSeries::new([(x_lo, TARGET_ERROR), (x_hi, TARGET_ERROR)], red.stroke_width(2)))?
            .label("accuracy target H/2000")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], red.stroke_width(2)));
        chart
            .draw_series(LineSeries::new([(TARGET_US, y_lo), (TARGET_US, y_hi)], green.stroke_width(2)))?
            .label("speed target 30 µs per frame")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], green.stroke_width(2)));
        chart
            .draw_series(LineSeries::new([(x_lo, ZERO_FLOOR), (x_hi, ZERO_FLOOR)], BLACK.mix(0.25)))?
            .label("floor: errors of exactly 0 drawn at 1e-17")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.mix(0.25)));

        // Points, then their labels: each label starts right of its point and is nudged down past
        // labels already placed (a thin leader line then joins it to its point).
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        let mut labels = Vec::new();
        let mut order: Vec<_> =
            points.iter().map(|&(m, us, err)| (m, us, err, chart.backend_coord(&(us, err)))).collect();
        order.sort_by_key(|&(_, _, _, (_, py))| py);
        for &(_, _, _, (px, py)) in &order {
            placed.push((px - 7, py - 7, px + 7, py + 7));
        }
        for &(m, us, err, (px, py)) in &order {
            let wrong = m.label.contains("wrong");
            let colour = if wrong { red } else { RGBColor(30, 70, 170) };
            chart.draw_series(std::iter::once(Circle::new((us, err), 6, colour.filled())))?;
            let zero = if m.max_error == 0.0 { ", exactly 0: drawn at the floor" } else { "" };
            let text = format!("{} ({us:.0} µs){zero}", m.label);
            let width = 8 * text.chars().count() as i32;
            // A label that would leave the picture goes left of its point.
            let lx = if px + 10 + width > width_px as i32 - 10 { px - 10 - width } else { px + 10 };
            let mut ly = py - 22;
            while placed.iter().any(|&(x0, y0, x1, y1)| lx < x1 && lx + width > x0 && ly < y1 && ly + 18 > y0)
            {
                ly += 6;
            }
            placed.push((lx, ly, lx + width, ly + 18));
            labels.push((text, (px, py), (lx, ly)));
        }
        for (text, (px, py), (lx, ly)) in labels {
            if ly != py - 22 {
                root.draw(&PathElement::new([(px, py), (lx, ly + 9)], BLACK.mix(0.4)))?;
            }
            root.draw(&Text::new(text, (lx, ly), ("sans-serif", 15).into_font()))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    let mut encoder =
        png::Encoder::new(std::io::BufWriter::new(fs::File::create(path)?), width_px, height_px);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&pixels)?;
    Ok(())
}
