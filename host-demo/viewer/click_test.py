#!/usr/bin/env python3
"""Clicks the viewer's water through the Chrome DevTools protocol (real input events) and checks
that the drawn heights change near the clicked cell and nowhere far from it, in the 3D view (a
ray from the camera through the pixel) and the 2D view (the pixel's cell); then lets the clock
run a number of the layer's ticks and saves a screenshot of the ring (and of the same clock
with the layer calmed), measuring how far the ring has travelled. Prints `key=value` lines;
exits 1 with a message on a failed check. Standard library only (a minimal WebSocket client,
RFC 6455: client frames masked, one message at a time).

    python3 click_test.py CHROMIUM URL OUT_DIR [chromium flags...]

URL is the page with a blob and a paused clock (…?blob=surge128.wsb&tau=0.3&pause=1: the water
still calm, so that the ring stands out in the screenshot).
"""
import base64, json, math, os, re, socket, struct, subprocess, sys, tempfile, threading, time, urllib.request

chromium, url, out, flags = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
# The layer's ticks the clock runs after the 3D click: to the ring's screenshot (a ring a few
# times the bump's radius), and to the ring's measured radius (clear of the bump).
SHOT_TICKS = 8
RING_TICKS = 20


def fail(message):
    sys.exit(f"click test: {message}")


class Page:
    """One Chromium with one page, driven over DevTools."""

    def __init__(self):
        self.profile = tempfile.mkdtemp()
        self.browser = subprocess.Popen(
            [chromium, *flags, f"--user-data-dir={self.profile}", "--remote-debugging-port=0",
             "--window-size=800,600", "about:blank"],
            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True, start_new_session=True)
        port = None
        deadline = time.time() + 60
        while port is None and time.time() < deadline:
            found = re.search(r"DevTools listening on ws://127\.0\.0\.1:(\d+)/", self.browser.stderr.readline())
            port = found and int(found.group(1))
        if port is None:
            fail("chromium printed no DevTools address")
        # Keep reading Chromium's log, or a full pipe would stall it.
        threading.Thread(target=lambda: [None for _ in self.browser.stderr], daemon=True).start()
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
        path = next(t for t in targets if t["type"] == "page")["webSocketDebuggerUrl"].split(str(port), 1)[1]
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=60)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                          f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode())
        reply = b""
        while b"\r\n\r\n" not in reply:
            reply += self.sock.recv(1)
        if b" 101 " not in reply.split(b"\r\n", 1)[0]:
            fail(f"no WebSocket upgrade: {reply[:80]!r}")
        self.ids = iter(range(1, 1 << 30))

    def close(self):
        os.killpg(self.browser.pid, 15)
        self.browser.wait()
        subprocess.run(["rm", "-rf", self.profile])

    def _read(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                fail("DevTools closed the connection")
            data += chunk
        return data

    def _receive(self):
        message = b""
        while True:
            head, size = self._read(2)
            size &= 0x7F
            if size == 126:
                size = struct.unpack(">H", self._read(2))[0]
            elif size == 127:
                size = struct.unpack(">Q", self._read(8))[0]
            message += self._read(size)
            if head & 0x80:
                return json.loads(message)

    def call(self, method, **params):
        ident = next(self.ids)
        body = json.dumps({"id": ident, "method": method, "params": params}).encode()
        mask = os.urandom(4)
        size = len(body)
        header = bytes([0x81]) + (bytes([0x80 | size]) if size < 126 else
                                   bytes([0x80 | 126]) + struct.pack(">H", size) if size < 65536 else
                                   bytes([0x80 | 127]) + struct.pack(">Q", size))
        self.sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(body)))
        while True:
            answer = self._receive()
            if answer.get("id") == ident:
                if "error" in answer:
                    fail(f"{method}: {answer['error']}")
                return answer["result"]

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            fail(f"{expression[:60]}: {result['exceptionDetails'].get('exception', {}).get('description')}")
        return result["result"].get("value")

    def open(self, address):
        self.call("Page.navigate", url=address)
        deadline = time.time() + 60
        while not self.evaluate("document.body && ['ready', 'error'].includes(document.body.dataset.state)"):
            if time.time() > deadline:
                fail(f"timed out waiting for {address}")
            time.sleep(0.2)
        if self.evaluate("document.body.dataset.state") != "ready":
            fail("the page failed: " + str(self.evaluate("document.getElementById('error').textContent")))

    def report(self, key):
        return self.evaluate(f"(document.getElementById('report').textContent.match(/^{key}=(.*)$/m) || [])[1]")

    def rect(self, canvas):
        return self.evaluate(f"(() => {{ const c = document.getElementById('{canvas}'); const r = c.getBoundingClientRect();"
                             " return {x: r.x + c.clientLeft, y: r.y + c.clientTop, width: c.clientWidth,"
                             " height: c.clientHeight, pixels: c.width}; })()")

    def click(self, x, y):
        for kind, buttons in (("mousePressed", 1), ("mouseReleased", 0)):
            self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", buttons=buttons, clickCount=1)
        time.sleep(0.5)

    def drawn(self):
        return self.evaluate("window.wavesliceProbe.drawn()")

    def shot(self, name, rect):
        clip = {"x": rect["x"], "y": rect["y"], "width": rect["width"], "height": rect["height"], "scale": 1}
        data = self.call("Page.captureScreenshot", format="png", clip=clip)["data"]
        with open(os.path.join(out, name), "wb") as f:
            f.write(base64.b64decode(data))


