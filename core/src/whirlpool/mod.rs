//! Whirlpool: log-spiral slices `r = a e^{bt}` (SPEC §7; the coordinates are in
//! `docs/decisions.md`, "Ripple and whirlpool").
//!
//! The surging reconstruction runs in the (x, κ) parameter plane: N columns and K rows, row r
//! on real slice r (a [`Surge`] with `M = K`). Each output cell then reads its parameter
//! point `(c, κ)` from the blob's per-cell map (baked on the host, where `ln` and `atan2` are
//! at hand) and interpolates the plane bilinearly, periodic in κ. Per frame everything is
//! integer: the map is Q16.16, the weights Q16 × Q16, one rounded shift per cell. Cells
//! outside the annulus are at the rest level.
//!
//! RAM: [`Whirlpool`] reconstructs the plane whole at [`HeightField::set_clock`] into
//! `[[i16; N]; K]` (32 KiB at 128 × 128): every output row crosses nearly every κ, so no band
//! of whole plane rows serves a row of output. [`LeanWhirlpool`] gives the same heights in
//! 16 KiB: per plane row only its window's merged lines, and the plane in tiles of a few
//! columns, each computed when an output row first samples it and kept until its last use
//! (`lean`, `tiles`), at more instructions. The map stays in the blob (flash).

use fixed::types::U16F16;

use zerocopy::little_endian::U32;

use crate::blob::{Blob, OUTSIDE_ANNULUS, Scene};
use crate::error::SettingsError;
use crate::fixed_point::Q16_ONE;
use crate::height_field::HeightField;
use crate::height_field::{RowOutOfRange, RowReport, Settings};
use crate::invariant::held;
use crate::surge::Surge;

mod lean;
mod tiles;
pub use lean::LeanWhirlpool;
pub use tiles::DEFAULT_TILE_ROWS;

/// A plane cell whose window was empty (heights are at most 32767 in magnitude).
const EMPTY: i16 = i16::MIN;

/// Merged lines kept per plane row (the paper's plane window holds 5 lines: real slices
/// k − 1, k, k + 1 and the inserted ones between); a row with more is evaluated through its
/// whole window walk instead.
pub const PLANE_LINES: usize = 6;

/// A `counts` entry of a plane row whose window does not fit `PLANE_LINES`.
const WALK: u8 = u8::MAX;

/// What both whirlpool animators are built on: the scene and the output rows checked against
/// the map, the parameter plane's surging animator, and the blob's per-cell map.
#[allow(clippy::type_complexity)]
fn plane_of<'a, const N: usize, const M: usize, const K: usize>(
    blob: Blob<&'a [u8]>,
    settings: Settings,
) -> Result<(Surge<'a, N, K, K>, &'a [[U32; 2]]), SettingsError> {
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
    Ok((Surge::with_noise_table(blob, settings, 0)?, blob.whirlpool_cells()))
}

/// The whirlpool animation for an `N × M` output mesh and `K` spiral slices, with its whole
/// parameter plane (the fewest instructions; [`LeanWhirlpool`] for 16 KiB).
///
/// RAM: `size_of::<Whirlpool<N, M, K>>()`, about `2 N K + 9 K + N + 0.6 KiB` bytes (34 648 B at
/// 128 × 128 × 128).
#[derive(Debug, Clone)]
pub struct Whirlpool<'a, const N: usize, const M: usize, const K: usize> {
    plane_animator: Surge<'a, N, K, K>,
    /// The blob's per-cell map, `(c, κ)` of each output cell, row-major.
    map: &'a [[U32; 2]],
    /// The parameter plane at the current clock, `EMPTY` where its window was empty.
    plane: [[i16; N]; K],
    /// Whether a plane row has an empty window (then its taps check for [`EMPTY`]).
    has_empty: [bool; K],
    /// Whether any plane row has one (else no tap checks `has_empty`).
    plane_empty: bool,
    /// Per plane row, the columns `lo..hi` some output cell samples (from the map, at
    /// construction): the rest of the row is never reconstructed.
    spans: [(u16, u16); K],
    /// Which cells of the row last computed sampled only empty plane cells (only written for
    /// a row with such cells: `any_empty` says whether it has).
    last_empty: [bool; N],
    /// Whether the row last computed had a cell that sampled only empty plane cells.
    any_empty: bool,
}

