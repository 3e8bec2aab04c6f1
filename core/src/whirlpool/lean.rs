//! The whirlpool in 16 KiB: [`LeanWhirlpool`] gives [`Whirlpool`](super::Whirlpool)'s heights
//! bit for bit without holding its whole parameter plane.
//!
//! Every output row crosses nearly every κ, so no band of whole plane rows serves a row of
//! output; but each plane cell is sampled by only one to a few neighbouring output rows. So
//! [`HeightField::set_clock`] keeps, per plane row, only its window's merged lines (up to
//! [`PLANE_LINES`] frames with their z weights, 4 bytes each), and the plane is held in tiles
//! of a few columns, each computed (the row path's sums and division over its columns) when
//! an output row first samples it and kept in a pool row until its last use (`tiles`). A
//! tile without a pool row, or with an empty window, is evaluated cell by cell from its
//! lines, exactly as the plane's row would hold it (the row path's single-cell form).

use fixed::types::U16F16;

use zerocopy::little_endian::U32;

use crate::blob::{Blob, OUTSIDE_ANNULUS};
use crate::error::SettingsError;
use crate::height_field::HeightField;
use crate::height_field::{RowOutOfRange, RowReport, Settings};
use crate::invariant::held;
use crate::surge::Surge;

use super::tiles::{DEFAULT_TILE_ROWS, Tiles};
use super::{PLANE_LINES, Taps, WALK, blend, mark_empty, plane_of, rounded_height, taps, taps_total};

/// The whirlpool animation for an `N × M` output mesh and `K` spiral slices, without the
/// whole parameter plane: the same heights as [`Whirlpool`](super::Whirlpool), with `R` pool
/// rows per column block for the plane's tiles (see the module docs; a tile that finds none
/// free is evaluated cell by cell, exactly, at several times the instructions:
/// [`uncached_tiles`](Self::uncached_tiles) says how many).
///
/// RAM: `size_of::<LeanWhirlpool<N, M, K, R>>()`, about `2 R N + 16 R + 37 K + N + 0.6 KiB`
/// bytes (15.2 KiB at 128 × 128 × 128 with the default R; the README's memory table gives
/// it).
#[derive(Debug, Clone)]
pub struct LeanWhirlpool<
    'a,
    const N: usize,
    const M: usize,
    const K: usize,
    const R: usize = DEFAULT_TILE_ROWS,
> {
    plane_animator: Surge<'a, N, K, K>,
    /// The blob's per-cell map, `(c, κ)` of each output cell, row-major.
    map: &'a [[U32; 2]],
    /// Per plane row at the current clock, its window's merged lines (frame and z weight),
    /// `counts` of them ([`WALK`] for a window that does not fit).
    lines: [[(u16, u16); PLANE_LINES]; K],
    counts: [u8; K],
    /// The plane's tiles sampled at the current clock.
    tiles: Tiles<N, K, R>,
    /// Which cells of the row last computed sampled only empty plane cells (only written for
    /// a row with such cells: `any_empty` says whether it has).
    last_empty: [bool; N],
    /// Whether the row last computed had a cell that sampled only empty plane cells.
    any_empty: bool,
}

impl<'a, const N: usize, const M: usize, const K: usize, const R: usize> LeanWhirlpool<'a, N, M, K, R> {
    /// Builds the whirlpool animator: checks the scene, the output rows against the map and
    /// the parameter plane's surging animator, and gives the plane's tiles their pool rows
    /// (one pass over the map).
    pub fn new(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        let (plane_animator, map) = plane_of::<N, M, K>(blob, settings)?;
        Ok(LeanWhirlpool {
            plane_animator,
            map,
            lines: [[(0, 0); PLANE_LINES]; K],
            counts: [WALK; K],
            tiles: Tiles::new(map),
            last_empty: [false; N],
            any_empty: false,
        })
    }

    /// The parameter plane's surging animator (its lines and noise).
    pub fn plane_animator(&self) -> &Surge<'a, N, K, K> {
        &self.plane_animator
    }

    /// How many of the plane's tiles found no free pool row at construction (their cells are
    /// evaluated one by one, at several times the instructions): 0 when `R` suffices.
    pub fn uncached_tiles(&self) -> usize {
        self.tiles.uncached()
    }
}

