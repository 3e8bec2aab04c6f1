//! Ripple (Algorithm 2b, eq. 8): D surging reconstructions on rotated local grids, averaged
//! (SPEC §7; the coordinates are in `docs/decisions.md`, "Ripple and whirlpool").
//!
//! Direction d is the [`Surge`] of the blob with its own noise table; its local
//! grid is the blob's N × M grid turned by θ_d about the domain centre. Output cell (n, m)
//! samples each local field bilinearly at
//!
//! ```text
//! 2i = s·cos θ·(2n + 1 − N) + s·sin θ·ρ·(2m + 1 − M) + (N − 1)
//! 2j = −s·sin θ/ρ·(2n + 1 − N) + s·cos θ·(2m + 1 − M) + (M − 1)
//! ```
//!
//! with the four coefficients in Q16.16 (rounded once, at construction), so per frame every
//! coordinate, weight and sum is an exact integer. The height is the mean of the D samples.
//!
//! # Streaming
//!
//! Local rows are reconstructed when an output row first needs them, into a ring of `R` rows
//! per direction, and reused by the following output rows: per frame each needed local row is
//! computed once, and the RAM is `D · R` local rows, not D fields. One output row needs the
//! band of local rows its rotated line crosses (about `s·|sin θ|·N/ρ + 2`: 29 at 128 × 128 and
//! ±15°); [`Ripple::new`] checks that R holds the widest band. Rows asked for in any order are
//! exact: the ring recomputes what it does not hold.

use fixed::types::U16F16;

use crate::blob::{Blob, Scene, ripple_scale};
use crate::error::{Found, SettingsError};
use crate::fixed_point::Q16_ONE;
use crate::height_field::HeightField;
use crate::height_field::{RowOutOfRange, RowReport, Settings};
use crate::surge::Surge;

/// A ring entry for a local cell whose window was empty (never a height: those are at most
/// 32767 in magnitude). It counts as the rest level in the mean.
const EMPTY: i16 = i16::MIN;

/// The affine map from doubled output coordinates to doubled local coordinates, Q16.16.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct LocalMap {
    xx: i64,
    xz: i64,
    zx: i64,
    zz: i64,
}

impl LocalMap {
    /// Local `(i, j)` in Q16.16 of the output cell with doubled offsets `u2 = 2n + 1 − N`,
    /// `v2 = 2m + 1 − M` from the centre.
    #[inline]
    fn local_q16<const N: usize, const M: usize>(&self, u2: i64, v2: i64) -> (i64, i64) {
        let i2 = self.xx * u2 + self.xz * v2 + ((N as i64 - 1) << 16);
        let j2 = self.zx * u2 + self.zz * v2 + ((M as i64 - 1) << 16);
        (i2 >> 1, j2 >> 1)
    }
}

/// The two neighbouring indices and the Q16 fraction towards the second, for a Q16.16
/// coordinate on `0..len`, clamped at the edges (an index past an edge takes the edge cell).
///
/// Everything below 0 clamps and 0 itself does not (it is row 0 with a zero fraction), so
/// two coordinates with the same integer part `q16 >> 16` always split alike: the sampler
/// refetches its rows only when that integer part changes.
#[inline]
fn split(q16: i64, len: usize) -> (usize, usize, i64) {
    if q16 < 0 {
        return (0, 0, 0);
    }
    let i0 = (q16 >> 16) as usize;
    if i0 + 1 >= len {
        return (len - 1, len - 1, 0);
    }
    (i0, i0 + 1, q16 & 0xFFFF)
}

