"""Fixtures for the widget tests: one JupyterLab server per session, one fresh page per browser test.

Usage in a browser test::

    @pytest.mark.browser
    def test_renders(open_widget_notebook):
        page = open_widget_notebook("damping", ["from dyncourse.widgets import damping_explorer",
                                                "w = damping_explorer()\\nw"])
        page.shot("damping-initial")           # artifacts/screenshots/damping-initial.png
        assert page.console_errors == []

Browser tests skip (with the reason) when ``/usr/bin/chromium`` or Playwright is missing.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import browser as _browser  # noqa: E402  (the harness lives next to this file)


@pytest.fixture(scope="session")
def lab_server():
    """A JupyterLab server on 127.0.0.1 (free port, temporary root and config), stopped at the end.

    It runs from the student environment (``.venv-student``, which ``make test`` builds) when there is
    one, so the widgets are tested as a student's machine runs them: from the installed runtime, with
    no instructor package importable.
    """
    student = _browser.REPO_ROOT / ".venv-student" / "bin" / "python"
    server = _browser.LabServer(python=student if student.is_file() else None)
    server.start()
    yield server
    server.stop()


@pytest.fixture(scope="module")
def _chromium():
    """A headless Chromium shared by a module's browser tests (skip when it is not installed).

    Module scope, not session: while Playwright's sync API is started it leaves its event loop marked
    as running in the main thread, which would change how widget code behaves in later, non-browser
    tests (anything asking ``asyncio.get_running_loop()``).
    """
    reason = _browser.chromium_missing_reason()
    if reason is not None and Path(_browser.CHROMIUM).exists() and _browser.wait_for_chromium(120):
        reason = None  # apt was still unpacking it
    if reason is not None:
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    pw = sync_playwright().start()
    chromium = _browser.launch_chromium(pw)
    yield chromium
    chromium.close()
    pw.stop()


def _safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", name).strip("-") or "notebook"


@pytest.fixture
def open_widget_notebook(_chromium, lab_server):
    """Factory: ``open_widget_notebook(name, cells, *, wait_for=None, timeout=120, viewport=(1280, 900))``.

    Writes ``<name>.ipynb`` with the given code cells into the server's root, opens it in a new browser
    context (``viewport`` pixels), runs all cells, waits for the widget output to render and returns the page with
    two extras: ``page.console_errors`` (console error messages and uncaught page errors, collected from
    the moment the page opened) and ``page.shot(name)`` (saves ``artifacts/screenshots/<name>.png`` and
    returns its path). Kernels and pages are closed at teardown.
    """
    contexts = []

    def _open(name: str, cells: list[str], *, wait_for: str | None = None, timeout: float = 120.0,
              viewport: tuple[int, int] = (1280, 900)):
        stem = _safe_name(name)
        _browser.write_notebook(lab_server.root / f"{stem}.ipynb", list(cells))
        context = _chromium.new_context(viewport={"width": viewport[0], "height": viewport[1]})
        contexts.append(context)
        page = context.new_page()
        # Playwright's 30 s default is short for a kernel on a loaded machine; every wait ends when its
        # condition holds, so a long bound costs nothing unless something is really broken.
        page.set_default_timeout(_browser.WAIT_S * 1000)
        errors: list[str] = []
        page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
        page.on("pageerror", lambda exc: errors.append(f"uncaught: {exc}"))
        page.console_errors = errors

        def shot(shot_name: str, **kwargs) -> Path:
            _browser.SCREENSHOT_DIR.mkdir(parents=True, exist_ok=True)
            path = _browser.SCREENSHOT_DIR / f"{_safe_name(shot_name)}.png"
            page.screenshot(path=str(path), **kwargs)
            return path

        page.shot = shot
        _browser.open_notebook(page, lab_server, f"{stem}.ipynb", timeout=timeout, wait_for=wait_for)
        return page

    yield _open
    for context in contexts:
        context.close()
    lab_server.shutdown_kernels()
    lab_server.clear_workspaces()
