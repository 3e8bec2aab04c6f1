//! The core's ripple and whirlpool animators against the surging one on identical frames
//! (SPEC §7, §9: "ripple, one direction"; a flat surface stays flat), and their construction
//! errors. The blobs are made from a surging bake by `rescene`, so these tests pin the core
//! alone, whatever the baker does.

use waveslice_core::blob::{Blob, OUTSIDE_ANNULUS, Scene};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{HeightField, LeanWhirlpool, Ripple, Settings, SettingsError, Surge, Whirlpool};
use waveslice_frames::{FrameScales, FrameSequence, SurfaceFrame};
use waveslice_tests::{bake_or_panic, rescene, small_scene};

const N: usize = 32;
const K: usize = 64;

fn ripple_scene(angles: &[f64]) -> Scene {
    let mut angles_deg = [0.0; 8];
    angles_deg[..angles.len()].copy_from_slice(angles);
    Scene::Ripple { directions: angles.len() as u8, angles_deg }
}

fn field<const W: usize>(animator: &mut impl HeightField<W>, tau: u32) -> Vec<[i16; W]> {
    animator.set_clock(U16F16::from_bits(tau));
    (0..animator.rows())
        .map(|m| {
            let mut row = [0i16; W];
            animator.row(m, &mut row).unwrap();
            row
        })
        .collect()
}

/// A surging bake of the small synthetic scene (N × N, K slices, 48 frames).
fn surge_bytes() -> Vec<u8> {
    let (_, sequence, settings) = small_scene(N as u32, K as u32, 48);
    bake_or_panic(&sequence, &settings).0
}

const CLOCKS: [u32; 4] = [0, 70_001, 3 << 16, 9 << 16];

#[test]
fn ripple_with_one_direction_at_zero_degrees_equals_the_surge_bit_for_bit() {
    let surge = surge_bytes();
    let blob = Blob::new_checked(&surge[..]).unwrap();
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    let one = rescene(&surge, ripple_scene(&[0.0]), &[], None, None);
    let ripple_blob = Blob::new_checked(&one[..]).unwrap();
    let mut ripple =
        Box::new(Ripple::<N, N, K, 1, 2>::new(ripple_blob, Settings::from_blob(&ripple_blob)).unwrap());
    for tau in CLOCKS {
        assert_eq!(field(&mut *ripple, tau), field(&mut animator, tau), "tau = {tau}");
    }
}

#[test]
fn ripple_at_ninety_degrees_is_the_surge_rotated() {
    let surge = surge_bytes();
    let blob = Blob::new_checked(&surge[..]).unwrap();
    let mut animator = Surge::<N, N, K>::new(blob, Settings::from_blob(&blob)).unwrap();
    let quarter = rescene(&surge, ripple_scene(&[90.0]), &[], None, None);
    let ripple_blob = Blob::new_checked(&quarter[..]).unwrap();
    let mut ripple =
        Box::new(Ripple::<N, N, K, 1, N>::new(ripple_blob, Settings::from_blob(&ripple_blob)).unwrap());
    for tau in CLOCKS {
        let local = field(&mut animator, tau);
        let turned = field(&mut *ripple, tau);
        for (m, row) in turned.iter().enumerate() {
            for (n, &h) in row.iter().enumerate() {
                assert_eq!(h, local[N - 1 - n][m], "output ({n}, {m}) at tau = {tau}");
            }
        }
    }
}

