//! Why a figure could not be made: each variant names the figure, tile or file, and chains
//! its cause through `source()`.

use std::fmt;
use std::io;
use std::path::PathBuf;

use waveslice_bake::baker::BakeError;
use waveslice_core::BlobError;
use waveslice_player::PlayError;
use waveslice_render::RenderError;

use crate::blob_render::OutputDirError;

/// Why a figure could not be made.
#[derive(Debug)]
pub enum FiguresError {
    /// The output directory cannot be created or written.
    Output(OutputDirError),
    /// The clock would make some slice look past the stored frames (its frame would be
    /// clamped to an end frame, which is not what the figure is meant to show).
    ClockNotCovered {
        /// The clock asked for, noise rows (NaN: no clock was asked for).
        tau: f64,
        /// The largest F of the figures.
        fluctuation: f64,
        /// The clocks the frames cover at that F, if any.
        covered: Option<(f64, f64)>,
    },
    /// A tile's variant could not be baked.
    Bake {
        /// The tile's caption.
        label: String,
        /// Why.
        source: BakeError,
    },
    /// A freshly baked blob failed its own checks.
    Blob(BlobError),
    /// A baked blob cannot be played on this host.
    Play(PlayError),
    /// A tile or sheet could not be drawn or saved.
    Render {
        /// The figure's file name stem.
        figure: &'static str,
        /// Why.
        source: RenderError,
    },
    /// A sheet's notes could not be written.
    Notes {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
}

impl fmt::Display for FiguresError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // Already says what it is; its own source is the OS error.
            FiguresError::Output(e) => e.fmt(f),
            FiguresError::ClockNotCovered { tau, fluctuation, covered: Some((first, last)) } => write!(
                f,
                "clock {tau} noise rows: at F = {fluctuation} every slice's frame is stored only for clocks \
                 {first:.3} to {last:.3}"
            ),
            FiguresError::ClockNotCovered { fluctuation, .. } => write!(
                f,
                "the frames span fewer than 2 F = {} noise rows at A = 4/dt: no clock shows every slice's frame",
                2.0 * fluctuation
            ),
            FiguresError::Bake { label, .. } => write!(f, "cannot bake the tile \"{label}\""),
            FiguresError::Blob(_) => write!(f, "a baked blob fails its own checks"),
            FiguresError::Play(_) => write!(f, "cannot play a baked blob"),
            FiguresError::Render { figure, .. } => write!(f, "cannot draw {figure}"),
            FiguresError::Notes { path, .. } => write!(f, "cannot write {}", path.display()),
        }
    }
}

impl std::error::Error for FiguresError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FiguresError::Output(e) => Some(&e.source),
            FiguresError::ClockNotCovered { .. } => None,
            FiguresError::Bake { source, .. } => Some(source),
            FiguresError::Blob(e) => Some(e),
            FiguresError::Play(e) => Some(e),
            FiguresError::Render { source, .. } => Some(source),
            FiguresError::Notes { source, .. } => Some(source),
        }
    }
}
