//! The coarse level of the pressure solve's two-level preconditioner.
//!
//! Jacobi alone removes the short-wavelength part of the error quickly and the long-wavelength
//! part slowly: the stabilised model's rate source is smooth, so its solves needed about
//! twice the iterations of the classic PND source (127 against 67 per step on the paper-sized
//! dam break). The unknowns are grouped into aggregates (square cells of
//! [`AGGREGATE_SPACINGS`] spacings, piecewise-constant prolongation `Z`), the Galerkin coarse
//! matrix `A_c = Zᵀ A Z` is factorised once per solve (dense Cholesky, a few hundred rows at
//! most), and the preconditioner is the additive `M⁻¹ = D⁻¹ + Z A_c⁻¹ Zᵀ`, symmetric positive
//! definite like `A`. Every sum runs in a fixed order, so the solve stays independent of the
//! thread count.

use std::collections::HashMap;

/// Side of an aggregate, in particle spacings.
pub const AGGREGATE_SPACINGS: f64 = 8.0;

/// Largest coarse system that is factorised; with more aggregates the solve runs with
/// Jacobi alone (the dense factorisation grows as the cube).
pub const MAX_AGGREGATES: usize = 600;

/// The aggregates and the Cholesky factor of `A_c`.
#[derive(Debug, Clone, Default)]
pub struct CoarseSpace {
    /// Aggregate of each unknown.
    aggregate: Vec<u32>,
    /// Number of aggregates.
    size: usize,
    /// Lower Cholesky factor of `A_c`, row-major `size × size`.
    factor: Vec<f64>,
}

impl CoarseSpace {
    /// Groups the unknowns at `positions` into square cells of side `cell` (m), numbered in
    /// the order of their first unknown.
    #[must_use]
    pub fn aggregates(positions: impl Iterator<Item = [f64; 2]>, cell: f64) -> (Vec<u32>, usize) {
        let mut index: HashMap<(i64, i64), u32> = HashMap::new();
        let aggregate = positions
            .map(|p| {
                let key = ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64);
                let next = index.len() as u32;
                *index.entry(key).or_insert(next)
            })
            .collect();
        (aggregate, index.len())
    }

    /// The coarse space of the CSR matrix (`row_start`, `column`, `value`) for the
    /// aggregates `aggregate` (`size` of them); None when `A_c` is not positive definite in
    /// floating point or too large, and the solve then runs with Jacobi alone.
    #[must_use]
    pub fn new(
        aggregate: Vec<u32>,
        size: usize,
        row_start: &[u32],
        column: &[u32],
        value: &[f32],
    ) -> Option<Self> {
        if size == 0 || size > MAX_AGGREGATES {
            return None;
        }
        let mut a = vec![0.0f64; size * size];
        for (row, &agg) in aggregate.iter().enumerate() {
            let (from, to) = (row_start[row] as usize, row_start[row + 1] as usize);
            let base = agg as usize * size;
            for k in from..to {
                a[base + aggregate[column[k] as usize] as usize] += f64::from(value[k]);
            }
        }
        let factor = cholesky(a, size)?;
        Some(CoarseSpace { aggregate, size, factor })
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
        let n = self.size;
        let l = &self.factor;
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i * n + k] * b[k];
            }
            b[i] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= l[k * n + i] * b[k];
            }
            b[i] = s / l[i * n + i];
        }
    }
}

/// Dense Cholesky `A = L Lᵀ` of a symmetric `n × n` row-major matrix; None unless every
/// pivot is positive and finite.
fn cholesky(mut a: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            a[i * n + j] = 0.0;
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
