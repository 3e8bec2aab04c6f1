//! The whirlpool handle: log-spiral slices sampled through the baked per-cell map,
//! [`Whirlpool`] of the core.

use core::ffi::c_char;

use waveslice_core::{Blob, Settings, SettingsError, Whirlpool};

use crate::handle::{self, Kind, WavesliceWhirlpool};
use crate::scene::{self, Animated, Scene, WavesliceInfo, WavesliceSettings};
use crate::sizes::{
    WAVESLICE_WHIRLPOOL_COLUMNS as N, WAVESLICE_WHIRLPOOL_ROWS as M, WAVESLICE_WHIRLPOOL_SLICES as K,
};
use crate::status::WavesliceStatus;

/// The animator a whirlpool handle holds.
pub(crate) type WhirlpoolAnimator = Whirlpool<'static, N, M, K>;

/// The whirlpool handle's kind.
#[derive(Debug)]
pub(crate) struct WhirlpoolKind;

impl Kind for WhirlpoolKind {
    type Storage = WavesliceWhirlpool;
    type Value = Animated<WhirlpoolAnimator>;
    const NAME: &'static str = "whirlpool";
    const CODE: u32 = 3;
}

impl<const N: usize, const M: usize, const K: usize> Scene<N> for Whirlpool<'static, N, M, K> {
    fn build(blob: Blob<&'static [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        Whirlpool::new(blob, settings)
    }
    fn blob(&self) -> Option<&Blob<&'static [u8]>> {
        Some(self.plane_animator().blob())
    }
    fn slices(&self) -> usize {
        K
    }
}

/// Opens a whirlpool handle in `storage` (`storage_size` must be `sizeof(WavesliceWhirlpool)`) on the
/// `blob_len` bytes at `blob`, with `settings` (NULL: the blob's defaults), as
/// `waveslice_surge_open` does. The blob must be a whirlpool of
/// `WAVESLICE_WHIRLPOOL_COLUMNS` columns, `WAVESLICE_WHIRLPOOL_ROWS` rows and
/// `WAVESLICE_WHIRLPOOL_SLICES` slices.
///
/// # Safety
/// As `waveslice_surge_open`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_open(
    storage: *mut WavesliceWhirlpool,
    storage_size: usize,
    blob: *const u8,
    blob_len: usize,
    settings: *const WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::open::<WhirlpoolKind, _, N>(storage, storage_size, blob, blob_len, settings) }
}

/// Slice sampling at clock `tau_q16` (noise rows, Q16.16), then the whole parameter plane
/// (most of a frame's work is here; rows then only interpolate it).
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceWhirlpool` (opened or not).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_set_clock(
    storage: *mut WavesliceWhirlpool,
    tau_q16: u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::set_clock::<WhirlpoolKind, _, N>(storage, tau_q16) }
}

/// Writes the current settings into `*settings`.
///
/// # Safety
/// `storage` as in `waveslice_whirlpool_set_clock`; `settings` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_settings(
    storage: *mut WavesliceWhirlpool,
    settings: *mut WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::settings::<WhirlpoolKind, _, N>(storage, settings) }
}

/// Replaces F, A and the policy (they take effect at the next `waveslice_whirlpool_set_clock`).
///
/// # Safety
/// `storage` as in `waveslice_whirlpool_set_clock`; `settings` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_set_settings(
    storage: *mut WavesliceWhirlpool,
    settings: *const WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::set_settings::<WhirlpoolKind, _, N>(storage, settings) }
}

/// Writes the handle's sizes and the blob's lengths and units into `*info`.
///
/// # Safety
/// `storage` as in `waveslice_whirlpool_set_clock`; `info` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_info(
    storage: *mut WavesliceWhirlpool,
    info: *mut WavesliceInfo,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::info::<WhirlpoolKind, _, N>(storage, info) }
}

/// Output row `m` into `heights` (at least `WAVESLICE_WHIRLPOOL_COLUMNS` entries), as
/// `waveslice_surge_row`.
///
/// # Safety
/// As `waveslice_surge_row`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_row(
    storage: *mut WavesliceWhirlpool,
    m: u32,
    heights: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::row::<WhirlpoolKind, _, N>(storage, m, heights, len, empty_cells) }
}

/// Every output row, row-major, into `field` (at least
/// `WAVESLICE_WHIRLPOOL_COLUMNS * WAVESLICE_WHIRLPOOL_ROWS` entries).
///
/// # Safety
/// As `waveslice_surge_fill`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_fill(
    storage: *mut WavesliceWhirlpool,
    field: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::fill::<WhirlpoolKind, _, N>(storage, field, len, empty_cells) }
}

/// The height at `(x_q16, z_q16)`, as `waveslice_surge_height_at` (interpolates the two
/// output rows around the point).
///
/// # Safety
/// As `waveslice_surge_height_at`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_height_at(
    storage: *mut WavesliceWhirlpool,
    x_q16: i32,
    z_q16: i32,
    height: *mut i16,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::height_at::<WhirlpoolKind, _, N>(storage, x_q16, z_q16, height) }
}

/// The unit normals of output row `m`, as `waveslice_surge_normals_row` (at least
/// `3 * WAVESLICE_WHIRLPOOL_COLUMNS` values).
///
/// # Safety
/// As `waveslice_surge_normals_row`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_normals_row(
    storage: *mut WavesliceWhirlpool,
    m: u32,
    normals: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::normals_row::<WhirlpoolKind, _, N>(storage, m, normals, len, empty_cells) }
}

/// The code of the handle's last failure, as `waveslice_surge_last_error`.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceWhirlpool`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_last_error(
    storage: *const WavesliceWhirlpool,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::last_error::<WhirlpoolKind>(storage) }
}

/// The message of the handle's last failure, as `waveslice_surge_last_error_message`.
///
/// # Safety
/// `storage` as in `waveslice_whirlpool_last_error`; `buf` NULL or `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_whirlpool_last_error_message(
    storage: *const WavesliceWhirlpool,
    buf: *mut c_char,
    len: usize,
) -> usize {
    // SAFETY: the function's contract.
    unsafe { scene::last_error_message::<WhirlpoolKind>(storage, buf, len) }
}

/// Bytes of its storage a whirlpool handle uses (at most `sizeof(WavesliceWhirlpool)`).
#[unsafe(no_mangle)]
pub extern "C" fn waveslice_whirlpool_storage_used() -> usize {
    handle::slot_size::<WhirlpoolKind>()
}
