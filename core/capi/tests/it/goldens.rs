//! The determinism goldens (tests/goldens), computed through the C API: what the C example
//! and the C firmware print must be these, and these are the Rust core's.

use std::mem::size_of;
use std::ptr::{null, null_mut};

use waveslice_capi::*;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, HeightField, Settings, Surge};
use waveslice_goldens::*;

use crate::api::{M, N, SurgeHandle, TINY, TINY_RIPPLE, TINY_WHIRLPOOL};

#[test]
fn the_heights_digest_through_the_api_is_the_golden() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let mut h = FNV_OFFSET;
    for tau in DIGEST_CLOCKS {
        surge.set_clock(tau);
        for v in surge.fill() {
            h = fnv1a64(h, &v.to_le_bytes());
        }
    }
    assert_eq!(h, GOLDEN_HEIGHTS, "{h:#018x}");
}

#[test]
fn the_height_at_digest_through_the_api_is_the_golden() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let mut h = FNV_OFFSET;
    for tau in DIGEST_CLOCKS {
        surge.set_clock(tau);
        for j in 0..QUERY_GRID as i32 {
            for i in 0..QUERY_GRID as i32 {
                let v = surge.height_at(i * QUERY_GRID_STEP_Q16, j * QUERY_GRID_STEP_Q16).unwrap();
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }
    assert_eq!(h, GOLDEN_HEIGHT_AT, "{h:#018x}");
}

#[test]
fn the_splash_digest_through_the_api_is_the_golden() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    assert_eq!(WAVESLICE_SPLASH_CAPACITY, DIGEST_SPLASH_CAPACITY, "the default capacity is the digest's");
    let s = DIGEST_SPLASHES;
    let settings = WavesliceSplashSettings {
        per_spawn: s.per_spawn,
        radius: s.radius,
        velocity_jitter: s.velocity_jitter,
        lifetime_q16: s.lifetime.to_bits(),
        gravity: s.gravity,
        seed: s.seed,
    };
    let mut store = Box::new(WavesliceSplashes::zeroed());
    let store = &mut *store as *mut WavesliceSplashes;
    // SAFETY: a whole storage struct and one settings struct.
    let status = unsafe { waveslice_splashes_open(store, size_of::<WavesliceSplashes>(), &settings) };
    assert_eq!(status, WavesliceStatus::Ok);
    let mut h = FNV_OFFSET;
    let mut positions = vec![WavesliceSplashPosition::default(); WAVESLICE_SPLASH_CAPACITY];
    for (tick, tau) in DIGEST_CLOCKS.into_iter().enumerate() {
        surge.set_clock(tau);
        let (mut live, mut dropped, mut count) = (0u32, 0u32, 0usize);
        // SAFETY: open handles, and outputs of the lengths given.
        unsafe {
            assert_eq!(
                waveslice_splashes_advance(store, DIGEST_SPLASH_STEP_Q16, null_mut()),
                WavesliceStatus::Ok
            );
            assert_eq!(
                waveslice_splashes_spawn(store, surge.ptr(), tick as u32, null_mut()),
                WavesliceStatus::Ok
            );
            assert_eq!(waveslice_splashes_count(store, &mut live, &mut dropped), WavesliceStatus::Ok);
            let status =
                waveslice_splashes_positions(store, positions.as_mut_ptr(), positions.len(), &mut count);
            assert_eq!(status, WavesliceStatus::Ok);
        }
        assert_eq!(count, live as usize);
        h = fnv1a64(h, &live.to_le_bytes());
        h = fnv1a64(h, &dropped.to_le_bytes());
        for p in &positions[..count] {
            h = fnv1a64(h, &(p.slice as u16).to_le_bytes());
            for c in [p.x, p.y, p.z] {
                h = fnv1a64(h, &c.to_le_bytes());
            }
        }
    }
    assert_eq!(h, GOLDEN_SPLASHES, "{h:#018x}");
}

