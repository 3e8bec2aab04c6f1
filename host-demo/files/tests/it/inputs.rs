//! Inputs that are not what they claim (issue 22): devices, FIFOs, directories and links to
//! them are refused by name before a byte is read, and a file over its limit (or one that
//! grows past it while read) is refused.

use std::fs;
use std::io::{ErrorKind, Read, Write};
use std::path::Path;

use waveslice_files::{Limit, open_regular, read_regular, read_regular_text};

const LIMIT: Limit = Limit { bytes: 1024, what: "test file" };

fn refused(path: &Path) -> std::io::Error {
    read_regular(path, &LIMIT).expect_err("refused")
}

#[cfg(unix)]
#[test]
fn a_link_to_dev_zero_is_refused_as_a_device() {
    let dir = tempfile::tempdir().expect("temp dir");
    let link = dir.path().join("00000.csv");
    std::os::unix::fs::symlink("/dev/zero", &link).expect("link");
    let e = refused(&link);
    assert_eq!(e.kind(), ErrorKind::InvalidInput);
    assert!(
        e.to_string().contains("is a character device (after following links), not a regular file"),
        "{e}"
    );
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fifo = dir.path().join("scene.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success());
    // Opening it for reading would block until a writer came; the test would hang.
    let e = refused(&fifo);
    assert!(e.to_string().contains("a FIFO"), "{e}");
}

#[test]
fn a_directory_and_a_link_to_one_are_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let sub = dir.path().join("00001.csv");
    fs::create_dir(&sub).expect("mkdir");
    assert!(refused(&sub).to_string().contains("a directory"), "{}", refused(&sub));
    #[cfg(unix)]
    {
        let link = dir.path().join("00002.csv");
        std::os::unix::fs::symlink(&sub, &link).expect("link");
        assert!(refused(&link).to_string().contains("a directory"));
    }
}

#[test]
fn a_file_over_its_limit_is_refused_from_its_size() {
    let dir = tempfile::tempdir().expect("temp dir");
    let big = dir.path().join("big");
    fs::write(&big, vec![b'x'; 1025]).expect("write");
    let e = refused(&big);
    assert_eq!(e.kind(), ErrorKind::FileTooLarge);
    assert!(e.to_string().contains("1025 bytes, over the test file limit of 1 KiB (1024 bytes)"), "{e}");
    let exact = dir.path().join("exact");
    fs::write(&exact, vec![b'x'; 1024]).expect("write");
    assert_eq!(read_regular(&exact, &LIMIT).expect("at the limit").len(), 1024);
}

#[test]
fn a_file_that_grows_past_its_limit_while_read_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("growing");
    fs::write(&path, vec![b'x'; 1000]).expect("write");
    let mut file = open_regular(&path, &LIMIT).expect("under the limit when opened");
    fs::OpenOptions::new().append(true).open(&path).expect("open").write_all(&[b'y'; 100]).expect("append");
    let mut bytes = Vec::new();
    let e = file.read_to_end(&mut bytes).expect_err("grew past the limit");
    assert_eq!(e.kind(), ErrorKind::FileTooLarge);
    assert!(e.to_string().contains("grew"), "{e}");
    assert!(bytes.len() <= 1025, "read {} bytes", bytes.len());
}

#[test]
fn text_must_be_utf8() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("scene.toml");
    fs::write(&path, [0xff, 0xfe]).expect("write");
    let e = read_regular_text(&path, &LIMIT).expect_err("not UTF-8");
    assert_eq!(e.kind(), ErrorKind::InvalidData);
    fs::write(&path, "a = 1\n").expect("write");
    assert_eq!(read_regular_text(&path, &LIMIT).expect("text"), "a = 1\n");
}
