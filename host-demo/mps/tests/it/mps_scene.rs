//! Every malformed scene file gets its own error, before any simulation starts (issue 3,
//! "Bad input").

use waveslice_mps::scene::{Scene, SceneError, Setup};
use waveslice_mps::{Given, RangeError};

const GOOD: &str = "
[simulation]
spacing = 0.01
dt = 0.001
steps = 100

[hydrostatic]
width = 0.2
depth = 0.1
";

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::from_toml_str(text, "test.toml")
}

/// The error as the CLI prints it: its own message, then each cause from `source()`.
fn message(e: &SceneError) -> String {
    let mut text = e.to_string();
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        text = format!("{text}: {c}");
        cause = c.source();
    }
    text
}

fn error(text: &str) -> SceneError {
    let e = parse(text).expect_err("must be rejected");
    // Every message names the file or the key.
    let message = message(&e);
    assert!(message.contains("test.toml") || message.contains('`'), "vague message: {message}");
    e
}

#[test]
fn good_scene_parses_with_defaults() {
    let s = parse(GOOD).expect("valid");
    assert_eq!(s.simulation.stride, 1);
    assert_eq!(s.simulation.re_laplacian, 3.1);
    assert!(matches!(s.setup, Setup::Hydrostatic(_)));
    assert!(s.animation.is_empty());
}

#[test]
fn bundled_scenes_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("scenes/ exists") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert_eq!(
        n, 15,
        "six scenes (the whirlpool reuses the ripple's simulation), their -small twins, the deep \
         hydrostatic tank and the figures' long surging and ripple scenes"
    );
}

#[test]
fn animation_tables_are_kept_unparsed() {
    let text = format!("{GOOD}\n[mesh]\ncolumns = 128\nanything = \"kept\"\n[noise]\nbeta = 2.0\n");
    let s = parse(&text).expect("valid");
    assert_eq!(s.animation["mesh"]["anything"].as_str(), Some("kept"));
    assert_eq!(s.animation["noise"]["beta"].as_float(), Some(2.0));
}

#[test]
fn the_scene_table_is_kept_unparsed_with_the_animation_tables() {
    let text = format!("{GOOD}\n[scene]\nkind = \"ripple\"\nangles_deg = [15.0, -15.0]\n");
    let s = parse(&text).expect("valid");
    assert_eq!(s.animation["scene"]["kind"].as_str(), Some("ripple"));
    assert_eq!(s.animation["scene"]["angles_deg"].as_array().map(Vec::len), Some(2));
}

#[test]
fn unknown_key_is_named() {
    let e = error(&GOOD.replace("steps = 100", "steps = 100\nstpes = 3"));
    assert!(matches!(&e, SceneError::UnknownKey { key, .. } if key == "stpes"), "{e:?}");
    let e = error(&GOOD.replace("depth = 0.1", "depth = 0.1\ncolour = 1"));
    assert!(matches!(&e, SceneError::UnknownKey { key, .. } if key == "colour"), "{e:?}");
}

#[test]
fn unknown_table_is_named() {
    let e = error(&format!("{GOOD}\n[render]\nfov = 60\n"));
    assert!(matches!(&e, SceneError::UnknownKey { key, .. } if key == "render"), "{e:?}");
}

#[test]
fn missing_value_is_named() {
    let e = error(&GOOD.replace("dt = 0.001\n", ""));
    assert_eq!(e, SceneError::MissingKey { origin: "test.toml".into(), key: "dt".into() });
    let e = error(&GOOD.replace("depth = 0.1\n", ""));
    assert!(matches!(&e, SceneError::MissingKey { key, .. } if key == "depth"), "{e:?}");
}

#[test]
fn exactly_one_setup() {
    let e = error("[simulation]\nspacing = 0.01\ndt = 0.001\nsteps = 1\n");
    assert!(matches!(e, SceneError::Setup { found: 0, .. }), "{e:?}");
    let e = error(&format!("{GOOD}\n[dam_break]\na = 0.1\n"));
    assert!(matches!(e, SceneError::Setup { found: 2, .. }), "{e:?}");
}

