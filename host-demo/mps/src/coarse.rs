//! The coarse level of the pressure solve's two-level preconditioner.
//!
//! Jacobi alone removes the short-wavelength part of the error quickly and the long-wavelength
//! part slowly: the stabilised model's rate source is smooth, so its solves needed about
//! twice the iterations of the classic PND source (127 against 67 per step on the paper-sized
//! dam break). The unknowns are grouped into aggregates (square cells of
//! [`AGGREGATE_SPACINGS`] spacings, piecewise-constant prolongation `Z`), the Galerkin coarse
//! matrix `A_c = Zᵀ A Z` is factorised once per solve (banded Cholesky: the cells are
//! numbered so that the band is as narrow as the water body is thin), and the preconditioner is the additive `M⁻¹ = D⁻¹ + Z A_c⁻¹ Zᵀ`, symmetric positive
//! definite like `A`. Every sum runs in a fixed order, so the solve stays independent of the
//! thread count.

use std::collections::HashMap;

/// Side of an aggregate, in particle spacings.
pub const AGGREGATE_SPACINGS: f64 = 8.0;

/// Work limit of the coarse factorisation, `n (b + 1)²` multiply-adds for `n` aggregates of
/// bandwidth `b` (about 2 ms): past it the solve runs with Jacobi alone.
pub const MAX_FACTOR_WORK: usize = 4_000_000;

/// The aggregates and the banded Cholesky factor of `A_c`.
#[derive(Debug, Clone, Default)]
pub struct CoarseSpace {
    /// Aggregate of each unknown.
    aggregate: Vec<u32>,
    /// Number of aggregates.
    size: usize,
    /// Bandwidth of `A_c`: `A_c[i][j] = 0` for `|i − j| > band`.
    band: usize,
    /// Lower Cholesky factor in band storage: `L[i][j]` at `i (band + 1) + (i − j)`.
    factor: Vec<f64>,
}

impl CoarseSpace {
    /// Groups the unknowns at `positions` into square cells of side `cell` (m). The cells
    /// are numbered along the longer side of their bounding box, across the shorter side
    /// first, so that `A_c` has the bandwidth of the shorter side (a few cells for a long,
    /// shallow tank).
    #[must_use]
    pub fn aggregates(positions: impl Iterator<Item = [f64; 2]>, cell: f64) -> (Vec<u32>, usize) {
        let keys: Vec<(i64, i64)> =
            positions.map(|p| ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64)).collect();
        let (mut x0, mut x1, mut y0, mut y1) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
        for &(x, y) in &keys {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        let wide = x1 - x0 >= y1 - y0;
        let order = |&(x, y): &(i64, i64)| if wide { (x, y) } else { (y, x) };
        let mut cells: Vec<(i64, i64)> = keys.iter().map(order).collect();
        cells.sort_unstable();
        cells.dedup();
        let index: HashMap<(i64, i64), u32> = cells.iter().enumerate().map(|(k, &c)| (c, k as u32)).collect();
        let aggregate = keys.iter().map(|key| index[&order(key)]).collect();
        (aggregate, cells.len())
    }

    /// The coarse space of the CSR matrix (`row_start`, `column`, `value`) for the
    /// aggregates `aggregate` (`size` of them); None when `A_c` is not positive definite in
    /// floating point or too costly to factorise, and the solve then runs with Jacobi alone.
    #[must_use]
    pub fn new(
        aggregate: Vec<u32>,
        size: usize,
        row_start: &[u32],
        column: &[u32],
        value: &[f32],
    ) -> Option<Self> {
        if size == 0 {
            return None;
        }
        let mut band = 0;
        for (row, &agg) in aggregate.iter().enumerate() {
            for &c in &column[row_start[row] as usize..row_start[row + 1] as usize] {
                band = band.max(agg.abs_diff(aggregate[c as usize]) as usize);
            }
        }
        if size.saturating_mul((band + 1).pow(2)) > MAX_FACTOR_WORK {
            return None;
        }
        let width = band + 1;
        let mut a = vec![0.0f64; size * width];
        for (row, &agg) in aggregate.iter().enumerate() {
            for k in row_start[row] as usize..row_start[row + 1] as usize {
                let other = aggregate[column[k] as usize];
                if other <= agg {
                    a[agg as usize * width + (agg - other) as usize] += f64::from(value[k]);
                }
            }
        }
        let factor = banded_cholesky(a, size, band)?;
        Some(CoarseSpace { aggregate, size, band, factor })
    }

    /// Number of aggregates.
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }

    /// Aggregate of unknown `row`.
    #[inline]
    #[must_use]
    pub fn aggregate_of(&self, row: usize) -> usize {
        self.aggregate[row] as usize
    }

    /// Adds `r`'s rows `offset..offset + r.len()` into the coarse vector `sums` (`Zᵀ r` of
    /// that block).
    pub fn restrict_into(&self, offset: usize, r: &[f64], sums: &mut [f64]) {
        for (k, v) in r.iter().enumerate() {
            sums[self.aggregate[offset + k] as usize] += v;
        }
    }

    /// Solves `A_c y = b` in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, w, l) = (self.size, self.band + 1, &self.factor);
        for i in 0..n {
            let mut s = b[i];
            for j in i.saturating_sub(self.band)..i {
                s -= l[i * w + (i - j)] * b[j];
            }
            b[i] = s / l[i * w];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n.min(i + w) {
                s -= l[k * w + (k - i)] * b[k];
            }
            b[i] = s / l[i * w];
        }
    }
}

/// Cholesky `A = L Lᵀ` of a symmetric positive definite band matrix given by its lower band
/// (`a[i (band + 1) + (i − j)] = A[i][j]`), in place; None unless every pivot is positive and
/// finite.
fn banded_cholesky(mut a: Vec<f64>, n: usize, band: usize) -> Option<Vec<f64>> {
    let w = band + 1;
    for j in 0..n {
        let mut d = a[j * w];
        for k in j.saturating_sub(band)..j {
            d -= a[j * w + (j - k)].powi(2);
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        a[j * w] = d;
        for i in j + 1..n.min(j + w) {
            let mut s = a[i * w + (i - j)];
            for k in i.saturating_sub(band)..j {
                s -= a[i * w + (i - k)] * a[j * w + (j - k)];
            }
            a[i * w + (i - j)] = s / d;
        }
    }
    Some(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_a_small_spd_system() {
        // A = [[4, 2, 0], [2, 5, 1], [0, 1, 3]] as a CSR matrix with one unknown per aggregate.
        let row_start = [0u32, 2, 5, 7];
        let column = [0u32, 1, 0, 1, 2, 1, 2];
        let value = [4.0f32, 2.0, 2.0, 5.0, 1.0, 1.0, 3.0];
        let space = CoarseSpace::new(vec![0, 1, 2], 3, &row_start, &column, &value).expect("SPD");
        let x = [1.0, -2.0, 0.5];
        let mut b = [4.0 * x[0] + 2.0 * x[1], 2.0 * x[0] + 5.0 * x[1] + x[2], x[1] + 3.0 * x[2]];
        space.solve_in_place(&mut b);
        for k in 0..3 {
            assert!((b[k] - x[k]).abs() < 1e-12, "{b:?}");
        }
    }

    #[test]
    fn an_indefinite_coarse_matrix_is_refused() {
        let row_start = [0u32, 2, 4];
        let column = [0u32, 1, 0, 1];
        let value = [1.0f32, 2.0, 2.0, 1.0];
        assert!(CoarseSpace::new(vec![0, 1], 2, &row_start, &column, &value).is_none());
    }
}
