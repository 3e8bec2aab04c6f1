//! The stability guards fire, and past the Courant limit the method fails silently
//! (which is why the guard exists).

use waveslice_mps::guards::SimError;
use waveslice_mps::run::{RunOptions, simulate};
use waveslice_mps::scene::{Model, Scene, SceneError};
use waveslice_mps::solver::Simulation;
use waveslice_mps::validation as validate;

/// The small dam break without sub-steps: these tests are about what one Δt does.
fn small_dam_break() -> Scene {
    let mut scene =
        Scene::from_toml_str(validate::scenes::DAM_BREAK_SMALL, "dam-break-small").expect("valid");
    scene.simulation.max_substeps = 1;
    scene
}

#[test]
fn too_large_dt_is_rejected_before_the_run() {
    let mut scene = small_dam_break();
    scene.simulation.dt = 0.0015;
    let e = simulate(&scene, &RunOptions::default(), |_| {}).expect_err("rejected");
    assert!(matches!(e, SimError::Scene(SceneError::TimeStepBeyondGuard { number: "Courant", .. })), "{e:?}");
}

/// The run-time guard sees the real speed: a Δt that passes the up-front estimate only
/// because the limit was raised fires as soon as the water is fast enough.
#[test]
fn courant_guard_fires_during_the_run() {
    let mut scene = small_dam_break();
    scene.simulation.dt = 0.0012; // nominal Courant 0.56
    scene.simulation.courant_limit = 0.3;
    let mut sim = Simulation::new(&scene);
    let err = loop {
        if let Err(e) = sim.step() {
            break e;
        }
        assert!(sim.steps_done < 400, "the guard never fired");
    };
    match err {
        SimError::Courant { step, value, limit, max_dt, .. } => {
            assert!(value > limit && limit == 0.3);
            assert!(step > 1, "the water starts at rest");
            assert!(max_dt < 0.0012);
            assert!(err.to_string().contains("simulation.dt"), "message names the remedy");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn pressure_solve_that_cannot_converge_is_an_error() {
    let mut scene = small_dam_break();
    scene.simulation.ppe_max_iterations = 2;
    scene.simulation.ppe_tolerance = 1e-10;
    let e = simulate(&scene, &RunOptions::default(), |_| {}).expect_err("must fail");
    match e {
        SimError::PressureNotConverged { step: 1, iterations: 2, residual, tolerance } => {
            assert!(residual > tolerance);
        }
        other => panic!("{other:?}"),
    }
}

/// Past the Courant limit this method does not quietly give a good answer. At nominal
/// Courant 0.2 (the guard's limit) the classic model's physics only removes energy
/// (viscosity, collisions, the wall impact); its PND-source projection adds a little while the
/// column first compresses (measured: peak E/E0 = 1.0097), so the bound is 1.02. The
/// stabilised model gains a little more within the limit (measured peak E/E0 1.035 at T ≈ 1.5):
/// its corrected gradient is not conservative at the free surface, so its bound is 1.05.
/// Without the Courant-scaled shifting it reached 1.27, or blew up (docs/mps.md). At nominal
/// Courant 1, with the guard raised out of the way, the
/// run either injects energy well past that or shoots particles through the walls, and the
/// domain guard stops it. Either symptom is a failure the user sees, which is the point: "did
/// not crash" is not a pass, and a result past the limit is not trusted.
#[test]
fn past_the_limit_the_method_fails_visibly() {
    for (model, bound) in [(Model::Classic, 1.02), (Model::Stabilised, 1.05)] {
        let mut base = small_dam_break();
        base.simulation.model = model;
        let run = |courant: f64| {
            let mut scene = base.clone();
            let s = &mut scene.simulation;
            let speed = 2.0 * (s.gravity * 0.292f64).sqrt();
            s.dt = courant * s.spacing / speed;
            s.steps = (0.2 / s.dt).round() as usize; // t = 0.2 s, T = 2.3
            s.stride = 1;
            s.courant_limit = 10.0;
            validate::dam_break(&scene, true).expect("runs")
        };
        let within = run(0.2);
        let peak = |r: &validate::DamBreakResult| r.energy.iter().fold(0.0f64, |m, e| m.max(e.1));
        assert!(within.stopped.is_none(), "{model:?}: {:?}", within.stopped);
        assert!(peak(&within) <= bound, "{model:?}: energy grew within the limit: {}", peak(&within));
        let beyond = run(1.0);
        println!(
            "{}: peak E/E0: Courant 0.2 → {:.4}, Courant 1 → {:.4} ({:?})",
            model.name(),
            peak(&within),
            peak(&beyond),
            beyond.stopped
        );
        assert!(
            beyond.stopped.is_some() || peak(&beyond) > bound + 0.03,
            "{model:?}: past the limit the run looked fine: {beyond:?}"
        );
    }
}
