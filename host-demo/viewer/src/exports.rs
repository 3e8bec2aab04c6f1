//! The `extern "C"` functions `page/viewer.js` calls: numbers in and out, pointers into the
//! module's linear memory for the buffers.
//!
//! Each export is a thin wrapper over one [`Viewer`] per thread (the wasm module has one
//! thread; on the host every test thread gets its own). Status codes are [`Status`] as
//! `i32`; after a non-zero one, [`ws_error_message`] and [`ws_error_len`] give the text
//! (for a file that is not a blob, the core's parse error).
//!
//! The lint wall: `#[unsafe(no_mangle)]` is the only reason these functions concern
//! `unsafe_code` (an exported symbol could clash with another of the same name at link time;
//! the `ws_` prefix keeps them apart). Each carries `#[allow(unsafe_code)]` for that attribute
//! and nothing else: no function here dereferences a pointer, they only hand out
//! `as_ptr()` of buffers the [`Viewer`] owns. The page reads them through typed-array views
//! at once, before the next call that can reallocate them (`ws_blob_buffer`, `ws_load`,
//! `ws_frame`).

use std::cell::RefCell;

use crate::{Status, Viewer};

thread_local! {
    static VIEWER: RefCell<Viewer> = const { RefCell::new(Viewer::new()) };
}

/// Runs `f` on this thread's viewer (the exports' state; the unit tests read it through this).
pub fn with_viewer<R>(f: impl FnOnce(&mut Viewer) -> R) -> R {
    VIEWER.with_borrow_mut(f)
}

/// A zeroed buffer of `len` bytes for the next blob: the page copies the file there, then
/// calls [`ws_load`]. Null if `len` exceeds [`crate::MAX_BLOB_BYTES`] or cannot be allocated
/// (the message says which).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_blob_buffer(len: u32) -> *mut u8 {
    with_viewer(|v| v.blob_buffer(len).map_or(core::ptr::null_mut(), |b| b.as_mut_ptr()))
}

/// Parses the bytes written to [`ws_blob_buffer`] and builds the blob's animator with its
/// default settings: 0, or a [`Status`] code with a message.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_load() -> i32 {
    with_viewer(|v| v.load()) as i32
}

/// The message of the last failed call (UTF-8, [`ws_error_len`] bytes).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_error_message() -> *const u8 {
    with_viewer(|v| v.error_message().as_ptr())
}

/// Bytes of [`ws_error_message`].
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_error_len() -> u32 {
    with_viewer(|v| v.error_message().len() as u32)
}

/// Replaces F (Q2.14 bits, 0..=16384), A (Q16.16 bits, frames per noise row) and the policy
/// (0 clamp, 1 wrap), checked by the core: 0, or a [`Status`] code with a message (the
/// previous settings stay).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_set_settings(fluctuation_q14: u32, speed_q16: u32, policy: u32) -> i32 {
    with_viewer(|v| v.set_settings(fluctuation_q14, speed_q16, policy)) as i32
}

/// Plays the loaded blob at clock `tau_q16` (noise rows, Q16.16): a pointer to
/// `ws_columns() · ws_rows()` `i16` heights, row-major (height quanta from the rest level), or
/// null with a message if no blob is loaded.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_frame(tau_q16: u32) -> *const i16 {
    with_viewer(|v| match v.frame(tau_q16) {
        Status::Ok => v.heights().as_ptr(),
        _ => core::ptr::null(),
    })
}

/// The last frame's empty cells, one byte per cell like [`ws_frame`]'s heights (1: the window
/// held no particle, and the core put the cell at the rest level).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_empty() -> *const u8 {
    with_viewer(|v| v.empty().as_ptr().cast::<u8>())
}

/// How many cells of the last frame were empty.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_empty_cells() -> u32 {
    with_viewer(|v| v.empty_cells())
}

