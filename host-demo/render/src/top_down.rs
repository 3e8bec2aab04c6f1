//! The orthographic top-down view: the tank stretched over the whole target, x across the
//! columns and z down the rows, every sample looking straight down.

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;

use super::frame::LinearFrame;
use super::height_field::{HeightFieldView, SurfaceSampler};
use super::options::RenderOptions;
use super::sampling::{Sample, sample_image};
use super::shading::{FloorPattern, SurfaceShader};
use super::sprites::{Disc, Splash, SpriteStyle};
use super::vector::Vec3;

/// Render `field` seen from straight above into the whole of `target`'s bounding box, drawing
/// every pixel exactly once.
///
/// Image point `(u, v)` (continuous pixels, pixel centres at `i + ½`) shows tank point
/// `x = u·length_x/width`, `z = v·length_z/height`; each sample is shaded as the surface seen
/// by a ray straight down, and pixels are supersampled adaptively per
/// [`RenderOptions::antialias`]. Splashes above the surface at their
/// own (x, z) are drawn as sprites (elliptical when the image and the tank differ in aspect);
/// splashes below it are hidden.
///
/// A field whose rows are all equal gives identical image rows: the sampling, normals and
/// shading are exact in that case, not just close.
///
/// # Panics
/// If `field` is invalid (see [`HeightFieldView::validate`]).
pub fn render_top_down<D>(
    target: &mut D,
    field: &HeightFieldView,
    splashes: &[Splash],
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
    let mut frame = shade_frame(&sampler, options, area.size);
    let cell = field.cell_x().min(field.cell_z());
    let style = SpriteStyle::new(options, cell);
    let pixels_per_metre =
        (f64::from(area.size.width) / field.length_x, f64::from(area.size.height) / field.length_z);
    for splash in splashes {
        let [x, y, z] = splash.position;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) || y <= sampler.height(x, z) {
            continue;
        }
        let disc = Disc {
            centre: (x * pixels_per_metre.0, z * pixels_per_metre.1),
            radius: (style.radius * pixels_per_metre.0, style.radius * pixels_per_metre.1),
            depth: None,
        };
        disc.blend_into(&mut frame, &style);
    }
    frame.present(target, &Rectangle::new(area.top_left, area.size))
}

fn shade_frame(sampler: &SurfaceSampler, options: &RenderOptions, size: Size) -> LinearFrame {
    let field = &sampler.field;
    let shader =
        SurfaceShader::new(&options.environment, &options.water, field, FloorPattern::StripesAcrossX);
    let metres_per_pixel = (field.length_x / f64::from(size.width), field.length_z / f64::from(size.height));
    let down = Vec3::new(0.0, -1.0, 0.0);
    sample_image(size.width as usize, size.height as usize, options, |u, v| {
        let (x, z) = (u * metres_per_pixel.0, v * metres_per_pixel.1);
        let point = Vec3::new(x, sampler.height(x, z), z);
        let normal = sampler.normal(x, z);
        let water = shader.surface_light(down, normal, point).total();
        Sample {
            color: shader.with_foam(water, normal, point, sampler.foam(x, z)),
            // Sprites are depth-tested against the height at their own position instead.
            distance: f64::INFINITY,
        }
    })
}
