"""Browser tests of the pole-zero plotter, the damping explorer and the top animator in a real JupyterLab.

Each test renders one widget, checks that the browser logged no console errors, operates it as a user
would (a mouse drag on the s-plane, a key press on a slider, the play button) and checks the view
changed: readout text, the damping-type label, canvas pixels.  The top animator's playback rate is
measured here, in the browser, by counting canvas redraws over three seconds.  Screenshots go to
``artifacts/screenshots/``.
"""

from __future__ import annotations

import time

import pytest
from browser import WAIT_S  # every wait's bound: see tests/widgets/browser.py

pytestmark = [pytest.mark.browser, pytest.mark.slow]

MIN_FPS = 15.0


def _text(page, css: str) -> str:
    return page.locator(css).first.inner_text()


def _wait_text_change(page, css: str, before: str, timeout: float = WAIT_S * 1000) -> str:
    page.wait_for_function(
        "([sel, before]) => { const el = document.querySelector(sel); return !!el && el.innerText !== before; }",
        arg=[css, before], timeout=timeout)
    return _text(page, css)


def _wait_text_starts(page, css: str, start: str, timeout: float = WAIT_S * 1000) -> str:
    page.wait_for_function(
        "([sel, s]) => { const el = document.querySelector(sel); return !!el && el.innerText.startsWith(s); }",
        arg=[css, start], timeout=timeout)
    return _text(page, css)


def _wait_text_contains(page, css: str, part: str, timeout: float = WAIT_S * 1000) -> str:
    page.wait_for_function(
        "([sel, s]) => { const el = document.querySelector(sel); return !!el && el.innerText.includes(s); }",
        arg=[css, part], timeout=timeout)
    return _text(page, css)


_POLE_CENTRES_JS = """() => Array.from(document.querySelectorAll('.dyncourse-splane path.dot'))
    .filter((p) => (p.getAttribute('style') || '').includes('198, 40, 40'))
    .map((p) => { const r = p.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; })"""


def _settled_pole_centres(page, timeout: float = WAIT_S):
    """Both pole positions once the layout has stopped moving (four reads, 250 ms apart, agree)."""
    deadline = time.monotonic() + timeout
    reads = [page.evaluate(_POLE_CENTRES_JS)]
    while time.monotonic() < deadline:
        page.wait_for_timeout(250)
        reads = [*reads[-3:], page.evaluate(_POLE_CENTRES_JS)]
        if len(reads) == 4 and len(reads[0]) == 2 and all(r == reads[0] for r in reads):
            return reads[0]
    raise AssertionError(f"the poles did not hold still within {timeout} s: {reads}")


def test_pole_zero_plotter_drag_moves_a_pole_and_its_conjugate(open_widget_notebook):
    page = open_widget_notebook("pole-zero", ["from dyncourse.widgets import pole_zero_plotter",
                                              "w = pole_zero_plotter()\nw"], wait_for=".dyncourse-splane",
                                viewport=(1280, 1150))
    readout = ".dyncourse-pz-readout"
    page.wait_for_function("() => document.querySelectorAll('.dyncourse-splane path.dot').length >= 3")
    before = _text(page, readout)
    assert "-2 ± 1i" in before
    page.shot("pole-zero-initial")
    poles = _settled_pole_centres(page)
    assert len(poles) == 2
    x0, y0 = min(poles, key=lambda p: p[1])  # the upper pole
    page.mouse.move(x0, y0)
    page.mouse.down()
    for k in range(1, 16):
        page.mouse.move(x0 + 4 * k, y0 - 3 * k)
        time.sleep(0.02)
    page.mouse.up()
    after = _wait_text_change(page, readout, before)
    assert "-2 ± 1i" not in after
    # The kernel answers the drag events in turn, slowly on a loaded machine: wait for the state the
    # model is in (the dragged pole at the drop, its conjugate the mirror image), then read it settled.
    axis = 0.5 * (poles[0][1] + poles[1][1])
    page.wait_for_function(
        f"([x, y, axis]) => {{ const pts = ({_POLE_CENTRES_JS})(); if (pts.length !== 2) return false; "
        "const [lo, hi] = pts[0][1] < pts[1][1] ? pts : [pts[1], pts[0]]; "
        "return pts.every((p) => Math.abs(p[0] - x) < 3) && Math.abs(lo[1] - y) < 3 "
        "&& Math.abs(0.5 * (lo[1] + hi[1]) - axis) < 2; }",
        arg=[x0 + 60, y0 - 45, axis], timeout=WAIT_S * 1000)
    moved = sorted(_settled_pole_centres(page), key=lambda p: p[1])
    # Both poles moved right, and they stay mirror images about the real axis.
    axis_y = 0.5 * (moved[0][1] + moved[1][1])
    assert moved[0][0] == pytest.approx(x0 + 60, abs=3) and moved[1][0] == pytest.approx(x0 + 60, abs=3)
    assert axis_y == pytest.approx(0.5 * (poles[0][1] + poles[1][1]), abs=2)
    assert moved[0][1] == pytest.approx(y0 - 45, abs=3)
    page.shot("pole-zero-dragged")
    assert page.console_errors == []


