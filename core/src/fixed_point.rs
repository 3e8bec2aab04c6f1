//! Integer arithmetic of the per-frame path, as documented `const fn`s.
//!
//! Formats used across the crate (`Qn` = n fractional bits):
//!
//! | quantity | type | format | 1.0 is |
//! |---|---|---|---|
//! | clock τ (noise rows) | `u32` | Q16.16 | 65 536 |
//! | speed A (frames per noise row) | `u32` | Q16.16 | 65 536 |
//! | fluctuation F | `u16` | Q2.14 | 16 384 |
//! | noise entry N | `i16` | Q1.14 | 16 384 |
//! | Gaussian weight | `u32` | Q`bits` | 2^bits |
//! | heights | `i16` | height quanta relative to the rest level | — |

/// `round(num / den)` with ties going up, i.e. `floor((2·num + den) / (2·den))`, for `den > 0`.
///
/// Exact for every `|num| <= 2^61` and `den < 2^32`: `2·num + den` then fits `i64`
/// (widening from `u32` first). Returns 0 for `den == 0` (the caller treats that case).
#[inline]
pub const fn div_round_half_up(num: i64, den: u32) -> i64 {
    if den == 0 {
        return 0;
    }
    let d = den as i64;
    (2 * num + d).div_euclid(2 * d)
}

/// [`div_round_half_up`] for a weighted mean `num / den` known to lie in `[-32768, 32767]`,
/// through an unsigned division (about twice as fast as a signed 64-bit one on x86-64, and
/// the same result): `round(num/den) = round((num + 32768·den) / den) − 32768`, where the
/// shifted numerator is non-negative. A `num` outside `[-32768·den, 32767·den]` (which a
/// validated blob cannot produce) saturates to the end of the range; `den == 0` gives 0.
/// Exact for `den < 2^32` and `|num| < 2^62`.
#[inline]
pub const fn div_round_mean_i16(num: i64, den: u32) -> i16 {
    if den == 0 {
        return 0;
    }
    let d = den as i64;
    let num = if num < -32768 * d {
        -32768 * d
    } else if num > 32767 * d {
        32767 * d
    } else {
        num
    };
    // 0 <= shifted <= 65535·den < 2^48, so 2·shifted + den fits u64.
    let shifted = (num + 32768 * d) as u64;
    let q = (2 * shifted + d as u64) / (2 * d as u64);
    // q <= 65535 except when num is at the top saturation (rounding 65535.5 → 65536).
    let q = if q > 65535 { 65535 } else { q };
    (q as i64 - 32768) as i16
}

/// `floor(x · 2^frac + ½)` for a finite, non-negative `x`, saturating at `u32::MAX`.
/// Construction-time only (floats never enter the per-frame path); NaN gives 0.
#[inline]
pub fn to_unsigned_fixed(x: f64, frac: u32) -> u32 {
    let scaled = libm::floor(x * (1u64 << frac) as f64 + 0.5);
    if scaled.is_nan() || scaled <= 0.0 {
        0
    } else if scaled >= u32::MAX as f64 {
        u32::MAX
    } else {
        scaled as u32
    }
}

/// The value of an unsigned fixed-point number as `f64` (exact for every `u32`).
#[inline]
pub const fn from_unsigned_fixed(raw: u32, frac: u32) -> f64 {
    raw as f64 / (1u64 << frac) as f64
}

/// Greatest common divisor (Euclid), `gcd(0, b) = b`.
#[inline]
pub const fn gcd(mut a: u32, mut b: u32) -> u32 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn div_round_half_up_matches_exact_rational_rounding_exhaustively_on_a_small_domain() {
        for den in 1u32..=40 {
            for num in -400i64..=400 {
                // Exact: the integer r with r - ½ <= num/den < r + ½.
                let r = div_round_half_up(num, den);
                let twice = 2 * num;
                let d = den as i64;
                assert!((2 * r - 1) * d <= twice && twice < (2 * r + 1) * d, "{num}/{den} -> {r}");
            }
        }
    }

    #[test]
    fn div_round_half_up_is_exact_at_the_stated_limits() {
        let num = 1i64 << 61;
        assert_eq!(div_round_half_up(num, 1), num);
        assert_eq!(div_round_half_up(-num, u32::MAX), -(num / u32::MAX as i64));
        assert_eq!(div_round_half_up(5, 0), 0);
    }

    #[test]
    fn mean_division_equals_the_signed_rounding_and_saturates() {
        for den in 1u32..=50 {
            for num in -(32768 * den as i64)..=(32767 * den as i64) {
                if num % 97 != 0 && num.abs() > 300 && (32767 * den as i64 - num.abs()) > 300 {
                    continue;
                }
                assert_eq!(div_round_mean_i16(num, den) as i64, div_round_half_up(num, den), "{num}/{den}");
            }
        }
        assert_eq!(div_round_mean_i16(i64::MAX / 4, 1), 32767);
        assert_eq!(div_round_mean_i16(-(1 << 61), 3), -32768);
        assert_eq!(div_round_mean_i16(5, 0), 0);
        assert_eq!(div_round_mean_i16(32767 * u32::MAX as i64, u32::MAX), 32767);
    }

    #[test]
    fn fixed_conversion_round_trips_dyadic_values() {
        assert_eq!(to_unsigned_fixed(1.5, 16), 3 << 15);
        assert_eq!(from_unsigned_fixed(3 << 15, 16), 1.5);
        assert_eq!(to_unsigned_fixed(-1.0, 16), 0);
        assert_eq!(to_unsigned_fixed(f64::NAN, 16), 0);
        assert_eq!(to_unsigned_fixed(1e30, 16), u32::MAX);
        assert_eq!(gcd(128, 256), 128);
        assert_eq!(gcd(100, 128), 4);
    }
}
