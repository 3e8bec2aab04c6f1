//! `waveslice gallery`: every scene baked, measured and pictured by one command.
//!
//! For each scene (surging, ripple, whirlpool, still tank) the gallery simulates it, bakes it,
//! measures what a viewer should see (the wave height at mid-domain, the splash particles per
//! frame, the bake time), renders one still at the clock where the field spreads most, and a
//! short animated PNG, and writes `gallery.md` with the numbers beside the pictures. The
//! whirlpool reuses the ripple's simulation, as the paper does (SPEC §7). `docs/gallery.md` is
//! this command's output (`waveslice gallery -o docs`).

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};
use waveslice_frames::FrameSequence;
use waveslice_mps::run::RunOptions;
use waveslice_mps::scene::Scene;
use waveslice_player::{Player, player};

use crate::blob_render::{ShowError, ShowOptions, check_output_dir, frame_clocks, render_blob, render_frame};
use crate::pipeline::{PipelineOptions, SceneBake, bake_frames_of, scene_to_blob};

/// One scene of the gallery: its paper-sized file and its small twin.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// File stem of the pictures (`surging.png`, …).
    pub name: &'static str,
    /// Heading in `gallery.md`.
    pub title: &'static str,
    /// The paper-sized scene file's text and path.
    pub paper: (&'static str, &'static str),
    /// The small twin's text and path.
    pub small: (&'static str, &'static str),
    /// Bake the frames of the entry of this name instead of simulating (the whirlpool's).
    pub frames_of: Option<&'static str>,
}

/// The gallery's scenes, in order.
pub const ENTRIES: [Entry; 4] = [
    Entry {
        name: "surging",
        title: "Surging wave (the paper's Fig. 3a)",
        paper: (include_str!("../../scenes/surging.toml"), "scenes/surging.toml"),
        small: (include_str!("../../scenes/surging-small.toml"), "scenes/surging-small.toml"),
        frames_of: None,
    },
    Entry {
        name: "ripple",
        title: "Ripple wave (Fig. 3b)",
        paper: (include_str!("../../scenes/ripple.toml"), "scenes/ripple.toml"),
        small: (include_str!("../../scenes/ripple-small.toml"), "scenes/ripple-small.toml"),
        frames_of: None,
    },
    Entry {
        name: "whirlpool",
        title: "Whirlpool (Fig. 12), the ripple's frames on log-spiral slices",
        paper: (include_str!("../../scenes/whirlpool.toml"), "scenes/whirlpool.toml"),
        small: (include_str!("../../scenes/whirlpool-small.toml"), "scenes/whirlpool-small.toml"),
        frames_of: Some("ripple"),
    },
    Entry {
        name: "still",
        title: "Still tank (the surging tank without its piston)",
        paper: (include_str!("../../scenes/hydrostatic.toml"), "scenes/hydrostatic.toml"),
        small: (include_str!("../../scenes/hydrostatic-small.toml"), "scenes/hydrostatic-small.toml"),
        frames_of: None,
    },
];

/// What the gallery makes.
#[derive(Debug, Clone, PartialEq)]
pub struct GalleryOptions {
    /// The small twins (seconds) instead of the paper-sized scenes (minutes).
    pub small: bool,
    /// Frames of each animated PNG.
    pub frames: usize,
    /// The still's size, pixels.
    pub still: (u32, u32),
    /// The animation's size, pixels.
    pub animation: (u32, u32),
}

impl Default for GalleryOptions {
    fn default() -> Self {
        GalleryOptions { small: false, frames: 24, still: (640, 360), animation: (320, 180) }
    }
}

/// What one scene's frames show, after the start-up (`skip_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameFigures {
    /// Frames measured.
    pub frames: usize,
    /// Largest minus smallest elevation at mid-domain (the highest surface particle within
    /// 1.5 spacings of `length_x / 2`), in units of the rest depth.
    pub crest_to_trough: f64,
    /// Four standard deviations of that elevation, in units of the rest depth.
    pub four_sigma: f64,
    /// Share of the frames holding a splash particle.
    pub frames_with_splash: f64,
    /// Splash particles per frame.
    pub splash_per_frame: f64,
    /// Surface particles per frame.
    pub surface_per_frame: f64,
}

