//! An independent float64 reference of eq. (5)–(7): slice sampling and the literal
//! Gaussian-weighted reconstruction over particles (SPEC §5, §6).
//!
//! This module shares no code with `waveslice-core` on purpose: it is the yardstick the
//! fixed-point core is measured against, so it computes the paper's formulas as written.
//!
//! - [`frame_of_line`] / [`line_frames`]: eq. (5) read as SPEC §5 fixes it,
//!   `s = floor((τ + F·N(τ, κ))·A + ½)`, then clamped or wrapped into `[0, S−1]`.
//! - [`heights_for_frames`] / [`heights`]: eq. (7) literally. For every cell centre
//!   `P = ((n+½)Δx, (m+½)Δz)`, every slice line `j` inside the z window and every surface
//!   particle `l` of that line's frame inside the x window contribute
//!   `G = exp(−((Δx_l/Δx)² + (Δz_l/Δz)²) / (2σ²))`, and `h(P) = Σ G·y_l / Σ G`.
//! - [`profiles`] / [`heights_separable`]: the separable form of SPEC §3 (per-frame
//!   `Num`/`Den` column profiles, then the weighted z sum), for the separability oracle.
//! - [`scenes`]: the ripple and the whirlpool (SPEC §7) on top of [`heights`], with the
//!   coordinates of `docs/decisions.md` computed in float64 here, not by the core.
//!
//! Geometry (SPEC §6). Slice lines use the doubled index `j = 2κ`: with inserted slices there
//! are `2K − 1` lines, `j = 0 ..= 2K − 2` (even `j` real slice `k = j/2`, odd `j` the inserted
//! slice `κ = j/2`); without them there are `K` lines, line `k` having `j = 2k`. Line `j` lies at
//! `z_j = (j + 1)·Lz / (2K)`. The z window test `|z_j − Pz| ≤ (w_z/2)·Δz` is done in integers,
//! `|(j + 1)·M − (2m + 1)·K| ≤ w_z·K`, because inserted lines fall exactly on the window edges.
//! In cell units `Δz_l/Δz = ((j + 1)·M − (2m + 1)·K) / (2K)` and `Δx_l/Δx = x_l/Δx − (n + ½)`
//! (the `u_l` of SPEC §3, computed the same way by both forms).
//!
//! Sums are compensated (Neumaier), so that a flat surface comes back to within a few ulps
//! (SPEC §9 asks for 1e-15 relative; plain summation of ~60 weights can drift past that).
//! Rows are computed in parallel with rayon, each row sequentially, so the result does not
//! depend on the thread count.
//!
//! ```
//! use waveslice_frames::SurfaceFrame;
//! use waveslice_bake::reference::{heights_for_frames, ReferenceParams};
//! let p = ReferenceParams { columns: 8, rows: 4, slices: 4, ..ReferenceParams::default() };
//! let flat = SurfaceFrame {
//!     surface: (0..32).map(|i| [(i as f64 + 0.5) / 32.0, 0.25]).collect(),
//!     splash: vec![],
//! };
//! let field = heights_for_frames(&[flat], &vec![0; p.line_count()], &p);
//! assert!(field.heights.iter().all(|&h| (h - 0.25).abs() <= 1e-16));
//! ```

use std::fmt;

use rayon::prelude::*;

use crate::fbm::NoiseTable;
use waveslice_frames::SurfaceFrame;
use waveslice_range::RangeError;

pub mod scenes;

pub use scenes::{
    ripple_cover_scale, ripple_heights, spiral_forward, spiral_inverse, spiral_jacobian, spiral_outer_radius,
    whirlpool_heights,
};

/// What to do with a frame index outside `[0, S − 1]` (SPEC §5): the core's policy, so the
/// reference and the animator cannot disagree on its meaning or its names.
pub use waveslice_core::FramePolicy;

/// Largest accepted mesh or slice count per axis (keeps every integer z test inside `i64`).
pub const MAX_SIDE: usize = 1 << 20;