#[test]
fn syntax_and_type_errors() {
    assert!(matches!(error("[simulation\nspacing = 1"), SceneError::Syntax { .. }));
    let e = error(&GOOD.replace("dt = 0.001", "dt = \"fast\""));
    assert!(matches!(e, SceneError::Syntax { .. }), "{e:?}");
}

#[test]
fn spacing_that_cannot_fill_the_geometry() {
    let e = error(&GOOD.replace("width = 0.2", "width = 0.205"));
    assert!(matches!(e, SceneError::SpacingDoesNotFill { key: "hydrostatic.width", .. }), "{e:?}");
    // Fewer than four particles across.
    let e = error(&GOOD.replace("depth = 0.1", "depth = 0.03"));
    assert!(matches!(e, SceneError::SpacingDoesNotFill { key: "hydrostatic.depth", .. }), "{e:?}");
    let e = error("[simulation]\nspacing = 0.0073\ndt = 0.0003\nsteps = 1\n[dam_break]\na = 0.15\n");
    assert!(matches!(e, SceneError::SpacingDoesNotFill { key: "dam_break.a", .. }), "{e:?}");
}

#[test]
fn time_step_beyond_the_guards() {
    let e = error("[simulation]\nspacing = 0.0073\ndt = 0.002\nsteps = 1\n[dam_break]\na = 0.146\n");
    match e {
        SceneError::TimeStepBeyondGuard { number: "Courant", value, limit, max_dt } => {
            assert!(value > limit);
            // The suggested Δt passes.
            assert!(max_dt < 0.002 && max_dt > 0.0);
        }
        other => panic!("{other:?}"),
    }
    let e = error(&GOOD.replace("steps = 100", "steps = 100\nkinematic_viscosity = 0.5"));
    assert!(matches!(e, SceneError::TimeStepBeyondGuard { number: "diffusion", .. }), "{e:?}");
}

#[test]
fn walls_that_leave_the_water_open() {
    let e = error(&GOOD.replace("depth = 0.1", "depth = 0.1\nwall_height = 0.05"));
    assert!(matches!(e, SceneError::OpenWalls { key: "hydrostatic.wall_height", .. }), "{e:?}");
    let e = error(&GOOD.replace("steps = 100", "steps = 100\ndummy_layers = 0"));
    assert!(matches!(e, SceneError::OpenWalls { key: "simulation.dummy_layers", .. }), "{e:?}");
    let e = error(&GOOD.replace("steps = 100", "steps = 100\nwall_layers = 1\ndummy_layers = 3"));
    assert!(matches!(e, SceneError::OpenWalls { key: "simulation.wall_layers", .. }), "{e:?}");
    let e = error(
        "[simulation]\nspacing = 0.0073\ndt = 0.0003\nsteps = 1\n[dam_break]\na = 0.146\ntank_length = 0.146\n",
    );
    assert!(matches!(e, SceneError::OpenWalls { key: "dam_break.tank_length", .. }), "{e:?}");
}

#[test]
fn values_out_of_range_name_key_and_range() {
    for (line, key) in [
        ("stride = 0", "simulation.stride"),
        ("free_surface = 1.5", "simulation.free_surface"),
        ("re_laplacian = 2.0", "simulation.re_laplacian"),
        ("splash_below = 0.97", "simulation.splash_below"),
        ("ppe_tolerance = 0.5", "simulation.ppe_tolerance"),
        ("courant_limit = 0", "simulation.courant_limit"),
        ("gravity = -9.81", "simulation.gravity"),
    ] {
        let e = error(&GOOD.replace("steps = 100", &format!("steps = 100\n{line}")));
        match &e {
            SceneError::OutOfRange(RangeError { key: k, allowed, .. }) => {
                assert_eq!(*k, key);
                assert!(!allowed.is_empty());
                assert!(message(&e).contains(key));
            }
            other => panic!("{line}: {other:?}"),
        }
    }
    let e = error(&GOOD.replace("dt = 0.001", "dt = -0.001"));
    assert!(matches!(e, SceneError::OutOfRange(RangeError { key: "simulation.dt", .. })), "{e:?}");
}

