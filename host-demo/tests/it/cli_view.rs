//! `waveslice view`: the page, the module and the blob written into a directory and served on
//! 127.0.0.1, GET only and inside that directory only. The module is a stand-in (the test
//! must pass without the wasm32 target); `host-demo/viewer/test-in-browser.sh` runs the real
//! one in Chromium.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

pub(super) const TINY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/tiny.wsb");

/// A wasm module header: enough for `view`'s check, never run here.
pub(super) const FAKE_WASM: &[u8] = b"\0asm\x01\0\0\0";

/// Kills the server when the test ends, whatever happens.
pub(super) struct Server(pub(super) Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The status and body of `request` (a request line) sent to 127.0.0.1:`port` with that
/// address as its `Host`.
pub(super) fn get(port: u16, request: &str) -> (u16, Vec<u8>) {
    get_from(port, request, &format!("127.0.0.1:{port}"))
}

/// The status and body of `request` sent with `Host: host`.
pub(super) fn get_from(port: u16, request: &str, host: &str) -> (u16, Vec<u8>) {
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    stream.write_all(format!("{request}\r\nHost: {host}\r\n\r\n").as_bytes()).unwrap();
    let mut response = Vec::new();
    stream.read_to_end(&mut response).unwrap();
    let split = response.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&response[..split]).to_string();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    (status, response[split + 4..].to_vec())
}

/// Starts `view BLOBS --port 0 --out OUT` with the stand-in module `wasm`; returns the
/// server, its port and its first line (what it wrote). Its further output is drained, so that
/// it never waits for the test to read it.
pub(super) fn start(blobs: &[&str], out: &Path, wasm: &Path) -> (Server, u16, String) {
    let child = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .arg("view")
        .args(blobs)
        .args(["--port", "0", "--out", out.to_str().unwrap()])
        .env("WAVESLICE_VIEWER_WASM", wasm)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut server = Server(child);
    let mut lines = BufReader::new(server.0.stdout.take().unwrap()).lines();
    let (Some(Ok(wrote)), Some(Ok(serving))) = (lines.next(), lines.next()) else {
        let mut stderr = String::new();
        server.0.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
        panic!("view did not start: {stderr}");
    };
    std::thread::spawn(move || lines.for_each(drop));
    let url = serving.split_whitespace().find(|w| w.starts_with("http://127.0.0.1:")).unwrap();
    assert!(
        url.ends_with(&format!("/?blob={}", Path::new(blobs[0]).file_name().unwrap().to_str().unwrap())),
        "{serving}"
    );
    let port: u16 = url["http://127.0.0.1:".len()..].split('/').next().unwrap().parse().unwrap();
    (server, port, wrote)
}

/// A stand-in module written into `dir`.
pub(super) fn fake_wasm(dir: &Path) -> PathBuf {
    let wasm = dir.join("module.wasm");
    std::fs::write(&wasm, FAKE_WASM).unwrap();
    wasm
}

#[test]
fn view_writes_the_page_and_serves_its_directory_only() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("site");
    let (_server, port, wrote) = start(&[TINY], &out, &fake_wasm(dir.path()));
    assert!(wrote.contains("index.html") && wrote.contains("tiny.wsb"), "{wrote}");
    for file in ["index.html", "viewer.js", "waveslice_viewer.wasm", "waveslice_viewer.wasm.js", "tiny.wsb"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    assert_eq!(get(port, "GET / HTTP/1.1"), (200, std::fs::read(out.join("index.html")).unwrap()));
    assert_eq!(get(port, "GET /tiny.wsb?x=1 HTTP/1.1"), (200, std::fs::read(TINY).unwrap()));
    assert_eq!(get(port, "GET /waveslice_viewer.wasm HTTP/1.1").1, FAKE_WASM);
    std::fs::write(dir.path().join("secret.txt"), "outside").unwrap();
    assert_eq!(get(port, "GET /../secret.txt HTTP/1.1").0, 400);
    assert_eq!(get(port, "GET /%2E%2E/secret.txt HTTP/1.1").0, 400);
    assert_eq!(get(port, "GET /nothing.wsb HTTP/1.1").0, 404);
    let (status, body) = get(port, "DELETE /tiny.wsb HTTP/1.1");
    assert_eq!(status, 405, "{}", String::from_utf8_lossy(&body));
    assert!(out.join("tiny.wsb").is_file());
}

#[test]
fn view_serves_every_blob_given_and_refuses_two_served_under_one_name() {
    let dir = tempfile::tempdir().unwrap();
    let wasm = fake_wasm(dir.path());
    let ripple = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/tiny-ripple.wsb");
    let (_server, port, wrote) = start(&[TINY, ripple], &dir.path().join("site"), &wasm);
    assert!(wrote.contains("tiny.wsb") && wrote.contains("tiny-ripple.wsb"), "{wrote}");
    assert_eq!(get(port, "GET /tiny-ripple.wsb HTTP/1.1"), (200, std::fs::read(ripple).unwrap()));
    assert_eq!(get(port, "GET /tiny.wsb HTTP/1.1"), (200, std::fs::read(TINY).unwrap()));
    let copy = dir.path().join("elsewhere");
    std::fs::create_dir(&copy).unwrap();
    std::fs::copy(TINY, copy.join("tiny.wsb")).unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["view", TINY, copy.join("tiny.wsb").to_str().unwrap(), "--port", "0", "--out"])
        .arg(dir.path().join("other"))
        .env("WAVESLICE_VIEWER_WASM", &wasm)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("would both be served as tiny.wsb"), "{stderr}");
    assert!(!dir.path().join("other").exists());
}

#[test]
fn view_refuses_a_non_blob_and_a_missing_module_naming_the_build_script() {
    let dir = tempfile::tempdir().unwrap();
    let run = |blob: &str, wasm: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_waveslice"))
            .args(["view", blob, "--port", "0", "--out", dir.path().join("site").to_str().unwrap()])
            .env("WAVESLICE_VIEWER_WASM", wasm)
            .output()
            .unwrap()
    };
    let missing = dir.path().join("missing.wasm");
    let r = run(TINY, &missing);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("host-demo/viewer/build-wasm.sh"), "{stderr}");
    let text = dir.path().join("notes.wsb");
    std::fs::write(&text, "not a blob, but long enough for the header to be read: ".repeat(4)).unwrap();
    let r = run(text.to_str().unwrap(), &missing);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("not a waveslice blob"), "{stderr}");
    let not_wasm = dir.path().join("not.wasm");
    std::fs::write(&not_wasm, "text").unwrap();
    let r = run(TINY, &not_wasm);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("not a WebAssembly module"), "{stderr}");
}