#[test]
fn ripple_rows_in_any_order_equal_rows_in_order() {
    let surge = surge_bytes();
    let noise: Vec<i16> =
        Blob::new_checked(&surge[..]).unwrap().noise_values().iter().map(|v| v.get()).collect();
    let reversed: Vec<i16> = noise.iter().rev().copied().collect();
    let paper = rescene(&surge, ripple_scene(&[15.0, -15.0]), &[noise, reversed], None, None);
    let blob = Blob::new_checked(&paper[..]).unwrap();
    let mut ripple = Box::new(Ripple::<N, N, K, 2, 12>::new(blob, Settings::from_blob(&blob)).unwrap());
    assert!(ripple.band_rows() <= 12, "{}", ripple.band_rows());
    let in_order = field(&mut *ripple, 5 << 16);
    ripple.set_clock(U16F16::from_bits(5 << 16));
    for m in (0..N).rev().step_by(3).chain([7, 7, 0]) {
        let mut row = [0i16; N];
        ripple.row(m, &mut row).unwrap();
        assert_eq!(row, in_order[m], "row {m}");
    }
    // The two directions differ (their own noise), so the mean is not either one alone.
    let one = rescene(
        &surge,
        ripple_scene(&[15.0]),
        &[],
        None,
        Some((blob.fields().length_x, blob.fields().length_z)),
    );
    let one_blob = Blob::new_checked(&one[..]).unwrap();
    let mut single =
        Box::new(Ripple::<N, N, K, 1, 12>::new(one_blob, Settings::from_blob(&one_blob)).unwrap());
    assert_ne!(field(&mut *single, 5 << 16), in_order);
}

/// A ripple blob of the small scene's frames at `angles`, each direction with its own noise.
fn ripple_bytes(angles: &[f64]) -> Vec<u8> {
    let surge = surge_bytes();
    let noise: Vec<i16> =
        Blob::new_checked(&surge[..]).unwrap().noise_values().iter().map(|v| v.get()).collect();
    let reversed: Vec<i16> = noise.iter().rev().copied().collect();
    rescene(&surge, ripple_scene(angles), &[noise, reversed], None, None)
}

/// A ring of `R` rows, smaller than the whole-row band of `angles`, cuts its slots into two
/// column blocks and still reproduces every height of the whole-row ring, rows in order or not;
/// a ring one row smaller than the blocks' band is refused, naming the rows needed.
fn ring_of_blocks_equals_whole_rows<const R: usize>(angles: [f64; 2]) {
    let bytes = ripple_bytes(&angles);
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut whole = Box::new(Ripple::<N, N, K, 2, N>::new(blob, Settings::from_blob(&blob)).unwrap());
    let (band, block_band) = (whole.band_rows(), whole.block_band_rows());
    assert_eq!(whole.ring_blocks(), 1);
    assert!(block_band <= R && R < band, "{angles:?}: R {R}, blocks {block_band}, whole rows {band}");
    let mut blocked = Box::new(Ripple::<N, N, K, 2, R>::new(blob, Settings::from_blob(&blob)).unwrap());
    assert_eq!(blocked.ring_blocks(), 2, "{angles:?}");
    for tau in CLOCKS {
        let expected = field(&mut *whole, tau);
        assert_eq!(field(&mut *blocked, tau), expected, "{angles:?}, tau = {tau}");
        for m in (0..N).rev().step_by(5).chain([3, 3, 0]) {
            let mut row = [0i16; N];
            blocked.row(m, &mut row).unwrap();
            assert_eq!(row, expected[m], "{angles:?}, tau = {tau}, row {m} out of order");
        }
    }
    match Ripple::<N, N, K, 2, 4>::new(blob, Settings::from_blob(&blob)) {
        Err(SettingsError::CapacityTooSmall { what: "ring rows", needed, capacity: 4 }) => {
            assert_eq!(needed as usize, block_band, "{angles:?}")
        }
        other => panic!("{angles:?}: a ring of 4 rows: {:?}", other.map(|_| ())),
    }
}

#[test]
fn a_ring_of_two_column_blocks_gives_the_whole_rows_ring_bit_for_bit() {
    // N = 32: ±15° needs 9 whole rows or 6 rows of blocks; ±40° 17 or 16 (at steep angles an
    // output row crosses nearly as many local rows in half its width).
    ring_of_blocks_equals_whole_rows::<8>([15.0, -15.0]);
    ring_of_blocks_equals_whole_rows::<16>([40.0, -40.0]);
}

