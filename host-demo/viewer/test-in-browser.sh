#!/usr/bin/env bash
# Tests the browser viewer in a real browser, Debian's headless Chromium:
#   (a) the heights the wasm core computes in the page at DIGEST_CLOCKS hash to the golden
#       digests (both from waveslice_goldens, tests/goldens), for the surge, ripple and whirlpool
#       fixtures (the page's ?selftest=1, read back with --dump-dom);
#   (b) a screenshot of a real blob (the 128 x 128, K = 256 surge of surging-128.toml, simulated
#       and baked here) is not blank: many colours and luminance variance (png_stats.py);
#   (c) frames per second of that blob and the time from opening the page to its first frame,
#       printed by the page (?bench=N) and here;
#   and a file that is not a blob (the page's own viewer.js) shows the core's parse error in the
#   page, the page opened from a file (file://) loads its module, and the server refuses what it
#   must (a file it did not write, a Host that is not its address).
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

step "(b) a screenshot of the 128 x 128 surge playing"
shot="${url}?blob=surge128.wsb&tau=6"
browse --virtual-time-budget=20000 --window-size=640,392 --screenshot="$out/surface.png" "$shot&shot=1" >/dev/null
stats="$(python3 "$here/png_stats.py" "$out/surface.png" --min-colours 1000 --min-stddev 4)" ||
  { echo "$stats" >&2; fail "the surface screenshot is blank"; }
echo "$stats"
# The check can fail: the page without a blob shows a blank canvas, which it must refuse.
browse --virtual-time-budget=20000 --window-size=640,392 --screenshot="$out/blank.png" "${url}?shot=1" >/dev/null
if blank="$(python3 "$here/png_stats.py" "$out/blank.png" --min-colours 1000 --min-stddev 4)"; then
  fail "png_stats.py passes a blank canvas: $blank"
fi
echo "control: $(head -1 <<<"$blank") (refused, as it must be)"
browse --virtual-time-budget=20000 --window-size=1200,720 --screenshot="$out/viewer.png" "$shot" >/dev/null
summary+=("screenshot: $stats (the whole page: $out/viewer.png)")

step "(c) frames per second and time to the first frame (real time, no virtual clock)"
log="$out/bench.log"
profile_dir="$(mktemp -d)"
setsid timeout 120 "$chromium" "${flags[@]}" --user-data-dir="$profile_dir" --enable-logging=stderr --v=0 \
  "${url}?blob=surge128.wsb&bench=300" 2>"$log" &
groups+=($!)
for _ in $(seq 1 1200); do
  grep -q '"WAVESLICE state=\(done\|error\)"' "$log" && break
  sleep 0.1
done
kill -- "-${groups[-1]}" 2>/dev/null || true
# Chromium's processes may still write into the profile while they exit: wait for them
# before removing it, and retry the removal (a leftover temporary profile is not a failure).
wait "${groups[-1]}" 2>/dev/null || true
for _ in 1 2 3 4 5; do rm -rf "$profile_dir" 2>/dev/null && break; sleep 0.2; done
value() { grep -o "\"WAVESLICE $1=[^\"]*\"" "$log" | tail -1 | sed -E "s/^\"WAVESLICE $1=(.*)\"$/\1/"; }
[ "$(value state)" = done ] || fail "the bench did not finish: state '$(value state)' $(value error)"
first="$(value first_frame_ms)"
script="$(value script_ms)"
own="$(awk -v f="$first" -v s="$script" 'BEGIN { printf "%.1f", f - s }')"
line="128 x 128, K = 256 surge: $(value bench_fps) frames/s drawn back to back over $(value bench_frames) frames \
(core $(value core_ms) ms + shading and canvas $(value draw_ms) ms per frame); $(value shown_fps) frames/s shown \
by requestAnimationFrame over $(value shown_ms) ms; first frame $first ms after opening the page, $own ms of \
them the page's own (its script started at $script ms; the module took $(value wasm_ms) ms, fetching and \
loading the blob $(value blob_ms) ms)"
echo "$line"
summary+=("$line")
awk -v fps="$(value bench_fps)" -v min="$min_fps" 'BEGIN { exit !(fps + 0 >= min + 0) }' ||
  fail "$(value bench_fps) frames/s is below the interactive floor of $min_fps (VIEWER_MIN_FPS)"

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
