//! The parameter plane in tiles: [`LeanWhirlpool`](super::LeanWhirlpool)'s cache of the plane
//! cells the output rows are about to sample.
//!
//! A tile is `W = max(⌈N / BLOCKS⌉, 16)` neighbouring columns (one *block*) of one plane row.
//! The map is fixed, so which output rows sample a tile is known at construction: each tile
//! is given one of `R` pool rows of its block for the rows between its first and its last
//! use (greedy interval colouring in output-row order, which needs no more pool rows than
//! tiles of the block are in use at once), and tiles whose uses never overlap share a pool
//! row. At the paper's spiral (128 × 128 × 128, W = 16) at most 37 tiles of a block are in
//! use at once, so [`DEFAULT_TILE_ROWS`] pool rows (9 472 B) hold every tile from its first
//! use to its last: output rows in order compute each of the 1 024 tiles once per frame,
//! where the whole plane is 32 KiB.
//!
//! Exact whatever the order of the rows: a pool row says which plane row it holds, so a tile
//! evicted early (rows out of order) is computed again, and a tile that got no pool row
//! (more in use at once than `R`) is evaluated cell by cell from its lines.
//!
//! Why 16 columns: a tile costs about 60 instructions on the Cortex-M4 beside its cells
//! (its lines, the pass's set-up), and a cell whose two columns straddle tiles, or that is a
//! tile's first use, takes the slower path; tiles of 8 columns (22 pool rows) cost 1.67 M
//! instructions per paper-sized frame against 1.51 M (averages over the digest clocks), and
//! the tiny fixture's 4-column tiles more than its whole plane.

use zerocopy::little_endian::U32;

use super::{Taps, taps};

/// Column blocks per plane row (each a tile's columns).
pub(super) const BLOCKS: usize = 8;

/// Columns per tile at least (narrower tiles cost more per cell than they save; see the
/// module docs).
const MIN_WIDTH: usize = 16;

/// [`LeanWhirlpool`](super::LeanWhirlpool)'s default pool rows per block: what the paper's
/// spiral needs at 128 columns (37).
pub const DEFAULT_TILE_ROWS: usize = 37;

/// `slot` entry of a tile without a pool row (evaluated cell by cell).
const UNCACHED: u8 = u8::MAX;
/// `held` entry of a pool row's block that holds no tile at the current clock.
const NOT_HELD: u16 = u16::MAX;
/// `held` flag of a tile with an empty window (its cells are evaluated one by one).
const HAS_EMPTY: u16 = 1 << 15;
/// Construction only: a tile's last use before it has one, and after it found no pool row.
const UNUSED: u16 = u16::MAX;
const NO_ROOM: u16 = u16::MAX - 1;

/// The tiles of a `K`-row, `N`-column plane in `R` pool rows per block.
#[derive(Debug, Clone)]
pub(super) struct Tiles<const N: usize, const K: usize, const R: usize> {
    /// Pool row of tile `[k][block]` (fixed at construction), or [`UNCACHED`].
    slot: [[u8; BLOCKS]; K],
    /// Plane row each pool row holds in each block at the current clock (with [`HAS_EMPTY`]),
    /// or [`NOT_HELD`].
    held: [[u16; BLOCKS]; R],
    /// The tiles' heights: block b of a pool row holds its columns `b·W..(b + 1)·W`.
    pool: [[i16; N]; R],
    /// How many sampled tiles found no pool row at construction.
    uncached: u32,
}

impl<const N: usize, const K: usize, const R: usize> Tiles<N, K, R> {
    /// Columns per tile.
    pub(super) const WIDTH: usize = {
        let w = N.div_ceil(BLOCKS);
        if w < MIN_WIDTH { MIN_WIDTH } else { w }
    };

    const SIZES_OK: () = assert!(
        R >= 1 && R < UNCACHED as usize && K < HAS_EMPTY as usize,
        "Whirlpool tiles: 1 <= R < 255 pool rows, K < 32768 slices"
    );

