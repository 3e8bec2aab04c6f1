//! Particles, the lattice they start on, and the fills that place walls and water on it
//! (a scene's use of them is [`super::geometry`]).
//!
//! Every particle starts on a square lattice of spacing `l0` with its centre at
//! `((i + ½) l0, (j + ½) l0)`, so that a wall face lies half a spacing from the particle
//! centres on either side of it: the water column of width `a` holds exactly `a / l0`
//! columns, and `x = 0`, `y = 0` are wall faces (Koshizuka & Oka 1996 place walls the same way).
//!
//! Walls are `wall_layers` layers of wall particles, which take part in the pressure Poisson
//! equation, backed by `dummy_layers` of dummy particles that only complete the PND of the
//! wall particles (SPEC §2: total thickness ≥ `re`).

/// What a particle is, which decides the equations it takes part in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Kind {
    /// Water: integrated, pressure-solved, classified and output.
    Water = 0,
    /// Water in the inflow buffer of the ripple channel: pressure-solved and output, but
    /// moved kinematically at the inflow velocity.
    Inflow = 1,
    /// Fixed wall particle: in the pressure solve, never moves.
    Wall = 2,
    /// Fixed dummy particle: counts in the PND only.
    Dummy = 3,
    /// Wall particle of the moving piston: in the pressure solve, moved by the stroke.
    PistonWall = 4,
    /// Dummy particle of the moving piston.
    PistonDummy = 5,
    /// Water in the outflow buffer of the ripple channel: moved kinematically at the
    /// outflow velocity until it leaves through the outlet.
    Outflow = 6,
}

impl Kind {
    /// Water or inflow water.
    #[inline]
    #[must_use]
    pub fn is_fluid(self) -> bool {
        matches!(self, Kind::Water | Kind::Inflow | Kind::Outflow)
    }

    /// Takes part in the pressure Poisson equation (water and wall particles).
    #[inline]
    #[must_use]
    pub fn in_pressure_solve(self) -> bool {
        !matches!(self, Kind::Dummy | Kind::PistonDummy)
    }

    /// Wall or dummy particle of the piston.
    #[inline]
    #[must_use]
    pub fn is_piston(self) -> bool {
        matches!(self, Kind::PistonWall | Kind::PistonDummy)
    }

    /// The byte stored in checkpoints.
    #[must_use]
    pub fn to_byte(self) -> u8 {
        self as u8
    }

    /// Inverse of [`Kind::to_byte`].
    #[must_use]
    pub fn from_byte(byte: u8) -> Option<Self> {
        Some(match byte {
            0 => Kind::Water,
            1 => Kind::Inflow,
            2 => Kind::Wall,
            3 => Kind::Dummy,
            4 => Kind::PistonWall,
            5 => Kind::PistonDummy,
            6 => Kind::Outflow,
            _ => return None,
        })
    }
}

/// All particles of a run, as parallel arrays (structure of arrays, for cache-friendly loops).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Positions `[x, y]`, m.
    pub position: Vec<[f64; 2]>,
    /// Velocities `[vx, vy]`, m/s.
    pub velocity: Vec<[f64; 2]>,
    /// Kinds.
    pub kind: Vec<Kind>,
    /// Pressure of the last solve, Pa (the warm start of the next solve).
    pub pressure: Vec<f64>,
}

impl Particles {
    /// Number of particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends one particle at rest with zero pressure.
    pub fn push(&mut self, kind: Kind, position: [f64; 2], velocity: [f64; 2]) {
        self.position.push(position);
        self.velocity.push(velocity);
        self.kind.push(kind);
        self.pressure.push(0.0);
    }

    /// Removes particle `i` by moving the last particle into its slot.
    pub fn swap_remove(&mut self, i: usize) {
        self.position.swap_remove(i);
        self.velocity.swap_remove(i);
        self.kind.swap_remove(i);
        self.pressure.swap_remove(i);
    }

    /// Number of particles whose kind satisfies `pred`.
    #[must_use]
    pub fn count(&self, pred: impl Fn(Kind) -> bool) -> usize {
        self.kind.iter().filter(|k| pred(**k)).count()
    }

    /// Reorders all arrays so that new particle `k` is old particle `order[k]`.
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let permuted: Vec<T> = order.iter().map(|&o| v[o as usize]).collect();
            *v = permuted;
        }
        apply(&mut self.position, order);
        apply(&mut self.velocity, order);
        apply(&mut self.kind, order);
        apply(&mut self.pressure, order);
    }
}

/// An axis-aligned rectangle `[x0, x1] × [y0, y1]`, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge, m.
    pub x0: f64,
    /// Bottom edge, m.
    pub y0: f64,
    /// Right edge, m.
    pub x1: f64,
    /// Top edge, m.
    pub y1: f64,
}

impl Rect {
    /// True when `p` lies inside or on the edge.
    #[must_use]
    pub fn contains(&self, p: [f64; 2]) -> bool {
        p[0] >= self.x0 && p[0] <= self.x1 && p[1] >= self.y0 && p[1] <= self.y1
    }
}

