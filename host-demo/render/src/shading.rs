//! How light leaves the water towards the eye: Schlick's Fresnel term splits it between the
//! reflected environment and the light refracted up from the tank floor through absorbing
//! water (Beer–Lambert), plus a Blinn–Phong sun highlight.
//!
//! Sources: C. Schlick, "An Inexpensive BRDF Model for Physically-based Rendering" (1994) for
//! the Fresnel approximation; Beer–Lambert attenuation `exp(−σ·path)` per colour channel.

use super::color::LinearRgb;
use super::environment::{Environment, PreparedSky};
use super::vector::Vec3;

/// Refractive index of water relative to air (SPEC §8, "water n = 1.33").
pub const WATER_REFRACTIVE_INDEX: f64 = 1.33;

/// Schlick's approximation of the Fresnel reflectance of a dielectric of relative index `n`:
/// `R0 + (1 − R0)(1 − cos θ)^5` with `R0 = ((n − 1)/(n + 1))²`.
///
/// `cos_theta` is the cosine of the angle between the view direction and the normal (1 looking
/// straight down on the surface, 0 at grazing incidence); it is clamped to `[0, 1]`.
///
/// ```
/// use waveslice_render::fresnel_schlick;
/// let head_on = fresnel_schlick(1.0, 1.33);
/// assert!((head_on - (0.33f64 / 2.33).powi(2)).abs() < 1e-15); // 0.02006…
/// assert_eq!(fresnel_schlick(0.0, 1.33), 1.0);
/// ```
pub fn fresnel_schlick(cos_theta: f64, n: f64) -> f64 {
    let r0 = ((n - 1.0) / (n + 1.0)).powi(2);
    let grazing = 1.0 - cos_theta.clamp(0.0, 1.0);
    r0 + (1.0 - r0) * grazing.powi(5)
}

/// Optical parameters of the water, the tank floor and the sun highlight. Colours are linear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterOptics {
    /// Refractive index relative to air. Default [`WATER_REFRACTIVE_INDEX`] (1.33); range > 1.
    pub refractive_index: f64,
    /// Beer–Lambert optical depth, per channel, of a vertical path from the rest level down to
    /// the floor; the absorption coefficient is this over `rest_level − floor` (per metre).
    /// Relative to the tank's depth so that any tank size gets the same look. Default
    /// (1.6, 0.55, 0.35): red is mostly absorbed at full depth, blue-green passes.
    pub optical_depth_at_rest: LinearRgb,
    /// Light scattered towards the eye by the water itself, reached as the path grows long
    /// (the colour of deep water). Default (0.0, 0.07, 0.11).
    pub deep_color: LinearRgb,
    /// Lit colour of the tank floor. Default sand (0.55, 0.47, 0.33).
    pub floor_color: LinearRgb,
    /// Colour of the stripes painted across the floor (they make refraction visible: straight
    /// under a surface uniform along z, wiggling under one that is not). Default
    /// (0.25, 0.22, 0.17).
    pub floor_stripe_color: LinearRgb,
    /// Spacing of the floor stripes along x, mesh cells. The stripes run along z, so the floor
    /// itself is uniform along z and cannot break the top-down uniformity oracle. Default 8;
    /// 0 draws none.
    pub floor_stripe_cells: f64,
    /// Peak radiance added by the Blinn–Phong sun highlight. Default 0.8; 0 turns it off.
    pub sun_highlight_strength: f64,
    /// Blinn–Phong exponent of the highlight (sharper when larger). Default 600.
    pub sun_highlight_shininess: i32,
}

impl Default for WaterOptics {
    fn default() -> Self {
        Self {
            refractive_index: WATER_REFRACTIVE_INDEX,
            optical_depth_at_rest: LinearRgb::new(1.6, 0.55, 0.35),
            deep_color: LinearRgb::new(0.0, 0.07, 0.11),
            floor_color: LinearRgb::new(0.55, 0.47, 0.33),
            floor_stripe_color: LinearRgb::new(0.25, 0.22, 0.17),
            floor_stripe_cells: 8.0,
            sun_highlight_strength: 0.8,
            sun_highlight_shininess: 600,
        }
    }
}

