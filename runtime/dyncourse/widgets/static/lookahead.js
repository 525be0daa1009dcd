// Speculative look-ahead, the browser's half (an anywidget ES module, no dependencies).
//
// The kernel sends tables: "slider i at value v, every other control as it is now: these widget states
// and these figure pictures".  When a slider moves, its value is looked up here, in the same event, and
// a matching step is applied at once: the states to the widget models (their views redraw), the
// pictures painted into the ipympl canvases.  The kernel's own answer arrives later and stays: ipympl
// paints its picture over ours, and the kernel sends again whatever state we guessed differently.
// See dyncourse/widgets/lookahead.py.

const TEXT_MODELS = new Set(["HTMLModel", "HTMLMathModel", "LabelModel"]);

function close(a, b) {
  if (typeof a === "number" && typeof b === "number") {
    return Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(a), Math.abs(b));
  }
  if (Array.isArray(a) && Array.isArray(b)) {
    return a.length === b.length && a.every((x, i) => close(x, b[i]));
  }
  return a === b;
}

function asDataView(b) {
  if (b instanceof DataView) return b;
  if (b instanceof ArrayBuffer) return new DataView(b);
  return new DataView(b.buffer, b.byteOffset, b.byteLength);
}

// Put binary buffers back into a state at their paths (what ipywidgets does to an update message).
function putBuffers(state, paths, buffers) {
  paths.forEach((path, k) => {
    let obj = state;
    for (let j = 0; j < path.length - 1; j++) obj = obj[path[j]];
    obj[path[path.length - 1]] = buffers[k];
  });
}

// Counters for tests and benchmarks, over all explorers on the page: tables received, steps answered
// from them, and how long the last one took to apply [ms].
const counts = (globalThis.dyncourseLookahead = globalThis.dyncourseLookahead || { tables: 0, applied: 0 });

