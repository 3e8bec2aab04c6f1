//! The fBm table in fixed point: periodic bilinear lookup and the monotonicity check (SPEC §4–5).
//!
//! The table is synthesised on the host in float64 and stored in Q1.14 (`|N| <= 1` is 16384).
//! Slice positions are handled in *doubled* slice units `κ2 = 2κ`: even `κ2` is a real slice
//! `k = κ2 / 2`, odd `κ2` the inserted slice halfway to the next one, whose noise value is
//! the mean of its two neighbours (bilinear in κ at exactly ½). To keep that exact, lookups
//! return *doubled* values (`2N`, "Q15").

use zerocopy::little_endian::I16;

pub use crate::fixed_point::Q14_ONE;
use crate::invariant::held;

/// `round(v · 2^14)` clamped to `[-16384, 16384]`: the stored form of a noise value.
/// Bake-time only.
pub fn to_q14(v: f64) -> i16 {
    let scaled = libm::floor(v * Q14_ONE as f64 + 0.5);
    if scaled.is_nan() { 0 } else { scaled.clamp(-(Q14_ONE as f64), Q14_ONE as f64) as i16 }
}

/// Whether a fluctuation F keeps every slice's frames monotone for this table (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Monotonicity {
    /// `max (N(i, κ) − N(i+1, κ))` over every row (the wrap included) and every real and
    /// inserted κ, doubled (Q1.15 of the drop).
    pub max_drop_q15: i32,
    /// `max |N|` in Q1.14.
    pub max_abs_q14: i32,
    /// `F · max_drop <= 1`: no slice's frame ever goes backwards as τ grows.
    pub monotone: bool,
    /// Constraint (6), `F · max|N| <= 1`: every offset stays within one noise row.
    pub within_one_row: bool,
}

/// A periodic view of a Q1.14 noise table of `rows × slices` entries.
///
/// Only [`new`](Self::new) builds one, so every view holds `rows · slices > 0` values and
/// every lookup finds its entry.
#[derive(Debug, Clone, Copy)]
pub struct NoiseLookup<'a> {
    values: &'a [I16],
    rows: u32,
    slices: u32,
}

impl<'a> NoiseLookup<'a> {
    /// A one-entry zero table: the fallback of a lookup whose table was checked earlier.
    pub(crate) const ZERO: NoiseLookup<'static> = NoiseLookup { values: &[I16::ZERO], rows: 1, slices: 1 };

    /// A view over `values` (row-major); `None` unless `values.len() == rows · slices > 0`.
    pub fn new(values: &'a [I16], rows: u16, slices: u16) -> Option<Self> {
        let (rows, slices) = (rows as u32, slices as u32);
        if rows == 0 || slices == 0 || values.len() as u64 != rows as u64 * slices as u64 {
            return None;
        }
        Some(NoiseLookup { values, rows, slices })
    }

    /// `N(row mod T, slice mod K)` in Q1.14.
    #[inline]
    fn at(&self, row: u32, slice: u32) -> i32 {
        let index = (row % self.rows) as usize * self.slices as usize + (slice % self.slices) as usize;
        held(self.values.get(index).map(|v| v.get() as i32), 0, "a view holds rows · slices values")
    }

    /// Noise rows `row mod T` and `(row mod T + 1) mod T`, the two a clock in row `row`
    /// interpolates, each `K` entries long (`None` only if the view is not `rows · K` long,
    /// which [`new`](Self::new) rules out).
    #[inline]
    pub(crate) fn rows_at<const K: usize>(&self, row: u32) -> Option<(&'a [I16; K], &'a [I16; K])> {
        if self.slices as usize != K {
            return None;
        }
        let r0 = row % self.rows;
        let r1 = r0.wrapping_add(1) % self.rows;
        let row_of = |r: u32| {
            let start = r as usize * K;
            self.values.get(start..start + K).and_then(|v| <&[I16; K]>::try_from(v).ok())
        };
        row_of(r0).zip(row_of(r1))
    }

    /// `2 · N(row, κ2 / 2)`: exact for real and inserted slices (see the module docs).
    #[inline]
    pub fn doubled(&self, row: u32, kappa2: u32) -> i32 {
        let k = kappa2 / 2;
        if kappa2.is_multiple_of(2) { 2 * self.at(row, k) } else { self.at(row, k) + self.at(row, k + 1) }
    }

