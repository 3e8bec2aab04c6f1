//! The blob format: documented offsets, emit/parse round trip, and every malformed input.

use proptest::prelude::*;
use waveslice_core::blob::{
    BlobWriter, FramePolicy, HeaderFields, NoiseFilter, SplashParticle, blob_len, crc32,
};
use waveslice_core::fixed::types::{U2F14, U16F16};
use waveslice_core::{Blob, BlobError, Found, Settings, SettingsError, Surge};

fn tiny_fields() -> HeaderFields {
    HeaderFields {
        columns: 4,
        rows: 4,
        slices: 2,
        noise_rows: 3,
        frames: 2,
        splash_total: 3,
        inserted: true,
        weight_bits_x: 12,
        length_x: 2.0,
        length_z: 1.5,
        rest_level: 0.25,
        height_quantum: 1e-4,
        frame_dt: 0.01,
        sigma_q16: 2 << 16,
        window_x_q16: 3 << 16,
        window_z_q16: 2 << 16,
        speed_q16: 3 << 15,
        fluctuation_q14: 4915,
        policy: FramePolicy::Wrap,
        noise_filter: NoiseFilter::HighPass,
        noise_seed: 0xDEAD_BEEF_0123_4567,
        noise_beta: 1.5,
        noise_gamma: 2.5,
        noise_cutoff: 64.0,
        scene: waveslice_core::blob::Scene::Surge,
    }
}

const NOISE: [i16; 6] = [16384, -16384, 100, -7, 0, 8191];
const DEN: [[u16; 4]; 2] = [[4096, 32767, 0, 1], [12, 13, 14, 15]];
const NUM: [[i32; 4]; 2] = [[-5, 32767 * 32767, 0, -32767], [1, -1, 393204, -393204]];
/// `round(NUM / DEN)`, ties up (0 without weight): what the column records store.
const HEIGHTS: [[i16; 4]; 2] = [[0, 32767, 0, -32767], [0, 0, 28086, -26214]];

fn splash(i: i32) -> SplashParticle {
    SplashParticle { x: i, y: -2 * i, vx: 3 * i, vy: i32::MIN + i }
}

fn tiny_blob() -> Vec<u8> {
    let fields = tiny_fields();
    let mut bytes = vec![0u8; blob_len(&fields).unwrap()];
    let mut w = BlobWriter::new(&mut bytes, &fields).unwrap();
    w.set_noise(&NOISE).unwrap();
    w.push_frame(&DEN[0], &NUM[0], &[splash(1), splash(2)]).unwrap();
    w.push_frame(&DEN[1], &NUM[1], &[splash(3)]).unwrap();
    w.finish().unwrap();
    bytes
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}
fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}
fn f64_at(b: &[u8], at: usize) -> f64 {
    f64::from_le_bytes(b[at..at + 8].try_into().unwrap())
}

/// Rewrites a header field and fixes the CRC, so that the field's own check must catch it.
fn patched(at: usize, value: &[u8]) -> Vec<u8> {
    let mut b = tiny_blob();
    b[at..at + value.len()].copy_from_slice(value);
    let end = b.len() - 4;
    let crc = crc32(&b[..end]);
    b[end..].copy_from_slice(&crc.to_le_bytes());
    b
}

