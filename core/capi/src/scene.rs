//! What the three scenes' functions share: the C structs of settings and facts, and each
//! operation once, generic over the core's [`HeightField`]; `surge.rs`, `ripple.rs` and
//! `whirlpool.rs` hold only the exported functions, each a line that names its kind.

use core::ffi::c_char;
use core::fmt::Write as _;

use waveslice_core::fixed::types::{U2F14, U16F16};
use waveslice_core::{Blob, Found, FramePolicy, HeightField, RowReport, SettingsError, SlopeScale};

use crate::handle::{self, Kind, Region, blob_bytes, in_value, optional_out, out_slice, out_value};
use crate::status::{ApiError, Failure, TextBuffer, WavesliceStatus};

/// Policy code: clamp to the first or last frame.
pub const WAVESLICE_POLICY_CLAMP: u16 = 0;
/// Policy code: wrap modulo the number of frames.
pub const WAVESLICE_POLICY_WRAP: u16 = 1;

/// The run-time animation settings (eq. 5): the blob holds the defaults.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WavesliceSettings {
    /// Fluctuation F, Q2.14 (16384 = 1.0): 0..=16384 and F · max|N| <= 1 (constraint 6).
    pub fluctuation_q14: u16,
    /// What happens past the first or last frame: `WAVESLICE_POLICY_CLAMP` or
    /// `WAVESLICE_POLICY_WRAP`.
    pub policy: u16,
    /// Speed A, stored frames per noise row, Q16.16 (65536 = 1.0), more than 0.
    pub speed_q16: u32,
}

/// What a handle plays: its sizes and the blob's lengths and units.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavesliceInfo {
    /// Mesh columns N.
    pub columns: u32,
    /// Mesh rows M (of the output mesh).
    pub rows: u32,
    /// Real slices K.
    pub slices: u32,
    /// Stored frames S.
    pub frames: u32,
    /// Noise table rows T (the clock runs over 0..T noise rows, Q16.16).
    pub noise_rows: u32,
    /// Splash particles over all frames.
    pub splash_total: u32,
    /// Domain length along x, m.
    pub length_x: f64,
    /// Domain length along z, m.
    pub length_z: f64,
    /// Still-water height, m.
    pub rest_level: f64,
    /// Metres per height quantum (the unit of every height the handle writes).
    pub height_quantum: f64,
    /// Seconds between stored frames.
    pub frame_dt: f64,
}