/// The ripple animation for an `N × M` mesh, `K` slices, at most `D` directions and a ring of
/// `R` local rows per direction.
///
/// RAM: `size_of::<Ripple<N, M, K, D, R>>()`, about `D · (2 R N + 4 M + 8 N + 4 K + 0.5 KiB)`:
/// per direction the ring, the column spans, a surging animator (the README's memory table
/// gives it for the paper's sizes).
#[derive(Debug, Clone)]
pub struct Ripple<'a, const N: usize, const M: usize, const K: usize, const D: usize, const R: usize> {
    directions: [Surge<'a, N, M, K>; D],
    /// Directions in use (the blob's D, at most the capacity `D`).
    used: usize,
    maps: [LocalMap; D],
    ring: [[[i16; N]; R]; D],
    /// How many column blocks a ring slot is cut into (1 or 2; see [`Ripple::new`]): block b
    /// holds columns `b·W..(b + 1)·W`, `W = ⌈N / blocks⌉`, of its own local row.
    blocks: usize,
    /// Local row + 1 each ring slot's block holds; 0 for none (after `set_clock`).
    tags: [[[u16; 2]; R]; D],
    /// Whether a ring slot's block has an empty window (then its taps check for [`EMPTY`]).
    has_empty: [[[bool; 2]; R]; D],
    /// Per direction and local row, the columns `lo..hi` some output cell samples: the
    /// local grid's corners outside the rotated output domain (a third of it at ±15°) are
    /// never reconstructed.
    spans: [[(u16, u16); M]; D],
    /// Which cells of the row last computed had no particle in any sampled window (only
    /// written for a row with such cells: `any_empty` says whether it has).
    last_empty: [bool; N],
    /// Whether the row last computed had a cell with no particle in any sampled window.
    any_empty: bool,
}