/// The map of `docs/decisions.md` in float64, for a test blob (the baker has its own).
fn whirlpool_map(n: usize, m: usize, k: usize, a: f64, b: f64) -> Vec<[u32; 2]> {
    use std::f64::consts::TAU;
    let outer = a * (TAU * b).exp();
    let mut map = Vec::with_capacity(n * m);
    for row in 0..m {
        for col in 0..n {
            let (x, z) = ((col as f64 + 0.5) / n as f64 - 0.5, (row as f64 + 0.5) / m as f64 - 0.5);
            let r = x.hypot(z);
            if r < a || r > outer {
                map.push([OUTSIDE_ANNULUS; 2]);
                continue;
            }
            let t = (r / a).ln() / b;
            let c = (n as f64 * (1.0 - t / TAU) - 0.5).clamp(0.0, (n - 1) as f64);
            let kappa = (z.atan2(x) - t).rem_euclid(TAU) * k as f64 / TAU;
            let kappa_q16 = ((kappa * 65536.0).round() as u64 % ((k as u64) << 16)) as u32;
            map.push([(c * 65536.0).round() as u32, kappa_q16]);
        }
    }
    map
}

fn whirlpool_scene() -> Scene {
    Scene::Whirlpool { spiral_a: 15.0 / 128.0, spiral_b: 25.0 / 128.0 }
}

#[test]
fn a_flat_surface_stays_flat_in_every_scene() {
    let scales = FrameScales { length_x: 1.0, dt: 0.01, rest_level: 0.5 };
    let frame = SurfaceFrame {
        surface: (0..300).map(|i| [(i as f64 + 0.5) / 300.0, 0.55]).collect(),
        splash: vec![],
    };
    let sequence = FrameSequence { scales, frames: vec![frame; 8] };
    let settings = waveslice_bake::presets::surging_settings(N as u32, K as u32, 8);
    let (surge, _) = bake_or_panic(&sequence, &settings);
    let blob = Blob::new_checked(&surge[..]).unwrap();
    let p = blob.profile(0).unwrap();
    let level = p.height(3).unwrap();
    assert!(level > 0 && p.columns.iter().all(|c| c.height() == level), "a flat frame");

    let own: Vec<i16> = blob.noise_values().iter().map(|v| v.get()).collect();
    let paper = rescene(&surge, ripple_scene(&[15.0, -15.0]), &[own.clone(), own], None, None);
    let ripple_blob = Blob::new_checked(&paper[..]).unwrap();
    let mut ripple =
        Box::new(Ripple::<N, N, K, 2, 12>::new(ripple_blob, Settings::from_blob(&ripple_blob)).unwrap());
    let map = whirlpool_map(N, N, K, 15.0 / 128.0, 25.0 / 128.0);
    let spiral = rescene(&surge, whirlpool_scene(), &[], Some(&map), None);
    let spiral_blob = Blob::new_checked(&spiral[..]).unwrap();
    let mut whirlpool =
        Box::new(Whirlpool::<N, N, K>::new(spiral_blob, Settings::from_blob(&spiral_blob)).unwrap());
    // Three directions: the mean divides by 3, not a shift.
    let own: Vec<i16> = blob.noise_values().iter().map(|v| v.get()).collect();
    let three =
        rescene(&surge, ripple_scene(&[10.0, -20.0, 35.0]), &[own.clone(), own.clone(), own], None, None);
    let three_blob = Blob::new_checked(&three[..]).unwrap();
    let mut three =
        Box::new(Ripple::<N, N, K, 3, 16>::new(three_blob, Settings::from_blob(&three_blob)).unwrap());
    for tau in CLOCKS {
        assert!(field(&mut *ripple, tau).iter().flatten().all(|&h| h == level), "ripple at tau = {tau}");
        assert!(field(&mut *three, tau).iter().flatten().all(|&h| h == level), "3 directions at tau = {tau}");
        let turned = field(&mut *whirlpool, tau);
        for (cell, &h) in turned.iter().flatten().enumerate() {
            let expected = if map[cell][0] == OUTSIDE_ANNULUS { 0 } else { level };
            assert_eq!(h, expected, "whirlpool cell {cell} at tau = {tau}");
        }
    }
}

