//! Runs the validation case of one scene file (hydrostatic tank or dam break) and prints
//! the figures `waveslice validate` reports, so that scene settings can be compared.
//!
//! `cargo run --release -p waveslice --example validate_scene -- scenes/dam-break.toml`

use waveslice::mps::scene::{Scene, Setup};
use waveslice::validate;

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "scenes/hydrostatic.toml".into());
    let scene = Scene::from_toml_str(&std::fs::read_to_string(&path)?, &path)?;
    match scene.setup {
        Setup::Hydrostatic(_) => {
            let r = validate::hydrostatic(&scene)?;
            println!(
                "{path} ({} model): bottom p {:.1} vs {:.1} Pa ({:+.2} %), drift {:+.3} %, rms speed \
                 {:.1} mm/s over the second half, max {} after {} s, stopped {:?}",
                r.model.name(),
                r.bottom_pressure,
                r.expected_pressure,
                100.0 * r.pressure_error,
                100.0 * r.height_drift,
                1e3 * r.rms_speed,
                r.max_rms_speed_after_1s.map_or_else(|| "—".into(), |v| format!("{:.1} mm/s", 1e3 * v)),
                validate::SETTLE_TIME,
                r.stopped
            );
        }
        Setup::DamBreak(_) => {
            let r = validate::dam_break(&scene, true)?;
            let max = |d: Option<validate::Deviation>| {
                d.map_or_else(
                    || "—".to_string(),
                    |d| format!("{:.1} % (mean {:+.1} %)", 100.0 * d.max, 100.0 * d.mean),
                )
            };
            println!(
                "{path}: vs K&O's MPS (no shift) {}; vs M&M after ΔT = {} {} (without the shift {}); \
                 front speed {} vs M&M {} ({}); escapes {}, max Courant {:.3}, {:.1} s, stopped {:?}",
                max(r.vs_mps),
                r.vs_experiment.map_or_else(|| "—".into(), |d| format!("{:.3}", d.shift)),
                max(r.vs_experiment),
                max(r.vs_experiment_unshifted),
                r.front_speed.map_or_else(|| "—".into(), |v| format!("{v:.3}")),
                r.experiment_front_speed.map_or_else(|| "—".into(), |v| format!("{v:.3}")),
                r.front_speed_error.map_or_else(|| "—".into(), |v| format!("{:+.1} %", 100.0 * v)),
                r.escapes,
                r.max_courant,
                r.wall_time_s,
                r.stopped
            );
            let shift = r.vs_experiment.map_or(0.0, |d| d.shift);
            // K&O's MPS curve without a shift, the experiment at T against the simulation at T − ΔT.
            for (series, shift) in [("ko1996_mps", 0.0), ("mm1952_a2.25in", shift)] {
                println!("  against {series} (simulation at T − {shift:.3}):");
                for &(t, z) in &validate::series(series) {
                    if let Some(zs) = validate::interpolate(&r.front, t - shift) {
                        println!("  T {t:.3}: Z {zs:.3} vs {z:.3} ({:+.1} %)", 100.0 * (zs / z - 1.0));
                    }
                }
            }
        }
        _ => anyhow::bail!("{path}: not a validation scene (hydrostatic or dam_break)"),
    }
    Ok(())
}
