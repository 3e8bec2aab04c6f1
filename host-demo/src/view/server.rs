//! The viewer's HTTP server: std only, for one user's browser on this machine.
//!
//! What it defends against, and how:
//!
//! - **Files it did not write.** It serves the [`Site`]: the files `view` wrote, by name, from
//!   memory. Nothing else under the directory is read, whatever is put there later, and a file
//!   replaced after it was written is not what is served.
//! - **DNS rebinding.** A page on another site whose name is made to resolve to 127.0.0.1
//!   sends its own name as `Host`; a request whose `Host` is not one of the listening
//!   addresses ([`allowed_hosts`]) gets 421.
//! - **Slow clients.** At most [`MAX_CONNECTIONS`] connections are open at once, one thread
//!   each. A connection must send its request head within [`HEAD_DEADLINE`] of being accepted
//!   and is closed [`CONNECTION_DEADLINE`] after it, whatever it is doing: the time left is
//!   set anew before every read and write, so a byte a second does not extend it. When every
//!   slot is taken, a new connection takes the slot of the oldest one still sending its head
//!   (a browser sends its head at once; a client that dribbles it is the one to lose); the
//!   oldest few such are closed together, so that a flood of connections does not wait for a
//!   thread to end at every one.
//! - **`accept` failing** (no file descriptor left): the oldest connection still sending its
//!   head is closed, and the loop sleeps, from [`BACKOFF_MIN`] doubling to [`BACKOFF_MAX`],
//!   instead of spinning.
//! - **A stalled stdout.** Log lines go through a bounded queue to one thread; a connection
//!   never waits for the log (when the queue is full, lines are dropped).
//!
//! `GET` only, `Connection: close`, HTTP/1.x.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::{self, Read, Write};
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream};
use std::path::{Component, PathBuf};
use std::sync::mpsc::sync_channel;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

/// The most connections open at once (and so the most connection threads).
pub const MAX_CONNECTIONS: usize = 64;
/// How long after being accepted a connection may take to send its request head.
pub const HEAD_DEADLINE: Duration = Duration::from_secs(5);
/// How long after being accepted a connection is closed, answered or not.
pub const CONNECTION_DEADLINE: Duration = Duration::from_secs(20);
/// The first pause after `accept` fails.
pub const BACKOFF_MIN: Duration = Duration::from_millis(10);
/// The longest pause after `accept` fails again and again.
pub const BACKOFF_MAX: Duration = Duration::from_secs(1);
/// The most a request head may hold.
const MAX_HEAD: usize = 16 * 1024;
/// How many dribbling connections a full server closes at once to make room.
const EVICT_BATCH: usize = MAX_CONNECTIONS / 8;
/// Log lines waiting for stdout before more are dropped.
const LOG_QUEUE: usize = 1024;

/// What is served: files by name, and the one `/` stands for.
#[derive(Debug)]
pub struct Site {
    files: BTreeMap<String, Vec<u8>>,
    index: String,
}

impl Site {
    /// The files `(name, bytes)`; `/` serves `index`.
    pub fn new(files: impl IntoIterator<Item = (String, Vec<u8>)>, index: &str) -> Site {
        Site { files: files.into_iter().collect(), index: index.to_owned() }
    }
}

/// The `Host` values a request to `addr` may carry: `127.0.0.1`, `localhost` and `[::1]`
/// with the port, and the bound address; without the port too when it is 80 (browsers leave
/// out the default port). Lower case.
pub fn allowed_hosts(addr: SocketAddr) -> Vec<String> {
    let port = addr.port();
    let mut hosts: Vec<String> = ["127.0.0.1", "localhost", "[::1]"]
        .iter()
        .flat_map(|h| [Some(format!("{h}:{port}")), (port == 80).then(|| (*h).to_owned())])
        .flatten()
        .collect();
    hosts.push(addr.to_string().to_ascii_lowercase());
    hosts.sort();
    hosts.dedup();
    hosts
}

/// One open connection, as the accept loop sees it.
#[derive(Debug)]
struct Conn {
    id: u64,
    stream: Arc<TcpStream>,
    /// Its head is read: it is being answered and is not taken over.
    answering: bool,
    /// Shut down to free its slot; its thread is on its way out.
    evicted: bool,
}

