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

use crate::blob::{Blob, Scene};
use crate::error::{Found, SettingsError};
use crate::height_field::HeightField;
use crate::height_field::{RowOutOfRange, RowReport, Settings};
use crate::surge::Surge;

mod geometry;
mod sample;

use geometry::{LocalMap, block_bands, fits_i32, local_maps, sampled_spans, widest_band};
use sample::sample_direction;

/// A ring entry for a local cell whose window was empty (never a height: those are at most
/// 32767 in magnitude). It counts as the rest level in the mean.
const EMPTY: i16 = i16::MIN;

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
