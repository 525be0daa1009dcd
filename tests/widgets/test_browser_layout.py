"""Browser test of the explorers' layout: nothing overlaps and nothing is cut off from 1024 px wide up.

One notebook shows every explorer of :mod:`widgets` (one cell each, plus the rotating-frame explorer's
second scene).  It is opened once, JupyterLab's file browser is opened beside it (the default a student
sees), and at 1024x768 and at 1280x800 the test reads the on-screen boxes of every visible leaf of each
explorer: slider rows and, inside them, their label, track and readout; buttons, check boxes, text and
HTML readouts; Matplotlib (ipympl) figures, bqplot figures and other canvases or SVGs.  It asserts

* no two boxes of one explorer overlap (by more than a pixel), and
* every box lies inside the output area a student can see (nothing reaches past its right edge, where it
  would be cut off or need a horizontal scroll bar).

A failure names the explorer, the viewport and the two boxes (kind and text).  The waits are on
conditions (the layout holds still for several animation frames), never on elapsed time.  Each explorer
and viewport is its own test case; the measurement behind them runs once per module.  Pictures of each
explorer go to ``artifacts/screenshots/layout-<width>x<height>-<cell>.png``.
"""

from __future__ import annotations

import browser as _browser
import pytest
from browser import WAIT_S  # every wait's bound: see tests/widgets/browser.py

pytestmark = [pytest.mark.browser, pytest.mark.slow]

VIEWPORTS = [(1024, 768), (1280, 800)]
TOLERANCE_PX = 1.0  # sub-pixel rounding between neighbouring boxes is not an overlap

# (name for the report, cell source): every factory of widgets/__init__.py, and the hoop scene too
EXPLORERS = [
    ("pendulum_explorer", "from dyncourse.widgets import pendulum_explorer\npendulum_explorer()"),
    ("frame_explorer", "from dyncourse.widgets import frame_explorer\nframe_explorer()"),
    ("euler_angle_explorer", "from dyncourse.widgets import euler_angle_explorer\neuler_angle_explorer()"),
    ("projectile_explorer", "from dyncourse.widgets import projectile_explorer\nprojectile_explorer()"),
    ("rotating_frame_explorer (table)",
     "from dyncourse.widgets import rotating_frame_explorer\nrotating_frame_explorer()"),
    ("rotating_frame_explorer (hoop)",
     "from dyncourse.widgets import rotating_frame_explorer\nrotating_frame_explorer(scene='bead on hoop')"),
    ("top_animator", "from dyncourse.widgets import top_animator\ntop_animator()"),
    ("pole_zero_plotter", "from dyncourse.widgets import pole_zero_plotter\npole_zero_plotter()"),
    ("damping_explorer", "from dyncourse.widgets import damping_explorer\ndamping_explorer()"),
    ("double_pendulum_animator", "from dyncourse.widgets import double_pendulum_animator\ndouble_pendulum_animator()"),
]

