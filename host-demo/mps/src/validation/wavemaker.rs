//! Validation of the regular piston wavemaker (`[wavemaker]` scenes) against Biesel's
//! transfer function ([`theory`]).
//!
//! [`measure`] runs the scene and records the surface elevation at probes
//! [`PROBE_DEPTHS`] depths from the paddle's rest face (past the evanescent modes, SPEC §2):
//! the highest water particle within ±0.75 `l0` of the probe's x, plus half a spacing (a
//! particle stands for the square around it), minus the depth. After a spin-up — the ramp,
//! the time the wave front needs to reach the farthest probe at the group speed, and one
//! period — the wave height is the mean over full periods of (max − min) of each period,
//! averaged over the probes. The window ends before the front reflected by the far wall
//! returns to the farthest probe (at the group speed) and before the run ends.

pub mod theory;

use std::f64::consts::TAU;

use crate::guards::SimError;
use crate::particles::Kind;
use crate::scene::{Scene, SceneError, Setup, SimulationParams, WavemakerSetup};
use crate::solver::Simulation;
use waveslice_range::RangeError;

/// Probe positions, in depths from the paddle's rest face.
pub const PROBE_DEPTHS: [f64; 3] = [2.0, 2.5, 3.0];

/// Half-width of a probe, in spacings.
pub const PROBE_HALF_WIDTH: f64 = 0.75;

/// One probe of a wavemaker run.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Distance from the paddle's rest face, m.
    pub x: f64,
    /// Wave height (max − min) of each full period of the window, m.
    pub heights: Vec<f64>,
    /// Mean of [`Probe::heights`], m.
    pub height: f64,
    /// Twice the amplitude of the first harmonic (the stroke's frequency) of the elevation
    /// over the window, m: equal to [`Probe::height`] for a clean linear wave, but blind to
    /// particle-scale noise, which raises max − min.
    pub harmonic_height: f64,
    /// Surface elevation `(t, η)` at every step, s and m (NaN where no water is in range).
    pub elevation: Vec<(f64, f64)>,
}

/// Outcome of a wavemaker run.
#[derive(Debug, Clone, PartialEq)]
pub struct WavemakerResult {
    /// `k h` of the stroke's period (linear dispersion).
    pub kh: f64,
    /// Wavenumber `k`, rad/m.
    pub wavenumber: f64,
    /// Wavelength `L = 2π/k`, m.
    pub wavelength: f64,
    /// Stroke period, s.
    pub period: f64,
    /// Full stroke `S`, m.
    pub stroke: f64,
    /// Biesel's wave height `H = S · H/S(kh)`, m.
    pub biesel_height: f64,
    /// Measured wave height, the mean of the probes' [`Probe::height`], m.
    pub measured_height: f64,
    /// Mean of the probes' [`Probe::harmonic_height`], m.
    pub harmonic_height: f64,
    /// `measured_height / biesel_height − 1`.
    pub relative_error: f64,
    /// Group speed, m/s.
    pub group_speed: f64,
    /// Start of the measurement window (end of the spin-up), s.
    pub window_start: f64,
    /// Full periods measured at every probe.
    pub periods: usize,
    /// When the front reflected by the far wall reaches the farthest probe, s.
    pub reflection_arrival: f64,
    /// The probes.
    pub probes: Vec<Probe>,
    /// Largest Courant number seen.
    pub max_courant: f64,
    /// Steps run (the scene's, or fewer when the window ended earlier).
    pub steps: usize,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Surface elevation at `x`: the highest water particle within ±[`PROBE_HALF_WIDTH`] `l0`,
/// plus half a spacing, minus the depth (NaN if no water is in range).
fn elevation(sim: &Simulation, x: f64, spacing: f64, depth: f64) -> f64 {
    let ps = sim.particles();
    let half = PROBE_HALF_WIDTH * spacing;
    let mut top = f64::NEG_INFINITY;
    for i in 0..ps.len() {
        let [px, py] = ps.position[i];
        if ps.kind[i] == Kind::Water && (px - x).abs() <= half {
            top = top.max(py);
        }
    }
    if top.is_finite() { top + 0.5 * spacing - depth } else { f64::NAN }
}

/// Mean over full periods of (max − min) within each period of `samples` from `start`.
fn period_heights(samples: &[(f64, f64)], start: f64, period: f64, periods: usize) -> Vec<f64> {
    (0..periods)
        .map(|n| {
            let (t0, t1) = (start + n as f64 * period, start + (n + 1) as f64 * period);
            let (lo, hi) = samples
                .iter()
                .filter(|(t, e)| *t >= t0 && *t < t1 && e.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, e)| (lo.min(e), hi.max(e)));
            hi - lo
        })
        .collect()
}

/// Twice the amplitude of the harmonic of angular frequency `omega` in the samples of
/// `[start, start + periods · 2π/ω)` (least squares on whole periods: `2 √(a² + b²)` with
/// `a, b = (2/N) Σ η (cos, sin)(ω t)`).
fn harmonic_height(samples: &[(f64, f64)], start: f64, omega: f64, periods: usize) -> f64 {
    let end = start + periods as f64 * TAU / omega;
    let (mut a, mut b, mut n) = (0.0, 0.0, 0usize);
    for &(t, e) in samples.iter().filter(|(t, e)| *t >= start && *t < end && e.is_finite()) {
        a += e * (omega * t).cos();
        b += e * (omega * t).sin();
        n += 1;
    }
    let scale = 2.0 / n.max(1) as f64;
    2.0 * (scale * a).hypot(scale * b)
}

