//! Runs the validation case of one scene file (hydrostatic tank, dam break or regular piston
//! wavemaker) and prints its figures (for the first two, those `waveslice validate` reports),
//! so that scene settings can be compared.
//!
//! `cargo run --release -p waveslice-mps --example validate_scene -- scenes/dam-break.toml`
//! `cargo run --release -p waveslice-mps --example validate_scene -- scenes/wavemaker-small.toml`

use waveslice_mps::scene::{Scene, Setup};
use waveslice_mps::validation as validate;

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "scenes/hydrostatic.toml".into());
    let scene = Scene::from_toml_str(&std::fs::read_to_string(&path)?, &path)?;
    match scene.setup {
        Setup::Hydrostatic(_) => report_hydrostatic(&path, &scene),
        Setup::DamBreak(_) => report_dam_break(&path, &scene),
        Setup::Wavemaker(_) => report_wavemaker(&path, &scene),
        _ => anyhow::bail!("{path}: not a validation scene (hydrostatic, dam_break or wavemaker)"),
    }
}

/// Pressure, drift and residual motion of a still tank.
fn report_hydrostatic(path: &str, scene: &Scene) -> anyhow::Result<()> {
    let r = validate::hydrostatic(scene)?;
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
    Ok(())
}

/// The surge front against Koshizuka & Oka's MPS and Martin & Moyce's experiment.
fn report_dam_break(path: &str, scene: &Scene) -> anyhow::Result<()> {
    let r = validate::dam_break(scene, true)?;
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
    Ok(())
}

/// The measured wave height against Biesel's transfer function, per probe.
fn report_wavemaker(path: &str, scene: &Scene) -> anyhow::Result<()> {
    let r = validate::wavemaker::measure(scene)?;
    println!(
        "{path}: kh {:.4}, T {:.3} s, L {:.3} m, S {:.4} m, Biesel H {:.2} mm, measured H {:.2} mm \
         ({:+.1} %; first harmonic {:.2} mm, {:+.1} %), H/L {:.4}, {} periods from {:.3} s (reflection at {:.3} s), max Courant {:.3}, \
         {} steps, {:.1} s",
        r.kh,
        r.period,
        r.wavelength,
        r.stroke,
        1e3 * r.biesel_height,
        1e3 * r.measured_height,
        100.0 * r.relative_error,
        1e3 * r.harmonic_height,
        100.0 * (r.harmonic_height / r.biesel_height - 1.0),
        r.biesel_height / r.wavelength,
        r.periods,
        r.window_start,
        r.reflection_arrival,
        r.max_courant,
        r.steps,
        r.wall_time_s
    );
    for probe in &r.probes {
        let heights: Vec<String> = probe.heights.iter().map(|h| format!("{:.2}", 1e3 * h)).collect();
        println!(
            "  probe x = {:.3} m: H {:.2} mm ({:+.1} %), first harmonic {:.2} mm, per period [{}] mm",
            probe.x,
            1e3 * probe.height,
            100.0 * (probe.height / r.biesel_height - 1.0),
            1e3 * probe.harmonic_height,
            heights.join(", ")
        );
    }
    Ok(())
}