# Collect, for every code cell's widget output, the boxes of its visible leaves.  A "leaf" is a widget
# element with no widget inside it; figures (ipympl, bqplot) and foreign canvases/SVGs count as one leaf
# each, whatever they hold.  A slider row is a leaf too, and its label, track and readout are also
# compared with each other.  A box's width is at least its content's (scrollWidth), so text spilling
# out of a readout counts where it is drawn.
_BOXES_JS = r"""
() => {
  const FIGURE = '.jupyter-matplotlib, .bqplot, canvas, svg';
  const visible = (el) => {
    if (!el.isConnected || el.getClientRects().length === 0) return false;
    const s = getComputedStyle(el);
    if (s.visibility === 'hidden' || s.display === 'none' || Number(s.opacity) === 0) return false;
    const r = el.getBoundingClientRect();
    return r.width > 0.5 && r.height > 0.5;
  };
  const describe = (el) => {
    const kinds = ['widget-slider', 'widget-button', 'widget-toggle-button', 'widget-checkbox',
                   'widget-html', 'widget-label', 'widget-readout', 'widget-dropdown', 'widget-play',
                   'widget-text', 'jupyter-matplotlib', 'bqplot', 'slider-container', 'widget-toggle-buttons'];
    const kind = kinds.find((k) => el.classList.contains(k)) || el.tagName.toLowerCase();
    const text = (el.innerText || el.getAttribute('aria-label') || '').replace(/\s+/g, ' ').trim();
    return kind + (text ? ' "' + text.slice(0, 50) + '"' : '');
  };
  const box = (el) => {
    const r = el.getBoundingClientRect();
    const overflowing = getComputedStyle(el).overflowX === 'visible';
    const w = overflowing ? Math.max(r.width, el.scrollWidth) : r.width;
    return {left: r.left, top: r.top, right: r.left + w, bottom: r.bottom, what: describe(el)};
  };
  const panel = window.jupyterapp.shell.currentWidget;
  const outer = panel.content.node.getBoundingClientRect();
  const result = [];
  const cells = Array.from(panel.content.node.querySelectorAll('.jp-CodeCell'));
  for (const cell of cells) {
    const output = cell.querySelector('.jp-OutputArea-output');
    if (!output) { result.push(null); continue; }
    const o = output.getBoundingClientRect();
    const visibleRight = Math.min(o.left + output.clientWidth, outer.right);
    const leaves = [];
    const parts = [];
    const walk = (el) => {
      if (!visible(el)) return;
      if (el.matches(FIGURE)) { leaves.push(box(el)); return; }
      const widgetChildren = Array.from(el.querySelectorAll('.jupyter-widgets, ' + FIGURE));
      if (el.classList.contains('jupyter-widgets') && widgetChildren.length === 0) {
        leaves.push(box(el));
        if (el.classList.contains('widget-slider')) {
          const sub = Array.from(el.children).filter(visible).map(box);
          parts.push(sub);
        }
        return;
      }
      for (const child of el.children) walk(child);
    };
    for (const child of output.children) walk(child);
    result.push({visibleRight, visibleWidth: visibleRight - o.left, outputScroll: output.scrollWidth,
                 outputClient: output.clientWidth, leaves, parts});
  }
  return result;
}
"""

# The layout holds still: the same boxes in several consecutive animation frames (figures arrive
# from the kernel after the widgets, and Lab animates the sidebar open).
_SETTLED_JS = r"""
(count) => new Promise((resolve) => {
  const snap = () => Array.from(document.querySelectorAll(
      '.jp-OutputArea-output .jupyter-widgets, .jp-OutputArea-output canvas, .jp-OutputArea-output svg'))
    .map((e) => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.width, r.height].join(','); })
    .join(';');
  let last = snap(), same = 0;
  const tick = () => {
    const now = snap();
    same = now === last ? same + 1 : 0;
    last = now;
    if (same >= count) resolve(true); else requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
})
"""

_FILE_BROWSER_OPEN_JS = """
() => {
  const fb = document.querySelector('#filebrowser');
  if (!fb) return false;
  const r = fb.getBoundingClientRect();
  return r.width > 100 && !window.jupyterapp.shell.leftCollapsed;
}
"""

_FIGURES_DRAWN_JS = """
(n) => {
  const outputs = document.querySelectorAll('.jp-CodeCell .jp-OutputArea-output .jupyter-widgets');
  const cells = Array.from(document.querySelectorAll('.jp-CodeCell'))
    .filter((c) => c.querySelector('.jp-OutputArea-output .jupyter-widgets'));
  if (cells.length < n) return false;
  // every ipympl canvas has its size (it is 0 until the kernel sends the first frame)
  return Array.from(document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas'))
    .every((c) => c.width > 0) && outputs.length > 0;
}
"""


def _overlap(a: dict, b: dict) -> float:
    """The smaller side of the intersection of two boxes [px] (0 when they only touch or are apart)."""
    w = min(a["right"], b["right"]) - max(a["left"], b["left"])
    h = min(a["bottom"], b["bottom"]) - max(a["top"], b["top"])
    return max(0.0, min(w, h))


