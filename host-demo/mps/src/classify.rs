//! Classification of water particles, eq. (4) of the paper, and frame extraction.
//!
//! Eq. (4) on the PND `n` at the end of a step [δ1 = 0.49, δ2 = 0.96]: splash if
//! `n < δ1 n0`, surface if `δ1 n0 ≤ n ≤ δ2 n0`, deep if `n > δ2 n0`. Only surface and
//! splash particles leave the simulation (SPEC §2).
//!
//! PND alone calls interior water surface wherever its PND scatters, so the stabilised model
//! adds two geometric conditions (SPEC §2):
//!
//! - a particle is surface or splash only if it also passes the free-surface test's
//!   geometric half ([`SurfaceTest::is_open`]: neighbour vector above θ, or PND below
//!   0.85 n0);
//! - a splash particle must not touch a boundary: no wall, dummy, piston or inflow/outflow
//!   buffer particle within [`BOUNDARY_CONTACT_WITHIN`]` · l0`. Where the free surface meets a
//!   wall (the contact line, and the water the piston leaves behind as it retreats) the PND is
//!   low because the wall's own particles stop short of the water, and where it meets the
//!   ripple channel's inflow buffer the buffer's kinematic top steps against the free water:
//!   neither is water made thin or thrown into the air;
//! - a splash particle's open side must face up ([`faces_up`]): on the face of a steep front
//!   or under a curling lip the PND is low because of the wave's shape.
//!
//! Eq. (4)'s low PND is what the paper calls "splash-like particles": water that is thin or
//! airborne (a sharpening crest, a spilling tip, spray, a detached droplet). An earlier rule
//! also wanted no other water particle within 1.5 `l0` (fully detached droplets only); with
//! the stabilised PND it let almost nothing through, even in breaking waves (SPEC §7), so it
//! went. Still water keeps none: the small and the paper-sized still tanks make no splash
//! particle in any frame (the `still_water_makes_no_splash` test, `waveslice gallery`).
//!
//! In both models the kinematic particles of the ripple channel's inflow and outflow
//! buffers (which include particles just recycled into the inlet) are never splash: their
//! open end is a boundary, not a spray. They are surface only on top of the buffer, i.e.
//! where the downward part of their neighbour vector passes the test (the open end's
//! sideways part does not count).

use waveslice_frames::SurfaceFrame;

use super::neighbourhood::Neighbourhood;
use super::neighbours::{NeighbourList, offset};
use super::particles::{Kind, Particles};
use super::scene::{Model, SimulationParams};
use super::surface::SurfaceTest;

/// Distance within which a wall, dummy, piston or buffer particle makes a water particle part
/// of a boundary's contact line, never splash, in spacings. The PND radius is 2.1 `l0`;
/// 1.5 `l0` reaches the first row of wall particles from water resting against it, and no
/// further.
pub const BOUNDARY_CONTACT_WITHIN: f64 = 1.5;

/// Class of one water particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// `n < δ1 n0` (and, in the stabilised model, open, facing up and away from the boundaries).
    Splash,
    /// `δ1 n0 ≤ n ≤ δ2 n0` (and open).
    Surface,
    /// `n > δ2 n0`, or surrounded.
    Deep,
}

/// Thresholds of eq. (4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// δ1.
    pub splash_below: f64,
    /// δ2.
    pub surface_up_to: f64,
    /// `n0` of the PND radius.
    pub n0: f64,
}

impl Thresholds {
    /// Class of a particle with PND `n` by eq. (4) alone.
    #[inline]
    #[must_use]
    pub fn classify(&self, n: f64) -> Class {
        if n < self.splash_below * self.n0 {
            Class::Splash
        } else if n <= self.surface_up_to * self.n0 {
            Class::Surface
        } else {
            Class::Deep
        }
    }
}

/// What classification knows about one fluid particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Its kind (water, inflow or outflow).
    pub kind: Kind,
    /// PND.
    pub pnd: f64,
    /// Neighbour vector `Σ w r̂ / Σ w`.
    pub vector: [f64; 2],
    /// A wall, dummy, piston or inflow/outflow buffer particle within
    /// [`BOUNDARY_CONTACT_WITHIN`] spacings.
    pub touches_boundary: bool,
}

