//! The pressure Poisson equation (PPE) and its solver.
//!
//! `⟨∇²p⟩_i = s_i` with the Laplacian model `2d/(λ n0) Σ_j (p_j − p_i) w(r_ij)` and the
//! source `s_i` of the model ([`super::source`]; Koshizuka & Oka 1996, eq. 17:
//! `s_i = −(ρ/Δt²)(n*_i − n0)/n0`). Free-surface particles ([`super::surface`]) carry the
//! Dirichlet condition `p = 0` and drop out of the unknowns; wall particles stay in, dummy
//! particles are not in the system at all. Divided by the Laplacian coefficient the system is
//!
//! ```text
//! Σ_j w_ij (p_i − p_j) = b_i = −s_i / (2d/(λ n0))
//! ```
//!
//! whose matrix (diagonal `Σ_j w_ij` over all pressure neighbours, off-diagonal `−w_ij` for
//! unknown neighbours) is symmetric, and positive definite when every connected group of
//! unknowns touches a Dirichlet particle. It is stored in CSR form and solved by conjugate
//! gradients with a two-level preconditioner (Jacobi plus the coarse level of
//! [`super::coarse`]), warm-started from the last pressure. All
//! parallel reductions go through fixed-size chunks summed in order, so the solution is the
//! same on any thread count.

use rayon::prelude::*;

use super::coarse::{AGGREGATE_SPACINGS, CoarseSpace};
use super::kernels::Kernels;
use super::neighbours::{CHUNK, NeighbourList, offset, weight_squared};
use super::particles::Kind;

/// Rows per parallel task in the solver: small enough that the tasks of a pass spread evenly
/// over the threads (with 2 048 rows, the 6 201 unknowns at the end of the paper-sized dam
/// break's throughput run made four tasks, 2 048 + 2 048 rows on one core against
/// 2 048 + 57 on the other: 12.6 instead of 8.9 ms of solve per step), large enough to
/// amortise scheduling; fixed, so the reduction order never depends on the thread count.
const SOLVE_CHUNK: usize = 256;

/// Marker for "not an unknown" in the particle → unknown map.
const NOT_UNKNOWN: u32 = u32::MAX;

/// The assembled PPE for one step.
#[derive(Debug, Clone, Default)]
pub struct PressureSystem {
    /// Particle index of each unknown.
    pub particle: Vec<u32>,
    row_start: Vec<u32>,
    column: Vec<u32>,
    /// Matrix entries in f32: the solve is bound by memory traffic, and rounding the
    /// entries (relative 6e-8, identically for `A_ij` and `A_ji`) keeps the matrix symmetric.
    value: Vec<f32>,
    inverse_diagonal: Vec<f64>,
    /// Right-hand side, Pa (after dividing by the Laplacian coefficient: Pa × m⁰).
    pub rhs: Vec<f64>,
    /// The coarse level of the preconditioner (None: Jacobi alone).
    coarse: Option<CoarseSpace>,
}

/// What one solve took.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveStats {
    /// Unknowns in the system.
    pub unknowns: usize,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Final residual `‖b − A p‖ / ‖b‖`.
    pub relative_residual: f64,
}

/// The solver hit its iteration cap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotConverged {
    /// Iterations done.
    pub iterations: usize,
    /// Relative residual reached.
    pub relative_residual: f64,
}