/// Everything the surface shader needs that is fixed for one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfaceShader<'a> {
    pub sky: PreparedSky,
    pub water: &'a WaterOptics,
    /// Absorption coefficient per channel, 1/m.
    absorption: LinearRgb,
    floor: f64,
    /// Floor stripe spacing along x, metres (0: no stripes).
    stripe_spacing: f64,
    /// Smallest `n·h` whose highlight is worth computing (it adds under 10⁻³ below it).
    highlight_cutoff: f64,
}

/// The three parts of the light leaving the surface towards the eye.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SurfaceLight {
    /// Fresnel reflectance at the view angle.
    pub fresnel: f64,
    /// Environment radiance along the mirrored view ray.
    pub reflected: LinearRgb,
    /// Radiance refracted up from below (floor and water body).
    pub refracted: LinearRgb,
    /// Sun highlight radiance.
    pub highlight: LinearRgb,
}

impl SurfaceLight {
    /// `F·reflected + (1 − F)·refracted + highlight`.
    pub fn total(&self) -> LinearRgb {
        self.reflected * self.fresnel + self.refracted * (1.0 - self.fresnel) + self.highlight
    }
}

impl<'a> SurfaceShader<'a> {
    /// `rest_depth` (`rest_level − floor`, metres, > 0) scales the optical depth; `cell_x`
    /// (metres) scales the floor stripes.
    pub fn new(
        environment: &'a Environment,
        water: &'a WaterOptics,
        floor: f64,
        rest_depth: f64,
        cell_x: f64,
    ) -> Self {
        // A tank whose rest level sits at (or below) its floor still needs a finite σ.
        let per_metre = 1.0 / rest_depth.max(1e-6);
        Self {
            sky: PreparedSky::new(environment),
            water,
            absorption: water.optical_depth_at_rest * per_metre,
            floor,
            stripe_spacing: water.floor_stripe_cells.max(0.0) * cell_x,
            highlight_cutoff: (1e-3 / water.sun_highlight_strength.max(1e-3))
                .powf(1.0 / f64::from(water.sun_highlight_shininess.max(1))),
        }
    }

    /// Light leaving the surface at `point` with unit `normal` towards an eye looking along the
    /// unit `view` direction.
    pub fn surface_light(&self, view: Vec3, normal: Vec3, point: Vec3) -> SurfaceLight {
        let cos_view = -view.dot(normal);
        let fresnel = fresnel_schlick(cos_view, self.water.refractive_index);
        let mirrored = view - normal * (2.0 * view.dot(normal));
        let reflected = self.sky.radiance_towards(mirrored);
        let refracted = match refract(view, normal, 1.0 / self.water.refractive_index) {
            Some(inward) => self.light_from_below(point, inward),
            None => LinearRgb::BLACK,
        };
        let highlight = self.sun_highlight(view, normal);
        SurfaceLight { fresnel, reflected, refracted, highlight }
    }

    /// The cut face of the water seen through a tank side wall, `below` metres under the
    /// surface: the water colour, brightened near the top by sky light that has travelled
    /// down `below` metres of water.
    pub fn cross_section(&self, below: f64) -> LinearRgb {
        let transmitted = self.transmittance(below.max(0.0));
        self.water.deep_color + (self.sky.environment.zenith * 0.3).filtered_by(transmitted)
    }

    /// Radiance arriving at `point` from below along the refracted ray `inward`: the floor,
    /// lit through the water column above it and seen through the path to it, plus the light
    /// the water scatters along that path.
    fn light_from_below(&self, point: Vec3, inward: Vec3) -> LinearRgb {
        let depth = (point.y - self.floor).max(0.0);
        if inward.y >= -1e-6 {
            // The refracted ray never reaches the floor: an endless water path.
            return self.water.deep_color;
        }
        let path = depth / -inward.y;
        let floor_x = point.x + inward.x * path;
        // Light crosses the water twice: down to the floor, then back up the path to the
        // surface. The way down is taken as long as the way up (exact looking straight down),
        // which costs one `exp` per channel instead of two. The water scatters its own colour
        // along the path.
        let along_path = self.transmittance(path);
        let there_and_back = along_path.filtered_by(along_path);
        self.floor_albedo(floor_x).filtered_by(there_and_back)
            + self.water.deep_color.filtered_by(LinearRgb::splat(1.0) + along_path * -1.0)
    }