def layout_problems(name: str, size: tuple[int, int], cell: dict) -> list[str]:
    """Overlapping pairs and cut-off boxes of one explorer's output, described for a person."""
    where = f"{name} at {size[0]}x{size[1]}"
    problems = []
    leaves = cell["leaves"]
    for i, a in enumerate(leaves):
        for b in leaves[i + 1:]:
            if _overlap(a, b) > TOLERANCE_PX:
                problems.append(f"{where}: {a['what']} overlaps {b['what']} by {_overlap(a, b):.0f} px")
    for parts in cell["parts"]:
        for i, a in enumerate(parts):
            for b in parts[i + 1:]:
                if _overlap(a, b) > TOLERANCE_PX:
                    problems.append(f"{where}: inside a slider row, {a['what']} overlaps {b['what']}")
    for a in leaves:
        if a["right"] > cell["visibleRight"] + TOLERANCE_PX:
            problems.append(f"{where}: {a['what']} is cut off: its right edge is "
                            f"{a['right'] - cell['visibleRight']:.0f} px past the visible output area "
                            f"({cell['visibleWidth']:.0f} px wide)")
    if cell["outputScroll"] > cell["outputClient"] + TOLERANCE_PX:
        problems.append(f"{where}: the output scrolls sideways ({cell['outputScroll']} px of content in "
                        f"{cell['outputClient']} px)")
    return problems


@pytest.fixture(scope="module")
def measured_layout(_chromium, lab_server):
    """Open the notebook of every explorer once, with the file browser open; boxes per viewport and cell.

    Returns ``{(width, height): [cell boxes, ...]}`` in the order of ``EXPLORERS``, and the console errors.
    """
    _browser.write_notebook(lab_server.root / "layout.ipynb", [src for _, src in EXPLORERS])
    context = _chromium.new_context(viewport={"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    page = context.new_page()
    page.set_default_timeout(WAIT_S * 1000)
    errors: list[str] = []
    page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
    page.on("pageerror", lambda exc: errors.append(f"uncaught: {exc}"))
    try:
        _browser.open_notebook(page, lab_server, "layout.ipynb", timeout=4 * WAIT_S)
        page.wait_for_function(_FIGURES_DRAWN_JS, arg=len(EXPLORERS), polling=250)
        # The harness folds the sidebars away for its screenshots; a student has the file browser open.
        page.evaluate("() => window.jupyterapp.commands.execute('filebrowser:activate')")
        page.wait_for_function(_FILE_BROWSER_OPEN_JS, polling=100)
        _browser.SCREENSHOT_DIR.mkdir(parents=True, exist_ok=True)
        boxes = {}
        for size in VIEWPORTS:
            page.set_viewport_size({"width": size[0], "height": size[1]})
            page.wait_for_function(f"() => window.innerWidth === {size[0]}", polling=50)
            page.wait_for_function(_FILE_BROWSER_OPEN_JS, polling=100)
            page.evaluate(_SETTLED_JS, 10)
            boxes[size] = page.evaluate(_BOXES_JS)
            for k in range(len(EXPLORERS)):  # one picture per explorer (its top at the top), for a person
                output = page.locator(".jp-CodeCell").nth(k).locator(".jp-OutputArea-output").first
                output.evaluate("(e) => e.scrollIntoView({block: 'start'})")
                page.evaluate(_SETTLED_JS, 3)
                page.screenshot(path=str(_browser.SCREENSHOT_DIR / f"layout-{size[0]}x{size[1]}-{k:02d}.png"))
        yield boxes, errors
    finally:
        context.close()
        lab_server.shutdown_kernels()
        lab_server.clear_workspaces()


@pytest.mark.parametrize("size", VIEWPORTS, ids=[f"{w}x{h}" for w, h in VIEWPORTS])
@pytest.mark.parametrize("index", [
    pytest.param(k, id=name)
    for k, (name, _) in enumerate(EXPLORERS)])
def test_explorer_lays_out_without_overlap_with_the_file_browser_open(measured_layout, index, size):
    boxes, _ = measured_layout
    name = EXPLORERS[index][0]
    cells = boxes[size]
    assert len(cells) == len(EXPLORERS), f"expected {len(EXPLORERS)} code cells, found {len(cells)}"
    cell = cells[index]
    assert cell is not None and cell["leaves"], f"{name} shows nothing at {size[0]}x{size[1]}"
    problems = layout_problems(name, size, cell)
    assert not problems, "layout problems:\n" + "\n".join(problems)


def test_no_console_errors_while_laying_out(measured_layout):
    _, errors = measured_layout
    assert errors == []
