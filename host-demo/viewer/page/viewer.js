// waveslice viewer: plays a blob with the core built for wasm32-unknown-unknown and draws the
// shaded height field on a 2D canvas. No framework, no network but files of this page's origin.
//
// URL parameters (all optional):
//   blob=NAME        fetch NAME from this page's origin and play it (a served page)
//   tau=T            start at clock T (noise rows), paused with pause=1
//   shot=1           show the surface canvas alone (errors still show), for a screenshot
//   selftest=1       with clocks=C1,C2,... (Q16.16 bits): hash the heights at those clocks
//                    (FNV-1a 64 over i16 LE, row-major) and report digest=0x...
//   bench=N          play for shown_ms=MS (default 2000) and report shown_fps, the frames the
//                    requestAnimationFrame loop drew per second (capped by the display's
//                    refresh); then draw N frames back to back (core + shading + canvas) and
//                    report bench_fps, core_ms and draw_ms per frame. Needs real time, so not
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
    5: 'out of memory', 6: 'bad argument',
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
    const n = blob.columns;
    const m = blob.rows;
    const data = image.data;
    const dx = 2 * blob.lengthX / n;
    const dz = 2 * blob.lengthZ / m;
    let peak = 0;
    for (let i = 0; i < n * m; i++) peak = Math.max(peak, Math.abs(filled[i]));
    range = Math.max(range, peak, blob.quantum * 8);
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
        data[o] = (a[0] + (b[0] - a[0]) * f) * light + 230 * spec;
        data[o + 1] = (a[1] + (b[1] - a[1]) * f) * light + 235 * spec;
        data[o + 2] = (a[2] + (b[2] - a[2]) * f) * light + 240 * spec;
        data[o + 3] = 255;
      }
    }
    offCtx.putImageData(image, 0, 0);
  }

  function drawSplashes(ctx, w, h) {
    const count = ws.ws_splash_count();
    setReport('splash_points', count);
    if (!$('show-splashes').checked || count === 0) return;
    const points = new Int32Array(ws.memory.buffer, ws.ws_splashes(), count * 3);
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
  // One frame at the current clock: the core, then shading, the canvas and the splash points.
  function draw() {
    if (!blob) return;
    const t0 = performance.now();
    const { heights, empty } = frame(tau);
    const t1 = performance.now();
    fillHeights(heights, empty);
    shade();
    const surface = $('surface');
    const ctx = surface.getContext('2d');
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(off, 0, 0, surface.width, surface.height);
    drawSplashes(ctx, surface.width, surface.height);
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

  // ---------------------------------------------------------------- the loop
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
        `shading and canvas ${lastDraw.toFixed(2)} ms; ${ws.ws_empty_cells()} empty cells`;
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

  function bench(count) {
    let core = 0;
    const start = performance.now();
    for (let i = 0; i < count; i++) {
      tau = blob.clockEnd * i / count;
      draw();
      core += lastCore;
    }
    const elapsed = performance.now() - start;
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
    $('relief').addEventListener('input', () => { $('relief-value').textContent = $('relief').value; draw(); });
    $('show-splashes').addEventListener('change', draw);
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
      draw();
      if (params.has('selftest')) selftest();
      requestAnimationFrame(loop);
      if (params.has('bench')) {
        // Shown frames first: after seconds of back-to-back frames in one task, headless
        // Chromium grants requestAnimationFrame callbacks only rarely for a while.
        await measureShown(Math.max(100, Number(params.get('shown_ms')) || 2000));
        bench(Math.max(1, Math.min(100000, Number(params.get('bench')) || 100)));
      }
      if (params.has('selftest') || params.has('bench')) setState('done');
    } catch (e) {
      showError(e.message);
    }
  }

  start();
})();