impl<'a, const N: usize, const M: usize, const K: usize, const D: usize, const R: usize>
    Ripple<'a, N, M, K, D, R>
{
    /// Builds the ripple animator: checks the scene, the capacities D and R, and every
    /// direction's surging animator (sizes, settings, kernel).
    pub fn new(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        let scene = *blob.scene();
        let Scene::Ripple { directions, .. } = scene else {
            return Err(SettingsError::SceneMismatch { blob: scene.name(), animator: "ripple" });
        };
        let used = directions as usize;
        if used > D || D == 0 {
            return Err(SettingsError::CapacityTooSmall {
                what: "directions",
                needed: used as u32,
                capacity: D as u32,
            });
        }
        let first = Surge::with_noise_table(blob, settings, 0)?;
        let mut animators: [Surge<'a, N, M, K>; D] = core::array::from_fn(|_| first.clone());
        for (d, slot) in animators.iter_mut().enumerate().take(used).skip(1) {
            *slot = Surge::with_noise_table(blob, settings, d as u16)?;
        }
        let maps = local_maps::<N, M, D>(&scene, blob.fields().length_x, blob.fields().length_z);
        let in_use = maps.get(..used).unwrap_or(&[]);
        for map in in_use {
            if !fits_i32::<N, M>(map) {
                return Err(SettingsError::OutOfRange {
                    field: "angles",
                    found: Found::Int(used as i64),
                    allowed: "local coordinates within 2^29 cells (the cover condition keeps them on the grid)",
                });
            }
        }
        // Whole rows if the ring holds the widest band, else two column blocks per slot (each
        // block's band is about half as tall at ±15°).
        let Some(blocks) = [1, 2].into_iter().find(|&blocks| widest_band::<N, M>(in_use, blocks) <= R) else {
            return Err(SettingsError::CapacityTooSmall {
                what: "ring rows",
                needed: widest_band::<N, M>(in_use, 2) as u32,
                capacity: R as u32,
            });
        };
        let mut spans = [[(0u16, 0u16); M]; D];
        for (map, rows) in maps.iter().zip(spans.iter_mut()).take(used) {
            *rows = sampled_spans::<N, M>(map);
        }
        Ok(Ripple {
            spans,
            directions: animators,
            used,
            maps,
            ring: [[[0; N]; R]; D],
            blocks,
            tags: [[[0; 2]; R]; D],
            has_empty: [[[false; 2]; R]; D],
            last_empty: [false; N],
            any_empty: false,
        })
    }

    /// The surging animator of direction `d` (its lines and noise), if it is in use.
    pub fn direction(&self, d: usize) -> Option<&Surge<'a, N, M, K>> {
        self.directions.get(..self.used).and_then(|a| a.get(d))
    }

    /// Directions in use.
    pub fn direction_count(&self) -> usize {
        self.used
    }

    /// Ring rows one output row needs at most with whole rows per slot; with two column
    /// blocks per slot ([`block_band_rows`](Self::block_band_rows)) the ring may be smaller.
    pub fn band_rows(&self) -> usize {
        widest_band::<N, M>(self.maps.get(..self.used).unwrap_or(&[]), 1)
    }

    /// Ring rows one output row needs at most with two column blocks per ring slot: the
    /// smallest capacity R this blob plays with.
    pub fn block_band_rows(&self) -> usize {
        widest_band::<N, M>(self.maps.get(..self.used).unwrap_or(&[]), 2)
    }

    /// Column blocks per ring slot in use (1: whole rows; 2: the ring is smaller than the
    /// widest band of whole rows).
    pub fn ring_blocks(&self) -> usize {
        self.blocks
    }

    /// Makes sure direction `d`'s ring holds every local row output row `v2` samples, block
    /// by block.
    fn fill_band(&mut self, d: usize, v2: i64) {
        // d < used <= D, so every per-direction array has its entry.
        let map = self.maps.get(d).copied();
        debug_assert!(map.is_some(), "invariant broken: direction {d} is below D");
        let Some(map) = map else { return };
        let blocks = self.blocks;
        let parts = (
            self.directions.get_mut(d),
            self.ring.get_mut(d),
            self.tags.get_mut(d),
            self.has_empty.get_mut(d),
            self.spans.get(d),
        );
        debug_assert!(
            matches!(parts, (Some(_), Some(_), Some(_), Some(_), Some(_))),
            "invariant broken: direction {d} is below D"
        );
        let (Some(animator), Some(ring), Some(tags), Some(has_empty), Some(spans)) = parts else {
            return;
        };
        let width = N.div_ceil(blocks);
        for (block, band) in block_bands::<N, M>(&map, v2, blocks).into_iter().enumerate() {
            let Some((lo, hi)) = band else { continue };
            let columns = block * width..((block + 1) * width).min(N);
            for j in lo..=hi {
                let slot = j % R;
                let (Some(tag), Some(row), Some(empty)) = (
                    tags.get_mut(slot).and_then(|t| t.get_mut(block)),
                    ring.get_mut(slot),
                    has_empty.get_mut(slot).and_then(|e| e.get_mut(block)),
                ) else {
                    continue;
                };
                if *tag == j as u16 + 1 {
                    continue;
                }
                // The block's part of the row's sampled columns.
                let (lo, hi) = spans.get(j).map_or((0, 0), |&(lo, hi)| (lo as usize, hi as usize));
                let (lo, hi) = (lo.max(columns.start), hi.min(columns.end));
                let (lo, hi) = (lo.min(hi), hi);
                // j <= hi < M (`block_bands` clamps to the local rows).
                let report = animator.row_span(j, lo..hi, row);
                debug_assert!(report.is_ok(), "invariant broken: a band's rows are local rows");
                if let Ok(report) = report {
                    *empty = report.empty_cells > 0;
                    if *empty {
                        for (n, h) in row.iter_mut().enumerate().take(hi).skip(lo) {
                            if animator.last_row_empty(n) {
                                *h = EMPTY;
                            }
                        }
                    }
                    *tag = j as u16 + 1;
                }
            }
        }
    }
}

