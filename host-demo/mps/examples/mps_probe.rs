//! Watches a scene's water for spurious motion: every `every` steps the rms and peak water
//! speed, the mean vertical velocity (expansion or collapse of the water body), PCG
//! iterations per step, the particles a frame keeps (surface and splash, eq. 4) and the
//! fastest particles; at the end a map of the rms speed over
//! a 10 × 10 grid of the water. The diagnosis aid behind the "still water" section of
//! `docs/mps.md`.
//!
//! `cargo run --release -p waveslice-mps --example mps_probe -- scenes/hydrostatic.toml [steps] [every]`

use waveslice_mps::particles::{Kind, Particles};
use waveslice_mps::scene::Scene;
use waveslice_mps::solver::Simulation;

fn speed(ps: &Particles, i: usize) -> f64 {
    ps.velocity[i][0].hypot(ps.velocity[i][1])
}

fn water(ps: &Particles) -> impl Iterator<Item = usize> + '_ {
    (0..ps.len()).filter(|&i| ps.kind[i] == Kind::Water)
}

fn report(sim: &mut Simulation, iterations: f64) {
    let frame = sim.frame();
    let kept = frame.surface.len() + frame.splash.len();
    let ps = sim.particles();
    let l0 = sim.kernels().spacing;
    let (mut sum2, mut mean_vy, mut count) = (0.0, 0.0, 0usize);
    for i in water(ps) {
        sum2 += speed(ps, i).powi(2);
        mean_vy += ps.velocity[i][1];
        count += 1;
    }
    let n = count.max(1) as f64;
    let mut fastest: Vec<usize> = water(ps).collect();
    fastest.sort_by(|&a, &b| speed(ps, b).total_cmp(&speed(ps, a)));
    let top: Vec<String> = fastest
        .iter()
        .take(3)
        .map(|&i| {
            let [x, y] = ps.position[i];
            format!("({:.1}, {:.1}) l0 {:.0} mm/s", x / l0, y / l0, 1e3 * speed(ps, i))
        })
        .collect();
    println!(
        "t {:6.3} s  rms {:7.2} mm/s  max {:7.1} mm/s  mean vy {:+7.2} mm/s  pcg {:5.1}  kept {kept} ({:.1}x)  fastest {}",
        sim.time(),
        1e3 * (sum2 / n).sqrt(),
        fastest.first().map_or(0.0, |&i| 1e3 * speed(ps, i)),
        1e3 * mean_vy / n,
        iterations,
        n / kept.max(1) as f64,
        top.join(", ")
    );
}

fn speed_map(sim: &Simulation) {
    let ps = sim.particles();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for i in water(ps) {
        let [x, y] = ps.position[i];
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let mut boxes = [[(0.0f64, 0usize); 10]; 10];
    let bin = |v: f64, lo: f64, hi: f64| (((v - lo) / (hi - lo).max(1e-12) * 10.0) as usize).min(9);
    for i in water(ps) {
        let [x, y] = ps.position[i];
        let cell = &mut boxes[bin(y, y0, y1)][bin(x, x0, x1)];
        cell.0 += speed(ps, i).powi(2);
        cell.1 += 1;
    }
    println!("rms water speed, mm/s, on a 10 x 10 grid over the water (top row first):");
    for row in boxes.iter().rev() {
        let cells: Vec<String> =
            row.iter().map(|&(s, n)| format!("{:6.1}", 1e3 * (s / n.max(1) as f64).sqrt())).collect();
        println!("{}", cells.join(" "));
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).map_or("scenes/hydrostatic.toml", String::as_str);
    let scene = Scene::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let steps: usize = args.get(2).map_or(Ok(scene.simulation.steps), |s| s.parse())?;
    let every: usize = args.get(3).map_or(Ok(100), |s| s.parse())?.max(1);
    let mut sim = Simulation::new(&scene);
    let clock = std::time::Instant::now();
    let mut iterations = 0;
    report(&mut sim, 0.0);
    for step in 1..=steps {
        if let Err(e) = sim.step() {
            println!("stopped: {e}");
            break;
        }
        iterations += sim.last_solve.iterations;
        if step % every == 0 {
            report(&mut sim, iterations as f64 / every as f64);
            iterations = 0;
        }
    }
    println!("{:.1} s wall", clock.elapsed().as_secs_f64());
    speed_map(&sim);
    Ok(())
}
