//! Validation of the MPS simulator against still water and the dam-break experiment.
//!
//! - **Hydrostatic tank**: the time-averaged pressure of the bottom row must approach
//!   `ρ g d` at its depth `d`, and the water height must not drift.
//! - **Dam break**: the surge front `Z = z/a` against `T = t √(2g/a)`, compared with
//!   Martin & Moyce (1952, `n² = 2`, `a = 2.25 in`) and the MPS result of Koshizuka & Oka
//!   (1996), `data/dam_break_surge_front.csv`.
//! - **Stability**: the dam break past the Courant limit, showing the energy it silently loses.
//!
//! [`run`] does all three, prints a table and writes PNG charts.

pub mod charts;
pub mod wavemaker;

use std::fmt;
use std::path::{Path, PathBuf};

use crate::mps::guards::SimError;
use crate::mps::particles::Kind;
use crate::mps::scene::{Scene, SceneError, Setup};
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
    /// Series name (`mm1952_a2.25in`, `ko1996_mps`, …).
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

/// Outcome of the hydrostatic case.
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticResult {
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

/// Runs a hydrostatic scene and measures bottom pressure, profile and height drift. A guard
/// that fires ends the run early and is recorded in [`HydrostaticResult::stopped`].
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
    Ok(HydrostaticResult {
        depth,
        duration: sim.time(),
        bottom_pressure,
        expected_pressure,
        pressure_error: bottom_pressure / expected_pressure - 1.0,
        height_drift: end_height / height[0].1 - 1.0,
        rms_speed: (speed2 / speed_samples.max(1) as f64).sqrt(),
        profile,
        height,
        stopped,
    })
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
    /// Largest |Z_sim/Z_ref − 1| against Martin & Moyce (a = 2.25 in) for T in [0.8, 2.8].
    pub error_vs_experiment: f64,
    /// Mean signed Z_sim/Z_ref − 1 against Martin & Moyce for T in [0.8, 2.8].
    pub lead_vs_experiment: f64,
    /// Largest |Z_sim/Z_ref − 1| against Koshizuka & Oka's MPS for T in [0.8, 2.8].
    pub error_vs_mps: f64,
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

/// Largest and mean signed relative deviation of `sim` from `reference` over T in [0.8, 2.8].
#[must_use]
pub fn deviation(sim: &[(f64, f64)], reference: &[(f64, f64)]) -> (f64, f64) {
    let mut worst: f64 = 0.0;
    let (mut sum, mut n) = (0.0, 0);
    for &(t, z) in reference.iter().filter(|(t, _)| (0.8..=2.8).contains(t)) {
        if let Some(zs) = interpolate(sim, t) {
            let e = zs / z - 1.0;
            worst = worst.max(e.abs());
            sum += e;
            n += 1;
        } else {
            worst = f64::INFINITY;
        }
    }
    (worst, if n > 0 { sum / f64::from(n) } else { f64::NAN })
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
    let (error_vs_experiment, lead_vs_experiment) = deviation(&front, &series("mm1952_a2.25in"));
    let (error_vs_mps, _) = deviation(&front, &series("ko1996_mps"));
    Ok(DamBreakResult {
        a,
        front,
        energy,
        error_vs_experiment,
        lead_vs_experiment,
        error_vs_mps,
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
        let result = dam_break(&scene, true)?;
        out.push(StabilityPoint { dt: scene.simulation.dt, result });
    }
    Ok(out)
}

/// Everything [`run`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    /// Hydrostatic case.
    pub hydrostatic: HydrostaticResult,
    /// Dam break.
    pub dam_break: DamBreakResult,
    /// Stability study.
    pub stability: Vec<StabilityPoint>,
    /// Charts written.
    pub charts: Vec<PathBuf>,
}

impl fmt::Display for ValidationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let h = &self.hydrostatic;
        let d = &self.dam_break;
        writeln!(f, "case                      measured        reference       deviation")?;
        writeln!(
            f,
            "hydrostatic bottom p      {:>10.1} Pa   {:>10.1} Pa   {:>+7.2} %",
            h.bottom_pressure,
            h.expected_pressure,
            100.0 * h.pressure_error
        )?;
        writeln!(
            f,
            "hydrostatic height drift  over {:>5.2} s                     {:>+7.3} %",
            h.duration,
            100.0 * h.height_drift
        )?;
        writeln!(
            f,
            "hydrostatic rms speed     {:>10.1} mm/s        0.0 mm/s   (spurious motion)",
            1e3 * h.rms_speed
        )?;
        if let Some(e) = &h.stopped {
            writeln!(f, "hydrostatic run STOPPED: {e}")?;
        }
        for (name, label, e) in [
            ("mm1952_a2.25in", "Martin & Moyce 1952", d.error_vs_experiment),
            ("ko1996_mps", "Koshizuka & Oka 1996", d.error_vs_mps),
        ] {
            writeln!(f, "dam-break front vs {label} (max |dev| for T in [0.8, 2.8]: {:.1} %)", 100.0 * e)?;
            for &(t, z) in series(name).iter().filter(|(t, _)| (0.8..=2.8).contains(t)) {
                if let Some(zs) = interpolate(&d.front, t) {
                    writeln!(
                        f,
                        "  T = {t:5.3}                Z = {zs:6.3}      Z = {z:6.3}      {:>+7.2} %",
                        100.0 * (zs / z - 1.0)
                    )?;
                }
            }
        }
        writeln!(f, "stability (small dam break): Courant  E/E0 at end  front error vs M&M  stopped")?;
        for s in &self.stability {
            let r = &s.result;
            writeln!(
                f,
                "  nominal {:>4.1} (max {:>5.2})   {:>6.3}      {:>7.1} %          {}",
                r.nominal_courant,
                r.max_courant,
                r.energy.last().map_or(f64::NAN, |e| e.1),
                100.0 * r.error_vs_experiment,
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

/// Runs the hydrostatic case, the dam break and the stability study (the `-small` scenes
/// when `small`, the paper-sized ones otherwise; the stability study always uses the small
/// dam break), prints the table to stdout and writes the charts into `out_dir`.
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
    let hydrostatic = hydrostatic(&h_scene)?;
    let dam_break = dam_break(&d_scene, true)?;
    let stability = stability_study(&small_dam)?;
    std::fs::create_dir_all(out_dir)
        .map_err(|e| ValidateError::Chart { path: out_dir.to_path_buf(), message: e.to_string() })?;
    let charts = vec![
        charts::surge_front(&out_dir.join("surge_front.png"), &dam_break)?,
        charts::hydrostatic_profile(&out_dir.join("hydrostatic_profile.png"), &hydrostatic, &h_scene)?,
        charts::stability(&out_dir.join("stability.png"), &stability)?,
    ];
    let report = ValidationReport { hydrostatic, dam_break, stability, charts };
    println!("{report}");
    Ok(report)
}
