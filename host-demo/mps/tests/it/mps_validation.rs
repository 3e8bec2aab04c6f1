//! Physical validation of the MPS simulator on the small scenes (SPEC §2, issue 3).

use waveslice_mps::scene::{Model, Scene};
use waveslice_mps::validation as validate;

fn scene(text: &str, name: &str) -> Scene {
    Scene::from_toml_str(text, name).expect("bundled scene is valid")
}

/// Time-averaged bottom pressure within 5 % of ρ g d, height drift within 1 % over 2 s;
/// the rms speed is sampled over the whole run.
#[test]
fn hydrostatic_small_holds_pressure_and_height() {
    let s = scene(validate::scenes::HYDROSTATIC_SMALL, "hydrostatic-small");
    assert!(s.simulation.steps as f64 * s.simulation.dt >= 2.0 - 1e-9, "the case must cover 2 s");
    let r = validate::hydrostatic(&s).expect("runs");
    assert_eq!(r.stopped, None);
    println!(
        "{} model: bottom p {:.1} Pa vs {:.1} Pa ({:+.2} %), drift {:+.3} %, rms speed {:.1} mm/s, \
         max {:.1} mm/s after 1 s",
        r.model.name(),
        r.bottom_pressure,
        r.expected_pressure,
        100.0 * r.pressure_error,
        100.0 * r.height_drift,
        1e3 * r.rms_speed,
        1e3 * r.max_rms_speed_after_1s.unwrap_or(f64::NAN)
    );
    assert!(r.pressure_error.abs() <= 0.05, "bottom pressure off by {:.2} %", 100.0 * r.pressure_error);
    assert!(r.height_drift.abs() <= 0.01, "height drift {:.3} %", 100.0 * r.height_drift);
    // The speed record covers the run: from the first step to the end, in time order.
    let (first, last) = (r.speed.first().expect("sampled"), r.speed.last().expect("sampled"));
    assert!(first.0 <= 2.0 * s.simulation.dt && last.0 >= r.duration - 1e-9, "{first:?} .. {last:?}");
    assert!(r.speed.windows(2).all(|w| w[0].0 < w[1].0));
    let late = r.max_rms_speed_after_1s.expect("the run passes 1 s");
    let overall = r.speed.iter().map(|s| s.1).fold(0.0, f64::max);
    assert!(late >= last.1 && late <= overall, "max after 1 s {late} outside [{}, {overall}]", last.1);
}

/// Against Martin & Moyce after the fitted time shift, the small front stays within 20 %
/// for T in [0.8, 2.8] over all four points; no particle escapes the tank.
#[test]
fn dam_break_small_front_follows_martin_moyce() {
    let s = scene(validate::scenes::DAM_BREAK_SMALL, "dam-break-small");
    let r = validate::dam_break(&s, false).expect("runs");
    for (t, z) in r.front.iter().step_by(10) {
        println!("T {t:.3} Z {z:.3}");
    }
    println!(
        "vs K&O MPS {:?}\nvs M&M {:?}\nvs M&M unshifted {:?}\nfront speed {:?} vs {:?} ({:?}), \
         collisions {}, max Courant {:.3}",
        r.vs_mps,
        r.vs_experiment,
        r.vs_experiment_unshifted,
        r.front_speed,
        r.experiment_front_speed,
        r.front_speed_error,
        r.collisions,
        r.max_courant
    );
    assert!(r.front.last().is_some_and(|f| f.0 >= 2.9), "run must reach T = 2.9");
    let fit = r.vs_experiment.expect("compared with Martin & Moyce");
    assert_eq!(fit.points, fit.window_points, "every experiment point in the window compared");
    assert!(fit.max <= 0.20, "front off by {:.1} % after ΔT = {:.3}", 100.0 * fit.max, fit.shift);
    let mps = r.vs_mps.expect("compared with K&O's MPS");
    assert_eq!(mps.points, mps.window_points, "every K&O MPS point in the window compared");
    assert!(r.front_speed.is_some() && r.experiment_front_speed.is_some());
    assert_eq!(r.escapes, 0, "water particles escaped through the walls");
}

/// Issue 3 targets at the paper's resolution (minutes in release):
/// `cargo test --release -p waveslice-mps --test it mps_validation:: -- --ignored --nocapture`
#[test]
#[ignore = "paper-sized: minutes, run in release"]
fn paper_sized_dam_break_within_10_percent() {
    let s = scene(validate::scenes::DAM_BREAK, "dam-break");
    let r = validate::dam_break(&s, false).expect("runs");
    println!(
        "dam break (a/l0 = 65): vs K&O MPS {:?}\nvs M&M {:?}\nvs M&M unshifted {:?}\n\
         front speed {:?} vs {:?} ({:?}), escapes {}, max Courant {:.3}, {:.1} s",
        r.vs_mps,
        r.vs_experiment,
        r.vs_experiment_unshifted,
        r.front_speed,
        r.experiment_front_speed,
        r.front_speed_error,
        r.escapes,
        r.max_courant,
        r.wall_time_s
    );
    let fit = r.vs_experiment.expect("compared with Martin & Moyce");
    for &(t, z) in &validate::series("mm1952_a2.25in") {
        if let Some(zs) = validate::interpolate(&r.front, t - fit.shift) {
            println!("  T {t:.3}: Z {zs:.3} vs {z:.3} ({:+.1} %)", 100.0 * (zs / z - 1.0));
        }
    }
    assert_eq!(r.escapes, 0);
    assert_eq!(fit.points, fit.window_points);
    assert!(fit.max <= 0.10, "front off by {:.1} % after ΔT = {:.3}", 100.0 * fit.max, fit.shift);
}

