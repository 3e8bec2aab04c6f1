//! The surge handle: straight slices along x (Algorithm 2a), [`Surge`] of the core.

use core::ffi::c_char;

use waveslice_core::{Blob, RowReport, Settings, SettingsError, Surge};

use crate::handle::{self, Kind, Region, WavesliceSurge, out_slice, out_value};
use crate::scene::{self, Animated, Scene, WavesliceInfo, WavesliceSettings};
use crate::sizes::{WAVESLICE_SURGE_COLUMNS as N, WAVESLICE_SURGE_ROWS as M, WAVESLICE_SURGE_SLICES as K};
use crate::status::{Failure, WavesliceStatus};

/// The animator a surge handle holds.
pub(crate) type SurgeAnimator = Surge<'static, N, M, K>;

/// The surge handle's kind.
#[derive(Debug)]
pub(crate) struct SurgeKind;

impl Kind for SurgeKind {
    type Storage = WavesliceSurge;
    type Value = Animated<SurgeAnimator>;
    const NAME: &'static str = "surge";
    const CODE: u32 = 1;
}

impl<const N: usize, const M: usize, const K: usize> Scene<N> for Surge<'static, N, M, K> {
    fn build(blob: Blob<&'static [u8]>, settings: Settings) -> Result<Self, SettingsError> {
        Surge::new(blob, settings)
    }
    fn blob(&self) -> Option<&Blob<&'static [u8]>> {
        Some(Surge::blob(self))
    }
    fn slices(&self) -> usize {
        K
    }
    /// The core's whole-field path (what the Rust firmware measures).
    fn fill(&mut self, field: &mut [[i16; N]]) -> RowReport {
        // `scene::fill` passes exactly M rows.
        let Ok(field) = <&mut [[i16; N]; M]>::try_from(field) else { return RowReport::default() };
        Surge::fill(self, field)
    }
}

/// A real splash particle of the frame a slice shows (height quanta of the blob).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WavesliceSplash {
    /// The real slice k; its z is `(k + 1/2) · Lz / K`.
    pub slice: u32,
    /// x from the domain start, quanta.
    pub x: i32,
    /// y from the rest level, quanta.
    pub y: i32,
    /// Velocity along x, quanta per second.
    pub vx: i32,
    /// Velocity along y, quanta per second.
    pub vy: i32,
}

/// Opens a surge handle in `storage` (`storage_size` must be `sizeof(WavesliceSurge)`) on the
/// `blob_len` bytes at `blob`, with `settings` (NULL: the blob's defaults). The blob must stay
/// in place and unchanged while the handle is used; it needs no alignment. The blob must be a
/// surge of `WAVESLICE_SURGE_COLUMNS` columns and `WAVESLICE_SURGE_SLICES` slices.
///
/// # Safety
/// `storage` points to `storage_size` writable bytes, `blob` to `blob_len` readable bytes,
/// `settings` to one struct; any may be NULL (an error code then).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_open(
    storage: *mut WavesliceSurge,
    storage_size: usize,
    blob: *const u8,
    blob_len: usize,
    settings: *const WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::open::<SurgeKind, _, N>(storage, storage_size, blob, blob_len, settings) }
}

/// Slice sampling (eq. 5, 6) at clock `tau_q16`: noise rows, Q16.16.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceSurge` (opened or not).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_set_clock(
    storage: *mut WavesliceSurge,
    tau_q16: u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::set_clock::<SurgeKind, _, N>(storage, tau_q16) }
}

/// Writes the current settings into `*settings`.
///
/// # Safety
/// `storage` as in `waveslice_surge_set_clock`; `settings` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_settings(
    storage: *mut WavesliceSurge,
    settings: *mut WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::settings::<SurgeKind, _, N>(storage, settings) }
}

/// Replaces F, A and the policy; out of range: an error code, the settings unchanged.
///
/// # Safety
/// `storage` as in `waveslice_surge_set_clock`; `settings` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_set_settings(
    storage: *mut WavesliceSurge,
    settings: *const WavesliceSettings,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::set_settings::<SurgeKind, _, N>(storage, settings) }
}

/// Writes the handle's sizes and the blob's lengths and units into `*info`.
///
/// # Safety
/// `storage` as in `waveslice_surge_set_clock`; `info` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_info(
    storage: *mut WavesliceSurge,
    info: *mut WavesliceInfo,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::info::<SurgeKind, _, N>(storage, info) }
}