impl PressureSystem {
    /// Assembles the PPE from the predicted positions and the neighbour lists (built with
    /// at least the Laplacian radius): the unknowns are the particles with `is_unknown`
    /// (the others in the pressure solve are Dirichlet `p = 0`), and `source[i]` is the
    /// right-hand side `b_i` of particle `i` ([`super::source`]).
    #[must_use]
    pub fn assemble(
        kernels: &Kernels,
        neighbours: &NeighbourList,
        positions: &[[f64; 2]],
        kinds: &[Kind],
        is_unknown: &[bool],
        source: &[f64],
    ) -> Self {
        let mut unknown = vec![NOT_UNKNOWN; positions.len()];
        let mut particle = Vec::new();
        for i in 0..positions.len() {
            if kinds[i].in_pressure_solve() && is_unknown[i] {
                unknown[i] = particle.len() as u32;
                particle.push(i as u32);
            }
        }
        let re = kernels.re_laplacian;
        type Rows = (Vec<u32>, Vec<f32>, Vec<u32>, Vec<f64>, Vec<f64>);
        let chunks: Vec<Rows> = particle
            .par_chunks(CHUNK)
            .map(|rows| {
                let mut cols = Vec::with_capacity(rows.len() * 28);
                let mut vals = Vec::with_capacity(rows.len() * 28);
                let mut counts = Vec::with_capacity(rows.len());
                let mut inv_diag = Vec::with_capacity(rows.len());
                let mut rhs = Vec::with_capacity(rows.len());
                for &i in rows {
                    let i = i as usize;
                    let p = positions[i];
                    let mut diagonal = 0.0;
                    let before = cols.len();
                    cols.push(unknown[i]);
                    vals.push(0.0);
                    for &j in neighbours.of(i) {
                        let j = j as usize;
                        if !kinds[j].in_pressure_solve() {
                            continue;
                        }
                        // The square root only inside the support: most list entries of the
                        // skinned Laplacian-radius list lie outside it.
                        let w = weight_squared(offset(p, positions[j]).1, re);
                        if w == 0.0 {
                            continue;
                        }
                        diagonal += w;
                        if unknown[j] != NOT_UNKNOWN {
                            cols.push(unknown[j]);
                            vals.push(-w as f32);
                        }
                    }
                    vals[before] = diagonal as f32;
                    counts.push((cols.len() - before) as u32);
                    inv_diag.push(if diagonal > 0.0 { 1.0 / f64::from(diagonal as f32) } else { 0.0 });
                    rhs.push(source[i]);
                }
                (cols, vals, counts, inv_diag, rhs)
            })
            .collect();
        let mut system = PressureSystem { particle, ..Self::default() };
        system.row_start.push(0);
        for (cols, vals, counts, inv_diag, rhs) in chunks {
            for n in counts {
                let last = *system.row_start.last().unwrap_or(&0);
                system.row_start.push(last + n);
            }
            system.column.extend_from_slice(&cols);
            system.value.extend_from_slice(&vals);
            system.inverse_diagonal.extend_from_slice(&inv_diag);
            system.rhs.extend_from_slice(&rhs);
        }
        let (aggregate, size) = CoarseSpace::aggregates(
            system.particle.iter().map(|&i| positions[i as usize]),
            AGGREGATE_SPACINGS * kernels.spacing,
        );
        system.coarse = CoarseSpace::new(aggregate, size, &system.row_start, &system.column, &system.value);
        system
    }

    /// Aggregates of the coarse level (0 when the solve uses Jacobi alone).
    #[must_use]
    pub fn coarse_size(&self) -> usize {
        self.coarse.as_ref().map_or(0, CoarseSpace::size)
    }

    /// `u = M⁻¹ r` with the two-level preconditioner, returning `r · u`.
    fn precondition(&self, coarse: &CoarseSpace, r: &[f64], u: &mut [f64]) -> f64 {
        let partial: Vec<Vec<f64>> = r
            .par_chunks(SOLVE_CHUNK)
            .enumerate()
            .map(|(c, rs)| {
                let mut sums = vec![0.0; coarse.size()];
                coarse.restrict_into(c * SOLVE_CHUNK, rs, &mut sums);
                sums
            })
            .collect();
        let mut y = vec![0.0; coarse.size()];
        for sums in &partial {
            for (a, b) in y.iter_mut().zip(sums) {
                *a += b;
            }
        }
        coarse.solve_in_place(&mut y);
        let dots: Vec<f64> = u
            .par_chunks_mut(SOLVE_CHUNK)
            .enumerate()
            .map(|(c, us)| {
                let mut ru = 0.0;
                for (k, uk) in us.iter_mut().enumerate() {
                    let row = c * SOLVE_CHUNK + k;
                    *uk = self.inverse_diagonal[row] * r[row] + y[coarse.aggregate_of(row)];
                    ru += r[row] * *uk;
                }
                ru
            })
            .collect();
        dots.iter().sum()
    }

    /// Number of unknowns.
    #[must_use]
    pub fn unknowns(&self) -> usize {
        self.particle.len()
    }

    /// Number of stored matrix entries.
    #[must_use]
    pub fn nonzeros(&self) -> usize {
        self.value.len()
    }

