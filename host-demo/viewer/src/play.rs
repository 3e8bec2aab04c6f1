//! The core's animators at compiled sizes, picked at run time for a blob.
//!
//! The core takes N, M and K as const generics (a device is built for one scene); the page
//! opens blobs of any size, so this module instantiates the three scenes' animators for the
//! sizes the host CLI plays (`waveslice_bake::playback::SUPPORTED`, which a unit test holds
//! this list to) and dispatches on the blob's header. Only the core's public API is used.

use waveslice_core::blob::Scene;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, HeightField, Ripple, Settings, SettingsError, Surge, Whirlpool};

/// What the viewer asks of an animator, whatever its const sizes.
pub trait Field {
    /// Mesh rows M.
    fn rows(&self) -> usize;
    /// Slice sampling at clock τ (noise rows).
    fn set_clock(&mut self, tau: U16F16);
    /// Replaces F, A and the policy (the core checks them).
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError>;
    /// Every row at the current clock into `heights` (`M · N`, row-major), marking empty
    /// cells with 1 in `empty`; returns the number of empty cells.
    fn fill(&mut self, heights: &mut [i16], empty: &mut [u8]) -> u32;
    /// Appends `[x, y, slice]` for every splash particle the current clock shows.
    fn splashes(&self, out: &mut Vec<i32>);
}

/// The splash points of a scene's animator (the surge's; the core places none for the others).
trait Splashes {
    fn splashes(&self, out: &mut Vec<i32>);
}

impl<const N: usize, const M: usize, const K: usize> Splashes for Surge<'_, N, M, K> {
    fn splashes(&self, out: &mut Vec<i32>) {
        for k in 0..K as u16 {
            for s in self.slice_splashes(k) {
                out.extend([s.particle.x, s.particle.y, i32::from(s.slice)]);
            }
        }
    }
}

impl<const N: usize, const M: usize, const K: usize, const D: usize, const R: usize> Splashes
    for Ripple<'_, N, M, K, D, R>
{
    fn splashes(&self, _: &mut Vec<i32>) {}
}

impl<const N: usize, const M: usize, const K: usize> Splashes for Whirlpool<'_, N, M, K> {
    fn splashes(&self, _: &mut Vec<i32>) {}
}

/// One of the core's animators, boxed because its arrays are large (a ripple's ring).
struct Sized<const N: usize, H>(Box<H>);

impl<const N: usize, H: HeightField<N> + Splashes> Field for Sized<N, H> {
    fn rows(&self) -> usize {
        self.0.rows()
    }
    fn set_clock(&mut self, tau: U16F16) {
        self.0.set_clock(tau);
    }
    fn set_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        self.0.set_settings(settings)
    }
    fn fill(&mut self, heights: &mut [i16], empty: &mut [u8]) -> u32 {
        let mut empty_cells = 0;
        for (m, (chunk, mask)) in heights.chunks_exact_mut(N).zip(empty.chunks_exact_mut(N)).enumerate() {
            let Ok(row) = <&mut [i16; N]>::try_from(chunk) else { break };
            // `m < rows()` by the buffers' size, so the row exists.
            empty_cells += self.0.row(m, row).map_or(0, |r| r.empty_cells);
            for (n, e) in mask.iter_mut().enumerate() {
                *e = u8::from(self.0.last_row_empty(n));
            }
        }
        empty_cells
    }
    fn splashes(&self, out: &mut Vec<i32>) {
        self.0.splashes(out);
    }
}

/// Why a blob cannot be played.
#[derive(Debug, Clone, PartialEq)]
pub enum PlayError {
    /// No compiled animator for the blob's size: the message names it and the supported ones.
    UnsupportedSize(String),
    /// The core refused the blob's default settings.
    Settings(SettingsError),
}

/// Ring rows of the ripple animators for an N-column mesh, as the host plays them
/// (`waveslice_bake::playback::ripple_ring_rows`): the ±15° band with a margin; blobs whose
/// angles need more play on the variant with 8 directions and a ring of M rows.
pub const fn ripple_ring_rows(n: usize) -> usize {
    n / 4 + 4
}

/// The animator for `blob`'s scene at the compiled size `N × M × K`.
fn scene_field<const N: usize, const M: usize, const K: usize, const R: usize>(
    blob: Blob<&'static [u8]>,
    settings: Settings,
) -> Result<Box<dyn Field>, PlayError> {
    let refused = PlayError::Settings;
    Ok(match blob.scene() {
        Scene::Surge => {
            Box::new(Sized::<N, _>(Box::new(Surge::<N, M, K>::new(blob, settings).map_err(refused)?)))
        }
        Scene::Ripple { .. } => match Ripple::<N, M, K, 2, R>::new(blob, settings) {
            Ok(r) => Box::new(Sized::<N, _>(Box::new(r))),
            Err(SettingsError::CapacityTooSmall { .. }) => Box::new(Sized::<N, _>(Box::new(
                Ripple::<N, M, K, 8, M>::new(blob, settings).map_err(refused)?,
            ))),
            Err(e) => return Err(refused(e)),
        },
        Scene::Whirlpool { .. } => {
            Box::new(Sized::<N, _>(Box::new(Whirlpool::<N, M, K>::new(blob, settings).map_err(refused)?)))
        }
    })
}

/// The message for a blob of a size no animator here plays.
pub fn unsupported(columns: u16, rows: u16, slices: u16) -> String {
    let supported: Vec<String> = SUPPORTED.iter().map(|(n, m, k)| format!("{n}x{m}/K={k}")).collect();
    format!(
        "no viewer animator for N x M = {columns} x {rows} with K = {slices}; supported: {}",
        supported.join(", ")
    )
}

macro_rules! sizes {
    ($($n:literal x $m:literal x $k:literal),* $(,)?) => {
        /// The (N, M, K) sizes the viewer plays.
        pub const SUPPORTED: &[(u16, u16, u16)] = &[$(($n, $m, $k)),*];

        /// The animator for `blob`'s scene and size with `settings`.
        pub fn field(blob: Blob<&'static [u8]>, settings: Settings) -> Result<Box<dyn Field>, PlayError> {
            let f = blob.fields();
            match (f.columns, f.rows, f.slices) {
                $(($n, $m, $k) => scene_field::<$n, $m, $k, { ripple_ring_rows($n) }>(blob, settings)),*,
                (n, m, k) => Err(PlayError::UnsupportedSize(unsupported(n, m, k))),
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
