#!/usr/bin/env bash
# Tests the browser viewer in a real browser, Debian's headless Chromium:
#   (a) the heights the wasm core computes in the page at DIGEST_CLOCKS hash to the golden
#       digests (both from waveslice_goldens, tests/goldens), for the surge, ripple and whirlpool
#       fixtures (the page's ?selftest=1, read back with --dump-dom);
#   (b) screenshots of a real blob (the 128 x 128, K = 256 surge of surging-128.toml, simulated
#       and baked here) in the 2D and the 3D (WebGL2, software GL) views are not blank: many
#       colours and luminance variance (png_stats.py); the 3D one differs from the 2D one and
#       from another orbit of the camera, and is nearly the host renderer's picture of the same
#       clock (`waveslice render`, Camera::paper_view);
#   (c) frames per second of that blob in both views and the time from opening the page to its
#       first frame, printed by the page (?bench=N) and here;
#   (d) the scripted disturbance sequence of tests/goldens replayed by the wasm core in the page
#       (?replay=1) has the digest GOLDEN_DISTURBANCE; a layer whose Courant number exceeds 1
#       (?ticks=2) shows the core's message;
#   (e) a click on the water (a real pointer event through the DevTools protocol, click_test.py)
#       changes the drawn heights near the clicked cell and not far from it, in the 3D view (the
#       camera's ray through the pixel, checked against the frame's projection) and the 2D view
#       (the pixel's cell), at clock 0.3 (calm water); after 20 of the layer's ticks the ring has travelled c·t within
#       50 %, and the 3D screenshot (ring-3d.png) differs from the calmed one at the same clock;
#   and a file that is not a blob (the page's own viewer.js) shows the core's parse error in the page, a browser without
#   WebGL2 (--disable-webgl2) shows a notice and the 2D view, the page opened from a file
#   (file://) loads its module, and the server refuses what it must (a file it did not write,
#   a Host that is not its address).
# The page is served by `waveslice view`. Needs chromium and python3; builds the module with
# build-wasm.sh and the waveslice binary with the `test` profile (what `cargo test --workspace`
# already built; VIEWER_TEST_PROFILE=dev or release to choose another). Results, screenshots and
# logs go to $VIEWER_TEST_OUT (default: target/viewer-test).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target_dir="${CARGO_TARGET_DIR:-$root/target}"
out="${VIEWER_TEST_OUT:-$target_dir/viewer-test}"
profile="${VIEWER_TEST_PROFILE:-test}"
min_fps="${VIEWER_MIN_FPS:-20}"
# The 3D view in software GL (SwiftShader) on the shared 2-core build machine drew 4 to 13
# frames/s, with the load's spread: this floor only catches a path that stopped drawing.
min_fps_3d="${VIEWER_MIN_FPS_3D:-1}"
started=$SECONDS

step() { printf '\n==> [%3d s] %s\n' "$((SECONDS - started))" "$*"; }
fail() { printf 'VIEWER TEST FAILED: %s\n' "$*" >&2; exit 1; }

chromium="${CHROMIUM:-$(command -v chromium || true)}"
[ -n "$chromium" ] || fail "chromium is not installed (Debian: apt-get install -y chromium)"
command -v python3 >/dev/null || fail "python3 is needed to decode the screenshot (apt-get install -y python3)"
"$chromium" --version 2>/dev/null | grep -v '^\s*$' | tail -1 || true

step "the WebAssembly module (build-wasm.sh)"
"$here/build-wasm.sh"

step "the waveslice binary and the goldens ($profile profile)"
(cd "$root" && cargo build --profile "$profile" -p waveslice --bin waveslice -p waveslice-goldens --bin goldens)
case "$profile" in dev | test) bin_dir="$target_dir/debug" ;; *) bin_dir="$target_dir/$profile" ;; esac
bin="$bin_dir/waveslice"
[ -x "$bin" ] || fail "no binary at $bin"
goldens="$("$bin_dir/goldens")" || fail "cannot run $bin_dir/goldens"

