"""The pole-zero plotter's responses computed in the browser during a drag, held to python-control's.

The kernel is kept busy (a ``time.sleep`` through the notebook's kernel) while a pole is dragged, so the
response plots can only change from the browser's own computation.  After the drop the kernel computes
the same system with python-control (``impulse_response``, ``step_response``, ``frequency_response``),
and its arrays must match the browser's last ones.
"""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from browser import WAIT_S

pytestmark = [pytest.mark.browser, pytest.mark.slow]

_KERNEL_JS = "window.jupyterapp.shell.currentWidget.sessionContext.session.kernel"

_RESPONSES_HASH_JS = """() => {
  let h = 0;
  for (const svg of document.querySelectorAll('.jp-OutputArea svg')) {
    if (svg.closest('.dyncourse-splane')) continue;
    const s = svg.innerHTML;
    for (let i = 0; i < s.length; i++) h = (Math.imul(h ^ s.charCodeAt(i), 16777619) + 0x9e3779b9) | 0;
  }
  return h;
}"""

_POLES_JS = """() => Array.from(document.querySelectorAll('.dyncourse-splane path.dot'))
    .filter((p) => (p.getAttribute('style') || '').includes('198, 40, 40'))
    .map((p) => { const r = p.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; })"""

# What the kernel holds, printed through the notebook's kernel.
_KERNEL_ARRAYS_JS = f"""() => new Promise((resolve) => {{
  const code = "import json; print(json.dumps({{'t': w.response_line.x.tolist(), " +
    "'y': w.response_line.y.tolist(), 'omega': w.magnitude_line.x.tolist(), 'db': w.magnitude_line.y.tolist()}}))";
  const future = {_KERNEL_JS}.requestExecute({{code}});
  let out = '';
  future.onIOPub = (msg) => {{ if (msg.header.msg_type === 'stream') out += msg.content.text; }};
  future.done.then(() => resolve(out));
}})"""


def _settled_poles(page):
    reads = []
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        reads = [*reads[-3:], page.evaluate(_POLES_JS)]
        if len(reads) == 4 and len(reads[0]) == 2 and all(r == reads[0] for r in reads):
            return reads[0]
        page.wait_for_timeout(250)
    raise AssertionError(f"the poles did not hold still: {reads}")


@pytest.mark.parametrize("cell", [
    "w = pole_zero_plotter()",  # (2s + 1) / (s^2 + 4s + 5), impulse response
    "w = pole_zero_plotter([1.0, 3.0, 4.0], [1.0, 2.0, 5.0], response='step')",  # biproper, step
])
def test_a_drag_is_drawn_by_the_browser_and_matches_python_control(open_widget_notebook, cell):
    page = open_widget_notebook("pz-guess", [f"from dyncourse.widgets import pole_zero_plotter\n{cell}\nw"],
                                wait_for=".dyncourse-splane", viewport=(1280, 1150))
    page.wait_for_function("() => document.querySelectorAll('.dyncourse-splane path.dot').length >= 3")
    x0, y0 = min(_settled_poles(page), key=lambda p: p[1])  # the upper pole of the pair
    before = page.evaluate(_RESPONSES_HASH_JS)

    page.evaluate(f"() => {{ {_KERNEL_JS}.requestExecute({{code: 'import time; time.sleep(6)'}}); }}")
    page.wait_for_function(f"() => {_KERNEL_JS}.status === 'busy'")
    page.mouse.move(x0, y0)
    page.mouse.down()
    for k in range(1, 9):
        page.mouse.move(x0 - 5 * k, y0 - 4 * k)
        page.wait_for_timeout(30)
    drawn = page.evaluate(f"() => [(globalThis.dyncoursePoleZeroGuess || {{}}).drawn || 0, {_KERNEL_JS}.status]")
    during = page.evaluate(_RESPONSES_HASH_JS)
    page.mouse.up()
    assert drawn[1] == "busy", "the kernel woke up before the browser's drawing was checked"
    assert drawn[0] >= 1 and during != before, "the responses did not change while the kernel was busy"
    guess = page.evaluate("() => globalThis.dyncoursePoleZeroGuess.last")

    # The kernel's answer for the drop point, which is the last point the browser computed.
    kernel = json.loads(page.evaluate(_KERNEL_ARRAYS_JS))
    for key in ("t", "y", "omega", "db"):
        ours, theirs = np.asarray(guess[key]), np.asarray(kernel[key])
        assert ours.shape == theirs.shape, key
        scale = max(float(np.max(np.abs(theirs))), 1e-12)
        np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-7 * scale, err_msg=key)
    assert page.console_errors == []
