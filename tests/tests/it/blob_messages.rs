//! Corrupted blobs are refused with messages that name the culprit (issue 22): the scene kind
//! whose block does not match, the length that makes a ripple's domain too small, the
//! whirlpool map's cell and value. Each blob here has its CRC recomputed, as a deliberate edit
//! would, so the check that fires is the one under test.

use waveslice_core::blob::{HeaderFields, crc32};
use waveslice_core::profile::ProfileBuilder;
use waveslice_core::{Blob, BlobError, Found, ProfileError};
use waveslice_goldens::support::tiny_surge_fields;

const SURGE: &[u8] = include_bytes!("../../fixtures/tiny.wsb");
const RIPPLE: &[u8] = include_bytes!("../../fixtures/tiny-ripple.wsb");
const WHIRLPOOL: &[u8] = include_bytes!("../../fixtures/tiny-whirlpool.wsb");

/// `blob` with `value` written at `at` and the CRC recomputed.
fn edited(blob: &[u8], at: usize, value: &[u8]) -> Vec<u8> {
    let mut b = blob.to_vec();
    b[at..at + value.len()].copy_from_slice(value);
    let end = b.len() - 4;
    let crc = crc32(&b[..end]);
    b[end..].copy_from_slice(&crc.to_le_bytes());
    b
}

/// The header's scene kind, offset 94.
const SCENE_KIND: usize = 94;

fn refusal(bytes: &[u8]) -> (BlobError, String) {
    let e = Blob::new_checked(bytes).expect_err("refused");
    (e, e.to_string())
}

/// A ripple relabelled a surge: "blob length 4672 bytes disagrees with the header's
/// total_len 4672" blamed the length, which is right.
#[test]
fn a_ripple_blob_labelled_a_surge_is_named_by_its_scene_kind() {
    let (e, text) = refusal(&edited(RIPPLE, SCENE_KIND, &0u16.to_le_bytes()));
    assert!(matches!(e, BlobError::SectionsMismatch { scene_kind: 0, sized_for: Some(1), .. }), "{e:?}");
    assert!(text.contains("scene_kind = 0 (surge)") && text.contains("sized for a ripple"), "{text}");
    assert!(!text.contains("disagrees with the header's total_len"), "{text}");
}

/// A surge relabelled a ripple: "scene reserved = 4183031122" read its noise as a block.
#[test]
fn a_surge_blob_labelled_a_ripple_says_its_block_does_not_match() {
    let (e, text) = refusal(&edited(SURGE, SCENE_KIND, &1u16.to_le_bytes()));
    assert!(matches!(e, BlobError::SceneBlockMismatch { scene_kind: 1, .. }), "{e:?}");
    assert!(text.starts_with("scene_kind = 1 (ripple), but the scene block"), "{text}");
    assert!(text.contains("does not match the block") && !text.contains("scene reserved"), "{text}");
    // And labelled a whirlpool, and a ripple labelled a whirlpool (two directions, not one).
    for blob in
        [edited(SURGE, SCENE_KIND, &2u16.to_le_bytes()), edited(RIPPLE, SCENE_KIND, &2u16.to_le_bytes())]
    {
        let (e, text) = refusal(&blob);
        assert!(matches!(e, BlobError::SceneBlockMismatch { scene_kind: 2, .. }), "{e:?}");
        assert!(text.contains("(whirlpool)") && text.contains("does not match"), "{text}");
    }
    // A whirlpool labelled a ripple decodes as a one-direction ripple, sized for the whirlpool.
    let (e, _) = refusal(&edited(WHIRLPOOL, SCENE_KIND, &1u16.to_le_bytes()));
    assert!(matches!(e, BlobError::SectionsMismatch { scene_kind: 1, sized_for: Some(2), .. }), "{e:?}");
}

/// `length_z = 1e-6` under the ripple's ±15° was reported as `angles_deg`.
#[test]
fn a_ripple_domain_too_thin_names_length_z_and_its_value() {
    let (e, text) = refusal(&edited(RIPPLE, 40, &1e-6f64.to_le_bytes()));
    match e {
        BlobError::OutOfRange { field: "length_z", found: Found::Float(v), .. } => assert_eq!(v, 1e-6),
        other => panic!("{other:?}"),
    }
    assert!(text.contains("length_z = 1e-6") && !text.contains("angles_deg"), "{text}");
}

/// "header field whirlpool map = 37": 37 was the cell, not the value, and the map is no
/// header field.
#[test]
fn a_whirlpool_map_entry_out_of_range_names_its_cell_and_value() {
    let blob = Blob::new_checked(WHIRLPOOL).expect("the fixture parses");
    let fields = *blob.fields();
    let map_start = blob.layout().map as usize;
    // Cell 37 of the 16 × 16 mesh: row 2, column 5. Its column coordinate past N − 1.
    let cell = 37usize;
    let at = map_start + 8 * cell;
    let bad = 40u32 << 16;
    let (e, text) = refusal(&edited(WHIRLPOOL, at, &bad.to_le_bytes()));
    match e {
        BlobError::MapEntryOutOfRange { row: 2, column: 5, x_q16, .. } => assert_eq!(x_q16, bad),
        other => panic!("{other:?}"),
    }
    assert_eq!(fields.columns, 16);
    assert!(text.contains("whirlpool map entry of output cell (row 2, column 5)"), "{text}");
    assert!(text.contains("column 40") && text.contains("column <= 15"), "{text}");
    assert!(!text.contains("header field"), "{text}");
}

/// "particle 0 at y = 0.15 m is beyond 32767 height quanta": the culprit was vx.
#[test]
fn a_splash_velocity_that_does_not_fit_is_named_as_such() {
    let fields = HeaderFields {
        noise_rows: 2,
        splash_total: 1,
        rest_level: 0.1,
        height_quantum: 2e-6,
        noise_cutoff: 1.0,
        ..tiny_surge_fields(4, 4, 2)
    };
    let builder = ProfileBuilder::new(&fields).expect("valid");
    let e = builder.splash(0, [0.06, 0.15, 1e6, 0.0]).expect_err("vx does not fit");
    match e {
        ProfileError::SplashOutOfRange { particle: 0, field: "vx", value, .. } => assert_eq!(value, 1e6),
        other => panic!("{other:?}"),
    }
    let text = e.to_string();
    assert!(text.contains("vx = 1e6 m/s") && !text.contains("y = 0.15"), "{text}");
    assert!(builder.splash(0, [0.06, 0.15, 1.0, 0.0]).is_ok());
}
