//! `waveslice view BLOB...`: the browser viewer (`host-demo/viewer/`) written into a directory
//! with the blobs, and served on 127.0.0.1 by a tiny std-only HTTP server ([`server`]).
//!
//! The page's HTML and JavaScript are compiled into the binary (`include_str!`); the
//! WebAssembly module is a build product of another target (`wasm32-unknown-unknown`), so it
//! is found at run time, never at build time: the `waveslice` binary and `cargo test
//! --workspace` build without that target installed. [`locate_wasm`] looks at
//! `$WAVESLICE_VIEWER_WASM`, else at `host-demo/viewer/page/waveslice_viewer.wasm` of the
//! source tree this binary was built from (where `host-demo/viewer/build-wasm.sh` copies it);
//! [`locate_or_build_wasm`], which `view` and `demo` call, runs that script first when the
//! module is missing there (a fresh clone).
//!
//! The directory is `view`'s own: [`claim_dir`] takes a new or empty one, or one holding the
//! [`MANIFEST`] an earlier `view` left, and never overwrites a file the manifest does not name.
//! The server serves the files written, from memory, and nothing else under the directory.

pub mod server;

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::fs;
use std::io::{self, Read};
use std::net::{Ipv4Addr, SocketAddr, TcpListener};
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use anyhow::{Context, Result, bail};

/// The page, as `index.html` (`view`) or `viewer.html` (`demo`, beside its own index).
pub const PAGE_HTML: &str = include_str!("../viewer/page/index.html");
/// The page's script.
pub const PAGE_JS: &str = include_str!("../viewer/page/viewer.js");
/// The module's file name, as the page fetches it.
pub const WASM_FILE: &str = "waveslice_viewer.wasm";
/// The module as a script (base64), for a page opened from a file: browsers refuse `fetch()`
/// of `file:` URLs but run a `<script src>`.
pub const WASM_JS_FILE: &str = "waveslice_viewer.wasm.js";
/// The environment variable that names another module file.
pub const WASM_ENV: &str = "WAVESLICE_VIEWER_WASM";
/// The script that builds the module.
pub const BUILD_SCRIPT: &str = "host-demo/viewer/build-wasm.sh";

/// Where `build-wasm.sh` leaves the module in the source tree this binary was built from.
fn built_wasm_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("viewer/page").join(WASM_FILE)
}

/// The viewer's WebAssembly module, read and checked.
#[derive(Debug, Clone)]
pub struct Wasm {
    /// Where it was read from.
    pub path: PathBuf,
    /// The module.
    pub bytes: Vec<u8>,
    /// A source file newer than the module, if the source tree is here to compare with.
    pub stale: Option<PathBuf>,
}

/// [`locate_wasm`], and where the module is missing from the source tree (a fresh clone),
/// builds it first with [`BUILD_SCRIPT`] (a release build for `wasm32-unknown-unknown`, the
/// target `rust-toolchain.toml` brings; about a minute once), saying so on stderr. A module
/// named by `$WAVESLICE_VIEWER_WASM` is never built, and a failed build is an error that
/// names the script and ends with its output.
pub fn locate_or_build_wasm() -> Result<Wasm> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("viewer/build-wasm.sh");
    let missing = std::env::var_os(WASM_ENV).is_none() && !built_wasm_path().exists();
    if missing && script.is_file() {
        eprintln!(
            "the browser viewer's WebAssembly module is not built yet: building it with {BUILD_SCRIPT} (once)"
        );
        let run = std::process::Command::new("bash")
            .arg(&script)
            .output()
            .with_context(|| format!("cannot run {}", script.display()))?;
        if !run.status.success() {
            let output = String::from_utf8_lossy(&run.stderr);
            let tail: Vec<&str> = output.lines().rev().take(12).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            bail!(
                "{BUILD_SCRIPT} could not build the viewer's module ({}):\n{}",
                run.status,
                tail.join("\n")
            );
        }
    }
    locate_wasm()
}

/// Finds the module: `$WAVESLICE_VIEWER_WASM` if set, else the source tree's built copy.
pub fn locate_wasm() -> Result<Wasm> {
    let (path, from_env) = match std::env::var_os(WASM_ENV) {
        Some(p) => (PathBuf::from(p), true),
        None => (built_wasm_path(), false),
    };
    // A regular file under 64 MiB (the module is about 0.6 MB): a link to a device or a FIFO
    // named by the environment is refused by name, never read without end.
    let limit = waveslice_files::Limit { bytes: 64 << 20, what: "viewer module" };
    let bytes = match waveslice_files::read_regular(&path, &limit) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == io::ErrorKind::NotFound && !from_env => bail!(
            "the browser viewer's WebAssembly module is not built: run {BUILD_SCRIPT} (it needs \
             `rustup target add wasm32-unknown-unknown`); looked for {}",
            path.display()
        ),
        Err(e) => {
            let origin = if from_env { format!(" (from ${WASM_ENV})") } else { String::new() };
            return Err(e).with_context(|| {
                format!(
                    "cannot read the viewer's module {}{origin}; {BUILD_SCRIPT} builds it",
                    path.display()
                )
            });
        }
    };
    if !bytes.starts_with(b"\0asm") {
        bail!(
            "{} is not a WebAssembly module (no \\0asm magic): rebuild it with {BUILD_SCRIPT}",
            path.display()
        );
    }
    let stale = if from_env { None } else { newer_source(&path) };
    Ok(Wasm { path, bytes, stale })
}