    #[inline]
    fn row_times(&self, row: usize, x: &[f64]) -> f64 {
        let (a, b) = (self.row_start[row] as usize, self.row_start[row + 1] as usize);
        let (cols, vals) = (&self.column[a..b], &self.value[a..b]);
        // Four accumulators hide the floating-point add latency; the order is still fixed.
        let mut acc = [0.0f64; 4];
        let mut col4 = cols.chunks_exact(4);
        let mut val4 = vals.chunks_exact(4);
        for (c, v) in (&mut col4).zip(&mut val4) {
            for k in 0..4 {
                acc[k] += f64::from(v[k]) * x[c[k] as usize];
            }
        }
        for (&c, &v) in col4.remainder().iter().zip(val4.remainder()) {
            acc[0] += f64::from(v) * x[c as usize];
        }
        (acc[0] + acc[1]) + (acc[2] + acc[3])
    }

    /// `y = A x`.
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        y.par_chunks_mut(SOLVE_CHUNK).enumerate().for_each(|(c, ys)| {
            for (k, y) in ys.iter_mut().enumerate() {
                *y = self.row_times(c * SOLVE_CHUNK + k, x);
            }
        });
    }

    /// Solves `A x = b` by preconditioned conjugate gradients, starting from `x` (the warm
    /// start), to `‖b − A x‖ ≤ tolerance ‖b‖`. The preconditioner is Jacobi plus the coarse
    /// level of [`super::coarse`] when the assembly could build one.
    ///
    /// This is the Chronopoulos & Gear (1989) arrangement of CG: both inner products of an
    /// iteration come from the same two passes over the vectors, so each iteration has two
    /// parallel passes (one of them the matrix product) instead of three.
    ///
    /// # Errors
    /// [`NotConverged`] after `max_iterations` iterations.
    pub fn solve(
        &self,
        x: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<SolveStats, NotConverged> {
        let n = self.unknowns();
        let b_norm = ordered_sum(&self.rhs, |c| c.iter().map(|v| v * v).sum()).sqrt();
        if n == 0 || b_norm == 0.0 {
            x.iter_mut().for_each(|v| *v = 0.0);
            return Ok(SolveStats { unknowns: n, iterations: 0, relative_residual: 0.0 });
        }
        let mut r = vec![0.0; n];
        self.multiply(x, &mut r);
        r.par_iter_mut().zip(self.rhs.par_iter()).for_each(|(r, b)| *r = b - *r);
        let mut u: Vec<f64> =
            r.par_iter().zip(self.inverse_diagonal.par_iter()).map(|(r, d)| r * d).collect();
        if let Some(coarse) = &self.coarse {
            self.precondition(coarse, &r, &mut u);
        }
        let mut w = vec![0.0; n];
        let mut delta = self.multiply_dot(&u, &mut w);
        let mut gamma = ordered_dot(&r, &u);
        let mut r_norm = ordered_sum(&r, |c| c.iter().map(|v| v * v).sum()).sqrt();
        if r_norm <= tolerance * b_norm {
            return Ok(SolveStats { unknowns: n, iterations: 0, relative_residual: r_norm / b_norm });
        }
        let mut alpha = gamma / delta;
        let mut beta = 0.0;
        let mut p = vec![0.0; n];
        let mut s = vec![0.0; n];
        let mut iterations = 0;
        loop {
            iterations += 1;
            // p = u + βp, s = w + βs, x += αp, r −= αs, u = D⁻¹r, with r·r and r·u.
            let sums: Vec<(f64, f64)> = x
                .par_chunks_mut(SOLVE_CHUNK)
                .zip(r.par_chunks_mut(SOLVE_CHUNK))
                .zip(u.par_chunks_mut(SOLVE_CHUNK))
                .zip(p.par_chunks_mut(SOLVE_CHUNK).zip(s.par_chunks_mut(SOLVE_CHUNK)))
                .enumerate()
                .map(|(c, (((xs, rs), us), (ps, ss)))| {
                    let (mut rr, mut ru) = (0.0, 0.0);
                    let ws = &w[c * SOLVE_CHUNK..c * SOLVE_CHUNK + xs.len()];
                    let ds = &self.inverse_diagonal[c * SOLVE_CHUNK..c * SOLVE_CHUNK + xs.len()];
                    for k in 0..xs.len() {
                        ps[k] = us[k] + beta * ps[k];
                        ss[k] = ws[k] + beta * ss[k];
                        xs[k] += alpha * ps[k];
                        rs[k] -= alpha * ss[k];
                        us[k] = ds[k] * rs[k];
                        rr += rs[k] * rs[k];
                        ru += rs[k] * us[k];
                    }
                    (rr, ru)
                })
                .collect();
            let (rr, mut gamma_new) = sums.iter().fold((0.0, 0.0), |a, s| (a.0 + s.0, a.1 + s.1));
            if let Some(coarse) = &self.coarse {
                // The fused pass gave u = D⁻¹ r; the coarse level needs all of r first.
                gamma_new = self.precondition(coarse, &r, &mut u);
            }
            r_norm = rr.sqrt();
            if r_norm <= tolerance * b_norm {
                break;
            }
            if iterations == max_iterations || !r_norm.is_finite() {
                return Err(NotConverged { iterations, relative_residual: r_norm / b_norm });
            }
            delta = self.multiply_dot(&u, &mut w);
            beta = gamma_new / gamma;
            let denominator = delta - beta * gamma_new / alpha;
            if denominator <= 0.0 || !denominator.is_finite() {
                return Err(NotConverged { iterations, relative_residual: r_norm / b_norm });
            }
            alpha = gamma_new / denominator;
            gamma = gamma_new;
        }
        Ok(SolveStats { unknowns: n, iterations, relative_residual: r_norm / b_norm })
    }

    /// `y = A x`, returning `x · y` (one pass, fixed reduction order).
    fn multiply_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let partial: Vec<f64> = y
            .par_chunks_mut(SOLVE_CHUNK)
            .enumerate()
            .map(|(c, ys)| {
                let mut s = 0.0;
                for (k, yv) in ys.iter_mut().enumerate() {
                    let row = c * SOLVE_CHUNK + k;
                    *yv = self.row_times(row, x);
                    s += *yv * x[row];
                }
                s
            })
            .collect();
        partial.iter().sum()
    }
}

