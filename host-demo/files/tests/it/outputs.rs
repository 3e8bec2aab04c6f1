//! Output files never write through a planted symbolic link (issue 22): not at the temporary
//! name the old writer used (`.NAME.tmp-PID`), not at the target itself.

use std::fs;
use std::io::Write;
use std::path::Path;

use waveslice_files::{AtomicFile, probe_writable, write_atomically, write_with};

/// Entries of `dir` other than `keep`.
fn others(dir: &Path, keep: &[&str]) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| !keep.contains(&n.as_str()))
        .collect();
    names.sort();
    names
}

#[cfg(unix)]
#[test]
fn a_link_planted_at_the_old_temporary_name_is_not_followed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let victim = dir.path().join("victim");
    fs::write(&victim, "keep me").expect("write");
    let out = dir.path().join("out.csv");
    // The name the previous writer used, for this process and its neighbours.
    let pid = std::process::id();
    let planted: Vec<_> =
        (pid.saturating_sub(2)..=pid + 2).map(|p| dir.path().join(format!(".out.csv.tmp-{p}"))).collect();
    for link in &planted {
        std::os::unix::fs::symlink(&victim, link).expect("plant");
    }
    write_atomically(&out, b"new contents").expect("write");
    assert_eq!(fs::read_to_string(&victim).expect("victim"), "keep me");
    assert_eq!(fs::read(&out).expect("out"), b"new contents");
    assert!(!fs::symlink_metadata(&out).expect("out").file_type().is_symlink());
    for link in &planted {
        assert_eq!(fs::read_link(link).expect("still a link"), victim);
    }
}

#[cfg(unix)]
#[test]
fn a_link_at_the_target_is_replaced_not_written_through() {
    let dir = tempfile::tempdir().expect("temp dir");
    let victim = dir.path().join("victim");
    fs::write(&victim, "keep me").expect("write");
    let out = dir.path().join("out.wsb");
    std::os::unix::fs::symlink(&victim, &out).expect("plant");
    write_atomically(&out, b"blob").expect("write");
    assert_eq!(fs::read_to_string(&victim).expect("victim"), "keep me");
    assert!(fs::symlink_metadata(&out).expect("out").file_type().is_file(), "the link was replaced");
    assert_eq!(fs::read(&out).expect("out"), b"blob");
    assert_eq!(others(dir.path(), &["victim", "out.wsb"]), Vec::<String>::new(), "no temporary file left");
}

#[test]
fn an_uncommitted_or_failed_write_leaves_the_target_and_no_temporary_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("page.html");
    fs::write(&out, "old").expect("write");
    {
        let file = AtomicFile::create(&out).expect("create");
        file.writer().expect("writer").write_all(b"half").expect("write");
        // Dropped without commit: a write that failed part-way.
    }
    let failed: Result<(), std::io::Error> = write_with(&out, |w| {
        w.write_all(b"half")?;
        Err(std::io::Error::other("encoder failed"))
    });
    assert!(failed.is_err());
    assert_eq!(fs::read_to_string(&out).expect("out"), "old");
    assert_eq!(others(dir.path(), &["page.html"]), Vec::<String>::new());
    write_with(&out, |w| w.write_all(b"new")).expect("write");
    assert_eq!(fs::read_to_string(&out).expect("out"), "new");
}

/// The file gets the mode `File::create` gives (0666 less the umask), not the temporary
/// file's 0600: a page or image others read stays readable.
#[cfg(unix)]
#[test]
fn the_output_has_the_mode_a_plain_create_gives() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().expect("temp dir");
    let plain = dir.path().join("plain");
    fs::File::create(&plain).expect("create");
    let out = dir.path().join("atomic");
    write_atomically(&out, b"x").expect("write");
    let mode = |p: &Path| fs::metadata(p).expect("metadata").permissions().mode() & 0o777;
    assert_eq!(mode(&out), mode(&plain));
}

#[cfg(unix)]
#[test]
fn the_probe_does_not_follow_a_link_at_the_old_probe_name() {
    let dir = tempfile::tempdir().expect("temp dir");
    let victim = dir.path().join("victim");
    fs::write(&victim, "keep me").expect("write");
    let link = dir.path().join(".waveslice-write-probe");
    std::os::unix::fs::symlink(&victim, &link).expect("plant");
    probe_writable(dir.path()).expect("writable");
    assert_eq!(fs::read_to_string(&victim).expect("victim"), "keep me");
    assert_eq!(others(dir.path(), &["victim", ".waveslice-write-probe"]), Vec::<String>::new());
}
