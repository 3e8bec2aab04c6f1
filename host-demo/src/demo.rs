//! `waveslice demo`: bake a built-in scene, animate it with the paper's surging parameters and
//! write viewable output under `out/`.

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, BlobError, Settings};

use waveslice_bake::baker::{BakeReport, write_atomically};
use waveslice_frames::FrameSequence;
use waveslice_mps::run::{RunOptions, RunSummary};
use waveslice_mps::scene::{Scene, SceneError};
use waveslice_player::{PlayError, QuantaField, player};

use crate::blob_render::{OutputDirError, ShowError, frame_clocks};
use crate::pipeline::{PipelineError, PipelineOptions, SceneBake, scene_to_blob};

/// The demo's scene file, built in so that `waveslice demo` works from any directory.
pub const DEMO_SCENE: &str = include_str!("../../scenes/surging-small.toml");

/// The name [`DEMO_SCENE`] goes by in messages.
const DEMO_SCENE_ORIGIN: &str = "scenes/surging-small.toml";

/// The demo's scene: the small surging tank, simulated with the 2D MPS solver in a few
/// seconds.
pub fn demo_scene() -> Result<Scene, SceneError> {
    Scene::from_toml_str(DEMO_SCENE, DEMO_SCENE_ORIGIN)
}

/// The demo scene baked through [`scene_to_blob`], with a progress bar.
pub fn bake_demo_scene() -> Result<(Scene, SceneBake), DemoError> {
    let scene = demo_scene().map_err(DemoError::Scene)?;
    let options = PipelineOptions {
        run: RunOptions { progress_bar: true, ..RunOptions::default() },
        ..PipelineOptions::default()
    };
    let baked = scene_to_blob(&scene, &options, |_| {}).map_err(DemoError::Pipeline)?;
    Ok((scene, baked))
}

/// Why the demo could not finish.
#[derive(Debug)]
pub enum DemoError {
    /// The built-in scene does not load (a build with a broken `scenes/surging-small.toml`).
    Scene(SceneError),
    /// The scene could not be simulated or baked.
    Pipeline(PipelineError),
    /// The output directory cannot be created or written.
    Output(OutputDirError),
    /// A file of the output could not be written.
    Write {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// The freshly baked blob failed its own checks.
    Blob(BlobError),
    /// The blob cannot be played on this host.
    Play(PlayError),
    /// The shaded frames could not be rendered.
    Show(ShowError),
}

impl fmt::Display for DemoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DemoError::Scene(_) => write!(f, "the built-in demo scene {DEMO_SCENE_ORIGIN} is invalid"),
            DemoError::Pipeline(_) => write!(f, "cannot bake the demo scene"),
            // Already says what it is; its own source is the OS error.
            DemoError::Output(e) => e.fmt(f),
            DemoError::Write { path, .. } => write!(f, "cannot write {}", path.display()),
            DemoError::Blob(_) => write!(f, "the baked demo blob fails its own checks"),
            DemoError::Play(_) => write!(f, "cannot play the demo blob"),
            DemoError::Show(_) => write!(f, "cannot render the demo's frames"),
        }
    }
}

impl std::error::Error for DemoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            DemoError::Scene(e) => Some(e),
            DemoError::Pipeline(e) => Some(e),
            DemoError::Output(e) => Some(&e.source),
            DemoError::Write { source, .. } => Some(source),
            DemoError::Blob(e) => Some(e),
            DemoError::Play(e) => Some(e),
            DemoError::Show(e) => Some(e),
        }
    }
}

fn write_error(path: &Path) -> impl FnOnce(io::Error) -> DemoError + '_ {
    move |source| DemoError::Write { path: path.to_path_buf(), source }
}

/// One line on where the demo's frames came from.
fn describe_scene(scene: &Scene, summary: &RunSummary) -> String {
    format!(
        "{} ({DEMO_SCENE_ORIGIN}), simulated with the 2D MPS solver: {summary}",
        scene.description.as_deref().unwrap_or("surging wave"),
    )
}

/// Writes a height field as an 8-bit grayscale PNG, mapping `[low, high]` metres to 0..=255.
pub fn write_height_png(
    path: &Path,
    field: &QuantaField,
    metres: &[f64],
    low: f64,
    high: f64,
) -> io::Result<()> {
    let span = (high - low).max(1e-12);
    let pixels: Vec<u8> =
        metres.iter().map(|&y| (((y - low) / span).clamp(0.0, 1.0) * 255.0).round() as u8).collect();
    waveslice_files::write_with(path, |file| {
        let mut encoder = png::Encoder::new(file, field.columns as u32, field.rows as u32);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(io::Error::other)?;
        writer.write_image_data(&pixels).map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)
    })
}

/// What the demo wrote.
#[derive(Debug, Clone)]
pub struct DemoOutput {
    /// The blob.
    pub blob: PathBuf,
    /// The height-map frames.
    pub height_maps: Vec<PathBuf>,
    /// The shaded frames.
    pub frames: Vec<PathBuf>,
    /// The animated PNG.
    pub animation: Option<PathBuf>,
    /// The page that shows them.
    pub index: PathBuf,
    /// The browser viewer's page, when the caller wrote one ([`run`]'s `viewer`).
    pub viewer: Option<PathBuf>,
    /// The bake's report.
    pub bake: BakeReport,
    /// Where the frames came from.
    pub scene: String,
}

