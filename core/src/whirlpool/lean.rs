//! The whirlpool in a few KiB: [`LeanWhirlpool`] gives [`Whirlpool`](super::Whirlpool)'s heights
//! bit for bit without holding its parameter plane.
//!
//! Every output row crosses nearly every κ, so no band of plane rows serves a row of output;
//! but each plane cell is sampled by only one to three neighbouring output rows. So
//! [`HeightField::set_clock`] keeps, per plane row, only its window's merged lines (up to
//! [`PLANE_LINES`] column-record pointers with their z weights, 8 bytes each), and an output
//! cell evaluates the two pairs of plane cells it samples from them, exactly as the plane's
//! own row would (the same lines, merging, terms and division as [`Surge::row`]'s single-cell
//! path). 7.7 KiB instead of 34 KiB at 128 × 128 × 128; about 1.7 times the instructions of
//! the whole plane: each sampled plane cell is evaluated about twice (7 509 annulus cells
//! sample 12 796 distinct plane cells, four each), each with its own division.

use fixed::types::U16F16;

use zerocopy::little_endian::U32;

use crate::blob::{Blob, ColumnRecord, OUTSIDE_ANNULUS, Scene};
use crate::error::SettingsError;
use crate::fixed_point::Q16_ONE;
use crate::height_field::HeightField;
use crate::height_field::{RowOutOfRange, RowReport, Settings};
use crate::invariant::held;
use crate::surge::Surge;

use super::{column_pair, rounded_height};

/// Merged lines kept per plane row (the paper's plane window holds 5 lines: real slices
/// k − 1, k, k + 1 and the inserted ones between); a row with more is evaluated through its
/// whole window walk instead.
pub const PLANE_LINES: usize = 6;

/// [`LeanWhirlpool`]'s `counts` entry of a plane row whose window does not fit `PLANE_LINES`.
const WALK: u8 = u8::MAX;

/// The whirlpool animation for an `N × M` output mesh and `K` spiral slices, without its
/// parameter plane (see the module docs): the same heights as [`Whirlpool`](super::Whirlpool).
#[derive(Debug, Clone)]
pub struct LeanWhirlpool<'a, const N: usize, const M: usize, const K: usize> {
    plane_animator: Surge<'a, N, K, K>,
    /// The blob's per-cell map, `(c, κ)` of each output cell, row-major.
    map: &'a [[U32; 2]],
    /// Per plane row at the current clock, its window's merged lines, each its column records
    /// and z weight (`counts` of them; [`WALK`] for a window that does not fit).
    lines: [[(&'a [ColumnRecord; N], i32); PLANE_LINES]; K],
    counts: [u8; K],
    /// Which cells of the row last computed sampled only empty plane cells (only written for
    /// a row with such cells: `any_empty` says whether it has).
    last_empty: [bool; N],
    /// Whether the row last computed had a cell that sampled only empty plane cells.
    any_empty: bool,
}

impl<'a, const N: usize, const M: usize, const K: usize> LeanWhirlpool<'a, N, M, K> {
    /// Builds the whirlpool animator: checks the scene, the output rows against the map and
    /// the parameter plane's surging animator.
    pub fn new(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        let scene = *blob.scene();
        if !matches!(scene, Scene::Whirlpool { .. }) {
            return Err(SettingsError::SceneMismatch { blob: scene.name(), animator: "whirlpool" });
        }
        let rows = blob.fields().rows as u32;
        if rows != M as u32 {
            return Err(SettingsError::SizeMismatch {
                what: "rows (the per-cell map)",
                blob: rows,
                animator: M as u32,
            });
        }
        Ok(LeanWhirlpool {
            plane_animator: Surge::with_noise_table(blob, settings, 0)?,
            map: blob.whirlpool_cells(),
            lines: [[(NoColumns::<N>::RECORDS, 0); PLANE_LINES]; K],
            counts: [0; K],
            last_empty: [false; N],
            any_empty: false,
        })
    }

    /// The parameter plane's surging animator (its lines and noise).
    pub fn plane_animator(&self) -> &Surge<'a, N, K, K> {
        &self.plane_animator
    }
}

/// Empty column records, the filler of unused line slots.
struct NoColumns<const N: usize>;

impl<const N: usize> NoColumns<N> {
    const RECORDS: &'static [ColumnRecord; N] = &[ColumnRecord::new(0, 0); N];
}

impl<const N: usize, const M: usize, const K: usize> LeanWhirlpool<'_, N, M, K> {
    /// Plane cells `[i0, i1]` of plane row `k` at the current clock, exactly as the plane's
    /// row would hold them: each its height, or `None` where its window is empty.
    #[inline(always)]
    fn plane_pair(&self, k: usize, i0: usize, i1: usize) -> [Option<i16>; 2] {
        let count = self.counts.get(k).copied().unwrap_or(WALK);
        match self.lines.get(k).and_then(|lines| lines.get(..count as usize)) {
            Some(lines) if count != WALK => Surge::<N, K, K>::cells_of_lines(lines, [i0, i1]),
            _ => self.plane_animator.cells_or_empty_in_row(k, [i0, i1]),
        }
    }
}

