extern crate std;

use std::format;
use std::string::ToString;

use super::*;
use crate::rng::SplitMix64;

/// Scales with Δx = `dx` m, Δz = `dz` m on `gx × gz` grid cells, wave speed `c` m/s and a tick of `dt` s.
fn scales(gx: usize, gz: usize, rows: u32, dx: f64, dz: f64, c: f64, dt: f64) -> LayerScales {
    LayerScales {
        length_x: dx * gx as f64,
        length_z: dz * gz as f64,
        depth: c * c / GRAVITY,
        rows,
        seconds_per_tick: dt,
    }
}

fn random_state<const N: usize, const GX: usize, const GZ: usize>(
    layer: &mut Disturbance<N, GX, GZ>,
    rng: &mut SplitMix64,
    amplitude: i32,
) {
    let mut now = [[0i32; GX]; GZ];
    let mut before = [[0i32; GX]; GZ];
    let value = |rng: &mut SplitMix64| {
        let units = (amplitude as i64) << UNIT_BITS;
        ((rng.next_u64() % (2 * units as u64 + 1)) as i64 - units) as i32
    };
    for (row, prev) in now.iter_mut().zip(before.iter_mut()) {
        for (h, p) in row.iter_mut().zip(prev.iter_mut()) {
            *h = value(rng);
            *p = value(rng);
        }
    }
    layer.set_state(&now, &before);
}

/// Runs `episodes × steps` random steps from random states, with random Courant numbers up
/// to the bound and random damping, and checks at every step that the energy did not grow
/// (skipping steps that saturated, which are counted). Returns (steps checked, saturated).
fn energy_never_grows<const N: usize, const GX: usize, const GZ: usize>(
    rows: u32,
    seed: u64,
    episodes: usize,
    steps: usize,
) -> (usize, usize) {
    let mut rng = SplitMix64::new(seed);
    let (mut checked, mut saturated) = (0, 0);
    for episode in 0..episodes {
        // Courant number in (0, 1], split unevenly between the axes; damping 0..=max.
        let c2 = (rng.next_uniform() * 0.999 + 0.001).min(1.0);
        let share = rng.next_uniform() * 0.8 + 0.1;
        let (cx, cz) = (libm::sqrt(c2 * share), libm::sqrt(c2 * (1.0 - share)));
        let damping = match episode % 4 {
            0 => 0,
            _ => (rng.next_u64() % (MAX_DAMPING_Q16 as u64 + 1)) as u32,
        };
        // c = 1 m/s, Δt = 1 s: k = 1 / Δ².
        let s = scales(GX, GZ, rows, 1.0 / cx, 1.0 / cz, 1.0, 1.0);
        let mut layer = Disturbance::<N, GX, GZ>::new(s, damping).unwrap();
        let amplitude = [30, 1000, 12000][episode % 3];
        random_state(&mut layer, &mut rng, amplitude);
        let mut e = layer.energy();
        assert!(e >= 0, "energy {e} < 0 at Courant {}", layer.courant());
        for _ in 0..steps {
            let report = layer.step();
            let e_new = layer.energy();
            if report.saturated > 0 {
                saturated += 1;
            } else {
                assert!(
                    e_new <= e,
                    "episode {episode}: energy grew from {e} to {e_new} (k = {:?}, damping {damping})",
                    layer.coefficients()
                );
                assert!(e_new >= 0, "energy {e_new} < 0");
                checked += 1;
            }
            e = e_new;
        }
    }
    (checked, saturated)
}

#[test]
fn the_energy_never_grows_over_a_million_random_steps() {
    let (a, sa) = energy_never_grows::<8, 8, 8>(8, 1, 1100, 500);
    let (b, sb) = energy_never_grows::<32, 16, 8>(32, 2, 500, 400);
    let (c, sc) = energy_never_grows::<4, 4, 2>(4, 3, 1000, 300);
    assert!(a + b + c >= 1_000_000, "{} steps checked", a + b + c);
    // Saturation needs a large random velocity field: rare.
    assert!(sa + sb + sc < (a + b + c) / 100, "{} saturated steps", sa + sb + sc);
}

#[test]
fn an_idle_layer_stays_exactly_zero_and_a_disturbed_one_drains_back_to_it() {
    let s = scales(16, 16, 16, 1.0, 1.0, 1.0, 0.5);
    let mut layer = Disturbance::<16, 16, 16>::new(s, DEFAULT_DAMPING_Q16 * 8).unwrap();
    assert!(layer.step().idle);
    layer.impulse(8 << 16, 8 << 16, 3 << 16, 4000).unwrap();
    assert!(layer.is_active());
    let mut steps = 0;
    while layer.is_active() && steps < 100_000 {
        layer.step();
        steps += 1;
    }
    assert!(!layer.is_active(), "still active after {steps} steps");
    assert!(layer.grid().iter().chain(layer.previous_grid()).flatten().all(|&h| h == 0));
}