rm -rf "$out"
mkdir -p "$out"
site="$out/site"
groups=()
cleanup() {
  for pid in "${groups[@]}"; do kill -- "-$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

step "bake the 128 x 128, K = 256 surge (surging-128.toml)"
surge="$out/surge128.wsb"
"$bin" bake "$here/surging-128.toml" -o "$surge" 2>"$out/bake.log" | tail -1

step "serve the page with waveslice view"
# Every blob the page opens is given to view: it serves only the files it wrote.
setsid "$bin" view "$root/tests/fixtures/tiny.wsb" "$root/tests/fixtures/tiny-ripple.wsb" \
  "$root/tests/fixtures/tiny-whirlpool.wsb" "$surge" --port 0 --out "$site" >"$out/server.log" 2>&1 &
groups+=($!)
url=""
for _ in $(seq 1 100); do
  url="$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$out/server.log" | head -1 || true)"
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { cat "$out/server.log" >&2; fail "waveslice view did not start serving"; }
echo "serving $site at $url"

flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
  --disable-component-update --disable-sync)
# One headless run to completion (--dump-dom or --screenshot), with a fresh profile.
browse() {
  local profile_dir
  profile_dir="$(mktemp -d)"
  timeout 90 "$chromium" "${flags[@]}" --user-data-dir="$profile_dir" "$@" 2>>"$out/chromium.log"
  for _ in 1 2 3 4 5; do rm -rf "$profile_dir" 2>/dev/null && break; sleep 0.2; done
}
# The value of KEY in the page's <pre id="report"> of a dumped DOM on stdin.
report() {
  sed -n '/<pre id="report"/,/<\/pre>/p' | sed -e 's/<[^>]*>//g' | grep "^$1=" | tail -1 | cut -d= -f2-
}
# The value of NAME in the goldens binary's `NAME=value` lines.
golden() {
  sed -n "s/^$1=//p" <<<"$goldens"
}

step "(a) digests of the heights the page read from the wasm core"
clocks="$(golden DIGEST_CLOCKS)"
[[ "$clocks" =~ ^[0-9]+(,[0-9]+)+$ ]] || fail "the goldens binary printed no DIGEST_CLOCKS (got '$clocks')"
summary=()
for pair in tiny.wsb:GOLDEN_HEIGHTS tiny-ripple.wsb:GOLDEN_RIPPLE tiny-whirlpool.wsb:GOLDEN_WHIRLPOOL; do
  name="${pair%%:*}"
  const="${pair##*:}"
  want="$(golden "$const")"
  [[ "$want" =~ ^0x[0-9a-f]{16}$ ]] || fail "the goldens binary printed no $const (got '$want')"
  dom="$(browse --virtual-time-budget=20000 --dump-dom "${url}?blob=$name&selftest=1&clocks=$clocks")"
  got="$(report digest <<<"$dom")"
  if [ "$got" != "$want" ]; then
    report error <<<"$dom" >&2 || true
    fail "$name: the page's digest '$got' differs from $const = $want"
  fi
  line="digest $name in Chromium: $got = $const (tests/goldens)"
  echo "$line"
  summary+=("$line")
done

step "(d) the scripted disturbance sequence replayed by the wasm core"
want="$(golden GOLDEN_DISTURBANCE)"
[[ "$want" =~ ^0x[0-9a-f]{16}$ ]] || fail "the goldens binary printed no GOLDEN_DISTURBANCE (got '$want')"
dom="$(browse --virtual-time-budget=20000 --dump-dom "${url}?blob=tiny.wsb&replay=1")"
got="$(report disturbance_digest <<<"$dom")"
if [ "$got" != "$want" ]; then
  report error <<<"$dom" >&2 || true
  fail "tiny.wsb: the page's disturbance digest '$got' differs from GOLDEN_DISTURBANCE = $want"
fi
line="disturbance replay tiny.wsb in Chromium: $got = GOLDEN_DISTURBANCE (tests/goldens)"
echo "$line"
summary+=("$line")
dom="$(browse --virtual-time-budget=20000 --dump-dom "${url}?blob=surge128.wsb&ticks=2")"
notice="$(grep -o '<div id="notice" role="status" class="shown">[^<]*' <<<"$dom" | sed 's/.*class="shown">//' || true)"
[[ "$notice" == "disturbance layer: Courant number c*dt*sqrt(1/dx^2 + 1/dz^2) = "*" exceeds its bound 1 "* ]] ||
  fail "a layer of 2 ticks per second shows the notice '$notice'"