impl<'a, const N: usize, const M: usize, const K: usize> Whirlpool<'a, N, M, K> {
    /// Builds the whirlpool animator: checks the scene, the output rows against the map and
    /// the parameter plane's surging animator.
    pub fn new(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        let (plane_animator, map) = plane_of::<N, M, K>(blob, settings)?;
        Ok(Whirlpool {
            plane_animator,
            map,
            plane: [[0; N]; K],
            has_empty: [false; K],
            plane_empty: false,
            spans: sampled_spans::<N, K>(map),
            last_empty: [false; N],
            any_empty: false,
        })
    }

    /// The parameter plane's surging animator (its lines and noise).
    pub fn plane_animator(&self) -> &Surge<'a, N, K, K> {
        &self.plane_animator
    }
}

/// An output cell's four taps in the parameter plane: columns `i0`, `i1` (the same at the
/// last column) with weight `fi` of `i1`, plane rows `k0`, `k1` (row K is row 0) with weight
/// `fk` of `k1`, both Q16.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Taps {
    i0: usize,
    i1: usize,
    fi: i32,
    k0: usize,
    k1: usize,
    fk: i32,
}

/// The taps of a map entry `(c, κ)`, `None` outside the annulus. The map was checked at
/// parse: `c <= (N − 1)·2^16` and `κ < K`.
#[inline(always)]
pub(crate) fn taps<const N: usize, const K: usize>(c: u32, kappa: u32) -> Option<Taps> {
    if c == OUTSIDE_ANNULUS {
        return None;
    }
    let (i0, i1, fi) = column_pair::<N>(c);
    let k0 = (kappa >> 16) as usize;
    let k1 = if k0 + 1 >= K { 0 } else { k0 + 1 };
    Some(Taps { i0, i1, fi: fi as i32, k0, k1, fk: (kappa & 0xFFFF) as i32 })
}

/// Bilinear weights and indices along the plane's columns (clamped) for a Q16.16 coordinate.
#[inline]
pub(crate) fn column_pair<const N: usize>(c: u32) -> (usize, usize, i64) {
    let i0 = (c >> 16) as usize;
    if i0 + 1 >= N { (N - 1, N - 1, 0) } else { (i0, i0 + 1, (c & 0xFFFF) as i64) }
}

/// A cell's Q32 total from its four taps' heights (no empty window): `a = h0 · (2^16 − f) +
/// h1 · f` is exact in wrapping i32 (between h0 · 2^16 and h1 · 2^16); the blend of the two
/// rows (below 2^47) takes two 32 × 32-bit products.
#[inline(always)]
pub(crate) fn blend([h00, h01, h10, h11]: [i16; 4], fi: i32, fk: i32) -> i64 {
    const Q: i32 = Q16_ONE as i32;
    let a0 = (h00 as i32).wrapping_mul(Q - fi).wrapping_add((h01 as i32).wrapping_mul(fi));
    let a1 = (h10 as i32).wrapping_mul(Q - fi).wrapping_add((h11 as i32).wrapping_mul(fi));
    a0 as i64 * (Q - fk) as i64 + a1 as i64 * fk as i64
}

/// A cell's height from its Q32 total (weights summing to 2^32): one rounded shift (ties up),
/// the high word, clamped to ±32767 (saturated to 16 bits, then −32768, 0x8000, raised by its
/// low bit).
#[inline(always)]
pub(crate) fn rounded_height(total: i64) -> i16 {
    (((total + (1 << 31)) >> 32) as i32).clamp(-(i16::MAX as i32), i16::MAX as i32) as i16
}