/// Splash points of the last frame ([`ws_splashes`] holds three `i32` per point).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_splash_count() -> u32 {
    with_viewer(|v| (v.splashes().len() / 3) as u32)
}

/// The last frame's splash points: `x, y, slice` per point, x and y in height quanta (x from
/// the domain start, y from the rest level), the slice's z at `(slice + ½) · Lz / K`.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_splashes() -> *const i32 {
    with_viewer(|v| v.splashes().as_ptr())
}

/// The last frame's foam cover, one byte per cell like [`ws_frame`]'s heights (0: none, 255:
/// white water): steep crests and splash particles, decaying from frame to frame.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_foam() -> *const u8 {
    with_viewer(|v| v.foam().as_ptr())
}

/// Defines exports that read one value of the loaded blob, with a default when none is.
macro_rules! reader {
    ($($(#[$doc:meta])* $name:ident -> $ty:ty = $default:expr, |$v:ident| $body:expr;)*) => {$(
        $(#[$doc])*
        #[allow(unsafe_code)]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name() -> $ty {
            with_viewer(|$v| $body).unwrap_or($default)
        }
    )*};
}

reader! {
    /// Mesh columns N (0 before a load).
    ws_columns -> u32 = 0, |v| v.fields().map(|f| u32::from(f.columns));
    /// Mesh rows M the animator fills (0 before a load).
    ws_rows -> u32 = 0, |v| v.fields().map(|_| v.rows());
    /// Real slices K (0 before a load).
    ws_slices -> u32 = 0, |v| v.fields().map(|f| u32::from(f.slices));
    /// Stored frames S (0 before a load).
    ws_frames -> u32 = 0, |v| v.fields().map(|f| f.frames);
    /// Noise table rows T (0 before a load).
    ws_noise_rows -> u32 = 0, |v| v.fields().map(|f| u32::from(f.noise_rows));
    /// The scene: 0 surge, 1 ripple, 2 whirlpool (-1 before a load).
    ws_scene -> i32 = -1, |v| v.scene().map(|s| s as i32);
    /// Domain length along x, m.
    ws_length_x -> f64 = 0.0, |v| v.fields().map(|f| f.length_x);
    /// Domain length along z, m.
    ws_length_z -> f64 = 0.0, |v| v.fields().map(|f| f.length_z);
    /// Still-water height, m.
    ws_rest_level -> f64 = 0.0, |v| v.fields().map(|f| f.rest_level);
    /// Metres per height quantum.
    ws_height_quantum -> f64 = 0.0, |v| v.fields().map(|f| f.height_quantum);
    /// Seconds between stored frames.
    ws_frame_dt -> f64 = 0.0, |v| v.fields().map(|f| f.frame_dt);
    /// F in force, Q2.14 bits.
    ws_fluctuation_q14 -> u32 = 0, |v| v.settings().map(|s| u32::from(s.fluctuation.to_bits()));
    /// A in force, Q16.16 bits (frames per noise row).
    ws_speed_q16 -> u32 = 0, |v| v.settings().map(|s| s.speed.to_bits());
    /// The policy in force: 0 clamp, 1 wrap.
    ws_policy -> u32 = 0, |v| v.settings().map(|s| u32::from(s.policy.code()));
}

/// Builds a quiet disturbance layer over the loaded scene: `ticks_per_second` ticks per second
/// of the scene (at the settings in force; the page uses 60) and `damping_q16` (Q0.16 per tick,
/// 0..=4096; the core's default is 256). 0, or a [`Status`] code with the core's message (a
/// Courant number above 1 among them); the previous layer is dropped either way. Call again
/// after `ws_set_settings` (the tick's duration follows A).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_new(ticks_per_second: f64, damping_q16: u32) -> i32 {
    with_viewer(|v| v.build_disturbance(ticks_per_second, damping_q16)) as i32
}

