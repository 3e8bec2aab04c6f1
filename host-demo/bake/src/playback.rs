//! Host playback of a blob through the no_std core, for any supported mesh size.
//!
//! The core's [`Surge`] takes N, M and K as const generics (a device is built for one
//! scene). The host CLI reads blobs of any size, so this module instantiates the animator for
//! a fixed list of sizes and dispatches at run time; other sizes get a clear error.

use std::fmt;

use waveslice_core::blob::Scene;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::query::QueryError;
use waveslice_core::{Blob, HeightField, PlacedSplash, Ripple, Settings, SettingsError, Surge, Whirlpool};

/// A played height field in height quanta, row-major `rows × columns`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuantaField {
    /// N.
    pub columns: usize,
    /// M.
    pub rows: usize,
    /// Heights in quanta from the rest level.
    pub quanta: Vec<i16>,
    /// Cells with an empty window.
    pub empty_cells: u32,
    /// Which cells had an empty window (row-major, like `quanta`).
    pub empty: Vec<bool>,
}

impl QuantaField {
    /// Heights in metres (absolute y); empty cells are at the rest level (SPEC §6).
    pub fn metres(&self, rest_level: f64, quantum: f64) -> Vec<f64> {
        self.quanta.iter().map(|&q| rest_level + q as f64 * quantum).collect()
    }

    /// Heights in metres for display: an empty cell takes the linear interpolation of the
    /// nearest non-empty cells of its row (or the nearer one at a row end; the rest level if
    /// the whole row is empty). The core's answer for an empty window is the rest level, which
    /// shows as a dimple when the surface is far from it; this fill is a rendering choice only
    /// (`docs/decisions.md`), never used for the numbers `heights` writes.
    pub fn metres_filled(&self, rest_level: f64, quantum: f64) -> Vec<f64> {
        let mut metres = self.metres(rest_level, quantum);
        for (row, mask) in metres.chunks_exact_mut(self.columns).zip(self.empty.chunks_exact(self.columns)) {
            let known: Vec<usize> = (0..row.len()).filter(|&n| !mask[n]).collect();
            if known.is_empty() || known.len() == row.len() {
                continue;
            }
            for n in (0..row.len()).filter(|&n| mask[n]) {
                let right = known.partition_point(|&k| k < n);
                row[n] = match (right.checked_sub(1).map(|i| known[i]), known.get(right)) {
                    (Some(l), Some(&r)) => row[l] + (row[r] - row[l]) * (n - l) as f64 / (r - l) as f64,
                    (Some(l), None) => row[l],
                    (None, Some(&r)) => row[r],
                    (None, None) => rest_level,
                };
            }
        }
        metres
    }
}

/// What the host needs of an animator, whatever its const sizes.
pub trait Player {
    /// Slice sampling at clock τ (noise rows).
    fn set_clock(&mut self, tau: U16F16);
    /// The whole field at the current clock.
    fn field(&mut self) -> QuantaField;
    /// The frame of every slice line (doubled index, 2K − 1 lines).
    fn line_frames(&self) -> Vec<u16>;
    /// Splash particles of every real slice.
    fn splashes(&self) -> Vec<PlacedSplash>;
    /// `size_of` the animator: its RAM.
    fn ram_bytes(&self) -> usize;
    /// Fractional bits of the z weights.
    fn z_weight_bits(&self) -> u32;
    /// Replace F, A, policy.
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError>;
    /// The height at a point, Q16.16 cells (the core's `HeightField::height_at`).
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError>;
}

/// What the host asks of each scene's animator beyond the core's [`HeightField`].
trait SceneExtras {
    /// The frame of every slice line of the first (or only) surging reconstruction.
    fn line_frames(&self) -> Vec<u16>;
    /// Splash particles placed at their slices (the surge only; see `docs/decisions.md`).
    fn splashes(&self) -> Vec<PlacedSplash>;
    /// Fractional bits of the z weights.
    fn z_weight_bits(&self) -> u32;
}

fn lines_of<const N: usize, const M: usize, const K: usize>(a: &Surge<'_, N, M, K>) -> Vec<u16> {
    (0..2 * K - 1).filter_map(|j| a.line_frame(j)).collect()
}

impl<const N: usize, const M: usize, const K: usize> SceneExtras for Surge<'_, N, M, K> {
    fn line_frames(&self) -> Vec<u16> {
        lines_of(self)
    }
    fn splashes(&self) -> Vec<PlacedSplash> {
        (0..K as u16).flat_map(|k| self.slice_splashes(k).collect::<Vec<_>>()).collect()
    }
    fn z_weight_bits(&self) -> u32 {
        Surge::z_weight_bits(self)
    }
}