/// A source file of the module (the core's, the viewer crate's) newer than `wasm`, when the
/// source tree is present: the module would not show what the sources compute.
fn newer_source(wasm: &Path) -> Option<PathBuf> {
    let built = fs::metadata(wasm).and_then(|m| m.modified()).ok()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut newest: Option<(SystemTime, PathBuf)> = None;
    let mut dirs = vec![root.join("../core/src"), root.join("viewer/src")];
    for file in [root.join("../core/Cargo.toml"), root.join("viewer/Cargo.toml")] {
        consider(&file, &mut newest);
    }
    while let Some(dir) = dirs.pop() {
        for entry in fs::read_dir(&dir).ok()?.flatten() {
            let path = entry.path();
            if path.is_dir() {
                dirs.push(path);
            } else {
                consider(&path, &mut newest);
            }
        }
    }
    newest.filter(|(time, _)| *time > built).map(|(_, path)| path)
}

fn consider(path: &Path, newest: &mut Option<(SystemTime, PathBuf)>) {
    if let Ok(time) = fs::metadata(path).and_then(|m| m.modified())
        && newest.as_ref().is_none_or(|(t, _)| time > *t)
    {
        *newest = Some((time, path.to_path_buf()));
    }
}

/// Standard base64 with padding (RFC 4648), for [`WASM_JS_FILE`].
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], chunk.get(1).copied().unwrap_or(0), chunk.get(2).copied().unwrap_or(0)];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            out.push(if i <= chunk.len() { char::from(ALPHABET[(n >> shift & 63) as usize]) } else { '=' });
        }
    }
    out
}

/// A file name for the blob inside the served directory: its own if it is plain (letters,
/// digits, `.`, `_`, `-`, not hidden, not one of the page's files), else `blob.wsb`.
pub fn served_blob_name(path: &Path) -> String {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    let taken = ["index.html", "viewer.html", "viewer.js", WASM_FILE, WASM_JS_FILE].contains(&name);
    if plain && !taken { name.to_owned() } else { "blob.wsb".to_owned() }
}

/// The page as `page` (with `viewer.js`, the module and its script form) and the blobs
/// `(name, bytes)`, as the files `(name, bytes)` to write.
pub fn viewer_files(page: &str, wasm: &Wasm, blobs: Vec<(String, Vec<u8>)>) -> Vec<(String, Vec<u8>)> {
    let script = format!(
        "// {WASM_FILE} as base64, for a page opened from a file.\nwindow.WAVESLICE_WASM_BASE64 = \"{}\";\n",
        base64(&wasm.bytes)
    );
    let mut files = vec![
        (page.to_owned(), PAGE_HTML.as_bytes().to_vec()),
        ("viewer.js".to_owned(), PAGE_JS.as_bytes().to_vec()),
        (WASM_FILE.to_owned(), wasm.bytes.clone()),
        (WASM_JS_FILE.to_owned(), script.into_bytes()),
    ];
    files.extend(blobs);
    files
}

/// Writes the page as `page` (with `viewer.js`, the module and its script form) into `dir`,
/// and the blob if given as `(name, bytes)`; returns the files written.
pub fn write_viewer(
    dir: &Path,
    page: &str,
    wasm: &Wasm,
    blob: Option<(&str, &[u8])>,
) -> Result<Vec<PathBuf>> {
    let blobs = blob.map(|(name, bytes)| (name.to_owned(), bytes.to_vec())).into_iter().collect();
    write_files(dir, &viewer_files(page, wasm, blobs))
}

