//! Messages and exit codes of the command line for mistakes a user makes (issue 13): each
//! names the thing that was wrong, and none costs the work it could have saved.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

fn waveslice(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_waveslice")).args(args).output().expect("runs")
}

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes").join(name).to_string_lossy().into_owned()
}

fn fixture() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/tiny.wsb").to_string_lossy().into_owned()
}

/// A negative clock gets the range message, not clap's `-- -1` tip (which does not work).
#[test]
fn a_negative_tau_is_a_range_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("h.csv");
    let run = waveslice(&["heights", &fixture(), "--tau", "-1", "-o", out.to_str().expect("utf-8")]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("--tau -1 is out of range") && !stderr.contains("-- -1"), "{stderr}");
    // Below the limit, but it rounds up to 65536 and would wrap to the clock 0.
    for args in [
        &["--tau", "65535.9999999", "--at", "8,8"][..],
        &["--tau", "65535.9999999", "-o", out.to_str().expect("utf-8")],
    ] {
        let run = waveslice(&[&["heights", &fixture()][..], args].concat());
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("--tau 65535.9999999 is out of range"), "{stderr}");
    }
}

/// An output the blob cannot be written to is refused before the simulation: no checkpoint
/// (which the first simulated steps would leave) appears.
#[test]
fn an_unusable_output_is_refused_before_the_simulation() {
    let dir = tempfile::tempdir().expect("temp dir");
    let missing = dir.path().join("no-such-dir").join("x.wsb");
    for (output, named) in [(dir.path().to_path_buf(), "is a directory"), (missing, "does not exist")] {
        let run = waveslice(&["bake", &scene("surging-small.toml"), "-o", output.to_str().expect("utf-8")]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(named), "{stderr}");
        let checkpoint = format!("{}.checkpoint", output.display());
        assert!(!Path::new(&checkpoint).exists(), "{checkpoint} written: the simulation ran");
    }
}

/// A frame file spelt `.CSV` is not skipped without a word: it must be named like a frame.
#[test]
fn upper_case_csv_files_are_not_ignored() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("frames.toml"), "length_x = 1.0\ndt = 0.01\nrest_level = 0.5\n")
        .expect("write");
    std::fs::write(dir.path().join("00000.csv"), "x,y,kind,vx,vy\n0.5,0.5,surface,,\n").expect("write");
    std::fs::write(dir.path().join("00001.CSV"), "x,y,kind,vx,vy\n0.5,0.5,surface,,\n").expect("write");
    match waveslice_frames::read_frames_dir(dir.path()) {
        Err(e) => assert!(e.to_string().contains("00001.CSV") || e.to_string().contains("numbered"), "{e}"),
        Ok(sequence) => panic!("00001.CSV was skipped: {} frames read", sequence.frames.len()),
    }
}

/// Ctrl-C (SIGINT) stops a bake with a resumable checkpoint and exit code 130, as shells
/// report an interrupted command, not 1.
#[cfg(unix)]
#[test]
fn an_interrupted_bake_exits_130_with_a_checkpoint() {
    let dir = tempfile::tempdir().expect("temp dir");
    // The small surging tank run for long enough (minutes) that the signal lands mid-run.
    let text = std::fs::read_to_string(scene("surging-small.toml")).expect("scene");
    let long = text.replace("steps = 1500", "steps = 150000").replace("stride = 5", "stride = 500");
    let scene_path = dir.path().join("long.toml");
    std::fs::write(&scene_path, long).expect("write");
    let output = dir.path().join("long.wsb");
    let child = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["bake", scene_path.to_str().expect("utf-8"), "-o", output.to_str().expect("utf-8")])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    std::thread::sleep(Duration::from_secs(2));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill runs");
    assert!(killed.success());
    let run = child.wait_with_output().expect("exits");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    assert!(Path::new(&format!("{}.checkpoint", output.display())).exists());
}

/// An existing checkpoint is an interrupted bake's finished work: a bake without `--resume`
/// refuses to overwrite it, names it and says what to do, before any simulation.
#[test]
fn a_bake_without_resume_keeps_an_existing_checkpoint() {
    let dir = tempfile::tempdir().expect("temp dir");
    let output = dir.path().join("scene.wsb");
    let checkpoint = dir.path().join("scene.wsb.checkpoint");
    std::fs::write(&checkpoint, b"finished steps").expect("write");
    let run = waveslice(&["bake", &scene("surging-small.toml"), "-o", output.to_str().expect("utf-8")]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    // Not a checkpoint this build can resume: it says to delete it, naming it.
    assert!(
        stderr.contains("scene.wsb.checkpoint cannot be resumed") && stderr.contains("delete"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&checkpoint).expect("kept"), b"finished steps");
    assert!(!output.exists());
}

/// `heights --at X,Z` prints the one height with the cells it blended, and equals the CSV's
/// entry at a cell centre; a point outside the mesh is a clear error and exit code 1.
#[test]
fn heights_at_a_point_prints_one_height_and_refuses_points_outside_the_mesh() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("h.csv");
    let run = waveslice(&["heights", &fixture(), "--tau", "2.5", "-o", csv.to_str().expect("utf-8")]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let row: Vec<f64> =
        text.lines().nth(7).expect("row 7").split(',').map(|v| v.parse().expect("number")).collect();

    let run = waveslice(&["heights", &fixture(), "--tau", "2.5", "--at", "3.5,7.5"]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(!stdout.contains('\n') || stdout.lines().count() == 1, "{stdout}");
    let metres: f64 = stdout
        .strip_prefix("height ")
        .and_then(|s| s.split(' ').next())
        .expect(&stdout)
        .parse()
        .expect("metres");
    assert!((metres - row[3]).abs() <= 5e-7, "{stdout} vs the CSV's {}", row[3]);
    assert!(
        stdout.contains("x, z = 3.5, 7.5 cells") && stdout.contains("columns 3..=4 and rows 7..=8"),
        "{stdout}"
    );

    for (at, named) in [("16.5,2", "outside the mesh"), ("-0.1,3", "outside the mesh"), ("3", "expected X,Z")]
    {
        let run = waveslice(&["heights", &fixture(), "--tau", "2.5", "--at", at]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{at}: {stderr}");
        assert!(stderr.contains(&format!("--at {at}")) && stderr.contains(named), "{at}: {stderr}");
    }
    let run = waveslice(&["heights", &fixture(), "--tau", "2.5", "--at", "16.5,2"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("x 0..=16 and z 0..=16 cells"), "{stderr}");
}