impl<const N: usize, const M: usize, const K: usize, const D: usize, const R: usize> SceneExtras
    for Ripple<'_, N, M, K, D, R>
{
    fn line_frames(&self) -> Vec<u16> {
        self.direction(0).map(lines_of).unwrap_or_default()
    }
    fn splashes(&self) -> Vec<PlacedSplash> {
        Vec::new()
    }
    fn z_weight_bits(&self) -> u32 {
        self.direction(0).map_or(0, |a| a.z_weight_bits())
    }
}

impl<const N: usize, const M: usize, const K: usize> SceneExtras for Whirlpool<'_, N, M, K> {
    fn line_frames(&self) -> Vec<u16> {
        lines_of(self.plane_animator())
    }
    fn splashes(&self) -> Vec<PlacedSplash> {
        Vec::new()
    }
    fn z_weight_bits(&self) -> u32 {
        self.plane_animator().z_weight_bits()
    }
}

/// One of the core's animators at a compiled size, boxed because its arrays are large;
/// [`player`] picks the scene and size that match a blob.
struct Sized<const N: usize, H>(Box<H>);

impl<const N: usize, H: HeightField<N> + SceneExtras> Player for Sized<N, H> {
    fn set_clock(&mut self, tau: U16F16) {
        self.0.set_clock(tau);
    }
    fn field(&mut self) -> QuantaField {
        let rows = self.0.rows();
        let mut quanta = vec![0i16; N * rows];
        let mut empty = vec![false; N * rows];
        let mut empty_cells = 0;
        for (m, (chunk, mask)) in quanta.chunks_exact_mut(N).zip(empty.chunks_exact_mut(N)).enumerate() {
            let row: &mut [i16; N] = chunk.try_into().expect("chunks_exact gives N entries");
            empty_cells += self.0.row(m, row).map(|r| r.empty_cells).unwrap_or(0);
            for (n, e) in mask.iter_mut().enumerate() {
                *e = self.0.last_row_empty(n);
            }
        }
        QuantaField { columns: N, rows, quanta, empty_cells, empty }
    }
    fn line_frames(&self) -> Vec<u16> {
        self.0.line_frames()
    }
    fn splashes(&self) -> Vec<PlacedSplash> {
        self.0.splashes()
    }
    fn ram_bytes(&self) -> usize {
        std::mem::size_of::<H>()
    }
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        self.0.set_settings(settings)
    }
    fn z_weight_bits(&self) -> u32 {
        self.0.z_weight_bits()
    }
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        self.0.height_at(x_q16, z_q16)
    }
}

/// Ring rows of the host's ripple animators for an N-column square mesh: the band of the
/// paper's ±15° (`0.211 N + 2` rows) with a margin. Blobs whose angles need a wider band, or
/// more than two directions, play on a variant with 8 directions and a ring of M rows.
pub const fn ripple_ring_rows(n: usize) -> usize {
    n / 4 + 4
}

/// A boxed player for `blob`'s scene at the compiled size `N × M × K`.
fn scene_player<'a, const N: usize, const M: usize, const K: usize, const R: usize>(
    blob: Blob<&'a [u8]>,
    settings: Settings,
) -> Result<Box<dyn Player + 'a>, PlayError> {
    let boxed = |e: SettingsError| PlayError::Settings(e);
    Ok(match blob.scene() {
        Scene::Surge => {
            Box::new(Sized::<N, _>(Box::new(Surge::<N, M, K>::new(blob, settings).map_err(boxed)?)))
        }
        Scene::Ripple { .. } => match Ripple::<N, M, K, 2, R>::new(blob, settings) {
            Ok(r) => Box::new(Sized::<N, _>(Box::new(r))),
            Err(SettingsError::CapacityTooSmall { .. }) => Box::new(Sized::<N, _>(Box::new(
                Ripple::<N, M, K, 8, M>::new(blob, settings).map_err(boxed)?,
            ))),
            Err(e) => return Err(boxed(e)),
        },
        Scene::Whirlpool { .. } => {
            Box::new(Sized::<N, _>(Box::new(Whirlpool::<N, M, K>::new(blob, settings).map_err(boxed)?)))
        }
    })
}

/// Why a blob cannot be played on the host.
#[derive(Debug, Clone, PartialEq)]
pub enum PlayError {
    /// No instantiation for this size.
    UnsupportedSize {
        /// N, M, K of the blob.
        size: (u16, u16, u16),
    },
    /// The core refused the settings.
    Settings(SettingsError),
}

impl fmt::Display for PlayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlayError::UnsupportedSize { size: (n, m, k) } => write!(
                f,
                "no host animator for N x M = {n} x {m} with K = {k}; supported: {}",
                SUPPORTED.iter().map(|(n, m, k)| format!("{n}x{m}/K={k}")).collect::<Vec<_>>().join(", ")
            ),
            PlayError::Settings(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PlayError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            // Shown as itself (the Display above is its own): its cause, if any.
            PlayError::Settings(e) => e.source(),
            PlayError::UnsupportedSize { .. } => None,
        }
    }
}