/// The Q32 total of a cell's taps of non-zero weight outside empty windows, `None` if there
/// is none (the cell then shows the rest level).
#[inline(never)]
pub(crate) fn taps_total(taps: [Option<i16>; 4], fi: i64, fk: i64) -> Option<i64> {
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

/// Marks cell `n` of the row being computed as sampling only empty plane cells.
#[inline(never)]
fn mark_empty<const N: usize>(
    last_empty: &mut [bool; N],
    any_empty: &mut bool,
    report: &mut RowReport,
    n: usize,
) {
    if !*any_empty {
        *last_empty = [false; N];
        *any_empty = true;
    }
    if let Some(e) = last_empty.get_mut(n) {
        *e = true;
    }
    report.empty_cells += 1;
}

/// Per plane row, the columns `lo..hi` the map's cells sample (both taps of each).
fn sampled_spans<const N: usize, const K: usize>(map: &[[U32; 2]]) -> [(u16, u16); K] {
    let mut spans = [(u16::MAX, 0u16); K];
    for t in map.iter().filter_map(|&[c, kappa]| taps::<N, K>(c.get(), kappa.get())) {
        for k in [t.k0, t.k1] {
            if let Some((lo, hi)) = spans.get_mut(k) {
                // Columns are below N <= MAX_COLUMNS < 2^16.
                *lo = (*lo).min(t.i0 as u16);
                *hi = (*hi).max(t.i1 as u16 + 1);
            }
        }
    }
    spans.map(|(lo, hi)| if lo > hi { (0, 0) } else { (lo, hi) })
}

/// A cell of [`Whirlpool`]'s row tap by tap (at the plane's last column, or next to an empty
/// window): the Q32 total of its taps of non-zero weight outside empty windows, `None` if
/// there is none (the cell then shows the rest level).
#[inline(never)]
fn edge_cell<const N: usize, const K: usize>(
    plane: &[[i16; N]; K],
    c: u32,
    k0: usize,
    k1: usize,
    fk: i32,
) -> Option<i64> {
    let (i0, i1, fi) = column_pair::<N>(c);
    let (fk, q) = (fk as i64, Q16_ONE as i64);
    let tap = |k: usize, i: usize| plane.get(k).and_then(|row| row.get(i)).copied().unwrap_or(EMPTY);
    let mut total = 0i64;
    let mut filled = false;
    for (v, w) in [
        (tap(k0, i0), (q - fi) * (q - fk)),
        (tap(k0, i1), fi * (q - fk)),
        (tap(k1, i0), (q - fi) * fk),
        (tap(k1, i1), fi * fk),
    ] {
        if w != 0 && v != EMPTY {
            total += w * v as i64;
            filled = true;
        }
    }
    filled.then_some(total)
}

impl<const N: usize, const M: usize, const K: usize> HeightField<N> for Whirlpool<'_, N, M, K> {
    fn rows(&self) -> usize {
        M
    }

    /// Slice sampling, then the whole parameter plane (most of the frame's cost is here).
    fn set_clock(&mut self, tau: U16F16) {
        self.plane_animator.set_clock(tau);
        self.plane_empty = false;
        for (r, (row, has_empty)) in self.plane.iter_mut().zip(self.has_empty.iter_mut()).enumerate() {
            // r < K, the plane's rows.
            let (lo, hi) = self.spans.get(r).map_or((0, 0), |&(lo, hi)| (lo as usize, hi as usize));
            let report = self.plane_animator.row_span(r, lo..hi, row);
            debug_assert!(report.is_ok(), "invariant broken: the plane has K rows");
            let empty_cells = report.map_or(0, |report| report.empty_cells);
            *has_empty = empty_cells > 0;
            self.plane_empty |= *has_empty;
            if *has_empty {
                for (n, h) in row.iter_mut().enumerate() {
                    if self.plane_animator.last_row_empty(n) {
                        *h = EMPTY;
                    }
                }
            }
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
        let (plane, has_empty, plane_empty) = (&self.plane, &self.has_empty, self.plane_empty);
        let mut report = RowReport::default();
        self.any_empty = false;
        for (n, (h, [c, kappa])) in heights.iter_mut().zip(entries).enumerate() {
            let (c, kappa) = (c.get(), kappa.get());
            if c == OUTSIDE_ANNULUS {
                *h = 0;
                continue;
            }
            // The map was checked at parse: c <= (N − 1)·2^16 and κ < K, so k0 < K; row K
            // wraps to row 0.
            let (i, fi) = ((c >> 16) as usize, (c & 0xFFFF) as i32);
            let k0 = (kappa >> 16) as usize;
            let k1 = if k0 + 1 >= K { 0 } else { k0 + 1 };
            let fk = (kappa & 0xFFFF) as i32;
            let clean = |k: usize| !plane_empty || !has_empty.get(k).copied().unwrap_or(true);
            let pair = |k: usize| {
                plane.get(k).and_then(|row| row.get(i..i + 2)).and_then(|p| <[i16; 2]>::try_from(p).ok())
            };
            let total = match (pair(k0), pair(k1)) {
                // Inside the plane's columns, no empty window.
                (Some([h00, h01]), Some([h10, h11])) if clean(k0) && clean(k1) => {
                    blend([h00, h01, h10, h11], fi, fk)
                }
                _ => match edge_cell::<N, K>(plane, c, k0, k1, fk) {
                    Some(total) => total,
                    None => {
                        *h = 0;
                        mark_empty(&mut self.last_empty, &mut self.any_empty, &mut report, n);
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
