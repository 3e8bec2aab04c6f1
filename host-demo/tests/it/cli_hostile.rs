//! Hostile input, round 2 (issue 22), through the `waveslice` binary: values checked after
//! rounding and quoted as typed, output files that do not follow planted links, inputs that
//! are not the regular files they claim to be, and messages that name the culprit.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn waveslice(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waveslice")).args(args).output().expect("runs")
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures").join(name)
}

fn tiny() -> String {
    fixture("tiny.wsb").to_string_lossy().into_owned()
}

/// Exit code 1 and the standard error.
fn refused(run: &Output) -> String {
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    stderr
}

#[test]
fn a_huge_clock_is_quoted_as_typed() {
    let stderr = refused(&waveslice(&["heights", &tiny(), "--tau", "1e300", "--at", "8,8"]));
    assert!(stderr.contains("--tau 1e300 is out of range"), "{stderr}");
}

/// `--at 1e300,8` was saturated to the point 32767.99998 and reported as that.
#[test]
fn a_point_far_outside_the_mesh_is_quoted_as_typed() {
    let stderr = refused(&waveslice(&["heights", &tiny(), "--tau", "1", "--at", "1e300,8"]));
    assert!(stderr.contains("--at 1e300,8") && stderr.contains("x = 1e300 cells"), "{stderr}");
    assert!(!stderr.contains("32767.99998"), "{stderr}");
}

/// The demo's frame count is checked before its bake, not after it.
#[test]
fn the_demo_refuses_its_frame_count_before_baking() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("demo");
    let run = waveslice(&["demo", "--frames", "1000000000", "--out", out.to_str().expect("utf-8")]);
    let stderr = refused(&run);
    assert!(stderr.contains("--frames 1000000000 is out of range"), "{stderr}");
    assert!(!out.join("scene.wsb").exists(), "the demo baked before refusing its frame count");
}

/// Every output is a new file renamed into place: a link planted at an output's name is
/// replaced, and the file it points to is left alone (the PNG frames, the animation and the
/// noise CSV were written through such a link).
#[cfg(unix)]
#[test]
fn outputs_replace_a_planted_link_instead_of_writing_through_it() {
    use std::os::unix::fs::symlink;
    let dir = tempfile::tempdir().expect("temp dir");
    let victim = dir.path().join("victim");
    std::fs::write(&victim, "keep me").expect("write");
    let out = dir.path().join("render");
    std::fs::create_dir(&out).expect("mkdir");
    for name in ["frame_0000.png", "animation.png"] {
        symlink(&victim, out.join(name)).expect("plant");
    }
    let noise = dir.path().join("noise.csv");
    let csv = dir.path().join("heights.csv");
    symlink(&victim, &noise).expect("plant");
    symlink(&victim, &csv).expect("plant");
    let runs = [
        waveslice(&[
            "render",
            &tiny(),
            "-o",
            out.to_str().expect("utf-8"),
            "--frames",
            "2",
            "--size",
            "32x16",
            "--animated",
        ]),
        waveslice(&[
            "noise",
            "--seed",
            "1",
            "--rows",
            "4",
            "--slices",
            "4",
            "--beta",
            "2",
            "--cutoff",
            "2",
            "--filter",
            "lpf",
            "-o",
            noise.to_str().expect("utf-8"),
        ]),
        waveslice(&["heights", &tiny(), "--tau", "1", "-o", csv.to_str().expect("utf-8")]),
    ];
    for run in &runs {
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    }
    assert_eq!(std::fs::read_to_string(&victim).expect("victim"), "keep me");
    for written in [out.join("frame_0000.png"), out.join("animation.png"), noise, csv] {
        let kind = std::fs::symlink_metadata(&written).expect("written").file_type();
        assert!(kind.is_file(), "{} is still a link", written.display());
    }
}

/// `waveslice ARGS` under a 1 GB address-space cap, so that a regression that reads a device
/// without end aborts instead of taking the machine's memory.
#[cfg(unix)]
fn capped(args: &[&str]) -> Output {
    let mut script = String::from("ulimit -v 1000000; exec \"$0\"");
    for i in 1..=args.len() {
        script.push_str(&format!(" \"${i}\""));
    }
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_waveslice"))
        .args(args)
        .output()
        .expect("runs")
}