/// The ring's crest along a ray from grid cell `(ci, cj)` in direction `(di, dj)`: the
/// distance (grid cells) of the largest value, refined by a parabola through its neighbours.
fn crest<const N: usize, const G: usize>(
    layer: &Disturbance<N, G, G>,
    (ci, cj): (usize, usize),
    (di, dj): (isize, isize),
) -> f64 {
    let g = layer.grid();
    let at = |k: isize| g[(cj as isize + k * dj) as usize][(ci as isize + k * di) as usize] as f64;
    let far = (G / 2 - 2) as isize;
    let best = (2..far).max_by(|&a, &b| at(a).total_cmp(&at(b))).unwrap();
    let (l, c, r) = (at(best - 1), at(best), at(best + 1));
    let offset = 0.5 * (l - r) / (l - 2.0 * c + r);
    let step = ((di * di + dj * dj) as f64).sqrt();
    (best as f64 + offset) * step
}

#[test]
fn a_ring_from_a_point_impulse_travels_at_the_documented_speed_within_5_percent() {
    // Δx = Δz = 0.5 m, depth 0.4 m: c = √(9.81 · 0.4) = 1.98 m/s; at 10 ticks per second
    // the documented speed is c · Δt / Δx = 0.396 grid cells per tick.
    const G: usize = 112;
    let s = LayerScales { length_x: 56.0, length_z: 56.0, depth: 0.4, rows: G as u32, seconds_per_tick: 0.1 };
    let documented = s.wave_speed() * s.seconds_per_tick / 0.5;
    let mut layer = Disturbance::<G, G, G>::new(s, DEFAULT_DAMPING_Q16).unwrap();
    assert!((layer.cells_per_tick_x() - documented).abs() < 1e-4 * documented);
    let centre = (G / 2, G / 2);
    let at_centre = ((G as i32 / 2) << 16) | (1 << 15);
    layer.impulse(at_centre, at_centre, 3 << 16, 8000).unwrap();
    let (t1, t2) = (40, 110);
    let mut crests = [[0.0; 3]; 2];
    for t in 1..=t2 {
        layer.step();
        for (i, &tt) in [t1, t2].iter().enumerate() {
            if t == tt {
                crests[i] = [
                    crest(&layer, centre, (1, 0)),
                    crest(&layer, centre, (0, -1)),
                    crest(&layer, centre, (1, 1)),
                ];
            }
        }
    }
    for (d, name) in ["+x", "-z", "diagonal"].iter().enumerate() {
        let speed = (crests[1][d] - crests[0][d]) / (t2 - t1) as f64;
        let error = (speed - documented).abs() / documented;
        std::println!(
            "ring speed {name}: {speed:.4} grid cells per tick, documented {documented:.4}, {:+.2} %",
            (speed / documented - 1.0) * 100.0
        );
        assert!(
            error < 0.05,
            "{name}: ring speed {speed:.4} cells/tick against {documented:.4}: {:.2} %",
            error * 100.0
        );
    }
}

/// The row path gives each mesh cell exactly the point path's value at its centre.
fn rows_match_points<const N: usize, const GX: usize, const GZ: usize>(rows: u32, seed: u64) {
    let s = scales(GX, GZ, rows, 1.0, 1.0, 0.5, 0.5);
    let mut layer = Disturbance::<N, GX, GZ>::new(s, 0).unwrap();
    let mut rng = SplitMix64::new(seed);
    for round in 0..20 {
        random_state(&mut layer, &mut rng, [32767, 300, 3][round % 3]);
        if round % 5 == 4 {
            // Mostly-zero grids: the skipped spans.
            layer.clear();
            layer.impulse(0, 0, layer.radius_range_q16().0, 9000).unwrap();
        }
        for m in 0..rows as usize {
            let mut base = [0i16; N];
            for h in base.iter_mut() {
                *h = (rng.next_u64() % 65536) as u16 as i16;
            }
            let mut row = base;
            layer.add_to_row(m, &mut row);
            for (n, (&h, &b)) in row.iter().zip(&base).enumerate() {
                let v =
                    layer.value_at(((n as i32) << 16) | (1 << 15), ((m as i32) << 16) | (1 << 15)).unwrap();
                assert_eq!(h, (b as i32 + v as i32).clamp(-32768, 32767) as i16, "cell ({n}, {m})");
            }
        }
    }
}

