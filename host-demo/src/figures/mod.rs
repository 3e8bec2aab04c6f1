//! `waveslice figures`: the paper's comparisons as labelled contact sheets (SPEC §8).
//!
//! - Figure 8: plain duplication (F = 0) against HPF sampling (F = 0.5, β = 1.5).
//! - Figure 9: LPF sampling with F = 0.5 at β = 1.5 against β = 2.8.
//! - Figure 12: the 2D fBm table itself (β = 2, LPF), as an image.
//! - Figure 13: surging wave: the 2D simulation, plain duplication, HPF and LPF
//!   (F = 0.3, β = 2.0, c = K/2).
//!
//! Every tile of a figure shows the same scene at the same clock, re-baked with the variant's
//! noise (a different β or filter is a different table) and the paper's speed A = 4/Δt
//! (Table 4, Sec. 5: 4 s of simulation per noise row, so F = 0.3 lets neighbouring slices show
//! frames up to 1.2 s apart). The default scene, [`FIGURES_SCENE`], is the small surging tank
//! simulated long enough for that speed; [`PAPER_SCENE`] is the paper-sized tank. Each sheet
//! also states its tiles' [transverse variation](transverse_variation_mm), the number that
//! tells plain duplication (0 mm) from sampling.
//! - Figure 14 ([`ripple_figures`]): the ripple and the whirlpool, on the ripple simulation's
//!   frames ([`RIPPLE_FIGURES_SCENE`], or [`PAPER_RIPPLE_SCENE`] with `--paper`).

mod error;
mod measure;
mod side_view;

pub use error::FiguresError;

use std::path::{Path, PathBuf};

use embedded_graphics::Pixel;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::from_q14;
use waveslice_core::{Blob, Settings};

use crate::blob_render::field_view;
use crate::splashes::{ArtificialSplashSettings, sprites};
use waveslice_bake::animation::{AnimationSettings, NoiseFilter, SceneKind, SceneSettings};
use waveslice_bake::baker::bake_sequence;
use waveslice_frames::FrameSequence;
use waveslice_mps::scene::{Scene, SceneError};
use waveslice_player::player;
use waveslice_render::{
    Camera, PngTarget, RenderError, RenderOptions, Splash, contact_sheet, render_perspective,
};

pub use measure::{covered_clocks, transverse_variation_mm};
pub use side_view::{SPLASH, SURFACE, Tank, side_view};

/// The default figures scene, built in so that `waveslice figures` works from any directory:
/// the small surging tank, 16 s of frames (4 noise rows at A = 4/Δt), about half a minute.
pub const FIGURES_SCENE: &str = include_str!("../../../scenes/surging-figures.toml");
/// The name [`FIGURES_SCENE`] goes by in messages.
pub const FIGURES_SCENE_ORIGIN: &str = "scenes/surging-figures.toml";
/// The paper-sized surging tank (`waveslice figures --paper`): 12 s of frames, 3 noise rows.
pub const PAPER_SCENE: &str = include_str!("../../../scenes/surging.toml");
/// The name [`PAPER_SCENE`] goes by in messages.
pub const PAPER_SCENE_ORIGIN: &str = "scenes/surging.toml";

/// Figure 14's default scene: the small ripple channel, 16 s of frames (4 noise rows at
/// A = 4/Δt).
pub const RIPPLE_FIGURES_SCENE: &str = include_str!("../../../scenes/ripple-figures.toml");
/// The name [`RIPPLE_FIGURES_SCENE`] goes by in messages.
pub const RIPPLE_FIGURES_SCENE_ORIGIN: &str = "scenes/ripple-figures.toml";
/// The paper-sized ripple channel (`--paper`): 10 s of frames, 2.5 noise rows at A = 4/Δt.
pub const PAPER_RIPPLE_SCENE: &str = include_str!("../../../scenes/ripple.toml");
/// The name [`PAPER_RIPPLE_SCENE`] goes by in messages.
pub const PAPER_RIPPLE_SCENE_ORIGIN: &str = "scenes/ripple.toml";

