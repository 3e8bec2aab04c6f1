//! The disturbance layer's handle ([`Disturbance`] of the core, with its tick clock and tick)
//! and the disturbed surge: rows, heights, velocities and footprints of a surge handle with a
//! layer handle on top (the core's `disturbance::disturbed_row` … over the two handles).

use core::ffi::c_char;

use waveslice_core::Found;
use waveslice_core::SettingsError;
use waveslice_core::disturbance::{
    self as layer, Disturbance, LayerScales, MotionError, Mover, StepReport, TickClock,
};
use waveslice_core::fixed::types::U16F16;

use crate::handle::{self, Kind, Region, WavesliceDisturbance, in_value, optional_out, out_slice, out_value};
use crate::scene::{self, Animated, WavesliceInfo, WavesliceSettings};
use crate::sizes::{
    WAVESLICE_DISTURBANCE_COLUMNS as N, WAVESLICE_DISTURBANCE_GRID_X as GX,
    WAVESLICE_DISTURBANCE_GRID_Z as GZ,
};
use crate::status::{ApiError, Failure, WavesliceStatus};
use crate::surge::{SurgeAnimator, SurgeKind};

const _: () = assert!(
    N == crate::sizes::WAVESLICE_SURGE_COLUMNS,
    "the disturbance layer's columns must be the surge handle's"
);

/// The layer a disturbance handle holds.
pub(crate) type Layer = Disturbance<N, GX, GZ>;

/// An open disturbance handle's value: the layer, its clock and the tick now.
#[derive(Debug)]
pub(crate) struct TickingOf<const N: usize, const GX: usize, const GZ: usize> {
    pub(crate) layer: Disturbance<N, GX, GZ>,
    clock: TickClock,
    tick: u64,
}

/// The value of this library's disturbance handle.
pub(crate) type Ticking = TickingOf<N, GX, GZ>;

/// The disturbance handle's kind.
#[derive(Debug)]
pub(crate) struct DisturbanceKind;

impl Kind for DisturbanceKind {
    type Storage = WavesliceDisturbance;
    type Value = Ticking;
    const NAME: &'static str = "disturbance";
    const CODE: u32 = 5;
}

/// A moving source (`waveslice_disturbance_set_mover`): positions and radius in Q16.16 mesh
/// cells, velocity in Q16.16 mesh cells per tick (at most one grid cell per tick along each
/// axis), strength in height quanta added per tick.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WavesliceMover {
    /// Centre x, Q16.16 mesh cells.
    pub x_q16: i32,
    /// Centre z, Q16.16 mesh cells.
    pub z_q16: i32,
    /// Velocity along x, Q16.16 mesh cells per tick.
    pub vx_q16: i32,
    /// Velocity along z, Q16.16 mesh cells per tick.
    pub vz_q16: i32,
    /// Radius, Q16.16 mesh cells.
    pub radius_q16: i32,
    /// Peak of the bump added per tick, height quanta.
    pub strength: i32,
}

/// What a source or a step did to the grid.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WavesliceLayerReport {
    /// A source: grid cells it changed. A step: 1 if the layer was idle and the step skipped.
    pub cells: u32,
    /// Grid cells that saturated at the i16 range of quanta.
    pub saturated: u32,
    /// A step: moving sources that left the mesh (their slots are now empty).
    pub movers_left: u32,
}