#[test]
fn a_row_is_the_point_values_at_its_cell_centres() {
    rows_match_points::<8, 8, 8>(8, 1);
    rows_match_points::<16, 8, 4>(16, 2);
    rows_match_points::<32, 4, 2>(16, 3);
    rows_match_points::<128, 32, 32>(128, 4);
    rows_match_points::<64, 1, 1>(64, 5);
}

#[test]
fn a_point_value_lies_between_its_grid_corners_and_is_constant_past_the_outer_centres() {
    let s = scales(4, 4, 16, 1.0, 1.0, 0.5, 0.5);
    let mut layer = Disturbance::<16, 4, 4>::new(s, 0).unwrap();
    let mut rng = SplitMix64::new(9);
    random_state(&mut layer, &mut rng, 20000);
    let g = layer.grid().map(|row| row.map(to_quanta));
    // Grid centre (i, j) at mesh ((i + ½) · 4, (j + ½) · 4) cells.
    let centre = |i: i32| (4 * i + 2) << 16;
    for j in 0..4 {
        for i in 0..4 {
            assert_eq!(layer.value_at(centre(i), centre(j)).unwrap(), g[j as usize][i as usize]);
        }
    }
    assert_eq!(layer.value_at(0, 0).unwrap(), g[0][0]);
    assert_eq!(layer.value_at(16 << 16, 16 << 16).unwrap(), g[3][3]);
    let v = layer.value_at(centre(1) + 30000, centre(2) + 12345).unwrap();
    let corners = [g[2][1], g[2][2], g[3][1], g[3][2]];
    assert!(v >= *corners.iter().min().unwrap() && v <= *corners.iter().max().unwrap());
    assert!(matches!(layer.value_at(-1, 0), Err(crate::QueryError::OutsideMesh { .. })));
}

#[test]
fn construction_refuses_a_courant_number_past_its_bound_and_names_it() {
    // C = c · Δt · √2 / Δx = 1 · 0.75 · √2 = 1.06.
    let s = scales(8, 8, 8, 1.0, 1.0, 1.0, 0.75);
    let e = Disturbance::<8, 8, 8>::new(s, 0).unwrap_err();
    let LayerError::Courant { courant, bound, .. } = e else { panic!("{e:?}") };
    assert!((courant - 1.0607).abs() < 1e-3 && bound == 1.0, "{courant}");
    let text = e.to_string();
    assert!(text.contains("Courant number") && text.contains("1.0607") && text.contains("bound 1"), "{text}");
    // At the bound itself (0.7071 · √2 = 1): accepted.
    let s = scales(8, 8, 8, 1.0, 1.0, 1.0, core::f64::consts::FRAC_1_SQRT_2 - 1e-9);
    assert!(Disturbance::<8, 8, 8>::new(s, 0).is_ok());
}

#[test]
fn construction_refuses_bad_grids_depths_ticks_and_damping() {
    let good = scales(8, 8, 8, 1.0, 1.0, 1.0, 0.1);
    let rows = |rows| LayerScales { rows, ..good };
    assert_eq!(
        Disturbance::<8, 8, 8>::new(rows(12), 0).unwrap_err(),
        LayerError::GridRatio { axis: "z", mesh: 12, grid: 8 }
    );
    assert!(matches!(Disturbance::<8, 8, 8>::new(rows(24), 0), Err(LayerError::GridRatio { .. })));
    let e = Disturbance::<8, 8, 8>::new(LayerScales { depth: -0.1, ..good }, 0).unwrap_err();
    assert_eq!(e, LayerError::Depth { depth_m: -0.1 });
    assert!(e.to_string().contains("-0.1 m"), "{e}");
    let e = Disturbance::<8, 8, 8>::new(LayerScales { seconds_per_tick: 0.0, ..good }, 0).unwrap_err();
    assert_eq!(e, LayerError::Scale { what: "seconds_per_tick", value: 0.0 });
    let e = Disturbance::<8, 8, 8>::new(LayerScales { seconds_per_tick: 1e-7, ..good }, 0).unwrap_err();
    assert!(matches!(e, LayerError::CourantRoundsToZero { axis: "x", .. }), "{e:?}");
    let e = Disturbance::<8, 8, 8>::new(good, MAX_DAMPING_Q16 + 1).unwrap_err();
    assert_eq!(e, LayerError::Damping { damping_q16: MAX_DAMPING_Q16 + 1, max_q16: MAX_DAMPING_Q16 });
    assert!(e.to_string().contains(&format!("0..={MAX_DAMPING_Q16}")));
}