#[test]
fn fields_sit_at_the_documented_offsets() {
    let b = tiny_blob();
    assert_eq!(&b[0..4], b"WSLB");
    assert_eq!(u16_at(&b, 4), 3);
    assert_eq!(u16_at(&b, 6), 128);
    assert_eq!(u32_at(&b, 8) as usize, b.len());
    assert_eq!((u16_at(&b, 12), u16_at(&b, 14), u16_at(&b, 16), u16_at(&b, 18)), (4, 4, 2, 3));
    assert_eq!((u32_at(&b, 20), u32_at(&b, 24)), (2, 3));
    assert_eq!((u16_at(&b, 28), u16_at(&b, 30)), (1, 12));
    assert_eq!(
        (f64_at(&b, 32), f64_at(&b, 40), f64_at(&b, 48), f64_at(&b, 56), f64_at(&b, 64)),
        (2.0, 1.5, 0.25, 1e-4, 0.01)
    );
    assert_eq!(
        (u32_at(&b, 72), u32_at(&b, 76), u32_at(&b, 80), u32_at(&b, 84)),
        (2 << 16, 3 << 16, 2 << 16, 3 << 15)
    );
    assert_eq!((u16_at(&b, 88), u16_at(&b, 90), u16_at(&b, 92), u16_at(&b, 94)), (4915, 1, 2, 0));
    assert_eq!(u64::from_le_bytes(b[96..104].try_into().unwrap()), 0xDEAD_BEEF_0123_4567);
    assert_eq!((f64_at(&b, 104), f64_at(&b, 112), f64_at(&b, 120)), (1.5, 2.5, 64.0));
    // noise at 128, T·K i16
    for (i, v) in NOISE.iter().enumerate() {
        assert_eq!(u16_at(&b, 128 + 2 * i) as i16, *v);
    }
    // frame 1 profile: one u32 record per column, the mean height low, Den high
    let frame1 = 128 + 12 + 16;
    assert_eq!((u16_at(&b, frame1) as i16, u16_at(&b, frame1 + 2)), (0, 12));
    assert_eq!(u32_at(&b, frame1 + 4 * 2), (14 << 16) | 28086);
    assert_eq!(u32_at(&b, frame1 + 4 * 3), (15 << 16) | (-26214i16 as u16 as u32));
    // splash index after 2 profiles, then 16-byte records, then the CRC over all before it
    let index = 128 + 12 + 32;
    assert_eq!((u32_at(&b, index), u32_at(&b, index + 4), u32_at(&b, index + 8)), (0, 2, 3));
    let records = index + 12;
    assert_eq!(u32_at(&b, records + 16) as i32, 2);
    assert_eq!(records + 3 * 16 + 4, b.len());
    assert_eq!(u32_at(&b, b.len() - 4), crc32(&b[..b.len() - 4]));
}

#[test]
fn emit_then_parse_round_trips_every_value() {
    let b = tiny_blob();
    let blob = Blob::new_checked(&b[..]).unwrap();
    assert_eq!(*blob.fields(), tiny_fields());
    for (i, v) in NOISE.iter().enumerate() {
        assert_eq!(blob.noise((i / 2) as u16, (i % 2) as u16), Some(*v));
    }
    for frame in 0..2 {
        let p = blob.profile(frame as u32).unwrap();
        for n in 0..4 {
            assert_eq!(p.den(n), Some(DEN[frame][n]));
            assert_eq!(p.height(n), Some(HEIGHTS[frame][n]));
        }
    }
    let s0: Vec<_> = blob.splashes(0).collect();
    let s1: Vec<_> = blob.splashes(1).collect();
    assert_eq!((s0, s1), (vec![splash(1), splash(2)], vec![splash(3)]));
    // Accessors past the counts return nothing instead of panicking.
    assert!(blob.profile(2).is_none() && blob.noise(3, 0).is_none() && blob.noise(0, 2).is_none());
    assert_eq!(blob.splashes(2).count() + blob.splashes(u32::MAX).count(), 0);
}

#[test]
fn a_blob_truncated_anywhere_is_refused_with_the_section_named() {
    let b = tiny_blob();
    for len in 0..b.len() {
        match Blob::new_checked(&b[..len]) {
            Err(BlobError::Truncated { needed, got, section }) => {
                assert_eq!(got, len as u64);
                assert!(needed > got, "{section}: needed {needed} <= got {got}");
            }
            other => panic!("prefix of {len} bytes: expected Truncated, got {other:?}"),
        }
    }
    let mut longer = b.clone();
    longer.push(0);
    assert!(matches!(Blob::new_checked(&longer[..]), Err(BlobError::LengthMismatch { .. })));
}

