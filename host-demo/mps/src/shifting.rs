//! Particle shifting, the stabilised model's regulariser (Xu et al. 2009; Lind et al. 2012;
//! for MPS, Duan et al. 2017; SPEC §2).
//!
//! After the correction, each water particle moves by `δr_i = −α l0² ∇C_i` with the
//! concentration gradient `∇C_i = (d/n0) Σ_j w_ij r_ij/|r_ij|²` over every neighbour within
//! the PND radius (walls and dummies included, so a wall does not push water away): away
//! from crowded neighbourhoods, towards sparse ones, which keeps the arrangement from
//! clumping under the corrected gradient. Near the free surface (a free-surface particle,
//! or one with a free-surface neighbour) only the tangential part `(I − n nᵀ) δr` is kept,
//! or the surface would rise; the outward normal `n` comes from a line fit through the
//! free-surface particles around it (`surface_normal`), which is exact for a flat surface
//! however disordered the water below is. (SPEC's `n = −∇C/|∇C|` is parallel to `δr`
//! itself, so with it nothing would remain; the neighbour vector, tried next, tilts with
//! the disorder below a flat surface and moved it by a quarter of the tangential shift.)
//! The shift is capped at [`MAX_SHIFT`]` · l0`. SPEC §2 asks for a constant `α`, since a
//! scale tied to `|u|` (as in Xu et al.) would vanish in still water. Measured, though, the
//! shift keeps still water moving in proportion to `α`, while the particle-scale damping
//! ([`super::damping`]) keeps it calm without shifting; and the dam break needs the full `α`.
//! So each step uses [`coefficient`]: `α` scaled by the step's Courant number.
//! Velocities are not corrected for the shift.

use super::kernels::Kernels;
use super::neighbours::{NeighbourList, any_kind, map_particles, neighbours_within};
use super::particles::Kind;

/// Largest shift per step, in spacings.
pub const MAX_SHIFT: f64 = 0.1;

/// Courant number of the fastest water particle at which shifting reaches its full
/// coefficient: half the guard's limit.
pub const FULL_SHIFTING_COURANT: f64 = 0.1;

/// The step's shifting coefficient: `α · min(1, C / FULL_SHIFTING_COURANT)` for the Courant
/// number `C` of the fastest water particle (after Xu et al. 2009, whose shift scales with
/// `u_max Δt`). Violent flow needs the full α, or the dam break blows up at the guard's
/// Courant limit; still water needs almost none, since the damping keeps it calm and
/// shifting itself keeps it moving (2.7 mm/s rms at a constant α = 0.02, docs/mps.md).
#[must_use]
pub fn coefficient(alpha: f64, courant: f64) -> f64 {
    alpha * (courant / FULL_SHIFTING_COURANT).clamp(0.0, 1.0)
}

/// The shift of every water particle (zero for the others), m, for the shifting
/// coefficient `alpha` and the free-surface flags `surface`; `list` must hold the
/// neighbours within the PND radius, `wide` those within the Laplacian radius.
#[must_use]
#[allow(clippy::too_many_arguments)] // the particle arrays, two lists and two settings
pub fn shifts(
    kernels: &Kernels,
    list: &NeighbourList,
    wide: &NeighbourList,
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
        if near_surface && let Some(n) = surface_normal(kernels, wide, pos, kind, surface, i) {
            let normal = shift[0] * n[0] + shift[1] * n[1];
            shift = [shift[0] - normal * n[0], shift[1] - normal * n[1]];
        }
        let length = shift[0].hypot(shift[1]);
        if length > cap {
            shift = [shift[0] * cap / length, shift[1] * cap / length];
        }
        shift
    })
}

/// The outward unit normal of the free surface near particle `i`: perpendicular to the
/// principal direction of the free-surface particles within the Laplacian radius (a line
/// fit, exact for a flat surface whatever the water below it does), pointing away from the
/// water (against the neighbour vector `Σ w r̂`). `None` where the surface particles do not
/// define a direction (fewer than three, or no dominant direction) and the neighbour vector
/// vanishes.
fn surface_normal(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    kind: &[Kind],
    surface: &[bool],
    i: usize,
) -> Option<[f64; 2]> {
    let re = kernels.re_laplacian;
    let is_surface = |j: usize| surface[j] && kind[j].is_fluid();
    // First pass: the neighbour vector and the centroid of the surface particles (offsets
    // from particle i, which counts itself when it is one of them).
    let (mut vx, mut vy) = (0.0, 0.0);
    let mut count = usize::from(surface[i]);
    let (mut mx, mut my) = (0.0, 0.0);
    for (j, d, r2, w) in neighbours_within(list, pos, kind, i, re, any_kind) {
        let r = r2.sqrt();
        vx += w * d[0] / r;
        vy += w * d[1] / r;
        if is_surface(j) {
            mx += d[0];
            my += d[1];
            count += 1;
        }
    }
    let inward = vx.hypot(vy);
    if inward == 0.0 {
        return None;
    }
    let fallback = [-vx / inward, -vy / inward];
    if count < 3 {
        return Some(fallback);
    }
    mx /= count as f64;
    my /= count as f64;
    // Second pass: their covariance about the centroid.
    let (mut cxx, mut cxy, mut cyy) = if surface[i] { (mx * mx, mx * my, my * my) } else { (0.0, 0.0, 0.0) };
    for (j, d, _, _) in neighbours_within(list, pos, kind, i, re, any_kind) {
        if is_surface(j) {
            let (x, y) = (d[0] - mx, d[1] - my);
            cxx += x * x;
            cxy += x * y;
            cyy += y * y;
        }
    }
    // Eigenvalues of the 2×2 covariance; the tangent is the eigenvector of the larger one.
    let half_trace = 0.5 * (cxx + cyy);
    let root = (0.25 * (cxx - cyy).powi(2) + cxy * cxy).sqrt();
    let (large, small) = (half_trace + root, half_trace - root);
    if large <= 0.0 || small > 0.25 * large {
        return Some(fallback);
    }
    let tangent = if cxy.abs() > 0.0 {
        [large - cyy, cxy]
    } else if cxx >= cyy {
        [1.0, 0.0]
    } else {
        [0.0, 1.0]
    };
    let length = tangent[0].hypot(tangent[1]);
    let mut n = [-tangent[1] / length, tangent[0] / length];
    if n[0] * fallback[0] + n[1] * fallback[1] < 0.0 {
        n = [-n[0], -n[1]];
    }
    Some(n)
}