/// Figure 14's scene: [`PAPER_RIPPLE_SCENE`] if `paper`, else [`RIPPLE_FIGURES_SCENE`].
///
/// # Errors
/// [`SceneError`] for a build whose built-in scene file is broken.
pub fn ripple_figures_scene(paper: bool) -> Result<Scene, SceneError> {
    if paper {
        Scene::from_toml_str(PAPER_RIPPLE_SCENE, PAPER_RIPPLE_SCENE_ORIGIN)
    } else {
        Scene::from_toml_str(RIPPLE_FIGURES_SCENE, RIPPLE_FIGURES_SCENE_ORIGIN)
    }
}

/// The figures scene: [`PAPER_SCENE`] if `paper`, else [`FIGURES_SCENE`].
///
/// # Errors
/// [`SceneError`] for a build whose built-in scene file is broken.
pub fn figures_scene(paper: bool) -> Result<Scene, SceneError> {
    if paper {
        Scene::from_toml_str(PAPER_SCENE, PAPER_SCENE_ORIGIN)
    } else {
        Scene::from_toml_str(FIGURES_SCENE, FIGURES_SCENE_ORIGIN)
    }
}

/// One sampling variant of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// The caption.
    pub label: String,
    /// F.
    pub fluctuation: f64,
    /// β (γ = β).
    pub beta: f64,
    /// The noise filter.
    pub filter: NoiseFilter,
    /// The scene the tile reconstructs (its paper parameters: Sec. 4.4, 4.5, SPEC §7).
    pub kind: SceneKind,
    /// K and c (fc = c / K) if the tile sets its own (Figure 14), else the scene file's.
    pub slices_and_cutoff: Option<(u32, f64)>,
}

/// A tile: a variant, or the 2D simulation frame itself, or the noise table.
#[derive(Debug, Clone, PartialEq)]
pub enum Tile {
    /// The reconstruction with this sampling.
    Sampling(Variant),
    /// The 2D frame the middle slice shows, particles drawn from the side.
    Simulation,
    /// The noise table as an image.
    Noise(Variant),
}

/// A figure: a title and its tiles.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The file name stem.
    pub name: &'static str,
    /// The sheet's title.
    pub title: &'static str,
    /// The tiles, left to right.
    pub tiles: Vec<Tile>,
}

fn variant(label: &str, fluctuation: f64, beta: f64, filter: NoiseFilter) -> Variant {
    Variant {
        label: label.to_string(),
        fluctuation,
        beta,
        filter,
        kind: SceneKind::Surge,
        slices_and_cutoff: None,
    }
}

/// Figure 14 on the ripple simulation's frames (the paper reuses them for the whirlpool):
/// the 2D channel, the ripple (LPF, F = 0.4, β = 2.5, c = 128 at K = 256, two directions at
/// ±15°) and the whirlpool (c = 64 at K = 128, a = 15/128, b = 25/128).
pub fn ripple_figures() -> Vec<Figure> {
    let ripple = Variant {
        kind: SceneKind::Ripple,
        slices_and_cutoff: Some((256, 128.0)),
        ..variant(
            "a) ripple: 2 directions at +-15 deg, LPF, F = 0.4, beta = 2.5, c = 128, K = 256",
            0.4,
            2.5,
            NoiseFilter::LowPass,
        )
    };
    let whirlpool = Variant {
        kind: SceneKind::Whirlpool,
        slices_and_cutoff: Some((128, 64.0)),
        ..variant(
            "b) whirlpool: log spirals, LPF, F = 0.4, beta = 2.5, c = 64, K = 128",
            0.4,
            2.5,
            NoiseFilter::LowPass,
        )
    };
    vec![Figure {
        name: "figure14",
        title: "Figure 14: ripple and whirlpool from the 2D ripple simulation",
        tiles: vec![Tile::Simulation, Tile::Sampling(ripple), Tile::Sampling(whirlpool)],
    }]
}

