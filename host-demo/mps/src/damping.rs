//! Particle-scale velocity damping (a discrete hyperviscosity) of the stabilised model.
//!
//! With the neighbour average operator `S(φ)_i = Σ_j w_ij (φ_j − φ_i) / Σ_j w_ij` over the
//! fluid neighbours within the PND radius, every water particle's velocity becomes
//! `u_i − β S(S(u))_i` each step. `S` is a discrete Laplacian (`S(φ) ≈ 0.3 l0² ∇²φ` for a
//! smooth field), so `S∘S` acts like `∇⁴`: it damps an alternating (particle-scale)
//! velocity field by about `β · 1.6` per step and a wave of length `L` by about
//! `β · 0.1 (2π l0 / L)⁴` per step, a factor `(L / 2 l0)⁴` less (6 · 10⁶ for a 1 m wave at
//! `l0` = 1 cm). The physical viscosity (`∇²`, damping ∝ k²) cannot tell the two apart: at
//! the strength that calms still water (1e-3 m²/s) it also takes 60 % off a 1 m wave in 12 s.
//! The position moves with the velocity change, as in the pressure correction.

use super::kernels::Kernels;
use super::neighbours::{NeighbourList, map_particles, neighbours_within};
use super::particles::Kind;

/// `S(φ)` of every fluid particle (zero for the others).
fn neighbour_difference(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    kind: &[Kind],
    field: &[[f64; 2]],
) -> Vec<[f64; 2]> {
    let re = kernels.re_pnd;
    map_particles(pos.len(), |i| {
        if !kind[i].is_fluid() {
            return [0.0, 0.0];
        }
        let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
        for (j, _, _, w) in neighbours_within(list, pos, kind, i, re, Kind::is_fluid) {
            sx += w * (field[j][0] - field[i][0]);
            sy += w * (field[j][1] - field[i][1]);
            sw += w;
        }
        if sw > 0.0 { [sx / sw, sy / sw] } else { [0.0, 0.0] }
    })
}

/// The velocity change `−β S(S(u))` of every water particle (zero for the others), m/s.
#[must_use]
pub fn velocity_changes(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    vel: &[[f64; 2]],
    kind: &[Kind],
    beta: f64,
) -> Vec<[f64; 2]> {
    let once = neighbour_difference(kernels, list, pos, kind, vel);
    let twice = neighbour_difference(kernels, list, pos, kind, &once);
    twice
        .iter()
        .zip(kind)
        .map(|(s, k)| if *k == Kind::Water { [-beta * s[0], -beta * s[1]] } else { [0.0, 0.0] })
        .collect()
}
