// The pole-zero plotter's responses drawn in the browser while a pole or zero is dragged (an anywidget
// ES module, no dependencies).
//
// bqplot moves the dragged point itself and tells the kernel, which computes the new responses with
// python-control and sends them back: a round trip per mouse move.  Here the same responses are
// computed from the poles and zeros the moment the drag message leaves, and set on the two response
// lines; the kernel's answer replaces them when it arrives.  A transfer function with distinct poles is
// a sum of first-order terms, G(s) = D + sum_i r_i / (s - p_i) with r_i = N(p_i) / prod_{j != i}(p_i - p_j),
// so g(t) = sum_i r_i exp(p_i t) and the step response is D + sum_i r_i (exp(p_i t) - 1) / p_i.  Poles
// that (nearly) coincide are left to the kernel.  The time and frequency grids follow the kernel's rules
// (dyncourse/widgets/pole_zero_model.py: response_horizon, frequency_grid).

const cx = (re, im = 0) => ({ re, im });
const add = (a, b) => cx(a.re + b.re, a.im + b.im);
const sub = (a, b) => cx(a.re - b.re, a.im - b.im);
const mul = (a, b) => cx(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re);
const div = (a, b) => {
  const d = b.re * b.re + b.im * b.im;
  return cx((a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d);
};
const abs = (a) => Math.hypot(a.re, a.im);
const expc = (a) => cx(Math.exp(a.re) * Math.cos(a.im), Math.exp(a.re) * Math.sin(a.im));

function members(entries) {
  const out = [];
  for (const [re, im, pair] of entries) {
    if (pair) out.push(cx(re, im), cx(re, -im));
    else out.push(cx(re, 0));
  }
  return out;
}

// pole_zero_model.response_horizon
export function responseHorizon(poles) {
  if (!poles.length) return 10.0;
  const scale = Math.max(1.0, ...poles.map(abs));
  const onAxis = (p) => Math.abs(p.re) <= 1e-6 * scale;
  const spans = [];
  const decaying = poles.filter((p) => p.re < 0 && !onAxis(p));
  if (decaying.length) spans.push(5.0 / Math.min(...decaying.map((p) => -p.re)));
  const oscillating = poles.filter((p) => onAxis(p) && Math.abs(p.im) > 1e-9);
  if (oscillating.length) spans.push((5.0 * 2.0 * Math.PI) / Math.min(...oscillating.map((p) => Math.abs(p.im))));
  let horizon = spans.length ? Math.max(...spans) : 10.0;
  const growing = poles.filter((p) => p.re > 0 && !onAxis(p));
  if (growing.length) {
    const blowUp = 6.0 / Math.max(...growing.map((p) => p.re));
    horizon = spans.length ? Math.min(horizon, blowUp) : blowUp;
  }
  return Math.min(Math.max(horizon, 0.1), 60.0);
}

// pole_zero_model.frequency_grid
export function frequencyGrid(poles, zeros, n = 400) {
  const mags = poles.concat(zeros).map(abs).filter((m) => m > 1e-9);
  let lo = mags.length ? Math.min(...mags) : 1.0;
  let hi = mags.length ? Math.max(...mags) : 1.0;
  lo = Math.max(10 ** (Math.floor(Math.log10(lo)) - 1), 1e-3);
  hi = Math.min(10 ** (Math.ceil(Math.log10(hi)) + 1), 1e4);
  const a = Math.log10(lo), b = Math.log10(hi);
  return Float64Array.from({ length: n }, (_, k) => 10 ** (a + ((b - a) * k) / (n - 1)));
}

/**
 * The responses of G(s) = gain * prod(s - z) / prod(s - p), or null when two poles (nearly) coincide.
 * @returns {{t: Float64Array, y: Float64Array, omega: Float64Array, db: Float64Array}}
 */
export function responses(poleEntries, zeroEntries, gain, kind, n) {
  const p = members(poleEntries), z = members(zeroEntries);
  const scale = Math.max(1.0, ...p.map(abs));
  for (let i = 0; i < p.length; i++) {
    for (let j = i + 1; j < p.length; j++) if (abs(sub(p[i], p[j])) <= 1e-6 * scale) return null;
  }
  const numAt = (s) => z.reduce((acc, zk) => mul(acc, sub(s, zk)), cx(gain));
  const residues = p.map((pi, i) => {
    let d = cx(1);
    p.forEach((pj, j) => { if (j !== i) d = mul(d, sub(pi, pj)); });
    return div(numAt(pi), d);
  });
  const feedthrough = z.length === p.length ? gain : 0.0;
  const horizon = responseHorizon(p);
  const t = Float64Array.from({ length: n }, (_, k) => (horizon * k) / (n - 1));
  const y = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    let acc = cx(kind === "step" ? feedthrough : 0);
    p.forEach((pi, i) => {
      const e = expc(mul(pi, cx(t[k])));
      if (kind !== "step") acc = add(acc, mul(residues[i], e));
      else if (abs(pi) === 0) acc = add(acc, mul(residues[i], cx(t[k])));
      else acc = add(acc, div(mul(residues[i], sub(e, cx(1))), pi));
    });
    y[k] = acc.re;
  }
  const omega = frequencyGrid(p, z);
  const db = omega.map((w) => {
    const s = cx(0, w);
    const g = p.reduce((acc, pk) => div(acc, sub(s, pk)), numAt(s));
    const v = 20 * Math.log10(abs(g));
    return Math.min(Math.max(Number.isFinite(v) ? v : -300, -300), 300);
  });
  return { t, y, omega, db };
}