/// Parameters of the reference reconstruction. Defaults: the paper's surging wave
/// (SPEC §5, §6) on a 1 m × 1 m domain with one stored frame per simulation step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceParams {
    /// Mesh columns N (along x). Default 128; range `1 ..= 2^20`.
    pub columns: usize,
    /// Mesh rows M (along z). Default 128; range `1 ..= 2^20`.
    pub rows: usize,
    /// Real slices K (must equal the noise table's K). Default 256; range `1 ..= 2^20`.
    pub slices: usize,
    /// Whether the K − 1 inserted slices at κ = k + ½ exist (Fig. 7). Default true.
    pub inserted: bool,
    /// Domain length Lx along x, in m. Default 1.0; range `(0, ∞)`.
    pub length_x: f64,
    /// Domain length Lz along z (across the slices), in m. Default 1.0; range `(0, ∞)`.
    pub length_z: f64,
    /// Gaussian σ in cell units. Default 2.0; range `(0, ∞)`.
    pub sigma: f64,
    /// Full window width along x, in cells. Default 3.0; range `[1, ∞)`.
    pub window_x: f64,
    /// Full window height along z, in cells. Default 2.0; range `[1, ∞)`. A multiple of ½
    /// makes the z test exact in integers; any other value is compared in f64.
    pub window_z: f64,
    /// Fluctuation F of eq. (5) (dimensionless). Default 0.3; range `[0, ∞)`.
    pub fluctuation: f64,
    /// A of eq. (5): stored frames per noise row. Default 4000 (the paper's `4/Δt` with
    /// Δt = 1 ms and every step stored); range `(0, ∞)`.
    pub speed: f64,
    /// Out-of-range frame policy. Default [`FramePolicy::Clamp`].
    pub policy: FramePolicy,
    /// Height reported for an empty window, in m. Default 0.0; any finite value.
    pub rest_level: f64,
}

impl Default for ReferenceParams {
    fn default() -> Self {
        ReferenceParams {
            columns: 128,
            rows: 128,
            slices: 256,
            inserted: true,
            length_x: 1.0,
            length_z: 1.0,
            sigma: 2.0,
            window_x: 3.0,
            window_z: 2.0,
            fluctuation: 0.3,
            speed: 4000.0,
            policy: FramePolicy::Clamp,
            rest_level: 0.0,
        }
    }
}

/// A reference parameter out of range: names the field (its key), the value and the allowed
/// range.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceError(pub RangeError);

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let RangeError { key, value, allowed } = &self.0;
        write!(f, "reference parameter {key} = {value} is out of range: allowed {allowed}")
    }
}

impl std::error::Error for ReferenceError {}

impl ReferenceParams {
    /// Number of slice lines: `2K − 1` with inserted slices, else `K`.
    pub fn line_count(&self) -> usize {
        if self.inserted { 2 * self.slices - 1 } else { self.slices }
    }

    /// Doubled index `j = 2κ` of slice line `line`.
    pub fn doubled_index(&self, line: usize) -> usize {
        if self.inserted { line } else { 2 * line }
    }

    /// Slice position κ (in slices) of slice line `line`: `j / 2`.
    pub fn kappa(&self, line: usize) -> f64 {
        self.doubled_index(line) as f64 / 2.0
    }

    /// z of slice line `line`, in m: `(j + 1)·Lz / (2K)`.
    pub fn line_z(&self, line: usize) -> f64 {
        (self.doubled_index(line) + 1) as f64 * self.length_z / (2 * self.slices) as f64
    }

    /// Cell width Δx = Lx / N, in m.
    pub fn cell_x(&self) -> f64 {
        self.length_x / self.columns as f64
    }

    /// Cell height Δz = Lz / M, in m.
    pub fn cell_z(&self) -> f64 {
        self.length_z / self.rows as f64
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        let count = |field: &'static str, value: usize| {
            if (1..=MAX_SIDE).contains(&value) {
                Ok(())
            } else {
                Err(ReferenceError(RangeError::new(field, value, "1 ..= 2^20")))
            }
        };
        count("columns", self.columns)?;
        count("rows", self.rows)?;
        count("slices", self.slices)?;
        let real = |field: &'static str, value: f64, ok: bool, allowed: &'static str| {
            RangeError::check(field, value, ok, allowed).map_err(ReferenceError)
        };
        real("length_x", self.length_x, self.length_x > 0.0, "(0, ∞) m")?;
        real("length_z", self.length_z, self.length_z > 0.0, "(0, ∞) m")?;
        real("sigma", self.sigma, self.sigma > 0.0, "(0, ∞) cells")?;
        real("window_x", self.window_x, self.window_x >= 1.0, "[1, ∞) cells")?;
        real("window_z", self.window_z, self.window_z >= 1.0, "[1, ∞) cells")?;
        real("fluctuation", self.fluctuation, self.fluctuation >= 0.0, "[0, ∞)")?;
        real("speed", self.speed, self.speed > 0.0, "(0, ∞) frames per noise row")?;
        real("rest_level", self.rest_level, true, "any finite value in m")?;
        Ok(())
    }

    fn validated(&self) -> &Self {
        if let Err(error) = self.validate() {
            panic!("{error}");
        }
        self
    }
}

