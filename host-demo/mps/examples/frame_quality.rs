//! How clean a baked frame sequence is: per frame the surface and splash particles, and the
//! share of "surface" particles that lie deep in the water, which eq. (4) alone hands to the
//! baker when interior water's PND scatters (docs/mps.md, "Still water").
//!
//! Two depth measures, both in spacings `l0`:
//! - below the local top: more than 3 `l0` under the highest surface particle within
//!   1.5 `l0` along x (any scene);
//! - below the rest surface: more than 3 `l0` under the still-water level minus half a spacing
//!   (the top row's centre; meaningful for still water).
//!
//! Frames before `--skip-seconds` (default 1) are left out, so the start-up is not counted.
//!
//! `cargo run --release -p waveslice-mps --example frame_quality -- FRAMES_DIR SPACING [SKIP_S]`

use std::path::Path;

use waveslice_frames::read_frames_dir;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let dir =
        args.get(1).ok_or_else(|| anyhow::anyhow!("usage: frame_quality FRAMES_DIR SPACING [SKIP_S]"))?;
    let l0: f64 = args.get(2).ok_or_else(|| anyhow::anyhow!("missing SPACING (m)"))?.parse()?;
    let skip: f64 = args.get(3).map_or(Ok(1.0), |s| s.parse())?;
    let sequence = read_frames_dir(Path::new(dir))?;
    let rest_top = sequence.scales.rest_level - 0.5 * l0;
    let (mut frames, mut surface, mut splash, mut below_local, mut below_rest) =
        (0usize, 0usize, 0usize, 0usize, 0usize);
    let mut most_splash = 0usize;
    for (k, frame) in sequence.frames.iter().enumerate() {
        if (k as f64) * sequence.scales.dt < skip {
            continue;
        }
        frames += 1;
        surface += frame.surface.len();
        splash += frame.splash.len();
        most_splash = most_splash.max(frame.splash.len());
        // Highest surface particle within 1.5 l0 along x, by sorting on x once.
        let mut by_x: Vec<[f64; 2]> = frame.surface.clone();
        by_x.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut from = 0;
        for p in &by_x {
            while by_x[from][0] < p[0] - 1.5 * l0 {
                from += 1;
            }
            let top = by_x[from..]
                .iter()
                .take_while(|q| q[0] <= p[0] + 1.5 * l0)
                .map(|q| q[1])
                .fold(f64::MIN, f64::max);
            if p[1] < top - 3.0 * l0 {
                below_local += 1;
            }
            if p[1] < rest_top - 3.0 * l0 {
                below_rest += 1;
            }
        }
    }
    let n = frames.max(1) as f64;
    let share = |count: usize| 100.0 * count as f64 / surface.max(1) as f64;
    println!(
        "{dir}: {frames} frames after {skip} s: {:.1} surface and {:.2} splash particles per frame \
         (at most {most_splash} splash in a frame); {:.2} % of the surface particles more than 3 l0 \
         below the local top, {:.2} % more than 3 l0 below the rest surface",
        surface as f64 / n,
        splash as f64 / n,
        share(below_local),
        share(below_rest)
    );
    Ok(())
}