#[test]
fn sources_refuse_bad_input_and_leave_the_layer_alone() {
    let s = scales(8, 8, 16, 1.0, 1.0, 1.0, 0.1);
    let mut layer = Disturbance::<16, 8, 8>::new(s, 0).unwrap();
    let (min, max) = layer.radius_range_q16();
    assert_eq!((min, max), (2 << 16, 8 << 16));
    let e = layer.impulse(17 << 16, 0, min, 100).unwrap_err();
    assert_eq!(e, SourceError::OutsideMesh { x_q16: 17 << 16, z_q16: 0, columns: 16, rows: 16 });
    assert!(e.to_string().contains("outside the mesh"), "{e}");
    let e = layer.impulse(0, -1, min, 100).unwrap_err();
    assert!(matches!(e, SourceError::OutsideMesh { .. }));
    let e = layer.impulse(0, 0, min - 1, 100).unwrap_err();
    assert_eq!(e, SourceError::Radius { radius_q16: min - 1, min_q16: min, max_q16: max });
    assert!(e.to_string().contains("allowed: 2..=8 cells"), "{e}");
    let e = layer.impulse(0, 0, min, MAX_STRENGTH + 1).unwrap_err();
    assert_eq!(e, SourceError::Strength { strength: MAX_STRENGTH + 1, max: MAX_STRENGTH });
    assert!(e.to_string().contains("-16384..=16384"), "{e}");
    let mover = Mover { x_q16: 0, z_q16: 0, vx_q16: 3 << 16, vz_q16: 0, radius_q16: min, strength: 10 };
    let e = layer.set_mover(0, Some(mover)).unwrap_err();
    assert_eq!(e, SourceError::Velocity { vx_q16: 3 << 16, vz_q16: 0, max_q16: 2 << 16 });
    assert_eq!(
        layer.set_mover(MOVERS, None).unwrap_err(),
        SourceError::Slot { slot: MOVERS as u32, slots: 4 }
    );
    assert!(!layer.is_active());
    assert!(layer.grid().iter().flatten().all(|&h| h == 0));
}

#[test]
fn a_source_that_would_overflow_saturates_and_says_so() {
    let s = scales(8, 8, 8, 1.0, 1.0, 1.0, 0.1);
    let mut layer = Disturbance::<8, 8, 8>::new(s, 0).unwrap();
    let centre = (4 << 16) | (1 << 15);
    let first = layer.impulse(centre, centre, 2 << 16, MAX_STRENGTH).unwrap();
    assert_eq!(first.saturated, 0);
    assert_eq!(layer.grid()[4][4], MAX_STRENGTH << UNIT_BITS);
    let second = layer.impulse(centre, centre, 2 << 16, MAX_STRENGTH).unwrap();
    assert!(second.saturated >= 1, "{second:?}");
    assert_eq!(layer.grid()[4][4], UNIT_MAX);
    assert_eq!(layer.value_at(centre, centre).unwrap(), i16::MAX);
    // The bump: peak at the centre, 0 at and past the radius, symmetric.
    let g = layer.grid();
    assert_eq!(g[4][3], g[4][5]);
    assert_eq!(g[3][4], g[5][4]);
    assert_eq!(g[4][2], 0);
}

#[test]
fn a_mover_leaves_a_trail_and_is_removed_when_it_leaves_the_mesh() {
    let s = scales(32, 16, 16, 1.0, 1.0, 1.0, 0.2);
    let mut layer = Disturbance::<32, 32, 16>::new(s, DEFAULT_DAMPING_Q16).unwrap();
    let mover = Mover {
        x_q16: 2 << 16,
        z_q16: 8 << 16,
        vx_q16: 1 << 15,
        vz_q16: 0,
        radius_q16: 2 << 16,
        strength: -300,
    };
    layer.set_mover(1, Some(mover)).unwrap();
    for _ in 0..20 {
        assert_eq!(layer.step().movers_left, 0);
    }
    assert_eq!(layer.mover(1).unwrap().x_q16, 12 << 16);
    // Disturbed behind the mover, quiet well ahead of it.
    let row = &layer.grid()[8];
    assert!(row[4..11].iter().any(|&h| h != 0));
    assert!(row[24..].iter().all(|&h| h == 0), "{row:?}");
    let mut left = 0;
    for _ in 0..60 {
        left += layer.step().movers_left;
    }
    assert_eq!(left, 1);
    assert_eq!(layer.mover(1), None);
}

#[test]
fn the_tick_clock_is_exact_and_refuses_ticks_past_its_range() {
    let clock = TickClock::new(fixed::types::U16F16::from_bits(3));
    assert_eq!(clock.tau(1_000_000).unwrap().to_bits(), 3_000_000);
    assert_eq!(clock.last_tick(), u32::MAX as u64 / 3);
    let e = clock.tau(clock.last_tick() + 1).unwrap_err();
    assert_eq!(e, TickError { tick: clock.last_tick() + 1, last: clock.last_tick() });
    assert!(e.to_string().contains("allowed: 0..="));
    assert!(clock.tau(u64::MAX).is_err());
}