/// Frame index of slice line `line` at clock `tau` (noise rows), eq. (5) as SPEC §5 reads it:
/// `s = floor((τ + F·N(τ, κ))·A + ½)` (ties go up) with `κ = j/2`, then clamped to
/// `[0, S − 1]` or wrapped mod S by `p.policy`, where `S = frame_count`.
///
/// # Panics
/// If `frame_count` is 0, `tau` is not finite, `line ≥ p.line_count()`, the noise table's K
/// differs from `p.slices`, or `p` is invalid.
pub fn frame_of_line(
    noise: &NoiseTable,
    tau: f64,
    line: usize,
    p: &ReferenceParams,
    frame_count: usize,
) -> usize {
    let p = p.validated();
    assert!(frame_count > 0, "frame_of_line: no frames");
    assert!(tau.is_finite(), "frame_of_line: clock τ = {tau} is not finite");
    assert!(line < p.line_count(), "frame_of_line: line {line} out of range");
    assert_eq!(noise.slices, p.slices, "noise table K differs from the slice count");
    let offset = tau + p.fluctuation * noise.bilinear(tau, p.kappa(line));
    let frame = (offset * p.speed + 0.5).floor();
    let last = (frame_count - 1) as f64;
    let index = match p.policy {
        FramePolicy::Clamp => frame.clamp(0.0, last),
        // `frame` is an integer-valued f64, so the remainder is exact.
        FramePolicy::Wrap => frame.rem_euclid(frame_count as f64),
    };
    (index as usize).min(frame_count - 1)
}

/// [`frame_of_line`] for every slice line (`p.line_count()` entries, line order).
///
/// # Panics
/// As [`frame_of_line`].
pub fn line_frames(noise: &NoiseTable, tau: f64, p: &ReferenceParams, frame_count: usize) -> Vec<usize> {
    (0..p.line_count()).map(|line| frame_of_line(noise, tau, line, p, frame_count)).collect()
}

/// A reconstructed height field on the N × M base mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceField {
    /// Mesh columns N.
    pub columns: usize,
    /// Mesh rows M.
    pub rows: usize,
    /// Heights in m, row-major `m * N + n`.
    pub heights: Vec<f64>,
    /// Whether the cell's window held no particle (its height is then the rest level).
    pub empty: Vec<bool>,
}

impl ReferenceField {
    /// Height of cell `(n, m)` in m.
    pub fn height(&self, n: usize, m: usize) -> f64 {
        self.heights[m * self.columns + n]
    }

    /// Whether cell `(n, m)` had an empty window.
    pub fn empty_at(&self, n: usize, m: usize) -> bool {
        self.empty[m * self.columns + n]
    }
}

/// Neumaier's compensated sum: error about one ulp of the result instead of `n` ulps.
#[derive(Debug, Clone, Copy, Default)]
struct CompensatedSum {
    sum: f64,
    compensation: f64,
}

impl CompensatedSum {
    fn add(&mut self, value: f64) {
        let total = self.sum + value;
        self.compensation += if self.sum.abs() >= value.abs() {
            (self.sum - total) + value
        } else {
            (value - total) + self.sum
        };
        self.sum = total;
    }

    fn value(self) -> f64 {
        self.sum + self.compensation
    }
}

/// The x-window geometry shared by both forms, so that they select the same particles.
#[derive(Debug, Clone, Copy)]
struct ColumnWindow {
    cell_x: f64,
    half_width: f64,
    columns: usize,
}

