//! Whirlpool: log-spiral slices `r = a e^{bt}` (SPEC §7; the coordinates are in
//! `docs/decisions.md`, "Ripple and whirlpool").
//!
//! The surging reconstruction runs in the (x, κ) parameter plane: N columns and K rows, row r
//! on real slice r (an [`Animator`] with `M = K`). Each output cell then reads its parameter
//! point `(c, κ)` from the blob's per-cell map (baked on the host, where `ln` and `atan2` are
//! at hand) and interpolates the plane bilinearly, periodic in κ. Per frame everything is
//! integer: the map is Q16.16, the weights Q16 × Q16, one rounded shift per cell. Cells
//! outside the annulus are at the rest level.
//!
//! RAM: the plane is reconstructed whole at [`HeightField::set_clock`] into `[[i16; N]; K]`
//! (32 KiB at 128 × 128): every output row crosses every κ, so no band of plane rows serves
//! a row of output. The map stays in the blob (flash).

use fixed::types::U16F16;

use crate::animator::{Animator, RowOutOfRange, RowReport, Settings};
use crate::blob::{Blob, OUTSIDE_ANNULUS, Scene};
use crate::error::SettingsError;
use crate::fixed_point::Q16_ONE;
use crate::height_field::HeightField;

/// A plane cell whose window was empty (heights are at most 32767 in magnitude).
const EMPTY: i16 = i16::MIN;

/// The whirlpool animation for an `N × M` output mesh and `K` spiral slices.
#[derive(Debug, Clone)]
pub struct Whirlpool<'a, const N: usize, const M: usize, const K: usize> {
    plane_animator: Animator<'a, N, K, K>,
    /// The parameter plane at the current clock, `EMPTY` where its window was empty.
    plane: [[i16; N]; K],
    /// Which cells of the row last computed sampled only empty plane cells.
    last_empty: [bool; N],
}

impl<'a, const N: usize, const M: usize, const K: usize> Whirlpool<'a, N, M, K> {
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
        Ok(Whirlpool {
            plane_animator: Animator::with_noise_table(blob, settings, 0)?,
            plane: [[0; N]; K],
            last_empty: [false; N],
        })
    }

    /// The parameter plane's surging animator (its lines and noise).
    pub fn plane_animator(&self) -> &Animator<'a, N, K, K> {
        &self.plane_animator
    }
}

/// Bilinear weights and indices along the plane's columns (clamped) for a Q16.16 coordinate.
#[inline]
fn column_pair<const N: usize>(c: u32) -> (usize, usize, i64) {
    let i0 = (c >> 16) as usize;
    if i0 + 1 >= N { (N - 1, N - 1, 0) } else { (i0, i0 + 1, (c & 0xFFFF) as i64) }
}

impl<const N: usize, const M: usize, const K: usize> HeightField<N> for Whirlpool<'_, N, M, K> {
    fn rows(&self) -> usize {
        M
    }

    /// Slice sampling, then the whole parameter plane (the frame's cost is here).
    fn set_clock(&mut self, tau: U16F16) {
        self.plane_animator.set_clock(tau);
        for (r, row) in self.plane.iter_mut().enumerate() {
            if self.plane_animator.row(r, row).is_ok() {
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
        let blob = *self.plane_animator.blob();
        let map = blob.whirlpool_map();
        let entries = map.get(2 * m * N..2 * (m + 1) * N).unwrap_or(&[]);
        let (entries, _) = entries.as_chunks::<2>();
        let mut report = RowReport::default();
        for (n, (h, empty)) in heights.iter_mut().zip(self.last_empty.iter_mut()).enumerate() {
            let Some([c, kappa]) = entries.get(n) else {
                *h = 0;
                continue;
            };
            let (c, kappa) = (c.get(), kappa.get());
            *empty = false;
            if c == OUTSIDE_ANNULUS {
                *h = 0;
                continue;
            }
            let (i0, i1, fi) = column_pair::<N>(c);
            let k0 = (kappa >> 16) as usize % K;
            let k1 = (k0 + 1) % K;
            let fk = (kappa & 0xFFFF) as i64;
            let mut total = 0i64;
            let mut filled = false;
            for (k, wk) in [(k0, Q16_ONE as i64 - fk), (k1, fk)] {
                let Some(row) = self.plane.get(k) else { continue };
                for (i, wi) in [(i0, Q16_ONE as i64 - fi), (i1, fi)] {
                    let w = wi * wk;
                    match row.get(i) {
                        Some(&v) if w != 0 && v != EMPTY => {
                            filled = true;
                            total += w * v as i64;
                        }
                        _ => {}
                    }
                }
            }
            // Weights sum to 2^32: one rounded shift (ties up).
            *h = ((total + (1 << 31)) >> 32).clamp(-32767, 32767) as i16;
            if !filled {
                *h = 0;
                *empty = true;
                report.empty_cells += 1;
            }
        }
        Ok(report)
    }

    fn last_row_empty(&self, n: usize) -> bool {
        self.last_empty.get(n).copied().unwrap_or(false)
    }
}