#[test]
fn surging_and_ripple_specific_ranges() {
    let surging = "[simulation]\nspacing = 0.02\ndt = 0.002\nsteps = 10\n[surging]\ntank_length = 1.6\n\
                   depth = 0.16\nwall_height = 0.32\nstroke = 0.03\nstroke_period = 0.8\n";
    parse(surging).expect("valid");
    let e = error(&surging.replace("stroke = 0.03", "stroke = 0.5"));
    assert!(matches!(e, SceneError::OutOfRange(RangeError { key: "surging.stroke", .. })), "{e:?}");
    // Within tank_length / 4, but its waves would run up the far wall over the 0.32 m wall.
    let e = error(
        &surging
            .replace("stroke = 0.03", "stroke = 0.25")
            .replace("stroke_period = 0.8", "stroke_period = 0.5"),
    );
    match &e {
        SceneError::OutOfRange(RangeError { key: "surging.stroke", value, allowed }) => {
            assert_eq!(*value, Given::Float(0.25));
            assert!(
                allowed.contains("wall_height = 0.32") && allowed.contains("leave the tank"),
                "{allowed}"
            );
        }
        other => panic!("{other:?}"),
    }
    let e = error(&surging.replace("stroke_period = 0.8", "stroke_period = 0.01"));
    assert!(matches!(e, SceneError::OutOfRange(RangeError { key: "surging.stroke_period", .. })), "{e:?}");
    let ripple = "[simulation]\nspacing = 0.02\ndt = 0.002\nsteps = 10\n[ripple]\nchannel_length = 1.6\n\
                  depth = 0.12\ninflow_speed = 0.2\nobstacle_x = 0.5\nobstacle_width = 0.08\nobstacle_height = 0.06\n";
    parse(ripple).expect("valid");
    let e = error(&ripple.replace("obstacle_x = 0.5", "obstacle_x = 0.05"));
    assert!(matches!(e, SceneError::OutOfRange(RangeError { key: "ripple.obstacle_x", .. })), "{e:?}");
    let e = error(&ripple.replace("obstacle_height = 0.06", "obstacle_height = 0.2"));
    assert!(matches!(e, SceneError::OutOfRange(RangeError { key: "ripple.obstacle_height", .. })), "{e:?}");
}

/// The small wavemaker: kh = 1.04, Biesel H = 35.5 mm, H/L = 0.029.
const WAVEMAKER: &str = "[simulation]\nspacing = 0.02\ndt = 0.002\nsteps = 10\n[wavemaker]\ntank_length = 4.0\n\
                         depth = 0.2\nwall_height = 0.4\nstroke = 0.035\nperiod = 1.0\n";

fn out_of_range(text: &str, key: &str) -> String {
    match error(text) {
        e @ SceneError::OutOfRange(RangeError { key: k, .. }) if k == key => {
            let message = e.to_string();
            assert!(message.contains(key), "{message}");
            message
        }
        other => panic!("expected {key} out of range, got {other:?}"),
    }
}

#[test]
fn wavemaker_parses_with_its_default_ramp_and_frames_start_at_the_rear_face() {
    let s = parse(WAVEMAKER).expect("valid");
    let Setup::Wavemaker(w) = &s.setup else { panic!("{:?}", s.setup) };
    assert_eq!(w.ramp_periods, 2.0);
    // The rearmost piston face is half the (peak-to-peak) stroke behind the rest face.
    assert_eq!(s.frame_origin_x(), -0.0175);
    assert_eq!(s.length_x(), 4.0175);
    assert_eq!(s.rest_level(), 0.2);
}

