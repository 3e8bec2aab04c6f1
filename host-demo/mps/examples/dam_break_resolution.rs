//! The dam-break front against Martin & Moyce at several resolutions of one scene: is the
//! lead over the experiment an under-resolution error that refinement removes, or the
//! model's converged answer?
//!
//! Each run takes the scene file's settings with the column width `a` split into `n`
//! spacings, Δt scaled with the spacing (the same Courant number) and the steps scaled so
//! that every run reaches the scene's end time.
//!
//! `cargo run --release -p waveslice-mps --example dam_break_resolution -- [SCENE.toml] [n ...]`
//! (default: `scenes/dam-break.toml` at 20 30 40 50 65 spacings across the column).

use waveslice_mps::scene::{Scene, Setup};
use waveslice_mps::validation as validate;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| "scenes/dam-break.toml".into());
    let mut across: Vec<u32> = args.map(|s| s.parse()).collect::<Result<_, _>>()?;
    if across.is_empty() {
        across = vec![20, 30, 40, 50, 65];
    }
    let text = std::fs::read_to_string(&path)?;
    let scene = Scene::from_toml_str(&text, &path)?;
    let Setup::DamBreak(setup) = &scene.setup else {
        anyhow::bail!("{path}: not a dam-break scene");
    };
    let (l0, dt, steps) = (scene.simulation.spacing, scene.simulation.dt, scene.simulation.steps);
    let end_time = dt * steps as f64;
    let height = setup.height;
    println!(
        "{path}: a = {} m, Δt/l0 = {:.4} s/m, to t = {end_time:.3} s; deviation from Martin & Moyce \
         (a = 2.25 in) for T in {:?} without a shift and after the fitted ΔT, and from Koshizuka & \
         Oka's MPS (ko1996_mps) for T in {:?} without a shift",
        setup.a,
        dt / l0,
        validate::EXPERIMENT_WINDOW,
        validate::MPS_WINDOW
    );
    // The experiment's first three points in the compared range, printed for every run.
    let reference: Vec<(f64, f64)> = validate::series("mm1952_a2.25in")
        .into_iter()
        .filter(|(t, _)| validate::EXPERIMENT_WINDOW.contains(t))
        .take(3)
        .collect();
    let columns: Vec<String> = reference.iter().map(|(t, _)| format!("Z(T={t:.2})")).collect();
    println!(
        "  a/l0  water   max |dev|  mean lead     ΔT  dev after ΔT  vs K&O MPS  {}  wall s",
        columns.join("  ")
    );
    let parsed: toml::Table = text.parse()?;
    for n in across {
        let spacing = setup.a / f64::from(n);
        let mut table = parsed.clone();
        let simulation = table
            .get_mut("simulation")
            .and_then(toml::Value::as_table_mut)
            .ok_or_else(|| anyhow::anyhow!("{path}: no [simulation] table"))?;
        let run_dt = dt * spacing / l0;
        simulation.insert("spacing".into(), spacing.into());
        simulation.insert("dt".into(), run_dt.into());
        simulation.insert("steps".into(), ((end_time / run_dt).ceil() as i64).into());
        let origin = format!("{path} at a = {n} l0");
        let run = Scene::from_toml_str(&toml::to_string(&table)?, &origin)?;
        let result = validate::dam_break(&run, false)?;
        let fronts: Vec<String> = reference
            .iter()
            .map(|&(t, _)| format!("{:9.3}", validate::interpolate(&result.front, t).unwrap_or(f64::NAN)))
            .collect();
        let unshifted = result.vs_experiment_unshifted;
        let nan = f64::NAN;
        println!(
            "  {n:4}  {:5}   {:7.1} %  {:+7.1} %  {:5.3}  {:10.1} %  {:8.1} %  {}  {:6.1}",
            u64::from(n) * (height / spacing).round() as u64,
            100.0 * unshifted.map_or(nan, |d| d.max),
            100.0 * unshifted.map_or(nan, |d| d.mean),
            result.vs_experiment.map_or(nan, |d| d.shift),
            100.0 * result.vs_experiment.map_or(nan, |d| d.max),
            100.0 * result.vs_mps.map_or(nan, |d| d.max),
            fronts.join("  "),
            result.wall_time_s
        );
    }
    let measured: Vec<String> = reference.iter().map(|&(_, z)| format!("{z:9.3}")).collect();
    println!("{:<71}{}", "  Martin & Moyce:", measured.join("  "));
    Ok(())
}
