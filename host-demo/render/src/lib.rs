//! The water renderer: draws reconstructed height fields into any embedded-graphics
//! `DrawTarget<Color = Rgb888>`, after the paper's look (SPEC §8): environment reflection,
//! refraction towards the floor, the Fresnel term, and splashes as point sprites.
//!
//! Layers, from the surface to the file:
//!
//! - [`HeightFieldView`] (`height_field`): the borrowed height grid; bilinear heights and normals
//!   from central differences.
//! - `ray_march`: where a view ray first meets the water (block ceilings to skip empty space,
//!   cell-sized steps, regula falsi).
//! - [`Camera`] (`camera`): perspective primary rays and the projection used by sprites;
//!   [`Camera::paper_view`] (the default: low, close and oblique, like the paper's figures)
//!   and [`Camera::overview`] (the whole tank).
//! - [`Environment`] (`environment`): the procedural surroundings the water reflects, a
//!   direction-only stand-in for the paper's cube map: sky with fBm clouds, sun, a skyline of
//!   hills and trees, a tiled ground; deterministic (fixed integer hashes, no randomness).
//! - [`fresnel_schlick`], [`WaterOptics`] (`shading`): Fresnel split between reflection and
//!   refraction with Beer–Lambert absorption over a tiled floor (seen through the surface and
//!   through the side walls), plus the sun highlight.
//! - [`Splash`] (`sprites`): soft, depth-tested point sprites.
//! - [`render_perspective`] (`perspective`) and [`render_top_down`] (`top_down`): the two views,
//!   supersampled per [`RenderOptions`] (`options`), rows in parallel with rayon. Both shade into
//!   a linear-light buffer (`frame`) and draw each target pixel exactly once.
//! - [`PngTarget`] (`png_target`), [`write_apng`] (`animation`), [`contact_sheet`] and
//!   [`caption`] (`sheet`): images in memory, PNG and animated PNG files, labelled sheets.
//!
//! # Cost
//!
//! One 640 × 360 perspective frame of the `render_timing` example (a synthetic surging wave on
//! a 128 × 128 mesh, 400 splashes, [`Camera::overview`], the default camera until issue 20),
//! on one rayon thread of the 2-core build machine, which other jobs were loading at the time
//! (load average 4 to 7), before the structured environment:
//!
//! | antialias | samples per pixel | instructions (cachegrind) | on-CPU time |
//! |---|---|---|---|
//! | 1 | 1 | 177 M | 24–30 ms |
//! | 2 (default: adaptive, threshold 0.08) | ≈ 1.1 | 274 M | 40–46 ms |
//! | 2, threshold 0.03 | ≈ 1.3 | 363 M | 58–62 ms |
//!
//! With the structured environment (clouds, skyline, tiles) the overview frame measured the
//! same on-CPU time as before it (32.0 against 31.8 ms at antialias 2, 20.0 against 18.5 ms
//! at 1); the default [`Camera::paper_view`] frame costs 40 ms at antialias 2 (24 ms at 1),
//! because water, which must be ray-marched, fills most of its frame instead of a third.
//!
//! Three fifths of the instructions are the ray march. The few refined pixels cost as much
//! as many others, because they sit where rays graze the water. Instruction counts are the
//! figure to compare across changes on a shared machine (`render_timing --single-frame`).
//!
//! Colours are shaded in linear light ([`LinearRgb`]) and encoded with gamma 2 only when
//! drawn. Everything is deterministic: no clock, no randomness, no dependence on thread count.
//!
//! ```
//! use waveslice_render::{Camera, HeightFieldView, PngTarget, RenderOptions, render_perspective};
//!
//! let heights = vec![0.5; 16 * 8];
//! let field = HeightFieldView {
//!     columns: 16, rows: 8, length_x: 2.0, length_z: 1.0,
//!     heights: &heights, rest_level: 0.5, floor: 0.0, foam: None,
//! };
//! let mut image = PngTarget::new(64, 36)?;
//! render_perspective(&mut image, &field, &[], &Camera::paper_view(&field)?, &RenderOptions::default())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod animation;
mod camera;
mod color;
mod environment;
mod error;
mod frame;
mod height_field;
mod options;
mod perspective;
mod png_target;
mod ray_march;
mod sampling;
mod shading;
mod sheet;
mod sprites;
mod top_down;
mod vector;

pub use animation::{ApngWriter, write_apng};
pub use camera::{Camera, Projection};
pub use color::LinearRgb;
pub use environment::Environment;
pub use error::{
    MAX_EXTENT_M, MAX_IMAGE_SIDE, MAX_RENDER_PIXELS, RENDER_BYTES_PER_PIXEL, RenderError, check_render_size,
};
pub use height_field::HeightFieldView;
pub use options::{MAX_ANTIALIAS, RenderOptions};
pub use perspective::render_perspective;
pub use png_target::PngTarget;
pub use shading::{WATER_REFRACTIVE_INDEX, WaterOptics, fresnel_schlick};
pub use sheet::{caption, contact_sheet};
pub use sprites::Splash;
pub use top_down::render_top_down;
