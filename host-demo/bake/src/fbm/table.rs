//! The synthesised table: periodic and bilinear lookup, the monotonicity figures of SPEC §5,
//! and CSV output.

use std::io::{self, Write};
use std::path::Path;

/// A periodic `T × K` noise table, row-major (`values[i * slices + k] = N(i, k)`).
/// Made by [`synthesize`](super::synthesize) it has `max|N| = 1` exactly and zero mean up to rounding.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseTable {
    /// Rows `T` (time axis, noise rows).
    pub rows: usize,
    /// Columns `K` (slices).
    pub slices: usize,
    /// `N(i, k)` row-major, `rows · slices` entries, dimensionless.
    pub values: Vec<f64>,
}

/// How the fluctuation `F` relates to one table (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monotonicity {
    /// [`NoiseTable::max_drop`] of the table.
    pub max_drop: f64,
    /// `F · max_drop ≤ 1`: no slice line's frame ever decreases as τ grows.
    pub monotone: bool,
    /// Constraint (6), `F · max|N| ≤ 1`: the offset stays within one noise row.
    pub within_constraint6: bool,
}

impl NoiseTable {
    /// `N(row mod T, slice mod K)`: the table is periodic in both axes.
    pub fn at(&self, row: usize, slice: usize) -> f64 {
        self.values[(row % self.rows) * self.slices + slice % self.slices]
    }

    /// `N(i, k0 + fraction)` for integer row `i`: linear between slices `k0` and `k0 + 1`
    /// (mod K). [`Self::bilinear`] and [`Self::max_drop`] share this, so the slope that
    /// `max_drop` predicts is the slope the lookup has.
    fn along_slices(&self, row: usize, k0: usize, fraction: f64) -> f64 {
        let left = self.at(row, k0);
        let right = self.at(row, k0 + 1);
        left + fraction * (right - left)
    }

    /// Splits a periodic coordinate into `(integer cell in 0..period, fraction in [0, 1))`.
    fn split_periodic(coordinate: f64, period: usize) -> (usize, f64) {
        let wrapped = coordinate.rem_euclid(period as f64);
        let cell = wrapped.floor();
        let fraction = wrapped - cell;
        // rem_euclid of a tiny negative number can round up to `period` itself.
        let cell = (cell as usize) % period;
        (cell, fraction)
    }

    /// Bilinear lookup `N(τ, κ)`, periodic in τ (mod T) and κ (mod K) (SPEC §5).
    /// `tau` in noise rows, `kappa` in slices; both must be finite.
    pub fn bilinear(&self, tau: f64, kappa: f64) -> f64 {
        let (i0, ft) = Self::split_periodic(tau, self.rows);
        let (k0, fk) = Self::split_periodic(kappa, self.slices);
        let upper = self.along_slices(i0, k0, fk);
        let lower = self.along_slices(i0 + 1, k0, fk);
        upper + ft * (lower - upper)
    }

    /// Largest drop `N(i, κ) − N(i + 1, κ)` over every row `i` (including the wrap `T−1 → 0`)
    /// and every slice position a slice line samples: the real slices `κ = k` (`0 ≤ k < K`) and
    /// the inserted ones `κ = k + ½` (`0 ≤ k < K − 1`; no line lies at `K − ½`, Fig. 7).
    /// Along τ the bilinear lookup is linear within a row, so `τ + F·N(τ, κ)` has slope
    /// `1 − F·drop` there: the frames of all lines are monotone iff `F · max_drop ≤ 1`
    /// (SPEC §5). Without inserted slices the real-slice drops alone would do; this value is
    /// then a safe upper bound.
    pub fn max_drop(&self) -> f64 {
        let mut worst = f64::NEG_INFINITY;
        for i in 0..self.rows {
            for k in 0..self.slices {
                worst = worst.max(self.at(i, k) - self.at(i + 1, k));
                if k + 1 < self.slices {
                    let inserted_drop = self.along_slices(i, k, 0.5) - self.along_slices(i + 1, k, 0.5);
                    worst = worst.max(inserted_drop);
                }
            }
        }
        worst
    }

    /// `max|N|` (1 for a table from [`synthesize`](super::synthesize)).
    pub fn peak(&self) -> f64 {
        self.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// Checks the fluctuation `F` (≥ 0) against this table (SPEC §5: say which holds).
    pub fn monotonicity(&self, fluctuation: f64) -> Monotonicity {
        let max_drop = self.max_drop();
        Monotonicity {
            max_drop,
            monotone: fluctuation * max_drop <= 1.0,
            within_constraint6: fluctuation * self.peak() <= 1.0,
        }
    }
}

/// Writes the table as CSV: `T` lines of `K` comma-separated values, each printed with
/// Rust's shortest round-trip form (`{:?}`), so parsing gives back the same bits.
pub fn write_csv(table: &NoiseTable, path: impl AsRef<Path>) -> io::Result<()> {
    waveslice_files::write_with(path.as_ref(), |out| {
        for row in table.values.chunks(table.slices) {
            for (k, value) in row.iter().enumerate() {
                if k > 0 {
                    out.write_all(b",")?;
                }
                write!(out, "{value:?}")?;
            }
            out.write_all(b"\n")?;
        }
        Ok(())
    })
}