impl FrameFigures {
    /// Measures the frames of `sequence` from `skip_s` seconds on; `spacing` is the particle
    /// spacing. The rest depth is the rest level (every tank's floor is at y = 0).
    #[must_use]
    pub fn measure(sequence: &FrameSequence, spacing: f64, skip_s: f64) -> Self {
        let scales = &sequence.scales;
        let mid = 0.5 * scales.length_x;
        let depth = scales.rest_level.max(f64::MIN_POSITIVE);
        let first = (skip_s / scales.dt).ceil().max(0.0) as usize;
        let frames = sequence.frames.get(first..).unwrap_or_default();
        let mut elevations = Vec::with_capacity(frames.len());
        let (mut with_splash, mut splashes, mut surface) = (0usize, 0usize, 0usize);
        for frame in frames {
            let top = frame
                .surface
                .iter()
                .filter(|p| (p[0] - mid).abs() < 1.5 * spacing)
                .map(|p| p[1])
                .fold(f64::NEG_INFINITY, f64::max);
            if top.is_finite() {
                elevations.push(top);
            }
            with_splash += usize::from(!frame.splash.is_empty());
            splashes += frame.splash.len();
            surface += frame.surface.len();
        }
        let n = frames.len().max(1) as f64;
        let (low, high) =
            elevations.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &y| (l.min(y), h.max(y)));
        let mean = elevations.iter().sum::<f64>() / elevations.len().max(1) as f64;
        let variance =
            elevations.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / elevations.len().max(1) as f64;
        FrameFigures {
            frames: frames.len(),
            crest_to_trough: if elevations.is_empty() { 0.0 } else { (high - low) / depth },
            four_sigma: 4.0 * variance.sqrt() / depth,
            frames_with_splash: with_splash as f64 / n,
            splash_per_frame: splashes as f64 / n,
            surface_per_frame: surface as f64 / n,
        }
    }
}

/// The 1st-to-99th percentile spread of the played heights over `clocks`, in units of the
/// rest depth: how much of the picture is waves.
pub fn height_spread(blob: Blob<&[u8]>, clocks: &[f64]) -> Result<f64, ShowError> {
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob)).map_err(ShowError::Play)?;
    Ok(played_spread(&mut *animator, &fields, clocks))
}

/// [`height_spread`] with a player already built (it is left at the last clock).
fn played_spread(animator: &mut dyn Player, fields: &HeaderFields, clocks: &[f64]) -> f64 {
    let mut heights = Vec::new();
    for &tau in clocks {
        animator.set_clock(U16F16::from_num(tau));
        heights.extend(
            animator
                .field()
                .metres(fields.rest_level, fields.height_quantum)
                .into_iter()
                .filter(|h| h.is_finite()),
        );
    }
    if heights.is_empty() {
        return 0.0;
    }
    heights.sort_by(f64::total_cmp);
    let at = |q: f64| heights[((heights.len() - 1) as f64 * q).round() as usize];
    (at(0.99) - at(0.01)) / fields.rest_level.max(f64::MIN_POSITIVE)
}

/// One scene's gallery row.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// The entry.
    pub name: &'static str,
    /// Its heading.
    pub title: &'static str,
    /// The scene file.
    pub origin: &'static str,
    /// What its frames show.
    pub figures: FrameFigures,
    /// The played field's 1st–99th percentile spread over six clocks, in rest depths.
    pub spread: f64,
    /// Simulation and bake, seconds (the bake alone when the frames were reused).
    pub bake_s: f64,
    /// Largest Courant number of the run (`None` when the frames were reused).
    pub max_courant: Option<f64>,
    /// Water particles simulated.
    pub water: usize,
    /// The still, relative to the gallery's directory.
    pub still: PathBuf,
    /// The animated PNG, relative to the gallery's directory.
    pub animation: PathBuf,
}

