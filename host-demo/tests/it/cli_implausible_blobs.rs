//! Blobs that pass the CRC but state an implausible physical scale (issue 13): one flipped bit
//! of `length_x` made `waveslice render` panic in the camera. Every command that reads a blob
//! now refuses it with an error that names the field, and exits 1, never 101.

use std::path::Path;
use std::process::Command;

use waveslice_core::blob::crc32;

/// `tests/fixtures/tiny.wsb` with bit `bit` of byte `at` flipped and the CRC recomputed.
fn flipped_fixture(dir: &Path, at: usize, bit: u8) -> std::path::PathBuf {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/tiny.wsb");
    let mut bytes = std::fs::read(fixture).expect("fixture");
    bytes[at] ^= 1 << bit;
    let end = bytes.len() - 4;
    let crc = crc32(&bytes[..end]);
    bytes[end..].copy_from_slice(&crc.to_le_bytes());
    let path = dir.join(format!("flipped_{at}_{bit}.wsb"));
    std::fs::write(&path, bytes).expect("write");
    path
}

fn waveslice(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_waveslice")).args(args).output().expect("runs")
}

#[test]
fn a_huge_length_is_refused_by_every_command_that_reads_the_blob() {
    let dir = tempfile::tempdir().expect("temp dir");
    // Byte 39 is the top byte of length_x (offset 32): bit 5 makes the fixture's 4 m
    // 5.36e154 m.
    let blob = flipped_fixture(dir.path(), 39, 5);
    let blob = blob.to_str().expect("utf-8 path");
    let out = dir.path().join("out");
    let out = out.to_str().expect("utf-8 path");
    let csv = dir.path().join("h.csv");
    let csv = csv.to_str().expect("utf-8 path");
    for args in [
        vec!["render", blob, "-o", out, "--frames", "1", "--size", "64x36"],
        vec!["heights", blob, "--tau", "0", "-o", csv],
        vec!["inspect", blob],
    ] {
        let run = waveslice(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("length_x") && stderr.contains("(0, 1e5] m"), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        // The value reads as a number in scientific notation, not as 155 digits.
        let longest_digit_run = stderr.split(|c: char| !c.is_ascii_digit()).map(str::len).max();
        assert!(stderr.contains("e154") && longest_digit_run < Some(20), "{args:?}: {stderr}");
    }
}
