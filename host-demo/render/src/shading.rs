//! How light leaves the water towards the eye: Schlick's Fresnel term splits it between the
//! reflected environment and the light refracted up from the tank floor through absorbing
//! water (Beer–Lambert), plus a Blinn–Phong sun highlight.
//!
//! Sources: C. Schlick, "An Inexpensive BRDF Model for Physically-based Rendering" (1994) for
//! the Fresnel approximation; Beer–Lambert attenuation `exp(−σ·path)` per colour channel.

use super::color::LinearRgb;
use super::environment::{Environment, PreparedSky, grout_tone, lattice_value, tile_tone};
use super::height_field::HeightFieldView;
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
    /// Lit colour of the light floor tiles. The dark tiles of the checker are 0.6 of it and the
    /// grout lines between tiles 0.3, so a black floor is black throughout. Default sand
    /// (0.55, 0.47, 0.33).
    pub floor_color: LinearRgb,
    /// Side of a square floor tile, in mesh cells along x (`length_x / columns`). The tiles
    /// make refraction visible: their grout lines are straight under a flat surface and bend
    /// under a sloping one. Default 8; 0 draws a plain floor.
    ///
    /// The top-down view draws only the grout lines that run along z (stripes across x), so that
    /// its floor is uniform along z and cannot break the plain-duplication oracle (identical
    /// image rows for a field uniform along z).
    pub floor_tile_cells: f64,
    /// Peak radiance added by the Blinn–Phong sun highlight. Default 0.8; 0 turns it off.
    pub sun_highlight_strength: f64,
    /// Blinn–Phong exponent of the highlight (sharper when larger). Default 600.
    pub sun_highlight_shininess: i32,
    /// Albedo of foam (white water, a diffuse surface of bubbles), where a field's foam covers
    /// the water. Default (0.8, 0.84, 0.86).
    pub foam_color: LinearRgb,
}

impl Default for WaterOptics {
    fn default() -> Self {
        Self {
            refractive_index: WATER_REFRACTIVE_INDEX,
            optical_depth_at_rest: LinearRgb::new(1.6, 0.55, 0.35),
            deep_color: LinearRgb::new(0.0, 0.07, 0.11),
            floor_color: LinearRgb::new(0.55, 0.47, 0.33),
            floor_tile_cells: 8.0,
            sun_highlight_strength: 0.8,
            sun_highlight_shininess: 600,
            foam_color: LinearRgb::new(0.8, 0.84, 0.86),
        }
    }
}

/// Which floor pattern a view draws (see [`WaterOptics::floor_tile_cells`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FloorPattern {
    /// Checkered tiles with grout lines along both axes (the perspective view).
    Tiles,
    /// Only the grout lines that run along z: stripes across x, uniform along z (the top-down view).
    StripesAcrossX,
}