/// Lattice index range `[first, last)` of the cells whose centres `(i + ½) l0` lie in `[from, to)`.
#[must_use]
pub fn lattice_range(from: f64, to: f64, spacing: f64) -> std::ops::Range<i64> {
    let first = (from / spacing - 0.5).ceil() as i64;
    let last = (to / spacing - 0.5).ceil() as i64;
    first..last
}

/// Centre of lattice cell `i`, m.
#[inline]
#[must_use]
pub fn lattice_centre(i: i64, spacing: f64) -> f64 {
    (i as f64 + 0.5) * spacing
}

/// Builder for walls made of layered lattice particles.
#[derive(Debug, Clone, Copy)]
pub struct WallLayers {
    /// Spacing `l0`, m.
    pub spacing: f64,
    /// Layers of wall particles (in the pressure solve).
    pub wall: usize,
    /// Layers of dummy particles behind them.
    pub dummy: usize,
}

impl WallLayers {
    /// Total thickness of a wall, m.
    #[must_use]
    pub fn thickness(&self) -> f64 {
        (self.wall + self.dummy) as f64 * self.spacing
    }

    /// Fills the lattice cells of `outer` that lie outside `hole`, each layer (counted from the
    /// hole outwards, by the larger of the x and y distance so that corners are filled) as wall
    /// or dummy. `solid_kind`/`dummy_kind` choose fixed or piston particles.
    pub fn fill_around(
        &self,
        particles: &mut Particles,
        outer: Rect,
        hole: Rect,
        solid_kind: Kind,
        dummy_kind: Kind,
    ) {
        let l0 = self.spacing;
        for i in lattice_range(outer.x0, outer.x1, l0) {
            let x = lattice_centre(i, l0);
            for j in lattice_range(outer.y0, outer.y1, l0) {
                let y = lattice_centre(j, l0);
                let dx = (hole.x0 - x).max(x - hole.x1).max(0.0);
                let dy = (hole.y0 - y).max(y - hole.y1).max(0.0);
                let outside = dx.max(dy);
                if outside <= 0.0 {
                    continue;
                }
                // Centres sit at (k − ½) l0 outside the hole for layer k.
                let layer = (outside / l0 + 0.5).round() as usize;
                let kind = if layer <= self.wall { solid_kind } else { dummy_kind };
                particles.push(kind, [x, y], [0.0, 0.0]);
            }
        }
    }

    /// Fills the lattice cells of a solid block `block` (an obstacle): cells within
    /// `wall` layers of its boundary are wall particles, deeper ones dummy particles.
    pub fn fill_block(&self, particles: &mut Particles, block: Rect) {
        let l0 = self.spacing;
        for i in lattice_range(block.x0, block.x1, l0) {
            let x = lattice_centre(i, l0);
            for j in lattice_range(block.y0, block.y1, l0) {
                let y = lattice_centre(j, l0);
                let depth = (x - block.x0).min(block.x1 - x).min(block.y1 - y);
                let layer = (depth / l0 + 0.5).round() as usize;
                let kind = if layer <= self.wall { Kind::Wall } else { Kind::Dummy };
                particles.push(kind, [x, y], [0.0, 0.0]);
            }
        }
    }
}

/// Fills the lattice cells of `region` with water at rest, skipping cells for which `skip`
/// is true.
pub fn fill_water(particles: &mut Particles, region: Rect, spacing: f64, skip: impl Fn([f64; 2]) -> bool) {
    for i in lattice_range(region.x0, region.x1, spacing) {
        let x = lattice_centre(i, spacing);
        for j in lattice_range(region.y0, region.y1, spacing) {
            let p = [x, lattice_centre(j, spacing)];
            if !skip(p) {
                particles.push(Kind::Water, p, [0.0, 0.0]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_range_counts_cells_in_interval() {
        assert_eq!(lattice_range(0.0, 1.0, 0.1).count(), 10);
        assert_eq!(lattice_range(-0.4, 0.0, 0.1).count(), 4);
    }

    #[test]
    fn tank_walls_have_requested_layers() {
        let layers = WallLayers { spacing: 1.0, wall: 2, dummy: 2 };
        let mut p = Particles::default();
        let hole = Rect { x0: 0.0, y0: 0.0, x1: 10.0, y1: 5.0 };
        let outer = Rect { x0: -4.0, y0: -4.0, x1: 14.0, y1: 5.0 };
        layers.fill_around(&mut p, outer, hole, Kind::Wall, Kind::Dummy);
        // Bottom: 18 wide × 4 deep; sides: 2 × 4 wide × 5 high.
        assert_eq!(p.len(), 18 * 4 + 2 * 4 * 5);
        // Wall: the 2-layer ring [-2, 12] × [-2, 5] minus the hole.
        assert_eq!(p.count(|k| k == Kind::Wall), 14 * 7 - 10 * 5);
    }
}
