//! What a surging bake's frames show, the figures of issue 20's closing note and of
//! `docs/mps.md` ("Surging scenes"): the gallery's wave and splash figures
//! ([`FrameFigures`]), and where the splash particles sit against the local surface, the
//! highest surface particle within 2 spacings along x: at or above it (no more than one
//! spacing below), and more than 3 spacings below it.
//!
//! `waveslice bake scenes/surging.toml -o S.wsb --frames-out F`, then
//! `cargo run --release -p waveslice --example surge_frames -- F SPACING [SKIP_S]` (SKIP_S
//! default 2: the frames before it are left out).

use std::path::Path;

use waveslice::gallery::FrameFigures;
use waveslice_frames::read_frames_dir;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(dir), Some(spacing)) = (args.get(1), args.get(2)) else {
        anyhow::bail!("usage: surge_frames FRAMES_DIR SPACING [SKIP_S]");
    };
    let l0: f64 = spacing.parse()?;
    let skip: f64 = args.get(3).map_or(Ok(2.0), |s| s.parse())?;
    let sequence = read_frames_dir(Path::new(dir))?;
    let f = FrameFigures::measure(&sequence, l0, skip);
    let first = (skip / sequence.scales.dt).ceil() as usize;
    let (mut splashes, mut at_or_above, mut far_below) = (0usize, 0usize, 0usize);
    for frame in sequence.frames.iter().skip(first) {
        for &[x, y, _, _] in &frame.splash {
            let top = frame
                .surface
                .iter()
                .filter(|p| (p[0] - x).abs() < 2.0 * l0)
                .map(|p| p[1])
                .fold(f64::NEG_INFINITY, f64::max);
            splashes += 1;
            at_or_above += usize::from(y >= top - l0);
            far_below += usize::from(y < top - 3.0 * l0);
        }
    }
    println!(
        "{} frames from {skip} s: mid-domain crest to trough {:.2} h, 4σ {:.2} h; splash in {:.1} % of \
         frames, {:.2} per frame; {splashes} splash particles, {:.1} % at or above the local surface, \
         {far_below} more than 3 spacings below it; {:.1} surface particles per frame",
        f.frames,
        f.crest_to_trough,
        f.four_sigma,
        100.0 * f.frames_with_splash,
        f.splash_per_frame,
        100.0 * at_or_above as f64 / splashes.max(1) as f64,
        f.surface_per_frame
    );
    Ok(())
}