/// Opens a disturbance layer in `storage` (`storage_size` must be
/// `sizeof(WavesliceDisturbance)`) for the scene `info` describes (from
/// `waveslice_surge_info`: its columns must be `WAVESLICE_DISTURBANCE_COLUMNS`, its rows a
/// power-of-two multiple of `WAVESLICE_DISTURBANCE_GRID_Z`) played at `settings` (from
/// `waveslice_surge_settings`; its speed A sets the seconds per tick), with a clock of
/// `tau_per_tick_q16` noise rows per tick (Q16.16) at tick 0 and `damping_q16` (Q0.16 per tick,
/// 0..=4096). The wave speed is sqrt(9.81 · rest_level); a Courant number past 1 is
/// `WAVESLICE_STATUS_DISTURBANCE_COURANT`, and the message names it and its bound.
///
/// # Safety
/// `storage` points to `storage_size` writable bytes; `info` and `settings` to one struct
/// each; any may be NULL (an error code then).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_open(
    storage: *mut WavesliceDisturbance,
    storage_size: usize,
    info: *const WavesliceInfo,
    settings: *const WavesliceSettings,
    tau_per_tick_q16: u32,
    damping_q16: u32,
) -> WavesliceStatus {
    let f = |_: Region| -> Result<Ticking, Failure> {
        // SAFETY: the function's contract.
        let info = unsafe { in_value(info, "info") }?;
        // SAFETY: the function's contract.
        let settings = unsafe { in_value(settings, "settings") }?;
        if info.columns != N as u32 {
            return Err(SettingsError::SizeMismatch {
                what: "columns",
                blob: info.columns,
                animator: N as u32,
            }
            .into());
        }
        if settings.speed_q16 == 0 {
            return Err(SettingsError::OutOfRange {
                field: "speed",
                found: Found::Int(0),
                allowed: "> 0 frames per noise row",
            }
            .into());
        }
        let clock = TickClock::new(U16F16::from_bits(tau_per_tick_q16));
        let seconds_per_tick =
            tau_per_tick_q16 as f64 / 65536.0 * (settings.speed_q16 as f64 / 65536.0) * info.frame_dt;
        let scales = LayerScales {
            length_x: info.length_x,
            length_z: info.length_z,
            depth: info.rest_level,
            rows: info.rows,
            seconds_per_tick,
        };
        Ok(Ticking { layer: Layer::new(scales, damping_q16)?, clock, tick: 0 })
    };
    // SAFETY: the function's contract.
    unsafe { handle::open::<DisturbanceKind>(storage, storage_size, f) }
}

/// One tick: the layer steps (the leapfrog step, then every moving source pushes and moves
/// on) and the tick advances; `report` (may be NULL) receives what it did. Past the clock's
/// last tick: `WAVESLICE_STATUS_TICK_OUT_OF_RANGE`, nothing changes. Set the scene's clock to
/// the new tick's τ (`waveslice_disturbance_tick`) before drawing it.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceDisturbance` (opened or not); `report` NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_step(
    storage: *mut WavesliceDisturbance,
    report: *mut WavesliceLayerReport,
) -> WavesliceStatus {
    let f = |t: &mut Ticking, region: Region| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let report = unsafe { optional_out(report, "report", &[region]) }?;
        let next = t.tick.saturating_add(1);
        t.clock.tau(next)?;
        let StepReport { saturated, movers_left, idle } = t.layer.step();
        t.tick = next;
        if let Some(r) = report {
            *r = WavesliceLayerReport { cells: idle as u32, saturated, movers_left };
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<DisturbanceKind>(storage, f) }
}

/// The tick now into `*tick` and τ at `tick + ahead` (Q16.16 noise rows, exact) into `*tau_q16`
/// (`ahead` 0 for the tick now: any future tick of the baked field can be sampled directly).
/// Either output may be NULL.
///
/// # Safety
/// `storage` as in `waveslice_disturbance_step`; `tick`, `tau_q16` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_tick(
    storage: *mut WavesliceDisturbance,
    ahead: u64,
    tick: *mut u64,
    tau_q16: *mut u32,
) -> WavesliceStatus {
    let f = |t: &mut Ticking, region: Region| -> Result<(), Failure> {
        let tick_region = Region::of(tick, 1, "tick");
        // SAFETY: the function's contract.
        let tick_out = unsafe { optional_out(tick, "tick", &[region]) }?;
        // SAFETY: the function's contract.
        let tau_out = unsafe { optional_out(tau_q16, "tau_q16", &[region, tick_region]) }?;
        let tau = t.clock.tau(t.tick.saturating_add(ahead))?;
        if let Some(out) = tick_out {
            *out = t.tick;
        }
        if let Some(out) = tau_out {
            *out = tau.to_bits();
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<DisturbanceKind>(storage, f) }
}

/// Adds the bump `strength · (1 − d²/r²)²` around `(x_q16, z_q16)` (Q16.16 mesh cells, radius
/// `radius_q16`) to the layer now; `report` (may be NULL) receives the cells changed and
/// saturated. A centre outside the mesh, a radius or strength out of range: an error code, the
/// layer unchanged.
///
/// # Safety
/// `storage` as in `waveslice_disturbance_step`; `report` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_impulse(
    storage: *mut WavesliceDisturbance,
    x_q16: i32,
    z_q16: i32,
    radius_q16: i32,
    strength: i32,
    report: *mut WavesliceLayerReport,
) -> WavesliceStatus {
    let f = |t: &mut Ticking, region: Region| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let report = unsafe { optional_out(report, "report", &[region]) }?;
        let r = t.layer.impulse(x_q16, z_q16, radius_q16, strength)?;
        if let Some(out) = report {
            *out = WavesliceLayerReport { cells: r.cells, saturated: r.saturated, movers_left: 0 };
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<DisturbanceKind>(storage, f) }
}

