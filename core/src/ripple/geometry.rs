//! The ripple's geometry: each direction's affine map from output to local cells, the local
//! rows an output row (or a column block of it) samples, the sampled columns of each local
//! row (see [`Ripple`](super::Ripple)).

use crate::blob::{Scene, ripple_scale};
use crate::fixed_point::Q16_ONE;

/// The affine map from doubled output coordinates to doubled local coordinates, Q16.16.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(super) struct LocalMap {
    pub(super) xx: i64,
    pub(super) xz: i64,
    pub(super) zx: i64,
    pub(super) zz: i64,
}

impl LocalMap {
    /// Local `(i, j)` in Q16.16 of the output cell with doubled offsets `u2 = 2n + 1 − N`,
    /// `v2 = 2m + 1 − M` from the centre.
    #[inline]
    pub(super) fn local_q16<const N: usize, const M: usize>(&self, u2: i64, v2: i64) -> (i64, i64) {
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
pub(super) fn split(q16: i64, len: usize) -> (usize, usize, i64) {
    if q16 < 0 {
        return (0, 0, 0);
    }
    let i0 = (q16 >> 16) as usize;
    if i0 + 1 >= len {
        return (len - 1, len - 1, 0);
    }
    (i0, i0 + 1, q16 & 0xFFFF)
}

/// The Q16.16 maps of every direction (entries past the scene's D stay zero).
pub(super) fn local_maps<const N: usize, const M: usize, const D: usize>(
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
pub(super) fn rows_of_cells<const N: usize, const M: usize>(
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
pub(super) fn block_bands<const N: usize, const M: usize>(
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
pub(super) fn fits_i32<const N: usize, const M: usize>(map: &LocalMap) -> bool {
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
pub(super) fn sampled_spans<const N: usize, const M: usize>(map: &LocalMap) -> [(u16, u16); M] {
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
pub(super) fn widest_band<const N: usize, const M: usize>(maps: &[LocalMap], blocks: usize) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blob::Scene;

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