/// The Q16.16 maps of every direction (entries past the scene's D stay zero).
fn local_maps<const N: usize, const M: usize, const D: usize>(
    scene: &Scene,
    length_x: f64,
    length_z: f64,
) -> [LocalMap; D] {
    let angles = scene.angles_deg();
    let s = ripple_scale(angles, length_x, length_z);
    // ρ = Δz / Δx, the cell aspect (the same on the output and the local grids).
    let rho = (length_z / M as f64) / (length_x / N as f64);
    let q16 = |v: f64| libm::round(v * Q16_ONE as f64) as i64;
    let mut maps = [LocalMap::default(); D];
    for (map, &a) in maps.iter_mut().zip(angles) {
        let (sin, cos) = libm::sincos(a.to_radians());
        *map =
            LocalMap { xx: q16(s * cos), xz: q16(s * sin * rho), zx: q16(-s * sin / rho), zz: q16(s * cos) };
    }
    maps
}

/// The local rows `lo..=hi` the output cells `cells` of the row at doubled offset `v2`
/// sample (`None` for no cell): their line's extremes are at the first and last cell (the
/// coordinates are affine in n), and bilinear adds the row above.
fn rows_of_cells<const N: usize, const M: usize>(
    map: &LocalMap,
    v2: i64,
    cells: core::ops::Range<usize>,
) -> Option<(usize, usize)> {
    let last = cells.end.checked_sub(1).filter(|&last| last >= cells.start)?;
    let j_at = |n: usize| map.local_q16::<N, M>(2 * n as i64 + 1 - N as i64, v2).1;
    let (j_first, j_last) = (j_at(cells.start), j_at(last));
    let (lo, _, _) = split(j_first.min(j_last), M);
    let (_, hi, _) = split(j_first.max(j_last), M);
    Some((lo, hi))
}

/// Per column block of a ring slot (`blocks` of them, 1 or 2), the local rows the output row
/// at doubled offset `v2` samples there: the rows of the cells with a tap in the block's
/// columns (the cells with `i0 < W` for block 0 and `i1 >= W` for block 1, `W = ⌈N / 2⌉`; both
/// for a cell whose taps straddle the blocks). The tap columns grow with `i_q16`, which is
/// affine in n, so each block's cells are an interval found with one division, and its rows
/// follow from the interval's ends.
fn block_bands<const N: usize, const M: usize>(
    map: &LocalMap,
    v2: i64,
    blocks: usize,
) -> [Option<(usize, usize)>; 2] {
    if blocks < 2 {
        return [rows_of_cells::<N, M>(map, v2, 0..N), None];
    }
    let width = N.div_ceil(2);
    // i_q16(n) = (a + n·b) >> 1 (doubled start and step), and i_q16 >= t <=> a + n·b >= 2t.
    let a = map.xx * (1 - N as i64) + map.xz * v2 + ((N as i64 - 1) << 16);
    let b = 2 * map.xx;
    // The cells n in 0..N with i_q16(n) >= t, an interval.
    let at_least = |t: i64| -> core::ops::Range<usize> {
        let gap = 2 * t - a;
        let clamp = |n: i64| n.clamp(0, N as i64) as usize;
        if b > 0 {
            // n >= ceil(gap / b)
            clamp(-((-gap).div_euclid(b)))..N
        } else if b < 0 {
            // n <= floor(gap / b) (b < 0 turns the inequality)
            0..clamp(gap.div_euclid(b) + 1)
        } else if gap <= 0 {
            0..N
        } else {
            0..0
        }
    };
    // Block 1: i1 >= W, i.e. i_q16 >= (W − 1)·2^16. Block 0: i0 < W, i.e. not i_q16 >= W·2^16.
    let right = at_least(((width as i64) - 1) << 16);
    let beyond = at_least((width as i64) << 16);
    let left = if beyond.start == 0 { beyond.end..N } else { 0..beyond.start };
    [rows_of_cells::<N, M>(map, v2, left), rows_of_cells::<N, M>(map, v2, right)]
}