/// The paper's figures 8, 9, 12 and 13 with the parameters of their captions (Figure 14 is
/// [`ripple_figures`], on other frames).
pub fn paper_figures() -> Vec<Figure> {
    use NoiseFilter::{HighPass, LowPass};
    vec![
        Figure {
            name: "figure08",
            title: "Figure 8: a) plain duplication F = 0, b) HPF F = 0.5, beta = 1.5",
            tiles: vec![
                Tile::Sampling(variant("a) plain duplication, F = 0", 0.0, 2.0, LowPass)),
                Tile::Sampling(variant("b) HPF, F = 0.5, beta = 1.5", 0.5, 1.5, HighPass)),
            ],
        },
        Figure {
            name: "figure09",
            title: "Figure 9: LPF with F = 0.5, a) beta = 1.5, b) beta = 2.8",
            tiles: vec![
                Tile::Sampling(variant("a) LPF, F = 0.5, beta = 1.5", 0.5, 1.5, LowPass)),
                Tile::Sampling(variant("b) LPF, F = 0.5, beta = 2.8", 0.5, 2.8, LowPass)),
            ],
        },
        Figure {
            name: "figure12",
            title: "Figure 12: the 2D fBm noise table (beta = 2, LPF); rows: time, columns: slices",
            tiles: vec![Tile::Noise(variant("N(i, k), T x K, black -1, white +1", 0.3, 2.0, LowPass))],
        },
        Figure {
            name: "figure13",
            title: "Figure 13: surging wave: 2D simulation, plain duplication, HPF, LPF (F = 0.3, beta = 2.0)",
            tiles: vec![
                Tile::Simulation,
                Tile::Sampling(variant("plain duplication, F = 0", 0.0, 2.0, LowPass)),
                Tile::Sampling(variant("HPF, F = 0.3, beta = 2.0", 0.3, 2.0, HighPass)),
                Tile::Sampling(variant("LPF, F = 0.3, beta = 2.0", 0.3, 2.0, LowPass)),
            ],
        },
    ]
}

/// The variant's settings on the scene's: its noise and F, and the paper's speed A = 4/Δt
/// (4 s of simulation per noise row, Sec. 5), whatever speed the scene file sets for its own
/// bakes, so that slices sample up to F · 4 s apart as in the paper's figures.
fn settings_for(base: &AnimationSettings, v: &Variant) -> AnimationSettings {
    let mut s = *base;
    s.sampling.fluctuation = v.fluctuation;
    s.sampling.speed = None;
    s.noise.beta = v.beta;
    s.noise.gamma = None;
    s.noise.filter = v.filter;
    s.scene = SceneSettings { kind: v.kind, ..SceneSettings::default() };
    if let Some((slices, cutoff)) = v.slices_and_cutoff {
        s.slices.count = slices;
        s.noise.cutoff = cutoff;
    }
    if v.kind == SceneKind::Whirlpool {
        // The whirlpool reads the domain as the unit square: a square one keeps it round.
        s.mesh.length_z = None;
        s.mesh.rows = s.mesh.columns;
    }
    s
}

/// A noise table as a grayscale image, nearest-neighbour scaled to the tile.
fn noise_view(values: &[i16], rows: usize, slices: usize, width: u32, height: u32) -> PngTarget {
    let mut image = PngTarget::new(width, height).unwrap_or_else(|_| PngTarget::new(1, 1).expect("1x1"));
    let pixels = (0..height).flat_map(|y| {
        (0..width).map(move |x| {
            let (i, k) = (y as usize * rows / height as usize, x as usize * slices / width as usize);
            let v = from_q14(values.get(i * slices + k).copied().unwrap_or(0).into());
            let g = ((v + 1.0) / 2.0 * 255.0).round().clamp(0.0, 255.0) as u8;
            Pixel(Point::new(x as i32, y as i32), Rgb888::new(g, g, g))
        })
    });
    let _ = image.draw_iter(pixels);
    image
}

