//! Determinism: a small bake and its height fields reproduce bit for bit, pinned by golden
//! digests, and so do the core's artificial splashes on it. The goldens live in
//! `waveslice_goldens` (`tests/goldens`), which the Cortex-M4 firmware (`tests/firmware`)
//! compiles in too.

use sha2::{Digest, Sha256};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{ArtificialSplashes, Blob, Foam, FoamMesh, HeightField, Settings, SlopeScale, Surge};
use waveslice_tests::{
    DIGEST_CLOCKS, DIGEST_FOAM, DIGEST_SPLASH_CAPACITY, DIGEST_SPLASH_STEP_Q16, DIGEST_SPLASHES, FNV_OFFSET,
    GOLDEN_BLOB_LEN, GOLDEN_BLOB_SHA256, GOLDEN_FOAM, GOLDEN_HEIGHT_AT, GOLDEN_HEIGHTS, GOLDEN_NORMALS,
    GOLDEN_SPLASHES, QUERY_GRID, QUERY_GRID_STEP_Q16, bake_or_panic, fnv1a64, tiny_scene,
};

const FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny.wsb");

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The digest the firmware prints: every height of every field, then every slice's frame.
pub fn heights_digest(bytes: &[u8]) -> u64 {
    let blob = Blob::new_checked(bytes).unwrap();
    let mut animator = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let mut h = FNV_OFFSET;
    let mut field = [[0i16; 16]; 16];
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        animator.fill(&mut field);
        for row in &field {
            for v in row {
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }
    h
}

/// The `height_at` digest the firmware prints: at each `DIGEST_CLOCKS` clock, the heights at
/// the `QUERY_GRID × QUERY_GRID` points `(i · QUERY_GRID_STEP_Q16, j · QUERY_GRID_STEP_Q16)`,
/// z outer, x inner (i16 LE; an error hashes as `i16::MIN`, which no valid point gives here).
pub fn height_at_digest(bytes: &[u8]) -> u64 {
    let blob = Blob::new_checked(bytes).unwrap();
    let mut animator = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let mut h = FNV_OFFSET;
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        for j in 0..QUERY_GRID as i32 {
            for i in 0..QUERY_GRID as i32 {
                let v =
                    animator.height_at(i * QUERY_GRID_STEP_Q16, j * QUERY_GRID_STEP_Q16).unwrap_or(i16::MIN);
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }
    h
}

/// The `height_at` digest of `animator` on a `grid × grid` grid of points `(i · step, j · step)`
/// at each `DIGEST_CLOCKS` clock, z outer, x inner (i16 LE; an error hashes as `i16::MIN`).
pub fn query_grid_digest<const N: usize, const M: usize, const K: usize>(
    animator: &mut Surge<'_, N, M, K>,
    grid: usize,
    step: i32,
) -> u64 {
    let mut h = FNV_OFFSET;
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        for j in 0..grid as i32 {
            for i in 0..grid as i32 {
                let v = animator.height_at(i * step, j * step).unwrap_or(i16::MIN);
                h = fnv1a64(h, &v.to_le_bytes());
            }
        }
    }
    h
}

/// The normals digest the firmware prints: at each `DIGEST_CLOCKS` clock, `normals_row` of
/// every row (the surge's own `slope_scale`), each normal's x, y, z (i16 LE).
pub fn normals_digest(bytes: &[u8]) -> u64 {
    let blob = Blob::new_checked(bytes).unwrap();
    let mut animator = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let scale = animator.slope_scale();
    let mut h = FNV_OFFSET;
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        for m in 0..16 {
            let mut normals = [[0i16; 3]; 16];
            animator.normals_row(m, scale, &mut normals).unwrap();
            for c in normals.iter().flatten() {
                h = fnv1a64(h, &c.to_le_bytes());
            }
        }
    }
    h
}

