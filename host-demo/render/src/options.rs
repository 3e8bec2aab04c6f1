//! The knobs of a render: quality, environment, water optics and splash sprites.

use super::color::LinearRgb;
use super::environment::Environment;
use super::shading::WaterOptics;

/// Largest supersampling factor honoured, samples per axis (64 samples per pixel).
pub const MAX_ANTIALIAS: u32 = 8;

/// Options shared by [`render_perspective`](super::render_perspective) and
/// [`render_top_down`](super::render_top_down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Supersampling, samples per axis per pixel. 1: one sample at each pixel centre. `n ≥ 2`:
    /// adaptive (see [`antialias_threshold`](Self::antialias_threshold)): pixel corners are
    /// sampled, and pixels whose corners disagree get an `n × n` grid, box-filtered.
    /// Default 2; range 1..=[`MAX_ANTIALIAS`], 0 counts as 1 and larger values as the maximum.
    pub antialias: u32,
    /// Largest difference in encoded brightness (0..=1, gamma 2) between a pixel's corners that
    /// still counts as smooth (no extra samples). Default 0.08 (about 20 of 255 levels: against
    /// a 4 × 4 supersampled reference, 0.36 % of the timing example's pixels are off by more
    /// than 8 levels, against 0.31 % at 0.03 for a third more work, and 0.97 % with no
    /// antialiasing); 0 supersamples every pixel. Unused when `antialias` is 1.
    pub antialias_threshold: f64,
    /// What the water reflects.
    pub environment: Environment,
    /// Water, floor and highlight optics.
    pub water: WaterOptics,
    /// Splash sprite radius in mesh cells (`min(Δx, Δz)`). Default 0.8; range > 0.
    /// Sprites smaller than a pixel are drawn one pixel wide with their opacity scaled by
    /// their true area, so distant splashes fade instead of flickering.
    pub splash_radius_cells: f64,
    /// Largest sprite radius on screen, as a fraction of the image height, but never below 1.5
    /// pixels. Default 0.009 (3.2 pixels at 360 lines): spray along a crest reads as spray at
    /// 640 × 360, and a droplet passing close to a low camera stays a droplet instead of a
    /// blurred disc the size of a cloud. Range ≥ 0 (0: no
    /// cap).
    pub splash_max_radius_of_height: f64,
    /// Opacity at a sprite's centre, falling to 0 at its rim as `(1 − r²)²`. Default 0.85; range 0..=1.
    pub splash_opacity: f64,
    /// Colour of splash droplets (lit foam), linear. Default (0.85, 0.9, 0.95).
    pub splash_color: LinearRgb,
    /// Ray-march step in mesh cells, measured horizontally (perspective only); smaller finds
    /// thinner crests at grazing angles and costs proportionally more. Default 1; range (0, 4].
    pub march_step_cells: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            antialias: 2,
            antialias_threshold: 0.08,
            environment: Environment::default(),
            water: WaterOptics::default(),
            splash_radius_cells: 0.8,
            splash_max_radius_of_height: 0.009,
            splash_opacity: 0.85,
            splash_color: LinearRgb::new(1.0, 0.96, 0.82),
            march_step_cells: 1.0,
        }
    }
}

impl RenderOptions {
    /// The supersampling factor actually used: `antialias` clamped to 1..=[`MAX_ANTIALIAS`].
    pub fn samples_per_axis(&self) -> u32 {
        self.antialias.clamp(1, MAX_ANTIALIAS)
    }

    /// Sample offsets within a pixel, in pixels: the centres of an `n × n` grid.
    pub(crate) fn sample_offsets(&self) -> Vec<(f64, f64)> {
        let n = self.samples_per_axis();
        let centre = |i: u32| (f64::from(i) + 0.5) / f64::from(n);
        (0..n).flat_map(|row| (0..n).map(move |column| (centre(column), centre(row)))).collect()
    }
}
