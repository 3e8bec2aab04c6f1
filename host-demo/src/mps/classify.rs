//! Classification of water particles by their PND, eq. (4) of the paper.
//!
//! With `n` the PND at the end of a step: splash if `n < δ1 n0`, surface if
//! `δ1 n0 ≤ n ≤ δ2 n0`, deep if `n > δ2 n0` [δ1 = 0.49, δ2 = 0.96]. Only surface and splash
//! particles leave the simulation (SPEC §2).

use crate::frames::SurfaceFrame;

use super::particles::Particles;

/// Class of one water particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// `n < δ1 n0`.
    Splash,
    /// `δ1 n0 ≤ n ≤ δ2 n0`.
    Surface,
    /// `n > δ2 n0`.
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
    /// Class of a particle with PND `n`.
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

/// The frame of the current state: surface particles `(x, y)` and splash particles
/// `(x, y, vx, vy)` among the fluid particles, in particle order.
#[must_use]
pub fn extract_frame(particles: &Particles, pnd: &[f64], thresholds: &Thresholds) -> SurfaceFrame {
    let mut frame = SurfaceFrame::default();
    for (i, &n) in pnd.iter().enumerate().take(particles.len()) {
        if !particles.kind[i].is_fluid() {
            continue;
        }
        let [x, y] = particles.position[i];
        match thresholds.classify(n) {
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