/// The splash digest the firmware prints: at each `DIGEST_CLOCKS` clock (tick i), advance the
/// store by `DIGEST_SPLASH_STEP_Q16`, spawn around every slice's real splashes, then hash the
/// live count, the dropped count and every particle's slice and position (LE).
pub fn splashes_digest(bytes: &[u8]) -> u64 {
    let blob = Blob::new_checked(bytes).unwrap();
    let mut animator = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let mut splashes = ArtificialSplashes::<DIGEST_SPLASH_CAPACITY>::new(DIGEST_SPLASHES).unwrap();
    let mut h = FNV_OFFSET;
    for (tick, tau) in DIGEST_CLOCKS.into_iter().enumerate() {
        animator.set_clock(U16F16::from_bits(tau));
        splashes.advance(U16F16::from_bits(DIGEST_SPLASH_STEP_Q16));
        splashes.spawn_from_animator(&animator, tick as u32);
        h = fnv1a64(h, &(splashes.particles().len() as u32).to_le_bytes());
        h = fnv1a64(h, &splashes.dropped().to_le_bytes());
        for (slice, position) in splashes.positions() {
            h = fnv1a64(h, &slice.to_le_bytes());
            for c in position {
                h = fnv1a64(h, &c.to_le_bytes());
            }
        }
    }
    h
}

/// The foam digest: at each `DIGEST_CLOCKS` clock, one `Foam::step` of the surge's rows and
/// every slice's splash particles, then `foam_row` of every mesh row (u8); also the total cover,
/// which must not be 0 (else the digest pins nothing but decay).
pub fn foam_digest(bytes: &[u8]) -> (u64, u32) {
    let blob = Blob::new_checked(bytes).unwrap();
    let mut animator = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let mesh = FoamMesh { columns: 16, rows: 16, slices: 32, scale: SlopeScale::new(blob.fields(), 16, 16) };
    let mut foam = Foam::<8, 8>::new(DIGEST_FOAM, mesh).unwrap();
    let (mut h, mut total) = (FNV_OFFSET, 0u32);
    for tau in DIGEST_CLOCKS {
        animator.set_clock(U16F16::from_bits(tau));
        let splashes: Vec<_> = (0..32).flat_map(|k| animator.slice_splashes(k)).collect();
        foam.step(&mut animator, splashes).unwrap();
        let mut row = [0u8; 16];
        for m in 0..16 {
            foam.foam_row(m, &mut row).unwrap();
            h = fnv1a64(h, &row);
            total += row.iter().map(|&v| u32::from(v)).sum::<u32>();
        }
    }
    (h, total)
}

#[test]
fn golden_digest_of_its_foam() {
    let (digest, total) = foam_digest(FIXTURE);
    assert!(total > 0, "the foam digest's settings leave the tiny fixture without foam");
    assert_eq!(digest, GOLDEN_FOAM, "got {digest:#018x}");
}

#[test]
fn the_committed_fixture_is_exactly_what_the_baker_produces_today() {
    let (sequence, settings) = tiny_scene();
    let (bytes, _) = bake_or_panic(&sequence, &settings);
    if std::env::var_os("WAVESLICE_BLESS").is_some() {
        std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/tiny.wsb"), &bytes).unwrap();
        println!(
            "blessed: ({}, \"{}\"), heights {:#018x}",
            bytes.len(),
            sha256_hex(&bytes),
            heights_digest(&bytes)
        );
    }
    assert!(
        bytes == FIXTURE,
        "tests/fixtures/tiny.wsb is stale: the bake changed (rerun with WAVESLICE_BLESS=1 if intended)"
    );
    // Baking twice gives the same bytes.
    assert_eq!(bake_or_panic(&sequence, &settings).0, bytes);
}

#[test]
fn golden_digest_of_the_small_bake() {
    assert_eq!((FIXTURE.len(), sha256_hex(FIXTURE).as_str()), (GOLDEN_BLOB_LEN, GOLDEN_BLOB_SHA256));
}

#[test]
fn golden_digest_of_its_height_fields() {
    assert_eq!(heights_digest(FIXTURE), GOLDEN_HEIGHTS, "got {:#018x}", heights_digest(FIXTURE));
}

