//! The artificial splash store (paper §5): particles spawned around the real splashes of a
//! surge's slices, flying ballistically, [`ArtificialSplashes`] of the core.

use core::ffi::c_char;

use waveslice_core::fixed::types::U16F16;
use waveslice_core::{ArtificialSplashes, SplashSettings};

use crate::handle::{
    self, Kind, Region, WavesliceSplashes, WavesliceSurge, in_value, optional_out, out_slice, out_value,
};
use crate::scene;
use crate::sizes::WAVESLICE_SPLASH_CAPACITY;
use crate::status::{Failure, WavesliceStatus};
use crate::surge::SurgeKind;

/// The store a splash handle holds.
pub(crate) type SplashStore = ArtificialSplashes<WAVESLICE_SPLASH_CAPACITY>;

/// The splash handle's kind.
#[derive(Debug)]
pub(crate) struct SplashesKind;

impl Kind for SplashesKind {
    type Storage = WavesliceSplashes;
    type Value = SplashStore;
    const NAME: &'static str = "splashes";
    const CODE: u32 = 4;
}

/// How artificial splashes spawn, in the blob's units (height quanta, seconds).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceSplashSettings {
    /// Particles each real splash particle spawns per `waveslice_splashes_spawn` (0: none).
    pub per_spawn: u8,
    /// Radius of the spawning ball, height quanta (0..=1048576).
    pub radius: u32,
    /// Largest velocity perturbation per axis, quanta per second (0..=1073741824).
    pub velocity_jitter: u32,
    /// Longest lifetime, seconds, Q16.16, more than 0; each particle draws its own in
    /// `[lifetime/2, lifetime]`.
    pub lifetime_q16: u32,
    /// Downward acceleration, quanta per second² (9.81 m/s² / height_quantum).
    pub gravity: u32,
    /// Seed of the generators.
    pub seed: u64,
}

/// A live artificial splash particle's slice and position.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WavesliceSplashPosition {
    /// The parent's real slice k (z origin `(k + 1/2) · Lz / K`).
    pub slice: u32,
    /// x from the domain start, height quanta.
    pub x: i32,
    /// y from the rest level, height quanta.
    pub y: i32,
    /// z from the slice's centre, height quanta.
    pub z: i32,
}

/// What one `waveslice_splashes_spawn` did.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WavesliceSpawnReport {
    /// Particles added.
    pub spawned: u32,
    /// Particles not added because the store was full (the newest are dropped).
    pub dropped: u32,
}

/// Opens an empty artificial splash store of `WAVESLICE_SPLASH_CAPACITY` particles in
/// `storage` (`storage_size` must be `sizeof(WavesliceSplashes)`) with `settings`.
///
/// # Safety
/// `storage` points to `storage_size` writable bytes, `settings` to one struct; either may
/// be NULL (an error code then).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_open(
    storage: *mut WavesliceSplashes,
    storage_size: usize,
    settings: *const WavesliceSplashSettings,
) -> WavesliceStatus {
    let f = |_: Region| -> Result<SplashStore, Failure> {
        // SAFETY: the function's contract.
        let s = unsafe { in_value(settings, "settings") }?;
        Ok(SplashStore::new(SplashSettings {
            per_spawn: s.per_spawn,
            radius: s.radius,
            velocity_jitter: s.velocity_jitter,
            lifetime: U16F16::from_bits(s.lifetime_q16),
            gravity: s.gravity,
            seed: s.seed,
        })?)
    };
    // SAFETY: the function's contract.
    unsafe { handle::open::<SplashesKind>(storage, storage_size, f) }
}

/// Ages every particle by `dt_q16` seconds (Q16.16) and removes those whose lifetime is
/// over; `expired` (may be NULL) receives how many.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceSplashes` (opened or not); `expired` NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_advance(
    storage: *mut WavesliceSplashes,
    dt_q16: u32,
    expired: *mut u32,
) -> WavesliceStatus {
    let f = |store: &mut SplashStore, region: Region| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let expired = unsafe { optional_out(expired, "expired", &[region]) }?;
        let n = store.advance(U16F16::from_bits(dt_q16));
        if let Some(expired) = expired {
            *expired = n;
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SplashesKind>(storage, f) }
}