macro_rules! sizes {
    ($($n:literal x $m:literal x $k:literal),* $(,)?) => {
        /// The (N, M, K) sizes the host can play.
        pub const SUPPORTED: &[(u16, u16, u16)] = &[$(($n, $m, $k)),*];

        /// An animator for `blob`'s sizes with `settings`.
        pub fn player<'a>(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Box<dyn Player + 'a>, PlayError> {
            let f = blob.fields();
            match (f.columns, f.rows, f.slices) {
                $(($n, $m, $k) => scene_player::<$n, $m, $k, { ripple_ring_rows($n) }>(blob, settings)),*,
                size => Err(PlayError::UnsupportedSize { size }),
            }
        }
    };
}

sizes!(
    16 x 16 x 16, 16 x 16 x 32,
    32 x 32 x 32, 32 x 32 x 64,
    64 x 64 x 64, 64 x 64 x 128, 64 x 64 x 256,
    128 x 128 x 128, 128 x 128 x 256, 128 x 128 x 512,
    256 x 256 x 256, 256 x 256 x 512,
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blob_info::animator_ram_bytes;
    use std::mem::size_of;

    #[test]
    fn the_ram_formula_matches_size_of_for_the_documented_sizes() {
        assert_eq!(animator_ram_bytes(128, 256), size_of::<Surge<'static, 128, 128, 256>>());
        assert_eq!(animator_ram_bytes(128, 128), size_of::<Surge<'static, 128, 128, 128>>());
        assert_eq!(animator_ram_bytes(16, 32), size_of::<Surge<'static, 16, 16, 32>>());
        assert_eq!(animator_ram_bytes(64, 128), size_of::<Surge<'static, 64, 64, 128>>());
        // The budget: at most 4 KiB for 128 × 128 × 256 when streaming rows.
        assert!(size_of::<Surge<'static, 128, 128, 256>>() <= 4096);
        println!(
            "size_of Surge: 128x128x256 {} B, 128x128x128 {} B, 16x16x32 {} B",
            size_of::<Surge<'static, 128, 128, 256>>(),
            size_of::<Surge<'static, 128, 128, 128>>(),
            size_of::<Surge<'static, 16, 16, 32>>()
        );
    }
}

/// The RAM of the scenes' animators at the paper's sizes, as the README's memory table states
/// them (`cargo test -p waveslice-bake scene_animator_ram -- --nocapture` prints them).
#[cfg(test)]
mod ram_tests {
    use std::mem::size_of;
    use waveslice_core::{Ripple, Surge, Whirlpool};

    #[test]
    fn scene_animator_ram_at_the_papers_sizes() {
        let surge = size_of::<Surge<'static, 128, 128, 256>>();
        // The ring the ±15° band needs (29 local rows at 128 × 128), and the host's margin.
        let ripple = size_of::<Ripple<'static, 128, 128, 256, 2, 29>>();
        let ripple_host = size_of::<Ripple<'static, 128, 128, 256, 2, { super::ripple_ring_rows(128) }>>();
        let whirlpool = size_of::<Whirlpool<'static, 128, 128, 128>>();
        println!(
            "surge {surge} B, ripple (R = 29) {ripple} B, ripple (R = 36) {ripple_host} B, whirlpool {whirlpool} B"
        );
        // The ring dominates the ripple: two directions' animators plus 2 · R rows of 256 B.
        assert!(ripple >= 2 * surge + 2 * 29 * 256 && ripple <= 2 * surge + 2 * 29 * 256 + 2048, "{ripple}");
        // The whirlpool holds its whole parameter plane, K rows of 2N bytes.
        assert!(whirlpool >= 128 * 256 && whirlpool <= 128 * 256 + surge + 1024, "{whirlpool}");
    }
}

#[cfg(test)]
mod fill_tests {
    use super::QuantaField;

    #[test]
    fn empty_cells_are_interpolated_along_their_row_for_display_only() {
        let field = QuantaField {
            columns: 5,
            rows: 2,
            quanta: vec![10, 0, 0, 40, 0, 0, 0, 0, 0, 0],
            empty_cells: 8,
            empty: vec![false, true, true, false, true, true, true, true, true, true],
        };
        let plain = field.metres(1.0, 0.1);
        assert_eq!(plain[1], 1.0, "the core's answer stays the rest level");
        let shown = field.metres_filled(1.0, 0.1);
        let expected = [2.0, 3.0, 4.0, 5.0, 5.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        for (s, e) in shown.iter().zip(expected) {
            assert!((s - e).abs() < 1e-12, "{shown:?}");
        }
    }
}