    /// The pool rows of `map`'s tiles (output rows of `N` cells, in order), none held.
    pub(super) fn new(map: &[[U32; 2]]) -> Self {
        let () = Self::SIZES_OK;
        let rows = || map.chunks(N).enumerate().map(|(m, row)| (m.min(NO_ROOM as usize - 1) as u16, row));
        let taps_of = |&[c, kappa]: &[U32; 2]| taps::<N, K>(c.get(), kappa.get());
        // Each tile's last use.
        let mut last = [[UNUSED; BLOCKS]; K];
        for (m, row) in rows() {
            for t in row.iter().filter_map(taps_of) {
                for (k, b) in t.tiles(Self::WIDTH) {
                    if let Some(l) = last.get_mut(k).and_then(|l| l.get_mut(b)) {
                        *l = m;
                    }
                }
            }
        }
        // Greedy colouring in order of first use: a pool row is free in a block once the last
        // use of the tile it was given there has passed.
        let mut slot = [[UNCACHED; BLOCKS]; K];
        let mut busy_until = [[None::<u16>; BLOCKS]; R];
        let mut uncached = 0;
        for (m, row) in rows() {
            for t in row.iter().filter_map(taps_of) {
                for (k, b) in t.tiles(Self::WIDTH) {
                    let (Some(s), Some(l)) = (
                        slot.get_mut(k).and_then(|s| s.get_mut(b)),
                        last.get_mut(k).and_then(|l| l.get_mut(b)),
                    ) else {
                        continue;
                    };
                    if *s != UNCACHED || *l == NO_ROOM {
                        continue;
                    }
                    let free = busy_until.iter_mut().enumerate().find_map(|(r, until)| {
                        until.get_mut(b).filter(|u| u.is_none_or(|u| u < m)).map(|u| (r, u))
                    });
                    match free {
                        Some((r, until)) => {
                            *s = r as u8;
                            *until = Some(*l);
                        }
                        None => {
                            *l = NO_ROOM;
                            uncached += 1;
                        }
                    }
                }
            }
        }
        Tiles { slot, held: [[NOT_HELD; BLOCKS]; R], pool: [[0; N]; R], uncached }
    }

    /// Forgets every tile (a new clock).
    pub(super) fn clear(&mut self) {
        self.held = [[NOT_HELD; BLOCKS]; R];
    }

    /// How many tiles have no pool row (evaluated cell by cell).
    pub(super) fn uncached(&self) -> usize {
        self.uncached as usize
    }

    /// The four taps' heights of the cell at plane columns `i0`, `i0 + 1` and plane rows `k0`,
    /// the next (periodic), if both columns lie in one tile and both its tiles are held clean
    /// (the hot path: no tile is computed here).
    #[inline(always)]
    pub(super) fn held_taps(&self, i0: usize, k0: usize) -> Option<[i16; 4]> {
        let i1 = i0 + 1;
        if i1.is_multiple_of(Self::WIDTH) || i1 >= N {
            return None;
        }
        let block = i0 / Self::WIDTH;
        let k1 = if k0 + 1 >= K { 0 } else { k0 + 1 };
        let pair = |k: usize| -> Option<&[i16; N]> {
            let r = *self.slot.get(k)?.get(block)? as usize;
            if *self.held.get(r)?.get(block)? != k as u16 {
                return None;
            }
            self.pool.get(r)
        };
        let (row0, row1) = (pair(k0)?, pair(k1)?);
        Some([*row0.get(i0)?, *row0.get(i1)?, *row1.get(i0)?, *row1.get(i1)?])
    }

    /// The pool row holding tile `(k, block)` at the current clock, computing it with `fill`
    /// (its columns, the pool row to write them to; the count of empty windows, or `None` if
    /// it cannot) if it is not held; `None` if the tile has no pool row, an empty window or
    /// cannot be computed (the caller then evaluates its cells one by one).
    #[inline(always)]
    pub(super) fn clean_row(
        &mut self,
        k: usize,
        block: usize,
        fill: impl FnOnce(core::ops::Range<usize>, &mut [i16; N]) -> Option<u32>,
    ) -> Option<&[i16; N]> {
        let r = self.slot.get(k).and_then(|s| s.get(block)).copied().unwrap_or(UNCACHED) as usize;
        // An uncached tile's r is past the pool.
        let held = self.held.get(r).and_then(|h| h.get(block)).copied()?;
        if held != k as u16 {
            self.fill(k, block, r, fill)?;
        }
        self.pool.get(r)
    }

    /// [`clean_row`](Self::clean_row) for a tile not held clean: computes it into pool row `r`.
    #[inline(never)]
    fn fill(
        &mut self,
        k: usize,
        block: usize,
        r: usize,
        fill: impl FnOnce(core::ops::Range<usize>, &mut [i16; N]) -> Option<u32>,
    ) -> Option<()> {
        let held = self.held.get_mut(r).and_then(|h| h.get_mut(block))?;
        if *held == k as u16 | HAS_EMPTY {
            return None;
        }
        let columns = (block * Self::WIDTH).min(N)..((block + 1) * Self::WIDTH).min(N);
        let empty = fill(columns, self.pool.get_mut(r)?)?;
        *held = k as u16 | if empty > 0 { HAS_EMPTY } else { 0 };
        (empty == 0).then_some(())
    }
}

impl Taps {
    /// The tiles `(plane row, block)` this cell's taps read (a tile may repeat).
    #[inline(always)]
    pub(super) fn tiles(&self, width: usize) -> [(usize, usize); 4] {
        let (b0, b1) = (self.i0 / width, self.i1 / width);
        [(self.k0, b0), (self.k0, b1), (self.k1, b0), (self.k1, b1)]
    }
}
