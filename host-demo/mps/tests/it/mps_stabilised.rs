//! Oracles of the stabilised MPS model (SPEC §2) on hand-built particle arrangements: the
//! PND rate against a finite difference, the corrected gradient on a linear field, shifting
//! at a flat free surface, and the classification cases (flat surface, interior, droplets,
//! the inflow buffer's open end).

use waveslice_mps::classify::{Class, Classifier, Observation, Thresholds};
use waveslice_mps::gradient::CorrectedGradient;
use waveslice_mps::kernels::Kernels;
use waveslice_mps::neighbourhood::{Neighbourhood, determinant};
use waveslice_mps::neighbours::{CellGrid, NeighbourList};
use waveslice_mps::particles::{Kind, Rect};
use waveslice_mps::scene::{Model, Scene};
use waveslice_mps::shifting::shifts;
use waveslice_mps::source::pnd_rate;
use waveslice_mps::surface::SurfaceTest;

const L0: f64 = 0.01;

/// SplitMix64 in [0, 1): a fixed, dependency-free jitter.
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A `columns × rows` block of water on the lattice, centres at `((i + ½) l0, (j + ½) l0)`.
fn lattice(columns: usize, rows: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for i in 0..columns {
        for j in 0..rows {
            out.push([(i as f64 + 0.5) * L0, (j as f64 + 0.5) * L0]);
        }
    }
    out
}

fn jittered(mut positions: Vec<[f64; 2]>, amplitude: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut state = seed;
    for p in &mut positions {
        p[0] += amplitude * L0 * (2.0 * uniform(&mut state) - 1.0);
        p[1] += amplitude * L0 * (2.0 * uniform(&mut state) - 1.0);
    }
    positions
}

fn kernels() -> Kernels {
    Kernels::new(L0, 2.1, 3.1)
}

