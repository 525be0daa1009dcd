"""A released notebook opens in JupyterLab without the unsaved marker.

When its kernel connects, JupyterLab writes the kernel's ``language_info`` and ``kernelspec`` into the
notebook's metadata; whatever differs from the stored value marks the notebook as changed before the
student has typed anything.  :func:`autograder.release.finish_release` stores what the kernel reports.

The course's real chapters are released with :func:`autograder.release.release` from a copy of
``assignments/source`` in a temporary folder, and each is opened in headless Chromium.  A copy of one
release with the metadata the release used to carry (``language_info = {"name": "python"}``) is opened
too, and must turn dirty at the same point: that shows the check sees the change it is looking for.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import nbformat
import pytest

from autograder.nbgrader_course import COURSE_ROOT, assignment_ids
from autograder.release import release

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "widgets"))
import browser  # noqa: E402  (the JupyterLab + Chromium harness of the widget tests)

pytestmark = [pytest.mark.browser, pytest.mark.slow]

_NBGRADER_CONFIG = """from pathlib import Path

from autograder.nbgrader_course import configure

c = get_config()  # noqa: F821
configure(c, Path(__file__).resolve().parent)
"""

# After the kernel's info and spec have arrived, JupyterLab's own handlers (registered on the same promises
# when the kernel connected, so run before this continuation) have written the metadata: no waiting on a clock.
_METADATA_SETTLED_JS = """
async (path) => {
  const panel = window.jupyterapp.shell.currentWidget;
  if (!panel || !panel.context || panel.context.path !== path) { return {error: "not open: " + path}; }
  const kernel = panel.sessionContext.session.kernel;
  const info = await kernel.info;
  await kernel.spec;
  await new Promise((resolve) => setTimeout(resolve, 0));
  const model = panel.context.model;
  return {dirty: model.dirty, stored: model.getMetadata("language_info"), reported: info.language_info};
}
"""


@pytest.fixture(scope="module")
def released_root(tmp_path_factory) -> Path:
    """A Lab root holding every chapter's released notebook, and the old-style control copy."""
    course = tmp_path_factory.mktemp("course")
    shutil.copytree(COURSE_ROOT / "source", course / "source",
                    ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__"))
    (course / "nbgrader_config.py").write_text(_NBGRADER_CONFIG)
    lab_root = tmp_path_factory.mktemp("lab")
    for folder in release(assignment_ids(course), root=course):
        for nb in folder.glob("*.ipynb"):
            shutil.copy(nb, lab_root / nb.name)
    first = sorted(lab_root.glob("*.ipynb"))[0]
    control = nbformat.read(first, as_version=4)
    control.metadata["language_info"] = {"name": "python"}
    nbformat.write(control, lab_root / "control-old-metadata.ipynb")
    return lab_root


def _open_and_settle(page, server: browser.LabServer, name: str) -> dict:
    ms = browser.WAIT_S * 1000
    server.clear_workspaces()
    page.goto(server.url(f"lab/tree/{name}?reset"), wait_until="domcontentloaded", timeout=ms)
    page.wait_for_function(browser._NOTEBOOK_READY_JS, timeout=ms, polling=250)
    state = page.evaluate(_METADATA_SETTLED_JS, name)
    assert "error" not in state, state
    return state


def test_every_released_notebook_opens_without_the_unsaved_marker(released_root, chromium):
    names = sorted(p.name for p in released_root.glob("*.ipynb") if not p.name.startswith("control"))
    assert len(names) == len(assignment_ids()), names
    with browser.LabServer(root=released_root) as server:
        page = chromium.new_page(viewport={"width": 1280, "height": 800})
        try:
            control = _open_and_settle(page, server, "control-old-metadata.ipynb")
            assert control["dirty"] is True, "the check would not see JupyterLab rewriting the metadata"
            server.shutdown_kernels()
            dirty = {}
            for name in names:
                state = _open_and_settle(page, server, name)
                assert state["stored"] == state["reported"], name
                dirty[name] = state["dirty"]
                server.shutdown_kernels()
        finally:
            page.close()
    assert not any(dirty.values()), dirty