/// Why the gallery stopped.
#[derive(Debug)]
pub enum GalleryError {
    /// A bundled scene file does not load.
    Scene(waveslice_mps::scene::SceneError),
    /// A scene could not be simulated or baked.
    Pipeline(crate::pipeline::PipelineError),
    /// A freshly baked blob failed its own checks.
    Blob(waveslice_core::BlobError),
    /// A blob could not be played or rendered.
    Show(ShowError),
    /// The output directory cannot be created or written.
    Output(crate::blob_render::OutputDirError),
    /// The output could not be written.
    Write {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// An entry reuses the frames of an entry that did not run before it.
    FramesOf(&'static str),
}

impl std::fmt::Display for GalleryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GalleryError::Scene(_) => write!(f, "a bundled scene file does not load"),
            GalleryError::Pipeline(_) => write!(f, "cannot bake a gallery scene"),
            GalleryError::Blob(_) => write!(f, "a freshly baked gallery blob is not valid"),
            GalleryError::Show(_) => write!(f, "cannot picture a gallery scene"),
            // Already says what it is; its own source is the OS error.
            GalleryError::Output(e) => e.fmt(f),
            GalleryError::Write { path, .. } => write!(f, "cannot write {}", path.display()),
            GalleryError::FramesOf(name) => write!(f, "no frames of {name} to reuse"),
        }
    }
}

impl std::error::Error for GalleryError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            GalleryError::Scene(e) => Some(e),
            GalleryError::Pipeline(e) => Some(e),
            GalleryError::Blob(e) => Some(e),
            GalleryError::Show(e) => Some(e),
            GalleryError::Output(e) => Some(&e.source),
            GalleryError::Write { source, .. } => Some(source),
            GalleryError::FramesOf(_) => None,
        }
    }
}

/// Clocks, evenly spread, among which the still is chosen.
const STILL_CANDIDATES: usize = 240;

/// The least share of the widest spread a clock must show to be the still.
const STILL_SPREAD: f64 = 0.5;

/// Seconds of start-up the measurements leave out: the piston's first swing (2 s in the
/// paper-sized scenes, 1 s in the 3 s small ones).
fn start_up_s(small: bool) -> f64 {
    if small { 1.0 } else { 2.0 }
}

