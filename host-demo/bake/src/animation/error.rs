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
    /// A value outside its range.
    OutOfRange {
        /// `table.key`.
        key: &'static str,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// An integer value outside its range, kept exact (an `f64` would print
    /// 9223372036854775807 as 9223372036854775808).
    IntegerOutOfRange {
        /// `table.key`.
        key: &'static str,
        /// The value as given.
        value: i64,
        /// The allowed range, in words.
        allowed: String,
    },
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
            // `Found` prints 1e300 as written, not as 301 digits.
            AnimationError::OutOfRange { key, value, allowed } => {
                let value = Found::Float(*value);
                write!(f, "animation setting {key} = {value} is out of range (allowed: {allowed})")
            }
            AnimationError::IntegerOutOfRange { key, value, allowed } => {
                write!(f, "animation setting {key} = {value} is out of range (allowed: {allowed})")
            }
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

pub(super) fn check(key: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), AnimationError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(AnimationError::OutOfRange { key, value, allowed: allowed.to_string() })
    }
}

/// `1 <= value <= max`, for the counts the core bounds.
pub(super) fn check_count(
    key: &'static str,
    value: u32,
    max: u16,
    allowed: &str,
) -> Result<(), AnimationError> {
    check(key, value as f64, (1..=max as u32).contains(&value), allowed)
}
