"""How quickly the flagship widgets answer, against a naive interact + matplotlib replot.

For the pole-zero plotter and the damping explorer: the time from a parameter change (a pole dragged, a
slider moved) to the view's traits holding the new arrays, measured in Python without a browser; the
same for the usual quick solution, ``ipywidgets.interactive`` calling a function that clears a
matplotlib figure, plots the same three panels again from the same model and renders it
(``fig.canvas.draw()``, Agg).  Goals: a median of 20 ms or less, and at least 5 times faster than the
baseline.  Both sides compute the same physics, so the ratio measures the view.

For the top animator: frames per second of the browser-side playback in headless Chromium over about
three seconds (goal: 30 or more), measured by counting canvas redraws; skipped without Chromium.

Input to pixels, for every explorer, in headless Chromium: each explorer in a notebook and kernel of
its own, as in its chapter (plus the damping baseline above as a real ``interact`` cell drawing inline
PNGs, and a floor: one bqplot point moved by a kernel observer, the least any kernel-driven view pays);
for each, the mouse rests on a slider's handle for a moment (``--reach``, as a hand does before it
moves one: the explorers work out that slider's next steps meanwhile, see
``dyncourse.widgets.lookahead``), then the script focuses the handle and sends ArrowRight (ArrowLeft
on the way back), and times, in
the page, from that key event until the explorer's figures show different pixels (the time is read
at the start of the animation frame whose check first sees them, before that check runs): a hash of the
canvas pixels (ipympl, the top animator) or of the SVG markup (bqplot) and inline images, polled every
animation frame.  Before each step it waits for the previous one to settle (kernel idle, the hash still
for ten frames).  The pole-zero plotter has no slider: its upper pole is dragged with Chromium's own
mouse (a press on the pole, then one ``mousemove`` of a few pixels per step, released at the end), and
the time runs from that mouse event until its impulse-response and frequency-response plots show
different pixels (the s-plane itself is left out: bqplot moves the dragged point in the browser before
the kernel has heard of it).  Goal, for all of them: p50 <= 50 ms and p95 <= 100 ms.

The numbers depend on the machine and on what else it is doing (the header line prints the load); the
ratio much less so.  On a busy machine OpenBLAS's worker threads slow python-control's tiny matrix
exponentials several-fold, which is why the pole-zero model runs them on one BLAS thread when
threadpoolctl is installed (both sides of the comparison use that model).

Usage: ``python benchmarks/widget_latency.py [--samples N] [--steps N] [--only NAME] [--no-browser]``
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOAL_MS, GOAL_RATIO, GOAL_FPS = 20.0, 5.0, 30.0
GOAL_PIXELS_P50_MS, GOAL_PIXELS_P95_MS = 50.0, 100.0
REACH_S = 1.5  # [s] the mouse rests on a slider before its first step


def _stats(samples):
    import numpy as np

    a = np.asarray(samples) * 1e3
    return float(np.median(a)), float(np.percentile(a, 95))


def _baseline_figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.figure(figsize=(11, 4), dpi=100)


def bench_pole_zero(n: int) -> dict:
    import ipywidgets as W
    import numpy as np

    from dyncourse.widgets import pole_zero_plotter
    from dyncourse.widgets.pole_zero_model import PoleZeroModel, s_plane_guides

    w = pole_zero_plotter()
    pair = next(i for i, e in enumerate(w.model.poles) if e.pair)
    path = [-2.0 + 0.8 * np.cos(a) + 1j * (1.5 + 0.8 * np.sin(a)) for a in np.linspace(0, 6 * np.pi, n)]
    ours = []
    for s in path:
        t0 = time.perf_counter()
        w.move("pole", pair, s)
        ours.append(time.perf_counter() - t0)
        r = w.model.response()  # the view now holds the new arrays:
        assert np.array_equal(w.response_line.y, r.impulse) and np.array_equal(w.magnitude_line.x, r.omega)
        assert np.isclose(max(w.marks[("pole", "pair")].y), abs(s.imag))

    fig = _baseline_figure()
    model = PoleZeroModel()

    def replot(re=-2.0, im=1.0):
        model.move("pole", 0, complex(re, im))
        r = model.response()
        fig.clf()
        a1, a2, a3 = fig.subplots(1, 3)
        g = s_plane_guides(3.0)
        a1.plot(g["zeta_x"].T, g["zeta_y"].T, "--", color="0.7")
        a1.plot(g["omega_x"].T, g["omega_y"].T, ":", color="0.7")
        a1.axvspan(-3.75, 0, color="#e6f4ea")
        a1.plot(r.poles.real, r.poles.imag, "rx", ms=10)
        a1.plot(r.zeros.real, r.zeros.imag, "bo", mfc="none")
        a1.set(xlabel="Re s [1/s]", ylabel="Im s [rad/s]", xlim=(-3.75, 2.25), ylim=(-3, 3))
        a2.plot(r.t, r.impulse)
        a2.set(xlabel="t [s]", ylabel="g(t) [1/s]")
        a3.semilogx(r.omega, r.magnitude_db)
        a3.set(xlabel="ω [rad/s]", ylabel="|G| [dB]")
        fig.canvas.draw()

    base = []
    with contextlib.redirect_stdout(io.StringIO()):  # clear_output() outside a kernel prints escapes
        ui = W.interactive(replot, re=W.FloatSlider(-2.0, min=-4, max=2, step=1e-4),
                           im=W.FloatSlider(1.0, min=0, max=3, step=1e-4))
        re_slider = ui.children[0]
        for s in path[: max(20, n // 4)]:
            t0 = time.perf_counter()
            re_slider.value = round(s.real, 4)  # interactive calls replot synchronously
            base.append(time.perf_counter() - t0)
    return {"ours": _stats(ours), "baseline": _stats(base)}


def bench_damping(n: int) -> dict:
    import ipywidgets as W
    import numpy as np

    from dyncourse.widgets import damping_explorer
    from dyncourse.widgets.damping_model import damping_response

    w = damping_explorer()
    values = 0.1 + 3.0 * (0.5 - 0.5 * np.cos(np.linspace(0, 4 * np.pi, n)))
    values = np.round(values / 0.05) * 0.05 + 1e-3 * (np.arange(n) % 2)  # every event a change
    ours = []
    for c in values:
        t0 = time.perf_counter()
        w.sliders["c"].value = float(c)
        ours.append(time.perf_counter() - t0)
        r = w.model.response()
        assert r.c == float(c) and np.array_equal(w.x_line.y, r.x) and np.array_equal(w.root_marks.x, r.roots.real)

    fig = _baseline_figure()

    def replot(c=0.4):
        r = damping_response(1.0, c, 4.0, 0.1, 0.0, 1.0, 1.5)
        fig.clf()
        a1, a2, a3 = fig.subplots(1, 3)
        a1.plot(r.roots.real, r.roots.imag, "rx", ms=10)
        a1.axvspan(-10, 0, color="#e6f4ea")
        a1.set(xlabel="Re s [1/s]", ylabel="Im s [rad/s]", title=r.label)
        a2.plot(r.t, r.x)
        a2.plot(r.t, r.x_particular, "--", color="0.6")
        a2.set(xlabel="t [s]", ylabel="x [m]")
        a3.semilogy(r.freq, r.receptance)
        a3.plot([r.omega], [r.receptance_at_omega], "o")
        a3.set(xlabel="ω [rad/s]", ylabel="|X/F0| [m/N]")
        fig.canvas.draw()

    base = []
    with contextlib.redirect_stdout(io.StringIO()):
        ui = W.interactive(replot, c=W.FloatSlider(0.4, min=0, max=10, step=1e-3))
        for c in values[: max(20, n // 4)]:
            t0 = time.perf_counter()
            ui.children[0].value = float(c)
            base.append(time.perf_counter() - t0)
    return {"ours": _stats(ours), "baseline": _stats(base)}


def bench_top_fps(seconds: float = 3.0) -> float | None:
    sys.path.insert(0, str(ROOT / "tests" / "widgets"))
    import browser

    if browser.chromium_missing_reason() is not None:
        return None
    from playwright.sync_api import sync_playwright

    with browser.LabServer() as lab, sync_playwright() as pw:
        browser.write_notebook(lab.root / "top.ipynb", ["from dyncourse.widgets import top_animator",
                                                        "w = top_animator()\nw"])
        chromium = browser.launch_chromium(pw)
        try:
            page = chromium.new_page(viewport={"width": 1280, "height": 900})
            browser.open_notebook(page, lab, "top.ipynb", wait_for="canvas.dct-canvas")
            canvas = page.locator("canvas.dct-canvas")
            page.locator("button.dct-play").click()
            page.wait_for_timeout(500)
            d0, t0 = int(canvas.get_attribute("data-draws")), time.monotonic()
            page.wait_for_timeout(seconds * 1000)
            d1, t1 = int(canvas.get_attribute("data-draws")), time.monotonic()
            return (d1 - d0) / (t1 - t0)
        finally:
            chromium.close()


# Cells of the slider-to-pixels notebook: (name, source).  The baseline is the interact + replot of
# bench_damping, drawn the way a notebook draws it without widgets (inline PNG under the sliders).
_PIXEL_CELLS = [
    ("pendulum_explorer", "from dyncourse.widgets import pendulum_explorer\npendulum_explorer()"),
    ("frame_explorer", "from dyncourse.widgets import frame_explorer\nframe_explorer()"),
    ("euler_angle_explorer", "from dyncourse.widgets import euler_angle_explorer\neuler_angle_explorer()"),
    ("projectile_explorer", "from dyncourse.widgets import projectile_explorer\nprojectile_explorer()"),
    ("rotating_frame_explorer", "from dyncourse.widgets import rotating_frame_explorer\nrotating_frame_explorer()"),
    ("top_animator", "from dyncourse.widgets import top_animator\ntop_animator()"),
    ("pole_zero_plotter (drag)", "from dyncourse.widgets import pole_zero_plotter\npole_zero_plotter()"),
    ("damping_explorer", "from dyncourse.widgets import damping_explorer\ndamping_explorer()"),
    ("double_pendulum_animator", "from dyncourse.widgets import double_pendulum_animator\ndouble_pendulum_animator()"),
    ("baseline: interact + inline replot (damping)", """\
