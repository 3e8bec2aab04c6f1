//! Ripple (Algorithm 2b, eq. 8): D surging reconstructions on rotated local grids, averaged
//! (SPEC §7; the coordinates are in `docs/decisions.md`, "Ripple and whirlpool").
//!
//! Direction d is the surging [`Animator`] of the blob with its own noise table; its local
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

use crate::animator::{Animator, RowOutOfRange, RowReport, Settings};
use crate::blob::{Blob, Scene, ripple_scale};
use crate::error::SettingsError;
use crate::fixed_point::Q16_ONE;
use crate::height_field::HeightField;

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
#[inline]
fn split(q16: i64, len: usize) -> (usize, usize, i64) {
    if q16 <= 0 {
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
/// RAM: `size_of::<Ripple<N, M, K, D, R>>()`, about `D · (2 R N + 12 N + 4 K + 0.5 KiB)`
/// (the README's memory table gives it for the paper's sizes).
#[derive(Debug, Clone)]
pub struct Ripple<'a, const N: usize, const M: usize, const K: usize, const D: usize, const R: usize> {
    directions: [Animator<'a, N, M, K>; D],
    /// Directions in use (the blob's D, at most the capacity `D`).
    used: usize,
    maps: [LocalMap; D],
    ring: [[[i16; N]; R]; D],
    /// Local row + 1 each ring slot holds; 0 for none (after `set_clock`).
    tags: [[u16; R]; D],
    /// Whether a ring slot's row has an empty window (then its taps check for [`EMPTY`]).
    has_empty: [[bool; R]; D],
    /// Which cells of the row last computed had no particle in any sampled window.
    last_empty: [bool; N],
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
        let first = Animator::with_noise_table(blob, settings, 0)?;
        let mut animators: [Animator<'a, N, M, K>; D] = core::array::from_fn(|_| first.clone());
        for (d, slot) in animators.iter_mut().enumerate().take(used).skip(1) {
            *slot = Animator::with_noise_table(blob, settings, d as u16)?;
        }
        let maps = local_maps::<N, M, D>(&scene, blob.fields().length_x, blob.fields().length_z);
        let needed = widest_band::<N, M>(maps.get(..used).unwrap_or(&[]));
        if needed > R {
            return Err(SettingsError::CapacityTooSmall {
                what: "ring rows",
                needed: needed as u32,
                capacity: R as u32,
            });
        }
        Ok(Ripple {
            directions: animators,
            used,
            maps,
            ring: [[[0; N]; R]; D],
            tags: [[0; R]; D],
            has_empty: [[false; R]; D],
            last_empty: [false; N],
        })
    }

    /// The surging animator of direction `d` (its lines and noise), if it is in use.
    pub fn direction(&self, d: usize) -> Option<&Animator<'a, N, M, K>> {
        self.directions.get(..self.used).and_then(|a| a.get(d))
    }

    /// Directions in use.
    pub fn direction_count(&self) -> usize {
        self.used
    }

    /// Ring rows one output row needs at most (the capacity R must hold them).
    pub fn band_rows(&self) -> usize {
        widest_band::<N, M>(self.maps.get(..self.used).unwrap_or(&[]))
    }

    /// Makes sure direction `d`'s ring holds every local row output row `v2` samples.
    fn fill_band(&mut self, d: usize, v2: i64) {
        let Some(map) = self.maps.get(d).copied() else { return };
        let (lo, hi) = band::<N, M>(&map, v2);
        let (Some(animator), Some(ring), Some(tags), Some(has_empty)) = (
            self.directions.get_mut(d),
            self.ring.get_mut(d),
            self.tags.get_mut(d),
            self.has_empty.get_mut(d),
        ) else {
            return;
        };
        for j in lo..=hi {
            let slot = j % R;
            let (Some(tag), Some(row), Some(empty)) =
                (tags.get_mut(slot), ring.get_mut(slot), has_empty.get_mut(slot))
            else {
                continue;
            };
            if *tag == j as u16 + 1 {
                continue;
            }
            if let Ok(report) = animator.row(j, row) {
                *empty = report.empty_cells > 0;
                if *empty {
                    for (n, h) in row.iter_mut().enumerate() {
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

/// The local rows `lo..=hi` the output row at doubled offset `v2` samples: its line's
/// extremes are at the first and last column, and bilinear adds the row above.
fn band<const N: usize, const M: usize>(map: &LocalMap, v2: i64) -> (usize, usize) {
    let (_, j_first) = map.local_q16::<N, M>(1 - N as i64, v2);
    let (_, j_last) = map.local_q16::<N, M>(N as i64 - 1, v2);
    let (lo, _, _) = split(j_first.min(j_last), M);
    let (_, hi, _) = split(j_first.max(j_last), M);
    (lo, hi)
}

/// The widest band over all output rows and the given directions.
fn widest_band<const N: usize, const M: usize>(maps: &[LocalMap]) -> usize {
    let mut widest = 0;
    for map in maps {
        for m in 0..M {
            let (lo, hi) = band::<N, M>(map, 2 * m as i64 + 1 - M as i64);
            widest = widest.max(hi - lo + 1);
        }
    }
    widest
}

/// Adds one direction's bilinear samples of output row `v2` to `total` (Q32 weights).
///
/// The local coordinates advance by a constant per column, so they are stepped, not
/// recomputed. A cell whose two ring rows hold no empty window takes the branch-free
/// four-tap sum; otherwise each tap checks for [`EMPTY`] (which counts as the rest level).
fn sample_direction<const N: usize, const M: usize, const R: usize>(
    map: &LocalMap,
    v2: i64,
    ring: &[[i16; N]; R],
    has_empty: &[bool; R],
    total: &mut [i64; N],
    filled: &mut [bool; N],
) {
    let q = Q16_ONE as i64;
    let first = 1 - N as i64;
    let mut i2 = map.xx * first + map.xz * v2 + ((N as i64 - 1) << 16);
    let mut j2 = map.zx * first + map.zz * v2 + ((M as i64 - 1) << 16);
    let (di, dj) = (2 * map.xx, 2 * map.zx);
    for (t, f) in total.iter_mut().zip(filled.iter_mut()) {
        let (i0, i1, fi) = split(i2 >> 1, N);
        let (j0, j1, fj) = split(j2 >> 1, M);
        i2 += di;
        j2 += dj;
        let (s0, s1) = (j0 % R, j1 % R);
        let (Some(r0), Some(r1)) = (ring.get(s0), ring.get(s1)) else { continue };
        let clean =
            !has_empty.get(s0).copied().unwrap_or(true) && !has_empty.get(s1).copied().unwrap_or(true);
        let tap = |row: &[i16; N], i: usize| row.get(i).copied().unwrap_or(EMPTY);
        let (h00, h01, h10, h11) = (tap(r0, i0), tap(r0, i1), tap(r1, i0), tap(r1, i1));
        if clean {
            let a0 = h00 as i64 * (q - fi) + h01 as i64 * fi;
            let a1 = h10 as i64 * (q - fi) + h11 as i64 * fi;
            *t += a0 * (q - fj) + a1 * fj;
            *f = true;
            continue;
        }
        for (h, w) in [(h00, (q - fi) * (q - fj)), (h01, fi * (q - fj)), (h10, (q - fi) * fj), (h11, fi * fj)]
        {
            if w != 0 && h != EMPTY {
                *t += w * h as i64;
                *f = true;
            }
        }
    }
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
        self.tags = [[0; R]; D];
    }

    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        for animator in self.directions.iter_mut().take(self.used) {
            animator.set_settings(settings)?;
        }
        self.tags = [[0; R]; D];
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
        // Per cell, the sum over directions of the Q32-weighted samples, and whether any
        // sample with a non-zero weight came from a non-empty local cell.
        let mut total = [0i64; N];
        let mut filled = [false; N];
        let rings = self.ring.iter().zip(&self.has_empty);
        for (map, (ring, has_empty)) in self.maps.iter().zip(rings).take(self.used) {
            sample_direction::<N, M, R>(map, v2, ring, has_empty, &mut total, &mut filled);
        }
        let mut report = RowReport::default();
        let used = self.used.max(1) as i64;
        let cells = heights.iter_mut().zip(self.last_empty.iter_mut());
        for ((h, empty), (&t, &f)) in cells.zip(total.iter().zip(&filled)) {
            // floor((t + D·2^31) / (D·2^32)) as two floors: the shift, then a small division.
            *h = if f { ((t + (used << 31)) >> 32).div_euclid(used).clamp(-32767, 32767) as i16 } else { 0 };
            *empty = !f;
            report.empty_cells += !f as u32;
        }
        Ok(report)
    }

    fn last_row_empty(&self, n: usize) -> bool {
        self.last_empty.get(n).copied().unwrap_or(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_clamps_at_both_edges_and_keeps_the_fraction_inside() {
        assert_eq!(split(-5, 8), (0, 0, 0));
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
        assert_eq!(widest_band::<8, 8>(&[zero]), 2);
        assert_eq!(widest_band::<8, 8>(&[quarter]), 8);
    }
}