#[test]
fn every_single_bit_flip_is_detected() {
    let b = tiny_blob();
    for byte in 0..b.len() {
        for bit in 0..8 {
            let mut c = b.clone();
            c[byte] ^= 1 << bit;
            assert!(Blob::new_checked(&c[..]).is_err(), "flip of bit {bit} in byte {byte} went unnoticed");
        }
    }
    let mut c = b.clone();
    c[140] ^= 1;
    assert!(matches!(Blob::new_checked(&c[..]), Err(BlobError::ChecksumMismatch { .. })));
}

#[test]
fn each_bad_header_field_gets_its_own_error() {
    assert!(
        matches!(Blob::new_checked(&patched(0, b"WSLC")[..]), Err(BlobError::BadMagic { found }) if &found == b"WSLC")
    );
    // Versions 1 and 2 stored three planes per profile: refused, with the way on.
    for old in [1u16, 2, 4] {
        match Blob::new_checked(&patched(4, &old.to_le_bytes())[..]) {
            Err(e @ BlobError::UnsupportedVersion { found, supported: 3 }) if found == old => {
                assert!(e.to_string().contains("re-bake"), "{e}")
            }
            other => panic!("version {old}: {other:?}"),
        }
    }
    // A surging blob relabelled a ripple has no scene block: refused as a kind that does not
    // match the bytes after the header (its noise read as a scene block).
    match Blob::new_checked(&patched(94, &1u16.to_le_bytes())[..]) {
        Err(BlobError::SceneBlockMismatch { scene_kind: 1, .. } | BlobError::Truncated { .. }) => {}
        other => panic!("scene_kind 1 without a scene block: {other:?}"),
    }
    let field_errors: [(usize, Vec<u8>, &str); 10] = [
        (6, 64u16.to_le_bytes().to_vec(), "header_len"),
        (12, 0u16.to_le_bytes().to_vec(), "columns"),
        (16, 0u16.to_le_bytes().to_vec(), "slices"),
        (30, 15u16.to_le_bytes().to_vec(), "weight_bits_x"),
        (56, (-1.0f64).to_le_bytes().to_vec(), "height_quantum"),
        (72, 0u32.to_le_bytes().to_vec(), "sigma"),
        (76, 0x8000u32.to_le_bytes().to_vec(), "window_x"),
        (88, 16385u16.to_le_bytes().to_vec(), "fluctuation"),
        (90, 7u16.to_le_bytes().to_vec(), "policy"),
        (94, 7u16.to_le_bytes().to_vec(), "scene_kind"),
    ];
    for (at, value, name) in field_errors {
        match Blob::new_checked(&patched(at, &value)[..]) {
            Err(BlobError::OutOfRange { field, .. }) => assert_eq!(field, name),
            other => panic!("{name}: expected OutOfRange, got {other:?}"),
        }
    }
    // Implausible physical scales (issue 13: one flipped bit of byte 39 made length_x 5.36e159,
    // which then overflowed the renderer's camera): refused at parse, naming the field.
    for (at, value, name) in [
        (32, 5.36e159f64, "length_x"),
        (40, 1e6, "length_z"),
        (48, -2e5, "rest_level"),
        (56, 31.0, "height_quantum"),
        (56, f64::MAX, "height_quantum"),
        (64, 1e4, "frame_dt"),
    ] {
        match Blob::new_checked(&patched(at, &value.to_le_bytes())[..]) {
            Err(BlobError::OutOfRange { field, found: Found::Float(v), .. }) => {
                assert_eq!((field, v), (name, value));
            }
            other => panic!("{name} = {value}: expected OutOfRange, got {other:?}"),
        }
    }
    // NaN lengths are named too.
    match Blob::new_checked(&patched(32, &f64::NAN.to_le_bytes())[..]) {
        Err(BlobError::OutOfRange { field: "length_x", found: Found::Float(v), .. }) => assert!(v.is_nan()),
        other => panic!("NaN length_x: {other:?}"),
    }
    // Counts that do not fit the slice: the sections would end past the data.
    match Blob::new_checked(&patched(20, &65535u32.to_le_bytes())[..]) {
        Err(BlobError::Truncated { .. } | BlobError::LengthMismatch { .. }) => {}
        other => panic!("frames = 65535: {other:?}"),
    }
    match Blob::new_checked(&patched(24, &u32::MAX.to_le_bytes())[..]) {
        Err(BlobError::CountsOverflow { field: "splash_total" }) => {}
        other => panic!("splash_total = 2^32 - 1: {other:?}"),
    }
    // A noise magnitude above 1 and a splash index that goes backwards.
    match Blob::new_checked(&patched(128 + 2, &20000i16.to_le_bytes())[..]) {
        Err(BlobError::NoiseOutOfRange { row: 0, slice: 1, found: 20000 }) => {}
        other => panic!("noise 20000: {other:?}"),
    }
    let frame0 = 128 + 12;
    match Blob::new_checked(&patched(frame0 + 4 * 2, &1i16.to_le_bytes())[..]) {
        Err(BlobError::ProfileOutOfRange { frame: 0, column: 2 }) => {}
        other => panic!("a height without weight: {other:?}"),
    }
    match Blob::new_checked(&patched(frame0 + 4 + 2, &32768u16.to_le_bytes())[..]) {
        Err(BlobError::ProfileOutOfRange { frame: 0, column: 1 }) => {}
        other => panic!("Den = 32768: {other:?}"),
    }
    match Blob::new_checked(&patched(frame0 + 4, &i16::MIN.to_le_bytes())[..]) {
        Err(BlobError::ProfileOutOfRange { frame: 0, column: 1 }) => {}
        other => panic!("a height of -32768 quanta: {other:?}"),
    }
    let index = 128 + 12 + 32;
    match Blob::new_checked(&patched(index + 4, &5u32.to_le_bytes())[..]) {
        Err(BlobError::BadSplashIndex { frame: 1 }) => {}
        other => panic!("splash index: {other:?}"),
    }
}