def test_damping_explorer_key_press_changes_the_damping_type(open_widget_notebook):
    page = open_widget_notebook("damping", ["from dyncourse.widgets import damping_explorer",
                                            "w = damping_explorer(c=0.0)\nw"], wait_for=".dyncourse-splane",
                                viewport=(1280, 1200))
    label = ".dyncourse-damping-label"
    before = _text(page, label)
    assert before.startswith("undamped")
    readout_before = _text(page, ".dyncourse-damping-readout")
    page.shot("damping-initial")
    page.locator(".dyncourse-slider-c .noUi-handle").first.focus()
    page.keyboard.press("ArrowRight")  # c: 0 -> 0.05 N s/m
    assert _wait_text_starts(page, label, "underdamped").startswith("underdamped")
    assert _wait_text_change(page, ".dyncourse-damping-readout", readout_before) != readout_before
    page.locator("text=overlay the four damping cases").click()
    # The overlay's legend appears with the four cases.
    page.get_by_text("free motion, same m, k").first.wait_for(state="visible", timeout=WAIT_S * 1000)
    page.shot("damping-overlay")
    assert page.console_errors == []


_CANVAS_PIXELS_JS = """() => { const c = document.querySelector('canvas.dct-canvas');
    const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    return px.reduce((a, v, i) => (a + v * (i % 7 + 1)) % 1000003, 0); }"""


def test_top_animator_plays_smoothly_and_answers_the_sliders(open_widget_notebook):
    page = open_widget_notebook("top", ["from dyncourse.widgets import top_animator", "w = top_animator()\nw"],
                                wait_for="canvas.dct-canvas", viewport=(1280, 1100))
    canvas = page.locator("canvas.dct-canvas")
    page.wait_for_function("() => Number(document.querySelector('canvas.dct-canvas').dataset.draws) >= 1")
    still = page.evaluate(_CANVAS_PIXELS_JS)
    page.shot("top-initial")
    page.locator("button.dct-play").click()
    # Measure from the first played frame on, however long the play message takes to start it.
    first = int(canvas.get_attribute("data-draws"))
    page.wait_for_function(f"() => Number(document.querySelector('canvas.dct-canvas').dataset.draws) > {first}",
                           timeout=WAIT_S * 1000)
    d0, t0 = int(canvas.get_attribute("data-draws")), time.monotonic()
    page.wait_for_timeout(3000)
    d1, t1 = int(canvas.get_attribute("data-draws")), time.monotonic()
    fps = (d1 - d0) / (t1 - t0)
    reported = float(canvas.get_attribute("data-fps") or 0.0)
    page.shot("top-playing")
    assert fps > MIN_FPS, f"playback at {fps:.1f} frames per second"
    assert reported > MIN_FPS
    assert page.evaluate(_CANVAS_PIXELS_JS) != still
    page.locator("button.dct-play").click()  # pause

    readout = ".dyncourse-top-readout"
    assert "30.50°" not in _text(page, readout)
    page.locator(".dyncourse-slider-tilt .noUi-handle").first.focus()
    page.keyboard.press("ArrowRight")  # tilt 30 -> 30.5 deg: a new run
    assert "30.50°" in _wait_text_contains(page, readout, "30.50°")
    assert page.console_errors == []