/// Puts `*mover` into slot `slot` (0..4), or empties the slot (`mover` NULL). Out of range:
/// an error code, the slot unchanged.
///
/// # Safety
/// `storage` as in `waveslice_disturbance_step`; `mover` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_set_mover(
    storage: *mut WavesliceDisturbance,
    slot: u32,
    mover: *const WavesliceMover,
) -> WavesliceStatus {
    let f = |t: &mut Ticking, _: Region| -> Result<(), Failure> {
        let mover = if mover.is_null() {
            None
        } else {
            // SAFETY: the function's contract.
            let m = unsafe { in_value(mover, "mover") }?;
            Some(Mover {
                x_q16: m.x_q16,
                z_q16: m.z_q16,
                vx_q16: m.vx_q16,
                vz_q16: m.vz_q16,
                radius_q16: m.radius_q16,
                strength: m.strength,
            })
        };
        Ok(t.layer.set_mover(slot as usize, mover)?)
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<DisturbanceKind>(storage, f) }
}

/// The layer alone at `(x_q16, z_q16)` now into `*value` (height quanta).
///
/// # Safety
/// `storage` as in `waveslice_disturbance_step`; `value` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_value_at(
    storage: *mut WavesliceDisturbance,
    x_q16: i32,
    z_q16: i32,
    value: *mut i16,
) -> WavesliceStatus {
    let f = |t: &mut Ticking, region: Region| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let out = unsafe { out_value(value, "value", &[region]) }?;
        *out = t.layer.value_at(x_q16, z_q16)?;
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<DisturbanceKind>(storage, f) }
}

/// Runs `f` on the surge of `surge` and the layer of `layer` (read only); failures are
/// recorded in the surge handle.
///
/// # Safety
/// `surge` NULL or a `WavesliceSurge`, `layer` NULL or a `WavesliceDisturbance`, neither used
/// by anything else during the call.
unsafe fn with_layer(
    surge: *mut crate::handle::WavesliceSurge,
    layer: *const WavesliceDisturbance,
    f: impl FnOnce(&mut SurgeAnimator, &Ticking, [Region; 2]) -> Result<(), Failure>,
) -> WavesliceStatus {
    let g = |a: &mut Animated<SurgeAnimator>, surge_region: Region| -> Result<(), Failure> {
        let layer_region = Region::of(layer, 1, "layer");
        surge_region.disjoint(layer_region)?;
        // SAFETY: the function's contract; the two storages do not overlap (checked).
        let (ticking, _) = unsafe { handle::value_ref::<DisturbanceKind>(layer) }?;
        f(&mut a.animator, ticking, [surge_region, layer_region])
    };
    // SAFETY: the function's contract.
    unsafe { handle::call::<SurgeKind>(surge, g) }
}

/// Mesh row `m` of the surge at its clock with the layer on top, saturating in i16 quanta,
/// into `heights` (`len` entries, at least `WAVESLICE_SURGE_COLUMNS`); `empty_cells` (may be
/// NULL) as in `waveslice_surge_row`. Failures are recorded in the surge handle.
///
/// # Safety
/// `surge` NULL or a `WavesliceSurge`; `layer` NULL or a `WavesliceDisturbance`; `heights`
/// NULL or `len` writable values; `empty_cells` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_disturbed_row(
    surge: *mut crate::handle::WavesliceSurge,
    layer: *const WavesliceDisturbance,
    m: u32,
    heights: *mut i16,
    len: usize,
    empty_cells: *mut u32,
) -> WavesliceStatus {
    let f = |s: &mut SurgeAnimator, t: &Ticking, regions: [Region; 2]| -> Result<(), Failure> {
        let heights_region = Region::of(heights, N, "heights");
        // SAFETY: the function's contract.
        let empty =
            unsafe { optional_out(empty_cells, "empty_cells", &[regions[0], regions[1], heights_region]) }?;
        // SAFETY: the function's contract.
        let out = unsafe { out_slice(heights, len, N, "heights", &regions) }?;
        let row: &mut [i16; N] = out.try_into().map_err(|_| ApiError::BufferTooShort {
            argument: "heights",
            needed: N,
            got: len,
        })?;
        let report = layer::disturbed_row(s, &t.layer, m as usize, row)?;
        if let Some(e) = empty {
            *e = report.empty_cells;
        }
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { with_layer(surge, layer, f) }
}

/// The height at `(x_q16, z_q16)` of the surge at its clock with the layer on top into
/// `*height` (the surge's `height_at` plus the layer's `value_at`, saturating).
///
/// # Safety
/// `surge`, `layer` as in `waveslice_surge_disturbed_row`; `height` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_disturbed_height_at(
    surge: *mut crate::handle::WavesliceSurge,
    layer: *const WavesliceDisturbance,
    x_q16: i32,
    z_q16: i32,
    height: *mut i16,
) -> WavesliceStatus {
    let f = |s: &mut SurgeAnimator, t: &Ticking, regions: [Region; 2]| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let out = unsafe { out_value(height, "height", &regions) }?;
        *out = layer::disturbed_height_at(s, &t.layer, x_q16, z_q16)?;
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { with_layer(surge, layer, f) }
}