impl ColumnWindow {
    fn new(p: &ReferenceParams) -> Self {
        ColumnWindow { cell_x: p.cell_x(), half_width: p.window_x / 2.0, columns: p.columns }
    }

    /// Calls `visit(n, u)` for every column `n` whose closed window holds the particle at
    /// `x` (m), with `u = x/Δx − (n + ½)` its offset in cells, `|u| ≤ window_x / 2`.
    fn for_each_column(&self, x: f64, mut visit: impl FnMut(usize, f64)) {
        let scaled = x / self.cell_x;
        if !scaled.is_finite() {
            return;
        }
        let centre = scaled - 0.5;
        // One column of slack either side; the exact test below decides.
        let last = (self.columns - 1) as f64;
        let first = (centre - self.half_width - 1.0).floor().clamp(0.0, last);
        let end = (centre + self.half_width + 1.0).ceil().clamp(0.0, last);
        for n in first as usize..=end as usize {
            let u = scaled - (n as f64 + 0.5);
            if u.abs() <= self.half_width {
                visit(n, u);
            }
        }
    }
}

/// The slice lines inside the z window of mesh row `m`, in ascending order, each with its
/// offset `Δz_l/Δz` in cells: `|(j + 1)·M − (2m + 1)·K| ≤ w_z·K` in integers (both sides
/// doubled when `w_z` is a multiple of ½, so the comparison is exact; otherwise in f64), and
/// `Δz_l/Δz = ((j + 1)·M − (2m + 1)·K) / (2K)`. Entries are `(line, Δz_l/Δz)`.
///
/// # Panics
/// If `p` is invalid.
pub fn window_lines(p: &ReferenceParams, m: usize) -> Vec<(usize, f64)> {
    let p = p.validated();
    let rows = p.rows as i64;
    let slices = p.slices as i64;
    let doubled_window = 2.0 * p.window_z; // exact: scaling by 2
    let exact_limit =
        (doubled_window.fract() == 0.0 && doubled_window <= 1e12).then(|| doubled_window as i64 * slices);
    let centre = (2 * m as i64 + 1) * slices;
    (0..p.line_count())
        .filter_map(|line| {
            let offset = (p.doubled_index(line) as i64 + 1) * rows - centre;
            let inside = match exact_limit {
                Some(doubled_limit) => 2 * offset.abs() <= doubled_limit,
                None => offset.abs() as f64 <= p.window_z * slices as f64,
            };
            inside.then(|| (line, offset as f64 / (2 * slices) as f64))
        })
        .collect()
}

fn check_inputs(frames: &[SurfaceFrame], line_frames: &[usize], p: &ReferenceParams) {
    assert!(!frames.is_empty(), "reference: no frames");
    assert_eq!(line_frames.len(), p.line_count(), "reference: need one frame index per slice line");
    if let Some(&bad) = line_frames.iter().find(|&&s| s >= frames.len()) {
        panic!("reference: frame index {bad} out of range (S = {})", frames.len());
    }
}

fn finish_cell(num: f64, den: f64, rest_level: f64) -> (f64, bool) {
    if den > 0.0 { (num / den, false) } else { (rest_level, true) }
}

fn assemble(p: &ReferenceParams, rows: Vec<Vec<(f64, bool)>>) -> ReferenceField {
    let cells = rows.into_iter().flatten();
    let (heights, empty) = cells.unzip();
    ReferenceField { columns: p.columns, rows: p.rows, heights, empty }
}

/// Literal eq. (7) over particles, for slice line `line` showing frame `line_frames[line]`
/// (see the module docs). Splash particles never enter.
///
/// # Panics
/// If `frames` is empty, `line_frames.len() != p.line_count()`, an index is out of range, or
/// `p` is invalid.
pub fn heights_for_frames(
    frames: &[SurfaceFrame],
    line_frames: &[usize],
    p: &ReferenceParams,
) -> ReferenceField {
    let p = p.validated();
    check_inputs(frames, line_frames, p);
    let window = ColumnWindow::new(p);
    let two_sigma_squared = 2.0 * p.sigma * p.sigma;
    let rows: Vec<Vec<(f64, bool)>> = (0..p.rows)
        .into_par_iter()
        .map(|m| {
            let mut num = vec![CompensatedSum::default(); p.columns];
            let mut den = vec![CompensatedSum::default(); p.columns];
            // Per cell the terms arrive in (line, particle) order: the literal double sum.
            for (line, dz) in window_lines(p, m) {
                for &[x, y] in &frames[line_frames[line]].surface {
                    window.for_each_column(x, |n, dx| {
                        let weight = libm::exp(-(dx * dx + dz * dz) / two_sigma_squared);
                        num[n].add(weight * y);
                        den[n].add(weight);
                    });
                }
            }
            num.iter()
                .zip(&den)
                .map(|(num, den)| finish_cell(num.value(), den.value(), p.rest_level))
                .collect()
        })
        .collect();
    assemble(p, rows)
}

