//! The disturbance layer on the committed tiny fixtures: `Disturbed` adds it to `row`,
//! `height_at` and `normals_row` of every scene (and is the scene itself while idle), the motion
//! queries against their definitions, the tick clock, and the scripted sequence's golden digest.

use waveslice_core::disturbance::{
    Disturbance, Disturbed, DisturbedError, LayerScales, MotionError, Mover, TickClock,
};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{
    Blob, HeightField, QueryError, RowOutOfRange, RowReport, Settings, SettingsError, SlopeScale, Surge,
    Whirlpool,
};
use waveslice_core::{Ripple, rng::SplitMix64};
use waveslice_tests::{
    DISTURB_DAMPING_Q16, DISTURB_SCRIPT, DISTURB_TAU_PER_TICK_Q16, DISTURB_TICKS, GOLDEN_DISTURBANCE,
    TINY_RIPPLE_RING, apply, disturbance_digest, tiny_disturbed,
};

const FIXTURE: &[u8] = include_bytes!("../../fixtures/tiny.wsb");
const RIPPLE: &[u8] = include_bytes!("../../fixtures/tiny-ripple.wsb");
const WHIRLPOOL: &[u8] = include_bytes!("../../fixtures/tiny-whirlpool.wsb");

type Layer = Disturbance<16, 8, 8>;

fn clock() -> TickClock {
    TickClock::new(U16F16::from_bits(DISTURB_TAU_PER_TICK_Q16))
}

fn layer_for(bytes: &[u8]) -> Layer {
    let blob = Blob::new_checked(bytes).unwrap();
    let scales = LayerScales::of(blob.fields(), 16, &Settings::from_blob(&blob), clock());
    Layer::new(scales, DISTURB_DAMPING_Q16).unwrap()
}

/// A field whose rows are given: the trait's default `height_at` and `normals_row` over them.
struct Given([[i16; 16]; 16]);

impl HeightField<16> for Given {
    fn rows(&self) -> usize {
        16
    }
    fn set_clock(&mut self, _: U16F16) {}
    fn set_settings(&mut self, _: Settings) -> Result<(), SettingsError> {
        Ok(())
    }
    fn settings(&self) -> Settings {
        unreachable!()
    }
    fn row(&mut self, m: usize, heights: &mut [i16; 16]) -> Result<RowReport, RowOutOfRange> {
        *heights = *self.0.get(m).ok_or(RowOutOfRange { row: m as u32, rows: 16 })?;
        Ok(RowReport::default())
    }
    fn last_row_empty(&self, _: usize) -> bool {
        false
    }
}

fn rows_of(field: &mut impl HeightField<16>) -> [[i16; 16]; 16] {
    let mut rows = [[0i16; 16]; 16];
    for (m, row) in rows.iter_mut().enumerate() {
        field.row(m, row).unwrap();
    }
    rows
}

fn normals_of(field: &mut impl HeightField<16>, scale: SlopeScale) -> Vec<[[i16; 3]; 16]> {
    (0..16)
        .map(|m| {
            let mut n = [[0i16; 3]; 16];
            field.normals_row(m, scale, &mut n).unwrap();
            n
        })
        .collect()
}