    /// Beer–Lambert transmittance `exp(−σ·path)` per channel for `path` metres of water.
    fn transmittance(&self, path: f64) -> LinearRgb {
        LinearRgb::new(
            (-self.absorption.red * path).exp(),
            (-self.absorption.green * path).exp(),
            (-self.absorption.blue * path).exp(),
        )
    }

    /// Floor colour at `x` (it does not depend on z): thin stripes across the tank.
    fn floor_albedo(&self, x: f64) -> LinearRgb {
        const STRIPE_FRACTION: f64 = 0.12;
        if self.stripe_spacing <= 0.0 {
            return self.water.floor_color;
        }
        // The fractional part by truncation: `rem_euclid` is an `fmod` call per sample. A
        // negative `x` (refraction past the x = 0 wall) needs the + 1.
        let stripes = x / self.stripe_spacing;
        let mut fraction = stripes - (stripes as i64) as f64;
        if fraction < 0.0 {
            fraction += 1.0;
        }
        if fraction < STRIPE_FRACTION { self.water.floor_stripe_color } else { self.water.floor_color }
    }

    /// Blinn–Phong: `strength · (n·h)^shininess` in the sun's colour (normalised to its
    /// brightest channel), `h` halfway between the sun and the eye.
    fn sun_highlight(&self, view: Vec3, normal: Vec3) -> LinearRgb {
        let strength = self.water.sun_highlight_strength;
        if strength <= 0.0 || self.sky.sun.y <= 0.0 {
            return LinearRgb::BLACK;
        }
        let halfway = (self.sky.sun - view).normalized();
        let alignment = normal.dot(halfway);
        // Below the cutoff the highlight is invisible; skipping it saves a `powi` call on
        // nearly every sample.
        if alignment <= self.highlight_cutoff.max(0.0) {
            return LinearRgb::BLACK;
        }
        let sun = self.sky.environment.sun_radiance;
        let brightest = sun.red.max(sun.green).max(sun.blue).max(1e-12);
        sun * (strength * alignment.powi(self.water.sun_highlight_shininess) / brightest)
    }
}

/// Snell refraction of the unit `incident` direction through a surface with unit `normal`
/// (pointing against `incident`), `eta = n_from / n_to`; `None` on total internal reflection
/// or when the ray meets the surface from behind.
pub(crate) fn refract(incident: Vec3, normal: Vec3, eta: f64) -> Option<Vec3> {
    let cos_incident = -incident.dot(normal);
    if cos_incident <= 0.0 {
        return None;
    }
    let cos_squared_transmitted = 1.0 - eta * eta * (1.0 - cos_incident * cos_incident);
    if cos_squared_transmitted < 0.0 {
        return None;
    }
    Some(incident * eta + normal * (eta * cos_incident - cos_squared_transmitted.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refraction_obeys_snell() {
        let normal = Vec3::new(0.0, 1.0, 0.0);
        let angle = 50.0_f64.to_radians();
        let incident = Vec3::new(angle.sin(), -angle.cos(), 0.0);
        let inward = refract(incident, normal, 1.0 / 1.33).unwrap();
        assert!((inward.length() - 1.0).abs() < 1e-12);
        assert!((inward.x - angle.sin() / 1.33).abs() < 1e-12, "{inward:?}");
        // Leaving water at a steep angle reflects totally.
        let outward = Vec3::new(0.9, 0.19_f64.sqrt(), 0.0);
        assert_eq!(refract(outward, -normal, 1.33), None);
    }

    #[test]
    fn deeper_water_hides_more_of_the_floor() {
        let environment = Environment::default();
        let water = WaterOptics::default();
        let shader = SurfaceShader::new(&environment, &water, 0.0, 1.0, 0.01);
        let down = Vec3::new(0.0, -1.0, 0.0);
        let up = Vec3::new(0.0, 1.0, 0.0);
        // Between stripes: x = 0.04 m with stripes every 0.08 m.
        let shallow = shader.surface_light(down, up, Vec3::new(0.04, 0.2, 0.04)).refracted;
        let deep = shader.surface_light(down, up, Vec3::new(0.04, 1.5, 0.04)).refracted;
        assert!(deep.red < shallow.red, "{deep:?} vs {shallow:?}");
    }
}