def check_footprint(view, before, after, x, z, radius, ratio):
    """The heights changed by the click: strongly within radius / 2 of (x, z) cells, not at all
    farther than the bump's reach (its radius plus the upsampling's two grid cells)."""
    n, m, q = before["columns"], before["rows"], before["quantum"]
    near_peak, far_changed, changed = 0.0, 0, 0
    for j in range(m):
        for i in range(n):
            delta = abs(after["metres"][j * n + i] - before["metres"][j * n + i])
            d = math.hypot(i + 0.5 - x, j + 0.5 - z)
            changed += delta > 0
            if d <= radius / 2:
                near_peak = max(near_peak, delta / q)
            if d > radius + 2 * ratio and delta > 0:
                far_changed += 1
    print(f"{view}_changed_cells={changed}")
    print(f"{view}_near_peak_quanta={near_peak:.0f}")
    print(f"{view}_far_changed_cells={far_changed}")
    return near_peak, far_changed, changed


def bilinear(field, x, z):
    """The drawn height (metres) at (x, z) cells, bilinear between cell centres, constant past
    the outer ones: the 3D view's mesh."""
    n, m, h = field["columns"], field["rows"], field["metres"]
    u = min(max(x - 0.5, 0.0), n - 1.0)
    v = min(max(z - 0.5, 0.0), m - 1.0)
    i, j = min(int(u), n - 2), min(int(v), m - 2)
    fu, fv = u - i, v - j
    at = lambda a, b: h[b * n + a]
    return ((at(i, j) * (1 - fu) + at(i + 1, j) * fu) * (1 - fv)
            + (at(i, j + 1) * (1 - fu) + at(i + 1, j + 1) * fu) * fv)


