//! The hydrostatic tank: bottom pressure against `ρ g d`, height drift, and the rms speed of
//! water that should stay at rest.

use crate::guards::SimError;
use crate::particles::Kind;
use crate::scene::{Model, Scene, SceneError, Setup};
use crate::solver::Simulation;

/// The models whose still water `waveslice validate` compares (`waveslice::validate::run`,
/// in the CLI crate), in the order of its table and chart.
pub const STILL_WATER_MODELS: [Model; 2] = [Model::Classic, Model::Stabilised];

/// Samples of the rms water speed per hydrostatic run ([`HydrostaticResult::speed`]): enough
/// to show the growth and the level of spurious motion, for a pass over the particles every
/// `steps / 200` steps.
pub const SPEED_SAMPLES: usize = 200;

/// Time after which the still tank is judged, s: past the start-up (in the small tank the
/// classic model reaches its plateau by 0.4 s), so the figure measures motion that persists.
pub const SETTLE_TIME: f64 = 1.0;

/// Outcome of the hydrostatic case.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticResult {
    /// The MPS variant that ran (`simulation.model`).
    pub model: Model,
    /// Initial water depth `H`, m.
    pub depth: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Time-averaged pressure of the bottom row of water (second half of the run), Pa.
    pub bottom_pressure: f64,
    /// `ρ g d` at the bottom row's time-averaged depth, Pa.
    pub expected_pressure: f64,
    /// `bottom_pressure / expected_pressure − 1`.
    pub pressure_error: f64,
    /// Water height at the end (mean of the last tenth of the samples) / `H` − 1.
    pub height_drift: f64,
    /// Root-mean-square water speed over the second half of the run, m/s: 0 for water that
    /// is really still (the spurious motion of `docs/mps.md`, "Still water").
    pub rms_speed: f64,
    /// `(t, rms speed of the water particles)`, s and m/s, every `steps / SPEED_SAMPLES`
    /// steps from the first step on (the start, at rest, is 0 and left out).
    pub speed: Vec<(f64, f64)>,
    /// Largest sample of [`Self::speed`] at `t ≥ SETTLE_TIME`, m/s; None if the run ended
    /// before [`SETTLE_TIME`].
    pub max_rms_speed_after_1s: Option<f64>,
    /// Time-averaged `(depth, pressure)` per lattice row, m and Pa (second half of the run).
    pub profile: Vec<(f64, f64)>,
    /// `(t, height)` samples, s and m.
    pub height: Vec<(f64, f64)>,
    /// The guard that stopped the run early, if any (the figures then cover what ran).
    pub stopped: Option<String>,
}

/// Height of the free surface: the top water particle of every lattice-column bin, averaged
/// over the bins, plus half a spacing (a particle stands for the square around it). Using the
/// topmost particle rather than eq. (4)'s surface class keeps the estimate free of the
/// second-row particles that the class picks up once the lattice is disordered.
fn surface_height(sim: &Simulation, width: f64, spacing: f64) -> f64 {
    let bins = (width / spacing).round().max(1.0) as usize;
    let mut top = vec![f64::NEG_INFINITY; bins];
    let ps = sim.particles();
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Water {
            let [x, y] = ps.position[i];
            let b = ((x / spacing).floor().max(0.0) as usize).min(bins - 1);
            top[b] = top[b].max(y);
        }
    }
    let filled: Vec<f64> = top.into_iter().filter(|y| y.is_finite()).collect();
    filled.iter().sum::<f64>() / filled.len().max(1) as f64 + 0.5 * spacing
}

/// Root-mean-square speed of the water particles, m/s (0 without water).
fn water_rms_speed(sim: &Simulation) -> f64 {
    let ps = sim.particles();
    let (mut sum, mut n) = (0.0, 0usize);
    for i in 0..ps.len() {
        if ps.kind[i] == Kind::Water {
            let [vx, vy] = ps.velocity[i];
            sum += vx * vx + vy * vy;
            n += 1;
        }
    }
    (sum / n.max(1) as f64).sqrt()
}

/// Runs a hydrostatic scene with the scene's `simulation.model` and measures bottom
/// pressure, profile, height drift and the rms water speed against time. A guard that fires
/// ends the run early and is recorded in [`HydrostaticResult::stopped`].
///
/// # Errors
/// The scene is not a hydrostatic one.
pub fn hydrostatic(scene: &Scene) -> Result<HydrostaticResult, SimError> {
    let Setup::Hydrostatic(setup) = &scene.setup else {
        return Err(SimError::Scene(SceneError::Setup { origin: scene.origin.clone(), found: 0 }));
    };
    let p = &scene.simulation;
    let (l0, depth) = (p.spacing, setup.depth);
    let mut sim = Simulation::new(scene);
    let rows = (depth / l0).round() as usize;
    let mut sums = vec![(0.0, 0.0, 0usize); rows + 2];
    let mut height = vec![(0.0, surface_height(&sim, setup.width, l0))];
    let half = p.steps / 2;
    let speed_every = p.steps.div_ceil(SPEED_SAMPLES).max(1);
    let mut speed = Vec::with_capacity(SPEED_SAMPLES + 1);
    let (mut speed2, mut speed_samples) = (0.0, 0usize);
    let mut stopped = None;
    for step in 1..=p.steps {
        if let Err(e) = sim.step() {
            stopped = Some(e.to_string());
            break;
        }
        if step > half {
            let ps = sim.particles();
            for i in 0..ps.len() {
                if ps.kind[i] == Kind::Water {
                    let [vx, vy] = ps.velocity[i];
                    speed2 += vx * vx + vy * vy;
                    speed_samples += 1;
                    let y = ps.position[i][1];
                    let row = ((y / l0).floor().max(0.0) as usize).min(rows + 1);
                    sums[row].0 += ps.pressure[i];
                    sums[row].1 += y;
                    sums[row].2 += 1;
                }
            }
        }
        if step == 1 || step % speed_every == 0 {
            speed.push((sim.time(), water_rms_speed(&sim)));
        }
        if step % p.stride == 0 {
            height.push((sim.time(), surface_height(&sim, setup.width, l0)));
        }
    }
    let profile: Vec<(f64, f64)> =
        sums.iter().filter(|s| s.2 > 0).map(|s| (depth - s.1 / s.2 as f64, s.0 / s.2 as f64)).collect();
    let (bottom_depth, bottom_pressure) = profile.first().copied().unwrap_or((depth, 0.0));
    let expected_pressure = p.density * p.gravity * bottom_depth;
    let tail = (height.len() / 10).max(1);
    let end_height = height[height.len() - tail..].iter().map(|h| h.1).sum::<f64>() / tail as f64;
    let max_rms_speed_after_1s = speed
        .iter()
        // Half a step of slack: the clock is a sum of Δt and may land just short of 1 s.
        .filter(|(t, _)| *t >= SETTLE_TIME - 0.5 * p.dt)
        .map(|s| s.1)
        .reduce(f64::max);
    Ok(HydrostaticResult {
        model: p.model,
        depth,
        duration: sim.time(),
        bottom_pressure,
        expected_pressure,
        pressure_error: bottom_pressure / expected_pressure - 1.0,
        height_drift: end_height / height[0].1 - 1.0,
        rms_speed: (speed2 / speed_samples.max(1) as f64).sqrt(),
        speed,
        max_rms_speed_after_1s,
        profile,
        height,
        stopped,
    })
}