#[test]
fn wavemaker_stroke_period_and_ramp_ranges_name_the_key() {
    for stroke in ["stroke = 0.0", "stroke = -0.01", "stroke = 1.5"] {
        out_of_range(&WAVEMAKER.replace("stroke = 0.035", stroke), "wavemaker.stroke");
    }
    // 20 Δt = 0.04 s is the shortest period.
    out_of_range(&WAVEMAKER.replace("period = 1.0", "period = 0.04"), "wavemaker.period");
    out_of_range(&WAVEMAKER.replace("period = 1.0", "period = inf"), "wavemaker.period");
    out_of_range(&format!("{WAVEMAKER}ramp_periods = 21\n"), "wavemaker.ramp_periods");
    out_of_range(&format!("{WAVEMAKER}ramp_periods = -1\n"), "wavemaker.ramp_periods");
    parse(&format!("{WAVEMAKER}ramp_periods = 0\n")).expect("no ramp is allowed");
    let e = error(&WAVEMAKER.replace("stroke = 0.035", "stroke = 0.035\nseed = 3"));
    assert!(matches!(&e, SceneError::UnknownKey { key, .. } if key == "seed"), "{e:?}");
    let e = error(&WAVEMAKER.replace("wall_height = 0.4", "wall_height = 0.1"));
    assert!(matches!(e, SceneError::OpenWalls { key: "wavemaker.wall_height", .. }), "{e:?}");
    let e = error(&WAVEMAKER.replace("depth = 0.2", "depth = 0.21"));
    assert!(matches!(e, SceneError::SpacingDoesNotFill { key: "wavemaker.depth", .. }), "{e:?}");
}

#[test]
fn wavemaker_period_must_give_kh_between_shallow_and_deep_limits() {
    // 0.2 s on 0.2 m: kh = 20 (deeper than the range); 20 s: kh = 0.045.
    let message = out_of_range(&WAVEMAKER.replace("period = 1.0", "period = 0.2"), "wavemaker.period");
    assert!(message.contains("k·h"), "{message}");
    out_of_range(&WAVEMAKER.replace("period = 1.0", "period = 20.0"), "wavemaker.period");
    // Without gravity there are no waves.
    out_of_range(&WAVEMAKER.replace("steps = 10", "steps = 10\ngravity = 0"), "simulation.gravity");
}

#[test]
fn wavemaker_steepness_guard_names_the_stroke_and_the_largest_allowed() {
    // S = 0.5 m is below tank_length / 4 = 1 m, but Biesel's H = 0.51 m on L = 1.21 m breaks.
    let message = out_of_range(&WAVEMAKER.replace("stroke = 0.035", "stroke = 0.5"), "wavemaker.stroke");
    // The largest stroke: 0.1 L / (H/S) = 0.1 · 1.2124 / 1.0151 = 0.1194 m.
    assert!(message.contains("0.1194"), "{message}");
    parse(&WAVEMAKER.replace("stroke = 0.035", "stroke = 0.119")).expect("just below the limit");
    out_of_range(&WAVEMAKER.replace("stroke = 0.035", "stroke = 0.12"), "wavemaker.stroke");
}