[ "$(report state <<<"$dom")" = ready ] && [ "$(report disturb <<<"$dom")" = off ] ||
  fail "with a refused layer the page's state is '$(report state <<<"$dom")', disturb '$(report disturb <<<"$dom")'"
summary+=("refused layer (2 ticks/s): the page shows \"$notice\" and plays undisturbed")

# A served file that is not a blob, longer than a header (so that the core's first complaint is
# the magic, not the length): the page's own script.
step "a file that is not a blob (viewer.js): the page shows the core's parse error"
dom="$(browse --virtual-time-budget=20000 --dump-dom "${url}?blob=viewer.js")"
shown="$(grep -o '<div id="error" role="alert" class="shown">[^<]*' <<<"$dom" | sed 's/.*class="shown">//' || true)"
cli="$("$bin" inspect "$site/viewer.js" 2>&1 || true)"
core="${cli##*is not a valid blob: }"
[ "$(report state <<<"$dom")" = error ] || fail "the page's state is not 'error' for viewer.js"
[ "$shown" = "viewer.js: $core" ] ||
  fail "the page shows '$shown'; expected the core's message '$core' (as waveslice inspect prints it)"
browse --virtual-time-budget=20000 --window-size=1200,400 --screenshot="$out/not-a-blob.png" \
  "${url}?blob=viewer.js" >/dev/null
line="not a blob: the page shows \"$shown\""
echo "$line (screenshot $out/not-a-blob.png)"
summary+=("$line")

step "(b) screenshots of the 128 x 128 surge: the 2D view, the 3D view, another orbit"
shot="${url}?blob=surge128.wsb&tau=6"
browse --virtual-time-budget=20000 --window-size=640,392 --screenshot="$out/surface.png" "$shot&shot=1&view=2d" >/dev/null
stats="$(python3 "$here/png_stats.py" "$out/surface.png" --min-colours 1000 --min-stddev 4)" ||
  { echo "$stats" >&2; fail "the 2D surface screenshot is blank"; }
echo "$stats"
summary+=("2D screenshot: $stats")
dom="$(browse --virtual-time-budget=20000 --dump-dom "$shot&shot=1")"
[ "$(report view <<<"$dom")" = 3d ] ||
  fail "the page did not open in the 3D view: view '$(report view <<<"$dom")', webgl2 '$(report webgl2 <<<"$dom")' $(report notice <<<"$dom")"
echo "WebGL2: $(report webgl2 <<<"$dom")"
browse --virtual-time-budget=20000 --window-size=640,360 --screenshot="$out/scene.png" "$shot&shot=1" >/dev/null
stats="$(python3 "$here/png_stats.py" "$out/scene.png" --min-colours 1000 --min-stddev 4 \
  --differs-from "$out/surface.png" --min-difference 20)" ||
  { echo "$stats" >&2; fail "the 3D screenshot is blank or nearly the 2D one"; }
echo "$stats"
summary+=("3D screenshot: $(tr '\n' ' ' <<<"$stats")")
# The orbit camera: the eye low beside the tank's long side, farther away.
browse --virtual-time-budget=20000 --window-size=640,360 --screenshot="$out/scene-orbit.png" \
  "$shot&shot=1&orbit=100,6,2.5" >/dev/null
stats="$(python3 "$here/png_stats.py" "$out/scene-orbit.png" --min-colours 1000 --min-stddev 4 \
  --differs-from "$out/scene.png" --min-difference 10)" ||
  { echo "$stats" >&2; fail "the 3D view from another orbit is blank or the same picture"; }
echo "$stats"
# The host renderer's picture of the clock a third of the way through (waveslice render's
# frame 1 of 3, clock (S - 1) / A / 3), no splash points there: the 3D view at that clock
# must be nearly the same picture.
"$bin" render "$surge" -o "$out/host-render" --frames 3 >/dev/null 2>>"$out/bake.log" ||
  fail "waveslice render failed on $surge"
third="$("$bin" inspect "$surge" | awk '/frames +S = /{s=$4} /sampling/{for(i=1;i<=NF;i++) if($i=="A") a=$(i+2)} END {printf "%.10f", (s-1)/a/3}')"
browse --virtual-time-budget=20000 --window-size=640,360 --screenshot="$out/scene-host-clock.png" \
  "${url}?blob=surge128.wsb&tau=$third&pause=1&shot=1" >/dev/null
