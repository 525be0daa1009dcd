"""Browser tests for the chapter 00-04 explorers: each renders in JupyterLab and answers the keyboard."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser


def _readout(page, css_class: str) -> str:
    return page.locator(f".{css_class}").first.inner_text()


def _press_right(page, slider_label: str, times: int = 1) -> None:
    """Focus the handle of the slider whose label contains ``slider_label`` and press ArrowRight."""
    slider = page.locator(".widget-slider", has_text=slider_label).first
    handle = slider.locator(".noUi-handle").first
    handle.focus()
    for _ in range(times):
        page.keyboard.press("ArrowRight")


def _wait_change(page, css_class: str, before: str, timeout: float = 20_000) -> str:
    page.wait_for_function(
        "([sel, before]) => { const el = document.querySelector(sel); return el && el.innerText !== before; }",
        arg=[f".{css_class}", before], timeout=timeout)
    return _readout(page, css_class)


def test_pendulum_explorer(open_widget_notebook):
    page = open_widget_notebook("pendulum", ["from widgets import pendulum_explorer",
                                             "w = pendulum_explorer()\nw"],
                                wait_for=".dc-pendulum-readout")
    page.locator(".dc-pendulum-explorer svg").first.wait_for(state="visible")
    page.shot("pendulum-initial")
    before = _readout(page, "dc-pendulum-readout")
    _press_right(page, "amplitude", 5)
    after = _wait_change(page, "dc-pendulum-readout", before)
    assert "95" not in before
    page.shot("pendulum-after-key")
    assert page.console_errors == []