/// Eq. (5) then literal eq. (7): the field shown at clock `tau` (noise rows).
///
/// # Panics
/// As [`line_frames`] and [`heights_for_frames`].
pub fn heights(frames: &[SurfaceFrame], noise: &NoiseTable, tau: f64, p: &ReferenceParams) -> ReferenceField {
    assert!(!frames.is_empty(), "reference: no frames");
    let chosen = line_frames(noise, tau, p, frames.len());
    heights_for_frames(frames, &chosen, p)
}

/// The column profiles of SPEC §3 for one frame: `Num[n] = Σ g_x(u_l)·y_l` and
/// `Den[n] = Σ g_x(u_l)` over its surface particles with `|u_l| ≤ window_x / 2`,
/// `g_x(u) = exp(−u²/(2σ²))`. Units: `Num` in m (weight × height), `Den` dimensionless.
///
/// # Panics
/// If `p` is invalid.
pub fn profiles(frame: &SurfaceFrame, p: &ReferenceParams) -> (Vec<f64>, Vec<f64>) {
    let p = p.validated();
    let window = ColumnWindow::new(p);
    let two_sigma_squared = 2.0 * p.sigma * p.sigma;
    let mut num = vec![CompensatedSum::default(); p.columns];
    let mut den = vec![CompensatedSum::default(); p.columns];
    for &[x, y] in &frame.surface {
        window.for_each_column(x, |n, dx| {
            let weight = libm::exp(-(dx * dx) / two_sigma_squared);
            num[n].add(weight * y);
            den[n].add(weight);
        });
    }
    (
        num.into_iter().map(CompensatedSum::value).collect(),
        den.into_iter().map(CompensatedSum::value).collect(),
    )
}

/// The separable form of eq. (7) (SPEC §3, §6): profiles per frame, then per mesh row
/// `h = Σ_j g_z(j, m)·Num_{s_j}[n] / Σ_j g_z(j, m)·Den_{s_j}[n]`.
///
/// # Panics
/// As [`heights_for_frames`].
pub fn heights_separable(
    frames: &[SurfaceFrame],
    line_frames: &[usize],
    p: &ReferenceParams,
) -> ReferenceField {
    let p = p.validated();
    check_inputs(frames, line_frames, p);
    let mut used = vec![false; frames.len()];
    for &s in line_frames {
        used[s] = true;
    }
    let frame_profiles: Vec<Option<(Vec<f64>, Vec<f64>)>> =
        frames.par_iter().zip(&used).map(|(frame, &used)| used.then(|| profiles(frame, p))).collect();
    let two_sigma_squared = 2.0 * p.sigma * p.sigma;
    let rows: Vec<Vec<(f64, bool)>> = (0..p.rows)
        .into_par_iter()
        .map(|m| {
            let mut num = vec![CompensatedSum::default(); p.columns];
            let mut den = vec![CompensatedSum::default(); p.columns];
            for (line, dz) in window_lines(p, m) {
                let weight = libm::exp(-(dz * dz) / two_sigma_squared);
                let Some((frame_num, frame_den)) = &frame_profiles[line_frames[line]] else {
                    unreachable!("profiles exist for every frame a line shows");
                };
                for n in 0..p.columns {
                    num[n].add(weight * frame_num[n]);
                    den[n].add(weight * frame_den[n]);
                }
            }
            num.iter()
                .zip(&den)
                .map(|(num, den)| finish_cell(num.value(), den.value(), p.rest_level))
                .collect()
        })
        .collect();
    assemble(p, rows)
}
