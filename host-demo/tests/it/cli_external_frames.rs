//! End to end through the `waveslice` binary: external frames in, blob out, heights back,
//! and every malformed frames directory or animation file refused with its file and line.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

use waveslice_frames::synthetic::SyntheticWave;
use waveslice_frames::{FrameSequence, read_frames_dir, write_frames_dir};

fn waveslice(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waveslice")).args(args).output().expect("run waveslice")
}

/// `waveslice bake --frames FRAMES --animation ANIMATION -o BLOB`.
fn bake(frames: &Path, animation: &Path, blob: &Path) -> Output {
    waveslice(&[
        "bake",
        "--frames",
        frames.to_str().unwrap(),
        "--animation",
        animation.to_str().unwrap(),
        "-o",
        blob.to_str().unwrap(),
    ])
}

fn small_sequence() -> (SyntheticWave, FrameSequence) {
    let wave = SyntheticWave { frames: 20, length_x: 2.0, ..SyntheticWave::default() };
    (wave, FrameSequence { scales: wave.scales(), frames: wave.frames() })
}

const ANIMATION: &str = "[mesh]\ncolumns = 32\nrows = 32\n[slices]\ncount = 64\n[noise]\ncutoff = 32.0\n\
                         [sampling]\nspeed = 1.1875\n";

fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn frames_directory_round_trips_through_write_and_read() {
    let dir = tempfile::tempdir().unwrap();
    let (_, sequence) = small_sequence();
    write_frames_dir(dir.path(), &sequence).unwrap();
    assert_eq!(read_frames_dir(dir.path()).unwrap(), sequence);
}

