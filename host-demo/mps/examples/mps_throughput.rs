//! Particle-steps per second of a scene (default: the paper-sized dam break), with the
//! share of each phase of the step.
//!
//! `cargo run --release -p waveslice-mps --example mps_throughput -- [SCENE.toml] [steps]`

use waveslice_mps::particles::Kind;
use waveslice_mps::scene::Scene;
use waveslice_mps::solver::Simulation;

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "scenes/dam-break.toml".into());
    let steps: u64 = std::env::args().nth(2).map_or(Ok(300), |s| s.parse())?;
    let scene = Scene::from_toml_str(&std::fs::read_to_string(&path)?, &path)?;
    let mut sim = Simulation::new(&scene);
    for _ in 0..20 {
        sim.step()?;
    }
    let (before, iterations) = (sim.times, sim.counters.ppe_iterations);
    let started = std::time::Instant::now();
    for _ in 0..steps {
        sim.step()?;
    }
    let wall = started.elapsed().as_secs_f64();
    let n = sim.particles().len();
    let t = sim.times;
    let phases = [
        ("neighbours", t.neighbours - before.neighbours),
        ("particle loops", t.particle_loops - before.particle_loops),
        ("assembly", t.assembly - before.assembly),
        ("solve", t.solve - before.solve),
    ];
    println!(
        "{path}: {n} particles, {steps} steps in {wall:.2} s: {:.0} particle-steps/s, {:.1} PCG iterations/step, {} threads",
        n as f64 * steps as f64 / wall,
        (sim.counters.ppe_iterations - iterations) as f64 / steps as f64,
        rayon::current_num_threads()
    );
    let ps = sim.particles();
    println!("  {} pressure unknowns in the last solve", sim.last_solve.unknowns);
    println!(
        "  {} water, {} wall, {} dummy particles",
        ps.count(Kind::is_fluid),
        ps.count(|k| matches!(k, Kind::Wall | Kind::PistonWall)),
        ps.count(|k| matches!(k, Kind::Dummy | Kind::PistonDummy))
    );
    for (name, s) in phases {
        println!("  {name:15} {:5.1} %  ({:.2} ms/step)", 100.0 * s / wall, 1e3 * s / steps as f64);
    }
    Ok(())
}