/// Eq. (4) with the geometric conditions of the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Classifier {
    /// δ1, δ2, n0.
    pub thresholds: Thresholds,
    /// The free-surface test of the run.
    pub test: SurfaceTest,
}

impl Classifier {
    /// The classifier of a run's model and thresholds, `n0` the PND of a full neighbourhood.
    #[must_use]
    pub fn new(params: &SimulationParams, n0: f64) -> Self {
        Classifier {
            thresholds: Thresholds {
                splash_below: params.splash_below,
                surface_up_to: params.surface_up_to,
                n0,
            },
            test: SurfaceTest::new(params, n0),
        }
    }

    /// The class of one fluid particle.
    #[must_use]
    pub fn classify(&self, o: &Observation) -> Class {
        let kinematic = matches!(o.kind, Kind::Inflow | Kind::Outflow);
        let eq4 = self.thresholds.classify(o.pnd);
        let class = match self.test.model {
            Model::Classic => eq4,
            Model::Stabilised => {
                // The buffers' open ends are not free surface: only the downward part of
                // their neighbour vector counts.
                let asymmetry =
                    if kinematic { (-o.vector[1]).max(0.0) } else { o.vector[0].hypot(o.vector[1]) };
                let open = if kinematic {
                    asymmetry > self.test.asymmetry_above
                } else {
                    self.test.is_open(o.pnd, asymmetry)
                };
                match eq4 {
                    _ if !open => Class::Deep,
                    Class::Splash if o.touches_boundary || !faces_up(o.vector) => Class::Surface,
                    other => other,
                }
            }
        };
        if kinematic && class == Class::Splash { Class::Surface } else { class }
    }
}

/// Cosine of the largest angle between the open side of a splash particle (`−a`, away from
/// its neighbours) and straight up.
pub const SPLASH_OPEN_UP_COS: f64 = 0.5;

/// True when a particle's open side faces the sky: the neighbour vector `a` (pointing into
/// the water) within 60° of straight down, or no neighbours at all (a droplet). A crest's tip
/// and spray face up; the face of a steep front faces sideways and the underside of a lip
/// faces down: low PND there is the shape of the wave, not water thrown into the air.
#[inline]
#[must_use]
pub fn faces_up(a: [f64; 2]) -> bool {
    let length = a[0].hypot(a[1]);
    length == 0.0 || -a[1] >= SPLASH_OPEN_UP_COS * length
}

/// The frame of the current state: surface particles `(x, y)` and splash particles
/// `(x, y, vx, vy)` among the fluid particles, in particle order, from the neighbourhood
/// sums `hood` of the current positions and lists built with at least
/// `BOUNDARY_CONTACT_WITHIN · l0`.
#[must_use]
pub fn extract_frame(
    particles: &Particles,
    hood: &Neighbourhood,
    list: &NeighbourList,
    spacing: f64,
    classifier: &Classifier,
) -> SurfaceFrame {
    let mut frame = SurfaceFrame::default();
    let reach2 = (BOUNDARY_CONTACT_WITHIN * spacing).powi(2);
    let (pos, kind) = (&particles.position, &particles.kind);
    for i in 0..particles.len() {
        if !kind[i].is_fluid() {
            continue;
        }
        let touches_boundary = list.of(i).iter().any(|&j| {
            let j = j as usize;
            kind[j] != Kind::Water && offset(pos[i], pos[j]).1 < reach2
        });
        let observation =
            Observation { kind: kind[i], pnd: hood.pnd[i], vector: hood.vector[i], touches_boundary };
        let [x, y] = pos[i];
        match classifier.classify(&observation) {
            Class::Splash => {
                let [vx, vy] = particles.velocity[i];
                frame.splash.push([x, y, vx, vy]);
            }
            Class::Surface => frame.surface.push([x, y]),
            Class::Deep => {}
        }
    }
    frame
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_are_closed_on_the_surface_side() {
        let t = Thresholds { splash_below: 0.49, surface_up_to: 0.96, n0: 10.0 };
        assert_eq!(t.classify(4.89), Class::Splash);
        assert_eq!(t.classify(4.9), Class::Surface);
        assert_eq!(t.classify(9.6), Class::Surface);
        assert_eq!(t.classify(9.61), Class::Deep);
    }
}