impl<const N: usize, const M: usize, const K: usize, const R: usize> LeanWhirlpool<'_, N, M, K, R> {
    /// Plane cells `[i0, i1]` of plane row `k` evaluated one by one, exactly as the plane's
    /// row holds them: each its height, or `None` where its window is empty.
    #[inline(never)]
    fn plane_pair(&self, k: usize, i0: usize, i1: usize) -> [Option<i16>; 2] {
        let count = self.counts.get(k).copied().unwrap_or(WALK);
        match self.lines.get(k).and_then(|lines| lines.get(..count as usize)) {
            Some(lines) if count != WALK => {
                self.plane_animator.cells_of_frames::<PLANE_LINES, 2>(lines, [i0, i1])
            }
            _ => self.plane_animator.cells_or_empty_in_row(k, [i0, i1]),
        }
    }

    /// A cell's Q32 total when its taps' tiles are not all held clean: computes them, or
    /// evaluates the taps one by one ([`plane_pair`](Self::plane_pair)) where a tile has no
    /// pool row or an empty window; `None` if every tap of non-zero weight is empty.
    #[inline(never)]
    fn cell_total(&mut self, c: u32, kappa: u32) -> Option<i64> {
        let t = &taps::<N, K>(c, kappa)?;
        if let Some(total) = self.tiled_total(t) {
            return Some(total);
        }
        let ([h00, h01], [h10, h11]) = (self.plane_pair(t.k0, t.i0, t.i1), self.plane_pair(t.k1, t.i0, t.i1));
        taps_total([h00, h01, h10, h11], t.fi as i64, t.fk as i64)
    }

    /// A cell's Q32 total through the tiles (computing those not held), `None` if a tap's
    /// tile has no pool row or an empty window.
    #[inline(always)]
    fn tiled_total(&mut self, t: &Taps) -> Option<i64> {
        let width = Tiles::<N, K, R>::WIDTH;
        let (b0, b1) = (t.i0 / width, t.i1 / width);
        // Each height read as soon as its tile is held (the next tile may take its pool row).
        let mut tap = |k: usize, block: usize, i: usize| -> Option<i16> {
            let (plane_animator, lines, counts) = (&self.plane_animator, &self.lines, &self.counts);
            let row = self.tiles.clean_row(k, block, |columns, row| {
                let count = counts.get(k).copied().filter(|&c| c != WALK)?;
                let lines = lines.get(k)?.get(..count as usize)?;
                plane_animator.span_of_frames::<PLANE_LINES>(lines, columns, row)
            })?;
            row.get(i).copied()
        };
        let heights =
            [tap(t.k0, b0, t.i0)?, tap(t.k0, b1, t.i1)?, tap(t.k1, b0, t.i0)?, tap(t.k1, b1, t.i1)?];
        Some(blend(heights, t.fi, t.fk))
    }
}

impl<const N: usize, const M: usize, const K: usize, const R: usize> HeightField<N>
    for LeanWhirlpool<'_, N, M, K, R>
{
    fn rows(&self) -> usize {
        M
    }

    /// Slice sampling, then each plane row's merged lines; no plane cell yet (the rows compute
    /// the tiles they sample).
    fn set_clock(&mut self, tau: U16F16) {
        self.plane_animator.set_clock(tau);
        for (k, (lines, count)) in self.lines.iter_mut().zip(self.counts.iter_mut()).enumerate() {
            *count = self.plane_animator.window_frames(k, lines).map_or(WALK, |c| c as u8);
        }
        self.tiles.clear();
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
        let map = self.map;
        let entries = held(map.get(m * N..(m + 1) * N), &[], "the map holds every output row");
        let mut report = RowReport::default();
        self.any_empty = false;
        for (n, (h, [c, kappa])) in heights.iter_mut().zip(entries).enumerate() {
            let (c, kappa) = (c.get(), kappa.get());
            if c == OUTSIDE_ANNULUS {
                *h = 0;
                continue;
            }
            // The map was checked at parse: c <= (N − 1)·2^16 and κ < K.
            let (i0, k0) = ((c >> 16) as usize, (kappa >> 16) as usize);
            let held = self.tiles.held_taps(i0, k0);
            let total = match held {
                Some(heights) => blend(heights, (c & 0xFFFF) as i32, (kappa & 0xFFFF) as i32),
                None => match self.cell_total(c, kappa) {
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
