//! Bad input through the C API: NULL pointers, short or misaligned buffers, storage of the
//! wrong size or never opened, blobs that are not blobs or of another scene or size. Each is
//! a status code and a message naming what was wrong, never a crash; and a failed call
//! leaves its outputs as they were.

use std::ffi::CStr;
use std::mem::size_of;
use std::ptr::{null, null_mut};

use waveslice_capi::*;
use waveslice_core::Blob;

use crate::api::{M, N, SurgeHandle, TINY, TINY_RIPPLE, TINY_WHIRLPOOL, message, surge_blob};

/// Opens `blob` in fresh storage; the status and the storage (open or failed).
fn open(blob: &'static [u8]) -> (WavesliceStatus, Box<WavesliceSurge>) {
    let mut storage = Box::new(WavesliceSurge::zeroed());
    // SAFETY: a whole storage struct, a 'static blob.
    let status = unsafe {
        waveslice_surge_open(&mut *storage, size_of::<WavesliceSurge>(), blob.as_ptr(), blob.len(), null())
    };
    (status, storage)
}

fn surge_message(storage: *const WavesliceSurge) -> String {
    // SAFETY: NULL or a whole storage struct; the closure writes at most `len` bytes.
    unsafe { message(|buf, len| waveslice_surge_last_error_message(storage, buf, len)) }
}

/// A blob the core refuses: the status and message of the open call are the core's.
fn refused(blob: &'static [u8], status: WavesliceStatus) {
    let core_message = Blob::new_checked(blob).expect_err("the core refuses it").to_string();
    let (got, storage) = open(blob);
    assert_eq!(got, status, "{core_message}");
    // SAFETY: a whole storage struct.
    assert_eq!(unsafe { waveslice_surge_last_error(&*storage) }, status);
    assert_eq!(surge_message(&*storage), core_message);
    let mut row = [7i16; N];
    let ptr = Box::into_raw(storage);
    // SAFETY: a whole (failed) storage struct and a row of N heights.
    let later = unsafe { waveslice_surge_row(ptr, 0, row.as_mut_ptr(), N, null_mut()) };
    // SAFETY: from `Box::into_raw` above.
    drop(unsafe { Box::from_raw(ptr) });
    assert_eq!(later, WavesliceStatus::NotOpen, "a failed open leaves the storage not open");
    assert_eq!(row, [7; N], "nothing written");
}

fn leak(bytes: Vec<u8>) -> &'static [u8] {
    Box::leak(bytes.into_boxed_slice())
}

#[test]
fn blobs_that_are_not_blobs_are_the_cores_errors() {
    refused(leak(TINY[..100].to_vec()), WavesliceStatus::BlobTruncated);
    refused(
        leak(b"definitely not a waveslice blob, but long enough to hold a header.....".repeat(4)),
        WavesliceStatus::BlobBadMagic,
    );
    let mut corrupt = TINY.to_vec();
    corrupt[2000] ^= 0x40;
    refused(leak(corrupt), WavesliceStatus::BlobChecksumMismatch);
    let mut longer = TINY.to_vec();
    longer.push(0);
    refused(leak(longer), WavesliceStatus::BlobLengthMismatch);
}

#[test]
fn a_blob_of_another_scene_or_size_is_refused_with_the_cores_message() {
    let (status, storage) = open(TINY_RIPPLE);
    assert_eq!(status, WavesliceStatus::SceneMismatch);
    assert_eq!(surge_message(&*storage), "the blob animates a ripple scene but this is a surge animator");
    let (status, storage) = open(TINY_WHIRLPOOL);
    assert_eq!(status, WavesliceStatus::SceneMismatch);
    assert_eq!(surge_message(&*storage), "the blob animates a whirlpool scene but this is a surge animator");
    let (status, storage) = open(surge_blob(8, 16, 32));
    assert_eq!(status, WavesliceStatus::SizeMismatch);
    assert_eq!(surge_message(&*storage), "the blob has 8 columns but the animator type was built for 16");
    let (status, storage) = open(surge_blob(16, 16, 12));
    assert_eq!(status, WavesliceStatus::SizeMismatch);
    assert_eq!(surge_message(&*storage), "the blob has 12 slices but the animator type was built for 32");

    // A surge blob in the other scenes' handles.
    let mut ripple = Box::new(WavesliceRipple::zeroed());
    // SAFETY: a whole storage struct, a 'static blob.
    let status = unsafe {
        waveslice_ripple_open(&mut *ripple, size_of::<WavesliceRipple>(), TINY.as_ptr(), TINY.len(), null())
    };
    assert_eq!(status, WavesliceStatus::SceneMismatch);
    // SAFETY: a whole storage struct; the closure writes at most `len` bytes.
    let text = unsafe { message(|buf, len| waveslice_ripple_last_error_message(&*ripple, buf, len)) };
    assert_eq!(text, "the blob animates a surge scene but this is a ripple animator");
    let mut whirlpool = Box::new(WavesliceWhirlpool::zeroed());
    // SAFETY: as above.
    let status = unsafe {
        waveslice_whirlpool_open(
            &mut *whirlpool,
            size_of::<WavesliceWhirlpool>(),
            TINY.as_ptr(),
            TINY.len(),
            null(),
        )
    };
    assert_eq!(status, WavesliceStatus::SceneMismatch);
}

