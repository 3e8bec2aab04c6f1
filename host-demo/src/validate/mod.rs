//! Validation of the MPS simulator against still water and the dam-break experiment.
//!
//! - **Hydrostatic tank**: the time-averaged pressure of the bottom row must approach
//!   `ρ g d` at its depth `d`, and the water height must not drift.
//!   The rms speed of the water is recorded against time for both models
//!   ([`STILL_WATER_MODELS`]): water at rest must stay at rest.
//! - **Dam break**: the surge front `Z = z/a` against `T = t √(2g/a)`
//!   (`data/dam_break_surge_front.csv`), compared as SPEC §2 "Dam-break comparison" says:
//!   with Koshizuka & Oka's (1996) own MPS curve without a time shift; with Martin & Moyce
//!   (1952, `n² = 2`, `a = 2.25 in`) after one fitted time shift ΔT, since their times have
//!   no true zero; and by the late front speed dZ/dT.
//! - **Stability**: the dam break past the Courant limit, showing the energy it silently loses.
//!
//! [`run`] does all three, prints a table and writes PNG charts.

pub mod charts;
pub mod wavemaker;

use std::fmt;
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use crate::mps::guards::SimError;
use crate::mps::particles::Kind;
use crate::mps::scene::{Model, Scene, SceneError, Setup};
use crate::mps::solver::Simulation;

/// The reference data file, with its source lines.
pub const SURGE_FRONT_CSV: &str = include_str!("../../data/dam_break_surge_front.csv");

/// Scene files used by [`run`], embedded so the binary validates from any directory.
pub mod scenes {
    /// `scenes/hydrostatic.toml`.
    pub const HYDROSTATIC: &str = include_str!("../../../scenes/hydrostatic.toml");
    /// `scenes/hydrostatic-small.toml`.
    pub const HYDROSTATIC_SMALL: &str = include_str!("../../../scenes/hydrostatic-small.toml");
    /// `scenes/dam-break.toml`.
    pub const DAM_BREAK: &str = include_str!("../../../scenes/dam-break.toml");
    /// `scenes/dam-break-small.toml`.
    pub const DAM_BREAK_SMALL: &str = include_str!("../../../scenes/dam-break-small.toml");
}

/// One series of the reference file.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Series name (`mm1952_a2.25in`, `ko1996_exp`, `ko1996_mps`, …).
    pub name: String,
    /// `(T, Z)` points in file order.
    pub points: Vec<(f64, f64)>,
}

/// Parses the reference CSV (`#` comment lines, header `series,T,Z`).
#[must_use]
pub fn reference_series() -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for line in SURGE_FRONT_CSV.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("series") {
            continue;
        }
        let mut parts = line.split(',');
        let (Some(name), Some(t), Some(z)) = (parts.next(), parts.next(), parts.next()) else {
            continue;
        };
        let (Ok(t), Ok(z)) = (t.trim().parse::<f64>(), z.trim().parse::<f64>()) else {
            continue;
        };
        match out.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push((t, z)),
            None => out.push(Series { name: name.to_string(), points: vec![(t, z)] }),
        }
    }
    out
}

/// The named reference series (empty if absent).
#[must_use]
pub fn series(name: &str) -> Vec<(f64, f64)> {
    reference_series().into_iter().find(|s| s.name == name).map(|s| s.points).unwrap_or_default()
}

/// Linear interpolation of `(x, y)` points sorted by x; None outside their range.
#[must_use]
pub fn interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let k = points.windows(2).position(|w| w[0].0 <= x && x <= w[1].0)?;
    let ((x0, y0), (x1, y1)) = (points[k], points[k + 1]);
    Some(if x1 > x0 { y0 + (y1 - y0) * (x - x0) / (x1 - x0) } else { y0 })
}

/// The models whose still water [`run`] compares, in the order of the table and the chart.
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

/// Window of `T` over which the front is compared with Koshizuka & Oka's MPS curve (SPEC §2).
pub const MPS_WINDOW: RangeInclusive<f64> = 0.4..=2.9;