/// Adds an impulse of `radius_q16` (Q16.16 mesh cells) and `strength` height quanta at
/// `(x_q16, z_q16)` (Q16.16 mesh cells: cell n spans n..n + 1): 0, or a [`Status`] code with
/// the core's message (outside the mesh, a radius or strength out of range).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_impulse(x_q16: i32, z_q16: i32, radius_q16: i32, strength: i32) -> i32 {
    with_viewer(|v| v.disturb(x_q16, z_q16, radius_q16, strength).map_or_else(|s| s as i32, |_| 0))
}

/// Steps the layer `ticks` ticks: 0, or a [`Status`] code.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_step(ticks: u32) -> i32 {
    with_viewer(|v| v.step_disturbance(ticks).map_or_else(|s| s as i32, |_| 0))
}

/// Steps the layer to the last tick at or before the page's clock `tau_q16` (Q16.16 noise
/// rows; at most `MAX_CATCH_UP` ticks a call, none when the clock went back): 0, or a
/// [`Status`] code.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_advance(tau_q16: u32) -> i32 {
    with_viewer(|v| v.advance_disturbance(tau_q16).map_or_else(|s| s as i32, |_| 0))
}

/// Clears the layer: 0, or a [`Status`] code.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_clear() -> i32 {
    with_viewer(|v| v.clear_disturbance()) as i32
}

thread_local! {
    static REPLAYED: core::cell::Cell<u64> = const { core::cell::Cell::new(0) };
}

/// Replays the scripted disturbance sequence of `waveslice_goldens` on the loaded blob (the
/// tiny fixture): 0, and [`ws_disturb_digest`] is its digest; or a [`Status`] code with a
/// message.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_replay() -> i32 {
    match with_viewer(|v| v.replay_disturbances()) {
        Ok(digest) => {
            REPLAYED.set(digest);
            0
        }
        Err(status) => status as i32,
    }
}

/// The digest of the last [`ws_disturb_replay`] (a BigInt in JavaScript; 0 before one).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn ws_disturb_digest() -> u64 {
    REPLAYED.get()
}

reader! {
    /// Grid cells of the layer along x (0 without a layer).
    ws_disturb_grid_x -> u32 = 0, |v| v.disturbance_layer().map(|l| l.grid().0 as u32);
    /// Grid cells of the layer along z.
    ws_disturb_grid_z -> u32 = 0, |v| v.disturbance_layer().map(|l| l.grid().1 as u32);
    /// The layer's Courant number (at most 1).
    ws_disturb_courant -> f64 = 0.0, |v| v.disturbance_layer().map(|l| l.courant());
    /// Long waves' speed along x, grid cells per tick.
    ws_disturb_cells_per_tick -> f64 = 0.0, |v| v.disturbance_layer().map(|l| l.cells_per_tick_x());
    /// Noise rows per tick, Q16.16 bits.
    ws_disturb_tau_per_tick -> u32 = 0, |v| v.disturbance_clock().map(|c| c.tau_per_tick().to_bits());
    /// The smallest source radius, Q16.16 mesh cells (one grid cell).
    ws_disturb_radius_min_q16 -> i32 = 0, |v| v.disturbance_layer().map(|l| l.radius_range_q16().0);
    /// The largest source radius, Q16.16 mesh cells (half the mesh's shorter side).
    ws_disturb_radius_max_q16 -> i32 = 0, |v| v.disturbance_layer().map(|l| l.radius_range_q16().1);
    /// 1 while the layer holds anything, else 0.
    ws_disturb_active -> u32 = 0, |v| v.disturbance_layer().map(|l| u32::from(l.is_active()));
    /// The tick the layer has been stepped to (-1 before the first advance or without a layer).
    ws_disturb_tick -> f64 = -1.0, |v| v.disturbance_tick().map(|t| t as f64);
    /// Cells saturated since the layer was built.
    ws_disturb_saturated -> f64 = 0.0, |v| Some(v.disturbance_saturated() as f64);
    /// The largest |strength| of a source, height quanta.
    ws_disturb_max_strength -> i32 = 0, |_v| Some(waveslice_core::disturbance::MAX_STRENGTH);
}

