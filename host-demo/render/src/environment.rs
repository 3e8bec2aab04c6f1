//! The procedural environment the water reflects: a sky gradient with fBm clouds, a sun disc
//! with a glow, a skyline of hills and a jagged treeline on the horizon, and a tiled ground.
//!
//! It plays the paper's environment cube map ("environmental cube mapping … reflection,
//! refraction and the Fresnel effect with the surrounding illumination"), evaluated per
//! direction instead of looked up in six textures: like a cube map it depends on the direction
//! alone, never on the point the ray leaves from, so a surface uniform along z reflects it
//! uniformly along z (the top-down duplication oracle relies on that).
//!
//! Structure is what lets a viewer read a wave: a smooth sky reflects a sloping face as an
//! almost equally smooth sky, while clouds, a skyline and tiles are bent visibly by a slope of
//! a few degrees. Everything is a pure function of fixed integer hashes (no clock, no entropy),
//! so every run draws the same bytes. The noise is baked once per process into small tables
//! ([`NoiseTables`]), because evaluating four octaves of value noise per sample would cost
//! about as much as the rest of the shading.

use std::sync::OnceLock;

use super::color::LinearRgb;
use super::vector::Vec3;

/// Sky, clouds, sun, skyline and ground, as radiance per direction. All colours are linear light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    /// Direction towards the sun (need not be unit length; must not be zero).
    /// Default: 40° above the horizon, ahead of the
    /// [`Camera::paper_view`](super::Camera::paper_view) camera and a little to its left,
    /// above the frame: still water mirrors it below the frame, so only wave faces tilted
    /// towards the camera glitter with it, which marks the steep fronts.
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
    /// Fraction of the sky covered by cloud, 0..=1. Default 0.45; 0 gives a clear sky.
    pub cloud_cover: f64,
    /// Colour of the sunlit tops of the clouds. Default (1.0, 0.98, 0.95).
    pub cloud_color: LinearRgb,
    /// Colour of the thick, shaded cores of the clouds: the contrast inside a cloud is what a
    /// reflection bends. Default (0.38, 0.42, 0.50).
    pub cloud_shadow: LinearRgb,
    /// Height of the distant hills above the horizon at their highest, as the sine of the
    /// elevation. Default 0.09 (about 5°); 0 removes them.
    pub hills_height: f64,
    /// Colour of the distant hills (a hazy blue-green). Default (0.16, 0.24, 0.26).
    pub hills_color: LinearRgb,
    /// Height of the treeline in front of the hills at its highest, as the sine of the
    /// elevation. Default 0.045 (about 2.5°); 0 removes it.
    pub treeline_height: f64,
    /// Colour of the treeline, nearly black-green so that its jagged edge stands out against the
    /// sky and hills in a reflection. Default (0.025, 0.05, 0.03).
    pub treeline_color: LinearRgb,
    /// Ground below the horizon: the light tiles of the floor seen around the tank. Default
    /// (0.09, 0.09, 0.10), a dark slate that lets the water stand out. The dark tiles and the
    /// grout are fixed fractions of it (0.6 and 0.3), so a black ground stays black.
    pub ground: LinearRgb,
    /// Size of a ground tile, as a fraction of the viewer's height above the ground (the
    /// ground is a plane one unit below the eye). Default 0.5; 0 draws a plain ground.
    pub ground_tile: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            sun_direction: [-0.64, 0.643, -0.42],
            sun_radiance: LinearRgb::new(20.0, 19.0, 16.0),
            sun_radius_degrees: 0.8,
            sun_glow: LinearRgb::new(0.9, 0.75, 0.5),
            zenith: LinearRgb::new(0.06, 0.22, 0.62),
            horizon: LinearRgb::new(0.62, 0.74, 0.86),
            cloud_cover: 0.45,
            cloud_color: LinearRgb::new(1.0, 0.98, 0.95),
            cloud_shadow: LinearRgb::new(0.38, 0.42, 0.50),
            hills_height: 0.09,
            hills_color: LinearRgb::new(0.16, 0.24, 0.26),
            treeline_height: 0.045,
            treeline_color: LinearRgb::new(0.025, 0.05, 0.03),
            ground: LinearRgb::new(0.09, 0.09, 0.10),
            ground_tile: 0.5,
        }
    }
}

