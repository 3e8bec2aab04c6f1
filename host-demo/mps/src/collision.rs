//! The collision model (Koshizuka et al. 1998; Lee et al. 2011): an approaching pair closer
//! than `collision_distance · l0` loses the approaching part of its relative normal velocity
//! up to the restitution `e`. Against walls and inflow particles (prescribed motion) the
//! water particle takes the whole impulse.

use super::neighbours::{NeighbourList, map_particles, offset};
use super::particles::Kind;

/// The collision model's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collisions {
    /// Distance below which an approaching pair collides, m.
    pub reach: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
}

impl Collisions {
    /// The velocity change of every water particle (zero for the others), m/s, and the
    /// collisions it took part in (a pair of water particles counted once, at its lower
    /// index).
    #[must_use]
    pub fn velocity_changes(
        &self,
        list: &NeighbourList,
        pos: &[[f64; 2]],
        vel: &[[f64; 2]],
        kind: &[Kind],
    ) -> Vec<([f64; 2], u64)> {
        let (reach, e) = (self.reach, self.restitution);
        map_particles(pos.len(), |i| {
            let mut du = [0.0, 0.0];
            let mut fired = 0u64;
            if kind[i] != Kind::Water {
                return (du, fired);
            }
            for &j in list.of(i) {
                let j = j as usize;
                if !kind[j].in_pressure_solve() {
                    continue;
                }
                let (d, r2) = offset(pos[i], pos[j]);
                if r2 >= reach * reach || r2 == 0.0 {
                    continue;
                }
                let r = r2.sqrt();
                let n = [d[0] / r, d[1] / r];
                let approach = (vel[i][0] - vel[j][0]) * n[0] + (vel[i][1] - vel[j][1]) * n[1];
                if approach <= 0.0 {
                    continue;
                }
                let share = if kind[j] == Kind::Water { 0.5 } else { 1.0 };
                let impulse = (1.0 + e) * share * approach;
                du[0] -= impulse * n[0];
                du[1] -= impulse * n[1];
                if kind[j] != Kind::Water || i < j {
                    fired += 1;
                }
            }
            (du, fired)
        })
    }
}
