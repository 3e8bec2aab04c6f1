//! # waveslice-player
//!
//! The core's animators ([`Surge`], [`Ripple`], [`Whirlpool`]) take N, M and K as const
//! generics: a device is built for one scene. The host CLI and the browser viewer open blobs
//! of any size, so this crate instantiates the three scenes for one list of sizes
//! ([`SUPPORTED`]) and picks the one that matches a blob's header at run time ([`player`]).
//! Other sizes get [`PlayError::UnsupportedSize`], which names the supported ones.
//!
//! Only the core's public API is used, and nothing here computes a height: every number a
//! [`Player`] returns is the core's, bit for bit.
//!
//! | item | owns |
//! |---|---|
//! | [`Player`] | what a host asks of an animator, whatever its sizes (the type-erasing trait) |
//! | [`player`], [`SUPPORTED`], [`ripple_ring_rows`] | the sizes list and the dispatch on a blob's header |
//! | [`QuantaField`] | a whole played field with its empty cells, and its metres |
//! | [`disturb`] | the core's disturbance layer at a grid picked for the mesh ([`Player::disturbance`]), behind a trait that hides its sizes |
//! | [`foam`] | the core's foam grid at a size picked for the mesh, stepped over a played blob on a fixed tick grid, as a cover per cell |

pub mod disturb;
mod field;
pub mod foam;

use core::fmt;

use waveslice_core::blob::Scene;
use waveslice_core::disturbance::{LayerError, LayerScales};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::query::QueryError;
use waveslice_core::{Blob, HeightField, PlacedSplash, Ripple, Settings, SettingsError, Surge, Whirlpool};

pub use disturb::DisturbanceLayer;
pub use field::QuantaField;

/// What a host asks of an animator, whatever its const sizes.
pub trait Player {
    /// Mesh columns N.
    fn columns(&self) -> usize;
    /// Mesh rows M.
    fn rows(&self) -> usize;
    /// Slice sampling at clock τ (noise rows).
    fn set_clock(&mut self, tau: U16F16);
    /// Replaces F, A and the policy (the core checks them; on an error the old ones stay).
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError>;
    /// Every row at the current clock into `heights` (`M · N` quanta, row-major), marking the
    /// cells whose window held no particle in `empty`; returns how many there were. Rows past
    /// the shorter buffer's end are not filled.
    fn fill(&mut self, heights: &mut [i16], empty: &mut [bool]) -> u32;
    /// The frame of every slice line of the first (or only) surging reconstruction (doubled
    /// index, 2K − 1 lines).
    fn line_frames(&self) -> Vec<u16>;
    /// The splash particles of every real slice at the current clock (the surge's; the core
    /// places none for the ripple and the whirlpool, `docs/decisions.md`).
    fn splashes(&self) -> Vec<PlacedSplash>;
    /// `size_of` the animator: the RAM a device built for this size gives it.
    fn ram_bytes(&self) -> usize;
    /// Fractional bits of the z weights.
    fn z_weight_bits(&self) -> u32;
    /// The height at a point in Q16.16 cells (the core's `HeightField::height_at`).
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError>;
    /// A quiet disturbance layer for this player's mesh ([`disturb::layer_cells`] grid cells
    /// per axis) at `scales` and `damping_q16`, as the core checks them (its Courant bound
    /// among them). `scales.rows` must be this player's rows.
    fn disturbance(
        &self,
        scales: LayerScales,
        damping_q16: u32,
    ) -> Result<Box<dyn DisturbanceLayer>, LayerError>;

    /// The whole field at the current clock.
    fn field(&mut self) -> QuantaField {
        let (columns, rows) = (self.columns(), self.rows());
        let mut quanta = vec![0i16; columns * rows];
        let mut empty = vec![false; columns * rows];
        let empty_cells = self.fill(&mut quanta, &mut empty);
        QuantaField { columns, rows, quanta, empty_cells, empty }
    }
}

/// What a host asks of each scene's animator beyond the core's [`HeightField`].
trait SceneExtras {
    fn line_frames(&self) -> Vec<u16>;
    fn splashes(&self) -> Vec<PlacedSplash>;
    fn z_weight_bits(&self) -> u32;
}

fn lines_of<const N: usize, const M: usize, const K: usize>(surge: &Surge<'_, N, M, K>) -> Vec<u16> {
    (0..2 * K - 1).filter_map(|j| surge.line_frame(j)).collect()
}

