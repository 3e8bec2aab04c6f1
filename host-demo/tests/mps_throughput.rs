//! Throughput of the paper-sized dam break (issue 3 target: ≥ 650 000 particle-steps/s).
//!
//! `cargo test --release -p waveslice --test mps_throughput -- --ignored --nocapture`

use waveslice::mps::run::measure_throughput;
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