stats="$(python3 "$here/png_stats.py" "$out/scene-host-clock.png" --differs-from "$out/host-render/frame_0001.png" \
  --max-difference 6)" ||
  { echo "$stats" >&2; fail "the 3D view at clock $third is not the host renderer's picture"; }
echo "$stats"
summary+=("3D view against waveslice render at clock $third: $(tail -1 <<<"$stats" | sed 's/.*: //')")
# The check can fail: the page without a blob shows a blank canvas, which it must refuse.
for view in 3d 2d; do
  size=640,392
  [ "$view" = 3d ] && size=640,360
  browse --virtual-time-budget=20000 --window-size=$size --screenshot="$out/blank-$view.png" "${url}?shot=1&view=$view" >/dev/null
  if blank="$(python3 "$here/png_stats.py" "$out/blank-$view.png" --min-colours 1000 --min-stddev 4)"; then
    fail "png_stats.py passes a blank canvas: $blank"
  fi
  echo "control: $(head -1 <<<"$blank") (refused, as it must be)"
done
browse --virtual-time-budget=20000 --window-size=1200,720 --screenshot="$out/viewer.png" "$shot" >/dev/null
browse --virtual-time-budget=20000 --window-size=1200,720 --screenshot="$out/viewer-2d.png" "$shot&view=2d" >/dev/null
summary+=("the whole page: $out/viewer.png (3D), $out/viewer-2d.png (2D)")

step "the orbit camera follows real input: a mouse drag and the wheel (DevTools protocol)"
orbit_log="$(python3 - "$chromium" "${url}?blob=surge128.wsb&tau=6&pause=1" "$out" "${flags[@]}" 2>&1 <<'EOF'
# Drags and wheels over the page's 3D canvas through the Chrome DevTools protocol (real input
# events: pointer capture and all), saving a screenshot of the canvas before, after the drag and
# after the wheel, and printing the page's reported camera each time. Standard library only: a
# minimal WebSocket client (RFC 6455, client frames masked, one message at a time).
#     python3 - CHROMIUM URL OUT_DIR [chromium flags...]
import base64, json, os, re, socket, struct, subprocess, sys, tempfile, threading, time, urllib.request

chromium, url, out, flags = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
profile = tempfile.mkdtemp()
browser = subprocess.Popen([chromium, *flags, f"--user-data-dir={profile}", "--remote-debugging-port=0",
                            "--window-size=800,600", "about:blank"],
                           stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True, start_new_session=True)