impl<const N: usize, const M: usize, const K: usize> SceneExtras for Surge<'_, N, M, K> {
    fn line_frames(&self) -> Vec<u16> {
        lines_of(self)
    }
    fn splashes(&self) -> Vec<PlacedSplash> {
        (0..K as u16).flat_map(|k| self.slice_splashes(k)).collect()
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
        self.direction(0).map_or(0, |surge| surge.z_weight_bits())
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

/// One of the core's animators at a compiled size, boxed because its arrays are large (a
/// ripple's ring of rows); [`player`] picks the scene and size that match a blob. `GX × GZ`
/// is the grid of its disturbance layer ([`disturb::layer_cells`]).
struct Compiled<const N: usize, const GX: usize, const GZ: usize, H>(Box<H>);

impl<const N: usize, const GX: usize, const GZ: usize, H: HeightField<N> + SceneExtras> Player
    for Compiled<N, GX, GZ, H>
{
    fn columns(&self) -> usize {
        N
    }
    fn rows(&self) -> usize {
        self.0.rows()
    }
    fn set_clock(&mut self, tau: U16F16) {
        self.0.set_clock(tau);
    }
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        self.0.set_settings(settings)
    }
    fn fill(&mut self, heights: &mut [i16], empty: &mut [bool]) -> u32 {
        let mut empty_cells = 0;
        let rows = heights.chunks_exact_mut(N).zip(empty.chunks_exact_mut(N)).take(self.0.rows());
        for (m, (chunk, mask)) in rows.enumerate() {
            let Ok(row) = <&mut [i16; N]>::try_from(chunk) else { break };
            // `m < rows()` by the `take` above, so the row exists and `row` cannot fail.
            empty_cells += self.0.row(m, row).map_or(0, |report| report.empty_cells);
            for (n, e) in mask.iter_mut().enumerate() {
                *e = self.0.last_row_empty(n);
            }
        }
        empty_cells
    }
    fn line_frames(&self) -> Vec<u16> {
        self.0.line_frames()
    }
    fn splashes(&self) -> Vec<PlacedSplash> {
        self.0.splashes()
    }
    fn ram_bytes(&self) -> usize {
        core::mem::size_of::<H>()
    }
    fn z_weight_bits(&self) -> u32 {
        self.0.z_weight_bits()
    }
    fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, QueryError> {
        self.0.height_at(x_q16, z_q16)
    }
    fn disturbance(
        &self,
        scales: LayerScales,
        damping_q16: u32,
    ) -> Result<Box<dyn DisturbanceLayer>, LayerError> {
        disturb::boxed_layer::<N, GX, GZ>(scales, damping_q16)
    }
}

/// Ring rows of the ripple animators for an N-column square mesh: the band of the paper's
/// ±15° (`0.211 N + 2` rows) with a margin. Blobs whose angles need a wider band, or more
/// than two directions, play on a variant with 8 directions and a ring of M rows.
pub const fn ripple_ring_rows(n: usize) -> usize {
    n / 4 + 4
}

/// A boxed player for `blob`'s scene at the compiled size `N × M × K`.
///
/// Not inlined, and each scene built in its own non-inlined function: the animators are built
/// on the stack before they are boxed, and inlined into [`player`] the twelve sizes' frames
/// added up (the 256-cell ripple of 8 directions alone is 1 MiB), which overflowed the 2 MiB
/// stack of a test or rayon thread.
#[inline(never)]
fn scene_player<
    'a,
    const N: usize,
    const M: usize,
    const K: usize,
    const R: usize,
    const GX: usize,
    const GZ: usize,
>(
    blob: Blob<&'a [u8]>,
    settings: Settings,
) -> Result<Box<dyn Player + 'a>, PlayError> {
    #[inline(never)]
    fn boxed<'a, const N: usize, const GX: usize, const GZ: usize, H: HeightField<N> + SceneExtras + 'a>(
        new: impl FnOnce() -> Result<H, SettingsError>,
    ) -> Result<Box<dyn Player + 'a>, SettingsError> {
        Ok(Box::new(Compiled::<N, GX, GZ, H>(Box::new(new()?))))
    }
    let player = match blob.scene() {
        Scene::Surge => boxed::<N, GX, GZ, _>(|| Surge::<N, M, K>::new(blob, settings)),
        Scene::Ripple { .. } => {
            match boxed::<N, GX, GZ, _>(|| Ripple::<N, M, K, 2, R>::new(blob, settings)) {
                Err(SettingsError::CapacityTooSmall { .. }) => {
                    boxed::<N, GX, GZ, _>(|| Ripple::<N, M, K, 8, M>::new(blob, settings))
                }
                other => other,
            }
        }
        Scene::Whirlpool { .. } => boxed::<N, GX, GZ, _>(|| Whirlpool::<N, M, K>::new(blob, settings)),
    };
    player.map_err(PlayError::Settings)
}

