//! `pipeline::scene_to_blob`, the one scene-to-blob path of `bake`, `demo` and `figures`.

use std::error::Error;

use waveslice::demo::{DEMO_SCENE, demo_scene};
use waveslice::pipeline::{PipelineError, PipelineOptions, scene_to_blob};
use waveslice_bake::baker::bake_sequence;
use waveslice_frames::read_frames_dir;
use waveslice_mps::scene::Scene;

/// The blob of a scene is the frames-to-blob bake of the frames it simulated, and the frames
/// it writes out read back unchanged: `bake SCENE` and `bake --frames` cannot disagree.
#[test]
fn a_scene_bakes_to_the_blob_of_its_own_frames() {
    let dir = tempfile::tempdir().expect("temp dir");
    let frames_out = dir.path().join("frames");
    let options = PipelineOptions { frames_out: Some(frames_out.clone()), ..PipelineOptions::default() };
    let mut steps = 0u64;
    let scene = demo_scene().expect("the demo scene loads");
    let baked = scene_to_blob(&scene, &options, |p| steps = p.step).expect("the demo scene bakes");
    assert_eq!(steps, scene.simulation.steps as u64, "progress reaches the last step");
    assert_eq!(baked.summary.steps, steps);
    let (bytes, report) = bake_sequence(&baked.sequence, &baked.settings).expect("its frames bake");
    assert_eq!(bytes, baked.blob);
    assert_eq!(report, baked.report);
    assert_eq!(read_frames_dir(&frames_out).expect("frames written"), baked.sequence);
}

/// Animation settings are checked before the simulation starts, and the error names the
/// stage with the setting as its cause.
#[test]
fn bad_animation_settings_fail_before_the_simulation() {
    let text = DEMO_SCENE.replace("beta = 2.0", "beta = 9.0");
    let scene = Scene::from_toml_str(&text, "bad-noise.toml").expect("the scene itself is valid");
    let mut simulated_steps = 0;
    let error = scene_to_blob(&scene, &PipelineOptions::default(), |_| simulated_steps += 1)
        .expect_err("beta = 9 is out of range");
    assert_eq!(simulated_steps, 0, "no step simulated");
    assert!(matches!(error, PipelineError::Settings(_)), "{error:?}");
    let cause = error.source().expect("the setting is the cause").to_string();
    assert!(cause.contains("noise.beta"), "{cause}");
}