impl Environment {
    /// Radiance arriving from `direction` (any non-zero length).
    ///
    /// ```
    /// use waveslice_render::Environment;
    /// let sky = Environment::default();
    /// // Straight down is the ground; straight up is sky or cloud, never darker than the zenith.
    /// assert!(sky.radiance([0.0, -1.0, 0.0]).blue <= sky.ground.blue);
    /// assert!(sky.radiance([0.0, 1.0, 0.0]).red >= sky.zenith.red);
    /// ```
    pub fn radiance(&self, direction: [f64; 3]) -> LinearRgb {
        PreparedSky::new(self).radiance_towards(Vec3::from_array(direction).normalized())
    }
}

/// Sky elevations (sines) over which clouds fade into the horizon haze: far away, the cloud
/// plane's pattern shrinks below a pixel and would alias, and real clouds thin out into haze.
const CLOUD_FADE: (f64, f64) = (0.015, 0.08);

/// Cloud-plane coordinates per unit of `direction / elevation`: about four cloud cells across
/// the sky between 15° and 45° of elevation.
const CLOUD_SCALE: f64 = 0.35;

/// Depressions (sines) over which the ground tiles fade in below the horizon: nearer the
/// horizon they would shrink below a pixel and alias, so there the ground takes their mean tone.
const GROUND_FADE: (f64, f64) = (0.03, 0.13);

/// The mean of [`tile_tone`] over a tile: 0.81 of it is tile (half at 1, half at 0.6) and
/// 0.19 grout at 0.3.
const MEAN_TILE_TONE: f64 = 0.705;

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
    /// Cloud density (0..1 from the noise) at which cloud starts, and `1 / ` the span over
    /// which it becomes opaque.
    cloud_threshold: f64,
    inverse_cloud_span: f64,
    /// The taller of the two skyline layers (sine of elevation): above it, no skyline lookup.
    skyline_top: f64,
    tables: &'static NoiseTables,
}

impl PreparedSky {
    pub fn new(environment: &Environment) -> Self {
        let cos_radius = environment.sun_radius_degrees.to_radians().cos();
        // The rim softens over the outer fifth of the radius: cos θ − cos ρ ≈ (ρ² − θ²)/2, which
        // at θ = 0.8ρ is 0.36 of its value (1 − cos ρ) at the centre.
        let rim_span = ((1.0 - cos_radius) * 0.36).max(1e-12);
        // The fBm's values cluster around 0.5 (spread about ±0.2): cover c puts the threshold
        // so that roughly a fraction c of the sky lies above it.
        let cover =
            if environment.cloud_cover.is_finite() { environment.cloud_cover.clamp(0.0, 1.0) } else { 0.0 };
        let cloud_threshold = 0.72 - 0.44 * cover;
        Self {
            environment: *environment,
            sun: Vec3::from_array(environment.sun_direction).normalized(),
            cos_radius,
            inverse_rim: 1.0 / rim_span,
            cloud_threshold,
            inverse_cloud_span: 1.0 / 0.16,
            skyline_top: environment.hills_height.max(environment.treeline_height).max(0.0),
            tables: NoiseTables::get(),
        }
    }