#[test]
fn null_pointers_are_codes() {
    // SAFETY: NULL everywhere the calls accept it.
    unsafe {
        assert_eq!(
            waveslice_surge_open(null_mut(), size_of::<WavesliceSurge>(), TINY.as_ptr(), TINY.len(), null()),
            WavesliceStatus::NullPointer
        );
        assert_eq!(waveslice_surge_set_clock(null_mut(), 0), WavesliceStatus::NullPointer);
        assert_eq!(waveslice_surge_fill(null_mut(), null_mut(), 0, null_mut()), WavesliceStatus::NullPointer);
        assert_eq!(waveslice_ripple_set_clock(null_mut(), 0), WavesliceStatus::NullPointer);
        assert_eq!(
            waveslice_whirlpool_row(null_mut(), 0, null_mut(), 0, null_mut()),
            WavesliceStatus::NullPointer
        );
        assert_eq!(waveslice_splashes_clear(null_mut()), WavesliceStatus::NullPointer);
        assert_eq!(waveslice_surge_last_error(null()), WavesliceStatus::NullPointer);
    }
    assert_eq!(surge_message(null()), "argument storage is NULL");

    // A NULL blob: the open call fails and says so, later calls find the storage not open.
    let mut storage = Box::new(WavesliceSurge::zeroed());
    // SAFETY: a whole storage struct; a NULL blob.
    let status =
        unsafe { waveslice_surge_open(&mut *storage, size_of::<WavesliceSurge>(), null(), 3560, null()) };
    assert_eq!(status, WavesliceStatus::NullPointer);
    assert_eq!(surge_message(&*storage), "argument blob is NULL");
    // SAFETY: a whole storage struct.
    assert_eq!(unsafe { waveslice_surge_set_clock(&mut *storage, 0) }, WavesliceStatus::NotOpen);

    // NULL outputs of an open handle.
    let mut surge = SurgeHandle::open(TINY).unwrap();
    // SAFETY: an open handle; NULL outputs.
    unsafe {
        assert_eq!(
            waveslice_surge_row(surge.ptr(), 0, null_mut(), N, null_mut()),
            WavesliceStatus::NullPointer
        );
        assert_eq!(
            waveslice_surge_fill(surge.ptr(), null_mut(), N * M, null_mut()),
            WavesliceStatus::NullPointer
        );
        assert_eq!(waveslice_surge_height_at(surge.ptr(), 0, 0, null_mut()), WavesliceStatus::NullPointer);
        assert_eq!(waveslice_surge_settings(surge.ptr(), null_mut()), WavesliceStatus::NullPointer);
        assert_eq!(waveslice_surge_set_settings(surge.ptr(), null()), WavesliceStatus::NullPointer);
        assert_eq!(waveslice_surge_info(surge.ptr(), null_mut()), WavesliceStatus::NullPointer);
    }
    assert_eq!(surge.message(), "argument info is NULL", "the handle records its last failure");
    // The handle still works after failed calls.
    surge.set_clock(0);
    assert_eq!(surge.fill().len(), N * M);
}