/// `field_digest` of the tests crate, through `open`, `set_clock` and `fill` of one kind.
macro_rules! scene_digest {
    ($storage:ty, $open:ident, $set_clock:ident, $fill:ident, $blob:expr, $columns:expr, $rows:expr) => {{
        let mut storage = Box::new(<$storage>::zeroed());
        let storage = &mut *storage as *mut $storage;
        let blob: &[u8] = $blob;
        // SAFETY: a whole storage struct, a 'static blob.
        let status = unsafe { $open(storage, size_of::<$storage>(), blob.as_ptr(), blob.len(), null()) };
        assert_eq!(status, WavesliceStatus::Ok);
        let mut field = vec![0i16; $columns * $rows];
        let mut h = FNV_OFFSET;
        for tau in DIGEST_CLOCKS {
            // SAFETY: an open handle and a whole field.
            unsafe {
                assert_eq!($set_clock(storage, tau), WavesliceStatus::Ok);
                assert_eq!($fill(storage, field.as_mut_ptr(), field.len(), null_mut()), WavesliceStatus::Ok);
            }
            for v in &field {
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
        h
    }};
}

#[test]
fn the_ripple_and_whirlpool_digests_through_the_api_are_the_goldens() {
    assert_eq!(WAVESLICE_RIPPLE_RING_ROWS, TINY_RIPPLE_RING, "the default ring is the digest's");
    let ripple = scene_digest!(
        WavesliceRipple,
        waveslice_ripple_open,
        waveslice_ripple_set_clock,
        waveslice_ripple_fill,
        TINY_RIPPLE,
        WAVESLICE_RIPPLE_COLUMNS,
        WAVESLICE_RIPPLE_ROWS
    );
    assert_eq!(ripple, GOLDEN_RIPPLE, "{ripple:#018x}");
    let whirlpool = scene_digest!(
        WavesliceWhirlpool,
        waveslice_whirlpool_open,
        waveslice_whirlpool_set_clock,
        waveslice_whirlpool_fill,
        TINY_WHIRLPOOL,
        WAVESLICE_WHIRLPOOL_COLUMNS,
        WAVESLICE_WHIRLPOOL_ROWS
    );
    assert_eq!(whirlpool, GOLDEN_WHIRLPOOL, "{whirlpool:#018x}");
}

#[test]
fn rows_normals_splashes_and_info_are_the_cores() {
    let blob = Blob::new_checked(TINY).unwrap();
    let mut core = Surge::<N, M, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let scale = core.slope_scale();
    let mut surge = SurgeHandle::open(TINY).unwrap();
    for tau in DIGEST_CLOCKS {
        core.set_clock(U16F16::from_bits(tau));
        surge.set_clock(tau);
        for m in 0..M {
            let (mut row, mut want) = ([0i16; N], [0i16; N]);
            let mut empty = u32::MAX;
            // SAFETY: an open handle, a row of N heights, one count.
            let status =
                unsafe { waveslice_surge_row(surge.ptr(), m as u32, row.as_mut_ptr(), N, &mut empty) };
            assert_eq!(status, WavesliceStatus::Ok);
            assert_eq!(empty, core.row(m, &mut want).unwrap().empty_cells);
            assert_eq!(row, want, "row {m} at {tau}");
            let mut normals = [0i16; 3 * N];
            let mut want = [[0i16; 3]; N];
            // SAFETY: an open handle and 3 N normal components.
            let status = unsafe {
                waveslice_surge_normals_row(surge.ptr(), m as u32, normals.as_mut_ptr(), 3 * N, null_mut())
            };
            assert_eq!(status, WavesliceStatus::Ok);
            core.normals_row(m, scale, &mut want).unwrap();
            assert_eq!(normals.as_slice(), want.as_flattened(), "normals of row {m} at {tau}");
        }
        let want: Vec<_> = (0..32).flat_map(|k| core.slice_splashes(k)).collect();
        let mut got = vec![WavesliceSplash::default(); want.len() + 3];
        let mut count = usize::MAX;
        // SAFETY: an open handle, `got.len()` splashes, one count.
        let status =
            unsafe { waveslice_surge_splashes(surge.ptr(), got.as_mut_ptr(), got.len(), &mut count) };
        assert_eq!(status, WavesliceStatus::Ok);
        assert_eq!(count, want.len());
        for (g, w) in got.iter().zip(&want) {
            let p = w.particle;
            assert_eq!((g.slice, g.x, g.y, g.vx, g.vy), (w.slice as u32, p.x, p.y, p.vx, p.vy));
        }
    }
    let mut info = std::mem::MaybeUninit::<WavesliceInfo>::uninit();
    // SAFETY: an open handle and one info struct.
    assert_eq!(unsafe { waveslice_surge_info(surge.ptr(), info.as_mut_ptr()) }, WavesliceStatus::Ok);
    // SAFETY: written by the call that succeeded.
    let info = unsafe { info.assume_init() };
    let f = blob.fields();
    assert_eq!((info.columns, info.rows, info.slices, info.frames), (16, 16, 32, f.frames));
    assert_eq!((info.noise_rows, info.splash_total), (f.noise_rows as u32, f.splash_total));
    assert_eq!((info.length_x, info.height_quantum), (f.length_x, f.height_quantum));
}

#[test]
fn settings_round_trip_and_change_the_frames() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let mut s = WavesliceSettings { fluctuation_q14: 0, policy: 9, speed_q16: 0 };
    // SAFETY: an open handle, one settings struct.
    assert_eq!(unsafe { waveslice_surge_settings(surge.ptr(), &mut s) }, WavesliceStatus::Ok);
    let defaults = Settings::from_blob(&Blob::new_checked(TINY).unwrap());
    assert_eq!(s.fluctuation_q14, defaults.fluctuation.to_bits());
    assert_eq!(s.speed_q16, defaults.speed.to_bits());
    assert_eq!(s.policy, WAVESLICE_POLICY_CLAMP);
    surge.set_clock(500_000);
    let before = surge.fill();
    let faster = WavesliceSettings { speed_q16: s.speed_q16 * 3, policy: WAVESLICE_POLICY_WRAP, ..s };
    // SAFETY: an open handle, one settings struct.
    assert_eq!(unsafe { waveslice_surge_set_settings(surge.ptr(), &faster) }, WavesliceStatus::Ok);
    let mut back = s;
    // SAFETY: as above.
    assert_eq!(unsafe { waveslice_surge_settings(surge.ptr(), &mut back) }, WavesliceStatus::Ok);
    assert_eq!(back, faster);
    surge.set_clock(500_000);
    assert_ne!(surge.fill(), before, "another speed shows other frames");
}
