//! Throughput of the paper-sized dam break (issue 3 target: ≥ 650 000 particle-steps/s).
//!
//! `cargo test --release -p waveslice-mps --test it mps_throughput:: -- --ignored --nocapture`

use waveslice_mps::run::{RunOptions, measure_throughput, simulate};
use waveslice_mps::scene::Scene;
use waveslice_mps::validation as validate;

#[test]
#[ignore = "benchmark: run explicitly in release"]
fn paper_sized_dam_break_throughput() {
    let scene = Scene::from_toml_str(validate::scenes::DAM_BREAK, "scenes/dam-break.toml").expect("valid");
    let t = measure_throughput(&scene, 20, 300).expect("runs");
    println!(
        "dam break: {} particles, {} steps in {:.2} s: {:.0} particle-steps/s, {:.1} PCG iterations/step, {} rayon threads",
        t.particles,
        t.steps,
        t.wall_time_s,
        t.particle_steps_per_s,
        t.mean_ppe_iterations,
        rayon::current_num_threads()
    );
}

fn run_paper_scene(name: &str) -> waveslice_mps::run::RunSummary {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    let scene = Scene::load(&path).expect("valid");
    let out = simulate(&scene, &RunOptions::default(), |_| {}).unwrap_or_else(|e| panic!("{name}: {e}"));
    println!(
        "{name}: {} ; {} frames, {:.1} PCG iterations/step, {} sub-steps, {} recycled, {} escapes",
        out.summary,
        out.frames.len(),
        out.summary.mean_ppe_iterations,
        out.summary.substeps,
        out.summary.recycled,
        out.summary.escapes
    );
    assert_eq!(out.summary.escapes, 0);
    out.summary
}

/// Issue 3: the paper-sized surging scene runs to the end without escapes; its wall time
/// (target: 3 minutes here) is printed for the report, not asserted (no timing in tests).
#[test]
#[ignore = "paper-sized: minutes, run in release"]
fn paper_sized_surging_runs_to_the_end() {
    let summary = run_paper_scene("surging");
    println!("paper-sized surging: {:.0} s (target 180 s)", summary.wall_time_s);
}

#[test]
#[ignore = "paper-sized: minutes, run in release"]
fn paper_sized_ripple_runs() {
    run_paper_scene("ripple");
}