/// Reconstructs mesh row `m` at the clock last set into `heights` (`len` entries, at least
/// `WAVESLICE_SURGE_COLUMNS`; height quanta from the rest level). `empty_cells` (may be
/// NULL) receives the number of cells whose window held no particle.
///
/// # Safety
/// `storage` as in `waveslice_surge_set_clock`; `heights` NULL or `len` writable values;
/// `empty_cells` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_row(
    storage: *mut WavesliceSurge,
    m: u32,
    heights: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::row::<SurgeKind, _, N>(storage, m, heights, len, empty_cells) }
}

/// Reconstructs the whole field, row-major, into `field` (`len` entries, at least
/// `WAVESLICE_SURGE_COLUMNS * WAVESLICE_SURGE_ROWS`).
///
/// # Safety
/// As `waveslice_surge_row`, with `field` for `heights`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_fill(
    storage: *mut WavesliceSurge,
    field: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::fill::<SurgeKind, _, N>(storage, field, len, empty_cells) }
}

/// The height at `(x_q16, z_q16)` (Q16.16 cells: x along the columns, z along the rows; the
/// mesh spans `0..=N << 16` by `0..=M << 16`), bilinear between the four surrounding cell
/// centres, into `*height`. Outside the mesh: `WAVESLICE_STATUS_OUTSIDE_MESH`.
///
/// # Safety
/// `storage` as in `waveslice_surge_set_clock`; `height` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_height_at(
    storage: *mut WavesliceSurge,
    x_q16: i32,
    z_q16: i32,
    height: *mut i16,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::height_at::<SurgeKind, _, N>(storage, x_q16, z_q16, height) }
}

/// The unit normals of mesh row `m`, Q1.14 (16384 = 1.0), `(x, y, z)` per cell with y up,
/// into `normals` (`len` values, at least `3 * WAVESLICE_SURGE_COLUMNS`).
///
/// # Safety
/// As `waveslice_surge_row`, with `normals` for `heights`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_normals_row(
    storage: *mut WavesliceSurge,
    m: u32,
    normals: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::normals_row::<SurgeKind, _, N>(storage, m, normals, len, empty_cells) }
}

/// The real splash particles of the frames the slices show at the clock last set, slice by
/// slice, into `splashes` (`len` entries). `*count` receives how many there are; if `len`
/// is fewer, nothing is written and the call returns `WAVESLICE_STATUS_BUFFER_TOO_SHORT`.
///
/// # Safety
/// `storage` as in `waveslice_surge_set_clock`; `splashes` NULL or `len` writable entries;
/// `count` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_splashes(
    storage: *mut WavesliceSurge,
    splashes: *mut WavesliceSplash,
    len: usize,
    count: *mut usize,
) -> WavesliceStatus {
    let f = |a: &mut Animated<SurgeAnimator>, region: Region| -> Result<(), Failure> {
        let count_region = Region::of(count, 1, "count");
        // SAFETY: the function's contract.
        let count = unsafe { out_value(count, "count", &[region]) }?;
        let surge = &a.animator;
        let total: usize = (0..K as u16).map(|k| surge.slice_splashes(k).count()).sum();
        *count = total;
        // SAFETY: the function's contract.
        let out = unsafe { out_slice(splashes, len, total, "splashes", &[region, count_region]) }?;
        let placed = (0..K as u16).flat_map(|k| surge.slice_splashes(k));
        for (slot, s) in out.iter_mut().zip(placed) {
            let p = s.particle;
            *slot = WavesliceSplash { slice: s.slice as u32, x: p.x, y: p.y, vx: p.vx, vy: p.vy };
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SurgeKind>(storage, f) }
}

/// The code of the last failure recorded in the handle (`WAVESLICE_STATUS_OK` if none), or
/// why the storage has none (NULL, misaligned, not opened as a surge).
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceSurge`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_last_error(storage: *const WavesliceSurge) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::last_error::<SurgeKind>(storage) }
}

/// Writes the message of the handle's last failure (the core's text, with the values it
/// found) into `buf`, NUL-terminated, cut to `len` bytes; returns the whole message's length
/// without the NUL (as `snprintf`; `buf` may be NULL to ask for it).
///
/// # Safety
/// `storage` as in `waveslice_surge_last_error`; `buf` NULL or `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_last_error_message(
    storage: *const WavesliceSurge,
    buf: *mut c_char,
    len: usize,
) -> usize {
    // SAFETY: the function's contract.
    unsafe { scene::last_error_message::<SurgeKind>(storage, buf, len) }
}

/// Bytes of its storage a surge handle uses (at most `sizeof(WavesliceSurge)`).
#[unsafe(no_mangle)]
pub extern "C" fn waveslice_surge_storage_used() -> usize {
    handle::slot_size::<SurgeKind>()
}