#[cfg(test)]
mod tests {
    use super::*;
    use waveslice_core::fixed::types::U16F16;
    use waveslice_core::{Blob, Settings, Surge};
    use waveslice_goldens::{
        DIGEST_CLOCKS, FNV_OFFSET, GOLDEN_HEIGHTS, GOLDEN_RIPPLE, GOLDEN_WHIRLPOOL, fnv1a64,
    };

    const TINY: &[u8] = include_bytes!("../../../tests/fixtures/tiny.wsb");
    const TINY_RIPPLE: &[u8] = include_bytes!("../../../tests/fixtures/tiny-ripple.wsb");
    const TINY_WHIRLPOOL: &[u8] = include_bytes!("../../../tests/fixtures/tiny-whirlpool.wsb");

    /// Loads `bytes` through the exports, as the page does.
    fn load(bytes: &[u8]) -> i32 {
        let ptr = ws_blob_buffer(bytes.len() as u32);
        assert!(!ptr.is_null());
        with_viewer(|v| {
            // The buffer ws_blob_buffer returned is the viewer's (the page writes through it).
            let buffer = v.blob_buffer_for_tests();
            assert_eq!(buffer.as_ptr(), ptr.cast_const());
            buffer.copy_from_slice(bytes);
        });
        ws_load()
    }

    /// The heights ws_frame points at, read from the viewer that owns them.
    fn frame(tau_q16: u32) -> Vec<i16> {
        let ptr = ws_frame(tau_q16);
        assert!(!ptr.is_null(), "{}", message());
        with_viewer(|v| {
            assert_eq!(v.heights().as_ptr(), ptr);
            v.heights().to_vec()
        })
    }

    fn message() -> String {
        let (ptr, len) = (ws_error_message(), ws_error_len());
        with_viewer(|v| {
            assert_eq!((v.error_message().as_ptr(), v.error_message().len() as u32), (ptr, len));
            v.error_message().to_owned()
        })
    }

    /// FNV-1a 64 of every height at every `DIGEST_CLOCKS` clock, i16 LE row-major: the
    /// page's self-test computes the same in JavaScript.
    fn digest() -> u64 {
        DIGEST_CLOCKS
            .iter()
            .fold(FNV_OFFSET, |h, &tau| frame(tau).iter().fold(h, |h, v| fnv1a64(h, &v.to_le_bytes())))
    }

    #[test]
    fn the_tiny_fixture_plays_to_the_golden_digest() {
        assert_eq!(load(TINY), 0, "{}", message());
        assert_eq!((ws_columns(), ws_rows(), ws_slices(), ws_scene()), (16, 16, 32, 0));
        let (got, want) = (digest(), GOLDEN_HEIGHTS);
        assert_eq!(got, want, "got {got:#018x}, want {want:#018x}");
    }

    #[test]
    fn the_ripple_and_whirlpool_fixtures_play_to_their_golden_digests() {
        for (bytes, name, scene, want) in [
            (TINY_RIPPLE, "GOLDEN_RIPPLE", 1, GOLDEN_RIPPLE),
            (TINY_WHIRLPOOL, "GOLDEN_WHIRLPOOL", 2, GOLDEN_WHIRLPOOL),
        ] {
            assert_eq!(load(bytes), 0, "{name}: {}", message());
            assert_eq!(ws_scene(), scene);
            let got = digest();
            assert_eq!(got, want, "{name}: got {got:#018x}, want {want:#018x}");
        }
    }