#[test]
#[ignore = "paper-sized: minutes, run in release"]
fn paper_sized_hydrostatic_within_2_percent() {
    let s = scene(validate::scenes::HYDROSTATIC, "hydrostatic");
    let r = validate::hydrostatic(&s).expect("runs");
    assert_eq!(r.stopped, None);
    println!(
        "hydrostatic (349 x 24, l0 = 1 cm, 5 s): bottom p {:.1} vs {:.1} Pa ({:+.2} %), drift {:+.3} %",
        r.bottom_pressure,
        r.expected_pressure,
        100.0 * r.pressure_error,
        100.0 * r.height_drift
    );
    assert!(r.pressure_error.abs() <= 0.02);
    assert!(r.height_drift.abs() <= 0.005);
}

/// Issue 9 target: still water at the paper's resolution stays still, at most 5 mm/s rms
/// after the first second (the classic model: 100–130 mm/s, docs/mps.md "Still water").
#[test]
#[ignore = "paper-sized: minutes, run in release"]
fn paper_sized_still_water_stays_still() {
    let s = scene(validate::scenes::HYDROSTATIC, "hydrostatic");
    let r = validate::hydrostatic(&s).expect("runs");
    let late = r.max_rms_speed_after_1s.expect("the run passes 1 s");
    println!(
        "hydrostatic (349 x 24, l0 = 1 cm, 5 s): rms water speed at most {:.2} mm/s after 1 s",
        1e3 * late
    );
    assert!(late <= 0.005, "still water moves at {:.1} mm/s rms", 1e3 * late);
}

/// The small still tank stays calm in the stabilised model and boils in the classic one:
/// the bound would catch a regression to the classic behaviour, and the classic run shows
/// that it can fail.
#[test]
fn small_still_tank_is_calm_only_in_the_stabilised_model() {
    let base = scene(validate::scenes::HYDROSTATIC_SMALL, "hydrostatic-small");
    let mut late = Vec::new();
    for model in validate::STILL_WATER_MODELS {
        let mut s = base.clone();
        s.simulation.model = model;
        let r = validate::hydrostatic(&s).expect("runs");
        let speed = r.max_rms_speed_after_1s.expect("the run passes 1 s");
        println!("{}: rms speed at most {:.2} mm/s after 1 s", model.name(), 1e3 * speed);
        late.push((model, speed));
    }
    for (model, speed) in late {
        match model {
            Model::Stabilised => assert!(speed <= CALM, "stabilised: {:.2} mm/s", 1e3 * speed),
            Model::Classic => assert!(speed > CALM, "classic: {:.2} mm/s, expected to boil", 1e3 * speed),
        }
    }
}

/// The rms speed of calm water: the 5 mm/s for the paper-sized tank.
const CALM: f64 = 0.005;

/// The small piston and channel scenes (the demo's) run to their last step with no water
/// escaping, and classification keeps only a fraction of the water (the paper's Table 3
/// reports 26× and 18× at its resolution; a coarse small scene has relatively more surface).
#[test]
#[ignore = "long (about 9 s): .ci/run's long-tests step runs it"]
fn small_animation_scenes_run_to_the_end() {
    use waveslice_mps::run::{RunOptions, simulate};
    for name in ["surging-small", "ripple-small"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
        let s = Scene::load(&path).expect("valid");
        let out = simulate(&s, &RunOptions::default(), |_| {}).unwrap_or_else(|e| panic!("{name}: {e}"));
        println!("{name}: {}", out.summary);
        assert_eq!(out.frames.len(), s.simulation.steps / s.simulation.stride + 1);
        assert_eq!(out.summary.escapes, 0, "{name}: water escaped");
        assert!(out.summary.particle_reduction > 3.0, "{name}: {}", out.summary.particle_reduction);
        assert!(out.frames.iter().all(|f| !f.surface.is_empty()));
        // The baker takes x in [0, length_x]: the water that follows the piston behind its
        // rest face must be moved into the frames' domain, not rejected at the end of a bake.
        let sequence = out.into_frame_sequence();
        let length = sequence.scales.length_x;
        for (k, frame) in sequence.frames.iter().enumerate() {
            let xs = frame.surface.iter().map(|p| p[0]).chain(frame.splash.iter().map(|p| p[0]));
            for x in xs {
                assert!((0.0..=length).contains(&x), "{name} frame {k}: x = {x} outside [0, {length}]");
            }
        }
    }
}