#[derive(Debug, Default)]
struct State {
    open: Vec<Conn>,
    /// Connection threads alive (an evicted one counts until it ends).
    threads: usize,
}

#[derive(Debug, Default)]
struct Slots {
    state: Mutex<State>,
    freed: Condvar,
}

fn lock(slots: &Slots) -> MutexGuard<'_, State> {
    // The state stays consistent under every lock (each change is one step), so a thread
    // that panicked while holding it leaves nothing half done.
    slots.state.lock().unwrap_or_else(PoisonError::into_inner)
}

impl State {
    /// Shuts down the [`EVICT_BATCH`] oldest connections still sending their heads, unless
    /// some evicted before are still ending (their slots are about to be free); true if a
    /// slot is on its way. A batch, so that a stream of new connections waits for evicted
    /// threads to end once every few connections, not at each.
    fn evict_oldest(&mut self) -> bool {
        if self.open.iter().any(|c| c.evicted) {
            return true;
        }
        // `open` is in the order of acceptance: the oldest first.
        let mut evicted = 0;
        for conn in self.open.iter_mut().filter(|c| !c.answering).take(EVICT_BATCH) {
            conn.evicted = true;
            let _ = conn.stream.shutdown(Shutdown::Both);
            evicted += 1;
        }
        evicted > 0
    }
}

impl Slots {
    /// Waits for a free slot, taking over the oldest connection still sending its head when
    /// every slot is taken; returns with the lock held and a slot free.
    fn make_room(&self) -> MutexGuard<'_, State> {
        let mut state = lock(self);
        while state.threads >= MAX_CONNECTIONS {
            state.evict_oldest();
            // Every connection ends by its deadline, so the wait ends; the timeout re-checks
            // for a connection that has since become evictable.
            state = self
                .freed
                .wait_timeout(state, Duration::from_millis(50))
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
        state
    }

    /// Marks `id` as being answered; false if it was evicted meanwhile.
    fn start_answering(&self, id: u64) -> bool {
        let mut state = lock(self);
        match state.open.iter_mut().find(|c| c.id == id) {
            Some(conn) if !conn.evicted => {
                conn.answering = true;
                true
            }
            _ => false,
        }
    }
}

/// Frees a connection's slot when its thread ends, however it ends.
struct SlotGuard {
    slots: Arc<Slots>,
    id: u64,
}

impl Drop for SlotGuard {
    fn drop(&mut self) {
        let mut state = lock(&self.slots);
        state.open.retain(|c| c.id != self.id);
        state.threads -= 1;
        self.slots.freed.notify_all();
    }
}

