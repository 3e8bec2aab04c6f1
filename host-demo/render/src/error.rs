//! The renderer's one error type: every variant names the size, frame or path that was wrong.

use std::fmt;
use std::path::PathBuf;

/// The largest image side [`PngTarget::new`](super::PngTarget::new) accepts, in pixels.
///
/// 8192 × 8192 RGB is 192 MiB: beyond that a size is a typo, not a wish.
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// The most pixels [`render_perspective`](super::render_perspective) and
/// [`render_top_down`](super::render_top_down) are asked to shade by the `waveslice` commands:
/// 4096 × 4096. The renderer's working image holds linear colour and a distance per pixel in
/// f64, and with the output image and the PNG encoder that measured 72 bytes per pixel
/// (`/usr/bin/time -v waveslice render … --size 2048x2048`: 304 MB), so this caps a render's
/// peak memory near 1.2 GB; 8192 × 8192 peaked at 4.7 GB.
pub const MAX_RENDER_PIXELS: u64 = 4096 * 4096;

/// Bytes of memory per rendered pixel, measured (see [`MAX_RENDER_PIXELS`]).
pub const RENDER_BYTES_PER_PIXEL: u64 = 72;

/// Checks a render size against [`MAX_IMAGE_SIDE`] and [`MAX_RENDER_PIXELS`], before any work.
pub fn check_render_size(width: u32, height: u32) -> Result<(), RenderError> {
    super::PngTarget::check_size(width, height)?;
    if u64::from(width) * u64::from(height) > MAX_RENDER_PIXELS {
        return Err(RenderError::TooManyPixels { width, height });
    }
    Ok(())
}

/// The largest coordinate, in metres, a height field may place anything at: lengths, rest
/// level, floor and heights. The core refuses blobs beyond 1e5 m (`waveslice_core::limits`);
/// this bound leaves the camera, which stands a few domain lengths away, far inside f64.
pub const MAX_EXTENT_M: f64 = 1e6;

/// What went wrong while creating, composing or saving images.
#[derive(Debug)]
#[non_exhaustive]
pub enum RenderError {
    /// An image side was 0 or larger than [`MAX_IMAGE_SIDE`].
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// A height field view is inconsistent (wrong buffer length, zero cells, non-finite values…).
    InvalidHeightField {
        /// What is wrong, in words, naming the field or cell.
        reason: String,
    },
    /// A camera cannot be built (eye on the target, an up hint along the view, a coordinate
    /// that is not finite, a field of view outside (0°, 180°)).
    InvalidCamera {
        /// What is wrong, in words, with the values.
        reason: String,
    },
    /// A render of more than [`MAX_RENDER_PIXELS`] pixels.
    TooManyPixels {
        /// Width asked for, pixels.
        width: u32,
        /// Height asked for, pixels.
        height: u32,
    },
    /// An animation was asked for with no frames.
    NoFrames,
    /// An animation frame's size differs from the first frame's.
    FrameSizeMismatch {
        /// Index of the offending frame.
        index: usize,
        /// Size of frame 0, (width, height) in pixels.
        expected: (u32, u32),
        /// Size of the offending frame.
        found: (u32, u32),
    },
    /// A frame delay of 0 ms: APNG viewers disagree on what that means.
    ZeroFrameDelay,
    /// More frames were pushed into an animation than it declared.
    TooManyFrames {
        /// The frame count the animation declared.
        declared: u32,
    },
    /// An animation was finished before all its declared frames were pushed.
    MissingFrames {
        /// The frame count the animation declared.
        declared: u32,
        /// Frames pushed.
        pushed: u32,
    },
    /// A contact sheet was asked for with no tiles.
    NoTiles,
    /// A contact sheet was asked for with 0 columns.
    ZeroColumns,
    /// Creating or writing a file failed.
    Io {
        /// The file being written.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The PNG encoder refused the image.
    Png {
        /// The file being written.
        path: PathBuf,
        /// The encoder's error.
        source: png::EncodingError,
    },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidSize { width, height } => write!(
                f,
                "image size {width}×{height} is invalid: each side must be 1..={MAX_IMAGE_SIDE} pixels"
            ),
            Self::InvalidHeightField { reason } => write!(f, "invalid height field: {reason}"),
            Self::InvalidCamera { reason } => write!(f, "invalid camera: {reason}"),
            Self::TooManyPixels { width, height } => {
                let pixels = u64::from(*width) * u64::from(*height);
                write!(
                    f,
                    "a {width}×{height} render is {:.1} megapixels, about {:.1} GB at {RENDER_BYTES_PER_PIXEL} bytes \
                     per pixel; at most {:.1} megapixels (4096×4096) are rendered",
                    pixels as f64 / 1e6,
                    (pixels * RENDER_BYTES_PER_PIXEL) as f64 / 1e9,
                    MAX_RENDER_PIXELS as f64 / 1e6
                )
            }
            Self::NoFrames => write!(f, "an animation needs at least one frame"),
            Self::FrameSizeMismatch { index, expected, found } => write!(
                f,
                "animation frame {index} is {}×{} but frame 0 is {}×{}: all frames must be the same size",
                found.0, found.1, expected.0, expected.1
            ),
            Self::ZeroFrameDelay => {
                write!(f, "a frame delay of 0 ms is not allowed: give at least 1 ms")
            }
            Self::TooManyFrames { declared } => {
                write!(f, "the animation declared {declared} frames and got more")
            }
            Self::MissingFrames { declared, pushed } => {
                write!(f, "the animation declared {declared} frames but was finished after {pushed}")
            }
            Self::NoTiles => write!(f, "a contact sheet needs at least one tile"),
            Self::ZeroColumns => write!(f, "a contact sheet needs at least one column"),
            // The cause is the `source`: error reporters print it after this.
            Self::Io { path, .. } => write!(f, "cannot write {}", path.display()),
            Self::Png { path, .. } => write!(f, "cannot encode PNG {}", path.display()),
        }
    }
}

impl std::error::Error for RenderError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Png { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl RenderError {
    /// Wrap a PNG encoder error for `path`, keeping I/O failures as [`RenderError::Io`] so the
    /// message says "cannot write" for a full disk or a missing directory.
    pub(crate) fn from_png(path: &std::path::Path, error: png::EncodingError) -> Self {
        match error {
            png::EncodingError::IoError(source) => Self::Io { path: path.to_path_buf(), source },
            other => Self::Png { path: path.to_path_buf(), source: other },
        }
    }
}
