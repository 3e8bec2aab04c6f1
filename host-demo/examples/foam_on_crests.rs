//! Where the foam of a blob lies against its waves, and where its splashes are: for `FRAMES`
//! clocks spread as `waveslice render --frames FRAMES` spreads them, the share of cells whose
//! foam cover (the renderer's defaults) is above 0.2, their height above the local mean (the
//! mean over ±16 columns and ±4 rows, in standard deviations of that local height, and how
//! many of them stand above it against all cells), and the splash sprites the frame draws;
//! then how many stored frames hold splash particles at all.
//!
//! `cargo run --release -p waveslice --example foam_on_crests -- BLOB [FRAMES]` (default 6).

use waveslice::blob_render::frame_clocks;
use waveslice::foam::{FoamOptions, FoamTracker};
use waveslice::splashes::{ArtificialSplashSettings, sprites};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};
use waveslice_player::player;

/// Mean of `h` over the box of ±`dx` columns and ±`dz` rows around each cell (clipped at the
/// edges), row-major like `h`.
fn local_mean(h: &[f64], columns: usize, rows: usize, dx: usize, dz: usize) -> Vec<f64> {
    let mut out = vec![0.0; h.len()];
    for m in 0..rows {
        for n in 0..columns {
            let (mut sum, mut count) = (0.0, 0.0);
            for j in m.saturating_sub(dz)..(m + dz + 1).min(rows) {
                for i in n.saturating_sub(dx)..(n + dx + 1).min(columns) {
                    sum += h[j * columns + i];
                    count += 1.0;
                }
            }
            out[m * columns + n] = sum / count;
        }
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or("usage: foam_on_crests BLOB [FRAMES]")?;
    let frames: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(6);
    let bytes = std::fs::read(&path)?;
    let blob = Blob::new_checked(&bytes[..])?;
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob))?;
    let (columns, rows) = (animator.columns(), animator.rows());
    let mut foam = FoamTracker::new(&fields, columns, rows, &FoamOptions::default()).ok_or("no foam grid")?;
    for (i, tau) in frame_clocks(&blob, frames).into_iter().enumerate() {
        let cover = foam.cover_at(&mut *animator, tau);
        let drawn = sprites(&fields, &mut *animator, tau, &ArtificialSplashSettings::default());
        animator.set_clock(U16F16::from_num(tau));
        let real = animator.splashes().len();
        let field = animator.field();
        let h: Vec<f64> = field.quanta.iter().map(|&q| f64::from(q) * fields.height_quantum).collect();
        let mean = local_mean(&h, columns, rows, 16, 4);
        let local: Vec<f64> = h.iter().zip(&mean).map(|(a, b)| a - b).collect();
        let sd = (local.iter().map(|v| v * v).sum::<f64>() / local.len() as f64).sqrt().max(1e-12);
        let above_all = local.iter().filter(|&&v| v > 0.0).count() as f64 / local.len() as f64;
        let foamed: Vec<f64> = local.iter().zip(&cover).filter(|(_, c)| **c > 0.2).map(|(v, _)| *v).collect();
        print!("frame {i} (tau {tau:.2}): {real} real splash particles, {} sprites; ", drawn.len());
        if foamed.is_empty() {
            println!("no foam");
            continue;
        }
        let lift = foamed.iter().sum::<f64>() / foamed.len() as f64 / sd;
        let above = foamed.iter().filter(|&&v| v > 0.0).count() as f64 / foamed.len() as f64;
        println!(
            "foam on {:.1} % of the cells, {lift:+.2} sigma above their neighbourhood, {:.0} % above it (all cells {:.0} %)",
            100.0 * foamed.len() as f64 / local.len() as f64,
            100.0 * above,
            100.0 * above_all
        );
    }
    let with = (0..fields.frames).filter(|&s| blob.splashes(s).next().is_some()).count();
    println!(
        "{with} of {} stored frames hold splash particles ({} in all)",
        fields.frames, fields.splash_total
    );
    Ok(())
}