/// Drives `scene` disturbed and a twin of it undisturbed through the script's first 60 ticks
/// and checks, every 5 ticks, the layer in rows, points and normals.
fn check_wrapper<F: HeightField<16> + Clone>(scene: F, bytes: &[u8]) {
    let blob = Blob::new_checked(bytes).unwrap();
    let scale = SlopeScale::new(blob.fields(), 16, 16);
    let mut twin = scene.clone();
    let mut field = Disturbed::new(scene, layer_for(bytes), clock()).unwrap();
    // Idle: the scene itself.
    twin.set_clock(U16F16::ZERO);
    assert_eq!(rows_of(&mut field), rows_of(&mut twin));
    assert_eq!(normals_of(&mut field, scale), normals_of(&mut twin, scale));
    let mut rng = SplitMix64::new(25);
    let mut checked_active = 0;
    for tick in 0..60u64 {
        if tick > 0 {
            field.step().unwrap();
        }
        for &(_, input) in DISTURB_SCRIPT.iter().filter(|(t, _)| *t == tick) {
            apply_to(&mut field, input);
        }
        if tick % 5 != 0 {
            continue;
        }
        twin.set_clock(clock().tau(tick).unwrap());
        let base = rows_of(&mut twin);
        let disturbed = rows_of(&mut field);
        let layer = field.layer();
        checked_active += layer.is_active() as u32;
        for m in 0..16 {
            let mut own = [0i16; 16];
            layer.row_into(m, &mut own);
            for n in 0..16 {
                let want = (base[m][n] as i32 + own[n] as i32).clamp(-32768, 32767) as i16;
                assert_eq!(disturbed[m][n], want, "tick {tick}, cell ({n}, {m})");
            }
        }
        // Points: at cell centres the rows; elsewhere the scene's point plus the layer's.
        for _ in 0..40 {
            let (x, z) = ((rng.next_u64() % (16 << 16)) as i32, (rng.next_u64() % (16 << 16)) as i32);
            let want = twin.height_at(x, z).unwrap() as i32 + field.layer().value_at(x, z).unwrap() as i32;
            assert_eq!(field.height_at(x, z).unwrap(), want.clamp(-32768, 32767) as i16, "({x}, {z})");
            let (n, m) = (x as usize >> 16, z as usize >> 16);
            let centre = field.height_at(((n as i32) << 16) | 1 << 15, ((m as i32) << 16) | 1 << 15).unwrap();
            assert_eq!(centre, disturbed[m][n]);
        }
        // Normals: those of the disturbed rows.
        assert_eq!(normals_of(&mut field, scale), normals_of(&mut Given(disturbed), scale), "tick {tick}");
    }
    assert!(checked_active >= 10, "the layer was active at {checked_active} checks");
}

fn apply_to<F: HeightField<16>>(field: &mut Disturbed<F, 16, 8, 8>, input: waveslice_tests::DisturbInput) {
    use waveslice_tests::DisturbInput;
    let layer = field.layer_mut();
    match input {
        DisturbInput::Impulse { x_q16, z_q16, radius_q16, strength } => {
            let _ = layer.impulse(x_q16, z_q16, radius_q16, strength);
        }
        DisturbInput::Mover { slot, mover } => {
            let _ = layer.set_mover(slot, mover);
        }
    }
}

#[test]
fn every_scene_gets_the_layer_in_its_rows_points_and_normals_and_is_itself_while_idle() {
    let blob = Blob::new_checked(FIXTURE).unwrap();
    check_wrapper(Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap(), FIXTURE);
    let blob = Blob::new_checked(RIPPLE).unwrap();
    let ripple = Ripple::<16, 16, 32, 2, TINY_RIPPLE_RING>::new(blob, Settings::from_blob(&blob)).unwrap();
    check_wrapper(ripple, RIPPLE);
    let blob = Blob::new_checked(WHIRLPOOL).unwrap();
    check_wrapper(Whirlpool::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap(), WHIRLPOOL);
}

/// Heights at `points` now.
fn heights<F: HeightField<16>>(field: &mut F, points: &[(i32, i32)]) -> Vec<i16> {
    points.iter().map(|&(x, z)| field.height_at(x, z).unwrap()).collect()
}