try:
    port = None
    deadline = time.time() + 60
    while port is None and time.time() < deadline:
        line = browser.stderr.readline()
        found = re.search(r"DevTools listening on ws://127\.0\.0\.1:(\d+)/", line)
        port = found and int(found.group(1))
    if port is None:
        sys.exit("chromium printed no DevTools address")
    # Keep reading Chromium's log, or a full pipe would stall it.
    threading.Thread(target=lambda: [None for _ in browser.stderr], daemon=True).start()
    targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
    page = next(t for t in targets if t["type"] == "page")
    path = page["webSocketDebuggerUrl"].split(str(port), 1)[1]
    sock = socket.create_connection(("127.0.0.1", port), timeout=60)
    key = base64.b64encode(os.urandom(16)).decode()
    sock.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                 f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode())
    reply = b""
    while b"\r\n\r\n" not in reply:
        reply += sock.recv(1)
    if b" 101 " not in reply.split(b"\r\n", 1)[0]:
        sys.exit(f"no WebSocket upgrade: {reply[:80]!r}")

    def read(n):
        data = b""
        while len(data) < n:
            chunk = sock.recv(n - len(data))
            if not chunk:
                sys.exit("DevTools closed the connection")
            data += chunk
        return data

    def receive():
        message = b""
        while True:
            head, size = read(2)
            size &= 0x7F
            if size == 126:
                size = struct.unpack(">H", read(2))[0]
            elif size == 127:
                size = struct.unpack(">Q", read(8))[0]
            message += read(size)
            if head & 0x80:
                return json.loads(message)

    ids = iter(range(1, 1 << 30))

    def call(method, **params):
        ident = next(ids)
        body = json.dumps({"id": ident, "method": method, "params": params}).encode()
        mask = os.urandom(4)
        size = len(body)
        header = bytes([0x81]) + (bytes([0x80 | size]) if size < 126 else
                                   bytes([0x80 | 126]) + struct.pack(">H", size) if size < 65536 else
                                   bytes([0x80 | 127]) + struct.pack(">Q", size))
        sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(body)))
        while True:
            answer = receive()
            if answer.get("id") == ident:
                if "error" in answer:
                    sys.exit(f"{method}: {answer['error']}")
                return answer["result"]

    def evaluate(expression):
        return call("Runtime.evaluate", expression=expression, returnByValue=True)["result"].get("value")

    def wait_for(expression, what):
        deadline = time.time() + 60
        while not evaluate(expression):
            if time.time() > deadline:
                sys.exit(f"timed out waiting for {what}")
            time.sleep(0.2)

    def camera():
        return evaluate("(document.getElementById('report').textContent.match(/^camera=(.*)$/m) || [])[1]")

    def shot(name, clip):
        data = call("Page.captureScreenshot", format="png", clip={**clip, "scale": 1})["data"]
        with open(os.path.join(out, name), "wb") as f:
            f.write(base64.b64decode(data))

    call("Page.navigate", url=url)
    wait_for("document.body && ['ready', 'error'].includes(document.body.dataset.state)", "the page")
    if evaluate("document.body.dataset.state") != "ready":
        sys.exit("the page failed: " + str(evaluate("document.getElementById('error').textContent")))
    rect = evaluate("(() => { const r = document.getElementById('scene').getBoundingClientRect();"
                    " return {x: r.x, y: r.y, width: r.width, height: r.height}; })()")
    x, y = rect["x"] + rect["width"] / 2, rect["y"] + rect["height"] / 2
    time.sleep(0.5)
    print(f"camera before: {camera()}")
    shot("orbit-before.png", rect)
    mouse = lambda kind, px, py, **extra: call("Input.dispatchMouseEvent", type=kind, x=px, y=py, **extra)
    mouse("mousePressed", x, y, button="left", buttons=1, clickCount=1)
    for step in range(1, 11):
        mouse("mouseMoved", x + 12 * step, y + 6 * step, button="left", buttons=1)
    mouse("mouseReleased", x + 120, y + 60, button="left", buttons=0, clickCount=1)
    time.sleep(1.0)
    print(f"camera after dragging 120 px right and 60 px down: {camera()}")
    shot("orbit-dragged.png", rect)
    mouse("mouseWheel", x, y, deltaX=0, deltaY=500)
    time.sleep(1.0)
    print(f"camera after the wheel (deltaY 500): {camera()}")
    shot("orbit-zoomed.png", rect)
finally:
    os.killpg(browser.pid, 15)
    browser.wait()
    subprocess.run(["rm", "-rf", profile])
EOF
)" || { echo "$orbit_log" >&2; fail "driving the 3D view with the mouse failed"; }
echo "$orbit_log"
camera_at() { grep "^camera $1" <<<"$orbit_log" | sed 's/.*: //'; }
# The paper's view, then 120 px right turns the bearing by -36 degrees and 60 px down raises the
# eye by 18, then the wheel backs away.
[[ "$(camera_at before)" == 40.0,12.0,* ]] || fail "the 3D view did not start at the paper's view: $(camera_at before)"
[[ "$(camera_at after\ dragging)" == 4.0,30.0,* ]] || fail "the drag moved the camera to $(camera_at after\ dragging)"
awk -v a="$(camera_at after\ dragging | cut -d, -f3)" -v b="$(camera_at after\ the | cut -d, -f3)" 'BEGIN { exit !(b > a * 1.2) }' ||
  fail "the wheel did not zoom out: $(camera_at after\ dragging) then $(camera_at after\ the)"
for pair in orbit-before:orbit-dragged orbit-dragged:orbit-zoomed; do
  stats="$(python3 "$here/png_stats.py" "$out/${pair#*:}.png" --min-colours 1000 --min-stddev 4 \
    --differs-from "$out/${pair%%:*}.png" --min-difference 10)" ||
    { echo "$stats" >&2; fail "${pair#*:}.png is blank or the same picture as ${pair%%:*}.png"; }