/// Window of the experiment's `T` over which the front is compared with Martin & Moyce.
pub const EXPERIMENT_WINDOW: RangeInclusive<f64> = 0.8..=2.8;

/// Range of the time shift ΔT fitted against Martin & Moyce (SPEC §2): their records have
/// no true zero and their gate lags, so the experiment may run up to 0.3 behind.
pub const SHIFT_RANGE: RangeInclusive<f64> = 0.0..=0.3;

/// Grid step of the ΔT fit: finer than the front's own resolution (a frame of the small dam
/// break is 0.02 in `T`), so the grid does not limit the fit.
pub const SHIFT_STEP: f64 = 0.005;

/// Window of `T` of the late front speed: past the collapse, where the front runs at about
/// a constant speed, and before the far wall (T ≈ 3 in the K&O tank).
pub const SPEED_WINDOW: RangeInclusive<f64> = 1.5..=2.8;

/// How far a simulated curve lies from a reference one, from [`deviation`] or
/// [`fit_time_shift`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// The time shift ΔT: the reference at `T` was compared with the simulation at `T − ΔT`
    /// (the simulation drawn at `T + ΔT`).
    pub shift: f64,
    /// Largest `|Z_sim/Z_ref − 1|` over the compared points.
    pub max: f64,
    /// Mean signed `Z_sim/Z_ref − 1` (positive: the simulation leads).
    pub mean: f64,
    /// Reference points compared.
    pub points: usize,
    /// Reference points in the window; those the simulation does not cover at `T − ΔT` are
    /// not compared, so `points < window_points` says the comparison is partial.
    pub window_points: usize,
}

/// Relative deviation of `sim` from `reference` at the reference points with `T` in `window`,
/// the reference at `T` against the simulation at `T − shift` (linear interpolation). Points
/// where the simulation has no data are skipped, never extrapolated; None if none is left.
/// Comparing at the reference's own points means a reference is never extrapolated either:
/// only the part of the window where it has data counts.
#[must_use]
pub fn deviation(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
    shift: f64,
) -> Option<Deviation> {
    let (mut max, mut sum, mut points, mut window_points) = (0.0f64, 0.0, 0usize, 0usize);
    for &(t, z) in reference.iter().filter(|(t, _)| window.contains(t)) {
        window_points += 1;
        if let Some(zs) = interpolate(sim, t - shift) {
            let e = zs / z - 1.0;
            max = max.max(e.abs());
            sum += e;
            points += 1;
        }
    }
    (points > 0).then(|| Deviation { shift, max, mean: sum / points as f64, points, window_points })
}

/// Fits one time shift ΔT in `shifts` on a grid of `step`: the ΔT that minimises the largest
/// relative deviation [`deviation`] over `window` (the first such ΔT on ties). Only shifts at
/// which the simulation covers as many reference points as the best-covered shift take part,
/// so that no shift wins by moving a bad point out of the data. None if no shift compares
/// anything (or `step` is not positive).
#[must_use]
pub fn fit_time_shift(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
    shifts: RangeInclusive<f64>,
    step: f64,
) -> Option<Deviation> {
    if !step.is_finite() || step <= 0.0 || shifts.is_empty() {
        return None;
    }
    // Shifts from an integer index, so the grid has no accumulated rounding and ends on
    // the range's upper bound when the range is a whole number of steps.
    let n = ((shifts.end() - shifts.start()) / step + 1e-9).floor() as usize;
    let fits: Vec<Deviation> = (0..=n)
        .filter_map(|k| deviation(sim, reference, window.clone(), shifts.start() + k as f64 * step))
        .collect();
    let covered = fits.iter().map(|d| d.points).max()?;
    fits.into_iter().filter(|d| d.points == covered).reduce(|best, d| if d.max < best.max { d } else { best })
}