/// Serves `site` on `listener` until the process ends, logging one line per answered
/// request to stdout.
pub fn serve(listener: &TcpListener, site: Site) -> Result<()> {
    let addr = listener.local_addr().context("cannot read the listening address")?;
    let hosts: Arc<[String]> = allowed_hosts(addr).into();
    let site = Arc::new(site);
    let slots = Arc::new(Slots::default());
    let (log, lines) = sync_channel::<String>(LOG_QUEUE);
    std::thread::Builder::new()
        .name("view-log".into())
        .spawn(move || {
            for line in lines {
                println!("{line}");
            }
        })
        .context("cannot start the log thread")?;
    let mut backoff = BACKOFF_MIN;
    // Failures of `accept` since the last report, and when that was: one line in ten seconds.
    let (mut failures, mut reported) = (0u64, None::<Instant>);
    let mut next_id = 0u64;
    loop {
        let stream = match listener.accept() {
            Ok((stream, _)) => {
                backoff = BACKOFF_MIN;
                stream
            }
            Err(e) => {
                failures += 1;
                if reported.is_none_or(|at| at.elapsed() >= Duration::from_secs(10)) {
                    let times = if failures > 1 {
                        format!(" ({failures} times since the last line)")
                    } else {
                        String::new()
                    };
                    eprintln!(
                        "accept failed on {addr}{times}: {e}; retrying with a pause of up to {BACKOFF_MAX:?}"
                    );
                    (failures, reported) = (0, Some(Instant::now()));
                }
                // Out of file descriptors: the oldest dribbling connection gives one back,
                // and the loop goes on as soon as its thread has closed it.
                if matches!(e.raw_os_error(), Some(EMFILE | ENFILE)) {
                    let mut state = lock(&slots);
                    if state.evict_oldest() {
                        let threads = state.threads;
                        let wait =
                            slots.freed.wait_timeout_while(state, BACKOFF_MIN, |s| s.threads >= threads);
                        drop(wait.unwrap_or_else(PoisonError::into_inner));
                        continue;
                    }
                }
                std::thread::sleep(backoff);
                backoff = (backoff * 2).min(BACKOFF_MAX);
                continue;
            }
        };
        let accepted = Instant::now();
        let stream = Arc::new(stream);
        next_id += 1;
        let id = next_id;
        let mut state = slots.make_room();
        state.open.push(Conn { id, stream: Arc::clone(&stream), answering: false, evicted: false });
        state.threads += 1;
        drop(state);
        let guard = SlotGuard { slots: Arc::clone(&slots), id };
        let (site, hosts, log) = (Arc::clone(&site), Arc::clone(&hosts), log.clone());
        let spawned = std::thread::Builder::new().name("view-conn".into()).spawn(move || {
            let guard = guard;
            // Dropped before the guard: a freed slot has its descriptor closed.
            let stream = stream;
            if let Some(line) = handle(&stream, accepted, &site, &hosts, &guard) {
                // Never wait for stdout: a full queue drops the line.
                let _ = log.try_send(line);
            }
        });
        // A thread that cannot start drops its closure, whose guard frees the slot.
        if let Err(e) = spawned {
            eprintln!("cannot start a connection thread: {e}");
            std::thread::sleep(backoff);
        }
    }
}

/// `EMFILE` and `ENFILE`: the process's or the system's file descriptors are used up (the
/// same numbers on Linux, the BSDs and macOS).
const EMFILE: i32 = 24;
const ENFILE: i32 = 23;

/// The time left before `deadline`, if any.
fn left(deadline: Instant) -> Option<Duration> {
    deadline.checked_duration_since(Instant::now()).filter(|d| !d.is_zero())
}

/// Answers one connection; returns the log line (none for a connection that sent nothing or
/// was taken over).
fn handle(
    stream: &TcpStream,
    accepted: Instant,
    site: &Site,
    hosts: &[String],
    guard: &SlotGuard,
) -> Option<String> {
    let (line, response) = match read_head(stream, accepted + HEAD_DEADLINE) {
        Ok(Some(head)) => {
            let line = head.lines().next().unwrap_or("").to_owned();
            (line, respond(&head, site, hosts))
        }
        Ok(None) => return None,
        Err(response) => (String::from("(unreadable request)"), response),
    };
    if !guard.slots.start_answering(guard.id) {
        return None;
    }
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
    // The head and the body go out at once, not held back for the head's acknowledgement.
    let _ = stream.set_nodelay(true);
    let deadline = accepted + CONNECTION_DEADLINE;
    let sent =
        write_by(stream, head.as_bytes(), deadline).and_then(|()| write_by(stream, &response.body, deadline));
    let outcome = match sent {
        Ok(()) => String::new(),
        Err(e) if matches!(e.kind(), io::ErrorKind::TimedOut | io::ErrorKind::WouldBlock) => {
            format!(" (not read within {CONNECTION_DEADLINE:?}: closed)")
        }
        Err(_) => " (client left)".to_owned(),
    };
    Some(format!("{line} -> {} ({} bytes){outcome}", response.status, response.body.len()))
}