/// A frames directory whose `frames.toml` and two frame files are fine.
#[cfg(unix)]
fn frames_dir(dir: &Path) -> PathBuf {
    let frames = dir.join("frames");
    std::fs::create_dir(&frames).expect("mkdir");
    std::fs::write(frames.join("frames.toml"), "length_x = 1.0\ndt = 0.01\nrest_level = 0.1\n")
        .expect("write");
    for i in 0..2 {
        let rows: String = (0..=10).map(|x| format!("{},0.11,surface,,\n", f64::from(x) / 10.0)).collect();
        std::fs::write(frames.join(format!("{i:05}.csv")), format!("x,y,kind,vx,vy\n{rows}")).expect("write");
    }
    frames
}

#[cfg(unix)]
fn bake_frames(frames: &Path, animation: Option<&Path>, out: &Path) -> Output {
    let mut args =
        vec!["bake", "--frames", frames.to_str().expect("utf-8"), "-o", out.to_str().expect("utf-8")];
    if let Some(a) = animation {
        args.extend(["--animation", a.to_str().expect("utf-8")]);
    }
    capped(&args)
}

/// A frame file that is a link to `/dev/zero` grew `bake --frames` to all the machine's
/// memory; a FIFO made it wait for ever; a directory named like a frame was read as one.
#[cfg(unix)]
#[test]
fn frame_files_that_are_not_regular_files_are_refused_by_name() {
    let dir = tempfile::tempdir().expect("temp dir");
    let frames = frames_dir(dir.path());
    let frame = frames.join("00001.csv");
    let out = dir.path().join("out.wsb");
    std::fs::remove_file(&frame).expect("remove");
    std::os::unix::fs::symlink("/dev/zero", &frame).expect("link");
    let stderr = refused(&bake_frames(&frames, None, &out));
    assert!(stderr.contains("00001.csv") && stderr.contains("is a character device"), "{stderr}");
    std::fs::remove_file(&frame).expect("remove");
    assert!(Command::new("mkfifo").arg(&frame).status().expect("mkfifo").success());
    let stderr = refused(&bake_frames(&frames, None, &out));
    assert!(stderr.contains("00001.csv") && stderr.contains("is a FIFO"), "{stderr}");
    std::fs::remove_file(&frame).expect("remove");
    std::fs::create_dir(&frame).expect("mkdir");
    let stderr = refused(&bake_frames(&frames, None, &out));
    assert!(stderr.contains("00001.csv") && stderr.contains("is a directory"), "{stderr}");
    // frames.toml and the animation file likewise.
    let animation = dir.path().join("anim.toml");
    std::os::unix::fs::symlink("/dev/zero", &animation).expect("link");
    std::fs::remove_dir(&frame).expect("rmdir");
    std::fs::copy(frames.join("00000.csv"), &frame).expect("copy");
    let stderr = refused(&bake_frames(&frames, Some(&animation), &out));
    assert!(stderr.contains("anim.toml") && stderr.contains("is a character device"), "{stderr}");
    let scales = frames.join("frames.toml");
    std::fs::remove_file(&scales).expect("remove");
    std::os::unix::fs::symlink("/dev/zero", &scales).expect("link");
    let stderr = refused(&bake_frames(&frames, None, &out));
    assert!(stderr.contains("frames.toml") && stderr.contains("is a character device"), "{stderr}");
}

/// A frame line past the documented length is refused with its file and line number.
#[cfg(unix)]
#[test]
fn an_overlong_frame_line_is_refused_by_file_and_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let frames = frames_dir(dir.path());
    let long = format!("x,y,kind,vx,vy\n0.5,0.1,surface,,\n0.5,0.1{},surface,,\n", "0".repeat(5000));
    std::fs::write(frames.join("00001.csv"), long).expect("write");
    let stderr = refused(&bake_frames(&frames, None, &dir.path().join("out.wsb")));
    assert!(stderr.contains("00001.csv:3: line longer than 1024 bytes"), "{stderr}");
}

/// A 32 MB scene file is refused from its size, before it is read (it peaked at 1.7 GB
/// parsing before it was refused).
#[cfg(unix)]
#[test]
fn a_scene_file_over_its_limit_is_refused_from_its_size() {
    let dir = tempfile::tempdir().expect("temp dir");
    let scene = dir.path().join("big.toml");
    std::fs::File::create(&scene).expect("create").set_len(32 << 20).expect("sparse 32 MB");
    let out = dir.path().join("out.wsb");
    let stderr =
        refused(&capped(&["bake", scene.to_str().expect("utf-8"), "-o", out.to_str().expect("utf-8")]));
    assert!(
        stderr.contains("big.toml: 33554432 bytes, over the scene file limit of 1 MiB (1048576 bytes)"),
        "{stderr}"
    );
}

