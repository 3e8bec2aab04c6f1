//! `waveslice figures`: the paper's comparisons as labelled contact sheets (SPEC §8).
//!
//! - Figure 8: plain duplication (F = 0) against HPF sampling (F = 0.5, β = 1.5).
//! - Figure 9: LPF sampling with F = 0.5 at β = 1.5 against β = 2.8.
//! - Figure 12: the 2D fBm table itself (β = 2, LPF), as an image.
//! - Figure 13: surging wave: the 2D simulation, plain duplication, HPF and LPF
//!   (F = 0.3, β = 2.0, c = K/2).
//!
//! Every tile of a figure shows the same scene at the same clock, re-baked with the variant's
//! noise (a different β or filter is a different table). Figure 14 (ripple, whirlpool) can join
//! as another [`Figure`] once those reconstructions exist.

use std::fmt;
use std::path::{Path, PathBuf};

use embedded_graphics::Pixel;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::fixed_point::from_q14;
use waveslice_core::{Blob, BlobError, Settings};

use crate::showcase::{OutputDirError, field_view};
use crate::splashes::{ArtificialSplashes, sprites};
use waveslice_bake::animation::{AnimationSettings, NoiseFilter};
use waveslice_bake::baker::{BakeError, bake_sequence};
use waveslice_bake::playback::{PlayError, player};
use waveslice_frames::{FrameSequence, SurfaceFrame};
use waveslice_render::{Camera, PngTarget, RenderError, RenderOptions, contact_sheet, render_perspective};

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
    Variant { label: label.to_string(), fluctuation, beta, filter }
}

/// The paper's figures 8, 9, 12 and 13 with the parameters of their captions.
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

fn settings_for(base: &AnimationSettings, v: &Variant) -> AnimationSettings {
    let mut s = *base;
    s.sampling.fluctuation = v.fluctuation;
    s.noise.beta = v.beta;
    s.noise.gamma = None;
    s.noise.filter = v.filter;
    s
}

/// The side view of one 2D frame: surface particles blue, splash particles yellow.
fn side_view(frame: &SurfaceFrame, length_x: f64, rest_level: f64, width: u32, height: u32) -> PngTarget {
    let mut image = PngTarget::new(width, height).unwrap_or_else(|_| PngTarget::new(1, 1).expect("1x1"));
    let top = 2.0 * rest_level.max(1e-3);
    let bg = (0..height).flat_map(|y| {
        (0..width).map(move |x| Pixel(Point::new(x as i32, y as i32), Rgb888::new(18, 22, 30)))
    });
    let _ = image.draw_iter(bg);
    let to_pixel = |x: f64, y: f64| {
        Point::new((x / length_x * (width - 1) as f64) as i32, ((1.0 - y / top) * (height - 1) as f64) as i32)
    };
    let surface = frame.surface.iter().map(|p| Pixel(to_pixel(p[0], p[1]), Rgb888::new(90, 170, 255)));
    let splash = frame.splash.iter().map(|p| Pixel(to_pixel(p[0], p[1]), Rgb888::new(255, 220, 60)));
    let _ = image.draw_iter(surface.chain(splash));
    image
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

/// Why a figure could not be made.
#[derive(Debug)]
pub enum FiguresError {
    /// The output directory cannot be created or written.
    Output(OutputDirError),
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
}

impl fmt::Display for FiguresError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // Already says what it is; its own source is the OS error.
            FiguresError::Output(e) => e.fmt(f),
            FiguresError::Bake { label, .. } => write!(f, "cannot bake the tile \"{label}\""),
            FiguresError::Blob(_) => write!(f, "a baked blob fails its own checks"),
            FiguresError::Play(_) => write!(f, "cannot play a baked blob"),
            FiguresError::Render { figure, .. } => write!(f, "cannot draw {figure}"),
        }
    }
}

impl std::error::Error for FiguresError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FiguresError::Output(e) => Some(&e.source),
            FiguresError::Bake { source, .. } => Some(source),
            FiguresError::Blob(e) => Some(e),
            FiguresError::Play(e) => Some(e),
            FiguresError::Render { source, .. } => Some(source),
        }
    }
}

