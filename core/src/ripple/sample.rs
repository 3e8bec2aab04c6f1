//! The ripple's resampling: one direction's bilinear samples of an output row from its ring of
//! local rows (see [`Ripple`](super::Ripple)).

use crate::fixed_point::Q16_ONE;

use super::EMPTY;
use super::geometry::{LocalMap, rows_of_cells, split};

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
pub(super) fn sample_direction<const N: usize, const M: usize, const R: usize, const FIRST: bool>(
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