/// Runs a `[wavemaker]` scene and measures the wave height at the probes (module doc).
///
/// The run stops once the window is over: `min(run end, reflection arrival)` less the
/// spin-up, rounded down to full periods.
///
/// # Errors
/// The scene is not a wavemaker, its steps or its tank leave no full period to measure
/// (`simulation.steps` or `wavemaker.tank_length` named), or a guard of the simulation fired.
pub fn measure(scene: &Scene) -> Result<WavemakerResult, SimError> {
    let Setup::Wavemaker(w) = &scene.setup else {
        return Err(SimError::Scene(SceneError::Setup { origin: scene.origin.clone(), found: 0 }));
    };
    let p = &scene.simulation;
    let (l0, h, g) = (p.spacing, w.depth, p.gravity);
    let k = theory::wavenumber(TAU / w.period, h, g);
    let kh = k * h;
    let cg = theory::group_speed(k, h, g);
    let biesel_height = w.stroke * theory::biesel_height_ratio(kh);
    let xs: Vec<f64> = PROBE_DEPTHS.iter().map(|d| d * h).collect();
    let farthest = xs.iter().fold(0.0_f64, |m, &x| m.max(x));
    let window_start = w.ramp_periods * w.period + farthest / cg + w.period;
    let reflection_arrival = (2.0 * w.tank_length - farthest) / cg;
    let run_end = p.steps as f64 * p.dt;
    let window_end = run_end.min(reflection_arrival);
    let periods = ((window_end - window_start) / w.period + 1e-9).floor().max(0.0) as usize;
    if periods == 0 {
        let window = Window { start: window_start, reflection_arrival, farthest, group_speed: cg };
        return Err(SimError::Scene(no_full_period(w, p, &window)));
    }
    let measured_until = window_start + periods as f64 * w.period;
    let steps = ((measured_until / p.dt).ceil() as usize + 1).min(p.steps);
    let started = std::time::Instant::now();
    let mut sim = Simulation::new(scene);
    let mut elevations: Vec<Vec<(f64, f64)>> =
        xs.iter().map(|&x| vec![(0.0, elevation(&sim, x, l0, h))]).collect();
    for _ in 0..steps {
        sim.step()?;
        let t = sim.time();
        for (series, &x) in elevations.iter_mut().zip(&xs) {
            series.push((t, elevation(&sim, x, l0, h)));
        }
    }
    let probes: Vec<Probe> = xs
        .iter()
        .zip(elevations)
        .map(|(&x, elevation)| {
            let heights = period_heights(&elevation, window_start, w.period, periods);
            let height = heights.iter().sum::<f64>() / heights.len() as f64;
            let harmonic_height = harmonic_height(&elevation, window_start, TAU / w.period, periods);
            Probe { x, heights, height, harmonic_height, elevation }
        })
        .collect();
    let mean = |f: fn(&Probe) -> f64| probes.iter().map(f).sum::<f64>() / probes.len() as f64;
    let measured_height = mean(|p| p.height);
    Ok(WavemakerResult {
        kh,
        wavenumber: k,
        wavelength: TAU / k,
        period: w.period,
        stroke: w.stroke,
        biesel_height,
        measured_height,
        harmonic_height: mean(|p| p.harmonic_height),
        relative_error: measured_height / biesel_height - 1.0,
        group_speed: cg,
        window_start,
        periods,
        reflection_arrival,
        probes,
        max_courant: sim.counters.max_courant,
        steps,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// Where the measurement window of a wavemaker run starts and what ends it.
struct Window {
    /// Start of the window, s (ramp, travel to the farthest probe, one period).
    start: f64,
    /// When the wave reflected at the far wall reaches the farthest probe, s.
    reflection_arrival: f64,
    /// The farthest probe from the piston, m.
    farthest: f64,
    /// Group speed, m/s.
    group_speed: f64,
}

/// The error of a run that leaves no full period to measure: the tank when the reflection
/// comes back first, else the number of steps.
fn no_full_period(w: &WavemakerSetup, p: &SimulationParams, window: &Window) -> SceneError {
    let Window { start: window_start, reflection_arrival, farthest, group_speed: cg } = *window;
    let need = window_start + w.period;
    if reflection_arrival < need {
        SceneError::OutOfRange(RangeError::new(
            "wavemaker.tank_length",
            w.tank_length,
            format!(
                "≥ {:.3} m for one period before the reflection returns to the probe at {farthest:.3} m \
                 (group speed {cg:.3} m/s, spin-up until {window_start:.3} s)",
                0.5 * (need * cg + farthest)
            ),
        ))
    } else {
        SceneError::OutOfRange(RangeError::new(
            "simulation.steps",
            p.steps,
            format!(
                "≥ {} to measure one period after the spin-up ({window_start:.3} s)",
                (need / p.dt).ceil()
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_heights_of_a_sampled_sine() {
        // η = 0.01 sin(2π t) sampled every ms: 0.02 per period, within the sampling error.
        let samples: Vec<(f64, f64)> =
            (0..5000).map(|i| f64::from(i) * 1e-3).map(|t| (t, 0.01 * (TAU * t).sin())).collect();
        let heights = period_heights(&samples, 1.0, 1.0, 3);
        assert_eq!(heights.len(), 3);
        for h in heights {
            assert!((h - 0.02).abs() < 1e-6, "{h}");
        }
        // A mean level and a second harmonic leave the first harmonic alone.
        let noisy: Vec<(f64, f64)> =
            samples.iter().map(|&(t, e)| (t, e + 0.003 + 0.002 * (2.0 * TAU * t).cos())).collect();
        assert!((harmonic_height(&noisy, 1.0, TAU, 3) - 0.02).abs() < 1e-9);
    }
}