page = Page()
try:
    # ---- the 3D view: a click over the water in the lower middle of the picture.
    page.open(url)
    if page.report("view") != "3d":
        fail(f"the page opened in the {page.report('view')} view, not 3D")
    strength = abs(float(page.evaluate("document.getElementById('disturb-strength').value")))
    radius = float(page.evaluate("document.getElementById('disturb-radius').value"))
    grid = page.report("disturb")
    print(f"layer={grid} courant={page.report('disturb_courant')} radius_cells={radius} strength_mm={strength:.3f}")
    columns = page.drawn()["columns"]
    ratio = columns // int(grid.split("x")[0])
    rect = page.rect("scene")
    scale = rect["pixels"] / rect["width"]
    cx, cy = rect["width"] * 0.55, rect["height"] * 0.72
    page.shot("click-before.png", rect)
    before = page.drawn()
    page.click(rect["x"] + cx, rect["y"] + cy)
    hit = page.report("disturb_at")
    if not hit or hit == "miss":
        fail(f"the 3D click at ({cx:.0f}, {cy:.0f}) hit no water: disturb_at={hit} {page.report('disturb_refused')}")
    x, z = map(float, hit.split(","))
    after = page.drawn()
    quantum = before["quantum"]
    strength_q = strength / 1000 / quantum
    near, far, changed = check_footprint("3d", before, after, x, z, radius, ratio)
    # The ray cast against the forward projection the frame was drawn with: the hit point lies
    # on the clicked pixel's ray, and on the surface drawn before the click (bilinear between
    # cell centres, as the mesh, times the relief).
    y = float(page.report("disturb_hit_y"))
    lx, lz = before["lengthX"], before["lengthZ"]
    world = [x * lx / before["columns"], y, z * lz / before["rows"]]
    back = page.evaluate(f"window.wavesliceProbe.pixelOf({json.dumps(world)})")
    off = math.hypot(back[0] - cx * scale, back[1] - cy * scale)
    surface = page.evaluate("window.wavesliceProbe.rest()") + page.evaluate("window.wavesliceProbe.relief()") * bilinear(before, x, z)
    print(f"3d_click_pixel={cx * scale:.1f},{cy * scale:.1f} 3d_hit_cells={x:.2f},{z:.2f} "
          f"3d_hit_projected={back[0]:.2f},{back[1]:.2f} 3d_reprojection_px={off:.3f} "
          f"3d_hit_above_surface_m={y - surface:.2e}")
    if off > 0.5 or abs(y - surface) > 1e-4:
        fail(f"the hit point ({x:.2f}, {y:.4f} m, {z:.2f}) projects to {back}, {off:.2f} px from the clicked pixel, "
             f"{y - surface:.2e} m above the drawn surface")
    if near < 0.4 * strength_q or far > 0 or changed == 0:
        fail(f"3D click: peak {near:.0f} quanta within r/2 (want >= {0.4 * strength_q:.0f}), "
             f"{far} cells changed beyond the bump's reach")
    page.shot("click-3d.png", rect)

    # ---- the ring: the clock runs (the slider, paused) SHOT_TICKS of the layer's ticks for
    # the screenshot, then on to RING_TICKS to measure how far the ring went; then the layer is
    # calmed and the same clocks give the undisturbed heights and picture.
    per_tick = float(page.report("disturb_tau_per_tick"))
    tau = float(page.evaluate("Number(document.getElementById('clock').value)"))
    def clock_at(ticks):
        page.evaluate(f"(() => {{ const c = document.getElementById('clock'); c.value = {tau + ticks * per_tick + per_tick / 4};"
                      " c.dispatchEvent(new Event('input')); })()")
        time.sleep(0.5)
    clock_at(SHOT_TICKS)
    page.shot("ring-3d.png", rect)
    clock_at(RING_TICKS)
    ringed = page.drawn()
    page.evaluate("document.getElementById('disturb-calm').click()")
    time.sleep(0.5)
    calm = page.drawn()
    # Back to the screenshot's clock: the calmed layer adds nothing (a clock going back steps none).
    clock_at(SHOT_TICKS)
    page.shot("ring-3d-calm.png", rect)
    # The ring: the cells where the layer is largest, in metres from the hit.
    n, m = calm["columns"], calm["rows"]
    lx, lz = calm["lengthX"], calm["lengthZ"]
    best = (0.0, 0.0)
    centre = 0.0
    for j in range(m):
        for i in range(n):
            delta = abs(ringed["metres"][j * n + i] - calm["metres"][j * n + i]) / quantum
            d = math.hypot((i + 0.5 - x) * lx / n, (j + 0.5 - z) * lz / m)
            if delta > best[0]:
                best = (delta, d)
            if d < 0.02:
                centre = max(centre, delta)
    speed = float(page.report("disturb_wave_speed"))
    rate = float(page.evaluate("Number(document.getElementById('ticks').value)"))
    expected = speed * RING_TICKS / rate
    print(f"ring_ticks={RING_TICKS} ring_peak_quanta={best[0]:.0f} ring_radius_m={best[1]:.4f} "
          f"ring_expected_m={expected:.4f} (c = {speed} m/s) centre_quanta={centre:.0f}")
    if not (0.5 * expected <= best[1] <= 1.5 * expected) or centre >= best[0]:
        fail(f"after {RING_TICKS} ticks the layer's largest change is {best[1]:.3f} m from the hit "
             f"(c t = {expected:.3f} m), the centre's {centre:.0f} against the ring's {best[0]:.0f} quanta")

    # ---- the 2D view: the pixel's cell, computed here.
    page.open(url + "&view=2d")
    rect = page.rect("surface")
    before = page.drawn()
    px, py = rect["width"] * 0.3, rect["height"] * 0.4
    page.click(rect["x"] + px, rect["y"] + py)
    scale = rect["pixels"] / rect["width"]
    height_px = page.evaluate("document.getElementById('surface').height")
    want_x = px * scale / rect["pixels"] * before["columns"]
    want_z = py * (height_px / rect["height"]) / height_px * before["rows"]
    hit = page.report("disturb_at")
    x, z = map(float, hit.split(","))
    print(f"2d_click_cells={want_x:.3f},{want_z:.3f} 2d_hit_cells={x:.3f},{z:.3f}")
    if abs(x - want_x) > 0.01 or abs(z - want_z) > 0.01:
        fail(f"the 2D click at cell ({want_x:.3f}, {want_z:.3f}) disturbed ({x:.3f}, {z:.3f})")
    after = page.drawn()
    near, far, changed = check_footprint("2d", before, after, want_x, want_z, radius, ratio)
    if near < 0.4 * strength_q or far > 0 or changed == 0:
        fail(f"2D click: peak {near:.0f} quanta within r/2 (want >= {0.4 * strength_q:.0f}), "
             f"{far} cells changed beyond the bump's reach")
    page.shot("click-2d.png", rect)
finally:
    page.close()