/// Writes `bytes` by `deadline` (each write waits only for the time left).
fn write_by(mut stream: &TcpStream, mut bytes: &[u8], deadline: Instant) -> io::Result<()> {
    while !bytes.is_empty() {
        let time = left(deadline).ok_or(io::ErrorKind::TimedOut)?;
        stream.set_write_timeout(Some(time))?;
        match stream.write(bytes) {
            Ok(0) => return Err(io::ErrorKind::WriteZero.into()),
            Ok(n) => bytes = &bytes[n..],
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

/// The request head up to its blank line, read by `deadline`; `None` if the client closed
/// (or timed out) without a byte.
fn read_head(
    mut stream: &TcpStream,
    deadline: Instant,
) -> std::result::Result<Option<String>, Response<'static>> {
    let mut head = Vec::with_capacity(1024);
    let mut chunk = [0u8; 2048];
    loop {
        let timed_out = |head: &[u8]| {
            if head.is_empty() {
                Ok(None)
            } else {
                Err(Response::text(408, format!("request head not sent within {HEAD_DEADLINE:?}")))
            }
        };
        let Some(time) = left(deadline) else { return timed_out(&head) };
        if stream.set_read_timeout(Some(time)).is_err() {
            return Ok(None);
        }
        match stream.read(&mut chunk) {
            Ok(0) if head.is_empty() => return Ok(None),
            Ok(0) => return Err(Response::text(400, "incomplete request head".into())),
            Ok(n) => head.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut) => {
                return timed_out(&head);
            }
            Err(e) => return Err(Response::text(400, format!("cannot read the request: {e}"))),
        }
        if let Some(end) = head_end(&head) {
            if end > MAX_HEAD {
                break;
            }
            head.truncate(end);
            return String::from_utf8(head)
                .map(Some)
                .map_err(|_| Response::text(400, "request head is not UTF-8".into()));
        }
        if head.len() > MAX_HEAD {
            break;
        }
    }
    Err(Response::text(431, format!("request head longer than {MAX_HEAD} bytes")))
}

/// The length of the head in `bytes` up to and with its blank line (`\r\n\r\n` or `\n\n`).
fn head_end(bytes: &[u8]) -> Option<usize> {
    let crlf = bytes.windows(4).position(|w| w == b"\r\n\r\n").map(|i| i + 4);
    let lf = bytes.windows(2).position(|w| w == b"\n\n").map(|i| i + 2);
    crlf.into_iter().chain(lf).min()
}

/// An HTTP response: status, content type, body.
#[derive(Debug, PartialEq)]
pub struct Response<'a> {
    /// Status code.
    pub status: u16,
    /// `Content-Type`.
    pub content_type: &'static str,
    /// The body.
    pub body: Cow<'a, [u8]>,
}

impl Response<'_> {
    fn text(status: u16, message: String) -> Response<'static> {
        Response {
            status,
            content_type: "text/plain; charset=utf-8",
            body: Cow::Owned(format!("{message}\n").into_bytes()),
        }
    }
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        421 => "Misdirected Request",
        431 => "Request Header Fields Too Large",
        _ => "Internal Server Error",
    }
}