fn velocity_against_height_at<F: HeightField<16>>(mut field: Disturbed<F, 16, 8, 8>) {
    let mut rng = SplitMix64::new(7);
    let points: Vec<(i32, i32)> = (0..64)
        .map(|i| match i {
            0 => (0, 0),
            1 => (16 << 16, 16 << 16),
            _ => ((rng.next_u64() % ((16 << 16) + 1)) as i32, (rng.next_u64() % ((16 << 16) + 1)) as i32),
        })
        .collect();
    assert_eq!(field.velocity_at(1 << 16, 1 << 16), Err(MotionError::FirstTick));
    let (mut moving_layer, mut moving_field) = (0, 0);
    for tick in 0..DISTURB_TICKS {
        let before = heights(&mut field, &points);
        let layer_before: Vec<i16> =
            points.iter().map(|&(x, z)| field.layer().value_at(x, z).unwrap()).collect();
        field.step().unwrap();
        for &(_, input) in DISTURB_SCRIPT.iter().filter(|(t, _)| *t == tick + 1) {
            apply_to(&mut field, input);
        }
        let velocities: Vec<i32> = points.iter().map(|&(x, z)| field.velocity_at(x, z).unwrap()).collect();
        let now = heights(&mut field, &points);
        for (p, ((&v, &a), &b)) in velocities.iter().zip(&now).zip(&before).enumerate() {
            assert_eq!(v, a as i32 - b as i32, "tick {}, point {:?}", tick + 1, points[p]);
            moving_field += (v != 0) as u32;
        }
        for (p, &b) in layer_before.iter().enumerate() {
            moving_layer += (field.layer().value_at(points[p].0, points[p].1).unwrap() != b) as u32;
        }
    }
    assert!(moving_layer > 1000 && moving_field > 1000, "{moving_layer} {moving_field}");
}

#[test]
fn velocity_at_is_the_finite_difference_of_height_at_over_one_tick() {
    velocity_against_height_at(tiny_disturbed(FIXTURE).unwrap());
    let blob = Blob::new_checked(RIPPLE).unwrap();
    let ripple = Ripple::<16, 16, 32, 2, TINY_RIPPLE_RING>::new(blob, Settings::from_blob(&blob)).unwrap();
    velocity_against_height_at(Disturbed::new(ripple, layer_for(RIPPLE), clock()).unwrap());
}

#[test]
fn footprint_height_is_the_rounded_mean_of_the_cells_whose_centres_lie_inside() {
    let mut field = tiny_disturbed(FIXTURE).unwrap();
    field.layer_mut().impulse(6 << 16, 9 << 16, 4 << 16, 9000).unwrap();
    for _ in 0..7 {
        field.step().unwrap();
    }
    let rows = rows_of(&mut field);
    let mut rng = SplitMix64::new(3);
    for _ in 0..300 {
        let (x, z) = ((rng.next_u64() % ((16 << 16) + 1)) as i32, (rng.next_u64() % ((16 << 16) + 1)) as i32);
        let (rx, rz) = ((rng.next_u64() % (6 << 16)) as i32, (rng.next_u64() % (3 << 16)) as i32);
        let inside = |c: usize, v: i32, r: i32| {
            let centre = ((c as i64) << 16) + (1 << 15);
            centre >= v as i64 - r as i64 && centre <= v as i64 + r as i64
        };
        let cells: Vec<i16> = (0..16)
            .flat_map(|m| (0..16).map(move |n| (n, m)))
            .filter(|&(n, m)| inside(n, x, rx) && inside(m, z, rz))
            .map(|(n, m)| rows[m][n])
            .collect();
        let want = if cells.is_empty() {
            field.height_at(x, z).unwrap()
        } else {
            let sum: i64 = cells.iter().map(|&h| h as i64).sum();
            (sum as f64 / cells.len() as f64 + 0.5).floor() as i16
        };
        assert_eq!(field.footprint_height(x, z, rx, rz).unwrap(), want, "({x}, {z}) ± ({rx}, {rz})");
    }
    // The whole mesh: the mean of every cell.
    let all: i64 = rows.iter().flatten().map(|&h| h as i64).sum();
    let mean = (all as f64 / 256.0 + 0.5).floor() as i16;
    assert_eq!(field.footprint_height(8 << 16, 8 << 16, 16 << 16, 16 << 16).unwrap(), mean);
}

