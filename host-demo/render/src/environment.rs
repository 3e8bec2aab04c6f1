//! The procedural environment the water reflects: sky gradient, sun disc with a glow, horizon
//! haze and a ground below the horizon.
//!
//! It plays the paper's environment cube map, evaluated analytically per direction instead of
//! looked up in six textures: a cube map of unlimited resolution, with no seams, and cheaper
//! than the bilinear fetches a real one would cost.

use super::color::LinearRgb;
use super::vector::Vec3;

/// Sky, sun and ground, as radiance per direction. All colours are linear light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    /// Direction towards the sun (need not be unit length; must not be zero).
    /// Default: 28° above the horizon, in front of the [`Camera::overview`](super::Camera::overview)
    /// camera so that its glitter path crosses the water.
    pub sun_direction: [f64; 3],
    /// Radiance of the sun disc. Default (20, 19, 16): far above 1 so that even a weak Fresnel
    /// reflection of it saturates to white.
    pub sun_radiance: LinearRgb,
    /// Angular radius of the sun disc, degrees. Default 0.8 (the real sun's 0.27° would vanish
    /// between pixels).
    pub sun_radius_degrees: f64,
    /// Radiance added around the sun, falling off as `cos^64` of the angle. Default (0.9, 0.75, 0.5).
    pub sun_glow: LinearRgb,
    /// Sky straight up. Default (0.06, 0.22, 0.62).
    pub zenith: LinearRgb,
    /// Sky at the horizon, a paler haze. Default (0.62, 0.74, 0.86).
    pub horizon: LinearRgb,
    /// Ground below the horizon (seen around the tank and in reflections of steep wave faces). Default (0.09, 0.09, 0.10), a dark slate that lets the water stand out.
    pub ground: LinearRgb,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            sun_direction: [0.25, 0.47, 0.85],
            sun_radiance: LinearRgb::new(20.0, 19.0, 16.0),
            sun_radius_degrees: 0.8,
            sun_glow: LinearRgb::new(0.9, 0.75, 0.5),
            zenith: LinearRgb::new(0.06, 0.22, 0.62),
            horizon: LinearRgb::new(0.62, 0.74, 0.86),
            ground: LinearRgb::new(0.09, 0.09, 0.10),
        }
    }
}

impl Environment {
    /// Radiance arriving from `direction` (any non-zero length).
    pub fn radiance(&self, direction: [f64; 3]) -> LinearRgb {
        PreparedSky::new(self).radiance_towards(Vec3::from_array(direction).normalized())
    }
}

/// An [`Environment`] with its per-frame constants worked out once: evaluated millions of
/// times a frame, it must not recompute the sun's unit vector or the cosine of its radius.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedSky {
    pub environment: Environment,
    /// Unit vector towards the sun.
    pub sun: Vec3,
    /// Cosine of the sun disc's angular radius.
    cos_radius: f64,
    /// `1 / (cos_to_sun` span of the disc's softened rim`)`.
    inverse_rim: f64,
}

impl PreparedSky {
    pub fn new(environment: &Environment) -> Self {
        let cos_radius = environment.sun_radius_degrees.to_radians().cos();
        // The rim softens over the outer fifth of the radius: cos θ − cos ρ ≈ (ρ² − θ²)/2, which
        // at θ = 0.8ρ is 0.36 of its value (1 − cos ρ) at the centre.
        let rim_span = ((1.0 - cos_radius) * 0.36).max(1e-12);
        Self {
            environment: *environment,
            sun: Vec3::from_array(environment.sun_direction).normalized(),
            cos_radius,
            inverse_rim: 1.0 / rim_span,
        }
    }

    /// Radiance from a unit `direction`.
    pub fn radiance_towards(&self, direction: Vec3) -> LinearRgb {
        let environment = &self.environment;
        let elevation = direction.y;
        if elevation < 0.0 {
            // A narrow haze band (about 7°) blends the horizon into the ground, so the horizon
            // line is soft rather than a one-pixel step.
            let blend = (-elevation * 8.0).min(1.0);
            return environment.horizon.lerp(environment.ground, blend);
        }
        // The square root keeps the pale haze low on the sky, as in a real sky.
        let mut radiance = environment.horizon.lerp(environment.zenith, elevation.sqrt());
        let cos_to_sun = direction.dot(self.sun);
        if cos_to_sun > 0.0 {
            // cos^64 by six squarings: a glow about 10° wide, and no `powf`.
            let mut glow = cos_to_sun;
            for _ in 0..6 {
                glow *= glow;
            }
            radiance = radiance + environment.sun_glow * glow;
        }
        if cos_to_sun > self.cos_radius {
            let rim = (cos_to_sun - self.cos_radius) * self.inverse_rim;
            radiance = radiance.lerp(environment.sun_radiance, rim.min(1.0));
        }
        radiance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sky_gradient_runs_from_horizon_to_zenith() {
        let environment = Environment { sun_direction: [0.0, -1.0, 0.0], ..Environment::default() };
        let close = |a: LinearRgb, b: LinearRgb| {
            (a.red - b.red).abs() + (a.green - b.green).abs() + (a.blue - b.blue).abs() < 1e-12
        };
        assert!(close(environment.radiance([0.0, 1.0, 0.0]), environment.zenith));
        assert!(close(environment.radiance([1.0, 0.0, 0.0]), environment.horizon));
        assert!(close(environment.radiance([0.0, -1.0, 0.0]), environment.ground));
    }

    #[test]
    fn the_sun_is_the_brightest_direction() {
        let environment = Environment::default();
        let at_sun = environment.radiance(environment.sun_direction);
        assert_eq!(at_sun, environment.sun_radiance);
        let beside = environment.radiance([0.0, 1.0, 0.0]);
        assert!(at_sun.red > 10.0 * beside.red);
    }
}