/// The response to a request head: GET of one of `site`'s files (`/` is its index), with a
/// `Host` among `hosts`.
pub fn respond<'a>(head: &str, site: &'a Site, hosts: &[String]) -> Response<'a> {
    let mut lines = head.lines();
    let mut parts = lines.next().unwrap_or("").split(' ');
    let (Some(method), Some(target), Some(version)) = (parts.next(), parts.next(), parts.next()) else {
        return Response::text(400, "malformed request line".into());
    };
    if !version.starts_with("HTTP/1.") {
        return Response::text(400, format!("unsupported protocol {version}"));
    }
    let mut host_values =
        lines.filter_map(|l| l.split_once(':')).filter(|(name, _)| name.trim().eq_ignore_ascii_case("host"));
    let host = match (host_values.next(), host_values.next()) {
        (Some((_, value)), None) => value.trim(),
        (None, _) => return Response::text(400, "no Host header".into()),
        (Some(_), Some(_)) => return Response::text(400, "more than one Host header".into()),
    };
    if !hosts.iter().any(|h| h.eq_ignore_ascii_case(host)) {
        return Response::text(
            421,
            format!("Host {host} is not this server: it answers {} only", hosts.join(", ")),
        );
    }
    if method != "GET" {
        return Response::text(405, format!("{method} is not served here: GET only"));
    }
    let relative = match request_path(target) {
        Ok(relative) => relative,
        Err(message) => return Response::text(400, message),
    };
    let name =
        if relative.as_os_str().is_empty() { site.index.as_str() } else { relative.to_str().unwrap_or("") };
    match site.files.get(name) {
        Some(body) => Response { status: 200, content_type: content_type(name), body: Cow::Borrowed(body) },
        None => {
            let names: Vec<&str> = site.files.keys().map(String::as_str).collect();
            Response::text(404, format!("{name} is not served here: only {}", names.join(", ")))
        }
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

fn content_type(name: &str) -> &'static str {
    match name.rsplit_once('.').map(|(_, ext)| ext) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use std::net::{Ipv4Addr, SocketAddr};

    use super::*;

    #[test]
    fn request_paths_stay_plain() {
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

    fn site() -> Site {
        Site::new(
            [("index.html".to_owned(), b"<p>hi</p>".to_vec()), ("tiny.wsb".to_owned(), b"WSLB".to_vec())],
            "index.html",
        )
    }

    #[test]
    fn only_get_of_the_sites_files_is_answered() {
        let site = site();
        let hosts = allowed_hosts(SocketAddr::from((Ipv4Addr::LOCALHOST, 8000)));
        let get = |target: &str| {
            respond(&format!("GET {target} HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n"), &site, &hosts).status
        };
        let ok = respond("GET / HTTP/1.1\r\nHost: localhost:8000\r\n\r\n", &site, &hosts);
        assert_eq!(
            (ok.status, ok.content_type, &ok.body[..]),
            (200, "text/html; charset=utf-8", &b"<p>hi</p>"[..])
        );
        assert_eq!(get("/index.html?blob=x"), 200);
        assert_eq!(get("/tiny.wsb"), 200);
        for missing in ["/config.env", "/missing.wsb", "/sub/tiny.wsb", "/INDEX.HTML"] {
            assert_eq!(get(missing), 404, "{missing}");
        }
        assert_eq!(get("/../secret.txt"), 400);
        let host = "Host: 127.0.0.1:8000\r\n\r\n";
        assert_eq!(respond(&format!("POST / HTTP/1.1\r\n{host}"), &site, &hosts).status, 405);
        assert_eq!(respond(&format!("HEAD / HTTP/1.1\r\n{host}"), &site, &hosts).status, 405);
        assert_eq!(respond(&format!("GET /\r\n{host}"), &site, &hosts).status, 400);
        assert_eq!(respond(&format!("GET / SPDY/3\r\n{host}"), &site, &hosts).status, 400);
    }

    #[test]
    fn a_host_that_is_not_a_listening_address_is_misdirected() {
        let site = site();
        let hosts = allowed_hosts(SocketAddr::from((Ipv4Addr::LOCALHOST, 8000)));
        let status =
            |headers: &str| respond(&format!("GET / HTTP/1.1\r\n{headers}\r\n"), &site, &hosts).status;
        for good in ["127.0.0.1:8000", "localhost:8000", "LocalHost:8000", "[::1]:8000"] {
            assert_eq!(status(&format!("Host: {good}\r\n")), 200, "{good}");
            assert_eq!(status(&format!("host:{good} \r\n")), 200, "{good}");
        }
        for bad in ["rebind.example", "rebind.example:8000", "127.0.0.1", "127.0.0.1:8001", "localhost", ""] {
            assert_eq!(status(&format!("Host: {bad}\r\n")), 421, "{bad}");
        }
        assert_eq!(status(""), 400);
        assert_eq!(status("Host: 127.0.0.1:8000\r\nHost: rebind.example\r\n"), 400);
        let on_80 = allowed_hosts(SocketAddr::from((Ipv4Addr::LOCALHOST, 80)));
        assert!(on_80.contains(&"localhost".to_owned()) && on_80.contains(&"127.0.0.1:80".to_owned()));
    }

    #[test]
    fn a_head_ends_at_its_blank_line() {
        assert_eq!(head_end(b"GET / HTTP/1.1\r\nHost: x\r\n\r\nbody"), Some(27));
        assert_eq!(head_end(b"GET / HTTP/1.0\n\n"), Some(16));
        assert_eq!(head_end(b"GET / HTTP/1.1\r\nHost: x\r\n"), None);
    }
}
