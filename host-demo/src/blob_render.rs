//! Rendering a blob's animation: numbered PNG frames, an animated PNG and a progress bar.

use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};

use crate::foam::{FoamOptions, FoamTracker};
use crate::splashes::{ArtificialSplashSettings, sprites};
use waveslice_bake::blob_info::last_frame_clock;
use waveslice_player::{PlayError, Player, player};
use waveslice_render::{
    ApngWriter, Camera, HeightFieldView, PngTarget, RenderError, RenderOptions, check_render_size,
    render_perspective, render_top_down,
};

/// Height of the tank floor below the surface, m: every scene's floor is at y = 0.
pub const FLOOR: f64 = 0.0;
/// Most frames a render may ask for.
pub const MAX_FRAMES: usize = 10_000;

/// What to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShowOptions {
    /// Image width, pixels (1..=8192).
    pub width: u32,
    /// Image height, pixels (1..=8192).
    pub height: u32,
    /// Frames, 1..=10 000, spread evenly over the clock range that shows new frames.
    pub frames: usize,
    /// Also write `animation.png` (APNG).
    pub animated: bool,
    /// Write the numbered frames `frame_0000.png`, … (off: the animation alone).
    pub frame_files: bool,
    /// Orthographic top-down view instead of the perspective one.
    pub top_down: bool,
    /// Artificial splashes.
    pub splashes: ArtificialSplashSettings,
    /// Foam on steep crests and under splashes (on by default).
    pub foam: FoamOptions,
    /// Show a progress bar (hidden anyway when stderr is not a terminal).
    pub progress: bool,
}

impl Default for ShowOptions {
    fn default() -> Self {
        ShowOptions {
            width: 640,
            height: 360,
            frames: 48,
            animated: true,
            frame_files: true,
            top_down: false,
            splashes: ArtificialSplashSettings::default(),
            foam: FoamOptions::default(),
            progress: true,
        }
    }
}

/// An output directory that cannot be created or written.
#[derive(Debug)]
pub struct OutputDirError {
    /// The directory.
    pub dir: PathBuf,
    /// The OS error.
    pub source: std::io::Error,
}

impl fmt::Display for OutputDirError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.dir.exists() && !self.dir.is_dir() {
            write!(f, "output directory {} is not a directory", self.dir.display())
        } else {
            write!(f, "output directory {} is not writable", self.dir.display())
        }
    }
}

impl std::error::Error for OutputDirError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// What went wrong before or while rendering.
#[derive(Debug)]
pub enum ShowError {
    /// The host cannot play it.
    Play(PlayError),
    /// A bad size, frame count or file.
    Render(RenderError),
    /// The frame count is out of range.
    Frames {
        /// Frames asked for.
        frames: usize,
    },
    /// The output directory cannot be created or written.
    Output(OutputDirError),
}

impl fmt::Display for ShowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShowError::Play(_) => write!(f, "cannot play the blob"),
            ShowError::Render(_) => write!(f, "cannot render the animation"),
            ShowError::Frames { frames } => {
                write!(f, "--frames {frames} is out of range (allowed: 1..={MAX_FRAMES})")
            }
            // Already says what it is; its own source is the OS error.
            ShowError::Output(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ShowError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ShowError::Play(e) => Some(e),
            ShowError::Render(e) => Some(e),
            ShowError::Frames { .. } => None,
            ShowError::Output(e) => Some(&e.source),
        }
    }
}

/// What a render wrote.
#[derive(Debug, Clone)]
pub struct ShowOutput {
    /// The frames, in order.
    pub frames: Vec<PathBuf>,
    /// The animated PNG, if asked for.
    pub animation: Option<PathBuf>,
    /// Clock of each frame, noise rows.
    pub clocks: Vec<f64>,
}

/// The renderer's view of a played field (heights in metres, row-major `M × N`).
pub fn field_view<'a>(fields: &HeaderFields, metres: &'a [f64]) -> HeightFieldView<'a> {
    HeightFieldView {
        columns: fields.columns as usize,
        rows: fields.rows as usize,
        length_x: fields.length_x,
        length_z: fields.length_z,
        heights: metres,
        rest_level: fields.rest_level,
        floor: FLOOR,
        foam: None,
    }
}

/// Checks that `dir` can be created and written, before any work starts.
pub fn check_output_dir(dir: &Path) -> Result<(), OutputDirError> {
    let output = |source| OutputDirError { dir: dir.to_path_buf(), source };
    // create_dir_all on an existing file says only "File exists": name what is wrong.
    if dir.exists() && !dir.is_dir() {
        let kind = std::io::ErrorKind::NotADirectory;
        return Err(output(std::io::Error::new(kind, "a file of that name exists")));
    }
    fs::create_dir_all(dir).map_err(output)?;
    // Under a random name: a link planted at a fixed probe name would be written through.
    waveslice_files::probe_writable(dir).map_err(output)
}