    /// The foam the page reads is one byte per cell, steps once per frame played forward,
    /// and starts afresh when the clock goes back: replaying the same clocks gives the same
    /// bytes, and a jump back gives what a fresh load shows at that clock.
    #[test]
    fn the_foam_steps_per_frame_and_restarts_when_the_clock_goes_back() {
        assert_eq!(load(TINY), 0, "{}", message());
        let cells = (ws_columns() * ws_rows()) as usize;
        let foam = |tau: u32| {
            frame(tau);
            let ptr = ws_foam();
            with_viewer(|v| {
                assert_eq!(v.foam().as_ptr(), ptr);
                v.foam().to_vec()
            })
        };
        let clocks: Vec<u32> = (0..40).map(|i| (4 << 16) + i * 6_000).collect();
        let played: Vec<Vec<u8>> = clocks.iter().map(|&t| foam(t)).collect();
        assert!(played.iter().all(|f| f.len() == cells));
        // Back to the first clock: afresh, so the same sequence again gives the same bytes.
        let replayed: Vec<Vec<u8>> = clocks.iter().map(|&t| foam(t)).collect();
        assert_eq!(played, replayed);
        // The first frame after a reset is that frame's own sources: a reload agrees.
        let last = *clocks.last().unwrap();
        let back = foam(last - 1);
        assert_eq!(load(TINY), 0);
        assert_eq!(foam(last - 1), back);
    }

    #[test]
    fn a_file_that_is_not_a_blob_gets_the_cores_parse_error() {
        let garbage = b"<html>this is not a blob, but long enough to hold a header of 128 bytes. \
                        ................................................................";
        assert_eq!(load(garbage), Status::NotABlob as i32);
        let expected = Blob::new_checked(&garbage[..]).unwrap_err().to_string();
        assert_eq!(message(), expected);
        assert!(message().contains("not a waveslice blob"), "{}", message());
        // A short file and an empty one.
        assert_eq!(load(b"WSLB"), Status::NotABlob as i32);
        assert!(message().contains("truncated"), "{}", message());
        assert!(!ws_blob_buffer(0).is_null());
        assert_eq!(ws_load(), Status::NoBlob as i32);
        // A corrupted fixture: the CRC catches it.
        let mut flipped = TINY.to_vec();
        flipped[1000] ^= 0x10;
        assert_eq!(load(&flipped), Status::NotABlob as i32);
        assert!(message().contains("CRC-32"), "{}", message());
    }

    #[test]
    fn a_failed_load_keeps_the_previous_blob() {
        assert_eq!(load(TINY), 0);
        let before = frame(131_072);
        assert_eq!(load(b"not a blob at all"), Status::NotABlob as i32);
        assert_eq!(ws_columns(), 16);
        assert_eq!(frame(131_072), before);
    }

    #[test]
    fn nothing_plays_before_a_load() {
        assert!(ws_frame(0).is_null());
        assert!(message().contains("no blob"), "{}", message());
        assert_eq!((ws_columns(), ws_rows(), ws_scene()), (0, 0, -1));
        assert_eq!(ws_set_settings(0, 1 << 16, 0), Status::NoBlob as i32);
    }