/// Bakes, measures and pictures every entry into `dir` (`dir/gallery.md`, `dir/gallery/*.png`);
/// `report` is told each scene's row as it is done.
pub fn run(
    dir: &Path,
    options: &GalleryOptions,
    mut report: impl FnMut(&Shown),
) -> Result<Vec<Shown>, GalleryError> {
    let images = dir.join("gallery");
    check_output_dir(dir).map_err(GalleryError::Output)?;
    check_output_dir(&images).map_err(GalleryError::Output)?;
    let run = PipelineOptions {
        run: RunOptions { progress_bar: true, ..RunOptions::default() },
        ..PipelineOptions::default()
    };
    let mut baked: Vec<(&'static str, SceneBake)> = Vec::new();
    let mut shown = Vec::new();
    for entry in ENTRIES {
        let (text, origin) = if options.small { entry.small } else { entry.paper };
        let scene = Scene::from_toml_str(text, origin).map_err(GalleryError::Scene)?;
        let started = Instant::now();
        let bake = match entry.frames_of {
            None => scene_to_blob(&scene, &run, |_| {}).map_err(GalleryError::Pipeline)?,
            Some(source) => {
                let (_, from) =
                    baked.iter().find(|(n, _)| *n == source).ok_or(GalleryError::FramesOf(source))?;
                bake_frames_of(&scene, from.sequence.clone(), from.summary.clone())
                    .map_err(GalleryError::Pipeline)?
            }
        };
        let bake_s = started.elapsed().as_secs_f64();
        let row = picture(entry, origin, &scene, &bake, bake_s, &images, options)?;
        report(&row);
        shown.push(row);
        baked.push((entry.name, bake));
    }
    let page = dir.join("gallery.md");
    waveslice_bake::baker::write_atomically(&page, gallery_page(&shown, options).as_bytes())
        .map_err(|source| GalleryError::Write { path: page, source })?;
    Ok(shown)
}

/// Measures and renders one baked entry.
fn picture(
    entry: Entry,
    origin: &'static str,
    scene: &Scene,
    bake: &SceneBake,
    bake_s: f64,
    images: &Path,
    options: &GalleryOptions,
) -> Result<Shown, GalleryError> {
    let blob = Blob::new_checked(&bake.blob[..]).map_err(GalleryError::Blob)?;
    let figures = FrameFigures::measure(&bake.sequence, scene.simulation.spacing, start_up_s(options.small));
    let fields = *blob.fields();
    let mut animator =
        player(blob, Settings::from_blob(&blob)).map_err(|e| GalleryError::Show(ShowError::Play(e)))?;
    let spread = played_spread(&mut *animator, &fields, &frame_clocks(&blob, 6));
    // The still shows, of `STILL_CANDIDATES` clocks whose field spreads at least
    // `STILL_SPREAD` of the widest, the one with the most real splash particles (the paper's
    // "surging wave with splashes"), and among equals the widest.
    let mut candidates = Vec::with_capacity(STILL_CANDIDATES);
    for tau in frame_clocks(&blob, STILL_CANDIDATES) {
        let spread = played_spread(&mut *animator, &fields, &[tau]);
        candidates.push((animator.splashes().len(), spread, tau));
    }
    let widest = candidates.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
    let still_clock = candidates
        .iter()
        .filter(|c| c.1 >= STILL_SPREAD * widest)
        .max_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)))
        .map_or(0.0, |c| c.2);
    let still_options = ShowOptions {
        width: options.still.0,
        height: options.still.1,
        progress: false,
        ..ShowOptions::default()
    };
    let mut animator =
        player(blob, Settings::from_blob(&blob)).map_err(|e| GalleryError::Show(ShowError::Play(e)))?;
    let image =
        render_frame(&mut *animator, &fields, still_clock, &still_options).map_err(GalleryError::Show)?;
    let still = PathBuf::from(format!("gallery/{}.png", entry.name));
    image
        .save(&images.join(format!("{}.png", entry.name)))
        .map_err(|e| GalleryError::Show(ShowError::Render(e)))?;
    // A scratch directory of its own under a random name: a link planted at a fixed name
    // would send the animation elsewhere.
    let scratch_dir = waveslice_files::scratch_dir_in(images, &format!(".{}-animation.", entry.name))
        .map_err(|source| GalleryError::Write { path: images.to_path_buf(), source })?;
    let scratch = scratch_dir.path().to_path_buf();
    let animated = ShowOptions {
        width: options.animation.0,
        height: options.animation.1,
        frames: options.frames,
        animated: true,
        frame_files: false,
        progress: false,
        ..ShowOptions::default()
    };
    let out = render_blob(blob, &scratch, &animated).map_err(GalleryError::Show)?;
    let animation = PathBuf::from(format!("gallery/{}-animation.png", entry.name));
    if let Some(written) = out.animation {
        let target = images.join(format!("{}-animation.png", entry.name));
        fs::rename(&written, &target).map_err(|source| GalleryError::Write { path: target, source })?;
    }
    drop(scratch_dir);
    Ok(Shown {
        name: entry.name,
        title: entry.title,
        origin,
        figures,
        spread,
        bake_s,
        max_courant: entry.frames_of.is_none().then_some(bake.summary.max_courant),
        water: bake.summary.water,
        still,
        animation,
    })
}