#[test]
fn motion_queries_refuse_bad_input_with_the_value_and_its_range() {
    let mut field = tiny_disturbed(FIXTURE).unwrap();
    let e = field.velocity_at(0, 0).unwrap_err();
    assert_eq!(e, MotionError::FirstTick);
    assert!(e.to_string().contains("tick >= 1"), "{e}");
    field.step().unwrap();
    let e = field.velocity_at(-1, 0).unwrap_err();
    assert!(matches!(e, MotionError::Query(QueryError::OutsideMesh { x_q16: -1, .. })), "{e:?}");
    let e = field.footprint_height(0, 17 << 16, 0, 0).unwrap_err();
    assert!(matches!(e, MotionError::Query(QueryError::OutsideMesh { .. })), "{e:?}");
    let e = field.footprint_height(0, 0, -5, 0).unwrap_err();
    assert_eq!(e, MotionError::Footprint { what: "rx", value_q16: -5, max_q16: 16 << 16 });
    assert!(e.to_string().contains("allowed: 0..=16 cells"), "{e}");
    let e = field.footprint_height(0, 0, 0, (16 << 16) + 1).unwrap_err();
    assert!(matches!(e, MotionError::Footprint { what: "rz", .. }), "{e:?}");
    // A layer for other rows.
    let blob = Blob::new_checked(FIXTURE).unwrap();
    let surge = Surge::<16, 16, 32>::new(blob, Settings::from_blob(&blob)).unwrap();
    let scales =
        LayerScales { rows: 32, ..LayerScales::of(blob.fields(), 16, &Settings::from_blob(&blob), clock()) };
    let layer = Layer::new(scales, 0).unwrap();
    let e = Disturbed::new(surge.clone(), layer, clock()).unwrap_err();
    assert_eq!(e, DisturbedError::Rows { scene: 16, layer: 32 });
    // Past the clock's range, step refuses and nothing moves.
    let mut field =
        Disturbed::new(surge, layer_for(FIXTURE), TickClock::new(U16F16::from_bits(u32::MAX))).unwrap();
    field.step().unwrap();
    assert!(field.step().is_err());
    assert_eq!(field.tick(), 1);
}

#[test]
fn any_future_tick_of_the_baked_field_is_sampled_directly() {
    let mut stepped = tiny_disturbed(FIXTURE).unwrap();
    let mut direct = tiny_disturbed(FIXTURE).unwrap().into_parts().0;
    for tick in 1..=200u64 {
        stepped.step().unwrap();
        if tick % 37 == 0 {
            direct.set_clock(clock().tau(tick).unwrap());
            assert_eq!(rows_of(&mut stepped), rows_of(&mut direct), "tick {tick}");
        }
    }
}

#[test]
fn a_mover_leaves_a_wake_on_the_scene() {
    let mut field = tiny_disturbed(FIXTURE).unwrap();
    let mut twin = tiny_disturbed(FIXTURE).unwrap();
    let m = Mover {
        x_q16: 2 << 16,
        z_q16: 8 << 16,
        vx_q16: 1 << 14,
        vz_q16: 0,
        radius_q16: 3 << 16,
        strength: -400,
    };
    field.layer_mut().set_mover(0, Some(m)).unwrap();
    for _ in 0..40 {
        field.step().unwrap();
        twin.step().unwrap();
    }
    // Behind the mover (x = 2 .. 12 cells) the water differs from the undisturbed twin.
    let (a, b) = (rows_of(&mut field), rows_of(&mut twin));
    let differ = (2..12).filter(|&n| a[8][n] != b[8][n]).count();
    assert!(differ >= 8, "{differ} cells of the wake differ: {:?} vs {:?}", a[8], b[8]);
}

#[test]
fn the_scripted_disturbance_sequence_reproduces_its_golden_digest() {
    let first = disturbance_digest(FIXTURE).unwrap();
    assert_eq!(first, disturbance_digest(FIXTURE).unwrap());
    assert_eq!(
        first, GOLDEN_DISTURBANCE,
        "the scripted disturbance digest changed: {first:#018x} (update GOLDEN_DISTURBANCE in tests/goldens, then run tests/firmware/run.sh)"
    );
    // Refused inputs leave the layer alone: the script without them gives the same digest
    // but for their words, so check them directly.
    let mut field = tiny_disturbed(FIXTURE).unwrap();
    let refused: Vec<_> =
        DISTURB_SCRIPT.iter().filter(|(t, _)| *t == 30).map(|&(_, i)| apply(&mut field, i)).collect();
    assert_eq!(refused, [[u32::MAX, 0]; 3]);
    assert!(!field.layer().is_active());
}
