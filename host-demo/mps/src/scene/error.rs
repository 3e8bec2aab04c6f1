//! Why a scene file was rejected.

use std::fmt;

use super::{FILL_TOLERANCE, MIN_PARTICLES_ACROSS};
use crate::io_error::IoError;
use waveslice_range::RangeError;

/// Why a scene file was rejected.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    /// The file could not be read.
    Io {
        /// Path.
        path: String,
        /// The OS error.
        source: IoError,
    },
    /// Not TOML, or a value of the wrong type.
    Syntax {
        /// File.
        origin: String,
        /// The parser's error (its message has the line and column), boxed: it is large, and every
        /// error that carries a scene error would grow with it.
        source: Box<toml::de::Error>,
    },
    /// A key or table this format does not have.
    UnknownKey {
        /// File.
        origin: String,
        /// The key.
        key: String,
        /// The parser's message (lists the allowed keys).
        message: String,
    },
    /// A required key is absent.
    MissingKey {
        /// File.
        origin: String,
        /// The key.
        key: String,
    },
    /// None or several of the setup tables.
    Setup {
        /// File.
        origin: String,
        /// How many setup tables there were.
        found: usize,
    },
    /// A value outside its range (its key dotted, e.g. `simulation.dt`).
    OutOfRange(RangeError),
    /// A length that the particle spacing cannot fill with whole particles.
    SpacingDoesNotFill {
        /// Dotted key of the length.
        key: &'static str,
        /// The length, m.
        length: f64,
        /// The spacing, m.
        spacing: f64,
    },
    /// Walls that leave the water open, or too thin to complete the PND.
    OpenWalls {
        /// Dotted key at fault.
        key: &'static str,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// The scene's lattice could hold more particles than `simulation.max_particles` allows.
    TooManyParticles {
        /// Lattice sites in the scene's bounding box (walls included): an upper bound of the
        /// particle count.
        estimate: f64,
        /// `simulation.max_particles`.
        limit: usize,
    },
    /// Δt beyond a stability guard before the run starts.
    TimeStepBeyondGuard {
        /// `"Courant"` or `"diffusion"`.
        number: &'static str,
        /// The number this Δt gives.
        value: f64,
        /// The limit.
        limit: f64,
        /// The largest Δt that passes, s.
        max_dt: f64,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // The cause follows through `source()` (`{:#}` reporters print "context: cause").
            SceneError::Io { path, .. } => write!(f, "cannot read scene {path}"),
            SceneError::Syntax { origin, .. } => write!(f, "{origin}"),
            SceneError::TooManyParticles { estimate, limit } => write!(
                f,
                "the scene's box holds up to {estimate:.3e} particles at this `simulation.spacing`, \
                 more than `simulation.max_particles` = {limit}: coarsen the spacing, or raise \
                 max_particles if the machine has the memory (about 1 kB per particle)"
            ),
            SceneError::UnknownKey { origin, key, message } => {
                write!(f, "{origin}: unknown key `{key}`: {message}")
            }
            SceneError::MissingKey { origin, key } => {
                write!(f, "{origin}: missing required key `{key}` (see docs/mps.md)")
            }
            SceneError::Setup { origin, found } => write!(
                f,
                "{origin}: exactly one of [dam_break], [hydrostatic], [surging], [wavemaker], \
                 [ripple] is required, found {found}"
            ),
            // Backticked keys, as every message of a scene file quotes its keys.
            SceneError::OutOfRange(RangeError { key, value, allowed }) => {
                write!(f, "`{key}` = {value} is out of range: allowed {allowed}")
            }
            SceneError::SpacingDoesNotFill { key, length, spacing } => write!(
                f,
                "`{key}` = {length} m is not a whole number of particles at \
                 `simulation.spacing` = {spacing} m ({:.3} spacings): make it a multiple of \
                 the spacing (within {:.0} %) and at least {MIN_PARTICLES_ACROSS} spacings",
                length / spacing,
                FILL_TOLERANCE * 100.0
            ),
            SceneError::OpenWalls { key, reason } => write!(f, "`{key}`: {reason}"),
            SceneError::TimeStepBeyondGuard { number, value, limit, max_dt } => write!(
                f,
                "`simulation.dt` gives a {number} number of {value:.4}, beyond the limit \
                 {limit}: use dt ≤ {max_dt:.3e} s (or a coarser spacing)"
            ),
        }
    }
}

impl std::error::Error for SceneError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SceneError::Io { source, .. } => Some(source),
            SceneError::Syntax { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<RangeError> for SceneError {
    fn from(e: RangeError) -> Self {
        SceneError::OutOfRange(e)
    }
}

/// The first `quoted` word of a parser message: the key it is about.
pub(super) fn backticked(message: &str) -> String {
    message.split('`').nth(1).unwrap_or("?").to_string()
}
