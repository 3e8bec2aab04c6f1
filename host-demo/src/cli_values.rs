//! Numbers the command line turns into fixed point: the clock `--tau` and the point `--at X,Z`.
//!
//! Each is checked *after* rounding to the format it is stored in (Q16.16), so that a value
//! just below a limit that rounds up to it is refused instead of wrapping or saturating
//! (`--tau 65535.9999999` rounded to 65536 and wrapped to the clock 0; `--at 1e300,8`
//! saturated to the point 32767.99998), and every message quotes the number as it was typed.

use std::fmt;
use std::str::FromStr;

use waveslice_core::fixed::types::U16F16;

/// A decimal number as the user typed it, and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Given {
    /// The text, trimmed.
    pub text: String,
    /// Its value.
    pub value: f64,
}

impl FromStr for Given {
    type Err = std::num::ParseFloatError;

    fn from_str(s: &str) -> Result<Given, Self::Err> {
        let text = s.trim();
        Ok(Given { text: text.to_string(), value: text.parse()? })
    }
}

impl fmt::Display for Given {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// A number the command line refused, with the flag, the text as typed and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ValueError {
    /// `--tau` or `--at`.
    pub flag: &'static str,
    /// The argument as typed.
    pub given: String,
    /// What was wrong and what is allowed.
    pub reason: String,
}

impl fmt::Display for ValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} {}", self.flag, self.given, self.reason)
    }
}

impl std::error::Error for ValueError {}

/// The clock `tau` (noise rows) as the player's Q16.16 clock, rounded to nearest.
///
/// # Errors
/// [`ValueError`] for a value that is negative, not finite, or rounds past the largest clock.
pub fn clock_q16(tau: &Given) -> Result<U16F16, ValueError> {
    // `checked_from_num` rounds to nearest and refuses what does not fit; NaN and the
    // infinities are refused first (it would panic on them).
    let clock = tau.value.is_finite().then(|| U16F16::checked_from_num(tau.value)).flatten();
    clock.ok_or_else(|| ValueError {
        flag: "--tau",
        given: tau.text.clone(),
        reason: format!(
            "is out of range (allowed: 0 <= tau <= {} noise rows, the largest Q16.16 clock)",
            U16F16::MAX.to_num::<f64>()
        ),
    })
}

/// `X,Z` as typed: two decimal numbers, mesh cells along x and z.
///
/// # Errors
/// [`ValueError`] if `at` is not two comma-separated finite numbers.
pub fn parse_point(at: &str) -> Result<(Given, Given), ValueError> {
    let parsed =
        at.split_once(',').and_then(|(x, z)| Some((x.parse::<Given>().ok()?, z.parse::<Given>().ok()?)));
    match parsed {
        Some((x, z)) if x.value.is_finite() && z.value.is_finite() => Ok((x, z)),
        _ => Err(ValueError {
            flag: "--at",
            given: format!("{at}:"),
            reason: "expected X,Z, two finite numbers in mesh cells (for example --at 3.5,7.25)".to_string(),
        }),
    }
}

/// The point `(x, z)` (cells) as Q16.16 cell coordinates, rounded to nearest, on a mesh of
/// `columns × rows` cells: each coordinate must round into `0..=columns` (`0..=rows`).
///
/// # Errors
/// [`ValueError`] naming the coordinate, its text and the mesh.
pub fn point_q16(
    at: &str,
    (x, z): (&Given, &Given),
    columns: u16,
    rows: u16,
) -> Result<(i32, i32), ValueError> {
    let cells = |axis: &str, v: &Given, cells: u16| {
        let q = (v.value * 65_536.0).round();
        // `i64::from(cells) << 16` is at most 2^28: exact in f64, and so is every integer below.
        if v.value.is_finite() && (0.0..=(i64::from(cells) << 16) as f64).contains(&q) {
            Ok(q as i32)
        } else {
            Err(ValueError {
                flag: "--at",
                given: at.to_string(),
                reason: format!(
                    "lies outside the mesh: {axis} = {v} cells, where the mesh spans x 0..={columns} and \
                     z 0..={rows} cells (cell centres at n + 0.5)"
                ),
            })
        }
    };
    Ok((cells("x", x, columns)?, cells("z", z, rows)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn given(text: &str) -> Given {
        text.parse().expect("a number")
    }

    #[test]
    fn a_clock_that_rounds_past_the_limit_is_refused_with_its_text() {
        let err = clock_q16(&given("65535.9999999")).unwrap_err();
        assert!(err.to_string().starts_with("--tau 65535.9999999 is out of range"), "{err}");
        let err = clock_q16(&given("1e300")).unwrap_err();
        assert!(err.to_string().starts_with("--tau 1e300 is out of range"), "{err}");
        assert_eq!(clock_q16(&given("65535.99998")).unwrap(), U16F16::MAX);
        assert_eq!(clock_q16(&given("2.5")).unwrap(), U16F16::from_num(2.5));
        assert!(clock_q16(&given("-1")).is_err() && clock_q16(&given("NaN")).is_err());
        // Rounds to zero: a clock, not a negative one.
        assert_eq!(clock_q16(&given("-0.000001")).unwrap(), U16F16::ZERO);
    }

    #[test]
    fn a_point_outside_the_mesh_is_refused_with_its_text_not_a_saturated_one() {
        let at = "1e300,8";
        let (x, z) = parse_point(at).unwrap();
        let err = point_q16(at, (&x, &z), 16, 16).unwrap_err().to_string();
        assert!(err.contains("--at 1e300,8") && err.contains("x = 1e300 cells"), "{err}");
        assert!(!err.contains("32767.99998"), "{err}");
        let (x, z) = parse_point("16,0").unwrap();
        assert_eq!(point_q16("16,0", (&x, &z), 16, 16).unwrap(), (16 << 16, 0));
        let (x, z) = parse_point("3.5, 7.25").unwrap();
        assert_eq!(point_q16("", (&x, &z), 16, 16).unwrap(), (229_376, 475_136));
        assert!(parse_point("3").is_err() && parse_point("a,b").is_err() && parse_point("inf,1").is_err());
    }
}