/// Late front speed dZ/dT: the least-squares slope of the points with `T` in `window` (only
/// those; nothing is extrapolated to the window's ends). None with fewer than two points or
/// all at one `T`.
#[must_use]
pub fn front_speed(points: &[(f64, f64)], window: RangeInclusive<f64>) -> Option<f64> {
    let inside: Vec<(f64, f64)> = points.iter().copied().filter(|(t, _)| window.contains(t)).collect();
    if inside.len() < 2 {
        return None;
    }
    let n = inside.len() as f64;
    let mean_t = inside.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_z = inside.iter().map(|p| p.1).sum::<f64>() / n;
    let stt: f64 = inside.iter().map(|p| (p.0 - mean_t).powi(2)).sum();
    let stz: f64 = inside.iter().map(|p| (p.0 - mean_t) * (p.1 - mean_z)).sum();
    (stt > 0.0).then(|| stz / stt)
}

/// Outcome of a dam-break run.
#[derive(Debug, Clone, PartialEq)]
pub struct DamBreakResult {
    /// Column width `a`, m.
    pub a: f64,
    /// Surge front `(T, Z)` at every stored frame.
    pub front: Vec<(f64, f64)>,
    /// `(T, E/E0)`: water energy (kinetic + potential) relative to the start.
    pub energy: Vec<(f64, f64)>,
    /// Against Koshizuka & Oka's own MPS curve (`ko1996_mps`), no time shift, over
    /// [`MPS_WINDOW`]; None if the run covers none of it.
    pub vs_mps: Option<Deviation>,
    /// Against Martin & Moyce (`mm1952_a2.25in`, a = 2.25 in) after the fitted time shift
    /// ([`fit_time_shift`] over [`EXPERIMENT_WINDOW`], ΔT in [`SHIFT_RANGE`] by
    /// [`SHIFT_STEP`]); `Deviation::shift` is ΔT.
    pub vs_experiment: Option<Deviation>,
    /// Against Martin & Moyce without a shift, over [`EXPERIMENT_WINDOW`]: the absolute-time
    /// lead, which earlier figures in `docs/mps.md` quote.
    pub vs_experiment_unshifted: Option<Deviation>,
    /// Simulated late front speed dZ/dT over [`SPEED_WINDOW`] ([`front_speed`]); None if the
    /// run did not get through the window.
    pub front_speed: Option<f64>,
    /// Martin & Moyce's front speed over [`SPEED_WINDOW`] of their `T`.
    pub experiment_front_speed: Option<f64>,
    /// `front_speed / experiment_front_speed − 1`.
    pub front_speed_error: Option<f64>,
    /// Nominal Courant number `2√(g·2a) Δt / l0`.
    pub nominal_courant: f64,
    /// Largest Courant number seen.
    pub max_courant: f64,
    /// Times the collision model fired.
    pub collisions: u64,
    /// Water particles found outside the walls (summed over steps).
    pub escapes: u64,
    /// The error that stopped the run early, if any (stability study).
    pub stopped: Option<String>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Surge front of one frame: the largest x of its surface particles (splash droplets ahead of
/// the front are not the front) plus half a spacing, since a particle stands for the square
/// around it (so the front starts at exactly `Z = 1`), m.
#[must_use]
pub fn front_position(frame: &crate::frames::SurfaceFrame, spacing: f64) -> f64 {
    frame.surface.iter().fold(0.0, |m: f64, p| m.max(p[0])) + 0.5 * spacing
}

/// Runs a dam-break scene and measures the front and the energy. With `keep_going` a guard
/// that fires ends the run early and is recorded in [`DamBreakResult::stopped`] instead of
/// being returned (for the stability study).
///
/// # Errors
/// A guard of the simulation (when `keep_going` is false).
pub fn dam_break(scene: &Scene, keep_going: bool) -> Result<DamBreakResult, SimError> {
    let Setup::DamBreak(setup) = &scene.setup else {
        return Err(SimError::Scene(SceneError::Setup { origin: scene.origin.clone(), found: 0 }));
    };
    let p = &scene.simulation;
    let a = setup.a;
    let height = setup.height.unwrap_or(2.0 * a);
    let t_scale = (2.0 * p.gravity / a).sqrt();
    let started = std::time::Instant::now();
    let mut sim = Simulation::new(scene);
    let e0 = {
        let (k, u) = sim.energy();
        k + u
    };
    let mut front = vec![(0.0, front_position(&sim.frame(), p.spacing) / a)];
    let mut energy = vec![(0.0, 1.0)];
    let mut stopped = None;
    for step in 1..=p.steps {
        if let Err(e) = sim.step() {
            if keep_going {
                stopped = Some(e.to_string());
                break;
            }
            return Err(e);
        }
        if step % p.stride == 0 {
            let t = sim.time() * t_scale;
            front.push((t, front_position(&sim.frame(), p.spacing) / a));
            let (k, u) = sim.energy();
            energy.push((t, (k + u) / e0));
        }
    }
    let experiment = series("mm1952_a2.25in");
    // A run that stopped inside the speed window would give the slope of its last few frames,
    // not the late front speed: only a run through the whole window has one.
    let through_window = front.last().is_some_and(|p| p.0 >= *SPEED_WINDOW.end());
    let front_speed_sim = front_speed(&front, SPEED_WINDOW).filter(|_| through_window);
    let experiment_front_speed = front_speed(&experiment, SPEED_WINDOW);
    Ok(DamBreakResult {
        a,
        vs_mps: deviation(&front, &series("ko1996_mps"), MPS_WINDOW, 0.0),
        vs_experiment: fit_time_shift(&front, &experiment, EXPERIMENT_WINDOW, SHIFT_RANGE, SHIFT_STEP),
        vs_experiment_unshifted: deviation(&front, &experiment, EXPERIMENT_WINDOW, 0.0),
        front_speed: front_speed_sim,
        experiment_front_speed,
        front_speed_error: front_speed_sim.zip(experiment_front_speed).map(|(s, e)| s / e - 1.0),
        front,
        energy,
        nominal_courant: 2.0 * (p.gravity * height).sqrt() * p.dt / p.spacing,
        max_courant: sim.counters.max_courant,
        collisions: sim.counters.collisions,
        escapes: sim.counters.escapes,
        stopped,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// One run of the stability study.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityPoint {
    /// Δt, s.
    pub dt: f64,
    /// The dam-break result at that Δt.
    pub result: DamBreakResult,
}

/// Nominal Courant numbers of the stability study.
pub const STABILITY_COURANT: [f64; 7] = [0.1, 0.2, 0.3, 0.4, 0.6, 1.0, 2.0];

/// The small dam break at each of [`STABILITY_COURANT`] (guard raised out of the way),
/// run to the same simulated time.
///
/// # Errors
/// A scene error.
pub fn stability_study(base: &Scene) -> Result<Vec<StabilityPoint>, SimError> {
    let Setup::DamBreak(setup) = &base.setup else {
        return Err(SimError::Scene(SceneError::Setup { origin: base.origin.clone(), found: 0 }));
    };
    let p = &base.simulation;
    let height = setup.height.unwrap_or(2.0 * setup.a);
    let speed = 2.0 * (p.gravity * height).sqrt();
    let duration = p.steps as f64 * p.dt;
    let frame_dt = p.stride as f64 * p.dt;
    let mut out = Vec::new();
    for c in STABILITY_COURANT {
        let mut scene = base.clone();
        let s = &mut scene.simulation;
        s.dt = c * s.spacing / speed;
        s.steps = (duration / s.dt).ceil() as usize;
        s.stride = ((frame_dt / s.dt).round() as usize).max(1);
        s.courant_limit = 10.0;
        // Each run must take the Δt it is given: sub-steps would hide what the study shows.
        s.max_substeps = 1;
        let result = dam_break(&scene, true)?;
        out.push(StabilityPoint { dt: scene.simulation.dt, result });
    }
    Ok(out)
}

/// Everything [`run`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    /// Hydrostatic case, one run per model of [`STILL_WATER_MODELS`], in that order.
    pub hydrostatic: Vec<HydrostaticResult>,
    /// Dam break.
    pub dam_break: DamBreakResult,
    /// Stability study.
    pub stability: Vec<StabilityPoint>,
    /// Charts written.
    pub charts: Vec<PathBuf>,
}

/// `value` as a signed percentage with `decimals`, or `—` when it was not measured.
fn percent(value: Option<f64>, decimals: usize) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{:+.*} %", decimals, 100.0 * v))
}

/// The window as `[a, b]` for the table.
fn window_text(w: &RangeInclusive<f64>) -> String {
    format!("[{}, {}]", w.start(), w.end())
}

/// The point-by-point rows of one front comparison: the reference at `T` against the
/// simulation at `T − shift`.
fn comparison_rows(
    f: &mut fmt::Formatter<'_>,
    front: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: &RangeInclusive<f64>,
    shift: f64,
) -> fmt::Result {
    for &(t, z) in reference.iter().filter(|(t, _)| window.contains(t)) {
        match interpolate(front, t - shift) {
            Some(zs) => writeln!(
                f,
                "  T = {t:5.3}                Z = {zs:6.3}      Z = {z:6.3}      {:>+7.2} %",
                100.0 * (zs / z - 1.0)
            )?,
            None => writeln!(f, "  T = {t:5.3}                (not simulated)  Z = {z:6.3}")?,
        }
    }
    Ok(())
}

impl fmt::Display for ValidationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = &self.dam_break;
        writeln!(f, "case                      measured        reference       deviation")?;
        for h in &self.hydrostatic {
            let model = h.model.name();
            writeln!(f, "still tank, {model} model (H = {} m, {:.2} s)", h.depth, h.duration)?;
            writeln!(
                f,
                "  bottom p              {:>10.1} Pa   {:>10.1} Pa   {:>+7.2} %",
                h.bottom_pressure,
                h.expected_pressure,
                100.0 * h.pressure_error
            )?;
            writeln!(
                f,
                "  height drift                                            {:>+7.3} %",
                100.0 * h.height_drift
            )?;
            writeln!(
                f,
                // Two decimals: calm water moves at hundredths of a mm/s.
                "  rms speed, 2nd half   {:>10.2} mm/s        0.0 mm/s   (spurious motion)",
                1e3 * h.rms_speed
            )?;
            match h.max_rms_speed_after_1s {
                Some(v) => {
                    writeln!(f, "  max rms after {SETTLE_TIME} s     {:>10.2} mm/s        0.0 mm/s", 1e3 * v)?
                }
                None => writeln!(
                    f,
                    "  max rms after {SETTLE_TIME} s     — (the run ended before {SETTLE_TIME} s)"
                )?,
            }
            if let Some(e) = &h.stopped {
                writeln!(f, "  STOPPED: {e}")?;
            }
        }
        let reached = d.front.last().map_or(0.0, |p| p.0);
        if let Some(e) = &d.stopped {
            writeln!(f, "dam-break run STOPPED at T = {reached:.3}: {e}")?;
        }
        match d.vs_mps {
            Some(m) => writeln!(
                f,
                "dam-break front vs Koshizuka & Oka 1996's MPS (ko1996_mps), no time shift: \
                 max |dev| {:.1} % (mean {:+.1} %) over T in {}, {} of {} points",
                100.0 * m.max,
                100.0 * m.mean,
                window_text(&MPS_WINDOW),
                m.points,
                m.window_points
            )?,
            None => writeln!(
                f,
                "dam-break front vs Koshizuka & Oka 1996's MPS: not simulated over T in {}",
                window_text(&MPS_WINDOW)
            )?,
        }
        comparison_rows(f, &d.front, &series("ko1996_mps"), &MPS_WINDOW, 0.0)?;
        match (d.vs_experiment, d.vs_experiment_unshifted) {
            (Some(e), unshifted) => {
                writeln!(
                    f,
                    "dam-break front vs Martin & Moyce 1952 (a = 2.25 in) after the fitted shift \
                     ΔT = {:.3}{} (ΔT in {} by {}): max |dev| {:.1} % (mean {:+.1} %) over T in {}, \
                     {} of {} points; without the shift {}",
                    e.shift,
                    // A fit on the bound says the best shift lies outside the allowed range.
                    if (e.shift - SHIFT_RANGE.end()).abs() < 0.5 * SHIFT_STEP {
                        ", at the range's end"
                    } else {
                        ""
                    },
                    window_text(&SHIFT_RANGE),
                    SHIFT_STEP,
                    100.0 * e.max,
                    100.0 * e.mean,
                    window_text(&EXPERIMENT_WINDOW),
                    e.points,
                    e.window_points,
                    unshifted.map_or_else(
                        || "—".to_string(),
                        |u| format!("{:.1} % (mean {:+.1} %)", 100.0 * u.max, 100.0 * u.mean)
                    )
                )?;
                writeln!(f, "  (experiment at T against the simulation at T − ΔT)")?;
                comparison_rows(f, &d.front, &series("mm1952_a2.25in"), &EXPERIMENT_WINDOW, e.shift)?;
            }
            (None, _) => writeln!(
                f,
                "dam-break front vs Martin & Moyce 1952: not simulated over T in {}",
                window_text(&EXPERIMENT_WINDOW)
            )?,
        }
        let speed = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| format!("{v:.3}"));
        writeln!(
            f,
            "dam-break front speed dZ/dT, T in {}  {:>10}      {:>10} (M&M)  {:>9}{}",
            window_text(&SPEED_WINDOW),
            speed(d.front_speed),
            speed(d.experiment_front_speed),
            percent(d.front_speed_error, 1),
            if d.front_speed.is_none() {
                format!("  (the run ended at T = {reached:.3})")
            } else {
                String::new()
            }
        )?;
        writeln!(
            f,
            "stability (small dam break): Courant  E/E0 at end  ΔT     dev vs M&M after ΔT (points)  stopped"
        )?;
        for s in &self.stability {
            let r = &s.result;
            writeln!(
                f,
                "  nominal {:>4.1} (max {:>5.2})   {:>6.3}      {:>5}  {:>9} ({:>5})            {}",
                r.nominal_courant,
                r.max_courant,
                r.energy.last().map_or(f64::NAN, |e| e.1),
                r.vs_experiment.map_or_else(|| "—".to_string(), |e| format!("{:.3}", e.shift)),
                r.vs_experiment.map_or_else(|| "—".to_string(), |e| format!("{:.1} %", 100.0 * e.max)),
                r.vs_experiment
                    .map_or_else(|| "0".to_string(), |e| format!("{}/{}", e.points, e.window_points)),
                r.stopped.as_deref().unwrap_or("no")
            )?;
        }
        for c in &self.charts {
            writeln!(f, "chart: {}", c.display())?;
        }
        Ok(())
    }
}

