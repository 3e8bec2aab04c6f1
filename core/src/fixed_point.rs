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

/// [`div_round_half_up`] for a weighted mean `num / den` known to lie in `[-32768, 32767]`,
/// the same result without a 64-bit division (which is a library call on a Cortex-M4 and
/// twice the cost of a 32-bit one on x86-64): `round(num/den) = floor(a / b) − 32768` with
/// `a = 2(num + 32768·den) + den >= 0` and `b = 2·den`, a 16-bit quotient, computed by
/// [`div_16bit_quotient`]. A `num` outside `[-32768·den, 32767·den]` (which a validated blob
/// cannot produce) saturates; `den == 0` gives 0.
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
    // 0 <= a <= 131071·den < 2^16·b, so the quotient has 16 bits.
    let a = (2 * (num + 32768 * d) + d) as u64;
    let b = 2 * den as u64;
    let q = div_16bit_quotient(a, b);
    // q <= 65535 always here; the clamp only documents the i16 range.
    let q = if q > 65535 { 65535 } else { q };
    (q as i64 - 32768) as i16
}

/// [`div_round_mean_i16`] for 32-bit targets (a Cortex-M4 has a 32-bit divide instruction but
/// no 64-bit one): the same result for every input, in 32-bit operations but for one
/// 32 × 32 → 64-bit product (compiled everywhere, so host tests check it).
///
/// Round half up is `floor(n / den)` with `n = num + floor(den / 2)`. With `s = max(0,
/// bits(den) − 16)`, `n₁ = n >> s` and `d₁ = den >> s` (16 bits, and `d₁ >= 2^15` when
/// `s > 0`), `n₁ / d₁` (truncated) is within 4 of the quotient whenever `|n₁| < 2^31` (the
/// relative error of `d₁` is below `2^-15`, the quotient below `2^16`, and truncation adds
/// one), so at most four steps against the exact remainder finish it. A larger `|n₁|` means a mean far outside the
/// i16 range: it saturates, as does the quotient, exactly as [`div_round_mean_i16`] does.
#[inline]
pub const fn div_round_mean_i16_narrow(num: i64, den: u32) -> i16 {
    if den == 0 {
        return 0;
    }
    let n = num + (den >> 1) as i64;
    let shift = 16u32.saturating_sub(den.leading_zeros());
    let n1 = n >> shift;
    if n1 > i32::MAX as i64 {
        return i16::MAX;
    }
    if n1 < i32::MIN as i64 {
        return i16::MIN;
    }
    // Truncating division: within 4 of floor(n / den) as well, and one instruction.
    let mut q = (n1 as i32) / ((den >> shift) as i32);
    let d = den as i64;
    let mut r = n - q as i64 * d;
    let mut steps = 0;
    while steps < 5 {
        if r < 0 {
            q -= 1;
            r += d;
        } else if r >= d {
            q += 1;
            r -= d;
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

/// `floor(a / b)` for `b > 0` and `a < 2^16 · b` (a quotient below 2^16); 0 for `b == 0`.
///
/// Targets with a fast 64-bit divide (x86-64: about as fast as the alternatives, measured)
/// use it directly; 32-bit Arm, where a 64-bit division is a library call, uses
/// [`div_16bit_quotient_narrow`]. Both are exact, so the result never depends on the target.
#[inline]
pub const fn div_16bit_quotient(a: u64, b: u64) -> u64 {
    if b == 0 {
        return 0;
    }
    #[cfg(target_arch = "arm")]
    {
        div_16bit_quotient_narrow(a, b)
    }
    #[cfg(not(target_arch = "arm"))]
    {
        a / b
    }
}

/// [`div_16bit_quotient`] with one 32-bit division and an exact remainder correction, for
/// targets without a 64-bit divide instruction (compiled everywhere, so host tests check it).
///
/// With `s = max(0, bits(b) − 16)`, `a₁ = a >> s < 2^32` and `b₁ = b >> s` (16 bits), the
/// estimate `floor(a₁ / b₁)` is within `[q − 1, q + 3]` of the true quotient q (b₁ >= 2^15
/// when s > 0; exact when s = 0), so at most four steps against the exact remainder finish it.
#[inline]
pub const fn div_16bit_quotient_narrow(a: u64, b: u64) -> u64 {
    if b == 0 {
        return 0;
    }
    let bits = 64 - b.leading_zeros();
    let shift = bits.saturating_sub(16);
    let a1 = a >> shift;
    let b1 = b >> shift;
    if a1 > u32::MAX as u64 || b > 1 << 48 {
        // Outside the stated domain: the full division.
        return a / b;
    }
    let mut q = ((a1 as u32) / (b1 as u32)) as u64;
    // Short, data-dependent steps: on a Cortex-M4 a taken branch costs about 2 cycles, less
    // than the comparisons a branch-free correction needs (measured in instructions on QEMU).
    let mut steps = 0;
    while steps < 4 {
        let qb = q * b;
        if qb > a {
            q -= 1;
        } else if a - qb >= b {
            q += 1;
        } else {
            return q;
        }
        steps += 1;
    }
    q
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
        assert_eq!(div_round_mean_i16(-32768 * u32::MAX as i64, u32::MAX), -32768);
    }

    #[test]
    fn the_narrow_mean_division_equals_the_wide_one_for_every_input() {
        // xorshift data over every magnitude of den and of the mean, in and far out of the
        // i16 range, plus the edges: the two targets' results must never differ.
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut checked = 0;
        for _ in 0..400_000 {
            let den = (next() >> (next() % 64)) as u32;
            let mean = (next() % 140_000) as i64 - 70_000;
            let num = match next() % 4 {
                0 => mean * den as i64 + (next() % (den as u64 + 1)) as i64,
                1 => mean * den as i64 - (next() % (den as u64 + 1)) as i64,
                2 => (next() as i64) >> (next() % 64),
                _ => mean * den as i64 + (den / 2) as i64,
            };
            assert_eq!(div_round_mean_i16_narrow(num, den), div_round_mean_i16(num, den), "{num}/{den}");
            checked += 1;
        }
        for (num, den) in [
            (i64::MAX / 4, 1),
            (-(1 << 61), 3),
            (5, 0),
            (32767 * u32::MAX as i64, u32::MAX),
            (-32768 * u32::MAX as i64, u32::MAX),
            (-1, 1),
            (-1, 2),
            (1, 2),
            (-3, 2),
            (65535 * 32767, 65535),
        ] {
            assert_eq!(div_round_mean_i16_narrow(num, den), div_round_mean_i16(num, den), "{num}/{den}");
            checked += 1;
        }
        assert!(checked > 400_000);
    }

    #[test]
    fn the_16bit_quotient_division_is_exact_over_its_whole_domain() {
        // xorshift test data over every magnitude of b up to 2^33 and quotients up to 2^16.
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..400_000 {
            let bits = 1 + next() % 33;
            let b = (next() >> (64 - bits)).max(1);
            let q = next() % 65536;
            let a = q * b + next() % b;
            for divide in [div_16bit_quotient, div_16bit_quotient_narrow] {
                assert_eq!(divide(a, b), a / b, "{a} / {b}");
                // the edges of each quotient step
                assert_eq!(divide(q * b, b), q);
                if q > 0 {
                    assert_eq!(divide(q * b - 1, b), q - 1);
                }
            }
        }
        assert_eq!(div_16bit_quotient(5, 0), 0);
        assert_eq!(div_16bit_quotient_narrow(5, 0), 0);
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
