"""Look-ahead in a real JupyterLab: a slider step is drawn by the browser while the kernel is busy, and
the kernel's own answer, when it comes, shows exactly the same thing.

The kernel is kept busy by a ``time.sleep`` run through the notebook's kernel: while it sleeps, widget
messages wait in its queue, so whatever changes on the page in that time was drawn in the browser from
a table.  One explorer draws with bqplot (SVG marks set from a widget state), one with ipympl (a
picture painted into its canvas).
"""

from __future__ import annotations

import pytest
from browser import WAIT_S

pytestmark = [pytest.mark.browser, pytest.mark.slow]

# A hash of what the explorer's figures show: canvas pixels and SVG markup, sliders left out.
_HASH_JS = r"""
() => {
  const out = document.querySelector('.jp-OutputArea');
  let h = 0, parts = 0;
  const mix = (x) => { h = (Math.imul(h ^ x, 16777619) + 0x9e3779b9) | 0; };
  for (const c of out.querySelectorAll('canvas')) {
    if (!c.width || !c.height || c.closest('.noUi-target')) continue;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    for (let i = 0; i < d.length; i += 3) mix(d[i]);
    parts++;
  }
  for (const e of out.querySelectorAll('svg')) {
    if (e.closest('.noUi-target')) continue;
    const s = e.innerHTML;
    for (let i = 0; i < s.length; i++) mix(s.charCodeAt(i));
    parts++;
  }
  return String(h >>> 0) + ':' + parts;
}
"""

_KERNEL_JS = "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel"


def _settled_hash(page, frames: int = 20) -> str:
    """The figures' hash once it has held for ``frames`` animation frames with the kernel idle."""
    return page.evaluate(f"""() => new Promise((resolve) => {{
      const hash = {_HASH_JS};
      const kernel = ({_KERNEL_JS})();
      let last = hash(), same = 0;
      const tick = () => {{
        const now = hash();
        same = (now === last && kernel.status === 'idle') ? same + 1 : 0;
        last = now;
        if (same >= {frames}) resolve(now); else requestAnimationFrame(tick);
      }};
      requestAnimationFrame(tick);
    }})""")


@pytest.mark.parametrize("name", ["damping_explorer", "projectile_explorer"])
def test_a_step_is_drawn_before_the_kernel_hears_of_it_and_the_kernel_agrees(open_widget_notebook, name):
    page = open_widget_notebook(f"lookahead-{name}", [f"from dyncourse.widgets import {name}\nw = {name}()\nw"])
    assert page.console_errors == []
    handle = page.locator(".widget-slider .noUi-handle").filter(visible=True).first
    handle.hover()  # a hand on the slider: the kernel works its steps out
    page.wait_for_function("() => (globalThis.dyncourseLookahead || {}).tables >= 2", timeout=WAIT_S * 1000)
    before = _settled_hash(page)
    applied = page.evaluate("() => globalThis.dyncourseLookahead.applied")

    # Keep the kernel busy, then step the slider once.
    page.evaluate(f"() => {{ ({_KERNEL_JS})().requestExecute({{code: 'import time; time.sleep(5)'}}); }}")
    page.wait_for_function(f"() => ({_KERNEL_JS})().status === 'busy'")
    handle.focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function(f"() => globalThis.dyncourseLookahead.applied > {applied}", timeout=5000)
    guessed = page.evaluate(f"""() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(
        () => r([({_HASH_JS})(), ({_KERNEL_JS})().status]))))""")
    assert guessed[1] == "busy", "the kernel finished its sleep before the guess was read"
    assert guessed[0] != before, "the figures did not change while the kernel was busy"

    # The kernel wakes up, handles the step (queued before this request) and draws it itself: the same
    # pixels and marks.
    page.evaluate(f"() => ({_KERNEL_JS})().requestExecute({{code: 'pass'}}).done.then(() => true)")
    after = _settled_hash(page)
    assert after == guessed[0]
    assert page.console_errors == []
