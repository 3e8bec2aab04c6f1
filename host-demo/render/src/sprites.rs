//! Splash particles as soft point sprites: round, fading `(1 − r²)²` to the rim, blended over
//! the shaded water and hidden where the water is nearer to the eye.

use super::camera::Camera;
use super::color::LinearRgb;
use super::frame::LinearFrame;
use super::options::RenderOptions;

/// One splash droplet to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Splash {
    /// Position (x, y, z) in metres, in the height field's frame.
    pub position: [f64; 3],
}

/// The look shared by every sprite of one render.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SpriteStyle {
    /// World radius, metres.
    pub radius: f64,
    /// Largest radius on screen as a fraction of the image height (0: no cap).
    pub max_radius_of_height: f64,
    pub opacity: f64,
    pub color: LinearRgb,
}

impl SpriteStyle {
    /// The sprite look of `options`, with the radius given in cells of `cell` metres.
    pub fn new(options: &RenderOptions, cell: f64) -> Self {
        Self {
            radius: options.splash_radius_cells.max(0.0) * cell,
            max_radius_of_height: options.splash_max_radius_of_height.max(0.0),
            opacity: options.splash_opacity.clamp(0.0, 1.0),
            color: options.splash_color,
        }
    }
}

/// Draw `splashes` seen through `camera`, farthest first so nearer sprites blend over farther
/// ones; a sprite shows in a pixel only if it is nearer than the water seen there.
pub(crate) fn splat_perspective(
    frame: &mut LinearFrame,
    splashes: &[Splash],
    camera: &Camera,
    style: &SpriteStyle,
) {
    // The frame was sized from a `DrawTarget`'s u32 size, so these casts are exact.
    let (width, height) = (frame.width as u32, frame.height as u32);
    let mut projected: Vec<_> = splashes
        .iter()
        .filter(|splash| splash.position.iter().all(|c| c.is_finite()))
        .filter_map(|splash| camera.project(splash.position, width, height))
        .collect();
    projected.sort_by(|a, b| b.distance.total_cmp(&a.distance));
    // Never below 1.5 pixels, so that the cap never makes a droplet fainter than a pixel.
    let cap = if style.max_radius_of_height > 0.0 {
        (style.max_radius_of_height * f64::from(height)).max(1.5)
    } else {
        f64::INFINITY
    };
    for point in projected {
        let radius = (style.radius * point.pixels_per_metre).min(cap);
        let disc = Disc { centre: (point.x, point.y), radius: (radius, radius), depth: Some(point.distance) };
        disc.blend_into(frame, style);
    }
}

/// A sprite's footprint in the image.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Disc {
    /// Centre in continuous pixel coordinates (pixel centres at `i + ½`).
    pub centre: (f64, f64),
    /// Radii along the image's x and y, pixels (an ellipse when the view scales x and z apart).
    pub radius: (f64, f64),
    /// Distance from the eye, metres, for the depth test; `None` when already known visible.
    pub depth: Option<f64>,
}

impl Disc {
    /// Blend this sprite over `frame`, touching only pixels whose centre lies strictly inside
    /// the footprint.
    pub fn blend_into(&self, frame: &mut LinearFrame, style: &SpriteStyle) {
        if !(self.radius.0 > 0.0 && self.radius.1 > 0.0) {
            return;
        }
        // Below a pixel, draw one pixel wide with opacity scaled by the true area.
        let coverage = self.radius.0.min(1.0) * self.radius.1.min(1.0);
        let (radius_x, radius_y) = (self.radius.0.max(1.0), self.radius.1.max(1.0));
        let opacity = style.opacity * coverage;
        let span = |centre: f64, radius: f64, size: usize| {
            // Clamped to [0, size] before the casts, so they cannot wrap.
            let first = (centre - radius).floor().clamp(0.0, size as f64) as usize;
            let end = (centre + radius).ceil().clamp(0.0, size as f64) as usize;
            first..end
        };
        for row in span(self.centre.1, radius_y, frame.height) {
            let offset_y = (row as f64 + 0.5 - self.centre.1) / radius_y;
            for column in span(self.centre.0, radius_x, frame.width) {
                let offset_x = (column as f64 + 0.5 - self.centre.0) / radius_x;
                let squared = offset_x * offset_x + offset_y * offset_y;
                if squared >= 1.0 {
                    continue;
                }
                let index = row * frame.width + column;
                if self.depth.is_some_and(|depth| depth >= frame.distances[index]) {
                    continue;
                }
                let fade = 1.0 - squared;
                frame.colors[index] = frame.colors[index].lerp(style.color, opacity * fade * fade);
            }
        }
    }
}
