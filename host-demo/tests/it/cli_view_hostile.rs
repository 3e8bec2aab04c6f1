//! `waveslice view` against a hostile neighbourhood (issue 22): a port in use, a directory
//! holding the user's own files, files planted after it started, a page on another site
//! reaching it through DNS rebinding, and clients that hold their connections open.

use std::io::{ErrorKind, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::cli_view::{TINY, fake_wasm, get, get_from, start};

const TINY_RIPPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/tiny-ripple.wsb");

/// The server's cap on open connections (`view::server::MAX_CONNECTIONS`).
const MAX_CONNECTIONS: usize = 64;

/// Runs `view BLOB --port PORT --out OUT`, which must end (be refused) within a minute;
/// returns whether it succeeded and its stderr. One still running then (serving) is killed
/// and counts as not refused.
fn run_view(blob: &str, port: u16, out: &Path, wasm: &Path) -> (bool, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_waveslice"))
        .args(["view", blob, "--port", &port.to_string(), "--out", out.to_str().unwrap()])
        .env("WAVESLICE_VIEWER_WASM", wasm)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut pipe = child.stderr.take().unwrap();
    let stderr = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = pipe.read_to_string(&mut text);
        text
    });
    let give_up = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if Instant::now() > give_up {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = stderr.join().unwrap();
    match status {
        Some(status) => (status.success(), stderr),
        None => (true, format!("still running (serving) after a minute; stderr: {stderr}")),
    }
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_port_in_use_leaves_no_files() {
    let dir = tempfile::tempdir().unwrap();
    let wasm = fake_wasm(dir.path());
    let taken = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port();
    let out = dir.path().join("site");
    let (ok, stderr) = run_view(TINY, port, &out, &wasm);
    assert!(!ok && stderr.contains(&format!("127.0.0.1:{port}")), "{stderr}");
    assert!(!out.exists() || names_in(&out).is_empty(), "left behind: {:?}", names_in(&out));
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let (ok, stderr) = run_view(TINY, port, &empty, &wasm);
    assert!(!ok, "{stderr}");
    assert_eq!(names_in(&empty), Vec::<String>::new());
}

#[test]
fn a_directory_view_did_not_write_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let wasm = fake_wasm(dir.path());
    let proj = dir.path().join("proj");
    std::fs::create_dir(&proj).unwrap();
    std::fs::write(proj.join("config.env"), "API_KEY=x\n").unwrap();
    std::fs::write(proj.join("index.html"), "mine\n").unwrap();
    let (ok, stderr) = run_view(TINY, 0, &proj, &wasm);
    assert!(!ok && stderr.contains(&proj.display().to_string()) && stderr.contains("not empty"), "{stderr}");
    assert_eq!(std::fs::read_to_string(proj.join("index.html")).unwrap(), "mine\n");
    assert_eq!(names_in(&proj), ["config.env", "index.html"]);
}

#[test]
fn a_directory_view_wrote_is_taken_again_but_not_a_file_planted_at_a_name_it_writes() {
    let dir = tempfile::tempdir().unwrap();
    let wasm = fake_wasm(dir.path());
    let site = dir.path().join("site");
    drop(start(&[TINY], &site, &wasm));
    // The same directory again: the manifest the first run left says the files are view's.
    let (server, port, _) = start(&[TINY], &site, &wasm);
    assert_eq!(get(port, "GET /tiny.wsb HTTP/1.1").0, 200);
    drop(server);
    // A file of the user's at the name the next blob would be written as.
    std::fs::write(site.join("tiny-ripple.wsb"), "mine\n").unwrap();
    let (ok, stderr) = run_view(TINY_RIPPLE, 0, &site, &wasm);
    let planted = site.join("tiny-ripple.wsb").display().to_string();
    assert!(!ok && stderr.contains(&planted) && stderr.contains("not overwriting"), "{stderr}");
    assert_eq!(std::fs::read_to_string(site.join("tiny-ripple.wsb")).unwrap(), "mine\n");
}