#[test]
fn short_and_misaligned_buffers_are_codes_and_nothing_is_written() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    surge.set_clock(131_072);
    let mut row = [7i16; N];
    // SAFETY: an open handle; `row` holds N heights, fewer are claimed.
    let status = unsafe { waveslice_surge_row(surge.ptr(), 0, row.as_mut_ptr(), N - 1, null_mut()) };
    assert_eq!(status, WavesliceStatus::BufferTooShort);
    assert_eq!(row, [7; N]);
    assert_eq!(
        surge.message(),
        format!("argument heights holds {} entries, the call needs at least {N}", N - 1)
    );
    let mut field = vec![7i16; N * M];
    // SAFETY: as above.
    let status = unsafe { waveslice_surge_fill(surge.ptr(), field.as_mut_ptr(), N * M - 1, null_mut()) };
    assert_eq!(status, WavesliceStatus::BufferTooShort);
    assert!(field.iter().all(|&v| v == 7));
    let mut normals = [7i16; 3 * N];
    // SAFETY: as above.
    let status =
        unsafe { waveslice_surge_normals_row(surge.ptr(), 3, normals.as_mut_ptr(), 3 * N - 2, null_mut()) };
    assert_eq!(status, WavesliceStatus::BufferTooShort);
    assert_eq!(normals, [7; 3 * N]);
    // Odd addresses for 16-bit heights.
    let mut bytes = vec![0u8; 2 * N * M + 2];
    let odd = bytes.as_mut_ptr().wrapping_add(1 + (bytes.as_ptr() as usize & 1)).cast::<i16>();
    // SAFETY: `odd` points to 2 N M + 1 bytes of `bytes`, room for N M heights.
    let status = unsafe { waveslice_surge_fill(surge.ptr(), odd, N * M, null_mut()) };
    assert_eq!(status, WavesliceStatus::Misaligned);
    assert_eq!(surge.message(), "argument field is not aligned to 2 bytes");
    // A splash buffer shorter than the splashes: the count, and nothing written.
    let mut count = 0usize;
    let mut splashes = [WavesliceSplash::default(); 1];
    let mut total = 0;
    for tau in waveslice_goldens::DIGEST_CLOCKS {
        surge.set_clock(tau);
        // SAFETY: an open handle, one splash, one count.
        let status = unsafe { waveslice_surge_splashes(surge.ptr(), splashes.as_mut_ptr(), 1, &mut count) };
        if count > 1 {
            assert_eq!(status, WavesliceStatus::BufferTooShort);
            assert_eq!(splashes[0], WavesliceSplash::default());
        }
        total += count;
    }
    assert!(total > 6, "the fixture's slices show splashes ({total})");
}

#[test]
fn storage_of_the_wrong_size_misaligned_or_never_opened_is_refused() {
    let size = size_of::<WavesliceSurge>();
    for wrong in [0, size - 1, size + 8, size_of::<WavesliceRipple>()] {
        let mut storage = Box::new(WavesliceSurge::zeroed());
        // SAFETY: `storage` holds `size` bytes; `wrong` is only compared, never used.
        let status = unsafe { waveslice_surge_open(&mut *storage, wrong, TINY.as_ptr(), TINY.len(), null()) };
        assert_eq!(status, WavesliceStatus::StorageSize, "storage_size {wrong}");
        assert_eq!(*storage, WavesliceSurge::zeroed(), "nothing written");
    }
    // Misaligned: one byte into a larger buffer.
    let mut words = vec![0u64; size / 8 + 1];
    let misaligned = words.as_mut_ptr().cast::<u8>().wrapping_add(1).cast::<WavesliceSurge>();
    // SAFETY: `misaligned` has `size` bytes of `words` after it; it is refused before use.
    let status = unsafe { waveslice_surge_open(misaligned, size, TINY.as_ptr(), TINY.len(), null()) };
    assert_eq!(status, WavesliceStatus::Misaligned);
    assert!(words.iter().all(|&w| w == 0));
    // Never opened: zeros and garbage.
    for fill in [0u64, 0xA5A5_A5A5_A5A5_A5A5, u64::MAX] {
        let mut words = vec![fill; size / 8];
        let storage = words.as_mut_ptr().cast::<WavesliceSurge>();
        let mut h = 0i16;
        // SAFETY: `storage` is a whole, aligned storage struct of unopened bytes.
        unsafe {
            assert_eq!(waveslice_surge_height_at(storage, 0, 0, &mut h), WavesliceStatus::NotOpen);
            assert_eq!(waveslice_surge_last_error(storage), WavesliceStatus::NotOpen);
        }
        assert_eq!(
            surge_message(storage),
            "the storage was not opened as a surge handle (open it with waveslice_surge_open, which must have \
             returned WAVESLICE_STATUS_OK)"
        );
    }
    // A surge handle's bytes in a ripple's storage: the tag names the kind.
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let mut ripple = Box::new(WavesliceRipple::zeroed());
    // SAFETY: both are whole storage structs; the surge's fits the ripple's.
    unsafe {
        std::ptr::copy_nonoverlapping(
            surge.ptr().cast::<u8>(),
            (&mut *ripple as *mut WavesliceRipple).cast::<u8>(),
            size,
        )
    };
    // SAFETY: a whole ripple storage struct.
    assert_eq!(unsafe { waveslice_ripple_set_clock(&mut *ripple, 0) }, WavesliceStatus::NotOpen);
}

