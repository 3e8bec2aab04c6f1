//! Stability guards and the errors a run can end with.
//!
//! SPEC §2: the Courant number `u_max Δt / l0 ≤ 0.2` is checked every step (the diffusion
//! number `ν Δt / l0² ≤ 0.1` is constant and checked with the scene); non-finite values,
//! particles leaving the domain and a pressure solve that misses its tolerance are errors.
//! Semi-implicit MPS with a collision model tends *not* to blow up past the Courant limit but
//! to lose energy silently, which is why the limit is enforced rather than trusted to a crash.

use std::fmt;
use std::path::PathBuf;

use super::checkpoint::CheckpointError;
use super::counters::Counters;
use super::particles::{Kind, Particles, Rect};
use super::scene::SceneError;

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// The scene was rejected before the run.
    Scene(SceneError),
    /// The Courant number passed its limit.
    Courant {
        /// Step at which it happened (1-based: the step being computed).
        step: u64,
        /// `u_max Δt / l0`.
        value: f64,
        /// The limit (`simulation.courant_limit`).
        limit: f64,
        /// The largest water speed, m/s.
        speed: f64,
        /// The Δt that would have passed, s.
        max_dt: f64,
        /// The scene's `max_substeps`.
        substeps: usize,
    },
    /// A position, velocity or pressure became NaN or infinite.
    NonFinite {
        /// Step.
        step: u64,
        /// `"position"`, `"velocity"` or `"pressure"`.
        quantity: &'static str,
        /// Particle index (in the current order).
        particle: usize,
    },
    /// A particle left the domain of the neighbour grid.
    LeftDomain {
        /// Step.
        step: u64,
        /// Particle index.
        particle: usize,
        /// Where it went, m.
        position: [f64; 2],
    },
    /// The pressure solve hit its iteration cap.
    PressureNotConverged {
        /// Step.
        step: u64,
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
        /// Tolerance asked for.
        tolerance: f64,
    },
    /// Reading or writing a checkpoint failed, or the file is corrupt, truncated, of
    /// another format version or of another scene.
    Checkpoint {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        error: CheckpointError,
    },
    /// Resuming was asked for without a checkpoint file to resume from.
    ResumeWithoutCheckpoint,
    /// The interrupt flag was raised; the state is in the checkpoint.
    Interrupted {
        /// Steps finished.
        step: u64,
        /// The checkpoint written (None when the run had no checkpoint path).
        checkpoint: Option<PathBuf>,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Scene(e) => write!(f, "{e}"),
            SimError::Courant { step, value, limit, speed, max_dt, substeps } => write!(
                f,
                "step {step}: Courant number {value:.3} exceeds {limit} (water speed \
                 {speed:.3} m/s, {substeps} sub-steps allowed); remedy: set simulation.dt ≤ \
                 {max_dt:.3e} s or raise simulation.max_substeps"
            ),
            SimError::NonFinite { step, quantity, particle } => write!(
                f,
                "step {step}: non-finite {quantity} at particle {particle}; remedy: reduce \
                 simulation.dt or tighten simulation.ppe_tolerance"
            ),
            SimError::LeftDomain { step, particle, position } => write!(
                f,
                "step {step}: particle {particle} left the domain at ({:.4}, {:.4}) m; \
                 remedy: raise the wall height or reduce simulation.dt",
                position[0], position[1]
            ),
            SimError::PressureNotConverged { step, iterations, residual, tolerance } => write!(
                f,
                "step {step}: pressure solve stopped at relative residual {residual:.2e} \
                 (tolerance {tolerance:.0e}) after {iterations} iterations; remedy: raise \
                 simulation.ppe_max_iterations, loosen simulation.ppe_tolerance or reduce \
                 simulation.dt"
            ),
            // Nothing can resume from it: say what to do, naming the file.
            SimError::Checkpoint { path, error } if error.needs_deleting() => write!(
                f,
                "checkpoint {} cannot be resumed: {error}; delete {} to start the bake over",
                path.display(),
                path.display()
            ),
            // The cause follows through `source()`.
            SimError::Checkpoint { path, .. } => write!(f, "checkpoint {}", path.display()),
            SimError::ResumeWithoutCheckpoint => write!(f, "resume needs a checkpoint path"),
            SimError::Interrupted { step, checkpoint } => match checkpoint {
                Some(p) => write!(
                    f,
                    "interrupted after step {step}; state saved to {}, resume with --resume",
                    p.display()
                ),
                None => write!(f, "interrupted after step {step} (no checkpoint file given)"),
            },
        }
    }
}

impl std::error::Error for SimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            // Transparent: the scene error's message is this one's.
            SimError::Scene(e) => e.source(),
            // Shown in the message above.
            SimError::Checkpoint { error, .. } if error.needs_deleting() => None,
            SimError::Checkpoint { error, .. } => Some(error),
            _ => None,
        }
    }
}

impl From<SceneError> for SimError {
    fn from(e: SceneError) -> Self {
        SimError::Scene(e)
    }
}

/// The Courant number `u Δt / l0`.
#[inline]
#[must_use]
pub fn courant_number(speed: f64, dt: f64, spacing: f64) -> f64 {
    speed * dt / spacing
}

/// The boxes and limits the state is checked against after every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateGuards {
    /// The box of the neighbour grid; a particle outside it is an error.
    pub domain: Rect,
    /// The box water must stay in; water outside it is counted as escaped.
    pub water_bounds: Rect,
    /// Spacing `l0`, m.
    pub spacing: f64,
    /// `simulation.courant_limit`.
    pub courant_limit: f64,
    /// `simulation.max_substeps`, for the message.
    pub max_substeps: usize,
}

impl StateGuards {
    /// Guards after a (sub-)step of `dt` in step number `step`: non-finite values, the
    /// domain, the Courant number; counts escapes and the largest Courant number.
    ///
    /// # Errors
    /// The first guard that fired.
    pub fn check(&self, ps: &Particles, step: u64, dt: f64, counters: &mut Counters) -> Result<(), SimError> {
        let mut max_speed2: f64 = 0.0;
        for i in 0..ps.len() {
            let (x, v) = (ps.position[i], ps.velocity[i]);
            if !(x[0].is_finite() && x[1].is_finite()) {
                return Err(SimError::NonFinite { step, quantity: "position", particle: i });
            }
            if !(v[0].is_finite() && v[1].is_finite()) {
                return Err(SimError::NonFinite { step, quantity: "velocity", particle: i });
            }
            if !ps.pressure[i].is_finite() {
                return Err(SimError::NonFinite { step, quantity: "pressure", particle: i });
            }
            if !self.domain.contains(x) {
                return Err(SimError::LeftDomain { step, particle: i, position: x });
            }
            if ps.kind[i].is_fluid() {
                max_speed2 = max_speed2.max(v[0] * v[0] + v[1] * v[1]);
                if ps.kind[i] == Kind::Water && !self.water_bounds.contains(x) {
                    counters.escapes += 1;
                }
            }
        }
        let speed = max_speed2.sqrt();
        let courant = courant_number(speed, dt, self.spacing);
        counters.max_courant = counters.max_courant.max(courant);
        if courant > self.courant_limit {
            return Err(SimError::Courant {
                step,
                value: courant,
                limit: self.courant_limit,
                speed,
                max_dt: self.courant_limit * self.spacing / speed,
                substeps: self.max_substeps,
            });
        }
        Ok(())
    }
}
