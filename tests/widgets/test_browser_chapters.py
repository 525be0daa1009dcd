"""Browser tests for the chapter 00-04 explorers: each renders in JupyterLab and answers the keyboard.

Every test opens a notebook that displays one explorer, checks there are no console errors, moves one
slider with the keyboard (focus its handle, press ArrowRight) and waits until the view shows it: a
readout's text changes and, for the Matplotlib views, the canvas pixels change too.  Screenshots go
to ``artifacts/screenshots/``.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from browser import WAIT_S  # every wait's bound: see tests/widgets/browser.py

pytestmark = [pytest.mark.browser, pytest.mark.slow]


@pytest.fixture(autouse=True)
def _fresh_workspace(lab_server):
    """Start every test with no Lab tabs to restore.

    Lab remembers the open notebooks in its workspace and reopens them on the next page: each one
    would start a kernel of its own and, once autosaved, render widget outputs whose models died
    with the previous kernel ("widget model not found" in the console).
    """
    def clear():
        for f in Path(lab_server.workspaces_dir).glob("*"):
            if f.is_file():
                f.unlink()

    clear()
    yield
    clear()


def _text(page, css: str) -> str:
    return page.locator(css).first.inner_text()


def _press(page, slider_label: str, key: str = "ArrowRight", times: int = 1) -> None:
    """Focus the handle of the slider whose label contains ``slider_label`` and press ``key``."""
    slider = page.locator(".widget-slider", has_text=slider_label).first
    slider.locator(".noUi-handle").first.focus()
    for _ in range(times):
        page.keyboard.press(key)


def _wait_text_change(page, css: str, before: str, timeout: float = WAIT_S * 1000) -> str:
    page.wait_for_function(
        "([sel, before]) => { const el = document.querySelector(sel); return !!el && el.innerText !== before; }",
        arg=[css, before], timeout=timeout)
    return _text(page, css)


def _wait_text_contains(page, css: str, expected: str, timeout: float = WAIT_S * 1000) -> str:
    page.wait_for_function(
        "([sel, s]) => { const el = document.querySelector(sel); return !!el && el.innerText.includes(s); }",
        arg=[css, expected], timeout=timeout)
    return _text(page, css)


def _wait_text_lacks(page, css: str, gone: str, timeout: float = WAIT_S * 1000) -> str:
    """Wait until the element's text no longer holds ``gone`` (a readout may redraw in more than one step)."""
    page.wait_for_function(
        "([sel, s]) => { const el = document.querySelector(sel); return !!el && !el.innerText.includes(s); }",
        arg=[css, gone], timeout=timeout)
    return _text(page, css)


def _canvas(page, root: str):
    # ipympl draws the figure into the first canvas of its widget (the second is the rubber band).
    return page.locator(f"{root} .jupyter-matplotlib-canvas-div canvas").first


def _wait_canvas_drawn(page, root: str, timeout: float = WAIT_S) -> bytes:
    """Wait for ipympl to paint the figure (a blank canvas is one colour); return its pixels as PNG."""
    canvas = _canvas(page, root)
    canvas.wait_for(state="visible", timeout=timeout * 1000)
    page.wait_for_function(
        """(sel) => { const c = document.querySelector(sel); if (!c || !c.width) return false;
                     const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
                     for (let i = 4; i < d.length; i += 4 * 97) { if (d[i] !== d[0]) return true; }
                     return false; }""",
        arg=f"{root} .jupyter-matplotlib-canvas-div canvas", timeout=timeout * 1000)
    return canvas.screenshot()


def _wait_canvas_change(page, root: str, before: bytes, timeout: float = WAIT_S) -> bytes:
    """Wait until the figure differs from ``before`` and then holds still (throttled updates settle)."""
    deadline = time.monotonic() + timeout
    last = before
    while time.monotonic() < deadline:
        now = _canvas(page, root).screenshot()
        if now != before and now == last:
            return now
        last = now
        time.sleep(0.3)
    raise AssertionError(f"the figure in {root} did not change and settle within {timeout} s")


def test_pendulum_explorer(open_widget_notebook):
    page = open_widget_notebook("pendulum", ["from dyncourse.widgets import pendulum_explorer",
                                             "w = pendulum_explorer()\nw"],
                                wait_for=".dc-pendulum-readout")
    page.locator(".dc-pendulum-explorer svg").first.wait_for(state="visible")
    page.shot("pendulum-initial")
    before = _text(page, ".dc-pendulum-readout")
    assert "2.3678" in before  # exact period of a 90-degree release with l = 1 m: 2.36784 s
    _press(page, "amplitude", times=5)
    # 95 degrees: 4 sqrt(l/g) K(sin^2(47.5 deg)) = 2.41738 s (the burst of key presses is throttled,
    # so wait for the last value rather than the first change).
    _wait_text_contains(page, ".dc-pendulum-readout", "2.41738")
    bob = page.locator(".dc-pendulum-explorer .bqplot").first  # the swinging-bob figure (SVG)
    bob_pixels = bob.screenshot()
    frame_before = _text(page, ".dc-pendulum-frame")
    _press(page, "frame", times=20)
    # 200 frames span two periods, 2 x 2.41738 s: frame 20 is at 20/199 x 4.83477 s = 0.486 s.
    _wait_text_contains(page, ".dc-pendulum-frame", "t = 0.49 s")
    assert frame_before != _text(page, ".dc-pendulum-frame")
    deadline = time.monotonic() + WAIT_S
    while bob.screenshot() == bob_pixels:  # the bob has moved on screen
        assert time.monotonic() < deadline, "the bob did not move"
        time.sleep(0.25)
    page.shot("pendulum-after-keys")
    assert page.console_errors == []