/// Whether every sample coordinate (doubled Q16.16) and step of `map` lies within ±2^30, so
/// that [`sample_direction`] may step them in `i32`: the corners of the output mesh bound the
/// affine coordinates.
fn fits_i32<const N: usize, const M: usize>(map: &LocalMap) -> bool {
    let limit = 1i64 << 30;
    let corners = [
        (1 - N as i64, 1 - M as i64),
        (N as i64 - 1, 1 - M as i64),
        (1 - N as i64, M as i64 - 1),
        (N as i64 - 1, M as i64 - 1),
    ];
    let doubled = |u2: i64, v2: i64| {
        (
            map.xx * u2 + map.xz * v2 + ((N as i64 - 1) << 16),
            map.zx * u2 + map.zz * v2 + ((M as i64 - 1) << 16),
        )
    };
    corners.into_iter().all(|(u2, v2)| {
        let (i2, j2) = doubled(u2, v2);
        i2.abs() < limit && j2.abs() < limit
    }) && (2 * map.xx).abs() < limit
        && (2 * map.zx).abs() < limit
}

/// Per local row, the columns `lo..hi` the output cells sample through `map` (with exactly
/// the coordinates and clamping of [`sample_direction`]); `(0, 0)` for rows none samples.
fn sampled_spans<const N: usize, const M: usize>(map: &LocalMap) -> [(u16, u16); M] {
    let mut spans = [(u16::MAX, 0u16); M];
    for m in 0..M {
        let v2 = 2 * m as i64 + 1 - M as i64;
        for n in 0..N {
            let (i_q16, j_q16) = map.local_q16::<N, M>(2 * n as i64 + 1 - N as i64, v2);
            let (i0, i1, _) = split(i_q16, N);
            let (j0, j1, _) = split(j_q16, M);
            for j in [j0, j1] {
                if let Some(span) = spans.get_mut(j) {
                    *span = (span.0.min(i0 as u16), span.1.max(i1 as u16 + 1));
                }
            }
        }
    }
    for span in spans.iter_mut() {
        if span.0 >= span.1 {
            *span = (0, 0);
        }
    }
    spans
}

/// The widest band of one ring block (`blocks` per slot) over all output rows and the given
/// directions.
fn widest_band<const N: usize, const M: usize>(maps: &[LocalMap], blocks: usize) -> usize {
    let mut widest = 0;
    for map in maps {
        for m in 0..M {
            for (lo, hi) in
                block_bands::<N, M>(map, 2 * m as i64 + 1 - M as i64, blocks).into_iter().flatten()
            {
                widest = widest.max(hi - lo + 1);
            }
        }
    }
    widest
}

/// An all-empty ring row: the fallback of a ring lookup that cannot miss.
struct EmptyRow<const N: usize>;

impl<const N: usize> EmptyRow<N> {
    const ROW: [i16; N] = [EMPTY; N];
}

