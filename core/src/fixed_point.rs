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
//!
//! # Conversions to and from `f64`
//!
//! The named conversions at the end of this module ([`from_q14`], [`from_q15`], [`from_q16`],
//! [`to_q16`], [`fluctuation_to_q14`], and the general [`to_unsigned_fixed`] and
//! [`from_unsigned_fixed`]) are the only place a format's scale is written out: the host's
//! baker, reports and reference use them instead of dividing by `16384.0` by hand. They live
//! here, next to the constants, because the core itself needs them when it builds an animator
//! (σ and the window from Q16.16); they run at construction and bake time only and are never
//! called on the per-frame path, which stays integer.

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

/// The cell's height from its row sums: `round(S_num · 2^16 / S_den)`, ties up, exactly,
/// saturated to `i16`; 0 when `S_den = 0`. Each target takes the faster of two forms with
/// the same result for every valid sum (tested): a 64-bit division on 64-bit hosts, and
/// [`mean_from_row_sums_narrow`] on 32-bit Arm, where a 64-bit division is a library call.
#[inline(always)]
pub fn mean_from_row_sums(s_num: i32, s_den: u32) -> i16 {
    #[cfg(target_arch = "arm")]
    {
        mean_from_row_sums_narrow(s_num, s_den)
    }
    #[cfg(not(target_arch = "arm"))]
    {
        mean_from_row_sums_wide(s_num, s_den)
    }
}

/// [`mean_from_row_sums`] with a 64-bit division (compiled everywhere, so host tests check it).
#[inline(always)]
pub fn mean_from_row_sums_wide(s_num: i32, s_den: u32) -> i16 {
    if s_den == 0 {
        return 0;
    }
    let q = (((s_num as i64) << 16) + (s_den >> 1) as i64).div_euclid(s_den as i64);
    q.clamp(i16::MIN as i64, i16::MAX as i64) as i16
}

/// [`mean_from_row_sums`] for 32-bit targets without a 64-bit divide (the Cortex-M4): the same
/// result, with one 32-bit unsigned division and one 32 × 32 → 64-bit product (compiled
/// everywhere, so host tests check it).
///
/// The estimate divides `S_num` shifted up by `u = min(16, lz(S_den) − 1)` bits (`lz`:
/// leading zeros) by `S_den` shifted down by `16 − u`: a divisor `d` of 15 significant bits,
/// so the estimate is within `|h| / 2^14 + 1` (at most 3) of the quotient. It runs on
/// `S_num · 2^u + 32768 · d`, kept non-negative by starting from −32768 for smaller means
/// (which saturate). The exact remainder `S_num · 2^16 + floor(S_den / 2) − q · S_den` (64
/// bits) then corrects it in at most four steps. (The estimate alone differed by a quantum between rows of a flat field
/// whose windows hold different weight sums.)
///
/// Valid row sums (`S_den < 2^31`, `|S_num| <= S_den / 2 + 16`, which every validated blob
/// gives: see [`crate::Animator`]) cannot overflow any step; other sums give an unspecified
/// height, never a panic (the shifts and the division are of amounts and by divisors that
/// are always in range, and the 64-bit remainder cannot overflow).
#[inline(always)]
pub fn mean_from_row_sums_narrow(s_num: i32, s_den: u32) -> i16 {
    let lz = s_den.leading_zeros();
    let up = if lz > 16 { 16 } else { lz.saturating_sub(1) };
    let Some(divisor) = core::num::NonZeroU32::new(s_den >> (16 - up)) else {
        // Only S_den = 0: with u < 16, S_den >= 2^15 keeps the divisor above 0.
        return 0;
    };
    let scaled = s_num.wrapping_shl(up);
    // d < 2^16, so −32768 · d >= −2^31.
    let lowest = -((divisor.get() << 15) as i32);
    let biased = (scaled.max(lowest) as u32).wrapping_sub(lowest as u32).wrapping_add(divisor.get() >> 1);
    let mut q = (biased / divisor) as i32 - 32_768;
    // Round half up is floor(n / S_den) with n = S_num · 2^16 + floor(S_den / 2).
    let den = s_den as i64;
    let mut r = ((s_num as i64) << 16) + (den >> 1) - q as i64 * den;
    let mut steps = 0;
    while steps < 4 {
        if r < 0 {
            q -= 1;
            r += den;
        } else if r >= den {
            q += 1;
            r -= den;
        } else {
            break;
        }
        steps += 1;
    }
    if q > i16::MAX as i32 {
        i16::MAX
    } else if q < i16::MIN as i32 {
        i16::MIN
    } else {
        q as i16
    }
}