fn lists(positions: &[[f64; 2]], kinds: &[Kind]) -> NeighbourList {
    let (mut x1, mut y1) = (0.0f64, 0.0f64);
    for p in positions {
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    let domain = Rect { x0: -0.1, y0: -0.1, x1: x1 + 0.1, y1: y1 + 0.1 };
    let radius = 3.3 * L0;
    NeighbourList::build(&CellGrid::new(domain, radius), positions, kinds, radius, Kind::in_pressure_solve)
}

fn pnd(kernels: &Kernels, positions: &[[f64; 2]], kinds: &[Kind]) -> Vec<f64> {
    Neighbourhood::measure(kernels, &lists(positions, kinds), positions, kinds).pnd
}

/// Particles at least `margin` spacings inside the block, where the full support is water.
fn interior(positions: &[[f64; 2]], columns: usize, rows: usize, margin: f64) -> Vec<usize> {
    (0..positions.len())
        .filter(|&i| {
            let [x, y] = positions[i];
            x > margin * L0
                && x < (columns as f64 - margin) * L0
                && y > margin * L0
                && y < (rows as f64 - margin) * L0
        })
        .collect()
}

#[test]
fn pnd_rate_equals_the_finite_difference_of_the_pnd_on_a_moving_lattice() {
    let k = kernels();
    let pos = jittered(lattice(12, 12), 0.15, 7);
    let kinds = vec![Kind::Water; pos.len()];
    let mut state = 99;
    let vel: Vec<[f64; 2]> =
        pos.iter().map(|_| [0.3 * (uniform(&mut state) - 0.5), 0.3 * (uniform(&mut state) - 0.5)]).collect();
    let rate = pnd_rate(&k, &lists(&pos, &kinds), &pos, &vel, &kinds);
    let h = 1e-7;
    let moved = |s: f64| -> Vec<[f64; 2]> {
        pos.iter().zip(&vel).map(|(p, u)| [p[0] + s * u[0], p[1] + s * u[1]]).collect()
    };
    let (ahead, behind) = (pnd(&k, &moved(h), &kinds), pnd(&k, &moved(-h), &kinds));
    let mut checked = 0;
    for i in 0..pos.len() {
        let fd = (ahead[i] - behind[i]) / (2.0 * h);
        assert!(
            (rate[i] - fd).abs() <= 1e-5 * fd.abs().max(1.0),
            "particle {i}: rate {} vs finite difference {fd}",
            rate[i]
        );
        checked += usize::from(fd.abs() > 1.0);
    }
    assert!(checked > pos.len() / 2, "the velocities must actually change the PND ({checked} particles)");
}

#[test]
fn corrected_gradient_is_exact_for_a_linear_pressure_on_a_disordered_arrangement() {
    let k = kernels();
    let (columns, rows) = (14, 14);
    let pos = jittered(lattice(columns, rows), 0.25, 3);
    let kinds = vec![Kind::Water; pos.len()];
    let list = lists(&pos, &kinds);
    let (a, b, c) = (1500.0, -2.0e4, 9.81e3);
    let pressure: Vec<f64> = pos.iter().map(|p| a + b * p[0] + c * p[1]).collect();
    let hood = Neighbourhood::measure(&k, &list, &pos, &kinds);
    let gradient = CorrectedGradient { density: 1000.0, gravity: 9.81 };
    let g = gradient.evaluate(&k, &list, &pos, &kinds, &pressure, &hood.moment);
    let classic = waveslice_mps::gradient::classic(&k, &list, &pos, &kinds, &pressure);
    let inside = interior(&pos, columns, rows, 2.5);
    assert!(inside.len() > 50);
    let mut classic_error: f64 = 0.0;
    for &i in &inside {
        assert!(determinant(hood.moment[i]) > 0.05);
        assert!((g[i][0] - b).abs() <= 1e-9 * b.abs(), "particle {i}: ∂p/∂x {} vs {b}", g[i][0]);
        assert!((g[i][1] - c).abs() <= 1e-9 * b.abs(), "particle {i}: ∂p/∂y {} vs {c}", g[i][1]);
        classic_error = classic_error.max((classic[i][0] - b).abs() / b.abs());
    }
    // The uncorrected gradient is not exact here: the test would notice a missing correction.
    assert!(classic_error > 0.05, "classic gradient error only {classic_error}");
}

fn still_test(model: Model) -> SurfaceTest {
    let text = format!(
        "[simulation]\nspacing = 0.01\ndt = 0.001\nsteps = 1\nmodel = \"{}\"\n[hydrostatic]\nwidth = 0.2\ndepth = 0.1\n",
        model.name()
    );
    let scene = Scene::from_toml_str(&text, "inline").expect("valid");
    SurfaceTest::new(&scene.simulation, kernels().n0_pnd)
}

fn classifier(model: Model) -> Classifier {
    Classifier {
        thresholds: Thresholds { splash_below: 0.49, surface_up_to: 0.96, n0: kernels().n0_pnd },
        test: still_test(model),
    }
}

#[test]
fn shifting_never_moves_a_flat_free_surface_normal_to_itself() {
    let k = kernels();
    let (columns, rows) = (20, 10);
    // Flat top row (y exact), disorder along it and below it. Only particles more than a
    // Laplacian radius from the block's sides count: the sides are free surface too.
    let mut pos = jittered(lattice(columns, rows), 0.2, 11);
    let top = (rows as f64 - 0.5) * L0;
    for (i, p) in pos.iter_mut().enumerate() {
        if i % rows == rows - 1 {
            p[1] = top;
        }
    }
    let kinds = vec![Kind::Water; pos.len()];
    let list = lists(&pos, &kinds);
    let hood = Neighbourhood::measure(&k, &list, &pos, &kinds);
    let test = still_test(Model::Stabilised);
    let surface: Vec<bool> =
        (0..pos.len()).map(|i| test.is_free_surface(hood.pnd[i], hood.asymmetry[i])).collect();
    let d = shifts(&k, &list, &list, &pos, &kinds, &surface, 0.05);
    let mut tangential: f64 = 0.0;
    for i in
        (0..pos.len()).filter(|i| i % rows == rows - 1 && pos[*i][0] > 5.0 * L0 && pos[*i][0] < 15.0 * L0)
    {
        assert!(surface[i], "top particle {i} must be free surface");
        // The normal comes from a line fit through the surface particles: exact for a flat row.
        assert!(d[i][1].abs() <= 1e-12 * L0, "top particle {i} moved normal: {:?}", d[i]);
        tangential = tangential.max(d[i][0].abs());
    }
    assert!(tangential > 1e-4 * L0, "the disorder must give a tangential shift");
}

#[test]
fn a_flat_free_surface_is_surface_and_the_water_under_it_deep() {
    let k = kernels();
    let (columns, rows) = (20, 8);
    let pos = lattice(columns, rows);
    let kinds = vec![Kind::Water; pos.len()];
    let list = lists(&pos, &kinds);
    let hood = Neighbourhood::measure(&k, &list, &pos, &kinds);
    let c = classifier(Model::Stabilised);
    for (i, &[x, y]) in pos.iter().enumerate() {
        if !(3.0 * L0..=17.0 * L0).contains(&x) || y < 3.0 * L0 {
            continue;
        }
        let class = c.classify(&Observation {
            kind: Kind::Water,
            pnd: hood.pnd[i],
            vector: hood.vector[i],
            touches_boundary: false,
        });
        let expected = if i % rows == rows - 1 { Class::Surface } else { Class::Deep };
        assert_eq!(class, expected, "particle at ({x}, {y}), asymmetry {}", hood.asymmetry[i]);
    }
}

#[test]
fn rarefied_interior_water_is_deep_in_the_stabilised_model_only() {
    let k = kernels();
    // A lattice stretched by 4 %: every interior PND falls below δ2 n0, but the neighbours
    // still surround each particle.
    let pos: Vec<[f64; 2]> = lattice(16, 16).iter().map(|p| [1.04 * p[0], 1.04 * p[1]]).collect();
    let kinds = vec![Kind::Water; pos.len()];
    let hood = Neighbourhood::measure(&k, &lists(&pos, &kinds), &pos, &kinds);
    for &i in &interior(&pos, 16, 16, 3.0) {
        assert!(hood.pnd[i] < 0.96 * k.n0_pnd);
        let o = Observation {
            kind: Kind::Water,
            pnd: hood.pnd[i],
            vector: hood.vector[i],
            touches_boundary: false,
        };
        assert_eq!(classifier(Model::Stabilised).classify(&o), Class::Deep);
        assert_eq!(classifier(Model::Classic).classify(&o), Class::Surface, "eq. (4) alone calls it surface");
    }
}

#[test]
fn crest_tips_and_droplets_are_splash_but_not_fronts_or_walls() {
    let c = classifier(Model::Stabilised);
    let lone = Observation { kind: Kind::Water, pnd: 0.0, vector: [0.0, 0.0], touches_boundary: false };
    assert_eq!(c.classify(&lone), Class::Splash);
    // A crest's tip, its neighbours below it and a little behind: PND 1.1, below δ1 n0.
    let tip = Observation { kind: Kind::Water, pnd: 1.1, vector: [0.3, -0.6], touches_boundary: false };
    assert_eq!(c.classify(&tip), Class::Splash);
    // The same PND on the face of a steep front (neighbours beside it) or under a lip
    // (neighbours above) is the wave's shape, not spray.
    for vector in [[0.6, -0.2], [-0.6, 0.0], [0.1, 0.6]] {
        assert_eq!(c.classify(&Observation { vector, ..tip }), Class::Surface, "{vector:?}");
    }
    // The same PND where the water meets a wall is the contact line, not spray.
    let contact = Observation { touches_boundary: true, ..tip };
    assert_eq!(c.classify(&contact), Class::Surface);
    assert_eq!(classifier(Model::Classic).classify(&contact), Class::Splash, "eq. (4) alone calls it splash");
}

#[test]
fn buffer_particles_at_the_open_end_are_never_splash_and_not_surface_below_the_top() {
    let n0 = kernels().n0_pnd;
    for model in [Model::Stabilised, Model::Classic] {
        let c = classifier(model);
        for kind in [Kind::Inflow, Kind::Outflow] {
            // A lone recycled particle, and one at the open end halfway down the buffer.
            let lone = Observation { kind, pnd: 0.0, vector: [0.0, 0.0], touches_boundary: false };
            assert_ne!(c.classify(&lone), Class::Splash, "{model:?} {kind:?}");
            let open_end = Observation { kind, pnd: 0.4 * n0, vector: [0.45, 0.0], touches_boundary: false };
            assert_ne!(c.classify(&open_end), Class::Splash, "{model:?} {kind:?}");
            if model == Model::Stabilised {
                let mid = Observation { kind, pnd: 0.6 * n0, vector: [0.45, 0.0], touches_boundary: false };
                assert_eq!(c.classify(&mid), Class::Deep, "{kind:?}: the open end is not free surface");
                let top = Observation { kind, pnd: 0.6 * n0, vector: [0.3, -0.35], touches_boundary: false };
                assert_eq!(c.classify(&top), Class::Surface, "{kind:?}: the top of the buffer is");
            }
        }
    }
}