%matplotlib inline
import ipywidgets as W
import matplotlib.pyplot as plt
from dyncourse.widgets.damping_model import damping_response

def replot(c=0.4):
    r = damping_response(1.0, c, 4.0, 0.1, 0.0, 1.0, 1.5)
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(11, 4), dpi=100)
    a1.plot(r.roots.real, r.roots.imag, "rx", ms=10)
    a1.axvspan(-10, 0, color="#e6f4ea")
    a1.set(xlabel="Re s [1/s]", ylabel="Im s [rad/s]", title=r.label)
    a2.plot(r.t, r.x)
    a2.plot(r.t, r.x_particular, "--", color="0.6")
    a2.set(xlabel="t [s]", ylabel="x [m]")
    a3.semilogy(r.freq, r.receptance)
    a3.plot([r.omega], [r.receptance_at_omega], "o")
    a3.set(xlabel="ω [rad/s]", ylabel="|X/F0| [m/N]")
    plt.show()

W.interact(replot, c=W.FloatSlider(0.4, min=0.0, max=10.0, step=0.05))"""),
    # The floor: the least a kernel-driven view can do (an observer moves one point of one bqplot figure),
    # to read the explorers' times against this machine's round trip at its present load.
    ("floor: kernel round trip, one bqplot point", """\