/// The index page: the animation, the browser viewer if there is one, then every frame.
fn index_html(
    scene: &str,
    animation: Option<&Path>,
    viewer: Option<&Path>,
    frames: &[PathBuf],
    heights: &[PathBuf],
    out: &Path,
) -> String {
    let rel = |p: &Path| p.strip_prefix(out).unwrap_or(p).display().to_string();
    let mut html = format!(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>waveslice demo</title>\n\
         <style>body{{font-family:sans-serif;background:#111;color:#ddd}}img{{margin:2px}}</style></head><body>\n\
         <h1>waveslice demo</h1>\n<p>{scene}</p>\n"
    );
    if let Some(a) = animation {
        html.push_str(&format!("<h2>Animation</h2>\n<img src=\"{}\" alt=\"animation\">\n", rel(a)));
    }
    if let Some(v) = viewer {
        html.push_str(&format!(
            "<h2>Browser viewer</h2>\n<p><a href=\"{page}\">{page}</a> plays scene.wsb with the core compiled \
             to WebAssembly: open it and choose scene.wsb with its file input, or serve it with \
             <code>waveslice view {blob}</code>.</p>\n",
            page = rel(v),
            blob = out.join("scene.wsb").display(),
        ));
    }
    html.push_str("<h2>Frames</h2>\n");
    for f in frames {
        html.push_str(&format!("<img src=\"{}\" width=\"320\">\n", rel(f)));
    }
    html.push_str("<h2>Height maps (grayscale, rest level mid-grey)</h2>\n");
    for h in heights {
        html.push_str(&format!("<img src=\"{}\" width=\"128\">\n", rel(h)));
    }
    html.push_str("</body></html>\n");
    html
}

/// Writes the browser viewer into the demo's directory and returns its page (the binary
/// supplies it: the viewer's WebAssembly module is found at run time).
pub type WriteViewer<'a> = &'a dyn Fn(&Path) -> io::Result<PathBuf>;

/// Runs the demo into `out`: `scene.wsb`, `frames/` (shaded), `animation.png`, `heights/`
/// (grayscale), what `viewer` writes (the browser viewer), and `index.html`, written last so
/// that a page only exists for complete output.
pub fn run(
    out: &Path,
    frames_to_render: usize,
    viewer: Option<WriteViewer<'_>>,
) -> Result<DemoOutput, DemoError> {
    // Counts before any work: the bake takes seconds, and the renderer would refuse them after.
    if !(1..=crate::blob_render::MAX_FRAMES).contains(&frames_to_render) {
        return Err(DemoError::Show(crate::blob_render::ShowError::Frames { frames: frames_to_render }));
    }
    crate::blob_render::check_output_dir(out).map_err(DemoError::Output)?;
    let index = out.join("index.html");
    if index.exists() {
        fs::remove_file(&index).map_err(write_error(&index))?;
    }
    let (scene, SceneBake { blob: bytes, report, summary, sequence, .. }) = bake_demo_scene()?;
    let scene = describe_scene(&scene, &summary);
    let blob_path = out.join("scene.wsb");
    write_atomically(&blob_path, &bytes).map_err(write_error(&blob_path))?;
    let blob = Blob::new_checked(&bytes[..]).map_err(DemoError::Blob)?;
    let height_maps = write_height_maps(blob, &sequence, &out.join("heights"), frames_to_render)?;
    let show = crate::blob_render::ShowOptions { frames: frames_to_render, ..Default::default() };
    let shaded =
        crate::blob_render::render_blob(blob, &out.join("frames"), &show).map_err(DemoError::Show)?;
    let viewer = match viewer {
        Some(write) => Some(write(out).map_err(write_error(out))?),
        None => None,
    };
    let html =
        index_html(&scene, shaded.animation.as_deref(), viewer.as_deref(), &shaded.frames, &height_maps, out);
    write_atomically(&index, html.as_bytes()).map_err(write_error(&index))?;
    Ok(DemoOutput {
        blob: blob_path,
        height_maps,
        frames: shaded.frames,
        animation: shaded.animation,
        index,
        viewer,
        bake: report,
        scene,
    })
}

/// Writes `count` grayscale height maps of `blob` into `dir`, at the clocks the shaded frames
/// show, spanning the surface's extremes in `sequence` with the rest level mid-grey.
fn write_height_maps(
    blob: Blob<&[u8]>,
    sequence: &FrameSequence,
    dir: &Path,
    count: usize,
) -> Result<Vec<PathBuf>, DemoError> {
    let deviation = sequence
        .frames
        .iter()
        .flat_map(|f| f.surface.iter().map(|p| (p[1] - sequence.scales.rest_level).abs()))
        .fold(1e-6f64, f64::max);
    fs::create_dir_all(dir).map_err(write_error(dir))?;
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob)).map_err(DemoError::Play)?;
    let (low, high) = (fields.rest_level - deviation, fields.rest_level + deviation);
    let mut height_maps = Vec::new();
    for (i, tau) in frame_clocks(&blob, count).into_iter().enumerate() {
        animator.set_clock(U16F16::from_num(tau));
        let field = animator.field();
        let metres = field.metres(fields.rest_level, fields.height_quantum);
        let path = dir.join(format!("frame_{i:03}.png"));
        write_height_png(&path, &field, &metres, low, high).map_err(write_error(&path))?;
        height_maps.push(path);
    }
    Ok(height_maps)
}