#[test]
fn animator_settings_out_of_range_get_typed_errors() {
    let b = tiny_blob();
    let blob = Blob::new_checked(&b[..]).unwrap();
    let defaults = Settings::from_blob(&blob);
    assert!(matches!(
        Surge::<8, 4, 2>::new(blob, defaults).err(),
        Some(SettingsError::SizeMismatch { what: "columns", blob: 4, animator: 8 })
    ));
    assert!(matches!(
        Surge::<4, 4, 3>::new(blob, defaults).err(),
        Some(SettingsError::SizeMismatch { what: "slices", .. })
    ));
    let mut animator = Surge::<4, 4, 2>::new(blob, defaults).unwrap();
    let too_big = Settings { fluctuation: U2F14::from_num(1.5), ..defaults };
    assert!(matches!(
        animator.set_settings(too_big),
        Err(SettingsError::OutOfRange { field: "fluctuation", .. })
    ));
    let no_speed = Settings { speed: U16F16::from_num(0), ..defaults };
    assert!(matches!(animator.set_settings(no_speed), Err(SettingsError::OutOfRange { field: "speed", .. })));
    let mut row = [0i16; 4];
    assert!(animator.row(4, &mut row).is_err());
    // M = 7 and K = 2 share no factor: the window needs 2·floor(2·2/1)+1 = 9 entries (fits);
    // M = 4093 with K = 2: 2·4 + 1 = 9 as well; a wide window exceeds the capacity.
    let wide = patched(80, &(64u32 << 16).to_le_bytes());
    let wide_blob = Blob::new_checked(&wide[..]).unwrap();
    assert!(matches!(
        Surge::<4, 3, 2>::new(wide_blob, defaults).err(),
        Some(SettingsError::KernelTooLarge { needed: 257, .. })
    ));
}