    /// Radiance from a unit `direction`.
    pub fn radiance_towards(&self, direction: Vec3) -> LinearRgb {
        let environment = &self.environment;
        let elevation = direction.y;
        if elevation < 0.0 {
            return self.ground(direction);
        }
        // The square root keeps the pale haze low on the sky, as in a real sky.
        let mut radiance = environment.horizon.lerp(environment.zenith, elevation.sqrt());
        if environment.cloud_cover > 0.0 && elevation > CLOUD_FADE.0 {
            radiance = self.clouds(direction, radiance);
        }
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
        // The skyline stands in front of the sky, and of the sun when the sun is low.
        if elevation < self.skyline_top {
            radiance = self.skyline(direction, radiance);
        }
        radiance
    }

    /// Clouds on a plane above the viewer: `sky` (the clear sky behind) covered where the fBm
    /// density exceeds the cover threshold, lit on their thin edges and shaded in their cores.
    fn clouds(&self, direction: Vec3, sky: LinearRgb) -> LinearRgb {
        let environment = &self.environment;
        // Straight projection onto the plane y = 1: near the horizon the pattern is foreshortened
        // like real clouds, and the fade below keeps it from shrinking to noise.
        let reach = CLOUD_SCALE / direction.y;
        let density = self.tables.cloud(direction.x * reach, direction.z * reach);
        let opacity = smoothstep((density - self.cloud_threshold) * self.inverse_cloud_span);
        if opacity <= 0.0 {
            return sky;
        }
        let fade = smoothstep((direction.y - CLOUD_FADE.0) / (CLOUD_FADE.1 - CLOUD_FADE.0));
        // Thicker cloud is darker underneath: the shade grows with the density past the edge.
        let thickness = ((density - self.cloud_threshold) * 2.5).clamp(0.0, 1.0);
        let cloud = environment.cloud_color.lerp(environment.cloud_shadow, thickness);
        sky.lerp(cloud, opacity * fade)
    }

    /// The distant hills and the treeline in front of them, over `behind` (the sky).
    fn skyline(&self, direction: Vec3, behind: LinearRgb) -> LinearRgb {
        let environment = &self.environment;
        let around = diamond_angle(direction.x, direction.z);
        let elevation = direction.y;
        let treeline = environment.treeline_height * self.tables.treeline(around);
        if elevation < treeline {
            return environment.treeline_color;
        }
        let hills = environment.hills_height * self.tables.hills(around);
        if elevation < hills {
            // Hazier towards their tops, which are farther away.
            let haze = 0.5 * elevation / hills.max(1e-12);
            return environment.hills_color.lerp(environment.horizon, haze);
        }
        behind
    }

    /// The tiled ground plane one unit below the eye, blending into the horizon haze where the
    /// tiles would shrink below a pixel.
    fn ground(&self, direction: Vec3) -> LinearRgb {
        let environment = &self.environment;
        let depression = -direction.y;
        // A narrow haze band (about 1°) blends the horizon into the ground, so the horizon
        // line is soft rather than a one-pixel step.
        let haze = (depression * 60.0).min(1.0);
        let mut ground = environment.ground;
        if environment.ground_tile > 0.0 && environment.ground_tile.is_finite() {
            let visible = smoothstep((depression - GROUND_FADE.0) / (GROUND_FADE.1 - GROUND_FADE.0));
            let mut tone = MEAN_TILE_TONE;
            if visible > 0.0 {
                let reach = 1.0 / (depression * environment.ground_tile);
                tone += (tile_tone(direction.x * reach, direction.z * reach) - MEAN_TILE_TONE) * visible;
            }
            ground = ground * tone;
        }
        environment.horizon.lerp(ground, haze)
    }
}

/// Half the width of the grout between tiles, as a fraction of a tile.
const GROUT: f64 = 0.05;

/// Brightness of the grout, as a factor of the light tiles' colour.
const GROUT_TONE: f64 = 0.3;

/// The brightness of a tiled floor at (`u`, `v`) in tile units, as a factor: 1 on light tiles,
/// 0.6 on dark ones (a checker), 0.3 on the grout between them (a tenth of a tile wide).
pub(crate) fn tile_tone(u: f64, v: f64) -> f64 {
    let (u_cell, u_fraction) = split(u);
    let (v_cell, v_fraction) = split(v);
    if on_grout(u_fraction) || on_grout(v_fraction) {
        GROUT_TONE
    } else if (u_cell ^ v_cell) & 1 == 0 {
        1.0
    } else {
        0.6
    }
}

