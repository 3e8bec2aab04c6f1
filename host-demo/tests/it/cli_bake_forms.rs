//! `bake`'s two forms (a scene file, or external frames with an animation file) are one clap
//! argument group: neither, both, or an option of the other form is refused before anything
//! is read, naming the arguments, with exit code 2 and nothing written.

use std::process::Command;

#[test]
fn neither_both_or_mixed_forms_are_refused_by_clap_naming_the_arguments() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out.wsb");
    let out = out.to_str().expect("utf-8");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/surging-small.toml");
    let frames = dir.path().to_str().expect("utf-8");
    let cases: [(&[&str], &[&str]); 5] = [
        (&["bake", "-o", out], &["<SCENE|--frames <FRAMES>>"]),
        (&["bake", scene, "--frames", frames, "-o", out], &["[SCENE]", "--frames"]),
        (&["bake", "--frames", frames, "--resume", "-o", out], &["--frames", "--resume"]),
        (&["bake", "--frames", frames, "--frames-out", frames, "-o", out], &["--frames", "--frames-out"]),
        (&["bake", scene, "--animation", scene, "-o", out], &["[SCENE]", "--animation"]),
    ];
    for (args, named) in cases {
        let run = Command::new(env!("CARGO_BIN_EXE_waveslice")).args(args).output().expect("runs");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        for name in named {
            assert!(stderr.contains(name), "{args:?} should name {name}: {stderr}");
        }
        assert!(!dir.path().join("out.wsb").exists(), "{args:?} wrote the output");
    }
}
