// waveslice viewer: plays a blob with the core built for wasm32-unknown-unknown and draws the
// water in perspective with WebGL2 (the mesh shaded as host-demo/render shades it, an orbit
// camera, the splash sprites), or the shaded height field top down on a 2D canvas: a toggle,
// 3D by default where WebGL2 exists. No framework, no network but files of this page's origin.
//
// URL parameters (all optional):
//   blob=NAME        fetch NAME from this page's origin and play it (a served page)
//   view=2d|3d       start in this view (default 3d; 2d where WebGL2 is missing, with a notice)
//   tau=T            start at clock T (noise rows), paused with pause=1
//   orbit=B,E,Z      3D: the eye at bearing B and elevation E (degrees; the paper's view is
//                    40,12) and Z times the paper view's distance; the report's camera=B,E,D
//                    says where it is (D in metres)
//   shot=1           show the view's canvas alone (errors still show), for a screenshot
//   ticks=R          the disturbance layer's ticks per second of the scene (default 60); a
//                    rate whose Courant number exceeds 1 shows the core's message
//   replay=1         replay the scripted disturbance sequence of tests/goldens in the wasm
//                    core (the tiny fixture only) and report disturbance_digest=0x...
//   selftest=1       with clocks=C1,C2,... (Q16.16 bits): hash the heights at those clocks
//                    (FNV-1a 64 over i16 LE, row-major) and report digest=0x...
//   bench=N          play for shown_ms=MS (default 2000) and report shown_fps, the frames the
//                    requestAnimationFrame loop drew per second (capped by the display's
//                    refresh); then draw N frames back to back (core + shading + canvas) and
//                    report bench_fps, core_ms and draw_ms per frame (in 3D each frame waits
//                    for the GPU to finish it: a one-pixel read). Needs real time, so not
//                    under chromium's --virtual-time-budget.
// Results go to <pre id="report"> as key=value lines, and <body data-state> ends as "ready",
// "done" (selftest or bench finished) or "error" (with the message shown in #error). At each
// of these states the page also logs every line to the console as "WAVESLICE key=value", for
// a headless browser run with --enable-logging=stderr.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const params = new URLSearchParams(location.search);
  const WASM = 'waveslice_viewer.wasm';
  const STATUS = {
    1: 'no blob', 2: 'not a blob', 3: 'unsupported size', 4: 'settings refused',
    5: 'out of memory', 6: 'bad argument', 7: 'disturbance layer refused', 8: 'no disturbance layer',
  };
  const SCENES = ['surge', 'ripple', 'whirlpool'];

  // ---------------------------------------------------------------- report and errors
  const report = new Map();
  function setReport(key, value) {
    report.set(key, value);
    $('report').textContent = [...report].map(([k, v]) => `${k}=${v}`).join('\n');
  }
  function setState(state) {
    document.body.dataset.state = state;
    setReport('state', state);
    if (state !== 'loading') {
      for (const [k, v] of report) if (k !== 'state') console.log(`WAVESLICE ${k}=${v}`);
      console.log(`WAVESLICE state=${state}`);
    }
  }
  function showError(message) {
    const box = $('error');
    box.textContent = message;
    box.classList.add('shown');
    setReport('error', message.replace(/\s+/g, ' '));
    setState('error');
  }
  // A visible notice that is not a failure: the page goes on (in the 2D view).
  function showNotice(message) {
    $('notice').textContent = message;
    $('notice').classList.add('shown');
    setReport('notice', message.replace(/\s+/g, ' '));
    console.log(`WAVESLICE notice=${message.replace(/\s+/g, ' ')}`);
  }
  function clearError() {
    $('error').classList.remove('shown');
    $('error').textContent = '';
    report.delete('error');
  }

  // ---------------------------------------------------------------- the wasm module
  let ws = null;
  const bytesAt = (ptr, len) => new Uint8Array(ws.memory.buffer, ptr, len);
  const coreMessage = () => new TextDecoder().decode(bytesAt(ws.ws_error_message(), ws.ws_error_len()));

  function loadScript(src) {
    return new Promise((resolve, reject) => {
      const s = document.createElement('script');
      s.src = src;
      s.onload = resolve;
      s.onerror = () => reject(new Error(`${src} is missing beside the page`));
      document.head.appendChild(s);
    });
  }

  async function wasmBytes() {
    if (location.protocol === 'file:') {
      // Browsers refuse fetch() of file: URLs; `waveslice view` and `waveslice demo` also
      // write the module as a script that sets WAVESLICE_WASM_BASE64.
      try {
        await loadScript(`${WASM}.js`);
      } catch (e) {
        throw new Error(`${e.message}: a page opened from a file loads the module from ${WASM}.js, ` +
          'which `waveslice view BLOB --out DIR` and `waveslice demo` write beside it');
      }
      return Uint8Array.from(atob(window.WAVESLICE_WASM_BASE64), (c) => c.charCodeAt(0));
    }
    const response = await fetch(WASM);
    if (!response.ok) {
      throw new Error(`cannot fetch ${WASM}: HTTP ${response.status} ` +
        '(build it with host-demo/viewer/build-wasm.sh, then run `waveslice view BLOB`)');
    }
    return response.arrayBuffer();
  }

  // ---------------------------------------------------------------- the loaded blob
  let blob = null; // sizes, scales and the clock range of the loaded blob
  let tau = 0; // the clock, noise rows
  let playing = !params.has('pause');
  let range = 0; // running max |height| in metres, for the colours and the relief
  let firstFrameDone = false;
  let scene = null; // the 3D view's renderer, null without WebGL2
  let view3d = false;

  const off = document.createElement('canvas'); // the field at mesh resolution
  const offCtx = off.getContext('2d');
  let image = null;
  let filled = new Float32Array(0);

  function describe() {
    const b = blob;
    return `${b.name}: ${SCENES[b.scene] ?? '?'} scene, N x M = ${b.columns} x ${b.rows}, K = ${b.slices}\n` +
      `${b.frames} frames of ${(b.frameDt * 1000).toFixed(1)} ms, T = ${b.noiseRows} noise rows\n` +
      `domain ${b.lengthX.toFixed(3)} x ${b.lengthZ.toFixed(3)} m, quantum ${(b.quantum * 1e6).toFixed(2)} um`;
  }

  // Hands `bytes` to the core; on success resets the controls to the blob's settings.
  function loadBlob(name, bytes) {
    const ptr = ws.ws_blob_buffer(bytes.length);
    if (ptr === 0) {
      showError(`${name}: ${coreMessage()}`);
      return false;
    }
    bytesAt(ptr, bytes.length).set(bytes);
    const status = ws.ws_load();
    if (status !== 0) {
      // A file that is not a blob gets the core's parse error as it is (it says what is wrong).
      const what = status === 2 ? '' : ` cannot be played (${STATUS[status] ?? status})`;
      showError(`${name}${what}: ${coreMessage()}`);
      return false;
    }
    clearError();
    blob = {
      name,
      columns: ws.ws_columns(), rows: ws.ws_rows(), slices: ws.ws_slices(), frames: ws.ws_frames(),
      noiseRows: ws.ws_noise_rows(), scene: ws.ws_scene(), lengthX: ws.ws_length_x(),
      lengthZ: ws.ws_length_z(), quantum: ws.ws_height_quantum(), frameDt: ws.ws_frame_dt(),
      rest: ws.ws_rest_level(),
    };
    setReport('blob', name);
    setReport('size', `${blob.columns}x${blob.rows}/K=${blob.slices}`);
    setReport('scene', SCENES[blob.scene] ?? blob.scene);
    $('info').textContent = describe();
    $('fluctuation').value = ws.ws_fluctuation_q14();
    $('speed').value = ws.ws_speed_q16() / 65536;
    $('policy').value = String(ws.ws_policy());
    updateSettingsText();
    updateClockRange();
    off.width = blob.columns;
    off.height = blob.rows;
    image = offCtx.createImageData(blob.columns, blob.rows);
    filled = new Float32Array(blob.columns * blob.rows);
    const surface = $('surface');
    surface.height = Math.round(Math.min(640, Math.max(160, surface.width * blob.lengthZ / blob.lengthX)));
    range = 0;
    if (scene) scene.setBlob(blob);
    setupDisturbance();
    return true;
  }

  // The clock range that shows new frames: (S - 1) / A noise rows (the noise period T too when
  // the policy wraps).
  function updateClockRange() {
    const speed = ws.ws_speed_q16() / 65536;
    let end = speed > 0 ? (blob.frames - 1) / speed : 0;
    if (ws.ws_policy() === 1) end = Math.max(end, blob.noiseRows);
    blob.clockEnd = Math.min(Math.max(end, 1 / 65536), 65535);
    $('clock').max = blob.clockEnd;
    tau = Math.min(tau, blob.clockEnd);
  }

  function updateSettingsText() {
    $('fluctuation-value').textContent = (Number($('fluctuation').value) / 16384).toFixed(4);
    $('speed-value').textContent = `${Number($('speed').value).toFixed(3)}`;
  }

  function applySettings() {
    if (!blob) return;
    const f = Number($('fluctuation').value) >>> 0;
    const a = Math.round(Number($('speed').value) * 65536) >>> 0;
    const status = ws.ws_set_settings(f, a, Number($('policy').value));
    if (status !== 0) {
      showError(`settings refused (${STATUS[status] ?? status}): ${coreMessage()}`);
      $('fluctuation').value = ws.ws_fluctuation_q14();
      $('speed').value = ws.ws_speed_q16() / 65536;
      $('policy').value = String(ws.ws_policy());
    } else {
      if (report.get('state') === 'error') {
        clearError();
        setState('ready');
      }
      // The tick's duration follows A: a new (quiet) layer.
      setupDisturbance();
    }
    updateSettingsText();
    updateClockRange();
    draw();
  }

  // ---------------------------------------------------------------- drawing
  const tauBits = (t) => Math.min(Math.max(Math.round(t * 65536), 0), 0xffffffff) >>> 0;

  // Plays the clock in the core and returns the heights and empty cells (views of the
  // module's memory, valid until the next call).
  function frame(t) {
    const ptr = ws.ws_frame(tauBits(t));
    if (ptr === 0) throw new Error(coreMessage());
    const cells = blob.columns * blob.rows;
    return {
      heights: new Int16Array(ws.memory.buffer, ptr, cells),
      empty: bytesAt(ws.ws_empty(), cells),
    };
  }

  // The frame's foam cover, 0..255 per cell (all 0 when the foam box is unticked).
  function foamCover() {
    const cells = blob.columns * blob.rows;
    if (!$('show-foam').checked) return new Uint8Array(cells);
    return bytesAt(ws.ws_foam(), cells);
  }

  // Heights in metres from the rest level; an empty cell (the core puts it at the rest level)
  // takes the linear interpolation of its row's nearest non-empty cells, for display only.
  function fillHeights(heights, empty) {
    const n = blob.columns;
    const q = blob.quantum;
    for (let m = 0; m < blob.rows; m++) {
      const row = m * n;
      let last = -1;
      for (let i = 0; i < n; i++) {
        if (empty[row + i]) continue;
        const y = heights[row + i] * q;
        filled[row + i] = y;
        const from = last < 0 ? 0 : last + 1;
        const y0 = last < 0 ? y : filled[row + last];
        for (let j = from; j < i; j++) {
          filled[row + j] = last < 0 ? y : y0 + (y - y0) * (j - last) / (i - last);
        }
        last = i;
      }
      const tail = last < 0 ? 0 : filled[row + last];
      for (let j = last + 1; j < n; j++) filled[row + j] = tail;
    }
  }

  const LIGHT = (() => { const l = [-0.55, 0.75, -0.35]; const s = Math.hypot(...l); return l.map((v) => v / s); })();
  const HALF = (() => { const h = [LIGHT[0], LIGHT[1] + 1, LIGHT[2]]; const s = Math.hypot(...h); return h.map((v) => v / s); })();

  // Colour stops from trough to crest (RGB), interpolated linearly.
  const PALETTE = [[6, 24, 52], [14, 82, 128], [40, 150, 178], [190, 232, 240]];

  // Shades the filled heights into the mesh-resolution image: a colour by height (the
  // running range, the largest |height| seen, maps to the palette) lit by a Lambert term and a
  // specular highlight of the surface normals. Heights are exaggerated so that a wave of the
  // running range over a twentieth of the domain's length tilts the normal by 45 degrees, times
  // the relief control: centimetre swells in a metre tank read as well as steep waves.
  function shade() {
    const foam = foamCover();
    const n = blob.columns;
    const m = blob.rows;
    const data = image.data;
    const dx = 2 * blob.lengthX / n;
    const dz = 2 * blob.lengthZ / m;
    const relief = Number($('relief').value) * 0.05 * Math.max(blob.lengthX, blob.lengthZ) / range;
    const sx = relief / dx;
    const sz = relief / dz;
    const inv = 0.5 / range;
    for (let r = 0; r < m; r++) {
      const up = (r > 0 ? r - 1 : r) * n;
      const down = (r < m - 1 ? r + 1 : r) * n;
      for (let c = 0; c < n; c++) {
        const i = r * n + c;
        const gx = (filled[r * n + (c < n - 1 ? c + 1 : c)] - filled[r * n + (c > 0 ? c - 1 : c)]) * sx;
        const gz = (filled[down + c] - filled[up + c]) * sz;
        const len = Math.hypot(gx, 1, gz);
        const nx = -gx / len;
        const ny = 1 / len;
        const nz = -gz / len;
        const diffuse = Math.max(0, nx * LIGHT[0] + ny * LIGHT[1] + nz * LIGHT[2]);
        const spec = 0.45 * Math.pow(Math.max(0, nx * HALF[0] + ny * HALF[1] + nz * HALF[2]), 24);
        const t = Math.min(1, Math.max(0, 0.5 + filled[i] * inv)) * (PALETTE.length - 1);
        const k = Math.min(PALETTE.length - 2, Math.floor(t));
        const f = t - k;
        const a = PALETTE[k];
        const b = PALETTE[k + 1];
        const light = 0.3 + 0.95 * diffuse;
        const o = i * 4;
        // Foam whitens the water towards a lit white (host-demo/render's foam_color).
        const white = Math.min(1, 1.4 * foam[i] / 255);
        const lit = (0.55 + 0.45 * diffuse) * 225;
        const mixed = (value, tint) => value + (lit * tint - value) * white;
        data[o] = mixed((a[0] + (b[0] - a[0]) * f) * light + 230 * spec, 0.95);
        data[o + 1] = mixed((a[1] + (b[1] - a[1]) * f) * light + 235 * spec, 0.98);
        data[o + 2] = mixed((a[2] + (b[2] - a[2]) * f) * light + 240 * spec, 1.0);
        data[o + 3] = 255;
      }
    }
    offCtx.putImageData(image, 0, 0);
  }

  // The frame's splash points: x, y (quanta from the rest level), slice.
  function splashPoints() {
    const count = $('show-splashes').checked ? ws.ws_splash_count() : 0;
    return { count, points: new Int32Array(ws.memory.buffer, ws.ws_splashes(), count * 3) };
  }

  function drawSplashes(ctx, w, h) {
    const { count, points } = splashPoints();
    if (count === 0) return;
    ctx.fillStyle = 'rgba(255, 255, 255, 0.9)';
    for (let p = 0; p < count; p++) {
      const x = points[3 * p] * blob.quantum / blob.lengthX * w;
      const z = (points[3 * p + 2] + 0.5) / blob.slices * h;
      const lift = Math.max(0, points[3 * p + 1] * blob.quantum) / Math.max(range, 1e-9);
      ctx.beginPath();
      ctx.arc(x, z, 1.5 + Math.min(3, lift), 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  function drawProfile() {
    const canvas = $('profile');
    const ctx = canvas.getContext('2d');
    const w = canvas.width;
    const h = canvas.height;
    ctx.clearRect(0, 0, w, h);
    ctx.strokeStyle = '#2b3440';
    ctx.beginPath();
    ctx.moveTo(0, h / 2);
    ctx.lineTo(w, h / 2);
    ctx.stroke();
    const n = blob.columns;
    const row = Math.floor(blob.rows / 2) * n;
    ctx.strokeStyle = '#58a6ff';
    ctx.lineWidth = 2;
    ctx.beginPath();
    for (let c = 0; c < n; c++) {
      const x = (c + 0.5) / n * w;
      const y = h / 2 - filled[row + c] / range * (h / 2 - 6);
      if (c === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.stroke();
    ctx.lineWidth = 1;
    ctx.fillStyle = '#6e7b88';
    ctx.fillText(`middle row, +-${(range * 1000).toFixed(1)} mm`, 6, 12);
  }

  let lastCore = 0;
  let lastDraw = 0;
  let drawn = 0; // frames drawn since the page opened
  // One frame at the current clock: the core, then the view (3D: heights and splash points
  // uploaded and drawn with WebGL2; 2D: shading, the canvas and the splash points) and the
  // profile. `sync` waits for the GPU to finish a 3D frame.
  function draw(sync = false) {
    if (!blob) return;
    const t0 = performance.now();
    advanceDisturbance();
    const { heights, empty } = frame(tau);
    const t1 = performance.now();
    fillHeights(heights, empty);
    let peak = 0;
    for (let i = 0; i < filled.length; i++) peak = Math.max(peak, Math.abs(filled[i]));
    range = Math.max(range, peak, blob.quantum * 8);
    setReport('splash_points', ws.ws_splash_count());
    if (view3d) {
      const { count, points } = splashPoints();
      scene.upload(filled, points, count, foamCover());
      scene.render();
      if (sync || !firstFrameDone) scene.finish();
      orbitMoved = false;
      setReport('camera', scene.camera());
    } else {
      shade();
      const surface = $('surface');
      const ctx = surface.getContext('2d');
      ctx.imageSmoothingEnabled = true;
      ctx.drawImage(off, 0, 0, surface.width, surface.height);
      drawSplashes(ctx, surface.width, surface.height);
    }
    drawProfile();
    const t2 = performance.now();
    lastCore = t1 - t0;
    lastDraw = t2 - t1;
    drawn++;
    $('clock').value = tau;
    $('clock-value').textContent = tau.toFixed(3);
    if (!firstFrameDone) {
      firstFrameDone = true;
      // performance.now() counts from the navigation's start: opening the page.
      setReport('first_frame_ms', t2.toFixed(1));
      setState('ready');
    }
  }

  // ---------------------------------------------------------------- the disturbance layer
  // The core's disturbance layer over the scene (a damped integer wave equation on a coarse
  // grid, waveslice_core::disturbance): a click on the water adds an impulse there, and the
  // layer steps one tick per 1/ticks of a second of the scene as the clock plays (the tick
  // clock of docs/netcode.md; at 60 ticks per second, one tick per displayed frame at 60
  // frames per second). The heights ws_frame returns include it, so both views draw it.
  let disturb = null; // the layer's grid and ranges, null without one

  // A quiet layer for the loaded blob at the settings in force; the core's message if it
  // refuses (a Courant number above 1: a shorter tick, i.e. more ticks per second).
  function setupDisturbance() {
    disturb = null;
    if (!blob) return;
    const rate = Number($('ticks').value);
    const status = ws.ws_disturb_new(rate, 256);
    if ($('notice').textContent.startsWith('disturbance layer')) {
      $('notice').classList.remove('shown');
      $('notice').textContent = '';
      report.delete('notice');
    }
    if (status !== 0) {
      // The core's refusals name the layer already ("disturbance layer: Courant number …").
      showNotice(status === 7 ? coreMessage() : `disturbance layer (${STATUS[status] ?? status}): ${coreMessage()}`);
      setReport('disturb', 'off');
      return;
    }
    disturb = {
      gridX: ws.ws_disturb_grid_x(), gridZ: ws.ws_disturb_grid_z(), courant: ws.ws_disturb_courant(),
      tauPerTick: ws.ws_disturb_tau_per_tick() / 65536, cellsPerTick: ws.ws_disturb_cells_per_tick(),
      radiusMin: ws.ws_disturb_radius_min_q16() / 65536, radiusMax: ws.ws_disturb_radius_max_q16() / 65536,
      maxStrength: ws.ws_disturb_max_strength(), impulses: 0,
    };
    // The radius in mesh cells, two grid cells by default (a ring that travels at c, within 5 %).
    const radius = $('disturb-radius');
    radius.min = disturb.radiusMin;
    radius.max = disturb.radiusMax;
    radius.step = disturb.radiusMin / 2;
    radius.value = Math.min(disturb.radiusMax, 2 * disturb.radiusMin);
    // The strength in millimetres, up to the core's limit in quanta; by default a trough of
    // 15 % of the water's depth (a finger's poke; 24 mm in the test's 16 cm tank).
    const strength = $('disturb-strength');
    const limit = disturb.maxStrength * blob.quantum * 1000;
    strength.min = -limit;
    strength.max = limit;
    strength.step = limit / 200;
    strength.value = -Math.min(limit, 150 * blob.rest);
    updateDisturbText();
    setReport('disturb', `${disturb.gridX}x${disturb.gridZ}`);
    setReport('disturb_courant', disturb.courant.toFixed(4));
    setReport('disturb_tau_per_tick', disturb.tauPerTick.toFixed(6));
    // Seconds of the scene per tick, and the long waves' speed c in m/s.
    const seconds = 1 / rate;
    setReport('disturb_wave_speed', (disturb.cellsPerTick * blob.lengthX / disturb.gridX / seconds).toFixed(4));
  }

  function updateDisturbText() {
    $('disturb-radius-value').textContent = `${Number($('disturb-radius').value).toFixed(1)} cells`;
    $('disturb-strength-value').textContent = `${Number($('disturb-strength').value).toFixed(2)} mm`;
  }

  // Steps the layer to the clock (none when the clock went back).
  function advanceDisturbance() {
    if (disturb) ws.ws_disturb_advance(tauBits(tau));
  }

  // Bilinear height (metres from the rest level, as drawn) at mesh coordinates (x, z) in cells,
  // constant past the outer cell centres, as the 3D view's mesh.
  function drawnHeightAt(x, z) {
    const n = blob.columns;
    const m = blob.rows;
    const u = Math.min(Math.max(x - 0.5, 0), n - 1);
    const v = Math.min(Math.max(z - 0.5, 0), m - 1);
    const i = Math.min(Math.floor(u), n - 2 < 0 ? 0 : n - 2);
    const j = Math.min(Math.floor(v), m - 2 < 0 ? 0 : m - 2);
    const fu = u - i;
    const fv = v - j;
    const at = (a, b) => filled[Math.min(b, m - 1) * n + Math.min(a, n - 1)];
    return (at(i, j) * (1 - fu) + at(i + 1, j) * fu) * (1 - fv) + (at(i, j + 1) * (1 - fu) + at(i + 1, j + 1) * fu) * fv;
  }

  // The 3D view: where the ray through canvas pixel (px, py) first meets the drawn surface, in
  // mesh cells, or null (the sky, the walls). It marches the height field (times the relief)
  // through the band of heights drawn, then bisects; past the band, the rest-level plane.
  function pickWater(px, py) {
    const ray = scene.ray(px, py);
    if (!ray || ray.dir[1] >= 0) return null;
    const cellsX = blob.columns / blob.lengthX;
    const cellsZ = blob.rows / blob.lengthZ;
    const inside = (p) => p[0] >= 0 && p[0] <= blob.lengthX && p[2] >= 0 && p[2] <= blob.lengthZ;
    const at = (t) => vec.add(ray.eye, vec.scale(ray.dir, t));
    const above = (t) => { const p = at(t); return p[1] - (blob.rest + ray.relief * drawnHeightAt(p[0] * cellsX, p[2] * cellsZ)); };
    const band = ray.relief * range + blob.quantum;
    const t0 = Math.max(0, (ray.eye[1] - (blob.rest + band)) / -ray.dir[1]);
    const t1 = (ray.eye[1] - (blob.rest - band)) / -ray.dir[1];
    const steps = 256;
    let hit = null;
    for (let s = 1; s <= steps && hit === null; s++) {
      const a = t0 + (t1 - t0) * (s - 1) / steps;
      const b = t0 + (t1 - t0) * s / steps;
      if (!inside(at(b)) || above(b) > 0) continue;
      let [lo, hi] = [a, b];
      for (let k = 0; k < 30; k++) {
        const mid = (lo + hi) / 2;
        if (above(mid) > 0) lo = mid; else hi = mid;
      }
      hit = at(hi);
    }
    if (hit === null) hit = at((ray.eye[1] - blob.rest) / -ray.dir[1]);
    if (!inside(hit)) return null;
    return { x: hit[0] * cellsX, z: hit[2] * cellsZ, y: hit[1] };
  }

  // The mesh point under a pointer event on the visible view's canvas, in cells, or null.
  function meshPointOf(e) {
    const canvas = view3d ? $('scene') : $('surface');
    const rect = canvas.getBoundingClientRect();
    const px = (e.clientX - rect.left - canvas.clientLeft) * canvas.width / canvas.clientWidth;
    const py = (e.clientY - rect.top - canvas.clientTop) * canvas.height / canvas.clientHeight;
    if (view3d) return pickWater(px, py);
    // The 2D view draws the whole mesh over the canvas, row 0 at the top.
    const x = px / canvas.width * blob.columns;
    const z = py / canvas.height * blob.rows;
    return x >= 0 && x <= blob.columns && z >= 0 && z <= blob.rows ? { x, z } : null;
  }

  // An impulse at (x, z) mesh cells of the controls' radius and strength; the core's message
  // when it refuses one.
  function disturbAt(x, z) {
    if (!disturb || !$('disturb-on').checked) return;
    const q16 = (v) => Math.round(v * 65536) | 0;
    const strength = Math.round(Number($('disturb-strength').value) / 1000 / blob.quantum);
    const clamped = Math.min(disturb.maxStrength, Math.max(-disturb.maxStrength, strength));
    const status = ws.ws_disturb_impulse(q16(x), q16(z), q16(Number($('disturb-radius').value)), clamped);
    setReport('disturb_at', `${x.toFixed(3)},${z.toFixed(3)}`);
    if (status !== 0) {
      setReport('disturb_refused', coreMessage());
      showNotice(`disturbance refused: ${coreMessage()}`);
      return;
    }
    disturb.impulses++;
    setReport('disturb_impulses', disturb.impulses);
    if (!playing) draw();
  }

  // A click (pressed and released within 4 px: a drag orbits the 3D camera) on either view.
  function wireDisturb(canvas) {
    let down = null;
    canvas.addEventListener('pointerdown', (e) => { down = e.button === 0 ? [e.clientX, e.clientY] : null; });
    canvas.addEventListener('pointerup', (e) => {
      if (!down || !blob) return;
      const moved = Math.hypot(e.clientX - down[0], e.clientY - down[1]);
      down = null;
      if (moved > 4) return;
      const point = meshPointOf(e);
      if (point && point.y !== undefined) setReport('disturb_hit_y', point.y.toFixed(6));
      if (point) disturbAt(point.x, point.z); else setReport('disturb_at', 'miss');
    });
  }

  // For the headless test: the heights drawn last (metres from the rest level, N·M row-major),
  // and the canvas pixel at which the last 3D frame drew a world point (metres).
  window.wavesliceProbe = {
    drawn: () => ({
      columns: blob.columns, rows: blob.rows, quantum: blob.quantum, lengthX: blob.lengthX, lengthZ: blob.lengthZ,
      metres: Array.from(filled),
    }),
    pixelOf: (world) => (scene && view3d ? scene.project(world) : null),
    relief: () => (scene ? scene.relief() : 1),
    rest: () => blob.rest,
  };

  // ---------------------------------------------------------------- the 3D view (WebGL2)
  // The height field as a mesh seen through an orbit camera, shaded in the fragment shaders of
  // index.html as host-demo/render shades it. The core's frame goes up as a float texture of
  // heights (the empty cells filled along their rows, as for the 2D view); the vertex shader
  // places the mesh and its normals from it, so a frame uploads N·M floats and nothing else.

  const DEG = Math.PI / 180;
  const vec = {
    add: (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
    scale: (a, s) => [a[0] * s, a[1] * s, a[2] * s],
    dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
    cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
    unit: (a) => { const s = Math.hypot(...a) || 1; return [a[0] / s, a[1] / s, a[2] / s]; },
  };

  // The environment's baked noise, as environment.rs builds it (NoiseTables::build): the same
  // integer hash (MurmurHash3's finaliser) and value noise, so the sky, clouds and skyline are
  // the host renderer's. lattice(0, 0, 0) is 0.5733975800685585 there and here.
  function lattice(x, y, layer) {
    let h = Math.imul(x, 0x8da6b343) ^ Math.imul(y, 0xd8163841) ^ Math.imul(layer, 0xcb1ab31f) ^ 0x9e3779b9;
    h ^= h >>> 16;
    h = Math.imul(h, 0x85ebca6b);
    h ^= h >>> 13;
    h = Math.imul(h, 0xc2b2ae35);
    h ^= h >>> 16;
    return (h >>> 0) / 4294967296;
  }
  const smooth = (t) => { const c = Math.min(1, Math.max(0, t)); return c * c * (3 - 2 * c); };
  // Value noise with `cells` lattice cells per period at (u, v) in [0, 1)², smoothstep
  // interpolated, 0..1, over `values`, the lattice's hashes (row-major, `cells` a row).
  function periodicNoise(values, cells, u, v) {
    const x = u * cells;
    const y = v * cells;
    const column = Math.floor(x) % cells;
    const row = Math.floor(y) % cells;
    const sx = smooth(x - Math.floor(x));
    const sy = smooth(y - Math.floor(y));
    const c1 = (column + 1) % cells;
    const r1 = (row + 1) % cells;
    const lerp = (a, b, t) => a + (b - a) * t;
    const near = lerp(values[row * cells + column], values[row * cells + c1], sx);
    const far = lerp(values[r1 * cells + column], values[r1 * cells + c1], sx);
    return lerp(near, far, sy);
  }
  // Lattice `layer`'s hashes for `rows` rows of `cells` (two rows for a 1D profile at v = 0).
  function latticeValues(cells, rows, layer) {
    const values = new Float64Array(cells * rows);
    for (let r = 0; r < rows; r++) for (let c = 0; c < cells; c++) values[r * cells + c] = lattice(c, r, layer);
    return values;
  }
  function noiseTables() {
    const n = 256;
    const clouds = new Float32Array(n * n);
    // Four octaves of 5, 10, 20 and 40 cells per period, amplitudes halving.
    const octaves = [0, 1, 2, 3].map((octave) => ({ cells: 5 << octave, values: latticeValues(5 << octave, 5 << octave, octave) }));
    for (let row = 0; row < n; row++) {
      for (let column = 0; column < n; column++) {
        let sum = 0;
        let total = 0;
        let amplitude = 0.5;
        for (const { cells, values } of octaves) {
          sum += amplitude * periodicNoise(values, cells, column / n, row / n);
          total += amplitude;
          amplitude *= 0.5;
        }
        clouds[row * n + column] = sum / total;
      }
    }
    const samples = 2048;
    const skyline = new Float32Array(2 * samples); // hills, treeline
    const profile = (cells, layer) => {
      const values = latticeValues(cells, 2, layer);
      return (t) => periodicNoise(values, cells, t, 0);
    };
    const [ridge7, ridge23, ridge71, clump, crowns] =
      [[7, 11], [23, 12], [71, 13], [29, 21], [400, 22]].map(([cells, layer]) => profile(cells, layer));
    for (let i = 0; i < samples; i++) {
      const t = i / samples;
      // Broad ridges with smaller shoulders; clumps of trees cut to leave gaps, jagged crowns.
      const ridge = 0.6 * ridge7(t) + 0.3 * ridge23(t) + 0.1 * ridge71(t);
      const present = Math.min(1, Math.max(0, (clump(t) - 0.35) * 4));
      skyline[2 * i] = 0.15 + 0.85 * ridge;
      skyline[2 * i + 1] = present * (0.45 + 0.55 * crowns(t));
    }
    return { clouds, skyline };
  }

  // Column-major 4 x 4 matrices, as WebGL takes them.
  function perspective(fovY, aspect, near, far) {
    const f = 1 / Math.tan(fovY / 2);
    return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, 2 * far * near / (near - far), 0];
  }
  function lookFrom(eye, right, up, forward) {
    return [right[0], up[0], -forward[0], 0, right[1], up[1], -forward[1], 0, right[2], up[2], -forward[2], 0,
      -vec.dot(right, eye), -vec.dot(up, eye), vec.dot(forward, eye), 1];
  }
  function multiply(a, b) {
    const out = new Array(16).fill(0);
    for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
    return out;
  }

  // The orbit camera: the eye on a sphere round the still surface's centre, at `bearing` (from
  // +z towards +x) and `elevation`, `distance` away; it looks `tilt` above the centre, so that
  // the default is Camera::paper_view's framing (the horizon 30 % down the frame).
  const FOV = 40 * DEG;
  function cameraOf(orbit, b) {
    const centre = [b.lengthX / 2, b.rest, b.lengthZ / 2];
    const { bearing, elevation } = orbit;
    const towards = [Math.sin(bearing) * Math.cos(elevation), Math.sin(elevation), Math.cos(bearing) * Math.cos(elevation)];
    const level = vec.unit([-towards[0], 0, -towards[2]]);
    const pitch = elevation - orbit.tilt;
    const forward = vec.add(vec.scale(level, Math.cos(pitch)), [0, -Math.sin(pitch), 0]);
    const right = vec.unit(vec.cross(forward, [0, 1, 0]));
    return { eye: vec.add(centre, vec.scale(towards, orbit.distance)), forward, right, up: vec.cross(right, forward) };
  }

  // Camera::paper_view (host-demo/render/src/camera.rs) for a canvas of `aspect`: low over the
  // water, 12° above the centre, 40° off the long axis, as far back as keeps the still surface
  // under the whole bottom edge, but at least a water depth above it over the water.
  function paperView(b, aspect) {
    const pitch = Math.atan((0.5 - 0.3) * 2 * Math.tan(FOV / 2));
    const orbit = { bearing: 40 * DEG, elevation: 12 * DEG, tilt: 12 * DEG - pitch, distance: 0 };
    const focal = 0.5 / Math.tan(FOV / 2);
    const underBottomEdge = (distance) => {
      const c = cameraOf({ ...orbit, distance }, b);
      return [0.02, 0.5, 0.98].every((across) => {
        const d = vec.unit(vec.add(c.forward, vec.add(vec.scale(c.right, (across - 0.5) * aspect / focal),
          vec.scale(c.up, (0.5 - 0.98) / focal))));
        if (d[1] >= 0) return false;
        const t = (c.eye[1] - b.rest) / -d[1];
        const x = c.eye[0] + t * d[0];
        const z = c.eye[2] + t * d[2];
        return x >= 0 && x <= b.lengthX && z >= 0 && z <= b.lengthZ;
      });
    };
    let near = 0;
    let far = 50 * Math.hypot(b.lengthX, b.lengthZ);
    for (let i = 0; i < 48; i++) {
      const middle = (near + far) / 2;
      if (underBottomEdge(middle)) near = middle; else far = middle;
    }
    orbit.distance = near;
    const eye = cameraOf(orbit, b).eye;
    const over = eye[0] >= 0 && eye[0] <= b.lengthX && eye[2] >= 0 && eye[2] <= b.lengthZ;
    const lowest = (over ? 1 : 0.5) * b.rest;
    if (eye[1] - b.rest < lowest) orbit.distance = lowest / Math.sin(orbit.elevation);
    return orbit;
  }

  // The WebGL2 renderer on `canvas`, or an Error saying why there is none.
  function createScene(canvas) {
    // No multisampling: software GL (SwiftShader) then shades every sample, which more than
    // doubled a frame's time there.
    const gl = canvas.getContext('webgl2', { antialias: false, alpha: false });
    if (!gl) return new Error('WebGL2 is not available in this browser (canvas.getContext("webgl2") returned null)');
    const started = performance.now();
    // The environment map holds linear radiance above 1 (the sun's is 20): a half-float
    // target, which WebGL2 renders to with this extension only. Without it the water shades
    // its reflections procedurally, as the background does (slower, the same picture).
    const floatTargets = gl.getExtension('EXT_color_buffer_float') !== null;
    const source = (id) => document.getElementById(id).textContent;
    const header = '#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\n' +
      `precision highp samplerCube;\n${floatTargets ? '#define ENVIRONMENT_MAP\n' : ''}`;
    function compile(type, id) {
      const shader = gl.createShader(type);
      gl.shaderSource(shader, header + source('glsl-common') + source(id));
      gl.compileShader(shader);
      if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS) && !gl.isContextLost()) {
        throw new Error(`the 3D view's shader ${id} does not compile: ${gl.getShaderInfoLog(shader)}`);
      }
      return shader;
    }
    function program(name, vertex = name) {
      const p = gl.createProgram();
      gl.attachShader(p, compile(gl.VERTEX_SHADER, `glsl-${vertex}-vertex`));
      gl.attachShader(p, compile(gl.FRAGMENT_SHADER, `glsl-${name}-fragment`));
      gl.linkProgram(p);
      if (!gl.getProgramParameter(p, gl.LINK_STATUS) && !gl.isContextLost()) {
        throw new Error(`the 3D view's ${name} shaders do not link: ${gl.getProgramInfoLog(p)}`);
      }
      const uniforms = {};
      for (let i = 0; i < gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS); i++) {
        const name = gl.getActiveUniform(p, i).name;
        uniforms[name] = gl.getUniformLocation(p, name);
      }
      gl.useProgram(p);
      for (const [sampler, unit] of [['uHeights', 0], ['uClouds', 1], ['uSkyline', 2], ['uEnvironment', 3], ['uBackground', 4], ['uFoam', 5]]) {
        if (uniforms[sampler]) gl.uniform1i(uniforms[sampler], unit);
      }
      return { p, u: uniforms, attribute: (a) => gl.getAttribLocation(p, a) };
    }
    let programs;
    try {
      programs = {
        water: program('water'), wall: program('wall'), sky: program('sky'),
        background: program('background', 'sky'), splash: program('splash'),
      };
    } catch (e) {
      return e;
    }

    function texture(unit, internal, width, height, format, data, filter, wrap) {
      const t = gl.createTexture();
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, t);
      const type = internal === gl.RGBA8 || internal === gl.R8 ? gl.UNSIGNED_BYTE : gl.FLOAT;
      gl.texImage2D(gl.TEXTURE_2D, 0, internal, width, height, 0, format, type, data);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filter);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filter);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, wrap);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, wrap);
      return t;
    }
    const tables = noiseTables();
    texture(1, gl.R16F, 256, 256, gl.RED, tables.clouds, gl.LINEAR, gl.REPEAT);
    texture(2, gl.RG16F, 2048, 1, gl.RG, tables.skyline, gl.LINEAR, gl.REPEAT);
    let heights = null;
    let foamTexture = null;
    const sun = vec.unit([-0.64, 0.643, -0.42]);
    const sky = gl.createVertexArray();
    const framebuffer = gl.createFramebuffer();

    // The environment through a camera frame (forward, and right and up scaled to the half
    // extents of the view) into the bound framebuffer: encoded, or linear for the cube map.
    function drawEnvironment(forward, right, up, encode) {
      const u = programs.sky.u;
      gl.useProgram(programs.sky.p);
      gl.uniform3fv(u.uSun, sun);
      gl.uniform3fv(u.uForward, forward);
      gl.uniform3fv(u.uRight, right);
      gl.uniform3fv(u.uUp, up);
      gl.uniform1i(u.uEncode, encode ? 1 : 0);
      gl.disable(gl.DEPTH_TEST);
      gl.bindVertexArray(sky);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      gl.bindVertexArray(null);
    }

    // The cube map of the environment the water reflects: 128 texels a face (0.7° a texel:
    // against 256 it changed the picture by 0.2 of 255 on average, and bakes 4 times faster),
    // mipmapped so that the reflection of a rippled surface averages rather than sparkles.
    if (floatTargets) {
      const size = 128;
      const cube = gl.createTexture();
      gl.activeTexture(gl.TEXTURE3);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube);
      gl.texStorage2D(gl.TEXTURE_CUBE_MAP, Math.log2(size) + 1, gl.RGBA16F, size, size);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.viewport(0, 0, size, size);
      // Each face's direction, and the directions of its texture's s and t axes (the cube
      // map's convention: texel row 0 is t = −1, the framebuffer's bottom row).
      const faces = [
        [[1, 0, 0], [0, 0, -1], [0, -1, 0]], [[-1, 0, 0], [0, 0, 1], [0, -1, 0]],
        [[0, 1, 0], [1, 0, 0], [0, 0, 1]], [[0, -1, 0], [1, 0, 0], [0, 0, -1]],
        [[0, 0, 1], [1, 0, 0], [0, -1, 0]], [[0, 0, -1], [-1, 0, 0], [0, -1, 0]],
      ];
      faces.forEach(([forward, s, t], face) => {
        gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, cube, 0);
        drawEnvironment(forward, s, t, false);
      });
      gl.generateMipmap(gl.TEXTURE_CUBE_MAP);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    }

    // The background for the current camera, baked when the camera or the canvas changes.
    let background = null;
    let backgroundKey = '';
    function bakeBackground(camera, width, height, key) {
      if (!background || background.width !== width || background.height !== height) {
        if (background) gl.deleteTexture(background.texture);
        background = { width, height, texture: texture(4, gl.RGBA8, width, height, gl.RGBA, null, gl.NEAREST, gl.CLAMP_TO_EDGE) };
      }
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, background.texture, 0);
      gl.viewport(0, 0, width, height);
      const half = Math.tan(FOV / 2);
      drawEnvironment(camera.forward, vec.scale(camera.right, half * width / height), vec.scale(camera.up, half), true);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      backgroundKey = key;
    }

    function vertexArray(prog, attribute, size, data) {
      const vao = gl.createVertexArray();
      gl.bindVertexArray(vao);
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, data.length ? gl.STATIC_DRAW : gl.DYNAMIC_DRAW);
      const at = prog.attribute(attribute);
      gl.enableVertexAttribArray(at);
      gl.vertexAttribPointer(at, size, gl.FLOAT, false, 0, 0);
      return { vao, buffer, buffers: [buffer] };
    }
    let water = null;
    let walls = null;
    let wallVertices = 0;
    let waterIndices = 0;
    const splash = vertexArray(programs.splash, 'aPosition', 3, new Float32Array(0));
    let splashCount = 0;

    let b = null;
    let orbit = null;
    let relief = 1;
    let lastViewProjection = null; // the last frame's, for project()

    // The mesh for N x M cells: a vertex per cell centre and a ring on the walls, (N + 2) x
    // (M + 2), two triangles per square; and the four walls as quads from the floor up.
    function setBlob(next) {
      b = next;
      for (const old of [water, walls]) {
        if (!old) continue;
        gl.deleteVertexArray(old.vao);
        for (const buffer of old.buffers) gl.deleteBuffer(buffer);
      }
      const n = b.columns + 2;
      const m = b.rows + 2;
      const grid = new Float32Array(2 * n * m);
      for (let j = 0; j < m; j++) for (let i = 0; i < n; i++) grid.set([i, j], 2 * (j * n + i));
      // A triangle strip per row of squares, split by the restart index (always on in WebGL2).
      const indices = new Uint32Array((2 * n + 1) * (m - 1));
      let k = 0;
      for (let j = 0; j + 1 < m; j++) {
        for (let i = 0; i < n; i++) {
          indices[k++] = j * n + i;
          indices[k++] = (j + 1) * n + i;
        }
        indices[k++] = 0xffffffff;
      }
      water = vertexArray(programs.water, 'aVertex', 2, grid);
      water.buffers.push(gl.createBuffer());
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, water.buffers[1]);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
      waterIndices = indices.length;
      const ring = [];
      const side = (from, to, steps) => {
        for (let s = 0; s < steps; s++) {
          const p = [from[0] + (to[0] - from[0]) * s / steps, from[1] + (to[1] - from[1]) * s / steps];
          const q = [from[0] + (to[0] - from[0]) * (s + 1) / steps, from[1] + (to[1] - from[1]) * (s + 1) / steps];
          ring.push(...p, 1, ...p, 0, ...q, 1, ...q, 1, ...p, 0, ...q, 0);
        }
      };
      side([0, 0], [n - 1, 0], n - 1);
      side([n - 1, 0], [n - 1, m - 1], m - 1);
      side([n - 1, m - 1], [0, m - 1], n - 1);
      side([0, m - 1], [0, 0], m - 1);
      walls = vertexArray(programs.wall, 'aVertex', 3, new Float32Array(ring));
      wallVertices = ring.length / 3;
      gl.bindVertexArray(null);
      if (heights) gl.deleteTexture(heights);
      heights = texture(0, gl.R32F, b.columns, b.rows, gl.RED, null, gl.NEAREST, gl.CLAMP_TO_EDGE);
      if (foamTexture) gl.deleteTexture(foamTexture);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      foamTexture = texture(5, gl.R8, b.columns, b.rows, gl.RED, null, gl.NEAREST, gl.CLAMP_TO_EDGE);
      orbit = paperView(b, canvas.width / canvas.height);
    }

    // This frame's heights (metres from the rest level, N·M row-major), splash points (the
    // core's x, y, slice in quanta) and foam cover (0..255 per cell).
    function upload(filled, points, count, foam) {
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, heights);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, b.columns, b.rows, gl.RED, gl.FLOAT, filled);
      gl.activeTexture(gl.TEXTURE5);
      gl.bindTexture(gl.TEXTURE_2D, foamTexture);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, b.columns, b.rows, gl.RED, gl.UNSIGNED_BYTE, foam);
      const positions = new Float32Array(3 * count);
      for (let p = 0; p < count; p++) {
        positions[3 * p] = points[3 * p] * b.quantum;
        positions[3 * p + 1] = b.rest + relief * points[3 * p + 1] * b.quantum;
        positions[3 * p + 2] = (points[3 * p + 2] + 0.5) / b.slices * b.lengthZ;
      }
      gl.bindBuffer(gl.ARRAY_BUFFER, splash.buffer);
      gl.bufferData(gl.ARRAY_BUFFER, positions, gl.DYNAMIC_DRAW);
      splashCount = count;
    }

    function render() {
      if (!b || gl.isContextLost()) return;
      const width = canvas.width;
      const height = canvas.height;
      const camera = cameraOf(orbit, b);
      const key = [orbit.bearing, orbit.elevation, orbit.distance, width, height].join();
      if (key !== backgroundKey) bakeBackground(camera, width, height, key);
      const reach = Math.hypot(b.lengthX, b.lengthZ, b.rest);
      const near = Math.max(1e-3, (orbit.distance - reach) * 0.5, orbit.distance * 0.01);
      const viewProjection = multiply(perspective(FOV, width / height, near, orbit.distance + 4 * reach),
        lookFrom(camera.eye, camera.right, camera.up, camera.forward));
      lastViewProjection = viewProjection;
      gl.viewport(0, 0, width, height);
      gl.clearColor(0.02, 0.03, 0.05, 1);
      gl.clearDepth(1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LEQUAL);
      gl.depthMask(true);
      gl.activeTexture(gl.TEXTURE5);
      gl.bindTexture(gl.TEXTURE_2D, foamTexture);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, heights);
      const common = (prog) => {
        const u = prog.u;
        gl.useProgram(prog.p);
        if (u.uEye) gl.uniform3fv(u.uEye, camera.eye);
        if (u.uSun) gl.uniform3fv(u.uSun, sun);
        if (u.uLength) gl.uniform2f(u.uLength, b.lengthX, b.lengthZ);
        if (u.uRest) gl.uniform1f(u.uRest, b.rest);
        // Optical depth (1.6, 0.55, 0.35) over the rest depth, per metre (WaterOptics).
        if (u.uAbsorption) gl.uniform3f(u.uAbsorption, 1.6 / b.rest, 0.55 / b.rest, 0.35 / b.rest);
        // A floor tile is 8 mesh cells along x (WaterOptics::floor_tile_cells).
        if (u.uInverseTile) gl.uniform1f(u.uInverseTile, b.columns / (8 * b.lengthX));
        if (u.uViewProjection) gl.uniformMatrix4fv(u.uViewProjection, false, viewProjection);
        if (u.uRelief) gl.uniform1f(u.uRelief, relief);
        return u;
      };
      common(programs.water);
      gl.bindVertexArray(water.vao);
      gl.drawElements(gl.TRIANGLE_STRIP, waterIndices, gl.UNSIGNED_INT, 0);
      common(programs.wall);
      gl.bindVertexArray(walls.vao);
      gl.drawArrays(gl.TRIANGLES, 0, wallVertices);
      // The background last, at the far plane: only where the tank left the depth buffer clear.
      gl.useProgram(programs.background.p);
      gl.activeTexture(gl.TEXTURE4);
      gl.bindTexture(gl.TEXTURE_2D, background.texture);
      gl.depthMask(false);
      gl.bindVertexArray(sky);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      const halfHeight = Math.tan(FOV / 2);
      if (splashCount > 0) {
        const s = common(programs.splash);
        const focal = height / 2 / halfHeight;
        gl.uniform1f(s.uFocal, focal);
        // RenderOptions' splash_radius_cells and splash_max_radius_of_height.
        gl.uniform1f(s.uRadius, 0.8 * Math.min(b.lengthX / b.columns, b.lengthZ / b.rows));
        gl.uniform1f(s.uCap, Math.max(0.009 * height, 1.5));
        gl.uniform3f(s.uColor, 1.0, 0.96, 0.82);
        gl.uniform1f(s.uOpacity, 0.85);
        gl.enable(gl.BLEND);
        gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
        gl.bindVertexArray(splash.vao);
        gl.drawArrays(gl.POINTS, 0, splashCount);
        gl.disable(gl.BLEND);
      }
      gl.bindVertexArray(null);
    }

    // Waits for the GPU to finish the frame (a one-pixel read), for honest timings.
    const pixel = new Uint8Array(4);
    const finish = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);

    const debug = gl.getExtension('WEBGL_debug_renderer_info');
    return {
      setBlob, upload, render, finish,
      renderer: String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER)),
      setupMs: performance.now() - started,
      setRelief: (r) => { relief = r; },
      relief: () => relief,
      // The ray from the eye through canvas pixel (px, py) (pixel centres at +0.5), for picking.
      ray(px, py) {
        if (!orbit) return null;
        const c = cameraOf(orbit, b);
        const half = Math.tan(FOV / 2);
        const sx = (2 * px / canvas.width - 1) * half * canvas.width / canvas.height;
        const sy = (1 - 2 * py / canvas.height) * half;
        return { eye: c.eye, dir: vec.unit(vec.add(c.forward, vec.add(vec.scale(c.right, sx), vec.scale(c.up, sy)))), relief };
      },
      // The canvas pixel at which the last frame's view-projection put world point p.
      project(p) {
        if (!lastViewProjection) return null;
        const m = lastViewProjection;
        const clip = [0, 1, 2, 3].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
        return [(clip[0] / clip[3] + 1) / 2 * canvas.width, (1 - clip[1] / clip[3]) / 2 * canvas.height];
      },
      // Orbit by (dx, dy) pixels, zoom by a wheel's delta, or go back to the paper's view.
      orbitBy(dx, dy) {
        if (!orbit) return;
        orbit.bearing -= dx * 0.3 * DEG;
        orbit.elevation = Math.min(88 * DEG, Math.max(2 * DEG, orbit.elevation + dy * 0.3 * DEG));
      },
      zoomBy(delta) {
        if (!orbit) return;
        const radius = Math.hypot(b.lengthX, b.lengthZ) / 2;
        orbit.distance = Math.min(40 * radius, Math.max(0.1 * radius, orbit.distance * Math.exp(delta * 0.001)));
      },
      resetView() { if (b) orbit = paperView(b, canvas.width / canvas.height); },
      // Bearing and elevation in degrees, distance in metres.
      camera: () => (orbit ? `${(orbit.bearing / DEG).toFixed(1)},${(orbit.elevation / DEG).toFixed(1)},${orbit.distance.toFixed(3)}` : ''),
      // The eye at `bearing` and `elevation` (degrees), `zoom` times the paper view's distance.
      orbitTo(bearing, elevation, zoom) {
        if (!orbit) return;
        const paper = paperView(b, canvas.width / canvas.height);
        orbit.bearing = bearing * DEG;
        orbit.elevation = Math.min(88 * DEG, Math.max(2 * DEG, elevation * DEG));
        orbit.distance = paper.distance * zoom;
      },
    };
  }

  // ---------------------------------------------------------------- the loop
  let orbitMoved = false; // the camera moved since the last 3D frame
  let frames = 0;
  let fpsSince = 0;
  let fps = 0;
  let previous = 0;
  function loop(now) {
    if (blob && playing) {
      const dt = previous ? Math.min(0.1, (now - previous) / 1000) : 0;
      const speed = ws.ws_speed_q16() / 65536;
      // Real time: one stored frame per frame_dt seconds.
      tau += dt / Math.max(speed * blob.frameDt, 1e-9);
      if (tau > blob.clockEnd) {
        if ($('loop').checked) tau = 0; else { tau = blob.clockEnd; playing = false; }
      }
      draw();
      frames++;
    } else if (orbitMoved && view3d && blob) {
      scene.render();
      orbitMoved = false;
      setReport('camera', scene.camera());
    }
    previous = now;
    if (now - fpsSince >= 1000) {
      fps = frames * 1000 / (now - fpsSince || 1);
      frames = 0;
      fpsSince = now;
    }
    $('play').textContent = playing ? 'pause' : 'play';
    if (blob) {
      $('stats').textContent = `${fps.toFixed(0)} frames/s shown; last frame: core ${lastCore.toFixed(2)} ms, ` +
        `${view3d ? 'WebGL' : 'shading and canvas'} ${lastDraw.toFixed(2)} ms; ${ws.ws_empty_cells()} empty cells`;
    }
    requestAnimationFrame(loop);
  }

  // ---------------------------------------------------------------- self-test and bench
  const FNV_PRIME = 0x100000001b3n;
  const MASK = 0xffffffffffffffffn;

  // FNV-1a 64 of every height at every clock: the digest of tests/tests/it/determinism.rs.
  function selftest() {
    const clocks = (params.get('clocks') ?? '').split(',').filter((s) => s !== '').map(Number);
    if (clocks.length === 0 || clocks.some((c) => !Number.isInteger(c) || c < 0)) {
      throw new Error('selftest needs clocks=C1,C2,... (Q16.16 bits, integers >= 0)');
    }
    let h = 0xcbf29ce484222325n;
    for (const c of clocks) {
      const ptr = ws.ws_frame(c >>> 0);
      if (ptr === 0) throw new Error(coreMessage());
      for (const b of bytesAt(ptr, blob.columns * blob.rows * 2)) {
        h = ((h ^ BigInt(b)) * FNV_PRIME) & MASK;
      }
    }
    setReport('clocks', clocks.join(','));
    setReport('digest', `0x${h.toString(16).padStart(16, '0')}`);
  }

  // The scripted disturbance sequence of tests/goldens/src/disturb.rs replayed by the wasm
  // core on the loaded tiny fixture: its digest, for the test to compare with GOLDEN_DISTURBANCE.
  function replayDisturbances() {
    const status = ws.ws_disturb_replay();
    if (status !== 0) throw new Error(`disturbance replay (${STATUS[status] ?? status}): ${coreMessage()}`);
    const digest = BigInt.asUintN(64, BigInt(ws.ws_disturb_digest()));
    setReport('disturbance_digest', `0x${digest.toString(16).padStart(16, '0')}`);
  }

  function bench(count) {
    let core = 0;
    const start = performance.now();
    for (let i = 0; i < count; i++) {
      tau = blob.clockEnd * i / count;
      draw(true);
      core += lastCore;
    }
    const elapsed = performance.now() - start;
    setReport('bench_view', view3d ? '3d' : '2d');
    setReport('bench_frames', count);
    setReport('bench_ms', elapsed.toFixed(1));
    setReport('bench_fps', (count * 1000 / elapsed).toFixed(1));
    setReport('core_ms', (core / count).toFixed(3));
    setReport('draw_ms', ((elapsed - core) / count).toFixed(3));
  }

  // Plays for `ms` with the requestAnimationFrame loop and reports the frames it drew per
  // second (at most the display's refresh rate).
  function measureShown(ms) {
    return new Promise((resolve) => {
      tau = 0;
      playing = true;
      let start = null;
      let from = 0;
      const tick = (now) => {
        if (start === null) {
          start = now;
          from = drawn;
        }
        if (now - start < ms) {
          requestAnimationFrame(tick);
          return;
        }
        setReport('shown_ms', (now - start).toFixed(0));
        setReport('shown_fps', ((drawn - from) * 1000 / (now - start)).toFixed(1));
        resolve();
      };
      requestAnimationFrame(tick);
    });
  }

  // ---------------------------------------------------------------- the views
  // The 3D view if asked for and WebGL2 works, else the 2D one; redrawn at once.
  function setView(want3d) {
    view3d = want3d && scene !== null;
    $('view3d').checked = view3d;
    $('scene').hidden = !view3d;
    $('surface').hidden = view3d;
    setReport('view', view3d ? '3d' : '2d');
    draw();
  }

  // Drag to orbit, the wheel to zoom, a double click for the paper's view.
  function wireOrbit(canvas) {
    let last = null;
    canvas.addEventListener('pointerdown', (e) => {
      last = [e.clientX, e.clientY];
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (!last || !scene) return;
      scene.orbitBy(e.clientX - last[0], e.clientY - last[1]);
      last = [e.clientX, e.clientY];
      orbitMoved = true;
    });
    const release = () => { last = null; };
    canvas.addEventListener('pointerup', release);
    canvas.addEventListener('pointercancel', release);
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      if (scene) scene.zoomBy(e.deltaMode === 1 ? e.deltaY * 33 : e.deltaY);
      orbitMoved = true;
    }, { passive: false });
    canvas.addEventListener('dblclick', () => { if (scene) scene.resetView(); orbitMoved = true; });
  }

  // The 3D view where WebGL2 works; otherwise a notice and the 2D view.
  function startScene() {
    const canvas = $('scene');
    canvas.addEventListener('webglcontextlost', (e) => {
      e.preventDefault();
      scene = null;
      $('view3d').disabled = true;
      showNotice('The WebGL2 context was lost: showing the 2D top-down view (reload the page for the 3D view).');
      setView(false);
    });
    const made = createScene(canvas);
    if (made instanceof Error) {
      $('view3d').disabled = true;
      showNotice(`${made.message}: showing the 2D top-down view.`);
      setReport('webgl2', 'missing');
    } else {
      scene = made;
      setReport('webgl2', scene.renderer.replace(/\s+/g, ' '));
      setReport('gl_setup_ms', scene.setupMs.toFixed(1));
    }
    if (scene) scene.setRelief(Number($('relief').value));
    setView(params.get('view') !== '2d');
  }

  // ---------------------------------------------------------------- start
  async function fetchBlob(name) {
    if (location.protocol === 'file:') {
      throw new Error(`?blob=${name}: a page opened from a file cannot fetch files; choose the blob ` +
        'with the file input, or serve it with `waveslice view BLOB`');
    }
    const url = new URL(name, location.href);
    if (url.origin !== location.origin) throw new Error(`?blob=${name} is not a file of this page's origin`);
    const response = await fetch(url);
    if (!response.ok) throw new Error(`cannot fetch ${name}: HTTP ${response.status} ${response.statusText}`);
    return new Uint8Array(await response.arrayBuffer());
  }

  function wireControls() {
    $('file').addEventListener('change', async (event) => {
      const file = event.target.files[0];
      if (!file) return;
      const bytes = new Uint8Array(await file.arrayBuffer());
      if (loadBlob(file.name, bytes)) {
        tau = 0;
        draw();
        setState('ready');
      }
    });
    for (const id of ['fluctuation', 'speed', 'policy']) $(id).addEventListener('change', applySettings);
    $('fluctuation').addEventListener('input', updateSettingsText);
    $('clock').addEventListener('input', () => { tau = Number($('clock').value); playing = false; draw(); });
    $('play').addEventListener('click', () => { playing = !playing; });
    $('relief').addEventListener('input', () => {
      $('relief-value').textContent = $('relief').value;
      if (scene) scene.setRelief(Number($('relief').value));
      draw();
    });
    $('view3d').addEventListener('change', () => setView($('view3d').checked));
    wireOrbit($('scene'));
    wireDisturb($('scene'));
    wireDisturb($('surface'));
    for (const id of ['disturb-radius', 'disturb-strength']) $(id).addEventListener('input', updateDisturbText);
    $('ticks').addEventListener('change', () => { setupDisturbance(); draw(); });
    $('disturb-calm').addEventListener('click', () => { if (disturb) ws.ws_disturb_clear(); draw(); });
    if (params.has('ticks')) $('ticks').value = params.get('ticks');
    $('show-splashes').addEventListener('change', draw);
    $('show-foam').addEventListener('change', draw);
    $('relief-value').textContent = $('relief').value;
  }

  async function start() {
    setReport('script_ms', performance.now().toFixed(1));
    if (params.has('shot')) document.body.classList.add('shot');
    wireControls();
    setState('loading');
    try {
      const t0 = performance.now();
      const bytes = await wasmBytes();
      let instance;
      try {
        // Synchronous: a few tens of milliseconds for this module, and no await between the
        // bytes and the first frame but the blob's fetch, so that headless Chromium's virtual
        // clock (--virtual-time-budget, which pauses only for network fetches) cannot run out
        // while the module compiles in the background.
        instance = new WebAssembly.Instance(new WebAssembly.Module(bytes), {});
      } catch (e) {
        if (!(e instanceof RangeError)) throw e;
        // Past the browser's limit for a synchronous compile on the main thread.
        instance = (await WebAssembly.instantiate(bytes, {})).instance;
      }
      ws = instance.exports;
      setReport('wasm_ms', (performance.now() - t0).toFixed(1));
    } catch (e) {
      showError(`the viewer's WebAssembly module did not load: ${e.message}`);
      return;
    }
    // After the module: the GPU's share of the setup (shader compiles, the environment map)
    // then overlaps the blob's fetch instead of slowing the module's compile.
    startScene();
    const name = params.get('blob');
    if (!name) {
      $('info').textContent = 'no blob loaded: choose a .wsb file';
      setState('idle');
      requestAnimationFrame(loop);
      return;
    }
    try {
      const t1 = performance.now();
      const bytes = await fetchBlob(name);
      if (!loadBlob(name, bytes)) return;
      setReport('blob_ms', (performance.now() - t1).toFixed(1));
      if (params.has('tau')) tau = Math.min(Math.max(Number(params.get('tau')) || 0, 0), blob.clockEnd);
      const orbit = (params.get('orbit') ?? '').split(',').map(Number);
      if (scene && orbit.length === 3 && orbit.every(Number.isFinite)) scene.orbitTo(...orbit);
      draw();
      if (params.has('selftest')) selftest();
      if (params.has('replay')) replayDisturbances();
      requestAnimationFrame(loop);
      if (params.has('bench')) {
        // Shown frames first: after seconds of back-to-back frames in one task, headless
        // Chromium grants requestAnimationFrame callbacks only rarely for a while.
        await measureShown(Math.max(100, Number(params.get('shown_ms')) || 2000));
        bench(Math.max(1, Math.min(100000, Number(params.get('bench')) || 100)));
      }
      if (params.has('selftest') || params.has('bench') || params.has('replay')) setState('done');
    } catch (e) {
      showError(e.message);
    }
  }

  start();
})();
