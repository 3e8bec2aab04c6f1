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

/// A scene file takes `[loop]` as an animation file does: the bake reports its loop, whose seam
/// is under half the same scene's unlooped seam, and `[loop]` with the scene's clamp policy is
/// refused before the simulation. (The demo tank's piston is a random walk, not periodic, so
/// its best seam is about 1.3 × its p99 frame-to-frame change, against 4.3 × unlooped; the
/// periodic synthetic scene of `waveslice-bake`'s `loop_bake` tests gets below the p99.)
#[test]
fn a_scene_file_with_a_loop_table_bakes_a_seamless_loop() {
    use waveslice_bake::looping::SeamStats;
    use waveslice_core::Blob;
    let wrapped = DEMO_SCENE.replace("policy = \"clamp\"", "policy = \"wrap\"");
    assert_ne!(wrapped, DEMO_SCENE, "the demo scene names its policy");
    let looped = format!("{wrapped}\n[loop]\noverlap_s = 0.3\n");
    let scene = Scene::from_toml_str(&looped, "looped.toml").expect("a scene file takes [loop]");
    let baked = scene_to_blob(&scene, &PipelineOptions::default(), |_| {}).expect("the looped scene bakes");
    let report = baked.report.looped.as_ref().expect("the bake reports its loop");
    let seam = SeamStats::of(&Blob::new_checked(&baked.blob[..]).expect("a blob"));
    assert_eq!(seam, report.seam);

    let plain = Scene::from_toml_str(&wrapped, "plain.toml").expect("valid");
    let plain = scene_to_blob(&plain, &PipelineOptions::default(), |_| {}).expect("bakes");
    assert!(plain.report.looped.is_none());
    let plain_seam = SeamStats::of(&Blob::new_checked(&plain.blob[..]).expect("a blob"));
    println!("looped {seam:?}, unlooped {plain_seam:?}");
    assert!(
        plain_seam.seam > 2.0 * seam.seam,
        "without [loop] the seam jumps: {plain_seam:?} against {seam:?}"
    );

    let clamped = format!("{DEMO_SCENE}\n[loop]\noverlap_s = 0.3\n");
    let scene = Scene::from_toml_str(&clamped, "clamped.toml").expect("the scene itself is valid");
    let mut steps = 0;
    let error = scene_to_blob(&scene, &PipelineOptions::default(), |_| steps += 1).expect_err("clamp");
    assert_eq!(steps, 0, "refused before the simulation");
    let cause = error.source().map(ToString::to_string).unwrap_or_default();
    assert!(cause.contains("[loop]") && cause.contains("wrap"), "{error}: {cause}");
}