/// The grout lines at integer `u` alone, as a factor: 0.3 on them, 1 between.
pub(crate) fn grout_tone(u: f64) -> f64 {
    if on_grout(split(u).1) { GROUT_TONE } else { 1.0 }
}

/// Whether a position `fraction` (0..1) across a tile lies on the grout at its edges.
fn on_grout(fraction: f64) -> bool {
    !(GROUT..=1.0 - GROUT).contains(&fraction)
}

/// Integer part (floor, saturating far beyond any tile a pixel can show) and fraction of `x`.
fn split(x: f64) -> (i64, f64) {
    // Truncation, corrected below zero: `f64::floor` is a library call on baseline x86-64.
    let truncated = x as i64;
    let cell = if (truncated as f64) > x { truncated - 1 } else { truncated };
    (cell, x - cell as f64)
}

/// `3t² − 2t³` of `t` clamped to [0, 1].
fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// A monotone stand-in for the azimuth of (`x`, `z`), in [0, 4) around the circle, without a
/// trigonometric call: the position along the diamond |x| + |z| = 1. Continuous everywhere
/// except the wrap from 4 back to 0; (0, 0) gives 1.
fn diamond_angle(x: f64, z: f64) -> f64 {
    let sum = x.abs() + z.abs();
    let p = if sum > 0.0 { x / sum } else { 0.0 };
    if z >= 0.0 { 1.0 - p } else { 3.0 + p }
}

/// Side of the square cloud texture, texels (a power of two: coordinates wrap with a mask).
const CLOUD_TEXELS: usize = 256;

/// Samples of each skyline profile around the horizon.
const SKYLINE_SAMPLES: usize = 2048;

/// The environment's baked noise, shared by every frame of the process.
///
/// Built from the integer hash [`lattice_value`] only, so its contents are the same on every
/// run and every machine that rounds f64 arithmetic the IEEE way.
#[derive(Debug)]
pub(crate) struct NoiseTables {
    /// Periodic fBm (value noise, four octaves, β = 2 in amplitude halving), 0..1,
    /// `CLOUD_TEXELS²` row-major; one texture period spans 4 cloud-plane units.
    clouds: Vec<f32>,
    /// Hill heights around the horizon, 0..1.
    hills: Vec<f32>,
    /// Treeline heights around the horizon, 0..1: gaps, crowns and spikes.
    treeline: Vec<f32>,
}

/// Cloud-plane units per cloud-texture period.
const CLOUD_PERIOD: f64 = 4.0;

