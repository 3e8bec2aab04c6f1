//! `waveslice view BLOB`: the browser viewer (`host-demo/viewer/`) written into a directory
//! with the blob, and served on 127.0.0.1 by a tiny std-only HTTP server.
//!
//! The page's HTML and JavaScript are compiled into the binary (`include_str!`); the
//! WebAssembly module is a build product of another target (`wasm32-unknown-unknown`), so it
//! is found at run time, never at build time: the `waveslice` binary and `cargo test
//! --workspace` build without that target installed. [`locate_wasm`] looks at
//! `$WAVESLICE_VIEWER_WASM`, else at `host-demo/viewer/page/waveslice_viewer.wasm` of the
//! source tree this binary was built from (where `host-demo/viewer/build-wasm.sh` copies it),
//! and otherwise fails with a message naming that script.
//!
//! The server answers `GET` only, serves regular files inside its directory only (no `..`,
//! no symbolic link out of it), one thread per connection, `Connection: close`.

use std::fmt::Write as _;
use std::fs;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::net::{Ipv4Addr, SocketAddr, TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::time::{Duration, SystemTime};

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

/// Finds the module: `$WAVESLICE_VIEWER_WASM` if set, else the source tree's built copy.
pub fn locate_wasm() -> Result<Wasm> {
    let (path, from_env) = match std::env::var_os(WASM_ENV) {
        Some(p) => (PathBuf::from(p), true),
        None => (built_wasm_path(), false),
    };
    let bytes = match fs::read(&path) {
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

/// Writes the page as `page` (with `viewer.js`, the module and its script form) into `dir`,
/// and the blob if given as `(name, bytes)`; returns the files written.
pub fn write_viewer(
    dir: &Path,
    page: &str,
    wasm: &Wasm,
    blob: Option<(&str, &[u8])>,
) -> Result<Vec<PathBuf>> {
    let script = format!(
        "// {WASM_FILE} as base64, for a page opened from a file.\nwindow.WAVESLICE_WASM_BASE64 = \"{}\";\n",
        base64(&wasm.bytes)
    );
    let mut files: Vec<(String, &[u8])> = vec![
        (page.to_owned(), PAGE_HTML.as_bytes()),
        ("viewer.js".to_owned(), PAGE_JS.as_bytes()),
        (WASM_FILE.to_owned(), &wasm.bytes),
        (WASM_JS_FILE.to_owned(), script.as_bytes()),
    ];
    if let Some((name, bytes)) = blob {
        files.push((name.to_owned(), bytes));
    }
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

/// Serves `root` on `listener` until the process ends, one thread per connection, logging
/// one line per request to stdout.
pub fn serve(listener: &TcpListener, root: &Path, index: &str) -> Result<()> {
    let root = root.canonicalize().with_context(|| format!("cannot serve {}", root.display()))?;
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let (root, index) = (root.clone(), index.to_owned());
        std::thread::spawn(move || {
            if let Some(line) = handle(stream, &root, &index) {
                println!("{line}");
            }
        });
    }
    Ok(())
}

/// The most a request head may hold.
const MAX_HEAD: u64 = 16 * 1024;

/// An HTTP response: status, content type, body.
#[derive(Debug, PartialEq)]
pub struct Response {
    /// Status code.
    pub status: u16,
    /// `Content-Type`.
    pub content_type: &'static str,
    /// The body.
    pub body: Vec<u8>,
}

impl Response {
    fn text(status: u16, message: String) -> Response {
        Response {
            status,
            content_type: "text/plain; charset=utf-8",
            body: format!("{message}\n").into_bytes(),
        }
    }
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        431 => "Request Header Fields Too Large",
        _ => "Internal Server Error",
    }
}

/// Answers one connection; returns the log line (none for a connection that sent nothing).
fn handle(mut stream: TcpStream, root: &Path, index: &str) -> Option<String> {
    let _ = stream.set_read_timeout(Some(Duration::from_secs(10)));
    let _ = stream.set_write_timeout(Some(Duration::from_secs(30)));
    let (line, response) = match read_head(&mut stream) {
        Ok(Some(head)) => {
            let line = head.lines().next().unwrap_or("").to_owned();
            (line, respond(&head, root, index))
        }
        Ok(None) => return None,
        Err(response) => (String::from("(unreadable request)"), response),
    };
    let mut head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nConnection: close\r\n",
        response.status,
        reason(response.status),
        response.content_type,
        response.body.len()
    );
    if response.status == 405 {
        head.push_str("Allow: GET\r\n");
    }
    head.push_str("\r\n");
    let sent = stream.write_all(head.as_bytes()).and_then(|()| stream.write_all(&response.body));
    let outcome = if sent.is_ok() { String::new() } else { " (client left)".to_owned() };
    Some(format!("{line} -> {} ({} bytes){outcome}", response.status, response.body.len()))
}

/// The request head up to its blank line; `None` if the client closed without a byte.
fn read_head(stream: &mut TcpStream) -> std::result::Result<Option<String>, Response> {
    let mut reader = BufReader::new(stream.take(MAX_HEAD + 1));
    let mut head = Vec::new();
    loop {
        let before = head.len();
        match reader.read_until(b'\n', &mut head) {
            Ok(0) if head.is_empty() => return Ok(None),
            Ok(0) => return Err(Response::text(400, "incomplete request head".into())),
            Ok(_) => {}
            Err(e) if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut) => {
                return if head.is_empty() {
                    Ok(None)
                } else {
                    Err(Response::text(408, "request timed out".into()))
                };
            }
            Err(e) => return Err(Response::text(400, format!("cannot read the request: {e}"))),
        }
        if head.len() as u64 > MAX_HEAD {
            return Err(Response::text(431, format!("request head longer than {MAX_HEAD} bytes")));
        }
        if &head[before..] == b"\r\n" || &head[before..] == b"\n" {
            break;
        }
    }
    String::from_utf8(head).map(Some).map_err(|_| Response::text(400, "request head is not UTF-8".into()))
}