/// Sum of `f(chunk)` over fixed-size chunks, added in chunk order (thread-count independent).
fn ordered_sum(v: &[f64], f: impl Fn(&[f64]) -> f64 + Sync + Send) -> f64 {
    let partial: Vec<f64> = v.par_chunks(CHUNK).map(f).collect();
    partial.iter().sum()
}

/// `a · b` with the fixed chunked reduction order.
fn ordered_dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(CHUNK)
        .zip(b.par_chunks(CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(x, y)| x * y).sum())
        .collect();
    partial.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1D Poisson matrix tridiag(−1, 2, −1) built by hand in the CSR layout.
    fn poisson_1d(n: usize) -> PressureSystem {
        let mut s = PressureSystem::default();
        s.row_start.push(0);
        for i in 0..n {
            s.column.push(i as u32);
            s.value.push(2.0f32);
            if i > 0 {
                s.column.push(i as u32 - 1);
                s.value.push(-1.0);
            }
            if i + 1 < n {
                s.column.push(i as u32 + 1);
                s.value.push(-1.0);
            }
            s.row_start.push(s.column.len() as u32);
            s.inverse_diagonal.push(0.5);
            s.particle.push(i as u32);
            s.rhs.push(1.0);
        }
        s
    }

    #[test]
    fn pcg_solves_poisson_to_tolerance() {
        let n = 300;
        let s = poisson_1d(n);
        let mut x = vec![0.0; n];
        let stats = s.solve(&mut x, 1e-13, 5000).expect("converges");
        // Exact solution of −u'' = 1 with u(0) = u(n+1) = 0 on the grid: i(n+1−i)/2.
        for (i, v) in x.iter().enumerate() {
            let k = (i + 1) as f64;
            let exact = k * ((n + 1) as f64 - k) / 2.0;
            assert!((v - exact).abs() <= 1e-6 * exact.max(1.0), "row {i}: {v} vs {exact}");
        }
        assert!(stats.iterations > 0);
    }

    #[test]
    fn pcg_reports_non_convergence() {
        let s = poisson_1d(400);
        let mut x = vec![0.0; 400];
        let err = s.solve(&mut x, 1e-12, 3).expect_err("3 iterations cannot do");
        assert_eq!(err.iterations, 3);
        assert!(err.relative_residual > 1e-12);
    }
}
