//! The pressure gradient of the correction step, per water particle.
//!
//! - **classic** (Koshizuka & Oka 1996): `∇p_i = d/n0 Σ_j (p_j − p̂_i) r_ij w_ij / |r_ij|²`
//!   with the neighbourhood minimum `p̂_i = min(p_i, min_j p_j)`, so every pair repels.
//! - **corrected** (Khayyer & Gotoh 2011, SPEC §2): `∇p_i = (1/n0) C_i Σ_j w_ij (p_j − p_i)
//!   r_ij/|r_ij|²` with `C_i = M_i⁻¹` ([`super::neighbourhood`]): exact for a linear
//!   pressure on any arrangement, and without the neighbourhood minimum, whose repulsion
//!   shears a square lattice in a hydrostatic field (docs/mps.md). Two amendments of the
//!   prototype make it run: it applies at the free surface too (a flat top row has `det M ≈ 0.107` against
//!   0.25 inside, so the fallback threshold is [`MIN_DETERMINANT`]); and each wall
//!   neighbour takes the pressure `p_i + ρ g (y_i − y_j)`, a hydrostatic mirror of particle
//!   `i`, instead of its own solved pressure, which (0 above the waterline, 40–60 Pa in the
//!   outer layer) kicks corner particles sideways. Below the threshold (a few neighbours:
//!   splash) the classic form is used. Without a repulsive term the form is tensile
//!   unstable at the particle scale; the stabilised model's damping ([`super::damping`])
//!   takes that role.

use super::kernels::Kernels;
use super::neighbourhood::determinant;
use super::neighbours::{NeighbourList, map_particles, pressure_neighbours};
use super::particles::Kind;

/// `det M_i` below which the corrected gradient falls back to the classic form.
pub const MIN_DETERMINANT: f64 = 0.05;

/// Inputs of the corrected gradient besides the particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectedGradient {
    /// ρ, kg/m³ (for the hydrostatic mirror of wall pressures).
    pub density: f64,
    /// g, m/s².
    pub gravity: f64,
}

/// Classic gradient of every water particle (zero for the others), Pa/m.
#[must_use]
pub fn classic(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    kind: &[Kind],
    pressure: &[f64],
) -> Vec<[f64; 2]> {
    let re = kernels.re_pnd;
    let c = kernels.gradient_coefficient();
    map_particles(pos.len(), |i| {
        if kind[i] != Kind::Water {
            return [0.0, 0.0];
        }
        let s = minimum_sum(
            pressure[i],
            pressure_neighbours(list, pos, kind, i, re).map(|(j, d, r2, w)| (pressure[j], d, w / r2)),
        );
        [c * s[0], c * s[1]]
    })
}

/// `Σ (p_j − p̂) e_j d_j` with `p̂ = min(p_own, min p_j)` over `(p_j, d_j, e_j)`, in one
/// pass: `Σ p_j e_j d_j − p̂ Σ e_j d_j`.
fn minimum_sum(p_own: f64, terms: impl Iterator<Item = (f64, [f64; 2], f64)>) -> [f64; 2] {
    let mut p_min = p_own;
    let (mut ax, mut ay, mut bx, mut by) = (0.0, 0.0, 0.0, 0.0);
    for (p, d, e) in terms {
        p_min = p_min.min(p);
        ax += p * e * d[0];
        ay += p * e * d[1];
        bx += e * d[0];
        by += e * d[1];
    }
    [ax - p_min * bx, ay - p_min * by]
}

impl CorrectedGradient {
    /// Corrected gradient of every water particle (zero for the others), Pa/m, with the
    /// moment matrices `moment` of the same positions.
    #[must_use]
    pub fn evaluate(
        &self,
        kernels: &Kernels,
        list: &NeighbourList,
        pos: &[[f64; 2]],
        kind: &[Kind],
        pressure: &[f64],
        moment: &[[f64; 3]],
    ) -> Vec<[f64; 2]> {
        let re = kernels.re_pnd;
        let rho_g = self.density * self.gravity;
        map_particles(pos.len(), |i| {
            if kind[i] != Kind::Water {
                return [0.0, 0.0];
            }
            let p_i = pressure[i];
            let y_i = pos[i][1];
            let terms = pressure_neighbours(list, pos, kind, i, re).map(|(j, d, r2, w)| {
                let p_j = if is_wall(kind[j]) { p_i + rho_g * (y_i - pos[j][1]) } else { pressure[j] };
                (p_j, d, w / r2)
            });
            let m = moment[i];
            let det = determinant(m);
            if det < MIN_DETERMINANT {
                let s = minimum_sum(p_i, terms);
                let c = kernels.gradient_coefficient();
                return [c * s[0], c * s[1]];
            }
            let s = terms.fold([0.0, 0.0], |a, (p_j, d, e)| {
                [a[0] + (p_j - p_i) * e * d[0], a[1] + (p_j - p_i) * e * d[1]]
            });
            // C = M⁻¹ = [yy, −xy; −xy, xx] / det, and ∇p = (1/n0) C s.
            let scale = 1.0 / (kernels.n0_pnd * det);
            [scale * (m[2] * s[0] - m[1] * s[1]), scale * (m[0] * s[1] - m[1] * s[0])]
        })
    }
}

/// A wall particle (fixed or piston), whose pressure the corrected gradient mirrors.
#[inline]
fn is_wall(kind: Kind) -> bool {
    matches!(kind, Kind::Wall | Kind::PistonWall)
}
