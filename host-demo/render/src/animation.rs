//! Animated PNG (APNG) output through the `png` crate, which writes the `acTL`/`fcTL`/`fdAT`
//! chunks itself: viewers without APNG support show the first frame.
//!
//! [`ApngWriter`] streams: each frame is compressed into the file as it is pushed, so an
//! animation of any length holds one frame in memory, not all of them (issue 13: `render
//! --animated` kept every frame, 1 GB after 299 frames at 1024 × 1024).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use waveslice_files::AtomicFile;

use super::error::RenderError;
use super::png_target::PngTarget;

/// An animated PNG being written frame by frame: [`create`](Self::create) with the frame
/// count and size, one [`push`](Self::push) per frame, then [`finish`](Self::finish).
pub struct ApngWriter {
    path: PathBuf,
    size: (u32, u32),
    frames: u32,
    pushed: u32,
    writer: png::Writer<BufWriter<File>>,
    /// The file `writer` fills (through a second handle), renamed into place by `finish`.
    file: AtomicFile,
}

impl std::fmt::Debug for ApngWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ApngWriter")
            .field("path", &self.path)
            .field("size", &self.size)
            .field("frames", &self.frames)
            .field("pushed", &self.pushed)
            .finish_non_exhaustive()
    }
}

impl ApngWriter {
    /// Creates `path` for an endlessly looping animation of `frames` frames of
    /// `width × height` pixels, each shown for `delay_ms` milliseconds. The arguments are
    /// checked before the file is created.
    pub fn create(
        path: &Path,
        (width, height): (u32, u32),
        frames: u32,
        delay_ms: u16,
    ) -> Result<Self, RenderError> {
        // The size rules of every image (sides 1..=MAX_IMAGE_SIDE), without allocating one.
        PngTarget::check_size(width, height)?;
        if frames == 0 {
            return Err(RenderError::NoFrames);
        }
        if delay_ms == 0 {
            return Err(RenderError::ZeroFrameDelay);
        }
        let png_error = |error| RenderError::from_png(path, error);
        let io = |source| RenderError::Io { path: path.to_path_buf(), source };
        // Written beside `path` under a random name and renamed over it when finished: never
        // through a planted link, and no half animation at `path` if a frame fails.
        let file = AtomicFile::create(path).map_err(io)?;
        let mut encoder = png::Encoder::new(file.writer().map_err(io)?, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // fdeflate: with the structured environment, the default (`Balanced`) deflate took a
        // quarter of a 640 × 360 frame's time in `waveslice render`; `Fast` is several times
        // quicker for somewhat larger files (measured in the commit that chose it).
        encoder.set_compression(png::Compression::Fast);
        // 0 plays: loop forever.
        encoder.set_animated(frames, 0).map_err(png_error)?;
        encoder.set_frame_delay(delay_ms, 1000).map_err(png_error)?;
        let writer = encoder.write_header().map_err(png_error)?;
        Ok(ApngWriter { path: path.to_path_buf(), size: (width, height), frames, pushed: 0, writer, file })
    }

    /// Compresses the next frame into the file; it must have the animation's size.
    pub fn push(&mut self, frame: &PngTarget) -> Result<(), RenderError> {
        let found = (frame.width(), frame.height());
        if found != self.size {
            return Err(RenderError::FrameSizeMismatch {
                index: self.pushed as usize,
                expected: self.size,
                found,
            });
        }
        if self.pushed == self.frames {
            return Err(RenderError::TooManyFrames { declared: self.frames });
        }
        self.writer
            .write_image_data(frame.as_rgb_bytes())
            .map_err(|e| RenderError::from_png(&self.path, e))?;
        self.pushed += 1;
        Ok(())
    }

    /// Ends the file; every declared frame must have been pushed.
    pub fn finish(self) -> Result<(), RenderError> {
        if self.pushed != self.frames {
            return Err(RenderError::MissingFrames { declared: self.frames, pushed: self.pushed });
        }
        let ApngWriter { path, writer, file, .. } = self;
        // Flushes the buffered handle, so that the commit syncs every byte.
        writer.finish().map_err(|e| RenderError::from_png(&path, e))?;
        file.commit().map_err(|source| RenderError::Io { path, source })
    }
}

/// Write `frames` as an endlessly looping animated PNG at `path`, each frame shown for
/// `delay_ms` milliseconds.
///
/// All frames must have the size of the first; the checks run before the file is created, so
/// bad input leaves no partial file behind, and a write failure part-way leaves `path` as it was.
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
    // A slice of frames that fills memory cannot exceed u32::MAX entries in practice; say so
    // rather than truncate.
    let frame_count = u32::try_from(frames.len())
        .map_err(|_| RenderError::InvalidSize { width: expected.0, height: expected.1 })?;
    let mut writer = ApngWriter::create(path, expected, frame_count, delay_ms)?;
    for frame in frames {
        writer.push(frame)?;
    }
    writer.finish()
}