#[test]
fn animators_refuse_blobs_of_another_scene_and_too_small_capacities() {
    let surge = surge_bytes();
    let blob = Blob::new_checked(&surge[..]).unwrap();
    let settings = Settings::from_blob(&blob);
    let mismatch = |e: Option<SettingsError>| matches!(e, Some(SettingsError::SceneMismatch { .. }));
    assert!(mismatch(Ripple::<N, N, K, 2, 12>::new(blob, settings).err()));
    assert!(mismatch(Whirlpool::<N, N, K>::new(blob, settings).err()));

    let own: Vec<i16> = blob.noise_values().iter().map(|v| v.get()).collect();
    let paper = rescene(&surge, ripple_scene(&[15.0, -15.0]), &[own.clone(), own], None, None);
    let ripple_blob = Blob::new_checked(&paper[..]).unwrap();
    assert!(mismatch(Surge::<N, N, K>::new(ripple_blob, settings).err()));
    assert!(matches!(
        Ripple::<N, N, K, 1, 12>::new(ripple_blob, settings).err(),
        Some(SettingsError::CapacityTooSmall { what: "directions", needed: 2, capacity: 1 })
    ));
    assert!(matches!(
        Ripple::<N, N, K, 2, 3>::new(ripple_blob, settings).err(),
        Some(SettingsError::CapacityTooSmall { what: "ring rows", capacity: 3, .. })
    ));

    let map = whirlpool_map(N, N, K, 15.0 / 128.0, 25.0 / 128.0);
    let spiral = rescene(&surge, whirlpool_scene(), &[], Some(&map), None);
    let spiral_blob = Blob::new_checked(&spiral[..]).unwrap();
    assert!(mismatch(Surge::<N, N, K>::new(spiral_blob, settings).err()));
    assert!(matches!(
        Whirlpool::<N, 16, K>::new(spiral_blob, settings).err(),
        Some(SettingsError::SizeMismatch { blob: 32, animator: 16, .. })
    ));
}

/// The lean whirlpool's tiles against the whole plane, bit for bit: rows in order (with the
/// plane's empty-cell report), reversed and strided (tiles evicted before their last use are
/// computed again), with a pool row per plane row (every tile finds one), the default pool
/// (too small for this spiral at 32 columns: some tiles are evaluated cell by cell) and one
/// pool row per block (most are).
#[test]
fn the_lean_whirlpool_equals_the_whole_plane_in_any_row_order_and_pool() {
    let surge = surge_bytes();
    let map = whirlpool_map(N, N, K, 15.0 / 128.0, 25.0 / 128.0);
    let spiral = rescene(&surge, whirlpool_scene(), &[], Some(&map), None);
    let blob = Blob::new_checked(&spiral[..]).unwrap();
    let settings = Settings::from_blob(&blob);
    let mut plane = Box::new(Whirlpool::<N, N, K>::new(blob, settings).unwrap());
    let mut lean = Box::new(LeanWhirlpool::<N, N, K, K>::new(blob, settings).unwrap());
    let mut default = Box::new(LeanWhirlpool::<N, N, K>::new(blob, settings).unwrap());
    let mut one_row = Box::new(LeanWhirlpool::<N, N, K, 1>::new(blob, settings).unwrap());
    assert_eq!(lean.uncached_tiles(), 0, "a pool row per plane row holds every tile");
    assert!(one_row.uncached_tiles() > default.uncached_tiles(), "one pool row per block holds fewer");
    let reversed: Vec<usize> = (0..N).rev().collect();
    let strided: Vec<usize> = (0..N).map(|i| i * 7 % N).collect();
    for tau in CLOCKS {
        let (mut want, mut got) = ([0i16; N], [0i16; N]);
        for animator in [&mut *lean as &mut dyn HeightField<N>, &mut *default, &mut *one_row] {
            plane.set_clock(U16F16::from_bits(tau));
            animator.set_clock(U16F16::from_bits(tau));
            for m in 0..N {
                let expected = plane.row(m, &mut want).unwrap();
                assert_eq!(animator.row(m, &mut got).unwrap(), expected, "row {m} at tau = {tau}");
                assert_eq!(got, want, "row {m} at tau = {tau}");
                for n in 0..N {
                    assert_eq!(animator.last_row_empty(n), plane.last_row_empty(n), "cell ({n}, {m})");
                }
            }
        }
        let whole = field(&mut *plane, tau);
        for order in [&reversed, &strided] {
            lean.set_clock(U16F16::from_bits(tau));
            for &m in order {
                lean.row(m, &mut got).unwrap();
                assert_eq!(got, whole[m], "row {m} out of order at tau = {tau}");
            }
        }
    }
}