const like = (old, values) => (ArrayBuffer.isView(old) ? new old.constructor(values) : Array.from(values));

async function initialize({ model }) {
  const manager = model.widget_manager;
  const get = (ref) => manager.get_model(String(ref).replace(/^IPY_MODEL_/, ""));
  const [marks, line, magnitude, tScale, omegaAxis] = await Promise.all([
    Promise.all((model.get("marks") || []).map(get)), get(model.get("response_line")),
    get(model.get("magnitude_line")), get(model.get("t_scale")), get(model.get("omega_axis")),
  ]);
  const parts = ["pole real", "pole pair", "zero real", "zero pair"];
  const counts = (globalThis.dyncoursePoleZeroGuess = globalThis.dyncoursePoleZeroGuess || { drawn: 0, last: null });

  function guess(part, content) {
    const system = model.get("system") || {};
    const entry = ((system.index || {})[part] || [])[content.index];
    const point = content.point || {};
    if (entry === undefined || !Number.isFinite(point.x) || !Number.isFinite(point.y)) return;
    const [kind, shape] = part.split(" ");
    const moved = shape === "pair" ? [point.x, Math.abs(point.y), true] : [point.x, 0, false];
    const poles = system.poles.map((e, i) => (kind === "pole" && i === entry ? moved : e));
    const zeros = system.zeros.map((e, i) => (kind === "zero" && i === entry ? moved : e));
    const r = responses(poles, zeros, system.gain, system.kind, system.n);
    if (!r) return;
    line.set_state({ x: like(line.get("x"), r.t), y: like(line.get("y"), r.y) });
    tScale.set_state({ min: 0.0, max: r.t[r.t.length - 1] });
    const lo = Math.ceil(Math.log10(r.omega[0]) - 1e-9), hi = Math.floor(Math.log10(r.omega[r.omega.length - 1]) + 1e-9);
    const decades = Array.from({ length: Math.max(hi - lo + 1, 0) }, (_, k) => 10 ** (lo + k));
    omegaAxis.set_state({ tick_values: like(omegaAxis.get("tick_values"), decades) });
    magnitude.set_state({ x: like(magnitude.get("x"), r.omega), y: like(magnitude.get("y"), r.db) });
    counts.drawn++;
    counts.last = { kind: system.kind, t: Array.from(r.t), y: Array.from(r.y), omega: Array.from(r.omega), db: Array.from(r.db) };
  }

  // A drag message from bqplot's view passes through its model's send: compute as it leaves.
  const restore = [];
  marks.forEach((m, k) => {
    const send = m.send;
    m.send = function (content, ...rest) {
      if (content && content.event === "drag") {
        try {
          guess(parts[k], content);
        } catch (err) {
          console.warn("pole-zero guess:", err);
        }
      }
      return send.call(this, content, ...rest);
    };
    restore.push(() => { m.send = send; });
  });
  return () => restore.forEach((f) => f());
}

export default { initialize };
