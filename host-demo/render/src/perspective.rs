//! The perspective view: a ray-marched primary ray per sample, rows in parallel, then the
//! splash sprites.

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;

use super::camera::Camera;
use super::frame::LinearFrame;
use super::height_field::{HeightFieldView, SurfaceSampler};
use super::options::RenderOptions;
use super::ray_march::{MarchSteps, RayHit, RayMarcher};
use super::sampling::{Sample, sample_image};
use super::shading::{FloorPattern, SurfaceShader};
use super::sprites::{Splash, SpriteStyle, splat_perspective};

/// Render `field` and `splashes` seen through `camera` into the whole of `target`'s bounding
/// box, drawing every pixel exactly once.
///
/// Pixels are supersampled adaptively per [`RenderOptions::antialias`]. A ray that misses the
/// water sees the environment; one that meets the surface gets the Fresnel mix of the
/// reflected environment and the light refracted from the floor, plus the sun highlight; one
/// that enters the tank below the surface, through a side wall, sees the water's cross-section.
/// Splashes are then blended in as sprites, hidden where the water is nearer.
/// Rows are shaded in parallel on rayon's pool; the result does not depend on the thread count.
///
/// # Panics
/// If `field` is invalid (see [`HeightFieldView::validate`]).
pub fn render_perspective<D>(
    target: &mut D,
    field: &HeightFieldView,
    splashes: &[Splash],
    camera: &Camera,
    options: &RenderOptions,
) -> Result<(), D::Error>
where
    D: DrawTarget<Color = Rgb888>,
{
    let area = target.bounding_box();
    if area.size.width == 0 || area.size.height == 0 {
        return Ok(());
    }
    let sampler = SurfaceSampler::new(field);
    let mut frame = shade_frame(&sampler, camera, options, area.size);
    let cell = field.cell_x().min(field.cell_z());
    splat_perspective(&mut frame, splashes, camera, &SpriteStyle::new(options, cell));
    frame.present(target, &Rectangle::new(area.top_left, area.size))
}

/// Shade every pixel of a `size` image (no sprites yet).
fn shade_frame(
    sampler: &SurfaceSampler,
    camera: &Camera,
    options: &RenderOptions,
    size: Size,
) -> LinearFrame {
    let (width, height) = (size.width, size.height);
    let field = &sampler.field;
    let shader = SurfaceShader::new(&options.environment, &options.water, field, FloorPattern::Tiles);
    let marcher = RayMarcher::new(sampler);
    let steps = MarchSteps {
        step_cells: options.march_step_cells.clamp(1e-3, 4.0),
        // A sample covers 1/n of a pixel: march no finer than that at distance.
        cone_slope: camera.pixel_angle(height) / f64::from(options.samples_per_axis()),
    };
    let origin = camera.origin();
    let tank_in_image = image_bounds_of(&marcher, camera, size);
    sample_image(width as usize, height as usize, options, |x, y| {
        let direction = camera.ray_through(x, y, width, height);
        let hit = match tank_in_image {
            Some(bounds) if !bounds.contains(x, y) => RayHit::Miss,
            _ => marcher.intersect(origin, direction, steps),
        };
        match hit {
            RayHit::Miss => Sample { color: shader.sky.radiance_towards(direction), distance: f64::INFINITY },
            RayHit::Surface { distance, point } => {
                let normal = sampler.normal(point.x, point.z);
                let water = shader.surface_light(direction, normal, point).total();
                let color = shader.with_foam(water, normal, point, sampler.foam(point.x, point.z));
                Sample { color, distance }
            }
            RayHit::CrossSection { distance, point, surface } => {
                Sample { color: shader.cross_section(direction, point, surface - point.y), distance }
            }
        }
    })
}

/// An axis-aligned rectangle of continuous image coordinates.
#[derive(Clone, Copy, Debug)]
struct ImageBounds {
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
}

impl ImageBounds {
    fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.left && x <= self.right && y >= self.top && y <= self.bottom
    }
}

/// Where the march's box can appear in the image, widened by a pixel against rounding; `None`
/// when a box corner is behind the camera (then every ray must be tested).
///
/// A box entirely in front of the camera projects inside the rectangle around its projected
/// corners, so a sample outside it sees the environment: most samples skip the box test.
fn image_bounds_of(marcher: &RayMarcher, camera: &Camera, size: Size) -> Option<ImageBounds> {
    let (low, high) = marcher.bounds();
    let mut bounds = ImageBounds {
        left: f64::INFINITY,
        right: f64::NEG_INFINITY,
        top: f64::INFINITY,
        bottom: f64::NEG_INFINITY,
    };
    for x in [low.x, high.x] {
        for y in [low.y, high.y] {
            for z in [low.z, high.z] {
                let corner = camera.project([x, y, z], size.width, size.height)?;
                bounds.left = bounds.left.min(corner.x - 1.0);
                bounds.right = bounds.right.max(corner.x + 1.0);
                bounds.top = bounds.top.min(corner.y - 1.0);
                bounds.bottom = bounds.bottom.max(corner.y + 1.0);
            }
        }
    }
    Some(bounds)
}