#[test]
fn overlapping_buffers_are_refused() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    let inside = surge.ptr().cast::<i16>();
    // SAFETY: the storage holds more than N heights' bytes; the call refuses the overlap.
    let status = unsafe { waveslice_surge_row(surge.ptr(), 0, inside, N, null_mut()) };
    assert_eq!(status, WavesliceStatus::Overlap);
    assert_eq!(surge.message(), "arguments storage and heights overlap");
    // Room for N heights as 32-bit words, so that a count inside them is aligned.
    let mut words = [0u32; N];
    let row = words.as_mut_ptr().cast::<i16>();
    let count = words.as_mut_ptr().wrapping_add(2);
    // SAFETY: `row` holds N heights and `count` points into them; refused.
    let status = unsafe { waveslice_surge_row(surge.ptr(), 0, row, N, count) };
    assert_eq!(status, WavesliceStatus::Overlap);
    // A blob inside the storage it opens.
    let mut storage = Box::new(WavesliceSurge::zeroed());
    let ptr = &mut *storage as *mut WavesliceSurge;
    // SAFETY: the blob pointer points into the storage, which holds 100 bytes; refused.
    let status = unsafe {
        waveslice_surge_open(ptr, size_of::<WavesliceSurge>(), ptr.cast::<u8>().add(8), 100, null())
    };
    assert_eq!(status, WavesliceStatus::Overlap);
    // The splash store given its own storage as the surge.
    let mut store = Box::new(WavesliceSplashes::zeroed());
    let settings = WavesliceSplashSettings {
        per_spawn: 1,
        radius: 10,
        velocity_jitter: 10,
        lifetime_q16: 1 << 16,
        gravity: 1,
        seed: 1,
    };
    let store = &mut *store as *mut WavesliceSplashes;
    // SAFETY: a whole storage struct and settings; the surge pointer aliases the store: refused.
    unsafe {
        assert_eq!(
            waveslice_splashes_open(store, size_of::<WavesliceSplashes>(), &settings),
            WavesliceStatus::Ok
        );
        assert_eq!(waveslice_splashes_spawn(store, store.cast(), 0, null_mut()), WavesliceStatus::Overlap);
        assert_eq!(waveslice_splashes_spawn(store, null(), 0, null_mut()), WavesliceStatus::NullPointer);
        let unopened = WavesliceSurge::zeroed();
        assert_eq!(waveslice_splashes_spawn(store, &unopened, 0, null_mut()), WavesliceStatus::NotOpen);
        assert_eq!(waveslice_splashes_spawn(store, surge.ptr(), 0, null_mut()), WavesliceStatus::Ok);
    }
}