/// Writes `files` `(name, bytes)` into `dir`; returns their paths.
pub fn write_files(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for (name, bytes) in files {
        let path = dir.join(name);
        waveslice_bake::baker::write_atomically(&path, bytes)
            .with_context(|| format!("cannot write {}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// Binds 127.0.0.1:`port` (0: a free port the system picks).
pub fn bind(port: u16) -> Result<TcpListener> {
    TcpListener::bind(SocketAddr::from((Ipv4Addr::LOCALHOST, port))).with_context(|| {
        format!("cannot listen on 127.0.0.1:{port}: pass --port with a free port (--port 0 lets the system pick one)")
    })
}

/// The file `view` leaves in its directory: the names of the files it wrote there, one a
/// line, which a later `view` may overwrite. Hidden, so never served.
pub const MANIFEST: &str = ".waveslice-view";
/// The longest manifest read (a few dozen names are a few hundred bytes).
const MAX_MANIFEST: u64 = 64 * 1024;

/// Makes the existing directory `dir` `view`'s to write `names` into, or says why not: it
/// must be empty, or hold a [`MANIFEST`] from an earlier `view` that names every one of
/// `names` already there. Writes the manifest (the names it had and `names`) before the
/// files, so a run cut short still leaves a directory `view` takes again.
pub fn claim_dir(dir: &Path, names: &[&str]) -> Result<()> {
    let manifest = dir.join(MANIFEST);
    let mut owned = match read_manifest(&manifest)? {
        Some(owned) => owned,
        None => {
            let entries = fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))?;
            let mut found: Vec<String> = entries
                .take(4)
                .filter_map(|e| Some(e.ok()?.file_name().to_string_lossy().into_owned()))
                .collect();
            if !found.is_empty() {
                found.sort();
                bail!(
                    "output directory {} is not empty and was not written by `waveslice view` (no {MANIFEST} \
                     in it; it holds {}{}): view writes only into a new or empty directory, or one it \
                     wrote before; pass another --out",
                    dir.display(),
                    found[..found.len().min(3)].join(", "),
                    if found.len() > 3 { ", …" } else { "" }
                );
            }
            BTreeSet::new()
        }
    };
    for name in names {
        let path = dir.join(name);
        if path.symlink_metadata().is_ok() && !owned.contains(*name) {
            bail!(
                "{} exists and was not written by `waveslice view` ({} does not name it): not \
                 overwriting it; move it away or pass another --out",
                path.display(),
                manifest.display()
            );
        }
    }
    owned.extend(names.iter().map(|n| (*n).to_owned()));
    let mut text = String::from(
        "# Written by `waveslice view`: the files it wrote into this directory, which it may overwrite.\n",
    );
    for name in &owned {
        let _ = writeln!(text, "{name}");
    }
    waveslice_bake::baker::write_atomically(&manifest, text.as_bytes())
        .with_context(|| format!("cannot write {}", manifest.display()))
}

/// The names a manifest lists; `None` if there is none.
fn read_manifest(path: &Path) -> Result<Option<BTreeSet<String>>> {
    let context = || format!("cannot read {}, the list of the files `waveslice view` wrote", path.display());
    match fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(context),
        Ok(meta) if !meta.is_file() => {
            bail!(
                "{} is not a regular file: it must be the list of the files `waveslice view` wrote",
                path.display()
            )
        }
        Ok(_) => {}
    }
    let mut text = String::new();
    fs::File::open(path)
        .and_then(|f| f.take(MAX_MANIFEST + 1).read_to_string(&mut text))
        .with_context(context)?;
    if text.len() as u64 > MAX_MANIFEST {
        bail!(
            "{} is longer than {MAX_MANIFEST} bytes: it is not the list `waveslice view` wrote",
            path.display()
        );
    }
    Ok(Some(
        text.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(String::from)
            .collect(),
    ))
}

/// The served directory's listing line for the user: what was written, and where.
pub fn describe_files(dir: &Path, files: &[PathBuf]) -> String {
    let mut names = String::new();
    for (i, f) in files.iter().enumerate() {
        let name = f.strip_prefix(dir).unwrap_or(f).display();
        let _ = write!(names, "{}{name}", if i == 0 { "" } else { ", " });
    }
    format!("wrote {} ({names})", dir.display())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded, "{plain}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0x00]), "//4A");
    }

    #[test]
    fn blob_names_are_plain_and_leave_the_pages_files_alone() {
        assert_eq!(served_blob_name(Path::new("tests/fixtures/tiny.wsb")), "tiny.wsb");
        assert_eq!(served_blob_name(Path::new("a b.wsb")), "blob.wsb");
        assert_eq!(served_blob_name(Path::new("x/index.html")), "blob.wsb");
        assert_eq!(served_blob_name(Path::new(".hidden")), "blob.wsb");
        assert_eq!(served_blob_name(Path::new("/")), "blob.wsb");
    }

    #[test]
    fn the_pages_files_name_each_other_as_written() {
        assert!(PAGE_HTML.contains("src=\"viewer.js\""));
        assert!(PAGE_JS.contains(&format!("'{WASM_FILE}'")));
        assert!(PAGE_JS.contains("WAVESLICE_WASM_BASE64"));
    }
}