#[test]
fn golden_digest_of_its_point_queries() {
    assert_eq!(height_at_digest(FIXTURE), GOLDEN_HEIGHT_AT, "got {:#018x}", height_at_digest(FIXTURE));
}

#[test]
fn golden_digest_of_its_normals() {
    assert_eq!(normals_digest(FIXTURE), GOLDEN_NORMALS, "got {:#018x}", normals_digest(FIXTURE));
}

#[test]
fn golden_digest_of_its_artificial_splashes() {
    assert_eq!(splashes_digest(FIXTURE), GOLDEN_SPLASHES, "got {:#018x}", splashes_digest(FIXTURE));
}

/// The ripple and whirlpool fixtures: what the baker produces today (bless with
/// `WAVESLICE_BLESS=1`), and the digests the firmware must reproduce on the Cortex-M4.
mod scenes {
    use super::*;
    use waveslice_core::{LeanWhirlpool, Ripple, Whirlpool};
    use waveslice_tests::{
        GOLDEN_RIPPLE, GOLDEN_WHIRLPOOL, TINY_RIPPLE_RING, field_digest, tiny_ripple_scene,
        tiny_whirlpool_scene,
    };

    const RIPPLE_FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny-ripple.wsb");
    const WHIRLPOOL_FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny-whirlpool.wsb");

    pub fn ripple_digest(bytes: &[u8]) -> u64 {
        let blob = Blob::new_checked(bytes).unwrap();
        let mut ripple =
            Ripple::<16, 16, 32, 2, TINY_RIPPLE_RING>::new(blob, Settings::from_blob(&blob)).unwrap();
        field_digest(&mut ripple)
    }

    pub fn whirlpool_digest(bytes: &[u8]) -> u64 {
        let blob = Blob::new_checked(bytes).unwrap();
        let mut whirlpool = Whirlpool::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
        let whole = field_digest(&mut whirlpool);
        let mut lean = LeanWhirlpool::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
        assert_eq!(field_digest(&mut lean), whole, "the lean whirlpool's heights differ from the plane's");
        whole
    }

    #[test]
    fn the_committed_scene_fixtures_are_what_the_baker_produces_today() {
        for (name, (sequence, settings), committed) in [
            ("tiny-ripple.wsb", tiny_ripple_scene(), RIPPLE_FIXTURE),
            ("tiny-whirlpool.wsb", tiny_whirlpool_scene(), WHIRLPOOL_FIXTURE),
        ] {
            let (bytes, _) = bake_or_panic(&sequence, &settings);
            if std::env::var_os("WAVESLICE_BLESS").is_some() {
                std::fs::write(format!("{}/fixtures/{name}", env!("CARGO_MANIFEST_DIR")), &bytes).unwrap();
                println!("blessed {name}: {} bytes", bytes.len());
            }
            assert!(
                bytes == committed,
                "tests/fixtures/{name} is stale (rerun with WAVESLICE_BLESS=1 if intended)"
            );
        }
    }

    #[test]
    fn golden_digests_of_the_scene_fixtures() {
        let (ripple, whirlpool) = (ripple_digest(RIPPLE_FIXTURE), whirlpool_digest(WHIRLPOOL_FIXTURE));
        println!("ripple {ripple:#018x}, whirlpool {whirlpool:#018x}");
        assert_eq!(ripple, GOLDEN_RIPPLE, "ripple: got {ripple:#018x}");
        assert_eq!(whirlpool, GOLDEN_WHIRLPOOL, "whirlpool: got {whirlpool:#018x}");
    }
}

