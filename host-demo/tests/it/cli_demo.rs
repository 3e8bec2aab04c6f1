//! The main job, `waveslice demo`, end to end: it must simulate, bake, render and write a
//! complete `out/` with an index page last.

use std::process::Command;

#[test]
fn demo_writes_frames_animation_height_maps_and_an_index_page() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["demo", "--out", out.to_str().unwrap(), "--frames", "4"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&run.stderr));
    for file in
        ["scene.wsb", "index.html", "frames/animation.png", "frames/frame_0003.png", "heights/frame_003.png"]
    {
        assert!(out.join(file).is_file(), "{file} missing; stdout: {stdout}");
    }
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("frames/animation.png") && page.contains("frames/frame_0000.png"));
    // The animation decodes with one frame per rendered frame.
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(out.join("frames/animation.png")).unwrap(),
    ));
    let reader = decoder.read_info().unwrap();
    assert_eq!(reader.info().animation_control().map(|a| a.num_frames), Some(4));
    assert!(stdout.contains("index.html"), "the demo says where its output is: {stdout}");
}

#[test]
fn an_unwritable_output_directory_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, b"not a directory").unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["demo", "--out", blocker.join("out").to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("not writable"), "{stderr}");
}

#[test]
fn render_refuses_bad_sizes_missing_and_corrupt_blobs_before_writing_anything() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("frames");
    let blob = dir.path().join("scene.wsb");
    let run = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_waveslice")).args(args).output().unwrap();
    // A missing blob.
    let r = run(&["render", blob.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("cannot read blob"));
    // A corrupt blob.
    std::fs::write(&blob, vec![0u8; 300]).unwrap();
    let r = run(&["render", blob.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("magic"));
    // Sizes of 0 or absurdly large, on a valid blob.
    let (sequence, settings) = waveslice_bake::presets::synthetic_scene();
    let (bytes, _) = waveslice_bake::baker::bake_sequence(&sequence, &settings).unwrap();
    std::fs::write(&blob, bytes).unwrap();
    for size in ["0x100", "100x0", "100000x100", "axb"] {
        let r = run(&["render", blob.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", size]);
        assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--size"), "{size}");
    }
    let r = run(&["render", blob.to_str().unwrap(), "-o", out.to_str().unwrap(), "--frames", "0"]);
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--frames"));
    // Within the side limit but over the pixel budget (issue 13: 8192 x 8192 peaked at 4.7 GB).
    let r = run(&["render", blob.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "8192x8192"]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("8192×8192") && stderr.contains("megapixels"), "{stderr}");
    assert!(!out.exists(), "nothing written before the checks pass");
    // And a good render writes numbered frames and the animation.
    let r = run(&[
        "render",
        blob.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--frames",
        "2",
        "--size",
        "64x36",
        "--animated",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.join("frame_0001.png").is_file() && out.join("animation.png").is_file());
}