/// What a figure's tiles are made from: a scene's frames, its animation settings (the base every
/// variant changes) and the tank the frames were simulated in.
#[derive(Debug, Clone, Copy)]
pub struct FigureInput<'a> {
    /// The scene's name, for the sheets' notes.
    pub origin: &'a str,
    /// The frames.
    pub sequence: &'a FrameSequence,
    /// The scene's animation settings.
    pub settings: &'a AnimationSettings,
    /// The tank, for the 2D-simulation tile.
    pub tank: Tank,
}

impl FigureInput<'_> {
    /// A, frames per noise row, as every tile bakes it: 4 s of simulation per row.
    pub fn speed(&self) -> f64 {
        let mut paper = *self.settings;
        paper.sampling.speed = None;
        paper.speed(self.sequence.scales.dt)
    }
}

/// One reconstruction at one clock: the field a sampling tile shows and the frames its
/// slices show.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledField {
    /// The blob's header fields (mesh size, scales).
    pub fields: HeaderFields,
    /// Heights in metres as drawn (row-major, one row per z; empty cells filled along x).
    pub metres: Vec<f64>,
    /// The frame each slice line shows, in line order (real and inserted).
    pub line_frames: Vec<u16>,
    /// [`transverse_variation_mm`] of `metres`.
    pub transverse_mm: f64,
}

/// Bakes `input` with `variant`'s sampling and reconstructs it at clock `tau` (noise rows).
///
/// # Errors
/// [`FiguresError`] if the variant cannot be baked or played.
pub fn sampled_field(
    input: &FigureInput<'_>,
    variant: &Variant,
    tau: f64,
) -> Result<SampledField, FiguresError> {
    let (field, _) = sampled(input, variant, tau)?;
    Ok(field)
}

/// [`sampled_field`] and the splash sprites its slices place.
fn sampled(
    input: &FigureInput<'_>,
    v: &Variant,
    tau: f64,
) -> Result<(SampledField, Vec<Splash>), FiguresError> {
    let bytes = bake_variant(input, v)?;
    let blob = Blob::new_checked(&bytes[..]).map_err(FiguresError::Blob)?;
    let fields = *blob.fields();
    let mut animator = player(blob, Settings::from_blob(&blob)).map_err(FiguresError::Play)?;
    animator.set_clock(U16F16::from_num(tau));
    let metres = animator.field().metres_filled(fields.rest_level, fields.height_quantum);
    let splashes = sprites(&fields, &mut *animator, tau, &ArtificialSplashSettings::default());
    let transverse_mm = transverse_variation_mm(&metres, fields.columns as usize);
    Ok((SampledField { fields, metres, line_frames: animator.line_frames(), transverse_mm }, splashes))
}

/// The variant's blob, baked from the input's frames.
fn bake_variant(input: &FigureInput<'_>, v: &Variant) -> Result<Vec<u8>, FiguresError> {
    bake_sequence(input.sequence, &settings_for(input.settings, v))
        .map(|(bytes, _)| bytes)
        .map_err(|source| FiguresError::Bake { label: v.label.clone(), source })
}

/// What one tile showed, for the sheet's notes.
#[derive(Debug, Clone, PartialEq)]
pub struct TileNote {
    /// The tile's caption, without the measurements.
    pub label: String,
    /// The lowest and highest frame the tile shows (one frame for the 2D simulation).
    pub frames: Option<(u16, u16)>,
    /// For a sampling tile: its [`transverse_variation_mm`].
    pub transverse_mm: Option<f64>,
}