def test_frame_explorer(open_widget_notebook):
    page = open_widget_notebook("frames", ["from dyncourse.widgets import frame_explorer", "w = frame_explorer()\nw"],
                                wait_for=".dc-frames-readout")
    root = ".dc-frames-explorer"
    pixels = _wait_canvas_drawn(page, root)
    page.shot("frames-initial")
    before = _text(page, ".dc-frames-readout")
    _press(page, "position", times=10)
    _wait_text_change(page, ".dc-frames-readout", before)
    assert "m/s²" in _wait_text_contains(page, ".dc-frames-readout", "m/s²")
    _wait_canvas_change(page, root, pixels)
    page.shot("frames-after-key")
    assert page.console_errors == []


def test_euler_angle_explorer(open_widget_notebook):
    page = open_widget_notebook("euler", ["from dyncourse.widgets import euler_angle_explorer",
                                          "w = euler_angle_explorer(sequence='3-2-1', angles_deg=(30, 89, 10))\nw"],
                                wait_for=".dc-euler-matrix")
    root = ".dc-euler-explorer"
    pixels = _wait_canvas_drawn(page, root)
    assert "Near gimbal lock" in _text(page, ".dc-gimbal")
    page.shot("euler-near-lock")
    before = _text(page, ".dc-euler-matrix")
    _press(page, "pitch")  # 89 -> 90 degrees: cos(theta) = 0
    _wait_text_change(page, ".dc-euler-matrix", before)
    page.wait_for_function("() => document.querySelector('.dc-gimbal').innerText.startsWith('Gimbal lock')",
                           timeout=WAIT_S * 1000)
    _wait_canvas_change(page, root, pixels)
    page.shot("euler-gimbal-lock")
    assert page.console_errors == []


def test_projectile_explorer(open_widget_notebook):
    page = open_widget_notebook("projectile", ["from dyncourse.widgets import projectile_explorer",
                                               "w = projectile_explorer()\nw"],
                                wait_for=".dc-projectile-readout")
    root = ".dc-projectile-explorer"
    pixels = _wait_canvas_drawn(page, root)
    before = _text(page, ".dc-projectile-readout")
    assert "195.39 m" in before  # drag-free range of the guide's baseball, closed form 195.391 m
    page.shot("projectile-initial")
    _press(page, "launch angle")
    # Wait for the drag-free range itself to change: the readout's first change need not be the last.
    after = _wait_text_lacks(page, ".dc-projectile-readout", "195.39 m")
    assert "195.39 m" not in after and after != before
    _wait_canvas_change(page, root, pixels)
    page.shot("projectile-after-key")
    assert page.console_errors == []


def test_rotating_frame_explorer(open_widget_notebook):
    page = open_widget_notebook("rotating", ["from dyncourse.widgets import rotating_frame_explorer",
                                             "w = rotating_frame_explorer()\nw"],
                                wait_for=".dc-table-readout")
    root = ".dc-table-scene"
    pixels = _wait_canvas_drawn(page, root)
    page.shot("rotating-table-initial")
    before = _text(page, ".dc-table-readout")
    assert "2.25 N" in before  # m (v + Omega r)^2 / r = 1 (0.5 + 1)^2 / 1 N
    _press(page, "table rate")
    assert _wait_text_lacks(page, ".dc-table-readout", "2.25 N") != before
    _wait_canvas_change(page, root, pixels)
    page.shot("rotating-table-after-key")

    # Switch scenes by keyboard: focus the button and press Enter.
    page.get_by_role("button", name="bead on hoop").focus()
    page.keyboard.press("Enter")
    page.locator(".dc-hoop-readout").first.wait_for(state="visible", timeout=WAIT_S * 1000)
    hoop_pixels = _wait_canvas_drawn(page, ".dc-hoop-scene")
    hoop_before = _text(page, ".dc-hoop-readout")
    assert "4.429 rad/s" in hoop_before  # critical speed sqrt(9.81 / 0.5)
    _press(page, "hoop spin", times=3)
    _wait_text_contains(page, ".dc-hoop-readout", "60.4°")  # Omega 6.3: arccos(9.81 / (0.5 * 6.3^2))
    _wait_canvas_change(page, ".dc-hoop-scene", hoop_pixels)
    _canvas(page, ".dc-hoop-scene").scroll_into_view_if_needed()
    page.shot("rotating-hoop-after-key")
    assert page.console_errors == []