#[test]
fn bake_inspect_and_heights_agree_with_the_float64_reference() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let (wave, sequence) = small_sequence();
    write_frames_dir(&frames, &sequence).unwrap();
    let animation = dir.path().join("anim.toml");
    fs::write(&animation, ANIMATION).unwrap();
    let blob = dir.path().join("scene.wsb");
    let out = bake(&frames, &animation, &blob);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = waveslice(&["inspect", blob.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("N x M = 32 x 32") && text.contains("K = 64") && text.contains("RAM (animator)"),
        "{text}"
    );

    let core_csv = dir.path().join("core.csv");
    let reference_csv = dir.path().join("reference.csv");
    let out =
        waveslice(&["heights", blob.to_str().unwrap(), "--tau", "3.25", "-o", core_csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = waveslice(&[
        "heights",
        blob.to_str().unwrap(),
        "--tau",
        "3.25",
        "--reference",
        "--frames",
        frames.to_str().unwrap(),
        "-o",
        reference_csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (core, reference) = (read_csv(&core_csv), read_csv(&reference_csv));
    assert_eq!((core.len(), core[0].len()), (32, 32), "M lines of N values");
    let worst =
        core.iter().flatten().zip(reference.iter().flatten()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // The quantisation bound is derived in tests/tests/it/core_vs_reference.rs; here the target.
    assert!(worst <= wave.wave_height() / 2000.0, "worst {worst}");
    assert!(core.iter().flatten().any(|&h| (h - wave.rest_level).abs() > 0.01), "the field is not flat");
}

#[test]
fn noise_command_writes_t_lines_of_k_full_precision_values() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("noise.csv");
    let out = waveslice(&[
        "noise",
        "--seed",
        "3",
        "--rows",
        "16",
        "--slices",
        "256",
        "--beta",
        "2",
        "--cutoff",
        "128",
        "--filter",
        "lpf",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = read_csv(&path);
    assert_eq!((rows.len(), rows[0].len()), (16, 256));
    let peak = rows.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert_eq!(peak, 1.0, "peak normalisation");
    let bad = waveslice(&[
        "noise",
        "--seed",
        "3",
        "--rows",
        "16",
        "--slices",
        "256",
        "--beta",
        "9",
        "--cutoff",
        "128",
        "--filter",
        "lpf",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("beta"));
}

/// Writes a valid frames directory, lets `spoil` damage it, and returns bake's stderr.
fn bake_error(spoil: impl FnOnce(&Path)) -> String {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let (_, sequence) = small_sequence();
    write_frames_dir(&frames, &sequence).unwrap();
    spoil(&frames);
    let animation = dir.path().join("anim.toml");
    fs::write(&animation, ANIMATION).unwrap();
    let blob = dir.path().join("out.wsb");
    let out = bake(&frames, &animation, &blob);
    assert!(!out.status.success(), "bake accepted a spoiled directory");
    assert!(!blob.exists(), "no partial output");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn replace_line(path: &Path, line: usize, text: &str) {
    let mut lines: Vec<String> = fs::read_to_string(path).unwrap().lines().map(String::from).collect();
    lines[line - 1] = text.to_string();
    fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn every_malformed_frames_directory_is_named_by_file_and_line() {
    let e = bake_error(|d| fs::remove_file(d.join("frames.toml")).unwrap());
    assert!(e.contains("frames.toml"), "{e}");
    let e = bake_error(|d| {
        fs::write(d.join("frames.toml"), "length_x = 2.0\ndt = 0.02\nrest_level = 0.5\nspeed = 3\n").unwrap()
    });
    assert!(e.contains("speed"), "unknown key: {e}");
    let e = bake_error(|d| {
        fs::write(d.join("frames.toml"), "length_x = 2.0\ndt = -0.02\nrest_level = 0.5\n").unwrap()
    });
    assert!(e.contains("dt") && e.contains("> 0"), "{e}");
    let e = bake_error(|d| fs::rename(d.join("00003.csv"), d.join("00030.csv")).unwrap());
    assert!(e.contains("00003.csv") && e.contains("without gaps"), "misnumbered: {e}");
    let e = bake_error(|d| fs::write(d.join("frame7.csv"), "x,y,kind,vx,vy\n").unwrap());
    assert!(e.contains("frame7.csv"), "stray file: {e}");
    let e = bake_error(|d| replace_line(&d.join("00002.csv"), 1, "x,y,kind"));
    assert!(e.contains("00002.csv") && e.contains("header"), "{e}");
    let e = bake_error(|d| replace_line(&d.join("00004.csv"), 5, "0.5,NaN,surface,,"));
    assert!(e.contains("00004.csv:5") && e.contains("not finite"), "{e}");
    let e = bake_error(|d| replace_line(&d.join("00004.csv"), 6, "2.5,0.5,surface,,"));
    assert!(e.contains("00004.csv:6") && e.contains("outside the domain"), "{e}");
    // Issue 13: one particle at y = 1e6 m set a 31 m height quantum and flattened every frame.
    let e = bake_error(|d| replace_line(&d.join("00004.csv"), 7, "0.5,1000000,surface,,"));
    assert!(e.contains("00004.csv:7") && e.contains("y = 1000000 m") && e.contains("[-1.5, 2.5] m"), "{e}");
    let e = bake_error(|d| replace_line(&d.join("00004.csv"), 7, "0.5,-2,splash,0,0"));
    assert!(e.contains("00004.csv:7") && e.contains("y = -2 m"), "a splash below the tank: {e}");
    let e = bake_error(|d| replace_line(&d.join("00001.csv"), 3, "0.5,0.5,foam,,"));
    assert!(e.contains("00001.csv:3") && e.contains("kind"), "{e}");
    let e = bake_error(|d| replace_line(&d.join("00001.csv"), 3, "0.5,0.5,splash,,"));
    assert!(e.contains("00001.csv:3") && e.contains("vx"), "{e}");
    let e = bake_error(|d| replace_line(&d.join("00001.csv"), 3, "0.5,abc,surface,,"));
    assert!(e.contains("00001.csv:3") && e.contains("abc"), "{e}");
}

#[test]
fn animation_settings_out_of_range_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let (_, sequence) = small_sequence();
    write_frames_dir(&frames, &sequence).unwrap();
    for (text, key) in [
        ("[sampling]\nfluctuation = -0.3", "sampling.fluctuation"),
        ("[slices]\ncount = 0", "slices.count"),
        ("[filter]\nsigma = 0.0", "filter.sigma"),
        ("[filter]\nwindow_x = 0.5", "filter.window_x"),
        ("[mesh]\ncolums = 3", "colums"),
    ] {
        let animation = dir.path().join("anim.toml");
        fs::write(&animation, text).unwrap();
        let blob = dir.path().join("out.wsb");
        let out = bake(&frames, &animation, &blob);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains(key), "{text}: {stderr}");
    }
}

#[test]
fn a_corrupt_blob_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.wsb");
    fs::write(&path, b"WSLB\x01\x00not a blob").unwrap();
    for args in [
        vec!["inspect", path.to_str().unwrap()],
        vec!["heights", path.to_str().unwrap(), "--tau", "1", "-o", "/dev/null"],
    ] {
        let out = waveslice(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains("truncated"), "{args:?}: {stderr}");
    }
}

/// `heights` and `heights --reference` agree for the ripple and the whirlpool too (issue 11:
/// the float64 reference of every scene, from the command line), within the H/2000 target.
#[test]
fn heights_of_ripple_and_whirlpool_bakes_agree_with_their_float64_reference() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let (wave, sequence) = small_sequence();
    write_frames_dir(&frames, &sequence).unwrap();
    for (kind, scene) in
        [("ripple", "[scene]\nkind = \"ripple\"\n"), ("whirlpool", "[scene]\nkind = \"whirlpool\"\n")]
    {
        let animation = dir.path().join(format!("{kind}.toml"));
        fs::write(&animation, format!("{ANIMATION}{scene}")).unwrap();
        let blob = dir.path().join(format!("{kind}.wsb"));
        let baked = bake(&frames, &animation, &blob);
        assert!(baked.status.success(), "{kind}: {}", String::from_utf8_lossy(&baked.stderr));
        let inspect = waveslice(&["inspect", blob.to_str().unwrap()]);
        assert!(
            String::from_utf8_lossy(&inspect.stdout).contains(&format!("scene           {kind}")),
            "{kind}"
        );
        let (core, reference) =
            (dir.path().join(format!("{kind}-core.csv")), dir.path().join(format!("{kind}-ref.csv")));
        let b = blob.to_str().unwrap();
        assert!(waveslice(&["heights", b, "--tau", "0.7", "-o", core.to_str().unwrap()]).status.success());
        let referenced = waveslice(&[
            "heights",
            b,
            "--tau",
            "0.7",
            "--reference",
            "--frames",
            frames.to_str().unwrap(),
            "-o",
            reference.to_str().unwrap(),
        ]);
        assert!(referenced.status.success(), "{kind}: {}", String::from_utf8_lossy(&referenced.stderr));
        let (core, reference) = (read_csv(&core), read_csv(&reference));
        assert_eq!((core.len(), core[0].len()), (32, 32), "{kind}");
        let worst = core
            .iter()
            .flatten()
            .zip(reference.iter().flatten())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst > 0.0 && worst <= wave.wave_height() / 2000.0, "{kind}: worst {worst}");
    }
}
