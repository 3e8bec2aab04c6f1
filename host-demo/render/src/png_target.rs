//! An RGB image in memory that is a plain embedded-graphics `DrawTarget`, plus `save(path)`.
//!
//! Pixels outside the image are clipped (ignored), as a real display would; the strict
//! checks belong to the test mock, not here.

use std::io::Write;
use std::path::Path;

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;

use super::error::{MAX_IMAGE_SIDE, RenderError};

/// An 8-bit RGB image, row-major, top row first, that any embedded-graphics drawing can target.
///
/// ```
/// use embedded_graphics::{pixelcolor::Rgb888, prelude::*};
/// use waveslice_render::PngTarget;
///
/// let mut image = PngTarget::new(4, 2)?;
/// Pixel(Point::new(3, 1), Rgb888::RED).draw(&mut image)?;
/// Pixel(Point::new(9, 9), Rgb888::RED).draw(&mut image)?; // outside: clipped
/// assert_eq!(image.pixel(3, 1), Some(Rgb888::RED));
/// assert_eq!(image.pixel(9, 9), None);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PngTarget {
    width: u32,
    height: u32,
    /// `3 · width · height` bytes, R, G, B per pixel.
    rgb: Vec<u8>,
}

impl PngTarget {
    /// A black image of `width × height` pixels; each side must be in `1..=8192`.
    pub fn new(width: u32, height: u32) -> Result<Self, RenderError> {
        Self::check_size(width, height)?;
        // Both sides ≤ 8192, so 3·w·h ≤ 2^27.6 fits any usize of 32 bits or more.
        let byte_count = 3 * width as usize * height as usize;
        Ok(Self { width, height, rgb: vec![0; byte_count] })
    }

    /// Whether `width × height` is a size [`new`](Self::new) accepts (each side in
    /// `1..=MAX_IMAGE_SIDE`), without allocating.
    pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
        let valid = |side: u32| (1..=MAX_IMAGE_SIDE).contains(&side);
        if !valid(width) || !valid(height) {
            return Err(RenderError::InvalidSize { width, height });
        }
        Ok(())
    }

    /// Width in pixels.
    pub const fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub const fn height(&self) -> u32 {
        self.height
    }

    /// The colour at column `x`, row `y`, or `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb888> {
        let offset = self.byte_offset(x, y)?;
        let [r, g, b] = [self.rgb[offset], self.rgb[offset + 1], self.rgb[offset + 2]];
        Some(Rgb888::new(r, g, b))
    }

    /// The raw pixels: R, G, B bytes, row-major, top row first (what PNG's RGB8 expects).
    pub fn as_rgb_bytes(&self) -> &[u8] {
        &self.rgb
    }

    /// Every pixel's colour in row-major order: feed it to `fill_contiguous` to copy this image
    /// into another target.
    pub fn colors(&self) -> impl Iterator<Item = Rgb888> + '_ {
        self.rgb.chunks_exact(3).map(|rgb| Rgb888::new(rgb[0], rgb[1], rgb[2]))
    }

    /// Write the image as an 8-bit RGB PNG at `path`, replacing it atomically and never
    /// through a planted link ([`waveslice_files::AtomicFile`]).
    pub fn save(&self, path: &Path) -> Result<(), RenderError> {
        let io = |source| RenderError::Io { path: path.to_path_buf(), source };
        let file = waveslice_files::AtomicFile::create(path).map_err(io)?;
        let mut out = file.writer().map_err(io)?;
        self.encode(path, &mut out)?;
        out.flush().map_err(io)?;
        drop(out);
        file.commit().map_err(io)
    }

    fn encode(&self, path: &Path, out: &mut impl Write) -> Result<(), RenderError> {
        let mut encoder = png::Encoder::new(out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // fdeflate: with the structured environment, the default (`Balanced`) deflate took a
        // quarter of a 640 × 360 frame's time in `waveslice render`; `Fast` is several times
        // quicker for somewhat larger files (measured in the commit that chose it).
        encoder.set_compression(png::Compression::Fast);
        let png_error = |error| RenderError::from_png(path, error);
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(&self.rgb).map_err(png_error)?;
        writer.finish().map_err(png_error)
    }

    fn byte_offset(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height).then(|| 3 * (y as usize * self.width as usize + x as usize))
    }
}

impl OriginDimensions for PngTarget {
    fn size(&self) -> Size {
        Size::new(self.width, self.height)
    }
}

impl DrawTarget for PngTarget {
    type Color = Rgb888;
    type Error = core::convert::Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Self::Color>>,
    {
        for Pixel(point, color) in pixels {
            // Negative coordinates fail the conversion and are clipped like any other outsider.
            let (Ok(x), Ok(y)) = (u32::try_from(point.x), u32::try_from(point.y)) else {
                continue;
            };
            if let Some(offset) = self.byte_offset(x, y) {
                self.rgb[offset..offset + 3].copy_from_slice(&[color.r(), color.g(), color.b()]);
            }
        }
        Ok(())
    }
}