/// Why a blob cannot be played.
#[derive(Debug, Clone, PartialEq)]
pub enum PlayError {
    /// No compiled animator for this size.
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
            PlayError::UnsupportedSize { size: (n, m, k) } => {
                write!(f, "no animator is built for N x M = {n} x {m} with K = {k}; supported: ")?;
                for (i, (n, m, k)) in SUPPORTED.iter().enumerate() {
                    write!(f, "{}{n}x{m}/K={k}", if i == 0 { "" } else { ", " })?;
                }
                Ok(())
            }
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
        /// The (N, M, K) sizes the host and the viewer play.
        pub const SUPPORTED: &[(u16, u16, u16)] = &[$(($n, $m, $k)),*];

        /// A player for `blob`'s scene and sizes with `settings`.
        pub fn player<'a>(blob: Blob<&'a [u8]>, settings: Settings) -> Result<Box<dyn Player + 'a>, PlayError> {
            let f = blob.fields();
            match (f.columns, f.rows, f.slices) {
                $(($n, $m, $k) => scene_player::<
                    $n, $m, $k, { ripple_ring_rows($n) }, { disturb::layer_cells($n) }, { disturb::layer_cells($m) },
                >(blob, settings)),*,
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

/// The RAM of the scenes' animators at the paper's sizes, as the README's memory table states
/// them (`cargo test -p waveslice-player scene_animator_ram -- --nocapture` prints them).
#[cfg(test)]
mod ram_tests {
    use std::mem::size_of;
    use waveslice_core::{LeanWhirlpool, Ripple, Surge, Whirlpool};
    use waveslice_goldens::support::Grouped;

    #[test]
    fn scene_animator_ram_at_the_papers_sizes() {
        let surge = size_of::<Surge<'static, 128, 128, 256>>();
        // The ring the ±15° band needs in whole rows (29 local rows at 128 × 128), in two
        // column blocks (19, the firmware's), and the host's margin.
        let ripple = size_of::<Ripple<'static, 128, 128, 256, 2, 29>>();
        let ripple_blocks = size_of::<Ripple<'static, 128, 128, 256, 2, 19>>();
        let ripple_host = size_of::<Ripple<'static, 128, 128, 256, 2, { crate::ripple_ring_rows(128) }>>();
        let whirlpool = size_of::<Whirlpool<'static, 128, 128, 128>>();
        let lean = size_of::<LeanWhirlpool<'static, 128, 128, 128>>();
        let tiny = size_of::<Surge<'static, 16, 16, 32>>();
        println!(
            "surge {surge} B, ripple (R = 29) {ripple} B, ripple (R = 19) {ripple_blocks} B, ripple (R = 36) \
             {ripple_host} B, whirlpool {whirlpool} B, lean whirlpool {lean} B, tiny surge {tiny} B"
        );
        // The surge fits the 4 KiB, the ripple's 19-row ring and the lean whirlpool 16 KiB.
        assert!(surge <= 4096 && ripple_blocks <= 16384 && lean <= 16384, "{surge}, {ripple_blocks}, {lean}");
        // The ring dominates the ripple: two directions' animators plus 2 · R rows of 256 B.
        assert!(ripple >= 2 * surge + 2 * 29 * 256 && ripple <= 2 * surge + 2 * 29 * 256 + 2048, "{ripple}");
        assert!(whirlpool >= 128 * 256 && whirlpool <= 128 * 256 + surge + 1024, "{whirlpool}");
        // The README's memory table quotes these sizes.
        let readme = include_str!("../../../README.md");
        let quoted_sizes = [
            ("surge", surge),
            ("ripple (two-block ring)", ripple_blocks),
            ("whirlpool", whirlpool),
            ("tiny surge", tiny),
        ];
        for (scene, bytes) in quoted_sizes {
            let quoted = format!("| {} B", Grouped(bytes as u64));
            assert!(readme.contains(&quoted), "README.md's memory table must quote the {scene}'s {quoted}");
        }
        for (scene, bytes) in [("ripple (whole rows)", ripple), ("lean whirlpool", lean)] {
            let quoted = format!(": {} B", Grouped(bytes as u64));
            assert!(readme.contains(&quoted), "README.md's memory table must quote the {scene}'s {quoted}");
        }
    }
}
