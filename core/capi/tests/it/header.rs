//! The committed header, `include/waveslice.h`, is what cbindgen generates from the sources
//! now; and that check does fail when an exported function changes.
//!
//! `WAVESLICE_BLESS=1 cargo test -p waveslice-capi --features header-check --test it header::` rewrites the header.
//! Only with the feature `header-check` (cbindgen), which `ci-step.sh` turns on.
#![cfg(feature = "header-check")]

use std::fs;
use std::path::{Path, PathBuf};

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The header cbindgen generates from the crate at `dir` (its `src/lib.rs` and the modules it
/// declares, with `dir/cbindgen.toml`).
fn generate(dir: &Path) -> String {
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join("cbindgen.toml").display()));
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen cannot generate the header from {}: {e}", dir.display()));
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("cbindgen writes UTF-8")
}

/// `Ok` if `committed` is `generated`; otherwise the lines only one of them has (a few).
fn compare(generated: &str, committed: &str) -> Result<(), String> {
    if generated == committed {
        return Ok(());
    }
    let only = |a: &str, b: &str| -> Vec<String> {
        let theirs: std::collections::HashSet<&str> = b.lines().collect();
        a.lines().filter(|l| !theirs.contains(l)).take(8).map(|l| format!("    {l}")).collect()
    };
    Err(format!(
        "include/waveslice.h is stale.\n  lines of the committed header that cbindgen no longer generates:\n{}\n  \
         lines cbindgen generates that it lacks:\n{}\nregenerate it with: \
         WAVESLICE_BLESS=1 cargo test -p waveslice-capi --features header-check --test it header::",
        only(committed, generated).join("\n"),
        only(generated, committed).join("\n"),
    ))
}

#[test]
fn the_committed_header_is_current() {
    let path = crate_dir().join("include/waveslice.h");
    let generated = generate(&crate_dir());
    if std::env::var_os("WAVESLICE_BLESS").is_some() {
        fs::write(&path, &generated).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        return;
    }
    let committed = fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if let Err(e) = compare(&generated, &committed) {
        panic!("{e}");
    }
}

/// A copy of the crate's sources and configuration in a temporary directory, with `edit`
/// applied to `src/{file}`: the header generated from it, compared with the committed one.
fn check_edited(file: &str, from: &str, to: &str) -> Result<(), String> {
    let dir = tempfile::tempdir().expect("a temporary directory");
    fs::create_dir(dir.path().join("src")).expect("src/");
    for entry in fs::read_dir(crate_dir().join("src")).expect("core/capi/src") {
        let entry = entry.expect("a source file");
        fs::copy(entry.path(), dir.path().join("src").join(entry.file_name())).expect("copying a source");
    }
    fs::copy(crate_dir().join("cbindgen.toml"), dir.path().join("cbindgen.toml")).expect("cbindgen.toml");
    let path = dir.path().join("src").join(file);
    let source = fs::read_to_string(&path).expect("the source to edit");
    assert!(source.contains(from), "src/{file} no longer contains {from:?}: update this test");
    fs::write(&path, source.replacen(from, to, 1)).expect("writing the edit");
    let committed = fs::read_to_string(crate_dir().join("include/waveslice.h")).expect("include/waveslice.h");
    compare(&generate(dir.path()), &committed)
}

#[test]
fn the_check_fails_when_an_exported_function_changes() {
    // A parameter's type (of `waveslice_surge_set_clock`, the only function with a clock).
    let e = check_edited("surge.rs", "tau_q16: u32", "tau_q16: u64")
        .expect_err("a changed parameter type must make the header stale");
    assert!(e.contains("waveslice_surge_set_clock") && e.contains("uint64_t tau_q16"), "{e}");
    // A function no longer exported.
    let e = check_edited(
        "surge.rs",
        "#[unsafe(no_mangle)]\npub extern \"C\" fn waveslice_surge_storage_used()",
        "pub extern \"C\" fn waveslice_surge_storage_used()",
    )
    .expect_err("a function removed from the API must make the header stale");
    assert!(e.contains("waveslice_surge_storage_used"), "{e}");
    // A size: the storage struct of C code built against the committed header would be wrong.
    let e = check_edited(
        "sizes.rs",
        "pub const WAVESLICE_SURGE_COLUMNS: usize = 16;",
        "pub const WAVESLICE_SURGE_COLUMNS: usize = 32;",
    )
    .expect_err("another size must make the header stale");
    assert!(e.contains("#define WAVESLICE_SURGE_COLUMNS 32"), "{e}");
}

#[test]
fn an_unchanged_copy_passes_the_check() {
    // The check of the edited copies above fails for their edit, not for being copies.
    check_edited("lib.rs", "#![no_std]", "#![no_std]")
        .expect("an unedited copy generates the committed header");
}