/// Everything the surface shader needs that is fixed for one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfaceShader<'a> {
    pub sky: PreparedSky,
    pub water: &'a WaterOptics,
    /// Absorption coefficient per channel, 1/m.
    absorption: LinearRgb,
    floor: f64,
    /// The tank's footprint, metres: a ray through a side wall sees the floor only inside it.
    length_x: f64,
    length_z: f64,
    /// `1 /` the floor tile side, 1/m (0: a plain floor).
    inverse_tile: f64,
    /// `1 /` the smaller cell side, 1/m: the foam's texture scale.
    inverse_foam_cell: f64,
    pattern: FloorPattern,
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
    /// The shader for `field` (a validated view): its depth `rest_level − floor` scales the
    /// optical depth, its cell size the floor tiles.
    pub fn new(
        environment: &'a Environment,
        water: &'a WaterOptics,
        field: &HeightFieldView,
        pattern: FloorPattern,
    ) -> Self {
        // A tank whose rest level sits at (or below) its floor still needs a finite σ.
        let per_metre = 1.0 / (field.rest_level - field.floor).max(1e-6);
        let tile = water.floor_tile_cells * field.cell_x();
        Self {
            sky: PreparedSky::new(environment),
            water,
            absorption: water.optical_depth_at_rest * per_metre,
            floor: field.floor,
            length_x: field.length_x,
            length_z: field.length_z,
            inverse_tile: if tile > 0.0 && tile.is_finite() { 1.0 / tile } else { 0.0 },
            inverse_foam_cell: 1.0 / field.cell_x().min(field.cell_z()).max(1e-9),
            pattern,
            highlight_cutoff: (1e-3 / water.sun_highlight_strength.max(1e-3))
                .powf(1.0 / f64::from(water.sun_highlight_shininess.max(1))),
        }
    }

    /// Light leaving the surface at `point` with unit `normal` towards an eye looking along the
    /// unit `view` direction.
    pub fn surface_light(&self, view: Vec3, normal: Vec3, point: Vec3) -> SurfaceLight {
        let cos_view = -view.dot(normal);
        let fresnel = fresnel_schlick(cos_view, self.water.refractive_index);
        let mut mirrored = view - normal * (2.0 * view.dot(normal));
        // A steep back face can mirror the ray below the horizon, into the water behind it; the
        // tilted reflection of the sky it would see instead is taken from just above the horizon
        // (the mirrored ray's elevation folded upwards), which keeps a crest's far side bright
        // rather than showing the dark ground through the wave.
        if mirrored.y < 0.0 {
            mirrored.y = -mirrored.y;
        }
        let reflected = self.sky.radiance_towards(mirrored);
        let refracted = match refract(view, normal, 1.0 / self.water.refractive_index) {
            Some(inward) => self.light_from_below(point, inward),
            None => LinearRgb::BLACK,
        };
        let highlight = self.sun_highlight(view, normal);
        SurfaceLight { fresnel, reflected, refracted, highlight }
    }

    /// `water` (the light leaving the surface at `point`) covered by foam of density `foam`
    /// (0..=1): a diffuse, bright surface lit by the sky and the sun through `normal`, broken
    /// into patches and streaks by value noise at the scale of a few mesh cells, so that thin
    /// foam is lace over the water and dense foam (1) covers it all.
    pub fn with_foam(&self, water: LinearRgb, normal: Vec3, point: Vec3, foam: f64) -> LinearRgb {
        if foam <= 0.0 {
            return water;
        }
        let (u, v) = (point.x * self.inverse_foam_cell, point.z * self.inverse_foam_cell);
        // Two octaves: bubble patches about two cells across, and finer grain within them.
        let breakup = 0.65 * value_noise(u * 0.5, v * 0.5, 0) + 0.35 * value_noise(u * 1.7, v * 1.7, 1);
        let cover = ((1.6 * foam - breakup) * 2.5).clamp(0.0, 1.0);
        if cover <= 0.0 {
            return water;
        }
        let sunlit = if self.sky.sun.y > 0.0 { normal.dot(self.sky.sun).max(0.0) } else { 0.0 };
        // Shade within the foam too, darker in the troughs of its grain: a rough, not a flat, white.
        let grain = 0.85 + 0.15 * breakup;
        let lit = self.water.foam_color * ((0.55 + 0.45 * sunlit) * grain);
        water.lerp(lit, cover)
    }

    /// The water seen through a tank side wall, entered at `point` `below` metres under the
    /// surface along the unit `view` direction: the floor where the ray reaches it inside the
    /// tank, dimmed by the path (Beer–Lambert), over the water's own colour, brightened near
    /// the top by sky light that has come down `below` metres of water. The thin glass wall is
    /// taken as not bending the ray.
    pub fn cross_section(&self, view: Vec3, point: Vec3, below: f64) -> LinearRgb {
        let from_sky = (self.sky.environment.zenith * 0.3).filtered_by(self.transmittance(below.max(0.0)));
        from_sky + self.through_water(point, view, true)
    }

    /// Radiance arriving at `point` from below along the refracted ray `inward`: the floor,
    /// lit through the water column above it and seen through the path to it, plus the light
    /// the water scatters along that path.
    fn light_from_below(&self, point: Vec3, inward: Vec3) -> LinearRgb {
        self.through_water(point, inward, false)
    }

    /// What a ray travelling along unit `inward` from `point` inside the water sees: the floor
    /// at the end of the path dimmed twice by the path, plus the water's scattered colour along
    /// it. With `bounded`, a ray that would reach the floor outside the tank's footprint sees
    /// water instead: one entering through a side wall can cross the whole tank, while one
    /// refracted down from the surface strays past a wall by at most the water's depth times
    /// the refracted slope, and the floor is taken to run on under the wall.
    fn through_water(&self, point: Vec3, inward: Vec3, bounded: bool) -> LinearRgb {
        let depth = (point.y - self.floor).max(0.0);
        if inward.y >= -1e-6 {
            // The ray never reaches the floor: an endless water path.
            return self.water.deep_color;
        }
        let path = depth / -inward.y;
        let floor_x = point.x + inward.x * path;
        let floor_z = point.z + inward.z * path;
        // Light crosses the water twice: down to the floor, then back up the path to the
        // surface. The way down is taken as long as the way up (exact looking straight down),
        // which costs one `exp` per channel instead of two. The water scatters its own colour
        // along the path.
        let along_path = self.transmittance(path);
        let scattered = self.water.deep_color.filtered_by(LinearRgb::splat(1.0) + along_path * -1.0);
        let inside = |value: f64, length: f64| (0.0..=length).contains(&value);
        if bounded && !(inside(floor_x, self.length_x) && inside(floor_z, self.length_z)) {
            return scattered + self.water.deep_color.filtered_by(along_path);
        }
        self.floor_albedo(floor_x, floor_z).filtered_by(along_path.filtered_by(along_path)) + scattered
    }

    /// Beer–Lambert transmittance `exp(−σ·path)` per channel for `path` metres of water.
    fn transmittance(&self, path: f64) -> LinearRgb {
        LinearRgb::new(
            (-self.absorption.red * path).exp(),
            (-self.absorption.green * path).exp(),
            (-self.absorption.blue * path).exp(),
        )
    }

    /// Floor colour at (`x`, `z`): checkered tiles with grout lines, or in the top-down view
    /// only the lines along z.
    fn floor_albedo(&self, x: f64, z: f64) -> LinearRgb {
        if self.inverse_tile <= 0.0 {
            return self.water.floor_color;
        }
        let (u, v) = (x * self.inverse_tile, z * self.inverse_tile);
        let tone = match self.pattern {
            FloorPattern::Tiles => tile_tone(u, v),
            // Only the grout lines along z, the same at every z: bands of light and dark tiles
            // would be as uniform along z, but hide the wave's own shading from above.
            FloorPattern::StripesAcrossX => grout_tone(u),
        };
        self.water.floor_color * tone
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

/// Value noise on the unit lattice at (`u`, `v`), smoothstep-interpolated, 0..1; `layer`
/// picks an independent lattice. Wraps every 2^32 cells (far beyond any tank).
fn value_noise(u: f64, v: f64, layer: u32) -> f64 {
    let (x, y) = (u.floor(), v.floor());
    let (fx, fy) = (u - x, v - y);
    // Wrapping through i64: the lattice repeats, it never fails.
    let (column, row) = ((x as i64) as u32, (y as i64) as u32);
    let smooth = |t: f64| t * t * (3.0 - 2.0 * t);
    let (sx, sy) = (smooth(fx), smooth(fy));
    let at = |dx: u32, dy: u32| lattice_value(column.wrapping_add(dx), row.wrapping_add(dy), 7 + layer);
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    lerp(lerp(at(0, 0), at(1, 0), sx), lerp(at(0, 1), at(1, 1), sx), sy)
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
        let heights = [1.0; 4];
        let field = HeightFieldView {
            columns: 2,
            rows: 2,
            length_x: 2.0,
            length_z: 2.0,
            heights: &heights,
            rest_level: 1.0,
            floor: 0.0,
            foam: None,
        };
        let shader = SurfaceShader::new(&environment, &water, &field, FloorPattern::Tiles);
        let down = Vec3::new(0.0, -1.0, 0.0);
        let up = Vec3::new(0.0, 1.0, 0.0);
        // Mid-tile: tiles are 8 cells of 1 m.
        let shallow = shader.surface_light(down, up, Vec3::new(0.5, 0.2, 0.5)).refracted;
        let deep = shader.surface_light(down, up, Vec3::new(0.5, 1.5, 0.5)).refracted;
        assert!(deep.red < shallow.red, "{deep:?} vs {shallow:?}");
    }

    /// The floor is tiled in perspective (it changes along z as well as x) and banded but
    /// uniform along z in the top-down view.
    #[test]
    fn the_floor_is_tiled_in_perspective_and_banded_from_above() {
        let environment = Environment::default();
        let water = WaterOptics { floor_tile_cells: 1.0, ..WaterOptics::default() };
        let heights = [0.1; 64];
        let field = HeightFieldView {
            columns: 8,
            rows: 8,
            length_x: 1.0,
            length_z: 1.0,
            heights: &heights,
            rest_level: 0.1,
            floor: 0.0,
            foam: None,
        };
        let tiles = SurfaceShader::new(&environment, &water, &field, FloorPattern::Tiles);
        let bands = SurfaceShader::new(&environment, &water, &field, FloorPattern::StripesAcrossX);
        let albedo_along_z = |shader: &SurfaceShader, x: f64| -> Vec<LinearRgb> {
            (0..32).map(|i| shader.floor_albedo(x, f64::from(i) / 32.0)).collect()
        };
        // Mid-tile positions (tiles are 0.125 m): grout lines would be uniform along z.
        for x in [0.06, 0.19, 0.56] {
            let banded = albedo_along_z(&bands, x);
            assert!(banded.iter().all(|c| *c == banded[0]), "bands vary along z at x = {x}");
            let tiled = albedo_along_z(&tiles, x);
            assert!(tiled.iter().any(|c| *c != tiled[0]), "tiles do not vary along z at x = {x}");
        }
    }

    /// A ray through the side wall sees the tiles when it reaches the floor nearby, and only
    /// water colour when its path is long.
    #[test]
    fn the_cross_section_shows_the_floor_near_the_bottom() {
        let environment = Environment::default();
        let water = WaterOptics::default();
        let heights = [0.2; 4];
        let field = HeightFieldView {
            columns: 2,
            rows: 2,
            length_x: 1.0,
            length_z: 1.0,
            heights: &heights,
            rest_level: 0.2,
            floor: 0.0,
            foam: None,
        };
        let shader = SurfaceShader::new(&environment, &water, &field, FloorPattern::Tiles);
        let view = Vec3::new(0.0, -0.3, 1.0).normalized();
        let near_floor = shader.cross_section(view, Vec3::new(0.5, 0.01, 0.0), 0.19);
        let near_top = shader.cross_section(view, Vec3::new(0.5, 0.19, 0.0), 0.01);
        assert!(near_floor.red > 2.0 * near_top.red, "{near_floor:?} vs {near_top:?}");
    }
}
