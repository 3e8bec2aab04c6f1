//! The ripple handle: D surging reconstructions on rotated grids, averaged (Algorithm 2b),
//! [`Ripple`] of the core.

use core::ffi::c_char;

use waveslice_core::{Blob, Ripple, Settings, SettingsError};

use crate::handle::{self, Kind, WavesliceRipple};
use crate::scene::{self, Animated, Scene, WavesliceInfo, WavesliceSettings};
use crate::sizes::{
    WAVESLICE_RIPPLE_COLUMNS as N, WAVESLICE_RIPPLE_DIRECTIONS as D, WAVESLICE_RIPPLE_RING_ROWS as R,
    WAVESLICE_RIPPLE_ROWS as M, WAVESLICE_RIPPLE_SLICES as K,
};
use crate::status::WavesliceStatus;

/// The animator a ripple handle holds.
pub(crate) type RippleAnimator = Ripple<'static, N, M, K, D, R>;

/// The ripple handle's kind.
#[derive(Debug)]
pub(crate) struct RippleKind;

impl Kind for RippleKind {
    type Storage = WavesliceRipple;
    type Value = Animated<RippleAnimator>;
    const NAME: &'static str = "ripple";
    const CODE: u32 = 2;
}

impl<const N: usize, const M: usize, const K: usize, const D: usize, const R: usize> Scene<N>
    for Ripple<'static, N, M, K, D, R>
{
    fn build(blob: Blob<&'static [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        Ripple::new(blob, settings)
    }
    fn blob(&self) -> Option<&Blob<&'static [u8]>> {
        self.direction(0).map(|surge| surge.blob())
    }
    fn slices(&self) -> usize {
        K
    }
}

/// Opens a ripple handle in `storage` (`storage_size` must be `sizeof(WavesliceRipple)`) on the
/// `blob_len` bytes at `blob`, with `settings` (NULL: the blob's defaults), as
/// `waveslice_surge_open` does. The blob must be a ripple of `WAVESLICE_RIPPLE_COLUMNS`
/// columns, `WAVESLICE_RIPPLE_SLICES` slices, at most `WAVESLICE_RIPPLE_DIRECTIONS`
/// directions and a band that `WAVESLICE_RIPPLE_RING_ROWS` ring rows hold.
///
/// # Safety
/// As `waveslice_surge_open`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_open(
    storage: *mut WavesliceRipple,
    storage_size: usize,
    blob: *const u8,
    blob_len: usize,
    settings: *const WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::open::<RippleKind, _, N>(storage, storage_size, blob, blob_len, settings) }
}

/// Slice sampling of every direction at clock `tau_q16` (noise rows, Q16.16).
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceRipple` (opened or not).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_set_clock(
    storage: *mut WavesliceRipple,
    tau_q16: u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::set_clock::<RippleKind, _, N>(storage, tau_q16) }
}

/// Writes the current settings into `*settings`.
///
/// # Safety
/// `storage` as in `waveslice_ripple_set_clock`; `settings` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_settings(
    storage: *mut WavesliceRipple,
    settings: *mut WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::settings::<RippleKind, _, N>(storage, settings) }
}

/// Replaces F, A and the policy of every direction.
///
/// # Safety
/// `storage` as in `waveslice_ripple_set_clock`; `settings` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_set_settings(
    storage: *mut WavesliceRipple,
    settings: *const WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::set_settings::<RippleKind, _, N>(storage, settings) }
}

/// Writes the handle's sizes and the blob's lengths and units into `*info`.
///
/// # Safety
/// `storage` as in `waveslice_ripple_set_clock`; `info` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_info(
    storage: *mut WavesliceRipple,
    info: *mut WavesliceInfo,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::info::<RippleKind, _, N>(storage, info) }
}

/// Output row `m` into `heights` (at least `WAVESLICE_RIPPLE_COLUMNS` entries), as
/// `waveslice_surge_row`.
///
/// # Safety
/// As `waveslice_surge_row`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_row(
    storage: *mut WavesliceRipple,
    m: u32,
    heights: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::row::<RippleKind, _, N>(storage, m, heights, len, empty_cells) }
}

/// Every output row, row-major, into `field` (at least
/// `WAVESLICE_RIPPLE_COLUMNS * WAVESLICE_RIPPLE_ROWS` entries).
///
/// # Safety
/// As `waveslice_surge_fill`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_fill(
    storage: *mut WavesliceRipple,
    field: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::fill::<RippleKind, _, N>(storage, field, len, empty_cells) }
}

/// The height at `(x_q16, z_q16)`, as `waveslice_surge_height_at` (reconstructs the two rows
/// around the point).
///
/// # Safety
/// As `waveslice_surge_height_at`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_height_at(
    storage: *mut WavesliceRipple,
    x_q16: i32,
    z_q16: i32,
    height: *mut i16,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::height_at::<RippleKind, _, N>(storage, x_q16, z_q16, height) }
}

/// The unit normals of output row `m`, as `waveslice_surge_normals_row` (at least
/// `3 * WAVESLICE_RIPPLE_COLUMNS` values).
///
/// # Safety
/// As `waveslice_surge_normals_row`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_normals_row(
    storage: *mut WavesliceRipple,
    m: u32,
    normals: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::normals_row::<RippleKind, _, N>(storage, m, normals, len, empty_cells) }
}

/// The code of the handle's last failure, as `waveslice_surge_last_error`.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceRipple`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_last_error(storage: *const WavesliceRipple) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::last_error::<RippleKind>(storage) }
}

/// The message of the handle's last failure, as `waveslice_surge_last_error_message`.
///
/// # Safety
/// `storage` as in `waveslice_ripple_last_error`; `buf` NULL or `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_ripple_last_error_message(
    storage: *const WavesliceRipple,
    buf: *mut c_char,
    len: usize,
) -> usize {
    // SAFETY: the function's contract.
    unsafe { scene::last_error_message::<RippleKind>(storage, buf, len) }
}

/// Bytes of its storage a ripple handle uses (at most `sizeof(WavesliceRipple)`).
#[unsafe(no_mangle)]
pub extern "C" fn waveslice_ripple_storage_used() -> usize {
    handle::slot_size::<RippleKind>()
}