/// One written sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureNotes {
    /// The PNG.
    pub image: PathBuf,
    /// The sidecar text with the same notes.
    pub text: PathBuf,
    /// The notes: the title, the scene, A, the clock and one line per tile.
    pub lines: Vec<String>,
    /// Per tile, left to right.
    pub tiles: Vec<TileNote>,
}

/// The largest F any of `figures`' tiles samples with.
fn largest_fluctuation(figures: &[Figure]) -> f64 {
    let sampling = figures.iter().flat_map(|f| &f.tiles).filter_map(|tile| match tile {
        Tile::Sampling(v) => Some(v.fluctuation),
        Tile::Simulation | Tile::Noise(_) => None,
    });
    sampling.fold(0.0, f64::max)
}

/// The clock the figures show: `tau` if the frames cover it for every tile, or by default
/// the middle of the covered clocks (away from the start of the simulation, where the
/// wavemaker has not yet filled the tank with waves).
///
/// # Errors
/// [`FiguresError::ClockNotCovered`] if `tau` (or, without it, any clock) is not covered.
pub fn figure_clock(
    input: &FigureInput<'_>,
    figures: &[Figure],
    tau: Option<f64>,
) -> Result<f64, FiguresError> {
    let fluctuation = largest_fluctuation(figures);
    let covered = covered_clocks(input.sequence.frames.len(), input.speed(), fluctuation);
    match (tau, covered) {
        (None, Some((first, last))) => Ok((first + last) / 2.0),
        (Some(tau), Some((first, last))) if (first..=last).contains(&tau) => Ok(tau),
        (tau, _) => Err(FiguresError::ClockNotCovered { tau: tau.unwrap_or(f64::NAN), fluctuation, covered }),
    }
}

/// What every tile of one figure shares.
struct TileContext<'a> {
    input: &'a FigureInput<'a>,
    figure: &'static str,
    tau: f64,
    width: u32,
    height: u32,
}

impl TileContext<'_> {
    fn render_error(&self) -> impl FnOnce(RenderError) -> FiguresError {
        let figure = self.figure;
        move |source| FiguresError::Render { figure, source }
    }

    /// A tile's note and image.
    fn tile(&self, tile: &Tile) -> Result<(TileNote, PngTarget), FiguresError> {
        match tile {
            Tile::Sampling(v) => self.sampling(v),
            Tile::Simulation => self.simulation(),
            Tile::Noise(v) => {
                let note = TileNote { label: v.label.clone(), frames: None, transverse_mm: None };
                Ok((note, self.noise(v)?))
            }
        }
    }

    /// The reconstruction with this variant's sampling, in perspective, at the clock.
    fn sampling(&self, v: &Variant) -> Result<(TileNote, PngTarget), FiguresError> {
        let (field, splashes) = sampled(self.input, v, self.tau)?;
        let view = field_view(&field.fields, &field.metres);
        view.validate().map_err(self.render_error())?;
        let mut image = PngTarget::new(self.width, self.height).map_err(self.render_error())?;
        let camera = Camera::paper_view(&view).map_err(self.render_error())?;
        let Ok(()) = render_perspective(&mut image, &view, &splashes, &camera, &RenderOptions::default());
        let frames = field.line_frames.iter().min().copied().zip(field.line_frames.iter().max().copied());
        let note = TileNote { label: v.label.clone(), frames, transverse_mm: Some(field.transverse_mm) };
        Ok((note, image))
    }

    /// The 2D frame plain duplication copies at the clock, from the side, in its tank.
    fn simulation(&self) -> Result<(TileNote, PngTarget), FiguresError> {
        let sequence = self.input.sequence;
        // The frame of a slice with no offset, floor(τ·A + ½) (SPEC §5).
        let frame = ((self.tau * self.input.speed() + 0.5).floor() as usize).min(sequence.frames.len() - 1);
        let image = side_view(&sequence.frames[frame], &self.input.tank, self.width, self.height)
            .map_err(self.render_error())?;
        let label = "2D simulation: the frame plain duplication copies; blue surface particles, \
                     red splash particles, tank walls and rest level"
            .to_string();
        let frame = u16::try_from(frame).unwrap_or(u16::MAX);
        Ok((TileNote { label, frames: Some((frame, frame)), transverse_mm: None }, image))
    }

    /// The variant's noise table, half a tile high.
    fn noise(&self, v: &Variant) -> Result<PngTarget, FiguresError> {
        let bytes = bake_variant(self.input, v)?;
        let blob = Blob::new_checked(&bytes[..]).map_err(FiguresError::Blob)?;
        let f = blob.fields();
        let values: Vec<i16> = blob.noise_values().iter().map(|v| v.get()).collect();
        Ok(noise_view(&values, f.noise_rows as usize, f.slices as usize, self.width, self.height / 2))
    }
}

