//! The stability study: the dam break past the Courant limit, and the energy it silently
//! loses there.

use crate::guards::SimError;
use crate::scene::{Scene, SceneError, Setup};

use super::dam_break::{DamBreakResult, dam_break};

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
    let height = setup.height;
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