/// The response to a request head: GET of a regular file under `root` (`/` is `index`).
pub fn respond(head: &str, root: &Path, index: &str) -> Response {
    let mut parts = head.lines().next().unwrap_or("").split(' ');
    let (Some(method), Some(target), Some(version)) = (parts.next(), parts.next(), parts.next()) else {
        return Response::text(400, "malformed request line".into());
    };
    if !version.starts_with("HTTP/1.") {
        return Response::text(400, format!("unsupported protocol {version}"));
    }
    if method != "GET" {
        return Response::text(405, format!("{method} is not served here: GET only"));
    }
    let relative = match request_path(target) {
        Ok(relative) => relative,
        Err(message) => return Response::text(400, message),
    };
    let relative = if relative.as_os_str().is_empty() { PathBuf::from(index) } else { relative };
    let path = root.join(&relative);
    // The canonical path must stay inside the root: a symbolic link out of it is refused.
    let Ok(canonical) = path.canonicalize() else {
        return Response::text(404, format!("{} does not exist", relative.display()));
    };
    if !canonical.starts_with(root) {
        return Response::text(403, format!("{} is outside the served directory", relative.display()));
    }
    if !canonical.is_file() {
        return Response::text(404, format!("{} is not a file", relative.display()));
    }
    match fs::read(&canonical) {
        Ok(body) => Response { status: 200, content_type: content_type(&canonical), body },
        Err(e) => Response::text(500, format!("cannot read {}: {e}", relative.display())),
    }
}

/// The relative file path of a request target: the part before `?` or `#`, percent-decoded,
/// made of plain segments only (no `..`, no `.`-hidden names, no backslash, no NUL).
pub fn request_path(target: &str) -> std::result::Result<PathBuf, String> {
    let Some(path) = target.strip_prefix('/') else {
        return Err(format!("request target {target} does not start with /"));
    };
    let path = path.split(['?', '#']).next().unwrap_or("");
    let decoded =
        percent_decode(path).ok_or_else(|| format!("request target {target} has a bad % escape"))?;
    let mut relative = PathBuf::new();
    for segment in decoded.split('/').filter(|s| !s.is_empty()) {
        if segment.starts_with('.') || segment.contains(['\\', '\0', ':']) {
            return Err(format!("request target {target}: segment {segment:?} is not served"));
        }
        relative.push(segment);
    }
    // Belt and braces: only normal components remain.
    if !relative.components().all(|c| matches!(c, Component::Normal(_))) {
        return Err(format!("request target {target} is not a plain path"));
    }
    Ok(relative)
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("png") => "image/png",
        Some("css") => "text/css; charset=utf-8",
        Some("txt" | "csv") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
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
    fn request_paths_stay_inside_the_directory() {
        assert_eq!(request_path("/").unwrap(), PathBuf::new());
        assert_eq!(request_path("/index.html?blob=a.wsb&tau=1").unwrap(), PathBuf::from("index.html"));
        assert_eq!(request_path("/a%20b.wsb").unwrap(), PathBuf::from("a b.wsb"));
        assert_eq!(request_path("//viewer.js#x").unwrap(), PathBuf::from("viewer.js"));
        for bad in [
            "/../etc/passwd",
            "/%2e%2e/secret",
            "/a/../../b",
            "/.hidden",
            "/a%5c..%5cb",
            "/%00",
            "/%zz",
            "x",
            "/c:/x",
        ] {
            assert!(request_path(bad).is_err(), "{bad} was accepted");
        }
    }

    #[test]
    fn only_get_of_files_inside_the_root_is_answered() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("root");
        fs::create_dir(&root).unwrap();
        fs::write(root.join("index.html"), "<p>hi</p>").unwrap();
        fs::write(dir.path().join("secret.txt"), "secret").unwrap();
        fs::create_dir(root.join("sub")).unwrap();
        let root = root.canonicalize().unwrap();
        let get =
            |target: &str| respond(&format!("GET {target} HTTP/1.1\r\nHost: x\r\n\r\n"), &root, "index.html");
        let ok = get("/");
        assert_eq!(
            (ok.status, ok.content_type, &ok.body[..]),
            (200, "text/html; charset=utf-8", &b"<p>hi</p>"[..])
        );
        assert_eq!(get("/index.html?blob=x").status, 200);
        assert_eq!(get("/missing.wsb").status, 404);
        assert_eq!(get("/sub").status, 404);
        assert_eq!(get("/../secret.txt").status, 400);
        assert_eq!(respond("POST / HTTP/1.1\r\n\r\n", &root, "index.html").status, 405);
        assert_eq!(respond("HEAD / HTTP/1.1\r\n\r\n", &root, "index.html").status, 405);
        assert_eq!(respond("GET /\r\n\r\n", &root, "index.html").status, 400);
        assert_eq!(respond("GET / SPDY/3\r\n\r\n", &root, "index.html").status, 400);
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.path().join("secret.txt"), root.join("link.txt")).unwrap();
            let r = get("/link.txt");
            assert_eq!(r.status, 403, "{}", String::from_utf8_lossy(&r.body));
        }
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
