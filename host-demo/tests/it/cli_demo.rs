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
    // The demo shows the paper's surging wave with splashes, not a flat slab: the blob carries
    // the simulation's splash particles, and the played heights spread over a quarter of the
    // depth (1st to 99th percentile over six clocks; a flat slab spreads under a tenth).
    let bytes = std::fs::read(out.join("scene.wsb")).unwrap();
    let blob = waveslice_core::Blob::new_checked(&bytes[..]).unwrap();
    let frames = blob.fields().frames;
    let with_splash = (0..frames).filter(|&i| blob.splashes(i).next().is_some()).count();
    assert!(5 * with_splash >= frames as usize, "splash in {with_splash} of {frames} frames");
    let clocks = waveslice::blob_render::frame_clocks(&blob, 6);
    let spread = waveslice::gallery::height_spread(blob, &clocks).unwrap();
    assert!(spread >= 0.25, "height spread {spread:.3} h");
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
    // The file itself as the output directory: say so, not "File exists".
    for command in [&["demo", "--out"][..], &["gallery", "--small", "-o"][..]] {
        let run = Command::new(env!("CARGO_BIN_EXE_waveslice")).args(command).arg(&blocker).output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("is not a directory") && !stderr.contains("File exists"), "{stderr}");
    }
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

/// `waveslice gallery --small` bakes, measures and pictures every scene: a still per scene, an
/// animated PNG each, and a page whose table holds the measured rows; the surging tank's row
/// shows splash, the still tank's none.
#[test]
#[ignore = "long (about 10 s): .ci/run's long-tests step runs it"]
fn the_small_gallery_pictures_every_scene_with_its_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["gallery", "--small", "--frames", "2", "-o", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&run.stderr));
    let page = std::fs::read_to_string(dir.path().join("gallery.md")).unwrap();
    for name in ["surging", "ripple", "whirlpool", "still"] {
        assert!(dir.path().join(format!("gallery/{name}.png")).is_file(), "{name}: no still");
        assert!(dir.path().join(format!("gallery/{name}-animation.png")).is_file(), "{name}: no animation");
        assert!(page.contains(&format!("](gallery/{name}.png)")), "{name}: not on the page");
    }
    let row = |name: &str| -> Vec<String> {
        let line =
            page.lines().find(|l| l.starts_with(&format!("| {name} |"))).unwrap_or_else(|| panic!("{page}"));
        line.split('|').map(|c| c.trim().to_string()).collect()
    };
    // Columns: scene, file, water, wave height, 4σ, spread, frames with splash, splash per frame, …
    let splash_share = |name: &str| row(name)[7].trim_end_matches(" %").parse::<f64>().unwrap();
    assert!(splash_share("surging") >= 20.0, "{:?}", row("surging"));
    assert_eq!(splash_share("still"), 0.0, "{:?}", row("still"));
    let run = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["gallery", "--small", "--frames", "0", "-o", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.code() == Some(1) && stderr.contains("--frames 0 is out of range"), "{stderr}");
}
