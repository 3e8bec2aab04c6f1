//! Throughput of the paper-sized dam break (issue 3 target: ≥ 650 000 particle-steps/s).
//!
//! `cargo test --release -p waveslice --test mps_throughput -- --ignored --nocapture`

use waveslice::mps::run::{RunOptions, measure_throughput, simulate};
use waveslice::mps::scene::Scene;
use waveslice::validate;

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

/// Issue 3: the paper-sized surging scene must simulate in at most 3 minutes here.
#[test]
#[ignore = "paper-sized: minutes, run in release"]
fn paper_sized_surging_and_ripple_runs() {
    for name in ["surging", "ripple"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{name}.toml"));
        let scene = Scene::load(&path).expect("valid");
        let out = simulate(&scene, &RunOptions::default(), |_| {}).expect("runs");
        println!(
            "{name}: {} ; {} frames, {:.1} PCG iterations/step, {} recycled, {} escapes",
            out.summary,
            out.frames.len(),
            out.summary.mean_ppe_iterations,
            out.summary.recycled,
            out.summary.escapes
        );
        if name == "surging" {
            assert!(out.summary.wall_time_s <= 180.0, "surging took {:.0} s", out.summary.wall_time_s);
        }
    }
}