#[test]
fn rows_points_and_settings_out_of_range_are_the_cores_errors() {
    let mut surge = SurgeHandle::open(TINY).unwrap();
    surge.set_clock(0);
    let mut row = [7i16; N];
    // SAFETY: an open handle and a row of N heights.
    let status = unsafe { waveslice_surge_row(surge.ptr(), M as u32, row.as_mut_ptr(), N, null_mut()) };
    assert_eq!(status, WavesliceStatus::RowOutOfRange);
    assert_eq!(surge.message(), "mesh row 16 does not exist (the mesh has 16 rows)");
    assert_eq!(surge.height_at(-1, 0), Err(WavesliceStatus::OutsideMesh));
    assert!(surge.message().starts_with("point (x, z) = (-0.00002, 0.00000) cells"), "{}", surge.message());
    assert_eq!(surge.height_at(0, (M as i32) << 16 | 1), Err(WavesliceStatus::OutsideMesh));

    let mut good = WavesliceSettings { fluctuation_q14: 0, policy: 0, speed_q16: 0 };
    // SAFETY: an open handle, one settings struct.
    assert_eq!(unsafe { waveslice_surge_settings(surge.ptr(), &mut good) }, WavesliceStatus::Ok);
    for (bad, status, text) in [
        (WavesliceSettings { policy: 7, ..good }, WavesliceStatus::SettingOutOfRange, "setting policy = 7"),
        (WavesliceSettings { speed_q16: 0, ..good }, WavesliceStatus::SettingOutOfRange, "setting speed"),
        (
            WavesliceSettings { fluctuation_q14: 16_385, ..good },
            WavesliceStatus::SettingOutOfRange,
            "fluctuation",
        ),
    ] {
        // SAFETY: an open handle, one settings struct.
        assert_eq!(unsafe { waveslice_surge_set_settings(surge.ptr(), &bad) }, status, "{bad:?}");
        assert!(surge.message().contains(text), "{}", surge.message());
        let mut now = bad;
        // SAFETY: as above.
        assert_eq!(unsafe { waveslice_surge_settings(surge.ptr(), &mut now) }, WavesliceStatus::Ok);
        assert_eq!(now, good, "a refused setting changes nothing");
    }
    // An invalid policy at open.
    let mut storage = Box::new(WavesliceSurge::zeroed());
    let bad = WavesliceSettings { policy: 2, ..good };
    // SAFETY: a whole storage struct, a 'static blob, one settings struct.
    let status = unsafe {
        waveslice_surge_open(&mut *storage, size_of::<WavesliceSurge>(), TINY.as_ptr(), TINY.len(), &bad)
    };
    assert_eq!(status, WavesliceStatus::SettingOutOfRange);
    assert_eq!(
        surge_message(&*storage),
        "setting policy = 2 is out of range (allowed: 0 (WAVESLICE_POLICY_CLAMP) or 1 (WAVESLICE_POLICY_WRAP))"
    );
    // Splash settings out of the core's range.
    let mut store = Box::new(WavesliceSplashes::zeroed());
    let settings = WavesliceSplashSettings {
        per_spawn: 1,
        radius: u32::MAX,
        velocity_jitter: 0,
        lifetime_q16: 1,
        gravity: 0,
        seed: 0,
    };
    // SAFETY: a whole storage struct and one settings struct.
    let status = unsafe { waveslice_splashes_open(&mut *store, size_of::<WavesliceSplashes>(), &settings) };
    assert_eq!(status, WavesliceStatus::SplashSettingOutOfRange);
    // SAFETY: a whole storage struct; the closure writes at most `len` bytes.
    let text = unsafe { message(|buf, len| waveslice_splashes_last_error_message(&*store, buf, len)) };
    assert!(text.starts_with("splash setting radius = 4294967295 is out of range"), "{text}");
}

#[test]
fn every_code_has_a_distinct_static_message() {
    let codes: Vec<i32> = (-1..60).collect();
    let mut seen = std::collections::HashSet::new();
    for code in codes {
        let ptr = waveslice_error_message(code);
        assert!(!ptr.is_null());
        // SAFETY: the function returns a static NUL-terminated string.
        let text = unsafe { CStr::from_ptr(ptr) }.to_str().unwrap();
        assert!(!text.is_empty());
        if text != "unknown waveslice status code" {
            assert!(seen.insert(text.to_owned()), "code {code} repeats {text:?}");
        }
    }
    assert_eq!(seen.len(), 30, "one text per code");
    // SAFETY: as above.
    let ok = unsafe { CStr::from_ptr(waveslice_error_message(0)) };
    assert_eq!(ok.to_str().unwrap(), "success");
}

#[test]
fn messages_are_cut_to_the_buffer_and_stay_terminated() {
    let (_, storage) = open(TINY_RIPPLE);
    let whole = surge_message(&*storage);
    let mut buf = [0x55u8; 12];
    // SAFETY: a whole storage struct, a buffer of 12 bytes.
    let needed = unsafe { waveslice_surge_last_error_message(&*storage, buf.as_mut_ptr().cast(), buf.len()) };
    assert_eq!(needed, whole.len());
    assert_eq!(CStr::from_bytes_until_nul(&buf).unwrap().to_str().unwrap(), &whole[..11]);
    // SAFETY: NULL and empty buffers only count.
    unsafe {
        assert_eq!(waveslice_surge_last_error_message(&*storage, null_mut(), 100), whole.len());
        assert_eq!(waveslice_surge_last_error_message(&*storage, buf.as_mut_ptr().cast(), 0), whole.len());
    }
    let mut surge = SurgeHandle::open(TINY).unwrap();
    assert_eq!(surge.message(), "no error");
}
