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
