//! The disturbance layer through the C API: the scripted sequence of `waveslice_goldens`
//! replayed with the exported functions gives `GOLDEN_DISTURBANCE` (the Rust core's digest,
//! which the Cortex-M4 firmware reproduces), and every bad input has its code and message.

use std::mem::size_of;
use std::ptr::{null, null_mut};

use waveslice_capi::*;
use waveslice_goldens::*;

use crate::api::{N, SurgeHandle, TINY};

/// A disturbance handle on the heap, opened for `surge`'s scene with the script's clock.
struct LayerHandle(Box<WavesliceDisturbance>);

impl LayerHandle {
    fn open(
        surge: &mut SurgeHandle,
        tau_per_tick_q16: u32,
        damping_q16: u32,
    ) -> Result<LayerHandle, WavesliceStatus> {
        let (mut info, mut settings) = (std::mem::MaybeUninit::uninit(), std::mem::MaybeUninit::uninit());
        // SAFETY: an open handle and one writable struct each.
        unsafe {
            assert_eq!(waveslice_surge_info(surge.ptr(), info.as_mut_ptr()), WavesliceStatus::Ok);
            assert_eq!(waveslice_surge_settings(surge.ptr(), settings.as_mut_ptr()), WavesliceStatus::Ok);
        }
        // SAFETY: both were written just above.
        let (info, settings) = unsafe { (info.assume_init(), settings.assume_init()) };
        Self::open_with(&info, &settings, tau_per_tick_q16, damping_q16)
    }

    fn open_with(
        info: &WavesliceInfo,
        settings: &WavesliceSettings,
        tau_per_tick_q16: u32,
        damping_q16: u32,
    ) -> Result<LayerHandle, WavesliceStatus> {
        let mut storage = Box::new(WavesliceDisturbance::zeroed());
        // SAFETY: a whole storage struct and one struct each.
        let status = unsafe {
            waveslice_disturbance_open(
                &mut *storage,
                size_of::<WavesliceDisturbance>(),
                info,
                settings,
                tau_per_tick_q16,
                damping_q16,
            )
        };
        if status == WavesliceStatus::Ok { Ok(LayerHandle(storage)) } else { Err(status) }
    }

    fn ptr(&mut self) -> *mut WavesliceDisturbance {
        &mut *self.0
    }

    fn message(&mut self) -> String {
        let mut buf = [0u8; 512];
        // SAFETY: a handle and 512 writable bytes.
        let n = unsafe {
            waveslice_disturbance_last_error_message(self.ptr(), buf.as_mut_ptr().cast(), buf.len())
        };
        String::from_utf8_lossy(&buf[..n.min(511)]).into_owned()
    }
}

/// Applies an input of the script; its two digest words as `waveslice_goldens::apply` gives them.
fn apply_c(layer: &mut LayerHandle, input: DisturbInput) -> [u32; 2] {
    let mut report = WavesliceLayerReport::default();
    let status = match input {
        // SAFETY: an open handle and one report.
        DisturbInput::Impulse { x_q16, z_q16, radius_q16, strength } => unsafe {
            waveslice_disturbance_impulse(layer.ptr(), x_q16, z_q16, radius_q16, strength, &mut report)
        },
        DisturbInput::Mover { slot, mover } => {
            let m = mover.map(|m| WavesliceMover {
                x_q16: m.x_q16,
                z_q16: m.z_q16,
                vx_q16: m.vx_q16,
                vz_q16: m.vz_q16,
                radius_q16: m.radius_q16,
                strength: m.strength,
            });
            let ptr = m.as_ref().map_or(null(), |m| m as *const WavesliceMover);
            // SAFETY: an open handle; `ptr` NULL or one struct.
            unsafe { waveslice_disturbance_set_mover(layer.ptr(), slot as u32, ptr) }
        }
    };
    if status == WavesliceStatus::Ok { [report.cells, report.saturated] } else { [u32::MAX, 0] }
}

