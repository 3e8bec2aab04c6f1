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

/// The cell's height from its row sums: `q = round(S_num · 2^16 / S_den)`, ties up (that is,
/// `floor((S_num · 2^16 + floor(S_den / 2)) / S_den)`), saturated to `i16`; 0 when
/// `S_den = 0`. Exact for every valid sum (tested), with two 32-bit divisions and no 64-bit
/// arithmetic on every target.
///
/// 1. The estimate: with `lz = lz(S_den)` (leading zeros), the divisor `d = (S_den · 2^lz) >> 16`
///    is the top 16 bits of `S_den` (`2^15 <= d < 2^16`) and the dividend is
///    `B = max(2 S_num + S_den, 0) · 2^(lz − 1)`, so that `B / d` is within `[X, X + 2)` of
///    `X = (S_num · 2^16 + 2^15 · S_den) / S_den = h + 32768`, the mean biased by 32768 (the
///    truncated divisor is at most `2^-15` of itself small and `X < 2^16`); `B < S_den · 2^lz
///    < 2^32`, so nothing overflows. Its biased value `e = B / d − 32768` lies in `[q − 1, q + 2]`.
/// 2. The correction: the remainder `r = S_num · 2^16 + floor(S_den / 2) − e · S_den` then lies
///    in `(−2 S_den, 2 S_den)`, which 32-bit wrapping arithmetic gives exactly (`S_den < 2^29`),
///    and `q = e + floor(r / S_den)`, with `floor(r / S_den) = (r + 2 S_den) / S_den − 2`. (A
///    mean below −32768, where `B` was raised to 0, may leave `r + 2 S_den` negative: raised to
///    0, the height saturates to −32768 as it should.)
///
/// Valid row sums, which every validated blob gives (see [`crate::Surge`]): `S_den < 2^29`
/// and `-S_den / 2 - L <= S_num < S_den / 2`. Other sums give an unspecified height, never a
/// panic: both divisors are nonzero, every shift amount is masked and every sum wraps.
#[inline(always)]
pub const fn mean_from_row_sums(s_num: i32, s_den: u32) -> i16 {
    let Some(den) = core::num::NonZeroU32::new(s_den) else { return 0 };
    // 1. The estimate. `den` is nonzero, so `lz <= 31` and the normalised `top` has bit 31 set:
    // its top 16 bits, the divisor, have bit 15 set (the `|` says so to the compiler, which
    // then needs no zero check).
    let lz = den.leading_zeros();
    let top = s_den << lz;
    let divisor = (top >> 16) | 0x8000;
    let doubled = s_num.wrapping_mul(2).wrapping_add(s_den as i32);
    let doubled = if doubled < 0 { 0 } else { doubled as u32 };
    let estimate = doubled.wrapping_shl(lz.wrapping_sub(1)) / divisor;
    // 2. The correction.
    let biased = (estimate as i32).wrapping_sub(32_768);
    let remainder = s_num
        .wrapping_shl(16)
        .wrapping_add((s_den >> 1) as i32)
        .wrapping_sub(biased.wrapping_mul(s_den as i32));
    let shifted = remainder.wrapping_add(s_den.wrapping_mul(2) as i32);
    let correction = if shifted < 0 { 0 } else { shifted as u32 } / den.get();
    let q = biased.wrapping_add(correction as i32).wrapping_sub(2);
    if q > i16::MAX as i32 {
        i16::MAX
    } else if q < i16::MIN as i32 {
        i16::MIN
    } else {
        q as i16
    }
}

/// [`mean_from_row_sums`] with one 64-bit division, for 64-bit hosts (where it is a single
/// instruction and two dependent 32-bit divisions are slower): the same height for every valid
/// sum (tested against the exact rational rounding, like `mean_from_row_sums`), and no panic
/// for any other (a zero `S_den` gives 0; the caller treats that case first).
///
/// (Hosts now use the exact `f64` form, [`mean_from_row_sums_f64`]; this one stays the
/// integer definition they are tested against.)
#[cfg(not(target_arch = "arm"))]
#[inline(always)]
pub fn mean_from_row_sums_wide(s_num: i32, s_den: u32) -> i16 {
    let Some(den) = core::num::NonZeroI64::new(s_den as i64) else { return 0 };
    let q = (((s_num as i64) << 16) + (s_den >> 1) as i64).div_euclid(den.get());
    q.clamp(i16::MIN as i64, i16::MAX as i64) as i16
}