#[test]
fn only_the_files_written_are_served_as_written() {
    let dir = tempfile::tempdir().unwrap();
    let site = dir.path().join("site");
    let (_server, port, _) = start(&[TINY], &site, &fake_wasm(dir.path()));
    let page = std::fs::read(site.join("index.html")).unwrap();
    std::fs::write(site.join("config.env"), "API_KEY=x\n").unwrap();
    std::fs::write(site.join("notes.wsb"), "planted\n").unwrap();
    std::fs::write(site.join("index.html"), "replaced\n").unwrap();
    assert_eq!(get(port, "GET /config.env HTTP/1.1").0, 404);
    assert_eq!(get(port, "GET /notes.wsb HTTP/1.1").0, 404);
    assert_eq!(get(port, "GET /.waveslice-view HTTP/1.1").0, 400);
    assert_eq!(get(port, "GET / HTTP/1.1"), (200, page));
    assert_eq!(get(port, "GET /tiny.wsb HTTP/1.1"), (200, std::fs::read(TINY).unwrap()));
}

#[test]
fn a_host_that_is_not_the_servers_address_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_server, port, _) = start(&[TINY], &dir.path().join("site"), &fake_wasm(dir.path()));
    for host in ["rebind.example", &format!("rebind.example:{port}"), "127.0.0.1:1"] {
        let (status, body) = get_from(port, "GET /tiny.wsb HTTP/1.1", host);
        assert_eq!(status, 421, "{host}: {} bytes answered", body.len());
        assert!(!body.starts_with(b"WSLB"), "{host}");
    }
    for host in [format!("127.0.0.1:{port}"), format!("localhost:{port}"), format!("[::1]:{port}")] {
        assert_eq!(get_from(port, "GET /tiny.wsb HTTP/1.1", &host).0, 200, "{host}");
    }
}

/// True once the server has closed `stream`; what it sent before is added to `seen`.
fn closed(stream: &mut TcpStream, seen: &mut Vec<u8>) -> bool {
    let mut buf = [0u8; 256];
    match stream.read(&mut buf) {
        Ok(0) => true,
        Ok(n) => {
            seen.extend_from_slice(&buf[..n]);
            false
        }
        Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => false,
        Err(_) => true,
    }
}

#[test]
fn a_client_that_sends_a_byte_at_a_time_is_cut_off() {
    let dir = tempfile::tempdir().unwrap();
    let (_server, port, _) = start(&[TINY], &dir.path().join("site"), &fake_wasm(dir.path()));
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    stream.set_read_timeout(Some(Duration::from_millis(200))).unwrap();
    stream.write_all(format!("GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nX-Slow: ").as_bytes()).unwrap();
    // Far past the server's 5 s deadline for the head; a server with only a per-read timeout
    // would keep this client for ever.
    let give_up = Instant::now() + Duration::from_secs(60);
    let mut seen = Vec::new();
    loop {
        assert!(Instant::now() < give_up, "a client sending a byte every 200 ms was never cut off");
        if stream.write_all(b"a").is_err() || closed(&mut stream, &mut seen) {
            break;
        }
    }
    // If the answer arrived before the close, it is the timeout's.
    assert!(seen.is_empty() || seen.starts_with(b"HTTP/1.1 408"), "{}", String::from_utf8_lossy(&seen));
}

#[test]
fn many_slow_clients_leave_room_for_a_request_and_the_threads_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let (server, port, _) = start(&[TINY], &dir.path().join("site"), &fake_wasm(dir.path()));
    let slow: Vec<TcpStream> = (0..200)
        .map(|_| {
            let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
            stream.write_all(b"GET / HTTP/1.1\r\n").unwrap();
            stream
        })
        .collect();
    // An ordinary request after them is answered (the read times out only if it is not).
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    stream.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    stream.write_all(format!("GET /tiny.wsb HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n").as_bytes()).unwrap();
    let mut response = Vec::new();
    stream.read_to_end(&mut response).unwrap();
    assert!(response.starts_with(b"HTTP/1.1 200 OK"), "{}", String::from_utf8_lossy(&response));
    assert!(response.ends_with(&std::fs::read(TINY).unwrap()));
    #[cfg(target_os = "linux")]
    {
        let threads = std::fs::read_dir(format!("/proc/{}/task", server.0.id())).unwrap().count();
        // The connection threads, the accept loop (the main thread) and the log thread, and a
        // little room for a thread whose slot is free but which has not quite ended.
        assert!(threads <= MAX_CONNECTIONS + 4, "{threads} threads for 201 connections");
    }
    drop(slow);
    drop(server);
}
