//! Animated PNG (APNG) output through the `png` crate, which writes the `acTL`/`fcTL`/`fdAT`
//! chunks itself: viewers without APNG support show the first frame.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use super::error::RenderError;
use super::png_target::PngTarget;

/// Write `frames` as an endlessly looping animated PNG at `path`, each frame shown for
/// `delay_ms` milliseconds.
///
/// All frames must have the size of the first; the checks run before the file is created, so
/// bad input leaves no partial file behind. A write failure part-way can leave a truncated file.
pub fn write_apng(path: &Path, frames: &[PngTarget], delay_ms: u16) -> Result<(), RenderError> {
    let first = frames.first().ok_or(RenderError::NoFrames)?;
    let expected = (first.width(), first.height());
    if let Some((index, frame)) =
        frames.iter().enumerate().find(|(_, frame)| (frame.width(), frame.height()) != expected)
    {
        return Err(RenderError::FrameSizeMismatch {
            index,
            expected,
            found: (frame.width(), frame.height()),
        });
    }
    if delay_ms == 0 {
        return Err(RenderError::ZeroFrameDelay);
    }
    // A slice of frames that fills memory cannot exceed u32::MAX entries in practice; say so
    // rather than truncate.
    let frame_count = u32::try_from(frames.len())
        .map_err(|_| RenderError::InvalidSize { width: expected.0, height: expected.1 })?;

    let png_error = |error| RenderError::from_png(path, error);
    let file = File::create(path).map_err(|source| RenderError::Io { path: path.to_path_buf(), source })?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), expected.0, expected.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // 0 plays: loop forever.
    encoder.set_animated(frame_count, 0).map_err(png_error)?;
    encoder.set_frame_delay(delay_ms, 1000).map_err(png_error)?;
    let mut writer = encoder.write_header().map_err(png_error)?;
    for frame in frames {
        writer.write_image_data(frame.as_rgb_bytes()).map_err(png_error)?;
    }
    writer.finish().map_err(png_error)
}
