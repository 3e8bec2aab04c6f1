//! What a particle's PND-radius neighbourhood looks like, in one pass over its list: the
//! PND `n`, the normalised neighbour vector of the geometric free-surface test, and the
//! moment matrix of Khayyer & Gotoh's corrected gradient (SPEC §2).
//!
//! With `r_ij = r_j − r_i` and `w_ij = w(|r_ij|)` (`re = re_pnd`):
//!
//! - PND `n_i = Σ_j w_ij` over every neighbour (water, wall and dummy);
//! - neighbour vector `a_i = |Σ_j w_ij r_ij/|r_ij|| / Σ_j w_ij` over the same neighbours: 0
//!   inside a lattice, whatever its PND, and 0.29–0.42 on a lattice's top row, so it tells a
//!   free surface from a compressed or rarefied interior (1 for a particle without neighbours);
//! - moment matrix `M_i = (1/n0) Σ_j w_ij r_ij ⊗ r_ij / |r_ij|²` over the pressure neighbours
//!   (the ones the gradient sums over): `I/2` inside a lattice, so that its inverse
//!   `C_i = M_i⁻¹` turns the gradient model into the classic `d/n0` form there and makes it
//!   exact for a linear field on any arrangement.

use super::kernels::Kernels;
use super::neighbours::{NeighbourList, any_kind, map_particles, neighbours_within};
use super::particles::Kind;

/// The neighbourhood sums of every particle (dummy particles get zeros).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Neighbourhood {
    /// PND `n_i`.
    pub pnd: Vec<f64>,
    /// Neighbour vector `Σ w r̂ / Σ w` (points into the water; `[0, 0]` without neighbours).
    pub vector: Vec<[f64; 2]>,
    /// Its length `a_i` (1 without neighbours).
    pub asymmetry: Vec<f64>,
    /// `M_i` as `[xx, xy, yy]`.
    pub moment: Vec<[f64; 3]>,
}

/// The sums of one particle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sums {
    /// PND.
    pub pnd: f64,
    /// Neighbour vector `Σ w r̂ / Σ w`.
    pub vector: [f64; 2],
    /// Its length (1 without neighbours).
    pub asymmetry: f64,
    /// Moment matrix `[xx, xy, yy]`.
    pub moment: [f64; 3],
}

/// The sums of particle `i` (the single-particle form, for tests and lattices).
#[must_use]
pub fn sums_of(kernels: &Kernels, list: &NeighbourList, pos: &[[f64; 2]], kind: &[Kind], i: usize) -> Sums {
    let re = kernels.re_pnd;
    let (mut n, mut vx, mut vy) = (0.0, 0.0, 0.0);
    let mut m = [0.0; 3];
    for (j, d, r2, w) in neighbours_within(list, pos, kind, i, re, any_kind) {
        n += w;
        let r = r2.sqrt();
        vx += w * d[0] / r;
        vy += w * d[1] / r;
        if kind[j].in_pressure_solve() {
            let e = w / r2;
            m[0] += e * d[0] * d[0];
            m[1] += e * d[0] * d[1];
            m[2] += e * d[1] * d[1];
        }
    }
    let scale = 1.0 / kernels.n0_pnd;
    let vector = if n > 0.0 { [vx / n, vy / n] } else { [0.0, 0.0] };
    Sums {
        pnd: n,
        vector,
        asymmetry: if n > 0.0 { vx.hypot(vy) / n } else { 1.0 },
        moment: [m[0] * scale, m[1] * scale, m[2] * scale],
    }
}

impl Neighbourhood {
    /// The sums of every non-dummy particle.
    #[must_use]
    pub fn measure(kernels: &Kernels, list: &NeighbourList, pos: &[[f64; 2]], kind: &[Kind]) -> Self {
        let sums = map_particles(pos.len(), |i| {
            if kind[i].in_pressure_solve() { sums_of(kernels, list, pos, kind, i) } else { Sums::default() }
        });
        Neighbourhood {
            pnd: sums.iter().map(|s| s.pnd).collect(),
            vector: sums.iter().map(|s| s.vector).collect(),
            asymmetry: sums.iter().map(|s| s.asymmetry).collect(),
            moment: sums.iter().map(|s| s.moment).collect(),
        }
    }
}

/// Determinant of a symmetric 2×2 matrix `[xx, xy, yy]`.
#[inline]
#[must_use]
pub fn determinant(m: [f64; 3]) -> f64 {
    m[0] * m[2] - m[1] * m[1]
}