#[test]
fn wavemaker_courant_estimate_is_the_peak_piston_speed() {
    // π S / T = π · 0.18 / 1.2 = 0.471 m/s (H/L = 0.097); at l0 = 2 cm and Δt = 10 ms:
    // Courant 0.236 > 0.2.
    let text = WAVEMAKER
        .replace("dt = 0.002", "dt = 0.01")
        .replace("stroke = 0.035", "stroke = 0.18")
        .replace("period = 1.0", "period = 1.2");
    let e = error(&text);
    match e {
        SceneError::TimeStepBeyondGuard { number: "Courant", value, max_dt, .. } => {
            let speed = std::f64::consts::PI * 0.18 / 1.2;
            assert!((value - speed * 0.01 / 0.02).abs() < 1e-12, "{value}");
            assert!((max_dt - 0.2 * 0.02 / speed).abs() < 1e-12, "{max_dt}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn load_reports_missing_file() {
    let e = Scene::load(std::path::Path::new("/nonexistent/scene.toml")).expect_err("no file");
    assert!(matches!(e, SceneError::Io { .. }));
}

/// The stabilised model's keys (issue 9, "Bad input"): an unknown model name, and a
/// coefficient or threshold out of range, name the key and what is allowed.
#[test]
fn model_keys_are_checked_with_the_key_and_the_allowed_range() {
    use waveslice_mps::scene::Model;
    let with = |line: &str| GOOD.replace("steps = 100", &format!("steps = 100\n{line}"));
    let s = parse(&with("model = \"classic\"")).expect("valid");
    assert_eq!(s.simulation.model, Model::Classic);
    assert_eq!(s.simulation.pnd_source_weight(), 1.0, "the classic default of γ");
    let s = parse(GOOD).expect("valid");
    assert_eq!(s.simulation.model, Model::Stabilised, "the default model");
    assert!(s.simulation.pnd_source_weight() < 0.1, "the stabilised default of γ is small");

    let message = message(&error(&with("model = \"sph\"")));
    for part in ["simulation.model", "sph", "stabilised", "classic"] {
        assert!(message.contains(part), "{part} missing in: {message}");
    }
    for (line, key) in [
        ("shifting_coefficient = 0.5", "simulation.shifting_coefficient"),
        ("shifting_coefficient = -0.01", "simulation.shifting_coefficient"),
        ("particle_damping = 0.3", "simulation.particle_damping"),
        ("surface_vector_threshold = 0.0", "simulation.surface_vector_threshold"),
        ("surface_vector_threshold = 1.0", "simulation.surface_vector_threshold"),
        ("pnd_source_relaxation = 0.0", "simulation.pnd_source_relaxation"),
        ("mixed_source = true", "simulation.mixed_source"),
    ] {
        match error(&with(line)) {
            SceneError::OutOfRange(RangeError { key: k, allowed, .. }) => {
                assert_eq!(k, key, "{line}");
                assert!(!allowed.is_empty(), "{line}: no allowed range");
            }
            other => panic!("{line}: {other:?}"),
        }
    }
    assert!(parse(&with("mixed_source = true\nmodel = \"classic\"")).is_ok(), "mixed source is classic-only");
}

/// Budgets are checked before the work (issue 13): a run whose frames cannot fit a blob is
/// refused at parse, naming the stride it needs, and a spacing far too fine is refused before
/// anything is allocated, with the particle estimate and the key that raises the budget.
#[test]
fn frame_and_particle_budgets_are_checked_before_the_run() {
    let long = GOOD.replace("steps = 100", "steps = 70000\nstride = 1");
    let stride = out_of_range(&long, "simulation.stride");
    assert!(stride.contains("65535"), "{stride}");
    // The smallest stride that fits passes.
    parse(&GOOD.replace("steps = 100", "steps = 70000\nstride = 2")).expect("35 001 frames fit");

    for spacing in ["0.0001", "0.00002", "1e-300"] {
        let fine = GOOD.replace("spacing = 0.01", &format!("spacing = {spacing}"));
        match error(&fine) {
            SceneError::TooManyParticles { estimate, limit } => {
                assert!(estimate > limit as f64 && limit == 1_000_000, "{spacing}: {estimate}");
                let text = message(&SceneError::TooManyParticles { estimate, limit });
                assert!(
                    text.contains("simulation.max_particles") && text.contains("simulation.spacing"),
                    "{text}"
                );
            }
            other => panic!("spacing {spacing}: expected TooManyParticles, got {other:?}"),
        }
    }
    // The budget is the scene's to raise.
    let raised = GOOD
        .replace("spacing = 0.01", "spacing = 0.0001")
        .replace("steps = 100", "steps = 100\nmax_particles = 10000000");
    assert!(!matches!(parse(&raised), Err(SceneError::TooManyParticles { .. })));
}