    #[test]
    fn settings_are_the_blobs_then_checked_by_the_core() {
        assert_eq!(load(TINY), 0);
        let blob = Blob::new_checked(TINY).unwrap();
        let defaults = Settings::from_blob(&blob);
        assert_eq!(ws_fluctuation_q14(), u32::from(defaults.fluctuation.to_bits()));
        assert_eq!(ws_speed_q16(), defaults.speed.to_bits());
        assert_eq!(ws_policy(), u32::from(defaults.policy.code()));
        let before = frame(500_000);
        // F = 0, A = 2, wrap: the same as the core's animator with those settings.
        assert_eq!(ws_set_settings(0, 2 << 16, 1), 0, "{}", message());
        let mut animator = Surge::<16, 16, 32>::new(
            blob,
            Settings {
                fluctuation: waveslice_core::fixed::types::U2F14::ZERO,
                speed: U16F16::from_num(2),
                policy: waveslice_core::FramePolicy::Wrap,
            },
        )
        .unwrap();
        animator.set_clock(U16F16::from_bits(500_000));
        let mut field = [[0i16; 16]; 16];
        animator.fill(&mut field);
        let after = frame(500_000);
        assert_eq!(after, field.as_flattened());
        assert_ne!(after, before);
        // F above 1, A = 0 and an unknown policy are refused with the core's message; the
        // settings stay.
        assert_eq!(ws_set_settings(2 << 14, 1 << 16, 0), Status::Settings as i32);
        assert!(message().contains("fluctuation"), "{}", message());
        assert_eq!(ws_set_settings(0, 0, 0), Status::Settings as i32);
        assert!(message().contains("speed"), "{}", message());
        assert_eq!(ws_set_settings(0, 1 << 16, 2), Status::BadArgument as i32);
        assert!(message().contains("policy"), "{}", message());
        assert_eq!(ws_set_settings(1 << 16, 1 << 16, 0), Status::BadArgument as i32);
        assert_eq!((ws_fluctuation_q14(), ws_speed_q16(), ws_policy()), (0, 2 << 16, 1));
    }

    #[test]
    fn splash_points_are_the_cores_placed_splashes() {
        assert_eq!(load(TINY), 0);
        let blob = Blob::new_checked(TINY).unwrap();
        let mut animator = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
        let mut seen = 0;
        for tau in DIGEST_CLOCKS {
            frame(tau);
            animator.set_clock(U16F16::from_bits(tau));
            let want: Vec<i32> = (0..32)
                .flat_map(|k| animator.slice_splashes(k).collect::<Vec<_>>())
                .flat_map(|s| [s.particle.x, s.particle.y, i32::from(s.slice)])
                .collect();
            let ptr = ws_splashes();
            let got = with_viewer(|v| {
                assert_eq!(v.splashes().as_ptr(), ptr);
                v.splashes().to_vec()
            });
            assert_eq!(got, want);
            assert_eq!(ws_splash_count() as usize, want.len() / 3);
            seen += want.len();
        }
        assert!(seen > 0, "the tiny fixture's frames hold splashes");
    }

    #[test]
    fn every_scene_matches_the_hosts_player_cell_for_cell() {
        use waveslice_player::player;
        for bytes in [TINY, TINY_RIPPLE, TINY_WHIRLPOOL] {
            let blob = Blob::new_checked(bytes).unwrap();
            let mut host = player(blob, Settings::from_blob(&blob)).unwrap();
            assert_eq!(load(bytes), 0);
            for tau in [0, 77_777, 1_048_575] {
                host.set_clock(U16F16::from_bits(tau));
                let want = host.field();
                assert_eq!(frame(tau), want.quanta);
                let empty: Vec<bool> = with_viewer(|v| v.empty().to_vec());
                assert_eq!(empty, want.empty);
                assert_eq!(ws_empty_cells(), want.empty_cells);
            }
        }
    }

    #[test]
    fn a_blob_of_an_unsupported_size_is_refused_naming_the_sizes() {
        use waveslice_core::blob::{BlobWriter, blob_len};
        let fields = waveslice_goldens::support::tiny_surge_fields(4, 2, 2);
        let mut bytes = vec![0u8; blob_len(&fields).unwrap()];
        let mut w = BlobWriter::new(&mut bytes, &fields).unwrap();
        w.set_noise(&[0, 0]).unwrap();
        w.push_frame(&[4096; 4], &[4096 * 7; 4], &[]).unwrap();
        w.finish().unwrap();
        assert_eq!(load(&bytes), Status::UnsupportedSize as i32);
        assert!(
            message().contains("4 x 2 with K = 2") && message().contains("128x128/K=256"),
            "{}",
            message()
        );
    }

    #[test]
    fn an_oversized_buffer_is_refused() {
        assert!(ws_blob_buffer(crate::MAX_BLOB_BYTES + 1).is_null());
        assert!(message().contains("larger than"), "{}", message());
    }
}
