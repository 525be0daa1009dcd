// Client-side playback of a heavy-top trajectory (an anywidget ES module, no dependencies).
//
// The kernel sends the whole run once: `frames` holds float32 records
// [t, phi, theta, psi, b1x, b1y, b1z, b3x, b3y, b3z] (b1, b3 = body axes in inertial components, z up)
// and `ghost` optional float32 [x, y, z] points of a reference axis-tip path.  Everything after that
// happens here: requestAnimationFrame advances the frame in real time (times `speed`), draws the top
// in an orthographic 3D view with the trace of its axis tip, and the Euler angles against time with a
// cursor.  `frame` is synced both ways (scrubbing from Python or from the range input); `fps` reports
// the measured drawing rate about once a second.

const FIELDS = 10;
const W3D = 440; // width of the 3D pane [CSS px]
const WPLOT = 480; // width of the angle plots
const H = 440;
const AXIS_LENGTH = 1.0; // the drawn axis, pivot to tip (the trace is of this tip)
const DISC_AT = 0.62; // disc centre along the axis
const DISC_RADIUS = 0.3;
const COLOURS = { trace: "#1565c0", ghost: "#b0bec5", body: "#455a64", disc: "rgba(255, 183, 77, 0.55)",
  mark: "#c62828", grid: "#cfd8dc", text: "#37474f", cursor: "#ff6f00" };

function floats(view) {
  // A Bytes trait arrives as a DataView; copy so the Float32Array is aligned whatever its offset.
  if (!view || !view.byteLength) { return new Float32Array(0); }
  const start = view.byteOffset || 0;
  return new Float32Array(view.buffer.slice(start, start + view.byteLength));
}

function niceStep(span, n) {
  const raw = span / Math.max(n, 1);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) { if (m * mag >= raw) { return m * mag; } }
  return 10 * mag;
}

function fmt(v) {
  const a = Math.abs(v);
  if (a >= 1000) { return v.toFixed(0); }
  if (a >= 10) { return v.toFixed(0); }
  return (Math.round(v * 10) / 10).toString();
}