/// One direction's bilinear samples of output row `v2` (Q32 weights): stored in `total` after
/// `bias` if `FIRST` (the first direction), else added; a cell none of whose taps had weight
/// and a non-empty local cell sets bit `bit` of its `missed` mask. Returns whether one did.
///
/// The local coordinates advance by a constant per column, so they are stepped, not
/// recomputed, in `i32` ([`Ripple::new`] checked that every sample coordinate and step fits).
/// The row is walked in runs of cells that sample the same pair of local rows, so a run finds
/// its two ring rows once (by their offset in the band: no division). A run whose two rows hold
/// no empty window and are not clamped at the grid's edge takes the branch-free four-tap sum
/// for its interior cells, in 32-bit products but for the last two: `a = h0 · (2^16 − f) + h1 ·
/// f` is exact in `i32` (between `h0 · 2^16` and `h1 · 2^16`; the wrapping steps give it), and
/// `a0 · (2^16 − fj) + a1 · fj` (below 2^47) is two multiply-accumulates into the cell's `i64`
/// total; other cells check each tap for [`EMPTY`] (which counts as the rest level). The same
/// integers as the definition in the module docs.
#[allow(clippy::too_many_arguments)]
fn sample_direction<const N: usize, const M: usize, const R: usize, const FIRST: bool>(
    map: &LocalMap,
    v2: i64,
    ring: &[[i16; N]; R],
    has_empty: &[[bool; 2]; R],
    total: &mut [i64; N],
    missed: &mut [u8; N],
    bit: u8,
    bias: i64,
) -> bool {
    let first = 1 - N as i64;
    // Doubled Q16.16 coordinates of the row's first cell and the steps, within ±2^30
    // (checked at construction: the cover condition keeps every sample near the grid).
    let narrow = |v: i64| v.clamp(-(1 << 30), 1 << 30) as i32;
    let mut i2 = narrow(map.xx * first + map.xz * v2 + ((N as i64 - 1) << 16));
    let mut j2 = narrow(map.zx * first + map.zz * v2 + ((M as i64 - 1) << 16));
    let (di, dj) = (narrow(2 * map.xx), narrow(2 * map.zx));
    const Q: i32 = Q16_ONE as i32;
    let empty_row = &EmptyRow::<N>::ROW;
    // The ring rows of every local row the output row samples (the union of its blocks'
    // bands: at most 2R rows), in row order, each with whether its slot is free of empty
    // windows (in every block, whichever rows they hold: the output row's cells only read
    // blocks that hold their rows). A run then finds its two rows by their offset in the
    // union, with no division.
    let (lo, hi) = rows_of_cells::<N, M>(map, v2, 0..N).unwrap_or((0, 0));
    let mut table: [[(&[i16; N], bool); R]; 2] = [[(empty_row, false); R]; 2];
    let table = table.as_flattened_mut();
    let mut slot = lo % R;
    for entry in table.iter_mut().take(hi + 1 - lo) {
        let clean = has_empty.get(slot).is_some_and(|&[a, b]| !(a | b));
        *entry = (ring.get(slot).unwrap_or(empty_row), clean);
        slot = if slot + 1 == R { 0 } else { slot + 1 };
    }
    let table = &*table;
    let mut cells = total.iter_mut().zip(missed.iter_mut());
    let mut any_missed = false;
    while cells.len() > 0 {
        // The run's local rows j0 and j0 + 1, if neither is clamped at the grid's edge; the
        // run ends where the cells' local row (j2 >> 17) changes.
        let (j_q16, row) = (j2 >> 1, j2 >> 17);
        let inside = j_q16 >= 0 && (row as usize) + 1 < M;
        let at = (row as usize).wrapping_sub(lo);
        let pair = if inside { table.get(at).zip(table.get(at.wrapping_add(1))) } else { None };
        if let Some((&(r0, true), &(r1, true))) = pair {
            for (t, m) in cells.by_ref() {
                let (i_q16, fj) = (i2 >> 1, (j2 >> 1) & 0xFFFF);
                i2 = i2.wrapping_add(di);
                j2 = j2.wrapping_add(dj);
                // Interior columns (0 <= i <= N − 2): the two taps of each row are adjacent.
                let i = (i_q16 >> 16) as usize;
                let pair =
                    |row: &[i16; N]| row.get(i..i.wrapping_add(2)).and_then(|p| <[i16; 2]>::try_from(p).ok());
                if let (Some([h00, h01]), Some([h10, h11])) = (pair(r0), pair(r1)) {
                    let fi = i_q16 & 0xFFFF;
                    let a0 = (h00 as i32).wrapping_mul(Q - fi).wrapping_add((h01 as i32).wrapping_mul(fi));
                    let a1 = (h10 as i32).wrapping_mul(Q - fi).wrapping_add((h11 as i32).wrapping_mul(fi));
                    let v = a0 as i64 * (Q - fj) as i64 + a1 as i64 * fj as i64;
                    *t = if FIRST { bias + v } else { *t + v };
                } else {
                    any_missed |= edge_cell::<N, FIRST>(i_q16, fj, r0, r1, t, m, bit, bias);
                }
                if j2 >> 17 != row {
                    break;
                }
            }
        } else {
            // Clamped rows (then both taps of a column come from the edge row, which weighs
            // alone) or empty windows: tap by tap.
            let (j0, j1, _) = split(j_q16 as i64, M);
            let fj_mask = if j0 == j1 { 0 } else { 0xFFFF };
            let (r0, r1) = (ring.get(j0 % R).unwrap_or(empty_row), ring.get(j1 % R).unwrap_or(empty_row));
            for (t, m) in cells.by_ref() {
                let (i_q16, fj) = (i2 >> 1, (j2 >> 1) & fj_mask);
                i2 = i2.wrapping_add(di);
                j2 = j2.wrapping_add(dj);
                any_missed |= edge_cell::<N, FIRST>(i_q16, fj, r0, r1, t, m, bit, bias);
                if j2 >> 17 != row {
                    break;
                }
            }
        }
    }
    any_missed
}