import bqplot as bq
import ipywidgets as W

sx, sy = bq.LinearScale(min=0.0, max=1.0), bq.LinearScale(min=0.0, max=1.0)
point = bq.Scatter(x=[0.5], y=[0.5], scales={"x": sx, "y": sy})
slider = W.FloatSlider(0.5, min=0.0, max=1.0, step=0.01)
slider.observe(lambda change: setattr(point, "x", [change["new"]]), names="value")
W.VBox([slider, bq.Figure(marks=[point], animation_duration=0, layout=W.Layout(width="300px", height="200px"))])"""),
]
_REFERENCES = ("baseline", "floor")  # rows measured for comparison, not held to the goal

# Cells measured by dragging a point instead of pressing a key (the name says so), and the figure left
# out of their hash because the browser moves the dragged point in it by itself.
_DRAGGED = {"pole_zero_plotter (drag)": ".dyncourse-splane"}

# In the page: a hash of what the cell's figures show.  Canvases: every 13th byte of the pixels (a
# stride of a few pixels, so that a small moving mark is not missed); SVGs: all of their markup (a
# point moved by a pixel changes one number in it); inline images: every 7th character of their data.
# Empty while a figure is missing (interact clears its output first).
# Figures inside ``skip`` (a CSS selector, or '') are left out.
_PIXEL_HASH_JS = r"""
window.__dcSkip = window.__dcSkip || {};
window.__dcHash = (k) => {
  const out = document.querySelectorAll('.jp-CodeCell')[k].querySelector('.jp-OutputArea');
  const skip = window.__dcSkip[k] || '';
  const kept = (e) => !e.closest('.noUi-target') && !(skip && e.closest(skip));
  let h = 0, parts = 0;
  const mix = (x) => { h = (Math.imul(h ^ x, 16777619) + 0x9e3779b9) | 0; };
  for (const c of out.querySelectorAll('canvas')) {
    if (!c.width || !c.height || !kept(c)) continue;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    for (let i = 0; i < d.length; i += 13) mix(d[i]);
    parts++;
  }
  for (const e of out.querySelectorAll('svg, img')) {
    if (!kept(e)) continue;
    const s = e.tagName === 'IMG' ? e.src : e.innerHTML;
    const stride = e.tagName === 'IMG' ? 7 : 1;
    for (let i = 0; i < s.length; i += stride) mix(s.charCodeAt(i));
    parts++;
  }
  return parts ? String(h >>> 0) + ':' + parts : '';
};
if (!window.__dcMoveListener) {
  window.__dcMoveListener = true;
  window.addEventListener('mousemove', () => { if (window.__dcOnMove) window.__dcOnMove(); }, true);
}
window.__dcKernelIdle = () => {
  const k = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  return k.status === 'idle';
};
"""

_PIXEL_SETTLE_JS = r"""
(k) => new Promise((resolve) => {
  let last = window.__dcHash(k), same = 0;
  const tick = () => {
    const now = window.__dcHash(k);
    same = (now === last && now !== '' && window.__dcKernelIdle()) ? same + 1 : 0;
    last = now;
    if (same >= 10) resolve(now); else requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
})
"""

_PIXEL_STEP_JS = r"""
([k, key, limitMs]) => new Promise((resolve) => {
  const out = document.querySelectorAll('.jp-CodeCell')[k].querySelector('.jp-OutputArea');
  const slider = Array.from(out.querySelectorAll('.widget-slider'))
    .find((s) => s.getClientRects().length > 0);
  const handle = slider.querySelector('.noUi-handle');
  handle.focus();
  const before = window.__dcHash(k);
  const applied = () => (globalThis.dyncourseLookahead || {}).applied || 0;
  const a0 = applied();
  const t0 = performance.now();
  handle.dispatchEvent(new KeyboardEvent('keydown', {key, code: key, bubbles: true, cancelable: true}));
  handle.dispatchEvent(new KeyboardEvent('keyup', {key, code: key, bubbles: true, cancelable: true}));
  const tick = () => {
    const dt = performance.now() - t0;  // read before hashing: the hash is the instrument's own cost
    const now = window.__dcHash(k);
    if (now !== before && now !== '') resolve([dt, applied() > a0]);
    else if (dt > limitMs) resolve(null);
    else requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
})
"""


# Arm a watch: the next mouse move anywhere in the page starts the clock; window.__dcDrag becomes the
# time until cell k's figures change [ms], or -1 after limitMs.  The move is read by a listener that
# _PIXEL_HASH_JS puts on the window before any drag starts: d3's drag (bqplot) adds its own window
# listener at the press and stops the event there, so a listener added later would never hear it.
_DRAG_ARM_JS = r"""
([k, limitMs]) => {
  window.__dcDrag = null;
  const before = window.__dcHash(k);
  const drawn = () => (globalThis.dyncoursePoleZeroGuess || {}).drawn || 0;
  window.__dcOnMove = () => {
    window.__dcOnMove = null;
    const t0 = performance.now(), d0 = drawn();
    const tick = () => {
      const dt = performance.now() - t0;  // read before hashing, as above
      const now = window.__dcHash(k);
      if (now !== before && now !== '') { window.__dcDrag = dt; window.__dcDragHit = drawn() > d0; }
      else if (dt > limitMs) window.__dcDrag = -1;
      else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  };
}
"""

# Centre of the upper pole of cell k's s-plane (bqplot draws poles as red cross paths), in page pixels.
_UPPER_POLE_JS = r"""
(k) => {
  const out = document.querySelectorAll('.jp-CodeCell')[k].querySelector('.jp-OutputArea');
  const pts = Array.from(out.querySelectorAll('.dyncourse-splane path.dot'))
    .filter((p) => (p.getAttribute('style') || '').includes('198, 40, 40'))
    .map((p) => { const r = p.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; });
  return pts.length ? pts.reduce((a, b) => (b[1] < a[1] ? b : a)) : null;
}
"""


def _drag_steps(page, k: int, steps: int, settle) -> tuple[list[float], int, int]:
    """Drag the upper pole of cell k one mouse move per step (``steps // 2`` right, then back)."""
    page.locator(".jp-CodeCell").nth(k).locator(".dyncourse-splane").scroll_into_view_if_needed()
    settle()
    start = page.evaluate(_UPPER_POLE_JS, k)
    if start is None:
        return [], steps, 0
    x, y = start
    page.mouse.move(x, y)
    page.mouse.down()
    settle()
    times, misses, hits = [], 0, 0
    try:
        for i in range(steps):
            x += 4.0 if i < steps // 2 else -4.0
            page.evaluate(_DRAG_ARM_JS, [k, 20000])
            page.mouse.move(x, y)
            dt = page.wait_for_function("() => window.__dcDrag", polling=20).json_value()
            if dt < 0:
                misses += 1
            else:
                times.append(dt / 1e3)
                hits += bool(page.evaluate("() => window.__dcDragHit"))
            settle()
    finally:
        page.mouse.up()
    settle()
    return times, misses, hits


def bench_slider_to_pixels(steps: int, only: str = "",
                           reach_s: float = REACH_S) -> list[tuple[str, list[float], int, int]]:
    """Input-to-pixels times [s] in Chromium for every explorer: ``(name, times, misses, hits)``.

    Explorers with sliders get key presses on a slider, the pole-zero plotter mouse moves of a dragged
    pole.  ``misses`` counts steps whose figures had not changed after 20 s (a key press that does not
    move the slider, at the end of its range, is not possible: the walk goes ``steps // 2`` right and
    back).  ``hits`` counts the steps the browser drew from what the kernel had sent ahead (the
    look-ahead tables, the pole-zero plotter's own computation) rather than from the kernel's answer.
    ``only`` keeps the explorers whose name contains it (and the two reference rows).
    Before the first key press the mouse rests on the slider for ``reach_s`` seconds, as a hand does
    before it moves one (0: press at once).
    """
    sys.path.insert(0, str(ROOT / "tests" / "widgets"))
    import browser

    if browser.chromium_missing_reason() is not None:
        return []
    from playwright.sync_api import sync_playwright

    cells = [(n, src) for n, src in _PIXEL_CELLS if only in n or n.startswith(_REFERENCES)]
    results = []
    with browser.LabServer() as lab, sync_playwright() as pw:
        chromium = browser.launch_chromium(pw)
        try:
            page = chromium.new_page(viewport={"width": 1280, "height": 900})
            page.set_default_timeout(browser.WAIT_S * 4000)
            for n, (name, src) in enumerate(cells):
                # Each explorer in a notebook and kernel of its own, as in a chapter's notebook.
                browser.write_notebook(lab.root / f"latency-{n}.ipynb", [src])
                browser.open_notebook(page, lab, f"latency-{n}.ipynb", timeout=browser.WAIT_S * 4)
                page.evaluate(_PIXEL_HASH_JS)
                k = 0
                if name in _DRAGGED:
                    page.evaluate("([k, skip]) => { window.__dcSkip[k] = skip; }", [k, _DRAGGED[name]])
                    times, misses, hits = _drag_steps(page, k, steps,
                                                      lambda k=k: page.evaluate(_PIXEL_SETTLE_JS, k))
                else:
                    times, misses, hits = _key_steps(page, k, steps, reach_s)
                results.append((name, times, misses, hits))
                lab.shutdown_kernels()
        finally:
            chromium.close()
    return results


def _key_steps(page, k: int, steps: int, reach_s: float) -> tuple[list[float], int, int]:
    """Press the arrow keys on cell k's first visible slider (``steps // 2`` right, then back)."""
    times, misses, hits = [], 0, 0
    if reach_s > 0:  # a hand comes to the slider before it moves it
        page.locator(".jp-CodeCell").nth(k).locator(".widget-slider .noUi-handle").filter(
            visible=True).first.hover()
        time.sleep(reach_s)
    page.evaluate(_PIXEL_SETTLE_JS, k)
    for i in range(steps):
        key = "ArrowRight" if i < steps // 2 else "ArrowLeft"
        answer = page.evaluate(_PIXEL_STEP_JS, [k, key, 20000])
        if answer is None:
            misses += 1
        else:
            times.append(answer[0] / 1e3)
            hits += bool(answer[1])
        page.evaluate(_PIXEL_SETTLE_JS, k)
    return times, misses, hits


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200, help="parameter changes per widget")
    ap.add_argument("--steps", type=int, default=30, help="slider steps per explorer in Chromium")
    ap.add_argument("--reach", type=float, default=REACH_S,
                    help="seconds the mouse rests on a slider before its first key press (0: none)")
    ap.add_argument("--only", default="", help="slider to pixels: only the explorers whose name contains this")
    ap.add_argument("--no-browser", action="store_true", help="skip the Chromium measurements")
    args = ap.parse_args(argv)

    rows, ok = [], True
    for bench, name in ((bench_pole_zero, "pole-zero drag [ms]"), (bench_damping, "damping slider [ms]")):
        res = bench(args.samples)
        (med, p95), (bmed, bp95) = res["ours"], res["baseline"]
        ratio = bmed / med
        good = med <= GOAL_MS and ratio >= GOAL_RATIO
        ok &= good
        rows.append((name, f"{med:.2f}", f"{p95:.2f}", f"{bmed:.1f}", f"{bp95:.1f}", f"{ratio:.0f}x",
                     "ok" if good else "MISSED"))
    fps = None if args.no_browser else bench_top_fps()
    if fps is None:
        rows.append(("top animator playback [fps]", "skipped", "", "", "", "", ""))
    else:
        good = fps >= GOAL_FPS
        ok &= good
        rows.append(("top animator playback [fps]", f"{fps:.1f}", "", "", "", "", "ok" if good else "MISSED"))

    head = ("measure", "median", "p95", "baseline med", "baseline p95", "speed-up",
            f"goal (<= {GOAL_MS:g} ms, >= {GOAL_RATIO:g}x; >= {GOAL_FPS:g} fps)")
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]
    line = "  ".join(f"{{:<{w}}}" for w in widths)
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}, "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(line.format(*head))
    print(line.format(*("-" * w for w in widths)))
    for r in rows:
        print(line.format(*r))

    if not args.no_browser:
        ok &= _print_pixels(bench_slider_to_pixels(args.steps, args.only, args.reach))
    return 0 if ok else 1



def _print_pixels(results) -> bool:
    """Print the slider-to-pixels table; return whether every explorer met the goal."""
    if not results:
        print("\ninput to pixels in Chromium: skipped (no Chromium or Playwright)")
        return True
    base = next((t for n, t, *_ in results if n.startswith("baseline")), [])
    base_med = _stats(base)[0] if base else float("nan")
    print(f"\ninput to pixels in Chromium (1280x900, one key press or mouse move per step, load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    head = ("explorer", "steps", "drawn ahead", "p50 [ms]", "p95 [ms]", "baseline p50 / p50",
            f"goal (p50 <= {GOAL_PIXELS_P50_MS:g}, p95 <= {GOAL_PIXELS_P95_MS:g} ms)")
    rows, ok = [], True
    for name, times, misses, hits in results:
        if not times:
            rows.append((name, f"0 ({misses} missed)", "", "", "", "", "MISSED"))
            ok = False
            continue
        med, p95 = _stats(times)
        good = med <= GOAL_PIXELS_P50_MS and p95 <= GOAL_PIXELS_P95_MS and misses == 0
        if not name.startswith(_REFERENCES):
            ok &= good
        rows.append((name, f"{len(times)}" + (f" ({misses} missed)" if misses else ""), f"{hits}", f"{med:.0f}",
                     f"{p95:.0f}",
                     "" if name.startswith(_REFERENCES) else f"{base_med / med:.1f}x",
                     "(reference)" if name.startswith(_REFERENCES) else ("ok" if good else "MISSED")))
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]
    line = "  ".join(f"{{:<{w}}}" for w in widths)
    print(line.format(*head))
    print(line.format(*("-" * w for w in widths)))
    for r in rows:
        print(line.format(*r))
    return ok


if __name__ == "__main__":
    sys.exit(main())