/// The Q32 total of a cell's taps of non-zero weight outside empty windows, `None` if there
/// is none (the cell then shows the rest level).
#[inline(never)]
fn taps_total(taps: [Option<i16>; 4], fi: i64, fk: i64) -> Option<i64> {
    let q = Q16_ONE as i64;
    let weights = [(q - fi) * (q - fk), fi * (q - fk), (q - fi) * fk, fi * fk];
    let mut total = 0i64;
    let mut filled = false;
    for (v, w) in taps.into_iter().zip(weights) {
        if let Some(v) = v
            && w != 0
        {
            total += w * v as i64;
            filled = true;
        }
    }
    filled.then_some(total)
}

impl<const N: usize, const M: usize, const K: usize> HeightField<N> for LeanWhirlpool<'_, N, M, K> {
    fn rows(&self) -> usize {
        M
    }

    /// Slice sampling, then each plane row's merged lines.
    fn set_clock(&mut self, tau: U16F16) {
        self.plane_animator.set_clock(tau);
        for (k, (lines, count)) in self.lines.iter_mut().zip(self.counts.iter_mut()).enumerate() {
            *count = self.plane_animator.window_records(k, lines).map_or(WALK, |c| c as u8);
        }
    }

    /// Takes effect at the next [`set_clock`](HeightField::set_clock).
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        self.plane_animator.set_settings(settings)
    }

    fn settings(&self) -> Settings {
        self.plane_animator.settings()
    }

    /// Output row `m` through the per-cell map: bilinear in (c, κ), periodic in κ.
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
        if m >= M {
            return Err(RowOutOfRange { row: m as u32, rows: M as u32 });
        }
        // The map holds M × N cells (checked at construction).
        let entries = held(self.map.get(m * N..(m + 1) * N), &[], "the map holds every output row");
        const Q: i32 = Q16_ONE as i32;
        let mut report = RowReport::default();
        self.any_empty = false;
        for (n, (h, [c, kappa])) in heights.iter_mut().zip(entries).enumerate() {
            let (c, kappa) = (c.get(), kappa.get());
            *h = 0;
            if c == OUTSIDE_ANNULUS {
                continue;
            }
            // The map was checked at parse: c <= (N − 1)·2^16 and κ < K, so k0 < K; row K
            // wraps to row 0.
            let (i0, i1, fi) = column_pair::<N>(c);
            let k0 = (kappa >> 16) as usize;
            let k1 = if k0 + 1 >= K { 0 } else { k0 + 1 };
            let fk = (kappa & 0xFFFF) as i32;
            let ([h00, h01], [h10, h11]) = (self.plane_pair(k0, i0, i1), self.plane_pair(k1, i0, i1));
            let total = match (h00, h01, h10, h11) {
                // No empty window: a = h0 · (2^16 − f) + h1 · f is exact in wrapping i32
                // (between h0 · 2^16 and h1 · 2^16); the blend of the two rows (below 2^47)
                // takes two 32 × 32-bit products.
                (Some(h00), Some(h01), Some(h10), Some(h11)) => {
                    let fi = fi as i32;
                    let a0 = (h00 as i32).wrapping_mul(Q - fi).wrapping_add((h01 as i32).wrapping_mul(fi));
                    let a1 = (h10 as i32).wrapping_mul(Q - fi).wrapping_add((h11 as i32).wrapping_mul(fi));
                    a0 as i64 * (Q - fk) as i64 + a1 as i64 * fk as i64
                }
                _ => match taps_total([h00, h01, h10, h11], fi, fk as i64) {
                    Some(total) => total,
                    None => {
                        if !self.any_empty {
                            self.last_empty = [false; N];
                            self.any_empty = true;
                        }
                        if let Some(e) = self.last_empty.get_mut(n) {
                            *e = true;
                        }
                        report.empty_cells += 1;
                        continue;
                    }
                },
            };
            *h = rounded_height(total);
        }
        Ok(report)
    }

    fn last_row_empty(&self, n: usize) -> bool {
        self.any_empty && self.last_empty.get(n).copied().unwrap_or(false)
    }
}