/// What every tile of one figure shares.
struct TileContext<'a> {
    sequence: &'a FrameSequence,
    base: &'a AnimationSettings,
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

    /// The variant's blob, baked from the figure's frames.
    fn bake(&self, v: &Variant) -> Result<Vec<u8>, FiguresError> {
        bake_sequence(self.sequence, &settings_for(self.base, v))
            .map(|(bytes, _)| bytes)
            .map_err(|source| FiguresError::Bake { label: v.label.clone(), source })
    }

    /// A tile's caption and image.
    fn tile(&self, tile: &Tile) -> Result<(String, PngTarget), FiguresError> {
        match tile {
            Tile::Sampling(v) => Ok((v.label.clone(), self.sampling(v)?)),
            Tile::Simulation => Ok(self.simulation()),
            Tile::Noise(v) => Ok((v.label.clone(), self.noise(v)?)),
        }
    }

    /// The reconstruction with this variant's sampling, in perspective, at the clock.
    fn sampling(&self, v: &Variant) -> Result<PngTarget, FiguresError> {
        let bytes = self.bake(v)?;
        let blob = Blob::new_checked(&bytes[..]).map_err(FiguresError::Blob)?;
        let fields = *blob.fields();
        let mut animator = player(blob, Settings::from_blob(&blob)).map_err(FiguresError::Play)?;
        animator.set_clock(U16F16::from_num(self.tau));
        let metres = animator.field().metres_filled(fields.rest_level, fields.height_quantum);
        let view = field_view(&fields, &metres);
        view.validate().map_err(self.render_error())?;
        let splashes = sprites(&fields, &mut *animator, self.tau, &ArtificialSplashes::default());
        let mut image = PngTarget::new(self.width, self.height).map_err(self.render_error())?;
        let camera = Camera::overview(&view).map_err(self.render_error())?;
        let Ok(()) = render_perspective(&mut image, &view, &splashes, &camera, &RenderOptions::default());
        Ok(image)
    }

    /// The 2D frame the clock shows, from the side.
    fn simulation(&self) -> (String, PngTarget) {
        let sequence = self.sequence;
        let speed = self.base.speed(sequence.scales.dt);
        let frame = ((self.tau * speed).round() as usize).min(sequence.frames.len() - 1);
        let image = side_view(
            &sequence.frames[frame],
            sequence.scales.length_x,
            sequence.scales.rest_level,
            self.width,
            self.height,
        );
        (format!("2D simulation, frame {frame} (blue surface, yellow splash)"), image)
    }

    /// The variant's noise table, half a tile high.
    fn noise(&self, v: &Variant) -> Result<PngTarget, FiguresError> {
        let bytes = self.bake(v)?;
        let blob = Blob::new_checked(&bytes[..]).map_err(FiguresError::Blob)?;
        let f = blob.fields();
        let values: Vec<i16> = blob.noise_values().iter().map(|v| v.get()).collect();
        Ok(noise_view(&values, f.noise_rows as usize, f.slices as usize, self.width, self.height / 2))
    }
}

/// Renders every figure of `figures` for `sequence` into `dir` (one PNG per figure).
pub fn write_figures(
    sequence: &FrameSequence,
    base: &AnimationSettings,
    figures: &[Figure],
    tau: f64,
    (width, height): (u32, u32),
    dir: &Path,
) -> Result<Vec<PathBuf>, FiguresError> {
    crate::showcase::check_output_dir(dir).map_err(FiguresError::Output)?;
    let mut written = Vec::new();
    for figure in figures {
        let context = TileContext { sequence, base, figure: figure.name, tau, width, height };
        let tiles = figure.tiles.iter().map(|tile| context.tile(tile)).collect::<Result<Vec<_>, _>>()?;
        let sheet =
            contact_sheet(&tiles, tiles.len().min(4), figure.title).map_err(context.render_error())?;
        let path = dir.join(format!("{}.png", figure.name));
        sheet.save(&path).map_err(context.render_error())?;
        written.push(path);
    }
    Ok(written)
}