/// One (1.0) in Q1.14 and Q2.14: noise entries and the fluctuation F.
pub const Q14_ONE: i32 = 1 << 14;
/// One in Q1.15: a doubled Q1.14 difference (the monotonicity drop).
pub const Q15_ONE: i32 = 1 << 15;
/// One in Q16.16: clock τ, speed A, σ and the windows.
pub const Q16_ONE: u32 = 1 << 16;

/// The value of a Q1.14 or Q2.14 number (a noise entry or F).
#[inline]
pub const fn from_q14(raw: i32) -> f64 {
    raw as f64 / Q14_ONE as f64
}

/// The value of a Q1.15 number (the monotonicity drop).
#[inline]
pub const fn from_q15(raw: i32) -> f64 {
    raw as f64 / Q15_ONE as f64
}

/// The value of a Q16.16 number (τ, A, σ, a window).
#[inline]
pub const fn from_q16(raw: u32) -> f64 {
    from_unsigned_fixed(raw, 16)
}

/// `x` in Q16.16, rounded half up and saturating ([`to_unsigned_fixed`] with 16 bits).
#[inline]
pub fn to_q16(x: f64) -> u32 {
    to_unsigned_fixed(x, 16)
}

/// F in Q2.14 as the baker stores it: `round(F · 2^14)`, ties away from zero, for
/// `0 <= F <= 1` (out-of-range values saturate to `0..=u16::MAX`).
#[inline]
pub fn fluctuation_to_q14(fluctuation: f64) -> u16 {
    libm::round(fluctuation * Q14_ONE as f64) as u16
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

    /// `round(S_num · 2^16 / S_den)` exactly, ties up, unclamped.
    fn exact_mean(s_num: i32, s_den: u32) -> i64 {
        let (n, d) = ((s_num as i128) << 17, s_den as i128);
        (n + d).div_euclid(2 * d) as i64
    }

    #[test]
    fn the_row_mean_is_the_exact_rounded_quotient_for_every_valid_sum() {
        // xorshift sums over every magnitude of S_den, with S_num anywhere in the range that
        // valid row sums reach (|S_num| <= S_den / 2 + 16), plus the edges.
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut checked = 0;
        for _ in 0..400_000 {
            let s_den = ((next() >> 33) >> (next() % 31)) as u32 | 1;
            let reach = (s_den / 2 + 16) as i64;
            let s_num = ((next() % (2 * reach as u64 + 1)) as i64 - reach) as i32;
            let exact = exact_mean(s_num, s_den);
            let clamped = exact.clamp(i16::MIN as i64, i16::MAX as i64);
            assert_eq!(mean_from_row_sums_narrow(s_num, s_den) as i64, clamped, "narrow: {s_num} / {s_den}");
            assert_eq!(mean_from_row_sums_wide(s_num, s_den) as i64, clamped, "wide: {s_num} / {s_den}");
            checked += 1;
        }
        assert!(checked == 400_000);
        for mean in [mean_from_row_sums_narrow, mean_from_row_sums_wide] {
            assert_eq!(mean(5, 0), 0);
            assert_eq!(mean(-1, 1), i16::MIN);
        }
        assert_eq!(mean_from_row_sums((1 << 30) + 16, (1 << 31) - 1), i16::MAX);
        assert_eq!(mean_from_row_sums(-(1 << 30) - 16, (1 << 31) - 1), i16::MIN);
        // Sums no valid blob gives: any height, but no panic.
        for (s_num, s_den) in [(i32::MAX, 3), (i32::MIN, u32::MAX), (i32::MIN, 1), (i32::MAX, u32::MAX)] {
            let _ = (mean_from_row_sums_narrow(s_num, s_den), mean_from_row_sums_wide(s_num, s_den));
        }
        assert_eq!(mean_from_row_sums(1 << 13, 1 << 15), 1 << 14);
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