impl NoiseTables {
    fn get() -> &'static Self {
        static TABLES: OnceLock<NoiseTables> = OnceLock::new();
        TABLES.get_or_init(Self::build)
    }

    fn build() -> Self {
        let n = CLOUD_TEXELS;
        let mut clouds = Vec::with_capacity(n * n);
        for row in 0..n {
            for column in 0..n {
                let (u, v) = (column as f64 / n as f64, row as f64 / n as f64);
                let mut sum = 0.0;
                let mut amplitude = 0.5;
                let mut total = 0.0;
                // Octaves of 5, 10, 20 and 40 lattice cells per period: the period is 4 plane
                // units, so the largest clouds are about 0.8 units across.
                for octave in 0..4_u32 {
                    let cells = 5_u32 << octave;
                    sum += amplitude * periodic_value_noise(u, v, cells, octave);
                    total += amplitude;
                    amplitude *= 0.5;
                }
                clouds.push((sum / total) as f32);
            }
        }
        let around = |i: usize| i as f64 / SKYLINE_SAMPLES as f64;
        let hills = (0..SKYLINE_SAMPLES)
            .map(|i| {
                let t = around(i);
                // Broad ridges with smaller shoulders, never quite down to the horizon.
                let ridge = 0.6 * periodic_value_noise_1d(t, 7, 11)
                    + 0.3 * periodic_value_noise_1d(t, 23, 12)
                    + 0.1 * periodic_value_noise_1d(t, 71, 13);
                (0.15 + 0.85 * ridge) as f32
            })
            .collect();
        let treeline = (0..SKYLINE_SAMPLES)
            .map(|i| {
                let t = around(i);
                // Clumps of trees (slow noise, cut to leave gaps) with jagged crowns (fast noise).
                let clump = periodic_value_noise_1d(t, 29, 21);
                let crowns = periodic_value_noise_1d(t, 400, 22);
                let present = ((clump - 0.35) * 4.0).clamp(0.0, 1.0);
                (present * (0.45 + 0.55 * crowns)) as f32
            })
            .collect();
        Self { clouds, hills, treeline }
    }

    /// Bilinear cloud density at cloud-plane point (`x`, `z`), wrapping around the texture.
    fn cloud(&self, x: f64, z: f64) -> f64 {
        let scale = CLOUD_TEXELS as f64 / CLOUD_PERIOD;
        let (column, along_x) = split(x * scale);
        let (row, along_z) = split(z * scale);
        let mask = CLOUD_TEXELS as i64 - 1;
        // Masks of i64 values keep the indices in 0..CLOUD_TEXELS, negatives included.
        let at = |column: i64, row: i64| {
            f64::from(self.clouds[((row & mask) as usize) * CLOUD_TEXELS + (column & mask) as usize])
        };
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let near = lerp(at(column, row), at(column + 1, row), along_x);
        let far = lerp(at(column, row + 1), at(column + 1, row + 1), along_x);
        lerp(near, far, along_z)
    }

    /// Hill profile at `around` (a [`diamond_angle`] in [0, 4)), 0..1.
    fn hills(&self, around: f64) -> f64 {
        profile(&self.hills, around)
    }

    /// Treeline profile at `around`, 0..1.
    fn treeline(&self, around: f64) -> f64 {
        profile(&self.treeline, around)
    }
}

/// Linear interpolation in a periodic profile sampled over [0, 4).
fn profile(samples: &[f32], around: f64) -> f64 {
    let count = samples.len();
    let position = (around * 0.25 * count as f64).clamp(0.0, count as f64);
    let (index, fraction) = split(position);
    // `index` is in 0..=count: the modulo wraps the last sample onto the first.
    let index = usize::try_from(index).unwrap_or(0) % count;
    let a = f64::from(samples[index]);
    let b = f64::from(samples[(index + 1) % count]);
    a + (b - a) * fraction
}

/// Value noise with `cells` lattice cells per unit period at (`u`, `v`) in [0, 1)²,
/// smoothstep-interpolated, 0..1; `layer` picks an independent lattice.
fn periodic_value_noise(u: f64, v: f64, cells: u32, layer: u32) -> f64 {
    let (x, y) = (u * f64::from(cells), v * f64::from(cells));
    let (column, along_x) = split(x);
    let (row, along_y) = split(y);
    // `x`, `y` are in [0, cells): the casts hold; the modulo wraps the far corners.
    let (column, row) = (column as u32 % cells, row as u32 % cells);
    let (next_column, next_row) = ((column + 1) % cells, (row + 1) % cells);
    let (sx, sy) = (smoothstep(along_x), smoothstep(along_y));
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let near = lerp(lattice_value(column, row, layer), lattice_value(next_column, row, layer), sx);
    let far = lerp(lattice_value(column, next_row, layer), lattice_value(next_column, next_row, layer), sx);
    lerp(near, far, sy)
}