/// The paper-sized fixtures (`waveslice_bake::presets::paper_fixture`): the firmware check
/// bakes the same three at build time and must reproduce these digests on the Cortex-M4.
mod paper {
    use super::*;
    use waveslice_bake::animation::SceneKind;
    use waveslice_bake::presets::paper_fixture;
    use waveslice_core::{FramePolicy, LeanWhirlpool, Ripple, Whirlpool};
    use waveslice_tests::{
        GOLDEN_PAPER_HEIGHT_AT, GOLDEN_PAPER_RIPPLE, GOLDEN_PAPER_SURGE, GOLDEN_PAPER_SURGE_FAST,
        GOLDEN_PAPER_WHIRLPOOL, PAPER_QUERY_GRID, PAPER_QUERY_GRID_STEP_Q16, PAPER_RIPPLE_RING,
        PAPER_SURGE_FAST_SPEED_Q16, field_digest,
    };

    fn bake(kind: SceneKind) -> Vec<u8> {
        let (sequence, settings) = paper_fixture(kind);
        bake_or_panic(&sequence, &settings).0
    }

    #[test]
    fn golden_digests_of_the_paper_sized_fixtures() {
        let surge = bake(SceneKind::Surge);
        let blob = Blob::new_checked(&surge[..]).unwrap();
        let mut animator = Box::new(Surge::<128, 128, 256>::new(blob, Settings::from_blob(&blob)).unwrap());
        let surge = field_digest(&mut *animator);
        let ripple = bake(SceneKind::Ripple);
        let blob = Blob::new_checked(&ripple[..]).unwrap();
        let mut animator = Box::new(
            Ripple::<128, 128, 256, 2, PAPER_RIPPLE_RING>::new(blob, Settings::from_blob(&blob)).unwrap(),
        );
        let ripple = field_digest(&mut *animator);
        let whirlpool = bake(SceneKind::Whirlpool);
        let blob = Blob::new_checked(&whirlpool[..]).unwrap();
        let mut animator =
            Box::new(Whirlpool::<128, 128, 128>::new(blob, Settings::from_blob(&blob)).unwrap());
        let whirlpool = field_digest(&mut *animator);
        let mut lean =
            Box::new(LeanWhirlpool::<128, 128, 128>::new(blob, Settings::from_blob(&blob)).unwrap());
        // The default pool holds every tile of the paper's spiral from its first use to its last.
        assert_eq!(lean.uncached_tiles(), 0, "tiles evaluated cell by cell");
        assert_eq!(
            field_digest(&mut *lean),
            whirlpool,
            "the lean whirlpool's heights differ from the plane's"
        );
        println!("paper digests: surge {surge:#018x}, ripple {ripple:#018x}, whirlpool {whirlpool:#018x}");
        assert_eq!(
            (surge, ripple, whirlpool),
            (GOLDEN_PAPER_SURGE, GOLDEN_PAPER_RIPPLE, GOLDEN_PAPER_WHIRLPOOL),
            "got {surge:#018x}, {ripple:#018x}, {whirlpool:#018x}"
        );
    }

    #[test]
    fn golden_digests_of_the_paper_sized_surge_without_shared_frames_and_of_its_point_queries() {
        let surge = bake(SceneKind::Surge);
        let blob = Blob::new_checked(&surge[..]).unwrap();
        let fast = Settings {
            speed: U16F16::from_bits(PAPER_SURGE_FAST_SPEED_Q16),
            policy: FramePolicy::Wrap,
            ..Settings::from_blob(&blob)
        };
        let mut animator = Box::new(Surge::<128, 128, 256>::new(blob, fast).unwrap());
        let digest = field_digest(&mut *animator);
        let mut animator = Box::new(Surge::<128, 128, 256>::new(blob, Settings::from_blob(&blob)).unwrap());
        let queries = super::query_grid_digest(&mut *animator, PAPER_QUERY_GRID, PAPER_QUERY_GRID_STEP_Q16);
        println!("paper surge without shared frames {digest:#018x}, point queries {queries:#018x}");
        assert_eq!(digest, GOLDEN_PAPER_SURGE_FAST, "got {digest:#018x}");
        assert_eq!(queries, GOLDEN_PAPER_HEIGHT_AT, "got {queries:#018x}");
    }
}