/// Spawns `per_spawn` particles around each real splash particle of every slice of `surge`
/// at its clock, at spawn `tick` (a counter the caller advances between spawns); `report`
/// (may be NULL) receives what was spawned and dropped.
///
/// # Safety
/// `storage` as in `waveslice_splashes_advance`; `surge` NULL or pointing to a
/// `WavesliceSurge`; `report` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_spawn(
    storage: *mut WavesliceSplashes,
    surge: *const WavesliceSurge,
    tick: u32,
    report: *mut WavesliceSpawnReport,
) -> WavesliceStatus {
    let f = |store: &mut SplashStore, region: Region| -> Result<(), Failure> {
        let surge_region = Region::of(surge, 1, "surge");
        region.disjoint(surge_region)?;
        // SAFETY: the function's contract; the surge's storage lies outside this handle's.
        let (surge, _) = unsafe { handle::value_ref::<SurgeKind>(surge) }?;
        // SAFETY: the function's contract.
        let report = unsafe { optional_out(report, "report", &[region, surge_region]) }?;
        let done = store.spawn_from_animator(&surge.animator, tick);
        if let Some(report) = report {
            *report = WavesliceSpawnReport { spawned: done.spawned, dropped: done.dropped };
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SplashesKind>(storage, f) }
}

/// The live particles' count into `*live` and the spawns dropped since the store was opened
/// into `*dropped` (either may be NULL).
///
/// # Safety
/// `storage` as in `waveslice_splashes_advance`; `live`, `dropped` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_count(
    storage: *mut WavesliceSplashes,
    live: *mut u32,
    dropped: *mut u32,
) -> WavesliceStatus {
    let f = |store: &mut SplashStore, region: Region| -> Result<(), Failure> {
        let live_region = Region::of(live, 1, "live");
        // SAFETY: the function's contract.
        let live = unsafe { optional_out(live, "live", &[region]) }?;
        // SAFETY: the function's contract.
        let dropped = unsafe { optional_out(dropped, "dropped", &[region, live_region]) }?;
        if let Some(live) = live {
            *live = store.particles().len() as u32;
        }
        if let Some(dropped) = dropped {
            *dropped = store.dropped();
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SplashesKind>(storage, f) }
}

/// Every live particle's slice and current position, in spawn order, into `positions`
/// (`len` entries). `*count` receives how many there are; if `len` is fewer, nothing is
/// written and the call returns `WAVESLICE_STATUS_BUFFER_TOO_SHORT`.
///
/// # Safety
/// `storage` as in `waveslice_splashes_advance`; `positions` NULL or `len` writable
/// entries; `count` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_positions(
    storage: *mut WavesliceSplashes,
    positions: *mut WavesliceSplashPosition,
    len: usize,
    count: *mut usize,
) -> WavesliceStatus {
    let f = |store: &mut SplashStore, region: Region| -> Result<(), Failure> {
        let count_region = Region::of(count, 1, "count");
        // SAFETY: the function's contract.
        let count = unsafe { out_value(count, "count", &[region]) }?;
        let live = store.particles().len();
        *count = live;
        // SAFETY: the function's contract.
        let out = unsafe { out_slice(positions, len, live, "positions", &[region, count_region]) }?;
        for (slot, (slice, [x, y, z])) in out.iter_mut().zip(store.positions()) {
            *slot = WavesliceSplashPosition { slice: slice as u32, x, y, z };
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SplashesKind>(storage, f) }
}

/// Removes every live particle (the dropped count stays).
///
/// # Safety
/// `storage` as in `waveslice_splashes_advance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_clear(storage: *mut WavesliceSplashes) -> WavesliceStatus {
    let f = |store: &mut SplashStore, _: Region| -> Result<(), Failure> {
        store.clear();
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SplashesKind>(storage, f) }
}

/// The code of the store's last failure, as `waveslice_surge_last_error`.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceSplashes`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_last_error(storage: *const WavesliceSplashes) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::last_error::<SplashesKind>(storage) }
}

/// The message of the store's last failure, as `waveslice_surge_last_error_message`.
///
/// # Safety
/// `storage` as in `waveslice_splashes_last_error`; `buf` NULL or `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_splashes_last_error_message(
    storage: *const WavesliceSplashes,
    buf: *mut c_char,
    len: usize,
) -> usize {
    // SAFETY: the function's contract.
    unsafe { scene::last_error_message::<SplashesKind>(storage, buf, len) }
}

/// Bytes of its storage a splash store uses (at most `sizeof(WavesliceSplashes)`).
#[unsafe(no_mangle)]
pub extern "C" fn waveslice_splashes_storage_used() -> usize {
    handle::slot_size::<SplashesKind>()
}