/// What the small surging tank's frames show after its first second.
#[derive(Debug)]
struct SurgeFrames {
    /// Frames looked at.
    frames: usize,
    /// Largest minus smallest mid-tank elevation (the highest surface particle within
    /// 1.5 `l0` of mid-tank), m.
    crest_to_trough: f64,
    /// Frames holding at least one splash particle.
    frames_with_splash: usize,
    /// Splash particles over all frames.
    splashes: usize,
    /// Splash particles no more than one spacing below the highest surface particle within
    /// two spacings along x (or with no surface particle there).
    at_or_above_surface: usize,
    /// Splash particles more than three spacings below that local top (interior water).
    interior: usize,
    /// Splash particles with a wall, dummy or piston particle within 1.5 `l0`.
    at_a_wall: usize,
}

/// Runs `scene` and measures every frame from 1 s on against its own particles.
fn measure_surge_frames(scene: &Scene) -> SurgeFrames {
    use waveslice_mps::scene::Setup;
    use waveslice_mps::solver::Simulation;
    let Setup::Surging(setup) = &scene.setup else { panic!("a surging scene") };
    let (l0, mid) = (scene.simulation.spacing, 0.5 * setup.tank_length);
    let mut sim = Simulation::new(scene);
    let mut m = SurgeFrames {
        frames: 0,
        crest_to_trough: 0.0,
        frames_with_splash: 0,
        splashes: 0,
        at_or_above_surface: 0,
        interior: 0,
        at_a_wall: 0,
    };
    let (mut lowest, mut highest) = (f64::INFINITY, f64::NEG_INFINITY);
    for step in 0..=scene.simulation.steps {
        if step > 0 {
            sim.step().unwrap_or_else(|e| panic!("step {step}: {e}"));
        }
        if step % scene.simulation.stride != 0 || sim.time() < 1.0 {
            continue;
        }
        let frame = sim.frame();
        let top_near = |x: f64, within: f64| {
            frame
                .surface
                .iter()
                .filter(|p| (p[0] - x).abs() < within)
                .map(|p| p[1])
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let elevation = top_near(mid, 1.5 * l0);
        lowest = lowest.min(elevation);
        highest = highest.max(elevation);
        m.frames += 1;
        m.frames_with_splash += usize::from(!frame.splash.is_empty());
        let particles = sim.particles();
        for &[x, y, _, _] in &frame.splash {
            m.splashes += 1;
            let top = top_near(x, 2.0 * l0);
            m.at_or_above_surface += usize::from(y >= top - l0);
            m.interior += usize::from(y < top - 3.0 * l0);
            let near_wall = (0..particles.len()).any(|j| {
                let [px, py] = particles.position[j];
                !particles.kind[j].is_fluid() && (px - x).hypot(py - y) < 1.5 * l0
            });
            m.at_a_wall += usize::from(near_wall);
        }
    }
    m.crest_to_trough = highest - lowest;
    m
}

/// least 0.35 h (a gentle stroke makes under 0.1 h), splash particles in at least a
/// least 0.35 h (the scene of the landed main made 0.06 h), splash particles in at least a
/// fifth of the frames, at the crests: at or above the local surface, never interior water,
/// never against a wall.
#[test]
fn surging_small_makes_waves_with_splashes_at_their_crests() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/surging-small.toml");
    let s = Scene::load(&path).expect("valid");
    let waveslice_mps::scene::Setup::Surging(setup) = &s.setup else { panic!("a surging scene") };
    let depth = setup.depth;
    let m = measure_surge_frames(&s);
    println!("surging-small after 1 s: {m:?}, crest to trough {:.2} h", m.crest_to_trough / depth);
    assert!(m.crest_to_trough >= 0.35 * depth, "mid-tank wave {:.3} h", m.crest_to_trough / depth);
    assert!(
        5 * m.frames_with_splash >= m.frames,
        "splash in {} of {} frames",
        m.frames_with_splash,
        m.frames
    );
    assert!(
        10 * m.at_or_above_surface >= 9 * m.splashes,
        "{} of {} splash particles at or above the local surface",
        m.at_or_above_surface,
        m.splashes
    );
    assert_eq!(m.interior, 0, "splash particles in interior water");
    assert_eq!(m.at_a_wall, 0, "splash particles on a wall's contact line");
}

/// Still water never splashes: the small still tank's frames hold no splash particle.
#[test]
fn still_water_makes_no_splash() {
    use waveslice_mps::run::{RunOptions, simulate};
    let s = scene(validate::scenes::HYDROSTATIC_SMALL, "hydrostatic-small");
    let out = simulate(&s, &RunOptions::default(), |_| {}).expect("runs");
    let splashes: usize = out.frames.iter().map(|f| f.splash.len()).sum();
    assert_eq!(splashes, 0, "{splashes} splash particles in still water over {} frames", out.frames.len());
    assert!(out.frames.iter().all(|f| !f.surface.is_empty()), "the still tank has a surface");
}