/// One-dimensional periodic value noise over `t` in [0, 1), `cells` cells per period, 0..1.
fn periodic_value_noise_1d(t: f64, cells: u32, layer: u32) -> f64 {
    periodic_value_noise(t, 0.0, cells, layer)
}

/// A value in [0, 1) for lattice point (`x`, `y`) of lattice `layer`: an integer hash (the
/// multiply–xorshift finaliser of MurmurHash3) of the three, so the noise needs no stored state.
pub(crate) fn lattice_value(x: u32, y: u32, layer: u32) -> f64 {
    // The odd constant keeps lattice point (0, 0) of layer 0 from hashing to 0.
    let mut h = x.wrapping_mul(0x8da6_b343)
        ^ y.wrapping_mul(0xd816_3841)
        ^ layer.wrapping_mul(0xcb1a_b31f)
        ^ 0x9e37_79b9;
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^= h >> 16;
    f64::from(h) / 4_294_967_296.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: LinearRgb, b: LinearRgb) -> bool {
        (a.red - b.red).abs() + (a.green - b.green).abs() + (a.blue - b.blue).abs() < 1e-12
    }

    /// With the clouds, the skyline and the tiles switched off, what is left is the gradient.
    #[test]
    fn sky_gradient_runs_from_horizon_to_zenith() {
        let environment = Environment {
            sun_direction: [0.0, -1.0, 0.0],
            cloud_cover: 0.0,
            hills_height: 0.0,
            treeline_height: 0.0,
            ground_tile: 0.0,
            ..Environment::default()
        };
        assert!(close(environment.radiance([0.0, 1.0, 0.0]), environment.zenith));
        assert!(close(environment.radiance([1.0, 0.0, 0.0]), environment.horizon));
        assert!(close(environment.radiance([0.0, -1.0, 0.0]), environment.ground));
    }

    #[test]
    fn the_sun_is_the_brightest_direction() {
        let environment = Environment { hills_height: 0.0, treeline_height: 0.0, ..Environment::default() };
        let at_sun = environment.radiance(environment.sun_direction);
        assert_eq!(at_sun, environment.sun_radiance);
        let beside = environment.radiance([0.0, 1.0, 0.0]);
        assert!(at_sun.red > 10.0 * beside.red);
    }

    /// Directions at one elevation, all the way round.
    fn ring(elevation_degrees: f64, count: usize) -> impl Iterator<Item = [f64; 3]> {
        let elevation = elevation_degrees.to_radians();
        (0..count).map(move |i| {
            let azimuth = i as f64 / count as f64 * std::f64::consts::TAU;
            [azimuth.cos() * elevation.cos(), elevation.sin(), azimuth.sin() * elevation.cos()]
        })
    }

    fn luminance(c: LinearRgb) -> f64 {
        0.2126 * c.red + 0.7152 * c.green + 0.0722 * c.blue
    }

    /// Clouds exist: a clear gradient sky is the same all round one elevation, while the
    /// default sky at 30° swings by more than half of the zenith-to-horizon difference, both
    /// brighter (cloud tops) and darker (clear sky) than the gradient alone.
    #[test]
    fn the_sky_has_clouds_at_one_elevation() {
        let environment = Environment::default();
        let sky = PreparedSky::new(&environment);
        let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
        let sun = sky.sun;
        for direction in ring(30.0, 720) {
            let direction = Vec3::from_array(direction);
            if direction.dot(sun) > 0.5 {
                continue; // the sun's glow is not cloud
            }
            let l = luminance(sky.radiance_towards(direction));
            (low, high) = (low.min(l), high.max(l));
        }
        let gradient = luminance(environment.horizon) - luminance(environment.zenith);
        assert!(high - low > 0.5 * gradient, "luminance at 30° spans only {low}..{high}");
        let clear = Environment { cloud_cover: 0.0, ..environment };
        let clear_sky = PreparedSky::new(&clear);
        let values: Vec<f64> = ring(30.0, 720)
            .map(Vec3::from_array)
            .filter(|d| d.dot(sun) <= 0.5)
            .map(|d| luminance(clear_sky.radiance_towards(d)))
            .collect();
        let spread = values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - values.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread < 1e-9, "a clear sky should be uniform round one elevation: {spread}");
    }

    /// The skyline is there: just above the horizon some directions hit the dark treeline and
    /// others the hills or the sky, several times brighter.
    #[test]
    fn the_horizon_has_a_skyline_with_contrast() {
        let environment = Environment { cloud_cover: 0.0, ..Environment::default() };
        let values: Vec<f64> = ring(1.5, 1440).map(|d| luminance(environment.radiance(d))).collect();
        let dark = values.iter().filter(|&&l| l < 2.0 * luminance(environment.treeline_color)).count();
        let bright = values.iter().filter(|&&l| l > 4.0 * luminance(environment.treeline_color)).count();
        assert!(dark > 100 && bright > 100, "treeline {dark}, hills or sky {bright} of {}", values.len());
    }

    /// The same direction gives the same bits, and the tables are a pure function (rebuilt
    /// from scratch they are identical).
    #[test]
    fn the_environment_is_deterministic() {
        let environment = Environment::default();
        let rebuilt = NoiseTables::build();
        assert_eq!(rebuilt.clouds, NoiseTables::get().clouds);
        assert_eq!(rebuilt.treeline, NoiseTables::get().treeline);
        for direction in ring(12.0, 50).chain(ring(-20.0, 50)) {
            assert_eq!(environment.radiance(direction), environment.radiance(direction));
        }
        // Pinned values of the hash: a change to the noise shows up here, not only in pictures.
        assert_eq!(lattice_value(0, 0, 0), 0.573_397_580_068_558_5);
        assert!((lattice_value(1, 2, 3) - lattice_value(1, 2, 4)).abs() > 1e-3);
    }

    #[test]
    fn the_ground_is_tiled_and_a_black_ground_stays_black() {
        let environment = Environment::default();
        let tones: Vec<f64> = (0..200)
            .map(|i| {
                let x = -1.0 + f64::from(i) * 0.01;
                luminance(environment.radiance([x, -1.0, 0.13]))
            })
            .collect();
        let brightest = tones.iter().copied().fold(0.0, f64::max);
        let darkest = tones.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(brightest > 2.5 * darkest, "ground tones {darkest}..{brightest}");
        let black = Environment { ground: LinearRgb::BLACK, horizon: LinearRgb::BLACK, ..environment };
        for direction in ring(-10.0, 100).chain(ring(-60.0, 100)) {
            assert_eq!(black.radiance(direction), LinearRgb::BLACK, "{direction:?}");
        }
    }

    #[test]
    fn degenerate_directions_and_parameters_stay_finite() {
        let odd = Environment { cloud_cover: f64::NAN, ground_tile: f64::INFINITY, ..Environment::default() };
        for direction in [[0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [1e-300, -1e-300, 0.0], [0.0, 1e-12, -1.0]] {
            let c = odd.radiance(direction);
            assert!(c.red.is_finite() && c.green.is_finite() && c.blue.is_finite(), "{direction:?}: {c:?}");
        }
    }

    #[test]
    fn profiles_wrap_round_the_horizon() {
        let samples = [0.0_f32, 1.0, 0.5, 0.25];
        assert_eq!(profile(&samples, 0.0), 0.0);
        assert_eq!(profile(&samples, 1.0), 1.0);
        assert!((profile(&samples, 3.5) - 0.125).abs() < 1e-12);
        assert_eq!(profile(&samples, 4.0), 0.0);
        assert_eq!(diamond_angle(1.0, 0.0), 0.0);
        assert_eq!(diamond_angle(0.0, 1.0), 1.0);
        assert_eq!(diamond_angle(-1.0, 0.0), 2.0);
        assert_eq!(diamond_angle(0.0, -1.0), 3.0);
    }
}