/// `gallery.md`: the numbers, then each scene's still and animation.
fn gallery_page(shown: &[Shown], options: &GalleryOptions) -> String {
    let mut page = String::new();
    let command =
        if options.small { "waveslice gallery --small -o DIR" } else { "waveslice gallery -o docs" };
    let _ = writeln!(page, "# Gallery\n");
    let _ = writeln!(
        page,
        "Made by `{command}` ({} scenes): each scene simulated with the 2D MPS solver, baked, \
         played by the core and rendered. Measured after the first {} s; wave height is the \
         largest crest-to-trough height at mid-domain, in rest depths h; spread is the played \
         height field's 1st-99th percentile spread over six clocks. The bake time is this \
         machine's (2 cores), simulation included. The command also writes each scene's \
         animated PNG beside its still; the repository keeps the stills only (the animations \
         are 1 to 2 MB each).\n",
        if options.small { "small" } else { "paper-sized" },
        start_up_s(options.small)
    );
    let _ = writeln!(
        page,
        "| scene | file | water particles | wave height | 4σ elevation | spread | frames with splash | splash per frame | surface per frame | bake | max Courant |"
    );
    let _ = writeln!(page, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in shown {
        let f = &s.figures;
        let _ = writeln!(
            page,
            "| {} | `{}` | {} | {:.2} h | {:.2} h | {:.2} h | {:.0} % | {:.2} | {:.1} | {:.0} s | {} |",
            s.name,
            s.origin,
            s.water,
            f.crest_to_trough,
            f.four_sigma,
            s.spread,
            100.0 * f.frames_with_splash,
            f.splash_per_frame,
            f.surface_per_frame,
            s.bake_s,
            s.max_courant.map_or_else(|| "(ripple's frames)".to_string(), |c| format!("{c:.3}"))
        );
    }
    for s in shown {
        let _ = writeln!(page, "\n## {}\n", s.title);
        let _ = writeln!(page, "![{} still]({})\n", s.name, s.still.display());
        let _ = writeln!(page, "Animated PNG ({} frames): `{}`", options.frames, s.animation.display());
    }
    page
}

#[cfg(test)]
mod tests {
    use super::*;
    use waveslice_frames::{FrameScales, SurfaceFrame};

    /// A standing wave of amplitude `a` on depth 0.2 m, 101 frames 0.05 s apart, with a
    /// splash particle in every fourth frame after 1 s.
    fn standing_wave(a: f64) -> FrameSequence {
        let scales = FrameScales { length_x: 2.0, dt: 0.05, rest_level: 0.2 };
        let frames = (0..101)
            .map(|k| {
                let t = k as f64 * scales.dt;
                let surface = (0..=100)
                    .map(|i| {
                        let x = i as f64 * 0.02;
                        [x, 0.2 + a * (std::f64::consts::PI * x).cos() * (std::f64::consts::TAU * t).cos()]
                    })
                    .collect();
                let splash = if k % 4 == 0 && t >= 1.0 { vec![[1.0, 0.3, 0.0, 0.0]] } else { vec![] };
                SurfaceFrame { surface, splash }
            })
            .collect();
        FrameSequence { scales, frames }
    }

    #[test]
    fn frame_figures_measure_a_known_wave_and_its_splashes() {
        // Mid-domain, x = 1 m, is an antinode of cos(π x).
        let f = FrameFigures::measure(&standing_wave(0.05), 0.02, 1.0);
        assert_eq!(f.frames, 81);
        // Crest to trough 2a = 0.1 m over 0.2 m: 0.5 h, within the grid's sampling.
        assert!((f.crest_to_trough - 0.5).abs() < 0.01, "{f:?}");
        // 4σ of a sine of amplitude a: 4 a / √2 = 0.141 m = 0.707 h.
        assert!((f.four_sigma - 0.707).abs() < 0.02, "{f:?}");
        assert!((f.frames_with_splash - 21.0 / 81.0).abs() < 1e-12, "{f:?}");
        assert!((f.splash_per_frame - 21.0 / 81.0).abs() < 1e-12, "{f:?}");
        assert!((f.surface_per_frame - 101.0).abs() < 1e-12);
        let flat = FrameFigures::measure(&standing_wave(0.0), 0.02, 1.0);
        assert!(flat.crest_to_trough == 0.0 && flat.four_sigma < 1e-12, "{flat:?}");
    }

    #[test]
    fn a_start_up_past_the_end_measures_nothing() {
        let f = FrameFigures::measure(&standing_wave(0.05), 0.02, 100.0);
        assert_eq!(f.frames, 0);
        assert_eq!((f.crest_to_trough, f.splash_per_frame), (0.0, 0.0));
    }

    #[test]
    fn every_entry_loads_and_the_whirlpool_reuses_the_ripple_simulation() {
        for entry in ENTRIES {
            for (text, origin) in [entry.paper, entry.small] {
                Scene::from_toml_str(text, origin).unwrap_or_else(|e| panic!("{origin}: {e}"));
            }
        }
        let whirlpool = ENTRIES.iter().find(|e| e.frames_of.is_some()).expect("the whirlpool");
        let source = ENTRIES.iter().find(|e| Some(e.name) == whirlpool.frames_of).expect("its source");
        for pick in [|e: &Entry| e.paper, |e: &Entry| e.small] {
            let (w, r) = (pick(whirlpool), pick(source));
            let (w, r) = (Scene::from_toml_str(w.0, w.1).unwrap(), Scene::from_toml_str(r.0, r.1).unwrap());
            assert_eq!(
                (w.simulation, w.setup),
                (r.simulation, r.setup),
                "{}: reused frames must be its own",
                w.origin
            );
        }
    }
}
