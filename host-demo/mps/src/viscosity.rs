//! The explicit part of a step: viscosity `ν∇²u` (the Laplacian model of Koshizuka & Oka)
//! and gravity, giving the predicted velocity `u*` of every water particle.

use super::kernels::Kernels;
use super::neighbours::{NeighbourList, map_particles, pressure_neighbours};
use super::particles::Kind;

/// The explicit forces per unit mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExplicitForces {
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Gravitational acceleration along −y, m/s².
    pub gravity: f64,
}

impl ExplicitForces {
    /// `u* = u + Δt (ν∇²u − g ŷ)` of every water particle; the other particles keep their
    /// velocity.
    #[must_use]
    pub fn predicted_velocities(
        &self,
        kernels: &Kernels,
        list: &NeighbourList,
        pos: &[[f64; 2]],
        vel: &[[f64; 2]],
        kind: &[Kind],
        dt: f64,
    ) -> Vec<[f64; 2]> {
        let viscous = self.kinematic_viscosity * kernels.laplacian_coefficient();
        let re = kernels.re_laplacian;
        let g = self.gravity;
        map_particles(pos.len(), |i| {
            if kind[i] != Kind::Water {
                return vel[i];
            }
            let (mut ax, mut ay) = (0.0, 0.0);
            for (j, _, _, w) in pressure_neighbours(list, pos, kind, i, re) {
                ax += (vel[j][0] - vel[i][0]) * w;
                ay += (vel[j][1] - vel[i][1]) * w;
            }
            [vel[i][0] + dt * viscous * ax, vel[i][1] + dt * (viscous * ay - g)]
        })
    }
}