/// [`mean_from_row_sums`] with one `f64` division, for hosts with a floating-point unit (SIMD
/// lanes divide two or more at a time): the same height for every valid sum and every sum
/// whose exact mean saturates (tested against the exact rational rounding, like the integer
/// forms), 0 for `S_den = 0`, and no panic for any other (an `S_den` of 2^31 or more, which
/// no valid sum reaches, is read as a signed lane).
///
/// Why it is exact: the biased dividend `D = S_num · 2^16 + floor(S_den / 2) + 2^15 · S_den`
/// is below 2^45 in magnitude, so it and `S_den` are exact `f64`s, and `q = floor(D / S_den)
/// − 2^15` is the rounded mean. For `D >= 0` the correctly rounded quotient has the same floor
/// (truncation): if `D / S_den = n − δ` for an integer `n <= 2^16`, then `δ >= 1 / S_den >=
/// 2^-29`, at least `2^-45` of `n`, far above the `2^-53` of a rounding. For `D < 0` the mean is
/// below −32768 and both forms saturate to −32768 (truncation towards zero stays at or below
/// −32768 + 0).
#[cfg(not(target_arch = "arm"))]
#[inline(always)]
pub fn mean_from_row_sums_f64(s_num: i32, s_den: u32) -> i16 {
    // Branch-free, so that SIMD lanes divide together: a zero `S_den` divides by 1 and is
    // then replaced by 0.
    // `S_den` as a signed 32-bit lane (below 2^29 for every valid sum; SIMD converts signed
    // lanes only).
    let den = s_den as i32;
    let dividend = s_num as f64 * 65_536.0 + (den >> 1) as f64 + den as f64 * 32_768.0;
    // Saturated in f64 to the biased i16 range (the quotient is never NaN: the divisor is
    // nonzero), then truncated.
    let biased = (dividend / (if den == 0 { 1 } else { den }) as f64).clamp(0.0, 65_535.0) as i32;
    let mean = (biased - 32_768) as i16;
    if s_den == 0 { 0 } else { mean }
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

    fn xorshift(mut x: u64) -> impl FnMut() -> u64 {
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        }
    }

    #[test]
    fn the_row_mean_is_the_exact_rounded_quotient_for_every_valid_sum() {
        // xorshift sums over every magnitude of S_den below 2^29, with S_num anywhere in the
        // range that valid row sums reach (-S_den/2 - 16 <= S_num < S_den · 32767 / 65536),
        // plus the edges.
        let mut next = xorshift(0x2545_F491_4F6C_DD1D);
        for i in 0..400_000 {
            let s_den = ((next() >> 35) >> (next() % 29)) as u32 | 1;
            let (low, high) = (-((s_den / 2) as i64) - 16, (s_den as i64 * 32_767) >> 16);
            let s_num = (low + (next() % (high - low + 1) as u64) as i64) as i32;
            let exact = exact_mean(s_num, s_den).clamp(i16::MIN as i64, i16::MAX as i64);
            let got = mean_from_row_sums(s_num, s_den) as i64;
            assert_eq!(got, exact, "{s_num} / {s_den}");
            // The host's lanes divide in 64 bits or in f64: the same height.
            assert_eq!(
                mean_from_row_sums_wide(s_num, s_den) as i64,
                exact,
                "wide mean of {s_num} / {s_den} (sum {i})"
            );
            assert_eq!(
                mean_from_row_sums_f64(s_num, s_den) as i64,
                exact,
                "f64 mean of {s_num} / {s_den} (sum {i})"
            );
        }
        assert_eq!(mean_from_row_sums(5, 0), 0);
        let top = (1u32 << 29) - 1;
        for mean in [mean_from_row_sums, mean_from_row_sums_wide, mean_from_row_sums_f64] {
            assert_eq!(mean(-1, 1), i16::MIN);
            assert_eq!(mean(0, 1), 0);
            assert_eq!(mean(1 << 13, 1 << 15), 1 << 14);
            assert_eq!(mean(((top as i64 * 32_767) >> 16) as i32, top), 32_767);
            assert_eq!(mean(-((top / 2) as i32), top), i16::MIN);
        }
        // A flat field at every level: three lines with the same h and weight a.
        for h in [-32_767i64, -32_000, -7, 0, 7, 9_999, 32_000, 32_767] {
            for a in [1i64, 3, 4_095, 1 << 20, 123_456_789, (1 << 27) + 12_345] {
                let s_num = (3 * ((a * h) >> 16)) as i32;
                let s_den = 3 * a as u32;
                let exact = exact_mean(s_num, s_den).clamp(i16::MIN as i64, i16::MAX as i64);
                assert_eq!(mean_from_row_sums(s_num, s_den) as i64, exact, "flat {h}, a = {a}");
                assert_eq!(mean_from_row_sums_wide(s_num, s_den) as i64, exact, "wide: flat {h}, a = {a}");
                assert_eq!(mean_from_row_sums_f64(s_num, s_den) as i64, exact, "f64: flat {h}, a = {a}");
                if a >= 1 << 20 {
                    assert_eq!(exact, h, "flat {h}, a = {a}: the floors cost less than 1/16 quantum");
                }
            }
        }
        // Sums no valid blob gives: any height, but no panic.
        for (s_num, s_den) in
            [(i32::MAX, 3), (i32::MIN, u32::MAX), (i32::MIN, 1), (i32::MAX, u32::MAX), (0, u32::MAX)]
        {
            let _ = (mean_from_row_sums(s_num, s_den), mean_from_row_sums_wide(s_num, s_den));
            let _ = mean_from_row_sums_f64(s_num, s_den);
        }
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