/// The vertical velocity at `(x_q16, z_q16)` at the layer's tick, quanta per tick, into
/// `*velocity`: the disturbed height there at τ(tick) minus the one at τ(tick − 1), exactly
/// (the surge's clock is left at τ(tick)). At tick 0: `WAVESLICE_STATUS_FIRST_TICK`.
///
/// # Safety
/// `surge`, `layer` as in `waveslice_surge_disturbed_row`; `velocity` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_velocity_at(
    surge: *mut crate::handle::WavesliceSurge,
    layer: *const WavesliceDisturbance,
    x_q16: i32,
    z_q16: i32,
    velocity: *mut i32,
) -> WavesliceStatus {
    let f = |s: &mut SurgeAnimator, t: &Ticking, regions: [Region; 2]| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let out = unsafe { out_value(velocity, "velocity", &regions) }?;
        *out = layer::velocity_at(s, &t.layer, t.clock, t.tick, x_q16, z_q16)?;
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { with_layer(surge, layer, f) }
}

/// The mean disturbed height over `[x − rx, x + rx] × [z − rz, z + rz]` (Q16.16 mesh cells:
/// the mesh cells whose centres lie inside, rounded half up) into `*height`; a half-size
/// outside `0..=` the mesh's extent: `WAVESLICE_STATUS_FOOTPRINT_OUT_OF_RANGE`.
///
/// # Safety
/// `surge`, `layer` as in `waveslice_surge_disturbed_row`; `height` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_surge_footprint_height(
    surge: *mut crate::handle::WavesliceSurge,
    layer: *const WavesliceDisturbance,
    x_q16: i32,
    z_q16: i32,
    rx_q16: i32,
    rz_q16: i32,
    height: *mut i16,
) -> WavesliceStatus {
    let f = |s: &mut SurgeAnimator, t: &Ticking, regions: [Region; 2]| -> Result<(), Failure> {
        // SAFETY: the function's contract.
        let out = unsafe { out_value(height, "height", &regions) }?;
        *out = layer::footprint_height(s, &t.layer, x_q16, z_q16, rx_q16, rz_q16)?;
        Ok(())
    };
    // SAFETY: the function's contract.
    unsafe { with_layer(surge, layer, f) }
}

/// The code of the last failure recorded in the layer handle (`WAVESLICE_STATUS_OK` if none),
/// or why the storage has none.
///
/// # Safety
/// `storage` is NULL or points to a `WavesliceDisturbance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_last_error(
    storage: *const WavesliceDisturbance,
) -> WavesliceStatus {
    // SAFETY: the function's contract.
    unsafe { scene::last_error::<DisturbanceKind>(storage) }
}

/// The message of the layer handle's last failure into `buf` (as
/// `waveslice_surge_last_error_message`).
///
/// # Safety
/// `storage` as in `waveslice_disturbance_last_error`; `buf` NULL or `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn waveslice_disturbance_last_error_message(
    storage: *const WavesliceDisturbance,
    buf: *mut c_char,
    len: usize,
) -> usize {
    // SAFETY: the function's contract.
    unsafe { scene::last_error_message::<DisturbanceKind>(storage, buf, len) }
}

/// Bytes of its storage a disturbance handle uses (at most `sizeof(WavesliceDisturbance)`).
#[unsafe(no_mangle)]
pub extern "C" fn waveslice_disturbance_storage_used() -> usize {
    handle::slot_size::<DisturbanceKind>()
}

impl From<MotionError> for Failure {
    fn from(e: MotionError) -> Failure {
        match e {
            MotionError::Query(q) => Failure::Query(q),
            other => Failure::Motion(other),
        }
    }
}