/// One cell of [`sample_direction`] tap by tap: the column split with its clamping, a tap of
/// weight 0 or an [`EMPTY`] local cell left out; `bit` set in `missed` (and `true` returned) if
/// no tap is left.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn edge_cell<const N: usize, const FIRST: bool>(
    i_q16: i32,
    fj: i32,
    r0: &[i16; N],
    r1: &[i16; N],
    t: &mut i64,
    missed: &mut u8,
    bit: u8,
    bias: i64,
) -> bool {
    let (i0, i1, fi) = split(i_q16 as i64, N);
    let (fj, q) = (fj as i64, Q16_ONE as i64);
    let tap = |row: &[i16; N], i: usize| row.get(i).copied().unwrap_or(EMPTY);
    let taps = [
        (tap(r0, i0), (q - fi) * (q - fj)),
        (tap(r0, i1), fi * (q - fj)),
        (tap(r1, i0), (q - fi) * fj),
        (tap(r1, i1), fi * fj),
    ];
    let mut sum = if FIRST { bias } else { *t };
    let mut any = false;
    for (h, w) in taps {
        if w != 0 && h != EMPTY {
            sum += w * h as i64;
            any = true;
        }
    }
    *t = sum;
    if !any {
        *missed |= bit;
    }
    !any
}

