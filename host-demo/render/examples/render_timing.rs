//! Times the renderer on a 640 × 360 frame of a synthetic surging wave over a 128 × 128 mesh,
//! on one rayon thread and on the whole pool, for 1 and 2 samples per axis (2 is the default:
//! adaptive, see `RenderOptions::antialias`), seen by the default camera (`Camera::paper_view`)
//! and, for comparison with earlier measurements, by `Camera::overview`.
//!
//! `cargo run --release -p waveslice-render --example render_timing [OUTPUT_DIR]`: with a directory,
//! also writes the perspective and top-down frames there as PNGs to look at.
//!
//! `… render_timing --single-frame [ANTIALIAS] [overview]` renders one perspective frame (with
//! the default camera, or the overview) and exits: on a
//! shared machine, where timings swing with the neighbours' load, count its instructions instead
//! (`RAYON_NUM_THREADS=1 valgrind --tool=cachegrind --cache-sim=no target/release/examples/render_timing --single-frame`).

use std::path::PathBuf;
use std::time::Instant;

use waveslice_render::{
    Camera, HeightFieldView, PngTarget, RenderOptions, Splash, render_perspective, render_top_down,
};

const COLUMNS: usize = 128;
const ROWS: usize = 128;
const LENGTH_X: f64 = 4.0;
const LENGTH_Z: f64 = 2.0;
const REST_LEVEL: f64 = 0.4;
const REPEATS: usize = 7;

/// A steepening wave train along x whose phase wanders across z, as stochastic slice sampling
/// makes it, plus a breaking crest near x = 2.6 m.
fn synthetic_heights() -> Vec<f64> {
    let mut heights = Vec::with_capacity(COLUMNS * ROWS);
    for row in 0..ROWS {
        let z = (row as f64 + 0.5) * LENGTH_Z / ROWS as f64;
        let wander = 0.35 * (z * 5.0).sin() + 0.2 * (z * 13.0 + 1.0).sin();
        for column in 0..COLUMNS {
            let x = (column as f64 + 0.5) * LENGTH_X / COLUMNS as f64;
            let phase = x * 6.0 - wander;
            let wave = 0.05 * phase.sin() + 0.015 * (2.0 * phase).cos();
            let crest = 0.06 * (-((x - 2.6) * 6.0).powi(2)).exp() * (1.0 + 0.3 * (z * 9.0).sin());
            heights.push(REST_LEVEL + wave + crest);
        }
    }
    heights
}

fn splashes() -> Vec<Splash> {
    (0..400)
        .map(|i| {
            let t = i as f64;
            Splash {
                position: [
                    2.6 + 0.08 * (t * 1.7).sin(),
                    REST_LEVEL + 0.08 + 0.05 * (t * 0.37).cos().abs(),
                    (t * 0.618_034).fract() * LENGTH_Z,
                ],
            }
        })
        .collect()
}

/// Median wall-clock and on-CPU milliseconds per call of `render`, on the calling thread.
///
/// The machine is shared, so wall-clock time on one thread includes waiting for a core; the
/// on-CPU time (from `/proc/thread-self/schedstat`, Linux) is what a frame costs one core.
fn milliseconds_per_frame(mut render: impl FnMut()) -> (f64, Option<f64>) {
    render(); // warm caches and the pool
    let mut wall = Vec::with_capacity(REPEATS);
    let mut cpu = Vec::with_capacity(REPEATS);
    for _ in 0..REPEATS {
        let cpu_start = thread_cpu_nanoseconds();
        let start = Instant::now();
        render();
        wall.push(start.elapsed().as_secs_f64() * 1e3);
        if let (Some(before), Some(after)) = (cpu_start, thread_cpu_nanoseconds()) {
            cpu.push((after - before) as f64 * 1e-6);
        }
    }
    (median(&mut wall), (cpu.len() == REPEATS).then(|| median(&mut cpu)))
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Nanoseconds this thread has run on a CPU, or `None` where the kernel does not say.
fn thread_cpu_nanoseconds() -> Option<u64> {
    let schedstat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    schedstat.split_whitespace().next()?.parse().ok()
}

fn describe((wall, cpu): (f64, Option<f64>)) -> String {
    match cpu {
        Some(cpu) => format!("{cpu:6.1} ms on-CPU ({wall:6.1} ms wall)"),
        None => format!("{wall:6.1} ms wall"),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut arguments = std::env::args().skip(1);
    let first = arguments.next();
    let single_frame = first.as_deref() == Some("--single-frame");
    let output_dir = if single_frame { None } else { first.map(PathBuf::from) };
    let heights = synthetic_heights();
    let field = HeightFieldView {
        columns: COLUMNS,
        rows: ROWS,
        length_x: LENGTH_X,
        length_z: LENGTH_Z,
        heights: &heights,
        rest_level: REST_LEVEL,
        floor: 0.0,
        foam: None,
    };
    field.validate()?;
    let splashes = splashes();
    let paper_view = Camera::paper_view(&field)?;
    let overview = Camera::overview(&field)?;
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let mut image = PngTarget::new(640, 360)?;
    if single_frame {
        let antialias = arguments.next().map_or(Ok(2), |text| text.parse())?;
        let camera = if arguments.next().as_deref() == Some("overview") { overview } else { paper_view };
        let options = RenderOptions { antialias, ..RenderOptions::default() };
        let Ok(()) = render_perspective(&mut image, &field, &splashes, &camera, &options);
        return Ok(());
    }

    for (name, camera) in [("paper_view", paper_view), ("overview", overview)] {
        println!(
            "640×360 perspective frame, {COLUMNS}×{ROWS} mesh, {} splashes, Camera::{name}, median of {REPEATS}:",
            splashes.len()
        );
        for antialias in [1, 2] {
            let options = RenderOptions { antialias, ..RenderOptions::default() };
            let mut render = || {
                let Ok(()) = render_perspective(&mut image, &field, &splashes, &camera, &options);
            };
            let single = one_thread.install(|| milliseconds_per_frame(&mut render));
            let (pooled, _) = milliseconds_per_frame(&mut render);
            println!(
                "  antialias {antialias}: one thread {}; {pooled:6.1} ms wall on {} threads",
                describe(single),
                rayon::current_num_threads()
            );
            if let Some(dir) = &output_dir {
                image.save(&dir.join(format!("{name}_aa{antialias}.png")))?;
            }
        }
    }
    let options = RenderOptions::default();
    let mut top = PngTarget::new(640, 320)?;
    let single = one_thread.install(|| {
        milliseconds_per_frame(|| {
            let Ok(()) = render_top_down(&mut top, &field, &splashes, &options);
        })
    });
    println!("640×320 top-down frame, antialias 2: one thread {}", describe(single));
    if let Some(dir) = &output_dir {
        top.save(&dir.join("top_down.png"))?;
        println!("wrote PNGs to {}", dir.display());
    }
    Ok(())
}