#[test]
fn constraint_6_is_checked_against_the_actual_table() {
    // A table whose peak is 1: F = 1 passes, and F · max|N| = 1 is the limit.
    let b = tiny_blob();
    let blob = Blob::new_checked(&b[..]).unwrap();
    let mut animator = Surge::<4, 4, 2>::new(blob, Settings::from_blob(&blob)).unwrap();
    let at_limit = Settings { fluctuation: U2F14::from_num(1.0), ..Settings::from_blob(&blob) };
    assert!(animator.set_settings(at_limit).is_ok());
    let past = Settings { fluctuation: U2F14::from_bits(16385), ..at_limit };
    assert!(animator.set_settings(past).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = Blob::new_checked(&bytes[..]);
    }

    #[test]
    fn corrupted_blobs_with_fixed_crc_never_panic_and_play_safely(
        edits in proptest::collection::vec((0usize..260, any::<u8>()), 1..6),
        tau in any::<u32>(),
    ) {
        let mut b = tiny_blob();
        for (at, v) in edits {
            let at = at % (b.len() - 4);
            b[at] = v;
        }
        let end = b.len() - 4;
        let crc = crc32(&b[..end]);
        b[end..].copy_from_slice(&crc.to_le_bytes());
        if let Ok(blob) = Blob::new_checked(&b[..])
            && let Ok(mut animator) = Surge::<4, 4, 2>::new(blob, Settings::from_blob(&blob))
        {
            animator.set_clock(U16F16::from_bits(tau));
            let mut field = [[0i16; 4]; 4];
            animator.fill(&mut field);
            let _ = animator.slice_splashes(0).count();
        }
    }
}

/// The header alone decides whether a file can be a blob of its length (issue 13: a 3 GB file
/// was read whole before its magic was checked): `check_header` on the first 128 bytes agrees
/// with `new_checked` on the whole blob.
#[test]
fn the_header_alone_is_checked_against_the_file_length() {
    use waveslice_core::blob::{HEADER_LEN, check_header};
    let blob = tiny_blob();
    let head = &blob[..usize::from(HEADER_LEN)];
    let fields = check_header(head, blob.len() as u64).expect("the header of a valid blob");
    assert_eq!(&fields, Blob::new_checked(&blob[..]).expect("valid").fields());
    assert!(matches!(
        check_header(head, blob.len() as u64 + 1),
        Err(BlobError::LengthMismatch { got, .. }) if got == blob.len() as u64 + 1
    ));
    assert!(matches!(check_header(head, 3 << 30), Err(BlobError::LengthMismatch { .. })));
    assert!(matches!(check_header(&[0u8; 128], 3 << 30), Err(BlobError::BadMagic { .. })));
    assert!(matches!(check_header(&head[..100], blob.len() as u64), Err(BlobError::Truncated { .. })));
}

#[test]
fn the_writer_refuses_columns_the_format_cannot_hold() {
    let fields = tiny_fields();
    let mut bytes = vec![0u8; blob_len(&fields).unwrap()];
    let mut w = BlobWriter::new(&mut bytes, &fields).unwrap();
    w.set_noise(&NOISE).unwrap();
    for (den, num, column) in [
        ([1, 32768, 1, 1], [0; 4], 1),
        ([1, 1, 1, 0], [0, 0, 0, 5], 3),
        ([2, 2, 2, 2], [0, 0, 2 * 32767 + 1, 0], 2),
    ] {
        match w.push_frame(&den, &num, &[]) {
            Err(e @ waveslice_core::EmitError::ProfileColumn { frame: 0, column: c, .. }) if c == column => {
                assert!(e.to_string().contains(&format!("column {column}")), "{e}")
            }
            other => panic!("Den {den:?}, Num {num:?}: {other:?}"),
        }
    }
    // Nothing was written: the first good frame is still frame 0.
    w.push_frame(&DEN[0], &NUM[0], &[splash(1), splash(2)]).unwrap();
}