impl<const N: usize, const M: usize, const K: usize, const D: usize, const R: usize> HeightField<N>
    for Ripple<'_, N, M, K, D, R>
{
    fn rows(&self) -> usize {
        M
    }

    fn set_clock(&mut self, tau: U16F16) {
        for animator in self.directions.iter_mut().take(self.used) {
            animator.set_clock(tau);
        }
        self.tags = [[[0; 2]; R]; D];
    }

    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        for animator in self.directions.iter_mut().take(self.used) {
            animator.set_settings(settings)?;
        }
        self.tags = [[[0; 2]; R]; D];
        Ok(())
    }

    fn settings(&self) -> Settings {
        self.directions.first().map_or(
            Settings {
                fluctuation: Default::default(),
                speed: Default::default(),
                policy: Default::default(),
            },
            |a| a.settings(),
        )
    }

    /// Output row `m`: for each direction the band of local rows (computed if the ring lacks
    /// them), then per cell the bilinear samples and their rounded mean (ties up).
    fn row(&mut self, m: usize, heights: &mut [i16; N]) -> Result<RowReport, RowOutOfRange> {
        if m >= M {
            return Err(RowOutOfRange { row: m as u32, rows: M as u32 });
        }
        let v2 = 2 * m as i64 + 1 - M as i64;
        for d in 0..self.used {
            self.fill_band(d, v2);
        }
        // Per cell, the sum over directions of the Q32-weighted samples, and the directions
        // none of whose samples had weight and a non-empty local cell (all of them: an empty
        // cell).
        let mut total = [0i64; N];
        let mut missed = [0u8; N];
        let used = self.used.max(1) as i32;
        // floor((t + D·2^31) / (D·2^32)) = floor(floor((t + D·2^31) / 2^32) / D) (nested
        // floors): the biased total's high word (|t| < D·2^47, so it fits 19 bits), then one
        // shift when D is a power of two (the paper's 2), else a division by D.
        let bias = (used as i64) << 31;
        let mut any_missed = false;
        let rings = self.ring.iter().zip(&self.has_empty);
        for (d, (map, (ring, has_empty))) in self.maps.iter().zip(rings).take(self.used).enumerate() {
            let (bit, t, m) = (1u8 << (d & 7), &mut total, &mut missed);
            any_missed |= if d == 0 {
                sample_direction::<N, M, R, true>(map, v2, ring, has_empty, t, m, bit, bias)
            } else {
                sample_direction::<N, M, R, false>(map, v2, ring, has_empty, t, m, bit, bias)
            };
        }
        let pow2 = used.count_ones() == 1;
        let (shift, divisor) = if pow2 { (used.trailing_zeros(), 1) } else { (0, used) };
        let mean = |t: i64| {
            let high = (t >> 32) as i32;
            let mean = if divisor == 1 { high >> shift } else { high.div_euclid(divisor) };
            // Clamped to ±32767: saturated to 16 bits, then −32768 (0x8000) raised by its low bit.
            let saturated = mean.clamp(i16::MIN as i32, i16::MAX as i32) as i16;
            saturated | (saturated == i16::MIN) as i16
        };
        // A cell is empty when every direction missed it: only possible if one missed some.
        let all_missed = (1u16 << self.used.min(8)).wrapping_sub(1) as u8;
        let mut report = RowReport::default();
        self.any_empty = false;
        if any_missed {
            let cells = heights.iter_mut().zip(self.last_empty.iter_mut());
            for ((h, empty), (&t, &m)) in cells.zip(total.iter().zip(&missed)) {
                let f = m != all_missed;
                *h = if f { mean(t) } else { 0 };
                *empty = !f;
                report.empty_cells += !f as u32;
            }
            self.any_empty = report.empty_cells > 0;
        } else {
            for (h, &t) in heights.iter_mut().zip(&total) {
                *h = mean(t);
            }
        }
        Ok(report)
    }

    fn last_row_empty(&self, n: usize) -> bool {
        self.any_empty && self.last_empty.get(n).copied().unwrap_or(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_clamps_at_both_edges_and_keeps_the_fraction_inside() {
        assert_eq!(split(-5, 8), (0, 0, 0));
        assert_eq!(split(0, 8), (0, 1, 0));
        assert_eq!(split(0, 1), (0, 0, 0));
        assert_eq!(split(3 << 16, 8), (3, 4, 0));
        assert_eq!(split((3 << 16) + 0x8000, 8), (3, 4, 0x8000));
        assert_eq!(split(7 << 16, 8), (7, 7, 0));
        assert_eq!(split(9 << 16, 8), (7, 7, 0));
    }

    #[test]
    fn axis_angles_map_cell_centres_onto_cell_centres() {
        let scene =
            |a: f64| Scene::Ripple { directions: 1, angles_deg: [a, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0] };
        let [zero] = local_maps::<8, 8, 1>(&scene(0.0), 1.0, 1.0);
        let [quarter] = local_maps::<8, 8, 1>(&scene(90.0), 1.0, 1.0);
        for n in 0..8i64 {
            for m in 0..8i64 {
                let (u2, v2) = (2 * n + 1 - 8, 2 * m + 1 - 8);
                assert_eq!(zero.local_q16::<8, 8>(u2, v2), (n << 16, m << 16));
                assert_eq!(quarter.local_q16::<8, 8>(u2, v2), (m << 16, (7 - n) << 16));
            }
        }
        // An unrotated grid needs its own row and the one above (clamped at the top).
        assert_eq!(widest_band::<8, 8>(&[zero], 1), 2);
        assert_eq!(widest_band::<8, 8>(&[quarter], 1), 8);
    }
}