done
summary+=("orbit camera: a drag took it from $(camera_at before) to $(camera_at after\ dragging), the wheel to $(camera_at after\ the) (bearing, elevation in degrees, distance in m)")

step "(e) a click on the water disturbs it there (DevTools protocol, click_test.py)"
click_log="$(python3 "$here/click_test.py" "$chromium" "${url}?blob=surge128.wsb&tau=0.3&pause=1" "$out" "${flags[@]}" 2>&1)" ||
  { echo "$click_log" >&2; fail "clicking the water failed"; }
echo "$click_log"
stats="$(python3 "$here/png_stats.py" "$out/ring-3d.png" --min-colours 1000 --min-stddev 4 \
  --differs-from "$out/ring-3d-calm.png" --min-difference 0.5)" ||
  { echo "$stats" >&2; fail "the 3D view after the click shows no ring: ring-3d.png is nearly ring-3d-calm.png"; }
echo "$stats"
summary+=("click: $(grep -o '3d_reprojection_px=[^ ]*' <<<"$click_log"), $(grep -o '3d_far_changed_cells=.*' <<<"$click_log"), \
$(grep -o '2d_hit_cells=.*' <<<"$click_log"); $(grep -o 'ring_radius_m=.*' <<<"$click_log"); ring-3d.png against ring-3d-calm.png: $(tail -1 <<<"$stats" | sed 's/.*: //')")

step "WebGL2 missing (--disable-webgl2): a visible notice, and the 2D view"
dom="$(browse --disable-webgl2 --virtual-time-budget=20000 --dump-dom "$shot")"
notice="$(grep -o '<div id="notice" role="status" class="shown">[^<]*' <<<"$dom" | sed 's/.*class="shown">//' || true)"
[ "$(report view <<<"$dom")" = 2d ] && [ "$(report webgl2 <<<"$dom")" = missing ] ||
  fail "without WebGL2 the page reports view '$(report view <<<"$dom")', webgl2 '$(report webgl2 <<<"$dom")'"
[ "$(report state <<<"$dom")" = ready ] || fail "without WebGL2 the page's state is '$(report state <<<"$dom")'"
[[ "$notice" == "WebGL2 is not available"*"showing the 2D top-down view." ]] ||
  fail "without WebGL2 the page shows the notice '$notice'"
browse --disable-webgl2 --virtual-time-budget=20000 --window-size=1200,720 --screenshot="$out/no-webgl2.png" "$shot" >/dev/null
browse --disable-webgl2 --virtual-time-budget=20000 --window-size=640,392 --screenshot="$out/no-webgl2-surface.png" \
  "$shot&shot=1" >/dev/null
stats="$(python3 "$here/png_stats.py" "$out/no-webgl2-surface.png" --min-colours 1000 --min-stddev 4)" ||
  { echo "$stats" >&2; fail "without WebGL2 the 2D view is blank"; }
line="no WebGL2: the page shows \"$notice\" and draws the 2D view ($(sed 's/.*: //' <<<"$stats"))"
echo "$line (screenshot $out/no-webgl2.png)"
summary+=("$line")

