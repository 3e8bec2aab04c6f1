//! The source term of the pressure Poisson equation, per particle.
//!
//! The solve ([`super::pressure`]) is `Σ_j w_ij (p_i − p_j) = b_i` with
//! `b_i = −⟨∇²p⟩_i / (2d/(λ n0))`, and this module gives `⟨∇²p⟩_i` its models. With
//! `e_i = (n*_i − n0)/n0`:
//!
//! - **classic** (Koshizuka & Oka 1996): `⟨∇²p⟩ = −γ (ρ/Δt²) e`, optionally plus Tanaka &
//!   Masunaga's (2010) divergence `(ρ/Δt) ∇·u*`;
//! - **stabilised** (Khayyer & Gotoh 2009 "HS", 2011 "ECS", SPEC §2): the PND rate
//!   `D_i = (Dn/Dt)_i = −Σ_j re (r_ij · u*_ij)/|r_ij|³` and
//!   `⟨∇²p⟩ = −(ρ/(n0 Δt)) [D + |e| D + |D| e] − γ (ρ/Δt²) e`. The two error-compensating
//!   terms vanish where the PND is right, so scatter of the PND does not kick still water;
//!   the small PND-deviation term (γ ≈ 0.01, amendment 3) restores a PND that has drifted,
//!   which the rate terms alone never do (they scale with `D` ≈ 0 in calm water).

use super::kernels::Kernels;
use super::neighbours::{NeighbourList, any_kind, map_particles, neighbours_within, pressure_neighbours};
use super::particles::{Kind, Particles};
use super::scene::{Model, SimulationParams};

/// What the source needs besides the particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceParameters {
    /// ρ, kg/m³.
    pub density: f64,
    /// Δt, s.
    pub dt: f64,
    /// γ of the PND-deviation term.
    pub pnd_weight: f64,
}

/// `b_i` of the model `params.model` for every particle, from the predicted positions and
/// velocities and their PND `pnd`.
#[must_use]
pub fn of_model(
    kernels: &Kernels,
    params: &SimulationParams,
    list: &NeighbourList,
    particles: &Particles,
    pnd: &[f64],
    dt: f64,
) -> Vec<f64> {
    let p = params;
    let (pos, vel, kind) = (&particles.position, &particles.velocity, &particles.kind);
    let params = SourceParameters { density: p.density, dt, pnd_weight: p.pnd_source_weight() };
    match p.model {
        Model::Classic => {
            let divergence = p.mixed_source.then(|| divergence(kernels, list, pos, vel, kind));
            classic(kernels, &params, kind, pnd, divergence.as_deref())
        }
        Model::Stabilised => {
            let rate = pnd_rate(kernels, list, pos, vel, kind);
            stabilised(kernels, &params, kind, pnd, &rate)
        }
    }
}

/// `b_i` of the classic model for every particle in the pressure solve (0 for dummies):
/// `γ ρ/(Δt² L) e_i`, minus `ρ/(Δt L) ∇·u*_i` when `divergence` is given.
#[must_use]
pub fn classic(
    kernels: &Kernels,
    params: &SourceParameters,
    kind: &[Kind],
    pnd: &[f64],
    divergence: Option<&[f64]>,
) -> Vec<f64> {
    let n0 = kernels.n0_pnd;
    let l = kernels.laplacian_coefficient();
    let pnd_scale = params.pnd_weight * params.density / (params.dt * params.dt * l);
    let divergence_scale = params.density / (params.dt * l);
    (0..pnd.len())
        .map(|i| {
            if !kind[i].in_pressure_solve() {
                return 0.0;
            }
            let div = divergence.map_or(0.0, |d| d[i]);
            pnd_scale * (pnd[i] - n0) / n0 - divergence_scale * div
        })
        .collect()
}

/// Velocity divergence `d/n0 Σ (u_j − u_i)·(r_j − r_i) w / r²` (1/s) with the PND radius
/// over the pressure neighbours, for Tanaka & Masunaga's mixed source.
#[must_use]
pub fn divergence(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    vel: &[[f64; 2]],
    kind: &[Kind],
) -> Vec<f64> {
    let re = kernels.re_pnd;
    let c = kernels.gradient_coefficient();
    map_particles(pos.len(), |i| {
        if !kind[i].in_pressure_solve() {
            return 0.0;
        }
        let mut sum = 0.0;
        for (j, d, r2, w) in pressure_neighbours(list, pos, kind, i, re) {
            let du = [vel[j][0] - vel[i][0], vel[j][1] - vel[i][1]];
            sum += (du[0] * d[0] + du[1] * d[1]) * w / r2;
        }
        c * sum
    })
}

/// The PND rate `(Dn/Dt)_i = −Σ_j re (r_ij · u_ij)/|r_ij|³` (1/s) over every neighbour
/// within the PND radius: the time derivative of `n_i = Σ w(|r_ij|)` for the velocities
/// `u`, since `dw/dr = −re/r²` and `d|r_ij|/dt = r_ij · u_ij / |r_ij|`.
#[must_use]
pub fn pnd_rate(
    kernels: &Kernels,
    list: &NeighbourList,
    pos: &[[f64; 2]],
    vel: &[[f64; 2]],
    kind: &[Kind],
) -> Vec<f64> {
    let re = kernels.re_pnd;
    map_particles(pos.len(), |i| {
        if !kind[i].in_pressure_solve() {
            return 0.0;
        }
        let mut sum = 0.0;
        for (j, d, r2, _) in neighbours_within(list, pos, kind, i, re, any_kind) {
            let du = [vel[j][0] - vel[i][0], vel[j][1] - vel[i][1]];
            sum += (d[0] * du[0] + d[1] * du[1]) / (r2 * r2.sqrt());
        }
        -re * sum
    })
}

/// `b_i` of the stabilised model for every particle in the pressure solve (0 for dummies),
/// from the PND `n*` and the PND rate `D` of the predicted state.
#[must_use]
pub fn stabilised(
    kernels: &Kernels,
    params: &SourceParameters,
    kind: &[Kind],
    pnd: &[f64],
    rate: &[f64],
) -> Vec<f64> {
    let n0 = kernels.n0_pnd;
    let l = kernels.laplacian_coefficient();
    let rate_scale = params.density / (n0 * params.dt * l);
    let pnd_scale = params.pnd_weight * params.density / (params.dt * params.dt * l);
    (0..pnd.len())
        .map(|i| {
            if !kind[i].in_pressure_solve() {
                return 0.0;
            }
            let e = (pnd[i] - n0) / n0;
            let d = rate[i];
            rate_scale * (d + e.abs() * d + d.abs() * e) + pnd_scale * e
        })
        .collect()
}