/// `count` clocks evenly spread over `[0, last_frame_clock)`, the clocks every rendered
/// animation and height-map series shows: clock `i` is `end · i / count`.
pub fn frame_clocks<T: AsRef<[u8]>>(blob: &Blob<T>, count: usize) -> Vec<f64> {
    let end = last_frame_clock(blob);
    (0..count).map(|i| end * i as f64 / count as f64).collect()
}

/// Renders the field `animator` plays at clock `tau` (noise rows), with its splashes and foam,
/// into an image of `options`' size and view.
pub fn render_frame(
    animator: &mut dyn Player,
    fields: &HeaderFields,
    tau: f64,
    options: &ShowOptions,
) -> Result<PngTarget, ShowError> {
    let mut foam = FoamTracker::new(fields, animator.columns(), animator.rows(), &options.foam);
    render_frame_with(animator, fields, tau, options, foam.as_mut())
}

/// [`render_frame`] with the foam of `foam` (which steps on from the last clock it was asked
/// for when it can; the cover is the same either way).
fn render_frame_with(
    animator: &mut dyn Player,
    fields: &HeaderFields,
    tau: f64,
    options: &ShowOptions,
    foam: Option<&mut FoamTracker>,
) -> Result<PngTarget, ShowError> {
    let cover = foam.map(|foam| foam.cover_at(animator, tau));
    animator.set_clock(U16F16::from_num(tau));
    let metres = animator.field().metres_filled(fields.rest_level, fields.height_quantum);
    let view = HeightFieldView { foam: cover.as_deref(), ..field_view(fields, &metres) };
    // The renderer panics on an invalid field; a validated blob gives a valid one, but check.
    view.validate().map_err(ShowError::Render)?;
    let splashes = sprites(fields, animator, tau, &options.splashes);
    let mut image = PngTarget::new(options.width, options.height).map_err(ShowError::Render)?;
    let render_options = RenderOptions::default();
    let drawn = if options.top_down {
        render_top_down(&mut image, &view, &splashes, &render_options)
    } else {
        let camera = Camera::paper_view(&view).map_err(ShowError::Render)?;
        render_perspective(&mut image, &view, &splashes, &camera, &render_options)
    };
    // Drawing into a PngTarget cannot fail (its error type is Infallible).
    let Ok(()) = drawn;
    Ok(image)
}

/// Renders `frames` clocks evenly spread over `[0, last_frame_clock)` into `dir`.
pub fn render_blob(blob: Blob<&[u8]>, dir: &Path, options: &ShowOptions) -> Result<ShowOutput, ShowError> {
    if options.frames == 0 || options.frames > MAX_FRAMES {
        return Err(ShowError::Frames { frames: options.frames });
    }
    // Size errors before any work, the pixel budget included.
    check_render_size(options.width, options.height).map_err(ShowError::Render)?;
    check_output_dir(dir).map_err(ShowError::Output)?;
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob)).map_err(ShowError::Play)?;
    let clocks = frame_clocks(&blob, options.frames);
    let bar = if options.progress { ProgressBar::new(options.frames as u64) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("rendering {bar:40} {pos}/{len} frames, ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    // The animation is streamed: each frame goes into the file as it is rendered.
    let animation_path = dir.join("animation.png");
    let mut animation = if options.animated {
        let frames =
            u32::try_from(options.frames).map_err(|_| ShowError::Frames { frames: options.frames })?;
        Some(
            ApngWriter::create(&animation_path, (options.width, options.height), frames, 50)
                .map_err(ShowError::Render)?,
        )
    } else {
        None
    };
    let mut out = ShowOutput { frames: Vec::new(), animation: None, clocks: Vec::new() };
    let mut foam = FoamTracker::new(&fields, animator.columns(), animator.rows(), &options.foam);
    for (i, &tau) in clocks.iter().enumerate() {
        let image = render_frame_with(&mut *animator, &fields, tau, options, foam.as_mut())?;
        if options.frame_files {
            let path = dir.join(format!("frame_{i:04}.png"));
            image.save(&path).map_err(ShowError::Render)?;
            out.frames.push(path);
        }
        out.clocks.push(tau);
        if let Some(animation) = animation.as_mut() {
            animation.push(&image).map_err(ShowError::Render)?;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    if let Some(animation) = animation {
        animation.finish().map_err(ShowError::Render)?;
        out.animation = Some(animation_path);
    }
    Ok(out)
}
