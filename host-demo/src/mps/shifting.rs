//! Particle shifting, the stabilised model's regulariser (Xu et al. 2009; Lind et al. 2012;
//! for MPS, Duan et al. 2017; SPEC §2).
//!
//! After the correction, each water particle moves by `δr_i = −α l0² ∇C_i` with the
//! concentration gradient `∇C_i = (d/n0) Σ_j w_ij r_ij/|r_ij|²` over every neighbour within
//! the PND radius (walls and dummies included, so a wall does not push water away): away
//! from crowded neighbourhoods, towards sparse ones, which keeps the arrangement from
//! clumping under the corrected gradient. At a free-surface particle only the tangential
//! part `(I − n nᵀ) δr` is kept, or the surface would rise; `n` is the outward normal of the
//! neighbour vector, `−Σ w r̂/|Σ w r̂|` (SPEC's `−∇C/|∇C|` is parallel to `δr` itself, so
//! with it nothing would remain). The
//! shift is capped at [`MAX_SHIFT`]` · l0`. `α` is a constant: a scale tied to `|u|` (as in
//! Xu et al.) would vanish in still water, where the regulariser is needed most.
//! Velocities are not corrected for the shift.

use super::kernels::Kernels;
use super::neighbours::{NeighbourList, any_kind, map_particles, neighbours_within};
use super::particles::Kind;

/// Largest shift per step, in spacings.
pub const MAX_SHIFT: f64 = 0.1;

/// The shift of every water particle (zero for the others), m, for the shifting
/// coefficient `alpha` and the free-surface flags `surface`.
#[must_use]
pub fn shifts(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    kind: &[Kind],
    surface: &[bool],
    alpha: f64,
) -> Vec<[f64; 2]> {
    let re = kernels.re_pnd;
    let l0 = kernels.spacing;
    let scale = -alpha * l0 * l0 * kernels.gradient_coefficient();
    let cap = MAX_SHIFT * l0;
    map_particles(pos.len(), |i| {
        if kind[i] != Kind::Water {
            return [0.0, 0.0];
        }
        let (mut gx, mut gy) = (0.0, 0.0);
        let mut near_surface = surface[i];
        for (j, d, r2, w) in neighbours_within(list, pos, kind, i, re, any_kind) {
            gx += w * d[0] / r2;
            gy += w * d[1] / r2;
            near_surface |= surface[j];
        }
        let mut shift = [scale * gx, scale * gy];
        if near_surface && mode() != 0 {
            // The normal comes from the neighbour vector Σ w r̂ over the Laplacian radius
            // rather than from ∇C itself: δr is parallel to ∇C, so projecting it on the
            // plane normal to ∇C would always leave nothing.
            let (mut vx, mut vy) = (0.0, 0.0);
            for (_, d, r2, w) in neighbours_within(list, pos, kind, i, if mode() == 2 { re } else { kernels.re_laplacian }, any_kind) {
                let r = r2.sqrt();
                vx += w * d[0] / r;
                vy += w * d[1] / r;
            }
            let norm = vx.hypot(vy);
            if norm > 0.0 {
                let n = [-vx / norm, -vy / norm];
                let normal = shift[0] * n[0] + shift[1] * n[1];
                shift = [shift[0] - normal * n[0], shift[1] - normal * n[1]];
            }
        }
        let length = shift[0].hypot(shift[1]);
        if length > cap {
            shift = [shift[0] * cap / length, shift[1] * cap / length];
        }
        shift
    })
}

fn mode() -> u32 {
    std::env::var("WS_SHIFT").ok().and_then(|v| v.parse().ok()).unwrap_or(1)
}
