//! `waveslice validate`: the MPS validation cases of [`waveslice_mps::validation`] run on the
//! bundled scenes, printed as one table and drawn as PNG charts.

pub mod charts;

use std::fmt;
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use waveslice_mps::guards::SimError;
use waveslice_mps::scene::{Model, Scene, SceneError};
use waveslice_mps::validation::{
    DamBreakResult, EXPERIMENT_WINDOW, HydrostaticResult, MPS_WINDOW, SETTLE_TIME, SHIFT_RANGE, SHIFT_STEP,
    SPEED_WINDOW, STILL_WATER_MODELS, StabilityPoint, dam_break, hydrostatic, interpolate, scenes, series,
    stability_study,
};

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
        writeln!(f, "case                      measured        reference       deviation")?;
        for h in &self.hydrostatic {
            hydrostatic_rows(f, h)?;
        }
        dam_break_rows(f, &self.dam_break)?;
        stability_rows(f, &self.stability)?;
        for c in &self.charts {
            writeln!(f, "chart: {}", c.display())?;
        }
        Ok(())
    }
}

/// One still-tank run: bottom pressure, drift and spurious motion.
fn hydrostatic_rows(f: &mut fmt::Formatter<'_>, h: &HydrostaticResult) -> fmt::Result {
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
        Some(v) => writeln!(f, "  max rms after {SETTLE_TIME} s     {:>10.2} mm/s        0.0 mm/s", 1e3 * v)?,
        None => writeln!(f, "  max rms after {SETTLE_TIME} s     — (the run ended before {SETTLE_TIME} s)")?,
    }
    if let Some(e) = &h.stopped {
        writeln!(f, "  STOPPED: {e}")?;
    }
    Ok(())
}

/// The dam break's front against Koshizuka & Oka's MPS and Martin & Moyce's experiment, and
/// its speed.
fn dam_break_rows(f: &mut fmt::Formatter<'_>, d: &DamBreakResult) -> fmt::Result {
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
    experiment_rows(f, d)?;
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
    Ok(())
}

/// The dam break's front against Martin & Moyce after the fitted time shift.
fn experiment_rows(f: &mut fmt::Formatter<'_>, d: &DamBreakResult) -> fmt::Result {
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
    Ok(())
}

/// The stability study, one row per Courant number.
fn stability_rows(f: &mut fmt::Formatter<'_>, stability: &[StabilityPoint]) -> fmt::Result {
    writeln!(
        f,
        "stability (small dam break): Courant  E/E0 at end  ΔT     dev vs M&M after ΔT (points)  stopped"
    )?;
    for s in stability {
        let r = &s.result;
        writeln!(
            f,
            "  nominal {:>4.1} (max {:>5.2})   {:>6.3}      {:>5}  {:>9} ({:>5})            {}",
            r.nominal_courant,
            r.max_courant,
            r.energy.last().map_or(f64::NAN, |e| e.1),
            r.vs_experiment.map_or_else(|| "—".to_string(), |e| format!("{:.3}", e.shift)),
            r.vs_experiment.map_or_else(|| "—".to_string(), |e| format!("{:.1} %", 100.0 * e.max)),
            r.vs_experiment.map_or_else(|| "0".to_string(), |e| format!("{}/{}", e.points, e.window_points)),
            r.stopped.as_deref().unwrap_or("no")
        )?;
    }
    Ok(())
}

/// Why validation could not finish.
#[derive(Debug)]
pub enum ValidateError {
    /// A bundled scene failed to load.
    Scene(SceneError),
    /// A simulation stopped.
    Simulation(SimError),
    /// The chart directory cannot be created.
    Output {
        /// The directory.
        dir: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A chart could not be drawn or written.
    Chart {
        /// The file.
        path: PathBuf,
        /// What went wrong (the plotting library's errors are generic over its backends,
        /// so they are kept as text).
        message: String,
    },
}

impl fmt::Display for ValidateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValidateError::Scene(_) => write!(f, "a bundled validation scene is invalid"),
            ValidateError::Simulation(_) => write!(f, "a validation run stopped"),
            ValidateError::Output { dir, .. } => {
                write!(f, "cannot create the chart directory {}", dir.display())
            }
            ValidateError::Chart { path, message } => {
                write!(f, "chart {}: {message}", path.display())
            }
        }
    }
}

impl std::error::Error for ValidateError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ValidateError::Scene(e) => Some(e),
            ValidateError::Simulation(e) => Some(e),
            ValidateError::Output { source, .. } => Some(source),
            ValidateError::Chart { .. } => None,
        }
    }
}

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
            hydrostatic(&scene)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let dam_break = dam_break(&d_scene, true)?;
    let stability = stability_study(&small_dam)?;
    std::fs::create_dir_all(out_dir)
        .map_err(|source| ValidateError::Output { dir: out_dir.to_path_buf(), source })?;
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
