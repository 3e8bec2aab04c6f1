//! Determinism: the same scene gives bit-identical frames on every run, on any rayon thread
//! count, and after an interrupted-and-resumed run.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use sha2::{Digest, Sha256};
use waveslice_frames::SurfaceFrame;
use waveslice_mps::guards::SimError;
use waveslice_mps::run::{RunOptions, SimulationOutput, simulate};
use waveslice_mps::scene::Scene;

/// The small surging scene, cut to 300 steps: piston, walls, collisions and splashes, fast.
fn scene() -> Scene {
    let text = include_str!("../../../../scenes/surging-small.toml").replace("steps = 1500", "steps = 300");
    Scene::from_toml_str(&text, "surging-small (300 steps)").expect("valid")
}

fn digest(frames: &[SurfaceFrame]) -> String {
    let mut h = Sha256::new();
    for f in frames {
        h.update((f.surface.len() as u64).to_le_bytes());
        h.update((f.splash.len() as u64).to_le_bytes());
        for p in &f.surface {
            p.iter().for_each(|v| h.update(v.to_le_bytes()));
        }
        for p in &f.splash {
            p.iter().for_each(|v| h.update(v.to_le_bytes()));
        }
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

fn run_with_threads(threads: usize) -> SimulationOutput {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| simulate(&scene(), &RunOptions::default(), |_| {}).expect("runs"))
}

/// Golden digest of the frames of `scene()`. A change here means the numerics changed:
/// if that was intended, re-derive it with `cargo test -p waveslice-mps --test it mps_determinism::
/// -- --nocapture` and say why in the commit.
const GOLDEN: &str = "47f26ec4aca9965e13d0923f49db02a426a10542ae82950035919204cc2221b8";

#[test]
fn same_frames_on_one_and_two_threads_and_golden() {
    let one = run_with_threads(1);
    let two = run_with_threads(2);
    let (d1, d2) = (digest(&one.frames), digest(&two.frames));
    println!("digest {d1}, {} frames", one.frames.len());
    assert_eq!(d1, d2, "thread count changed the frames");
    assert_eq!(one.frames.len(), 61);
    assert_eq!(d1, GOLDEN, "the frames of the small surging run changed");
}

#[test]
fn interrupted_run_resumes_to_identical_frames() {
    let dir = tempfile::tempdir().expect("temp dir");
    let checkpoint = dir.path().join("run.ckpt");
    let flag = Arc::new(AtomicBool::new(false));
    let options = RunOptions {
        checkpoint: Some(checkpoint.clone()),
        resume: false,
        progress_bar: false,
        interrupt: Some(flag.clone()),
    };
    let scene = scene();
    let err = simulate(&scene, &options, |p| {
        if p.step == 137 {
            flag.store(true, Ordering::SeqCst);
        }
    })
    .expect_err("interrupted");
    assert!(matches!(err, SimError::Interrupted { step: 137, checkpoint: Some(_) }), "{err:?}");
    assert!(err.to_string().contains("--resume"));
    assert!(checkpoint.exists());
    flag.store(false, Ordering::SeqCst);
    let resumed = simulate(&scene, &RunOptions { resume: true, ..options.clone() }, |_| {}).expect("resumes");
    assert_eq!(resumed.summary.resumed_from, Some(137));
    assert_eq!(resumed.summary.steps_this_run, 300 - 137);
    let straight = simulate(&scene, &RunOptions::default(), |_| {}).expect("runs");
    assert_eq!(resumed.frames, straight.frames);
    assert_eq!(resumed.summary.collisions, straight.summary.collisions);

    // A checkpoint of another scene is refused.
    let mut other =
        include_str!("../../../../scenes/surging-small.toml").replace("steps = 1500", "steps = 300");
    other.push_str("\n# edited\n");
    let other = Scene::from_toml_str(&other, "edited").expect("valid");
    let e = simulate(&other, &RunOptions { resume: true, ..options.clone() }, |_| {}).expect_err("refused");
    assert!(matches!(e, SimError::Checkpoint { .. }), "{e:?}");

    // A truncated checkpoint is an error, not a panic.
    let bytes = std::fs::read(&checkpoint).expect("read");
    std::fs::write(&checkpoint, &bytes[..bytes.len() / 2]).expect("write");
    let e = simulate(&scene, &RunOptions { resume: true, ..options }, |_| {}).expect_err("corrupt");
    assert!(matches!(e, SimError::Checkpoint { .. }), "{e:?}");
}