    /// `2 · N(τ, κ)`, bilinear and periodic in τ, in Q31 (`2^31` is `2 · 1.0`... i.e. the
    /// doubled Q1.14 value times the Q16 weights): exact, no rounding.
    ///
    /// `N(τ) = N(i) · (1 − f) + N(i + 1) · f` with `i = floor(τ)`, `f = frac(τ)` in Q16.
    #[inline]
    pub fn sample_doubled_q31(&self, tau_q16: u32, kappa2: u32) -> i64 {
        let row = tau_q16 >> 16;
        let frac = (tau_q16 & 0xFFFF) as i64;
        let a = self.doubled(row, kappa2) as i64;
        let b = self.doubled(row.wrapping_add(1) % self.rows, kappa2) as i64;
        a * (65536 - frac) + b * frac
    }

    /// The largest `|N|`, Q1.14.
    pub fn max_abs_q14(&self) -> i32 {
        self.values.iter().map(|v| (v.get() as i32).abs()).max().unwrap_or(0)
    }

    /// Checks `fluctuation_q14` (F in Q2.14) against this table (SPEC §5): exact integers.
    pub fn monotonicity(&self, fluctuation_q14: u16) -> Monotonicity {
        let mut max_drop = i32::MIN;
        for row in 0..self.rows {
            for kappa2 in 0..2 * self.slices {
                let drop = self.doubled(row, kappa2) - self.doubled((row + 1) % self.rows, kappa2);
                max_drop = max_drop.max(drop);
            }
        }
        let max_abs = self.max_abs_q14();
        let f = fluctuation_q14 as i64;
        Monotonicity {
            max_drop_q15: max_drop,
            max_abs_q14: max_abs,
            // F (Q14) · drop (Q15) <= 1.0 (Q29)
            monotone: f * max_drop as i64 <= 1 << 29,
            // F (Q14) · |N| (Q14) <= 1.0 (Q28)
            within_one_row: f * max_abs as i64 <= 1 << 28,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use zerocopy::FromBytes;

    fn table(values: &[i16]) -> [u8; 64] {
        let mut bytes = [0u8; 64];
        for (i, v) in values.iter().enumerate() {
            bytes[2 * i..2 * i + 2].copy_from_slice(&v.to_le_bytes());
        }
        bytes
    }

    #[test]
    fn lookup_is_bilinear_and_periodic_in_both_axes() {
        // 2 rows × 3 slices
        let bytes = table(&[0, 16384, -16384, 8192, 0, 4096]);
        let values = <[I16]>::ref_from_bytes(&bytes[..12]).unwrap();
        let noise = NoiseLookup::new(values, 2, 3).unwrap();
        // real slice 1 at row 0: 2N = 32768, × 65536 at f = 0
        assert_eq!(noise.sample_doubled_q31(0, 2), 32768 * 65536);
        // halfway in τ between rows 0 and 1 of slice 1: (16384 + 0) / 2
        assert_eq!(noise.sample_doubled_q31(1 << 15, 2), 16384 * 65536);
        // periodic in τ: row 2 is row 0
        assert_eq!(noise.sample_doubled_q31(2 << 16, 2), noise.sample_doubled_q31(0, 2));
        // inserted slice between slices 2 and 0 (wraps in κ): N(0,2) + N(0,0) = -16384
        assert_eq!(noise.doubled(0, 5), -16384);
        // τ between the last row and the first (wrap)
        assert_eq!(noise.sample_doubled_q31((1 << 16) + (1 << 15), 0), 2 * 8192 * 32768);
    }

    #[test]
    fn monotonicity_threshold_is_exact() {
        // one slice, drop of 1.0 between row 0 (0.5) and row 1 (-0.5)
        let bytes = table(&[8192, -8192]);
        let values = <[I16]>::ref_from_bytes(&bytes[..4]).unwrap();
        let noise = NoiseLookup::new(values, 2, 1).unwrap();
        let at_one = noise.monotonicity(1 << 14);
        assert_eq!(at_one.max_drop_q15, 32768);
        assert!(at_one.monotone);
        assert!(!noise.monotonicity((1 << 14) + 1).monotone);
        assert!(at_one.within_one_row);
        assert_eq!(to_q14(1.0), 16384);
        assert_eq!(to_q14(-2.0), -16384);
        assert_eq!(to_q14(0.5 / 16384.0), 1);
    }
}