/// A scene's animator as the C API drives it.
pub(crate) trait Scene<const N: usize>: HeightField<N> + Sized {
    /// The core's constructor.
    fn build(blob: Blob<&'static [u8]>, settings: waveslice_core::Settings) -> Result<Self, SettingsError>;
    /// The blob it plays (always `Some` for an animator the core built: a ripple has at
    /// least one direction).
    fn blob(&self) -> Option<&Blob<&'static [u8]>>;
    /// Real slices K.
    fn slices(&self) -> usize;
    /// Every row into `field` (`rows()` rows); the surge has a faster whole-field path.
    fn fill(&mut self, field: &mut [[i16; N]]) -> RowReport {
        let mut total = RowReport::default();
        for (m, row) in field.iter_mut().enumerate() {
            if let Ok(report) = self.row(m, row) {
                total.empty_cells += report.empty_cells;
            }
        }
        total
    }
}

/// An open scene handle's value: the animator and the slope scale of its normals (computed
/// once at open: it is the normals' only floating-point step).
#[derive(Debug)]
pub(crate) struct Animated<H> {
    pub(crate) animator: H,
    scale: SlopeScale,
}

/// The core's settings from the C struct (the policy code checked).
fn core_settings(s: &WavesliceSettings) -> Result<waveslice_core::Settings, SettingsError> {
    let policy = match s.policy {
        WAVESLICE_POLICY_CLAMP => FramePolicy::Clamp,
        WAVESLICE_POLICY_WRAP => FramePolicy::Wrap,
        other => {
            return Err(SettingsError::OutOfRange {
                field: "policy",
                found: Found::Int(other as i64),
                allowed: "0 (WAVESLICE_POLICY_CLAMP) or 1 (WAVESLICE_POLICY_WRAP)",
            });
        }
    };
    Ok(waveslice_core::Settings {
        fluctuation: U2F14::from_bits(s.fluctuation_q14),
        speed: U16F16::from_bits(s.speed_q16),
        policy,
    })
}

fn c_settings(s: waveslice_core::Settings) -> WavesliceSettings {
    WavesliceSettings {
        fluctuation_q14: s.fluctuation.to_bits(),
        policy: match s.policy {
            FramePolicy::Clamp => WAVESLICE_POLICY_CLAMP,
            FramePolicy::Wrap => WAVESLICE_POLICY_WRAP,
        },
        speed_q16: s.speed.to_bits(),
    }
}

/// Opens a scene handle on `blob` with `settings` (NULL: the blob's defaults).
///
/// # Safety
/// The exported open function's contract (see the header): `storage` points to
/// `storage_size` writable bytes, `blob` to `blob_len` bytes that outlive the handle,
/// `settings` to one struct; each may be NULL.
pub(crate) unsafe fn open<K, H, const N: usize>(
    storage: *mut K::Storage,
    storage_size: usize,
    blob: *const u8,
    blob_len: usize,
    settings: *const WavesliceSettings,
) -> WavesliceStatus
where
    K: Kind<Value = Animated<H>>,
    H: Scene<N>,
{
    let f = |region: Region| -> Result<Animated<H>, Failure> {
        // SAFETY: the caller's contract.
        let bytes = unsafe { blob_bytes(blob, blob_len, region) }?;
        let blob = Blob::new_checked(bytes)?;
        let settings = if settings.is_null() {
            waveslice_core::Settings::from_blob(&blob)
        } else {
            // SAFETY: the caller's contract.
            core_settings(unsafe { in_value(settings, "settings") }?)?
        };
        let animator = H::build(blob, settings)?;
        let scale = SlopeScale::new(blob.fields(), N as u32, animator.rows() as u32);
        Ok(Animated { animator, scale })
    };
    // SAFETY: the caller's contract.
    unsafe { handle::open::<K>(storage, storage_size, f) }
}

/// Defines an operation on an open scene handle, as the exported functions of every scene
/// call it: `pub(crate) unsafe fn NAME<K, H, const N: usize>(storage: *mut K::Storage, ARGS)
/// -> WavesliceStatus`, generic over the handle's kind `K`, its animator `H` and its columns
/// N, whose body runs on the handle's open value `a` (with `region`, the storage's bytes)
/// through [`handle::call`], which checks the storage and records a failure in it.
macro_rules! operation {
    (
        $(#[$doc:meta])*
        fn $name:ident($storage:ident $(, $arg:ident: $ty:ty)* $(,)?) |$a:ident, $region:ident| $body:block
    ) => {
        $(#[$doc])*
        pub(crate) unsafe fn $name<K, H, const N: usize>(
            $storage: *mut K::Storage
            $(, $arg: $ty)*
        ) -> WavesliceStatus
        where
            K: Kind<Value = Animated<H>>,
            H: Scene<N>,
        {
            let f = |$a: &mut Animated<H>, $region: Region| -> Result<(), Failure> { $body };
            // SAFETY: the caller's contract.
            unsafe { handle::call::<K>($storage, f) }
        }
    };
}

operation! {
    /// Sets the clock, τ in noise rows, Q16.16.
    ///
    /// # Safety
    /// `storage` is NULL or points to a whole storage struct of kind `K`.
    fn set_clock(storage, tau_q16: u32) |a, _region| {
        a.animator.set_clock(U16F16::from_bits(tau_q16));
        Ok(())
    }
}

operation! {
    /// Writes the current settings.
    ///
    /// # Safety
    /// `storage` as [`set_clock`]; `out` NULL or pointing to one writable struct.
    fn settings(storage, out: *mut WavesliceSettings) |a, region| {
        // SAFETY: the caller's contract.
        let out = unsafe { out_value(out, "settings", &[region]) }?;
        *out = c_settings(a.animator.settings());
        Ok(())
    }
}

operation! {
    /// Replaces F, A and the policy (checked against every noise table of the blob).
    ///
    /// # Safety
    /// `storage` as [`set_clock`]; `settings` NULL or pointing to one struct.
    fn set_settings(storage, settings: *const WavesliceSettings) |a, _region| {
        // SAFETY: the caller's contract.
        let settings = core_settings(unsafe { in_value(settings, "settings") }?)?;
        Ok(a.animator.set_settings(settings)?)
    }
}

operation! {
    /// Writes what the handle plays.
    ///
    /// # Safety
    /// `storage` as [`set_clock`]; `out` NULL or pointing to one writable struct.
    fn info(storage, out: *mut WavesliceInfo) |a, region| {
        // SAFETY: the caller's contract.
        let out = unsafe { out_value(out, "info", &[region]) }?;
        let Some(blob) = a.animator.blob() else { return Err(ApiError::NotOpen { kind: K::NAME }.into()) };
        let fields = blob.fields();
        *out = WavesliceInfo {
            columns: N as u32,
            rows: a.animator.rows() as u32,
            slices: a.animator.slices() as u32,
            frames: fields.frames,
            noise_rows: fields.noise_rows as u32,
            splash_total: fields.splash_total,
            length_x: fields.length_x,
            length_z: fields.length_z,
            rest_level: fields.rest_level,
            height_quantum: fields.height_quantum,
            frame_dt: fields.frame_dt,
        };
        Ok(())
    }
}

operation! {
    /// Reconstructs mesh row `m` into `heights` (`len >= N`; N entries written).
    ///
    /// # Safety
    /// `storage` as [`set_clock`]; `heights` NULL or pointing to `len` writable values;
    /// `empty_cells` NULL or pointing to one.
    fn row(storage, m: u32, heights: *mut i16, len: usize, empty_cells: *mut u32) |a, region| {
        let out = Out { values: heights, len, count: N, name: "heights", empty_cells };
        // SAFETY: the caller's contract.
        unsafe {
            write_out(out, region, |out| {
                let row: &mut [i16; N] = out.try_into().map_err(|_| short("heights", N, len))?;
                Ok(a.animator.row(m as usize, row)?)
            })
        }
    }
}

operation! {
    /// Reconstructs every row into `field` (row-major, `len >= N · M`; N · M entries written).
    ///
    /// # Safety
    /// As [`row`], with `field` for `heights`.
    fn fill(storage, field: *mut i16, len: usize, empty_cells: *mut u32) |a, region| {
        let out = Out { values: field, len, count: N * a.animator.rows(), name: "field", empty_cells };
        // SAFETY: the caller's contract.
        unsafe {
            write_out(out, region, |out| {
                let (rows, _) = out.as_chunks_mut::<N>();
                Ok(a.animator.fill(rows))
            })
        }
    }
}

operation! {
    /// The height at `(x_q16, z_q16)` (Q16.16 cells) into `height`.
    ///
    /// # Safety
    /// `storage` as [`set_clock`]; `height` NULL or pointing to one writable value.
    fn height_at(storage, x_q16: i32, z_q16: i32, height: *mut i16) |a, region| {
        // SAFETY: the caller's contract.
        let out = unsafe { out_value(height, "height", &[region]) }?;
        *out = a.animator.height_at(x_q16, z_q16)?;
        Ok(())
    }
}

operation! {
    /// The unit normals of row `m`, Q1.14 `(x, y, z)` per cell, into `normals` (`len >= 3 N`
    /// values; 3 N written).
    ///
    /// # Safety
    /// As [`row`], with `normals` for `heights`.
    fn normals_row(storage, m: u32, normals: *mut i16, len: usize, empty_cells: *mut u32) |a, region| {
        let out = Out { values: normals, len, count: 3 * N, name: "normals", empty_cells };
        // SAFETY: the caller's contract.
        unsafe {
            write_out(out, region, |out| {
                let (cells, _) = out.as_chunks_mut::<3>();
                let cells: &mut [[i16; 3]; N] = cells.try_into().map_err(|_| short("normals", 3 * N, len))?;
                Ok(a.animator.normals_row(m as usize, a.scale, cells)?)
            })
        }
    }
}

/// The out-parameters of an operation that writes heights or normals: `count` of the `len`
/// values at `values` (the argument `name`), and the optional count of empty cells.
struct Out {
    values: *mut i16,
    len: usize,
    count: usize,
    name: &'static str,
    empty_cells: *mut u32,
}

/// What [`row`], [`fill`] and [`normals_row`] share: `out.count` of the `out.len` values
/// checked writable and clear of the storage's `region`, the empty-cells out-parameter checked
/// clear of both, then `write` into the values and its report's empty cells into the
/// out-parameter.
///
/// # Safety
/// `out.values` NULL or pointing to `out.len` writable values; `out.empty_cells` NULL or
/// pointing to one.
unsafe fn write_out(
    out: Out,
    region: Region,
    write: impl FnOnce(&mut [i16]) -> Result<RowReport, Failure>,
) -> Result<(), Failure> {
    let Out { values, len, count, name, empty_cells } = out;
    // SAFETY: the caller's contract.
    let values = unsafe { out_slice(values, len, count, name, &[region]) }?;
    let values_region = Region::of(values.as_ptr(), count, name);
    // SAFETY: the caller's contract.
    let empty = unsafe { optional_out(empty_cells, "empty_cells", &[region, values_region]) }?;
    let report = write(values)?;
    if let Some(empty) = empty {
        *empty = report.empty_cells;
    }
    Ok(())
}

fn short(argument: &'static str, needed: usize, got: usize) -> Failure {
    Failure::Api(ApiError::BufferTooShort { argument, needed, got })
}

/// The code of the last failure recorded in `storage` (`WAVESLICE_STATUS_OK` if none).
///
/// # Safety
/// `storage` is NULL or points to a whole storage struct of kind `K`.
pub(crate) unsafe fn last_error<K: Kind>(storage: *const K::Storage) -> WavesliceStatus {
    // SAFETY: the caller's contract.
    unsafe { handle::last_failure::<K>(storage) }.map_or(WavesliceStatus::Ok, |f| f.status())
}

/// Writes the message of the last failure recorded in `storage` (the core's text, with the
/// values it found) into `buf`, NUL-terminated and cut to `len` bytes; returns the length of
/// the whole message (without the NUL), as `snprintf` does.
///
/// # Safety
/// `storage` as [`last_error`]; `buf` NULL or pointing to `len` writable bytes.
pub(crate) unsafe fn last_error_message<K: Kind>(
    storage: *const K::Storage,
    buf: *mut c_char,
    len: usize,
) -> usize {
    // SAFETY: the caller's contract.
    let failure = unsafe { handle::last_failure::<K>(storage) };
    let storage = Region::of(storage, 1, "storage");
    // A NULL or empty buffer (or one over the storage) only counts.
    // SAFETY: the caller's contract.
    let bytes = unsafe { out_slice(buf.cast::<u8>(), len, len, "buf", &[storage]) }.unwrap_or(&mut []);
    let mut text = TextBuffer::new(bytes);
    let _ = match failure {
        Some(failure) => write!(text, "{failure}"),
        None => write!(text, "no error"),
    };
    text.needed
}