/// A tile's caption on the sheet: its label and what it showed.
fn caption(note: &TileNote, dt: f64) -> String {
    let seconds = |frame: u16| f64::from(frame) * dt;
    match (note.transverse_mm, note.frames) {
        (Some(sd), Some((first, last))) => format!(
            "{}; transverse sd {sd:.2} mm; frames {first}-{last} ({:.2}-{:.2} s)",
            note.label,
            seconds(first),
            seconds(last)
        ),
        (None, Some((frame, _))) => format!("{}; frame {frame} (t = {:.2} s)", note.label, seconds(frame)),
        _ => note.label.clone(),
    }
}

/// Renders every figure of `figures` for `input` at clock `tau` (noise rows; by default the
/// middle of the clocks the frames cover, [`figure_clock`]) into `dir`: one PNG per figure
/// and a sidecar `.txt` with the scene, A, the clock and each tile's measurements.
///
/// # Errors
/// [`FiguresError`]: an uncovered clock before any bake, else the first tile or file that
/// failed.
pub fn write_figures(
    input: &FigureInput<'_>,
    figures: &[Figure],
    tau: Option<f64>,
    (width, height): (u32, u32),
    dir: &Path,
) -> Result<Vec<FigureNotes>, FiguresError> {
    let tau = figure_clock(input, figures, tau)?;
    waveslice_render::check_render_size(width, height)
        .map_err(|source| FiguresError::Render { figure: "tiles", source })?;
    crate::blob_render::check_output_dir(dir).map_err(FiguresError::Output)?;
    let (speed, dt) = (input.speed(), input.sequence.scales.dt);
    let mut written = Vec::new();
    for figure in figures {
        let context = TileContext { input, figure: figure.name, tau, width, height };
        let tiles = figure.tiles.iter().map(|tile| context.tile(tile)).collect::<Result<Vec<_>, _>>()?;
        let (notes, images): (Vec<TileNote>, Vec<PngTarget>) = tiles.into_iter().unzip();
        let captioned: Vec<(String, PngTarget)> =
            notes.iter().map(|note| caption(note, dt)).zip(images).collect();
        let sheet = contact_sheet(&captioned, captioned.len().min(4), figure.title)
            .map_err(context.render_error())?;
        let image = dir.join(format!("{}.png", figure.name));
        sheet.save(&image).map_err(context.render_error())?;
        let mut lines = vec![
            figure.title.to_string(),
            format!(
                "scene {}: {} frames {dt} s apart; A = {speed} frames per noise row ({:.1} s); \
                 clock {tau:.3} rows ({:.2} s)",
                input.origin,
                input.sequence.frames.len(),
                speed * dt,
                tau * speed * dt
            ),
        ];
        lines.extend(captioned.iter().map(|(text, _)| format!("  {text}")));
        let text = dir.join(format!("{}.txt", figure.name));
        waveslice_files::write_atomically(&text, (lines.join("\n") + "\n").as_bytes())
            .map_err(|source| FiguresError::Notes { path: text.clone(), source })?;
        written.push(FigureNotes { image, text, lines, tiles: notes });
    }
    Ok(written)
}
