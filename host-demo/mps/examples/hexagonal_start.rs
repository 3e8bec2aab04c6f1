//! Diagnosis: does still water stay still when it starts on a hexagonal lattice instead of
//! SPEC §2's square one? The square lattice is shear-unstable under the repulsive gradient
//! (`lattice_shear`); a hexagonal one is the stable arrangement of repulsive particles.
//!
//! The example builds the scene's still tank, replaces its water by a hexagonal lattice
//! filling the same box (walls unchanged), with the spacing chosen so that its PND with
//! `re_pnd` equals the square lattice's `n0` (the PPE's reference), and prints the rms water
//! speed over time next to the square start.
//!
//! `cargo run --release -p waveslice-mps --example hexagonal_start -- [SCENE.toml] [steps] [every]`
//! (default: `scenes/hydrostatic.toml`, 2 000 steps, every 250).

use waveslice_mps::boundaries::InflowState;
use waveslice_mps::counters::Counters;
use waveslice_mps::kernels::weight;
use waveslice_mps::particles::{Kind, Particles};
use waveslice_mps::scene::Scene;
use waveslice_mps::solver::Simulation;

/// PND of a hexagonal lattice of spacing `s` (in units of `l0`) with radius `re` (same unit).
fn hexagonal_n0(s: f64, re: f64) -> f64 {
    let reach = (re / s).ceil() as i64 + 1;
    let mut sum = 0.0;
    for i in -reach..=reach {
        for j in -reach..=reach {
            // Lattice vectors (s, 0) and (s/2, s √3/2).
            let x = s * (i as f64 + 0.5 * j as f64);
            let y = s * (3f64.sqrt() / 2.0) * j as f64;
            sum += weight(x.hypot(y), re);
        }
    }
    sum
}

fn rms_speed(ps: &Particles) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Water {
            sum += ps.velocity[i][0].powi(2) + ps.velocity[i][1].powi(2);
            n += 1;
        }
    }
    (sum / n.max(1) as f64).sqrt()
}

fn hexagonal(sim: &Simulation) -> Particles {
    let ps = sim.particles();
    let k = sim.kernels();
    let l0 = k.spacing;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut out = Particles::default();
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Water {
            let [x, y] = ps.position[i];
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        } else {
            out.push(ps.kind[i], ps.position[i], [0.0, 0.0]);
        }
    }
    // Spacing whose hexagonal PND equals the square n0, by bisection (the PND falls with s).
    let (re, n0) = (k.re_pnd / l0, k.n0_pnd);
    let (mut lo, mut hi) = (0.9, 1.3);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if hexagonal_n0(mid, re) > n0 { lo = mid } else { hi = mid }
    }
    let s = 0.5 * (lo + hi) * l0;
    let row = s * 3f64.sqrt() / 2.0;
    let mut y = y0;
    let mut r = 0;
    while y <= y1 + 1e-9 {
        let mut x = x0 + if r % 2 == 1 { 0.5 * s } else { 0.0 };
        while x <= x1 + 1e-9 {
            out.push(Kind::Water, [x, y], [0.0, 0.0]);
            x += s;
        }
        y += row;
        r += 1;
    }
    println!(
        "hexagonal spacing {:.4} l0 (row pitch {:.4} l0), {} water particles",
        s / l0,
        row / l0,
        out.count(|k| k == Kind::Water)
    );
    out
}

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| "scenes/hydrostatic.toml".into());
    let steps: u64 = args.next().map_or(Ok(2000), |s| s.parse())?;
    let every: u64 = args.next().map_or(Ok(250), |s| s.parse())?;
    let scene = Scene::from_toml_str(&std::fs::read_to_string(&path)?, &path)?;
    let mut square = Simulation::new(&scene);
    let mut hex = Simulation::new(&scene);
    let start = hexagonal(&hex);
    hex.restore(start, 0, Counters::default(), InflowState::default());
    println!("{path}: rms water speed, mm/s");
    println!("     t s   square  hexagonal");
    for step in 1..=steps {
        square.step()?;
        hex.step()?;
        if step % every == 0 {
            println!(
                "  {:6.3}  {:7.2}  {:9.2}",
                square.time(),
                1e3 * rms_speed(square.particles()),
                1e3 * rms_speed(hex.particles())
            );
        }
    }
    Ok(())
}