async function initialize({ model }) {
  const manager = model.widget_manager;
  let controls = [];
  let tables = new Map(); // slider index -> {stamp, serial, steps: [{value, apply}]}
  let applying = false;
  let generation = 0;

  const loadControls = async () => {
    const refs = model.get("controls") || [];
    controls = await Promise.all(refs.map((r) => manager.get_model(String(r).replace(/^IPY_MODEL_/, ""))));
    controls.forEach((c, i) => {
      if (model.get("sliders").includes(i)) c.on("change:value", () => onChange(i));
    });
  };

  const keyOf = (j) => (model.get("value_keys") || [])[j] || "value";
  // A table holds while the other controls are as they were when it was made, except those that follow
  // the slider itself (the kernel names them: a view may move other controls with this one).
  const stampHolds = (table, i) => controls.every((c, j) => j === i || table.derived.includes(j) ||
    close(c.get(keyOf(j)), table.stamp[j]));

  function onChange(i) {
    // Only a person's step: a value the kernel set arrives with the model's state lock held.
    if (applying || controls[i]._state_lock) return;
    const table = tables.get(i);
    if (!table || !stampHolds(table, i)) return;
    const value = controls[i].get("value");
    const k = table.steps.findIndex((s) => close(s.value, value));
    if (k < 0) return;
    applying = true;
    const started = performance.now();
    try {
      table.steps[k].apply();
    } finally {
      applying = false;
      counts.applyMs = performance.now() - started;
    }
    counts.applied++;
    model.send({ kind: "hit", serial: table.steps[k].serial, step: table.steps[k].index });
  }

  // Everything a step needs is resolved when its table arrives, so that applying it is synchronous.
  async function prepare(msg, buffers) {
    const views = buffers.map(asDataView);
    const steps = [];
    for (let index = 0; index < msg.steps.length; index++) {
      const s = msg.steps[index];
      const updates = [];
      for (const u of s.updates) {
        const target = await manager.get_model(u.model).catch(() => null);
        if (!target) continue;
        const state = JSON.parse(JSON.stringify(u.state));
        putBuffers(state, u.buffer_paths, u.buffers.map((b) => views[b]));
        const ready = await target.constructor._deserialize_state(state, manager);
        updates.push([target, ready]);
      }
      const frames = [];
      for (const f of s.frames) {
        const canvas = await manager.get_model(f.model).catch(() => null);
        if (!canvas) continue;
        const v = views[f.buffer];
        const blob = new Blob([new Uint8Array(v.buffer, v.byteOffset, v.byteLength)], { type: "image/png" });
        const bitmap = await createImageBitmap(blob);
        const figViews = await Promise.all(Object.values(canvas.views || {}));
        frames.push([figViews, bitmap]);
      }
      // Figures first; text (readouts, messages) and controls that follow the slider a frame later, so
      // that their layout does not hold up the figures' paint.
      const isText = (m) => TEXT_MODELS.has(m.get("_model_name")) || controls.includes(m);
      const figures = updates.filter(([m]) => !isText(m)), texts = updates.filter(([m]) => isText(m));
      const apply = () => {
        for (const [target, state] of figures) target.set_state(state);
        if (texts.length) {
          // After the next frame has been drawn: a timer set from an animation-frame callback runs
          // once that frame's rendering is done.
          requestAnimationFrame(() => setTimeout(() => { for (const [target, state] of texts) target.set_state(state); }, 0));
        }
        for (const [figViews, bitmap] of frames) {
          for (const view of figViews) {
            if (!view.context || !view.canvas || !view.canvas.width) continue;
            view.context.clearRect(0, 0, view.canvas.width, view.canvas.height);
            view.context.drawImage(bitmap, 0, 0, view.canvas.width, view.canvas.height);
          }
        }
      };
      steps.push({ value: s.value, apply, serial: msg.serial, index });
    }
    return steps;
  }

  const onMessage = async (msg, buffers) => {
    if (msg.kind === "drop") {
      generation++;
      tables = new Map();
      return;
    }
    if (msg.kind !== "table") return;
    const gen = generation;
    const steps = await prepare(msg, buffers || []);
    if (gen !== generation) return;
    counts.tables++;
    const old = tables.get(msg.slider);
    const i = msg.slider;
    const derived = msg.derived || [];
    const same = old && old.stamp.length === msg.stamp.length &&
      old.stamp.every((x, j) => j === i || derived.includes(j) || old.derived.includes(j) || close(x, msg.stamp[j]));
    if (same) {
      // More steps of the same slider with the other controls as they were: merge, newest first.
      const merged = steps.concat(old.steps.filter((o) => !steps.some((s) => close(s.value, o.value))));
      tables.set(i, { stamp: msg.stamp, steps: merged, derived: [...new Set([...derived, ...old.derived])] });
    } else {
      tables.set(i, { stamp: msg.stamp, steps, derived });
    }
  };

  // A pointer over a slider, or the keyboard focus on it, comes before its first step: tell the kernel
  // which slider is about to move, so that its steps are worked out first (at most once a second each).
  const woken = new Map();
  const onReach = async (event) => {
    for (let i = 0; i < controls.length; i++) {
      const views = await Promise.all(Object.values(controls[i].views || {}));
      if (!views.some((v) => v.el && v.el.contains(event.target))) continue;
      const now = performance.now();
      if (now - (woken.get(i) || -1e9) > 1000) {
        woken.set(i, now);
        model.send({ kind: "wake", slider: i });
      }
      return;
    }
  };
  document.addEventListener("pointerover", onReach, true);
  document.addEventListener("focusin", onReach, true);
  const cleanup = () => {
    document.removeEventListener("pointerover", onReach, true);
    document.removeEventListener("focusin", onReach, true);
  };

  model.on("msg:custom", onMessage);
  model.on("change:controls", loadControls);
  await loadControls();
  return cleanup;
}

export default { initialize };