function render({ model, el }) {
  el.classList.add("dyncourse-top");
  const bar = document.createElement("div");
  bar.className = "dct-bar";
  const play = document.createElement("button");
  play.className = "dct-play";
  play.type = "button";
  const scrub = document.createElement("input");
  scrub.type = "range";
  scrub.className = "dct-scrub";
  scrub.min = "0";
  scrub.step = "1";
  scrub.setAttribute("aria-label", "frame");
  const clock = document.createElement("span");
  clock.className = "dct-time";
  const speedSel = document.createElement("select");
  speedSel.className = "dct-speed";
  speedSel.setAttribute("aria-label", "playback speed");
  for (const s of [0.05, 0.1, 0.25, 0.5, 1, 2]) {
    const o = document.createElement("option");
    o.value = String(s);
    o.textContent = `${s}× real time`;
    speedSel.appendChild(o);
  }
  const fpsEl = document.createElement("span");
  fpsEl.className = "dct-fps";
  const title = document.createElement("span");
  title.className = "dct-title";
  bar.append(play, scrub, clock, speedSel, fpsEl, title);

  const canvas = document.createElement("canvas");
  canvas.className = "dct-canvas";
  const dpr = window.devicePixelRatio || 1;
  canvas.dataset.draws = "0";
  el.append(bar, canvas);
  const ctx = canvas.getContext("2d");
  // Where the angle plots sit: beside the 3D view when the notebook is wide enough for both, under
  // it otherwise (a small screen, the file browser open), so that nothing is cut off at the right.
  let plotX = W3D, plotY = 0, stacked = null;

  function layoutCanvas() {
    const width = el.clientWidth || (W3D + WPLOT);
    const stack = width < W3D + WPLOT + 2;
    if (stack === stacked) { return false; }
    stacked = stack;
    [plotX, plotY] = stack ? [0, H] : [W3D, 0];
    const w = stack ? Math.max(W3D, WPLOT) : W3D + WPLOT, h = stack ? 2 * H : H;
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
    canvas.style.width = `${w}px`;
    canvas.style.height = `${h}px`;
    canvas.dataset.layout = stack ? "stacked" : "side";
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return true;
  }
  layoutCanvas();

  let data = new Float32Array(0);
  let ghost = new Float32Array(0);
  let n = 0;
  let pos = 0; // fractional frame
  let playing = false;
  let lastTs = null;
  let rafId = null;
  let draws = 0;
  let windowStart = null;
  let windowDraws = 0;
  let lastSync = 0;
  let az = (-55 * Math.PI) / 180;
  let el3 = (18 * Math.PI) / 180;
  let plots = null; // offscreen canvas with the angle plots
  let plotGeom = null;

  const get = (i, k) => data[i * FIELDS + k];

  function project(x, y, z) {
    // Orthographic view from azimuth az, elevation el3; screen x right, y up.
    const ca = Math.cos(az), sa = Math.sin(az), ce = Math.cos(el3), se = Math.sin(el3);
    const u = -sa * x + ca * y;
    const v = -se * ca * x - se * sa * y + ce * z;
    const scale = 185;
    return [W3D / 2 + scale * u, H * 0.76 - scale * v];
  }

  function polyline(points, colour, width, dash) {
    if (points.length < 2) { return; }
    ctx.beginPath();
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    ctx.moveTo(points[0][0], points[0][1]);
    for (let k = 1; k < points.length; k++) { ctx.lineTo(points[k][0], points[k][1]); }
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function text(s, x, y, colour, align) {
    ctx.fillStyle = colour || COLOURS.text;
    ctx.textAlign = align || "left";
    ctx.fillText(s, x, y);
  }

  function draw3d(i) {
    ctx.clearRect(0, 0, W3D, H);
    ctx.font = "12px sans-serif";
    // Horizontal circle through the pivot, the vertical, and the inertial x, y axes.
    const ring = [];
    for (let k = 0; k <= 72; k++) {
      const a = (2 * Math.PI * k) / 72;
      ring.push(project(Math.cos(a), Math.sin(a), 0));
    }
    polyline(ring, COLOURS.grid, 1, [4, 4]);
    polyline([project(0, 0, -0.2), project(0, 0, 1.15)], COLOURS.grid, 1, [6, 4]);
    polyline([project(0, 0, 0), project(0.4, 0, 0)], COLOURS.grid, 1.5);
    polyline([project(0, 0, 0), project(0, 0.4, 0)], COLOURS.grid, 1.5);
    let p = project(0.46, 0, 0); text("x", p[0], p[1], "#90a4ae", "center");
    p = project(0, 0.46, 0); text("y", p[0], p[1], "#90a4ae", "center");
    p = project(0, 0, 1.2); text("z (up)", p[0], p[1], "#90a4ae", "center");
    if (!n) { return; }
    // Reference path (when a student's run is shown) and this run's tip path so far.
    if (ghost.length >= 6) {
      const g = [];
      for (let k = 0; k < ghost.length; k += 3) { g.push(project(ghost[k], ghost[k + 1], ghost[k + 2])); }
      polyline(g, COLOURS.ghost, 1.5);
    }
    const trace = [];
    for (let k = 0; k <= i; k++) {
      trace.push(project(AXIS_LENGTH * get(k, 7), AXIS_LENGTH * get(k, 8), AXIS_LENGTH * get(k, 9)));
    }
    polyline(trace, COLOURS.trace, 1.5);
    // The body: a cone from the pivot to a disc, with body-fixed generators so the spin shows.
    const b1 = [get(i, 4), get(i, 5), get(i, 6)];
    const b3 = [get(i, 7), get(i, 8), get(i, 9)];
    const b2 = [b3[1] * b1[2] - b3[2] * b1[1], b3[2] * b1[0] - b3[0] * b1[2], b3[0] * b1[1] - b3[1] * b1[0]];
    const c = b3.map((v) => DISC_AT * v);
    const rim = (a) => {
      const ca = Math.cos(a) * DISC_RADIUS, sa = Math.sin(a) * DISC_RADIUS;
      return project(c[0] + ca * b1[0] + sa * b2[0], c[1] + ca * b1[1] + sa * b2[1], c[2] + ca * b1[2] + sa * b2[2]);
    };
    const disc = [];
    for (let k = 0; k <= 48; k++) { disc.push(rim((2 * Math.PI * k) / 48)); }
    ctx.beginPath();
    ctx.moveTo(disc[0][0], disc[0][1]);
    for (const q of disc) { ctx.lineTo(q[0], q[1]); }
    ctx.fillStyle = COLOURS.disc;
    ctx.fill();
    polyline(disc, COLOURS.body, 1.5);
    const o = project(0, 0, 0);
    for (let k = 0; k < 8; k++) {
      const q = rim((2 * Math.PI * k) / 8);
      polyline([o, q], k === 0 ? COLOURS.mark : COLOURS.body, k === 0 ? 2 : 1);
    }
    polyline([project(c[0], c[1], c[2]), rim(0)], COLOURS.mark, 2.5);
    const tip = project(AXIS_LENGTH * b3[0], AXIS_LENGTH * b3[1], AXIS_LENGTH * b3[2]);
    polyline([o, tip], "#263238", 3);
    ctx.beginPath();
    ctx.fillStyle = COLOURS.trace;
    ctx.arc(tip[0], tip[1], 4, 0, 2 * Math.PI);
    ctx.fill();
    ctx.beginPath();
    ctx.fillStyle = "#263238";
    ctx.arc(o[0], o[1], 4, 0, 2 * Math.PI);
    ctx.fill();
    text("drag to turn the view", 8, H - 10, "#90a4ae");
  }

  function buildPlots() {
    // Drawn once per trajectory; each frame only blits it and adds the cursor.
    plots = document.createElement("canvas");
    plots.width = Math.round(WPLOT * dpr);
    plots.height = Math.round(H * dpr);
    const g = plots.getContext("2d");
    g.scale(dpr, dpr);
    g.font = "11px sans-serif";
    const left = 62, right = WPLOT - 12, top = 14, bottom = H - 34, gap = 26;
    const h = (bottom - top - 2 * gap) / 3;
    const tEnd = n ? get(n - 1, 0) : 1;
    const panels = [];
    const names = ["φ precession [deg]", "θ nutation [deg]", "ψ spin [deg]"];
    for (let j = 0; j < 3; j++) {
      const y0 = top + j * (h + gap);
      let lo = Infinity, hi = -Infinity;
      for (let k = 0; k < n; k++) {
        const v = (get(k, 1 + j) * 180) / Math.PI;
        if (v < lo) { lo = v; }
        if (v > hi) { hi = v; }
      }
      if (!isFinite(lo)) { lo = 0; hi = 1; }
      if (hi - lo < 1e-6) { lo -= 1; hi += 1; }
      const pad = 0.08 * (hi - lo);
      lo -= pad; hi += pad;
      const ty = (v) => y0 + h - ((v - lo) / (hi - lo)) * h;
      const tx = (t) => left + (t / (tEnd || 1)) * (right - left);
      panels.push({ y0, h, lo, hi, ty, tx });
      g.strokeStyle = COLOURS.grid;
      g.lineWidth = 1;
      g.strokeRect(left, y0, right - left, h);
      const step = niceStep(hi - lo, 3);
      g.fillStyle = COLOURS.text;
      g.textAlign = "right";
      for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
        g.beginPath();
        g.moveTo(left - 4, ty(v));
        g.lineTo(left, ty(v));
        g.stroke();
        g.fillText(fmt(v), left - 6, ty(v) + 4);
      }
      g.textAlign = "left";
      g.fillText(names[j], left + 6, y0 + 12);
      g.beginPath();
      g.strokeStyle = ["#1565c0", "#c62828", "#2e7d32"][j];
      g.lineWidth = 1.5;
      for (let k = 0; k < n; k++) {
        const x = tx(get(k, 0)), y = ty((get(k, 1 + j) * 180) / Math.PI);
        if (k === 0) { g.moveTo(x, y); } else { g.lineTo(x, y); }
      }
      g.stroke();
    }
    const tStep = niceStep(tEnd || 1, 5);
    const last = panels[2];
    g.fillStyle = COLOURS.text;
    g.textAlign = "center";
    for (let t = 0; t <= tEnd + 1e-9; t += tStep) {
      g.fillText(fmt(t), last.tx(t), last.y0 + last.h + 14);
    }
    g.fillText("t [s]", (left + right) / 2, H - 6);
    plotGeom = { panels, left, right };
  }

  function drawPlots(i) {
    ctx.clearRect(plotX, plotY, WPLOT, H);
    if (plots) { ctx.drawImage(plots, plotX, plotY, WPLOT, H); }
    if (!n || !plotGeom) { return; }
    const t = get(i, 0);
    for (let j = 0; j < 3; j++) {
      const P = plotGeom.panels[j];
      const x = plotX + P.tx(t);
      ctx.beginPath();
      ctx.strokeStyle = COLOURS.cursor;
      ctx.lineWidth = 1;
      ctx.moveTo(x, plotY + P.y0);
      ctx.lineTo(x, plotY + P.y0 + P.h);
      ctx.stroke();
      ctx.beginPath();
      ctx.fillStyle = COLOURS.cursor;
      ctx.arc(x, plotY + P.ty((get(i, 1 + j) * 180) / Math.PI), 3, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  function frameIndex() { return Math.max(0, Math.min(n - 1, Math.floor(pos))); }

  function draw() {
    const i = frameIndex();
    draw3d(i);
    drawPlots(i);
    draws += 1;
    canvas.dataset.draws = String(draws);
    canvas.dataset.frame = String(i);
    scrub.value = String(i);
    const tEnd = n ? get(n - 1, 0) : 0;
    clock.textContent = n ? `t = ${get(i, 0).toFixed(2)} s / ${tEnd.toFixed(1)} s` : "no trajectory";
  }

  function syncFrame(force) {
    const now = performance.now();
    if (!force && now - lastSync < 500) { return; }
    lastSync = now;
    model.set("frame", frameIndex());
    model.save_changes();
  }

  function tick(ts) {
    rafId = null;
    if (!playing || n < 2) { return; }
    if (lastTs !== null) {
      const dtSim = (get(n - 1, 0) - get(0, 0)) / (n - 1);
      pos += (((ts - lastTs) / 1000) * Number(model.get("speed") || 1)) / (dtSim || 1);
      if (pos > n - 1) {
        if (model.get("loop")) { pos = 0; } else { pos = n - 1; setPlaying(false); }
      }
    }
    lastTs = ts;
    draw();
    // Frames per second over windows of about one second.
    windowDraws += 1;
    if (windowStart === null) { windowStart = ts; windowDraws = 0; }
    if (ts - windowStart >= 1000) {
      const fps = (1000 * windowDraws) / (ts - windowStart);
      fpsEl.textContent = `${fps.toFixed(0)} fps`;
      canvas.dataset.fps = fps.toFixed(1);
      model.set("fps", fps);
      windowStart = ts;
      windowDraws = 0;
      syncFrame(true);
    }
    if (playing) { rafId = requestAnimationFrame(tick); }
  }

  function setPlaying(on) {
    playing = on;
    play.textContent = on ? "❚❚ pause" : "▶ play";
    play.setAttribute("aria-pressed", on ? "true" : "false");
    if (model.get("playing") !== on) { model.set("playing", on); }
    if (on) {
      lastTs = null;
      windowStart = null;
      if (pos >= n - 1) { pos = 0; }
      if (rafId === null) { rafId = requestAnimationFrame(tick); }
    } else {
      syncFrame(true);
    }
    model.save_changes();
  }

  function load() {
    data = floats(model.get("frames"));
    n = Math.min(model.get("n_frames") || 0, Math.floor(data.length / FIELDS));
    ghost = floats(model.get("ghost"));
    scrub.max = String(Math.max(n - 1, 0));
    pos = Math.min(Math.max(model.get("frame") || 0, 0), Math.max(n - 1, 0));
    title.textContent = model.get("label") || "";
    buildPlots();
    draw();
  }

  const onFrames = () => load();
  const onFrame = () => {
    const f = model.get("frame");
    if (f !== frameIndex()) { pos = Math.min(Math.max(f, 0), Math.max(n - 1, 0)); draw(); }
  };
  const onPlaying = () => { if (model.get("playing") !== playing) { setPlaying(model.get("playing")); } };
  const onSpeed = () => { speedSel.value = String(model.get("speed")); };
  const onLabel = () => { title.textContent = model.get("label") || ""; };
  model.on("change:frames", onFrames);
  model.on("change:ghost", onFrames);
  model.on("change:frame", onFrame);
  model.on("change:playing", onPlaying);
  model.on("change:speed", onSpeed);
  model.on("change:label", onLabel);

  play.addEventListener("click", () => setPlaying(!playing));
  scrub.addEventListener("input", () => {
    pos = Number(scrub.value);
    draw();
    syncFrame(false);
  });
  scrub.addEventListener("change", () => syncFrame(true));
  speedSel.addEventListener("change", () => {
    model.set("speed", Number(speedSel.value));
    model.save_changes();
  });
  let dragFrom = null;
  canvas.addEventListener("pointerdown", (ev) => {
    if (ev.offsetX < W3D && ev.offsetY < H) { dragFrom = [ev.clientX, ev.clientY, az, el3]; canvas.setPointerCapture(ev.pointerId); }
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!dragFrom) { return; }
    az = dragFrom[2] - (ev.clientX - dragFrom[0]) * 0.01;
    el3 = Math.max(-1.4, Math.min(1.4, dragFrom[3] + (ev.clientY - dragFrom[1]) * 0.01));
    if (!playing) { draw(); }
  });
  canvas.addEventListener("pointerup", () => { dragFrom = null; });

  const resizeObserver = new ResizeObserver(() => { if (layoutCanvas()) { draw(); } });
  resizeObserver.observe(el);

  onSpeed();
  load();
  setPlaying(Boolean(model.get("playing")));
  return () => {
    playing = false;
    resizeObserver.disconnect();
    if (rafId !== null) { cancelAnimationFrame(rafId); }
    model.off("change:frames", onFrames);
    model.off("change:ghost", onFrames);
    model.off("change:frame", onFrame);
    model.off("change:playing", onPlaying);
    model.off("change:speed", onSpeed);
    model.off("change:label", onLabel);
  };
}

export default { render };