/// A bake interrupted, its scene edited, then resumed: "start without --resume", and without
/// it "pass --resume … or delete the file", a loop. Both say to delete the checkpoint now,
/// naming it; an unedited scene is still offered --resume.
#[test]
fn an_edited_scene_is_told_to_delete_its_checkpoint() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use waveslice_mps::run::{RunOptions, simulate};
    use waveslice_mps::scene::Scene;

    let dir = tempfile::tempdir().expect("temp dir");
    let scene_path = dir.path().join("scene.toml");
    let text = include_str!("../../../scenes/surging-small.toml").replace("steps = 1500", "steps = 300");
    std::fs::write(&scene_path, &text).expect("write");
    let output = dir.path().join("scene.wsb");
    let checkpoint = dir.path().join("scene.wsb.checkpoint");
    // The interrupted bake, through the library the command runs.
    let scene = Scene::load(&scene_path).expect("scene");
    let flag = Arc::new(AtomicBool::new(false));
    let options = RunOptions {
        checkpoint: Some(checkpoint.clone()),
        resume: false,
        progress_bar: false,
        interrupt: Some(flag.clone()),
    };
    let stop = flag.clone();
    let _ = simulate(&scene, &options, move |p| {
        if p.step == 5 {
            stop.store(true, Ordering::SeqCst);
        }
    })
    .expect_err("interrupted");
    assert!(checkpoint.exists());
    let bake = |resume: bool| {
        let mut args =
            vec!["bake", scene_path.to_str().expect("utf-8"), "-o", output.to_str().expect("utf-8")];
        if resume {
            args.push("--resume");
        }
        waveslice(&args)
    };
    let c = checkpoint.display().to_string();
    let stderr = refused(&bake(false));
    assert!(stderr.contains("pass --resume") && stderr.contains(&format!("delete {c}")), "{stderr}");

    std::fs::write(&scene_path, format!("{text}\n# edited\n")).expect("edit");
    for resume in [true, false] {
        let stderr = refused(&bake(resume));
        assert!(stderr.contains(&format!("delete {c}")), "--resume {resume}: {stderr}");
        assert!(!stderr.contains("without --resume") && !stderr.contains("pass --resume"), "{stderr}");
        assert!(stderr.contains("different scene text"), "{stderr}");
    }
    assert!(checkpoint.exists(), "the checkpoint is the user's to delete");
}

/// A splash row `0.06,0.15,splash,1e6,0` was refused as "particle 0 at y = 0.15 m is beyond
/// 32767 height quanta", without the file: vx is the culprit.
#[cfg(unix)]
#[test]
fn a_splash_row_that_does_not_fit_names_vx_its_value_the_file_and_the_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let frames = frames_dir(dir.path());
    let file = frames.join("00001.csv");
    let mut text = std::fs::read_to_string(&file).expect("read");
    text.push_str("0.06,0.15,splash,1e6,0\n");
    std::fs::write(&file, text).expect("write");
    let stderr = refused(&bake_frames(&frames, None, &dir.path().join("out.wsb")));
    let line = 1 + 11 + 1; // the header, eleven surface rows, then the splash row
    assert!(stderr.contains(&format!("00001.csv:{line}: splash particle 0: vx = 1e6 m/s")), "{stderr}");
    assert!(!stderr.contains("y = 0.15"), "{stderr}");
}

/// A frame with 1 000 000 rows: "lower weight_bits_x", a key that does not exist, though the
/// baker had already dropped to its fewest bits.
#[cfg(unix)]
#[test]
fn a_frame_with_a_million_rows_is_too_many_particles_per_column() {
    let dir = tempfile::tempdir().expect("temp dir");
    let frames = frames_dir(dir.path());
    let rows = "0.5,0.12,surface,,\n".repeat(1_000_000);
    std::fs::write(frames.join("00001.csv"), format!("x,y,kind,vx,vy\n{rows}")).expect("write");
    let stderr = refused(&bake_frames(&frames, None, &dir.path().join("out.wsb")));
    assert!(stderr.contains("00001.csv: too many particles per column"), "{stderr}");
    assert!(!stderr.contains("weight_bits_x"), "{stderr}");
}