/// Why validation could not finish.
#[derive(Debug)]
pub enum ValidateError {
    /// A bundled scene failed to load.
    Scene(SceneError),
    /// A simulation stopped.
    Simulation(SimError),
    /// A chart could not be drawn or written.
    Chart {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl fmt::Display for ValidateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValidateError::Scene(e) => write!(f, "{e}"),
            ValidateError::Simulation(e) => write!(f, "{e}"),
            ValidateError::Chart { path, message } => {
                write!(f, "chart {}: {message}", path.display())
            }
        }
    }
}

impl std::error::Error for ValidateError {}

impl From<SimError> for ValidateError {
    fn from(e: SimError) -> Self {
        ValidateError::Simulation(e)
    }
}

impl From<SceneError> for ValidateError {
    fn from(e: SceneError) -> Self {
        ValidateError::Scene(e)
    }
}

/// Runs the hydrostatic case once per model of [`STILL_WATER_MODELS`] (the scene's
/// `simulation.model` overridden), the dam break and the stability study (the `-small`
/// scenes when `small`, the paper-sized ones otherwise; the stability study always uses the
/// small dam break), prints the table to stdout and writes the charts into `out_dir`:
/// `surge_front.png`, `hydrostatic_profile.png` (the stabilised run), `stability.png` and
/// `still_water_speed.png` (both models).
///
/// # Errors
/// [`ValidateError`].
pub fn run(out_dir: &Path, small: bool) -> Result<ValidationReport, ValidateError> {
    let (h_text, d_text) = if small {
        (scenes::HYDROSTATIC_SMALL, scenes::DAM_BREAK_SMALL)
    } else {
        (scenes::HYDROSTATIC, scenes::DAM_BREAK)
    };
    let h_scene = Scene::from_toml_str(h_text, "hydrostatic scene")?;
    let d_scene = Scene::from_toml_str(d_text, "dam-break scene")?;
    let small_dam = Scene::from_toml_str(scenes::DAM_BREAK_SMALL, "scenes/dam-break-small.toml")?;
    let hydrostatic = STILL_WATER_MODELS
        .iter()
        .map(|&model| {
            let mut scene = h_scene.clone();
            scene.simulation.model = model;
            self::hydrostatic(&scene)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let dam_break = dam_break(&d_scene, true)?;
    let stability = stability_study(&small_dam)?;
    std::fs::create_dir_all(out_dir)
        .map_err(|e| ValidateError::Chart { path: out_dir.to_path_buf(), message: e.to_string() })?;
    let profiled = hydrostatic.iter().find(|h| h.model == Model::Stabilised).unwrap_or(&hydrostatic[0]);
    let charts = vec![
        charts::surge_front(&out_dir.join("surge_front.png"), &dam_break)?,
        charts::hydrostatic_profile(&out_dir.join("hydrostatic_profile.png"), profiled, &h_scene)?,
        charts::stability(&out_dir.join("stability.png"), &stability)?,
        charts::still_water_speed(&out_dir.join("still_water_speed.png"), &hydrostatic)?,
    ];
    let report = ValidationReport { hydrostatic, dam_break, stability, charts };
    println!("{report}");
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth, accelerating front like the dam break's, `Z(T)`.
    fn curve(t: f64) -> f64 {
        1.0 + 0.2 * t + 0.3 * t * t
    }

    /// `(T, curve(T + lead))` every 0.01 from 0 to `end`: a simulation that runs `lead` ahead.
    fn simulated(lead: f64, end: f64) -> Vec<(f64, f64)> {
        let n = (end / 0.01).round() as usize;
        (0..=n).map(|k| k as f64 * 0.01).map(|t| (t, curve(t + lead))).collect()
    }

    /// Reference points at `ts`.
    fn reference(ts: &[f64]) -> Vec<(f64, f64)> {
        ts.iter().map(|&t| (t, curve(t))).collect()
    }

    #[test]
    fn fit_time_shift_recovers_a_known_shift() {
        let r = reference(&[0.83, 1.22, 1.6, 2.0, 2.55]);
        for lead in [0.0, 0.137, 0.2, 0.3] {
            let sim = simulated(lead, 3.0);
            let fit = fit_time_shift(&sim, &r, 0.8..=2.8, 0.0..=0.3, 0.005).expect("fits");
            assert!((fit.shift - lead).abs() <= 0.005, "lead {lead}: fitted {}", fit.shift);
            assert_eq!((fit.points, fit.window_points), (5, 5));
            // Within the grid step, the deviation left is what half a step of time makes.
            assert!(fit.max < 0.005, "lead {lead}: {} left", fit.max);
        }
        // The unshifted comparison sees the lead: the fit is not trivially 0.
        let unshifted = deviation(&simulated(0.137, 3.0), &r, 0.8..=2.8, 0.0).expect("compares");
        assert!(unshifted.max > 0.03 && unshifted.mean > 0.0, "{unshifted:?}");
    }

    #[test]
    fn fit_time_shift_stays_in_its_range() {
        // A lead of 0.5 is outside [0, 0.3]: the fit stops at the bound, and says how far off
        // the curves remain.
        let r = reference(&[0.83, 1.22, 2.0, 2.55]);
        let fit = fit_time_shift(&simulated(0.5, 3.0), &r, 0.8..=2.8, 0.0..=0.3, 0.005).expect("fits");
        assert!((fit.shift - 0.3).abs() < 1e-12, "{fit:?}");
        assert!(fit.max > 0.03, "{fit:?}");
        assert_eq!(fit_time_shift(&simulated(0.0, 3.0), &r, 0.8..=2.8, 0.0..=0.3, 0.0), None);
    }

    #[test]
    fn deviation_skips_reference_points_the_simulation_does_not_cover() {
        // The simulation ends at T = 2; a reference point at 2.5 far off the curve must not
        // be compared against an extrapolated simulation.
        let sim = simulated(0.0, 2.0);
        let mut r = reference(&[0.5, 1.0, 1.5]);
        r.push((2.5, 100.0));
        let d = deviation(&sim, &r, 0.0..=10.0, 0.0).expect("compares");
        assert_eq!((d.points, d.window_points), (3, 4));
        assert!(d.max < 1e-3, "{d:?}");
        // Points outside the window do not count either, and nothing left is None.
        assert_eq!(deviation(&sim, &r, 0.6..=0.9, 0.0), None);
        assert_eq!(deviation(&sim, &r, 2.2..=3.0, 0.0), None);
    }

    #[test]
    fn fit_time_shift_does_not_win_by_dropping_a_point() {
        // The simulation starts at T = 1 and matches the reference unshifted, except that the
        // reference point at T = 1.05 is 20 % off. Shifts above 0.05 move that point out of the
        // simulation's data; such a fit would look better but compares less.
        let sim: Vec<(f64, f64)> = (100..=300).map(|k| k as f64 * 0.01).map(|t| (t, curve(t))).collect();
        let mut r = reference(&[1.05, 1.5, 2.0, 2.5]);
        r[0].1 *= 1.2;
        let fit = fit_time_shift(&sim, &r, 0.8..=2.8, 0.0..=0.3, 0.005).expect("fits");
        assert_eq!((fit.points, fit.window_points), (4, 4), "{fit:?}");
        assert!(fit.shift <= 0.05 + 1e-12, "{fit:?}");
    }

    #[test]
    fn front_speed_recovers_a_slope_inside_its_window_only() {
        // A line of slope 1.37 inside [1.5, 2.8], anything else outside it.
        let points: Vec<(f64, f64)> = (0..=300)
            .map(|k| k as f64 * 0.01)
            .map(|t| {
                let z = if (1.5..=2.8).contains(&t) { 0.2 + 1.37 * t } else { 50.0 - t * t };
                (t, z)
            })
            .collect();
        let slope = front_speed(&points, 1.5..=2.8).expect("enough points");
        assert!((slope - 1.37).abs() < 1e-9, "{slope}");
        // Two points give their secant; one point, or none, is no speed.
        assert!((front_speed(&[(2.0, 2.292), (2.5, 2.995)], 1.5..=2.8).expect("two") - 1.406).abs() < 1e-9);
        assert_eq!(front_speed(&[(2.0, 2.292), (3.0, 4.0)], 1.5..=2.8), None);
        assert_eq!(front_speed(&points, 3.5..=4.0), None);
        assert_eq!(front_speed(&[(2.0, 1.0), (2.0, 2.0)], 1.5..=2.8), None);
    }

    #[test]
    fn reference_file_separates_ko_experiment_and_mps() {
        let names: Vec<String> = reference_series().into_iter().map(|s| s.name).collect();
        assert_eq!(names, ["mm1952_a1.125in", "mm1952_a2.25in", "ko1996_exp", "ko1996_mps"]);
        let (exp, mps) = (series("ko1996_exp"), series("ko1996_mps"));
        assert_eq!((exp.len(), mps.len()), (9, 18));
        // The MPS curve leads the experiment points (the reason they must not be confused).
        let at = interpolate(&mps, 1.537).expect("covered");
        assert!(at > 2.0 && (exp[4].1 - 1.892).abs() < 1e-12, "{at}");
        // Martin & Moyce over the speed window: the secant of their points at 1.997 and 2.547.
        let speed = front_speed(&series("mm1952_a2.25in"), SPEED_WINDOW).expect("two points");
        assert!((speed - (2.995 - 2.292) / (2.547 - 1.997)).abs() < 1e-12, "{speed}");
    }
}