step "(c) frames per second and time to the first frame (real time, no virtual clock)"
# Runs the page with QUERY in real time until it reports state=done; the values it logged are
# then read with value KEY.
log=""
bench_page() {
  log="$out/bench-$1.log"
  local profile_dir
  profile_dir="$(mktemp -d)"
  setsid timeout 180 "$chromium" "${flags[@]}" --user-data-dir="$profile_dir" --enable-logging=stderr --v=0 \
    "${url}?$2" 2>"$log" &
  groups+=($!)
  for _ in $(seq 1 1700); do
    grep -q '"WAVESLICE state=\(done\|error\)"' "$log" && break
    sleep 0.1
  done
  kill -- "-${groups[-1]}" 2>/dev/null || true
  # Chromium's processes may still write into the profile while they exit: wait for them
  # before removing it, and retry the removal (a leftover temporary profile is not a failure).
  wait "${groups[-1]}" 2>/dev/null || true
  for _ in 1 2 3 4 5; do rm -rf "$profile_dir" 2>/dev/null && break; sleep 0.2; done
  [ "$(value state)" = done ] || fail "the $1 bench did not finish: state '$(value state)' $(value error)"
  [ "$(value bench_view)" = "$1" ] || fail "the $1 bench ran in the '$(value bench_view)' view"
}
value() { grep -o "\"WAVESLICE $1=[^\"]*\"" "$log" | tail -1 | sed -E "s/^\"WAVESLICE $1=(.*)\"$/\1/"; }
for view in 3d 2d; do
  if [ "$view" = 3d ]; then
    bench_page 3d "blob=surge128.wsb&bench=100"
    what="3D view (WebGL2: $(value webgl2))"
    work="upload, WebGL and waiting for the GPU"
    floor="$min_fps_3d"
  else
    bench_page 2d "blob=surge128.wsb&bench=300&view=2d"
    what="2D view"
    work="shading and canvas"
    floor="$min_fps"
  fi
  first="$(value first_frame_ms)"
  script="$(value script_ms)"
  own="$(awk -v f="$first" -v s="$script" 'BEGIN { printf "%.1f", f - s }')"
  setup=""
  [ "$view" = 3d ] && setup=", WebGL2 setup $(value gl_setup_ms) ms"
  line="128 x 128, K = 256 surge, $what: $(value bench_fps) frames/s drawn back to back over $(value bench_frames) frames \
(core $(value core_ms) ms + $work $(value draw_ms) ms per frame); $(value shown_fps) frames/s shown \
by requestAnimationFrame over $(value shown_ms) ms; first frame $first ms after opening the page, $own ms of \
them the page's own (its script started at $script ms; the module took $(value wasm_ms) ms, fetching and \
loading the blob $(value blob_ms) ms$setup)"
  echo "$line"
  summary+=("$line")
  awk -v fps="$(value bench_fps)" -v min="$floor" 'BEGIN { exit !(fps + 0 >= min + 0) }' ||
    fail "$(value bench_fps) frames/s in the $view view is below its floor of $floor (VIEWER_MIN_FPS, VIEWER_MIN_FPS_3D)"
done

step "the page opened from a file loads its module from waveslice_viewer.wasm.js"
dom="$(browse --virtual-time-budget=20000 --dump-dom "file://$site/index.html")"
[ "$(report state <<<"$dom")" = idle ] || fail "file://$site/index.html: state '$(report state <<<"$dom")' $(report error <<<"$dom")"
summary+=("file://: the page loads its module and waits for a blob")

step "the server answers GET of the files it wrote only, for its own address only"
# The status of REQUEST sent to URL's address with Host: HOST (default: that address).
code() { python3 - "$@" <<'EOF'
import socket, sys
address = sys.argv[1].split("//")[1].strip("/")
host, port = address.split(":")
s = socket.create_connection((host, int(port)), timeout=10)
s.sendall(sys.argv[2].encode() + b"\r\nHost: " + (sys.argv[3] if len(sys.argv) > 3 else address).encode() + b"\r\n\r\n")
print(s.recv(64).split(b" ")[1].decode())
EOF
}
echo "API_KEY=x" >"$site/config.env"
for case in "GET / HTTP/1.1:200" "GET /tiny.wsb HTTP/1.1:200" "GET /missing.wsb HTTP/1.1:404" \
  "GET /config.env HTTP/1.1:404" "GET /../server.log HTTP/1.1:400" "GET /%2e%2e/server.log HTTP/1.1:400" \
  "POST / HTTP/1.1:405"; do
  got="$(code "$url" "${case%:*}")"
  [ "$got" = "${case##*:}" ] || fail "'${case%:*}' answered $got, expected ${case##*:}"
done
got="$(code "$url" "GET /tiny.wsb HTTP/1.1" rebind.example)"
[ "$got" = 421 ] || fail "a request with Host: rebind.example answered $got, expected 421"
summary+=("server: its files 200, missing and planted (config.env) 404, .. 400, POST 405, Host rebind.example 421")

printf '\n==> summary (%s s)\n' "$((SECONDS - started))"
printf '%s\n' "${summary[@]}" | tee "$out/summary.txt"