/// `waveslice_goldens::disturbance_digest`, every step through the C API.
fn digest_through_the_api() -> u64 {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let mut layer = LayerHandle::open(&mut surge, DISTURB_TAU_PER_TICK_Q16, DISTURB_DAMPING_Q16).unwrap();
    let mut h = FNV_OFFSET;
    for tick in 0..=DISTURB_TICKS {
        if tick > 0 {
            let mut r = WavesliceLayerReport::default();
            let mut tau = 0u32;
            // SAFETY: open handles, one report, one τ.
            unsafe {
                assert_eq!(waveslice_disturbance_step(layer.ptr(), &mut r), WavesliceStatus::Ok);
                assert_eq!(
                    waveslice_disturbance_tick(layer.ptr(), 0, null_mut(), &mut tau),
                    WavesliceStatus::Ok
                );
            }
            surge.set_clock(tau);
            h = fnv1a64(h, &r.saturated.to_le_bytes());
            h = fnv1a64(h, &r.movers_left.to_le_bytes());
        }
        for &(_, input) in DISTURB_SCRIPT.iter().filter(|(t, _)| *t == tick) {
            for word in apply_c(&mut layer, input) {
                h = fnv1a64(h, &word.to_le_bytes());
            }
        }
        let mut row = [0i16; N];
        for m in 0..16u32 {
            // SAFETY: open handles and N heights.
            let status = unsafe {
                waveslice_surge_disturbed_row(
                    surge.ptr(),
                    layer.ptr(),
                    m,
                    row.as_mut_ptr(),
                    row.len(),
                    null_mut(),
                )
            };
            assert_eq!(status, WavesliceStatus::Ok);
            for v in row {
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
        if tick % 8 == 0 {
            for (x, z) in DISTURB_PROBES {
                let (mut v, mut f) = (0i32, 0i16);
                // SAFETY: open handles and one output each.
                let (vs, fs) = unsafe {
                    (
                        waveslice_surge_velocity_at(surge.ptr(), layer.ptr(), x, z, &mut v),
                        waveslice_surge_footprint_height(
                            surge.ptr(),
                            layer.ptr(),
                            x,
                            z,
                            98_304,
                            49_152,
                            &mut f,
                        ),
                    )
                };
                let v = if vs == WavesliceStatus::Ok { v } else { i32::MIN };
                let f = if fs == WavesliceStatus::Ok { f } else { i16::MIN };
                h = fnv1a64(h, &v.to_le_bytes());
                h = fnv1a64(h, &f.to_le_bytes());
            }
        }
    }
    h
}

#[test]
fn the_scripted_disturbance_digest_through_the_api_is_the_golden() {
    assert_eq!(digest_through_the_api(), GOLDEN_DISTURBANCE);
}

#[test]
fn the_disturbed_height_at_is_the_surge_plus_the_layer() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let mut layer = LayerHandle::open(&mut surge, DISTURB_TAU_PER_TICK_Q16, 0).unwrap();
    // SAFETY: an open handle.
    let status =
        unsafe { waveslice_disturbance_impulse(layer.ptr(), 8 << 16, 8 << 16, 4 << 16, 3000, null_mut()) };
    assert_eq!(status, WavesliceStatus::Ok);
    for (x, z) in [(8 << 16, 8 << 16), (3 << 16, 11 << 16), (123_456, 654_321)] {
        let (mut d, mut v) = (0i16, 0i16);
        let base = surge.height_at(x, z).unwrap();
        // SAFETY: open handles and one output each.
        unsafe {
            assert_eq!(
                waveslice_surge_disturbed_height_at(surge.ptr(), layer.ptr(), x, z, &mut d),
                WavesliceStatus::Ok
            );
            assert_eq!(waveslice_disturbance_value_at(layer.ptr(), x, z, &mut v), WavesliceStatus::Ok);
        }
        assert_eq!(d as i32, (base as i32 + v as i32).clamp(-32768, 32767));
    }
}

#[test]
fn bad_inputs_give_their_codes_and_the_cores_messages() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    // A tick so long that the Courant number passes 1: refused at open, named.
    let e = LayerHandle::open(&mut surge, u32::MAX, 0).err();
    assert_eq!(e, Some(WavesliceStatus::DisturbanceCourant));
    let mut failed = Box::new(WavesliceDisturbance::zeroed());
    let mut info = std::mem::MaybeUninit::uninit();
    let mut settings = std::mem::MaybeUninit::uninit();
    // SAFETY: an open handle and one writable struct each.
    unsafe {
        waveslice_surge_info(surge.ptr(), info.as_mut_ptr());
        waveslice_surge_settings(surge.ptr(), settings.as_mut_ptr());
    }
    // SAFETY: written above.
    let (info, settings) = unsafe { (info.assume_init(), settings.assume_init()) };
    // SAFETY: a whole storage and one struct each.
    let status = unsafe {
        waveslice_disturbance_open(
            &mut *failed,
            size_of::<WavesliceDisturbance>(),
            &info,
            &settings,
            u32::MAX,
            0,
        )
    };
    assert_eq!(status, WavesliceStatus::DisturbanceCourant);
    let mut failed = LayerHandle(failed);
    let text = failed.message();
    assert!(text.contains("Courant number") && text.contains("bound 1"), "{text}");
    // Other open failures.
    let rows = WavesliceInfo { rows: 12, ..info };
    assert_eq!(
        LayerHandle::open_with(&rows, &settings, 1 << 15, 0).err(),
        Some(WavesliceStatus::DisturbanceGrid)
    );
    let dry = WavesliceInfo { rest_level: 0.0, ..info };
    assert_eq!(
        LayerHandle::open_with(&dry, &settings, 1 << 15, 0).err(),
        Some(WavesliceStatus::DisturbanceScale)
    );
    assert_eq!(
        LayerHandle::open_with(&info, &settings, 1 << 15, 5000).err(),
        Some(WavesliceStatus::DisturbanceDamping)
    );
    let wide = WavesliceInfo { columns: 32, ..info };
    assert_eq!(
        LayerHandle::open_with(&wide, &settings, 1 << 15, 0).err(),
        Some(WavesliceStatus::SizeMismatch)
    );
    // SAFETY: NULL info: refused.
    let status = unsafe {
        waveslice_disturbance_open(
            &mut *Box::new(WavesliceDisturbance::zeroed()),
            size_of::<WavesliceDisturbance>(),
            null(),
            &settings,
            1,
            0,
        )
    };
    assert_eq!(status, WavesliceStatus::NullPointer);

    let mut layer = LayerHandle::open(&mut surge, DISTURB_TAU_PER_TICK_Q16, 0).unwrap();
    let impulse = |layer: &mut LayerHandle, x, z, r, s| {
        // SAFETY: an open handle.
        unsafe { waveslice_disturbance_impulse(layer.ptr(), x, z, r, s, null_mut()) }
    };
    assert_eq!(impulse(&mut layer, 17 << 16, 0, 2 << 16, 10), WavesliceStatus::SourceOutsideMesh);
    assert!(layer.message().contains("outside the mesh"), "{}", layer.message());
    assert_eq!(impulse(&mut layer, 0, 0, 1 << 16, 10), WavesliceStatus::SourceRadius);
    assert!(layer.message().contains("allowed: 2..=8 cells"), "{}", layer.message());
    assert_eq!(impulse(&mut layer, 0, 0, 2 << 16, 20_000), WavesliceStatus::SourceStrength);
    let fast =
        WavesliceMover { x_q16: 0, z_q16: 0, vx_q16: 5 << 16, vz_q16: 0, radius_q16: 2 << 16, strength: 1 };
    // SAFETY: an open handle and one struct.
    assert_eq!(
        unsafe { waveslice_disturbance_set_mover(layer.ptr(), 0, &fast) },
        WavesliceStatus::SourceVelocity
    );
    // SAFETY: an open handle; NULL clears.
    assert_eq!(
        unsafe { waveslice_disturbance_set_mover(layer.ptr(), 9, null()) },
        WavesliceStatus::SourceSlot
    );
    let mut v = 0i32;
    // SAFETY: open handles and one output.
    let status = unsafe { waveslice_surge_velocity_at(surge.ptr(), layer.ptr(), 1 << 16, 1 << 16, &mut v) };
    assert_eq!(status, WavesliceStatus::FirstTick);
    let mut f = 0i16;
    // SAFETY: open handles and one output.
    let status = unsafe {
        waveslice_surge_footprint_height(surge.ptr(), layer.ptr(), 1 << 16, 1 << 16, -1, 0, &mut f)
    };
    assert_eq!(status, WavesliceStatus::FootprintOutOfRange);
    // A layer storage passed as the surge, or never opened: not open.
    let zero = Box::new(WavesliceDisturbance::zeroed());
    // SAFETY: a surge handle and a zeroed (not open) storage.
    let status = unsafe { waveslice_surge_disturbed_height_at(surge.ptr(), &*zero, 0, 0, &mut f) };
    assert_eq!(status, WavesliceStatus::NotOpen);
    // A tick past the clock's range.
    let mut tau = 0u32;
    // SAFETY: an open handle and one output.
    let status = unsafe { waveslice_disturbance_tick(layer.ptr(), u64::MAX, null_mut(), &mut tau) };
    assert_eq!(status, WavesliceStatus::TickOutOfRange);
    // Every new code has a fixed text.
    for code in 60..=72 {
        // SAFETY: a static NUL-terminated string.
        let text = unsafe { std::ffi::CStr::from_ptr(waveslice_error_message(code)) }.to_str().unwrap();
        assert!(!text.starts_with("unknown"), "code {code}: {text}");
    }
    assert!(waveslice_disturbance_storage_used() <= size_of::<WavesliceDisturbance>());
}
