//! The error of a settings value outside its range, one type for every settings table of the
//! host crates: `frames.toml` (`waveslice-frames`), scene files (`waveslice-mps`), animation
//! files, noise, reference and bake settings (`waveslice-bake`).
//!
//! Each crate's error wraps a [`RangeError`] and adds where the table came from
//! (`frames.toml:`, `animation setting`): `KEY = VALUE is out of range (allowed: RANGE)`, the
//! key, the value as given and the allowed range in words. The scene file, noise and reference
//! errors print the same three fields in their own older wording (`` `KEY` = VALUE is out of
//! range: allowed RANGE``, `… need RANGE`), which their tests and users match on.

use std::fmt;

use waveslice_core::Found;

/// A settings value outside its range: the key, the value as given and the allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeError {
    /// The key as the file spells it, dotted for tables (`simulation.dt`, `loop.overlap_s`).
    pub key: &'static str,
    /// The value as given.
    pub value: Given,
    /// The allowed range, in words (`"> 0 s"`, `"[-90, 90] degrees"`).
    pub allowed: String,
}

impl RangeError {
    /// `key = value` is outside `allowed`.
    pub fn new(key: &'static str, value: impl Into<Given>, allowed: impl Into<String>) -> Self {
        RangeError { key, value: value.into(), allowed: allowed.into() }
    }

    /// `Ok` if `ok` holds and `value` is finite (NaN and the infinities never are in range),
    /// else the error for `key = value`.
    pub fn check(key: &'static str, value: f64, ok: bool, allowed: &str) -> Result<(), RangeError> {
        if ok && value.is_finite() { Ok(()) } else { Err(RangeError::new(key, value, allowed)) }
    }
}

impl fmt::Display for RangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let RangeError { key, value, allowed } = self;
        write!(f, "{key} = {value} is out of range (allowed: {allowed})")
    }
}

impl std::error::Error for RangeError {}

/// A value as the settings gave it.
#[derive(Debug, Clone, PartialEq)]
pub enum Given {
    /// An integer, kept exact (an `f64` would print 9223372036854775807 as 9223372036854775808).
    Int(i64),
    /// A number.
    Float(f64),
    /// Text, quoted as typed.
    Text(String),
}

impl fmt::Display for Given {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // Far from 1 a float prints in scientific notation (1e300, not 301 digits), as the
            // blob's own errors print theirs.
            Given::Int(v) => write!(f, "{}", Found::Int(*v)),
            Given::Float(v) => write!(f, "{}", Found::Float(*v)),
            Given::Text(text) => write!(f, "{text}"),
        }
    }
}

impl From<f64> for Given {
    fn from(value: f64) -> Self {
        Given::Float(value)
    }
}

impl From<i64> for Given {
    fn from(value: i64) -> Self {
        Given::Int(value)
    }
}

impl From<u32> for Given {
    fn from(value: u32) -> Self {
        Given::Int(value.into())
    }
}

impl From<usize> for Given {
    fn from(value: usize) -> Self {
        // A count beyond i64 is beyond any range: kept as the nearest float.
        i64::try_from(value).map_or(Given::Float(value as f64), Given::Int)
    }
}

impl From<Found> for Given {
    fn from(value: Found) -> Self {
        match value {
            Found::Int(v) => Given::Int(v),
            Found::Float(v) => Given::Float(v),
        }
    }
}

impl From<&str> for Given {
    fn from(value: &str) -> Self {
        Given::Text(value.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_key_the_value_as_given_and_the_range() {
        let e = RangeError::new("simulation.dt", 1e300, "(0, 0.01] s");
        assert_eq!(e.to_string(), "simulation.dt = 1e300 is out of range (allowed: (0, 0.01] s)");
        let exact = RangeError::new("loop.overlap_frames", i64::MAX, "1..=85 frames");
        assert!(exact.to_string().contains("= 9223372036854775807 is"), "{exact}");
        let typed = RangeError::new("--tau", "65535.9999999", "0 <= tau < 65536");
        assert!(typed.to_string().starts_with("--tau = 65535.9999999 is out of range"), "{typed}");
    }

    #[test]
    fn check_refuses_what_is_not_finite_even_when_the_condition_holds() {
        assert_eq!(RangeError::check("k", 1.0, true, "any"), Ok(()));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = RangeError::check("k", bad, true, "finite").expect_err("not finite");
            assert_eq!(e.key, "k");
        }
        assert!(RangeError::check("k", 1.0, false, "< 1").is_err());
    }
}
