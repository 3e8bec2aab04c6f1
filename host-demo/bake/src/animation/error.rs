//! Why animation settings were refused, and the range checks that say so.

use super::*;

/// An animation setting out of range, or a file that does not parse.
#[derive(Debug, Clone, PartialEq)]
pub enum AnimationError {
    /// TOML syntax, an unknown key or a wrongly typed value (the message names it and the line).
    Parse {
        /// Where the settings came from.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A value outside its range (its key is `table.key`).
    OutOfRange(RangeError),
    /// Two keys that say the same thing in different units; give one.
    Exclusive {
        /// `table.key`.
        key: &'static str,
        /// The other `table.key`.
        other: &'static str,
    },
    /// `[loop]` with a frame policy other than wrap.
    LoopNeedsWrap {
        /// The policy's name in the file (`"clamp"`).
        policy: &'static str,
    },
    /// A `[scene]` key of another kind (say `spiral_a` with `kind = "ripple"`).
    NotForKind {
        /// `scene.key`.
        key: &'static str,
        /// The kind the key belongs to.
        owner: &'static str,
        /// The kind the file names.
        kind: &'static str,
    },
}

impl fmt::Display for AnimationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnimationError::Parse { origin, message } => write!(f, "{origin}: {message}"),
            AnimationError::OutOfRange(e) => write!(f, "animation setting {e}"),
            AnimationError::Exclusive { key, other } => {
                write!(f, "animation settings {key} and {other} are both given (allowed: one of them)")
            }
            AnimationError::LoopNeedsWrap { policy } => write!(
                f,
                "animation table [loop] with sampling.policy = \"{policy}\" (allowed: only with policy = \"wrap\"; \
                 a clamped animation stops at its last frame and never shows the loop's seam)"
            ),
            AnimationError::NotForKind { key, owner, kind } => write!(
                f,
                "animation setting {key} is a {owner} setting but scene.kind = \"{kind}\" (allowed: only with kind = \"{owner}\")"
            ),
        }
    }
}

impl std::error::Error for AnimationError {}

impl From<RangeError> for AnimationError {
    fn from(e: RangeError) -> Self {
        AnimationError::OutOfRange(e)
    }
}

pub(super) fn check(key: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), AnimationError> {
    Ok(RangeError::check(key, value, ok, allowed)?)
}

/// `1 <= value <= max`, for the counts the core bounds.
pub(super) fn check_count(
    key: &'static str,
    value: u32,
    max: u16,
    allowed: &str,
) -> Result<(), AnimationError> {
    if (1..=u32::from(max)).contains(&value) {
        Ok(())
    } else {
        Err(RangeError::new(key, value, allowed).into())
    }
}
