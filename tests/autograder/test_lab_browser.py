"""``dyncourse lab``: the student's and the instructor's JupyterLab, in headless Chromium.

The course is the pendulum fixture course (``fixture_course.py``), written and released in a
temporary folder; each view gets its own JupyterLab, started the way ``lab_command`` starts it --
the working folder from :func:`prepare_student_folder`, the Jupyter config from
:func:`write_lab_config` -- on a free port.  Each browser test checks one view against the other:
what the student must not see is asserted present in the instructor's view, so neither check can
pass because the page simply has not loaded.

The first two tests need no browser: ``lab_command(..., dry_run=True)`` and the rule that preparing
the student's folder never overwrites their edited notebook.
"""

from __future__ import annotations

import json
import os
import sys
import urllib.error
import urllib.request
from pathlib import Path

import nbformat
import pytest
from fixture_course import ASSIGNMENT, NOTEBOOK, SOLUTION_MARKER, write_source_course

from autograder.lab import lab_command, prepare_student_folder, stale_releases, write_lab_config

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "widgets"))
import browser  # noqa: E402  (the JupyterLab + Chromium harness of the widget tests)

NB_REL = f"{ASSIGNMENT}/{NOTEBOOK}.ipynb"
CREATE_ASSIGNMENT_PANEL = "nbgrader-create_assignemnt"  # nbgrader 0.9's id, misspelt as it is

_NBGRADER_CONFIG = """from pathlib import Path

from autograder.nbgrader_course import configure

c = get_config()  # noqa: F821
configure(c, Path(__file__).resolve().parent)
"""

# What the page offers: menu-bar labels, right-sidebar panels, nbgrader commands, the notebook's text.
_VIEW_JS = """
() => {
  const app = window.jupyterapp;
  const panel = app.shell.currentWidget;
  const commands = ["nbgrader:open-formgrader", "nbgrader:open-create-assignment",
                    "nbgrader:open-assignment-list"];
  return {
    menus: Array.from(document.querySelectorAll(".lm-MenuBar-itemLabel")).map((e) => e.textContent),
    right: Array.from(app.shell.widgets("right")).map((w) => w.id),
    commands: commands.filter((c) => app.commands.hasCommand(c)),
    title: panel.title.label,
    sources: Array.from(panel.content.model.cells).map((c) => c.sharedModel.getSource()),
  };
}
"""


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> Path:
    """The fixture course root, released (by ``prepare_student_folder``, as ``dyncourse lab`` does)."""
    root = write_source_course(tmp_path_factory.mktemp("labcourse"))
    (root / "nbgrader_config.py").write_text(_NBGRADER_CONFIG)
    prepare_student_folder(tmp_path_factory.mktemp("first-student"), root=root)
    return root


def _status(url: str) -> int:
    try:
        with urllib.request.urlopen(url, timeout=browser.WAIT_S) as r:
            return r.status
    except urllib.error.HTTPError as exc:
        return exc.code


# ---------------------------------------------------------------------------------------------
# Without a browser


def test_dry_run_prepares_both_views_and_returns_a_complete_command(course, tmp_path):
    port = browser.free_port()
    work = tmp_path / "work"
    cmd = lab_command(work=work, dry_run=True, root=course, config_dir=tmp_path / "student", port=port)
    assert cmd[0] == "env" and cmd[cmd.index("-m") + 1] == "jupyterlab"
    assert cmd[cmd.index("-C") + 1] == str(work.resolve())
    assert f"JUPYTER_CONFIG_DIR={(tmp_path / 'student').resolve()}" in cmd
    assert f"--ServerApp.root_dir={work.resolve()}" in cmd
    assert f"--ServerApp.port={port}" in cmd  # it was free a moment ago
    assert "--ServerApp.ip=127.0.0.1" in cmd
    copied = nbformat.read(work / NB_REL, as_version=4)  # the release, copied for the student
    assert SOLUTION_MARKER not in json.dumps(copied)
    assert "raise NotImplementedError" in json.dumps(copied)
    page = json.loads((tmp_path / "student" / "labconfig" / "page_config.json").read_text())
    assert page["disabledExtensions"]["@jupyter/nbgrader:menu"] is True
    assert page["disabledExtensions"]["@jupyter/nbgrader:create-assignment"] is True
    server = json.loads((tmp_path / "student" / "jupyter_server_config.json").read_text())
    extensions = server["ServerApp"]["jpserver_extensions"]
    assert extensions["nbgrader.server_extensions.formgrader"] is False
    assert extensions["nbgrader.server_extensions.validate_assignment"] is True

    cmd = lab_command(instructor=True, dry_run=True, root=course, config_dir=tmp_path / "instructor",
                      port=port)
    assert cmd[cmd.index("-C") + 1] == str(course.resolve())  # nbgrader_config.py is read from there
    assert f"--ServerApp.root_dir={course.resolve()}" in cmd
    page = json.loads((tmp_path / "instructor" / "labconfig" / "page_config.json").read_text())
    assert not any(name.startswith("@jupyter/nbgrader") for name in page["disabledExtensions"])
    server = json.loads((tmp_path / "instructor" / "jupyter_server_config.json").read_text())
    assert server["ServerApp"]["jpserver_extensions"]["nbgrader.server_extensions.formgrader"] is True


def test_preparing_again_never_overwrites_the_students_notebook(course, tmp_path):
    work = tmp_path / "work"
    first = prepare_student_folder(work, root=course)
    # the notebook and, beside it, the public check data its check() cells judge from
    assert sorted(first) == sorted([work / NB_REL, (work / NB_REL).parent / "dyncourse-checks.json"])
    mine = nbformat.read(work / NB_REL, as_version=4)
    mine.cells.append(nbformat.v4.new_markdown_cell("my own notes"))
    nbformat.write(mine, work / NB_REL)
    edited = (work / NB_REL).read_bytes()

    # The source changes after the release: the release is made again, the student's copy stays.
    released = course / "release" / NB_REL
    before = (course / "source" / NB_REL).stat().st_mtime - 60.0
    os.utime(released, (before, before))
    assert stale_releases(course) == [ASSIGNMENT]
    assert prepare_student_folder(work, root=course) == []
    assert stale_releases(course) == []
    assert released.stat().st_mtime > before + 30.0
    assert (work / NB_REL).read_bytes() == edited

    # A notebook the student deleted comes back from the release.
    (work / NB_REL).unlink()
    assert prepare_student_folder(work, root=course) == [work / NB_REL]
    assert "my own notes" not in (work / NB_REL).read_text()


# ---------------------------------------------------------------------------------------------
# In the browser: one JupyterLab per view


def _open(chromium, server: browser.LabServer, relpath: str, shot: str, *, ready_js: str):
    """Open ``relpath`` and wait until ``ready_js`` (a page condition) holds, then take a screenshot.

    Lab activates its plugins (menus, side panels, nbgrader's commands) after the notebook is ready, and
    on a loaded machine seconds after; what the page offers is only read once it has finished.
    """
    context = chromium.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(browser.WAIT_S * 1000)
    page.goto(server.url(f"lab/tree/{relpath}?reset"), wait_until="domcontentloaded")
    page.wait_for_function(browser._NOTEBOOK_READY_JS, polling=250)
    page.locator(".jp-NotebookPanel-toolbar").first.wait_for(state="visible")
    page.wait_for_function(ready_js, polling=250)
    browser.SCREENSHOT_DIR.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(browser.SCREENSHOT_DIR / f"{shot}.png"))
    return context, page


# The student's page is complete when its menus, the notebook's cells and nbgrader's validate button (the
# one nbgrader plugin it keeps) are there; only then does the absence of the instructor's tools mean anything.
_STUDENT_READY_JS = """
() => {
  const labels = Array.from(document.querySelectorAll(".lm-MenuBar-itemLabel")).map((e) => e.textContent);
  const panel = window.jupyterapp.shell.currentWidget;
  return labels.includes("File") && labels.includes("Help") && panel.content.model.cells.length > 0
    && !!document.querySelector(".jp-NotebookPanel-toolbar .validate-button");
}
"""

# The instructor's page is complete when nbgrader's menu, its create-assignment panel and formgrader's
# command have all been added.
_INSTRUCTOR_READY_JS = f"""
() => {{
  const app = window.jupyterapp;
  const labels = Array.from(document.querySelectorAll(".lm-MenuBar-itemLabel")).map((e) => e.textContent);
  return labels.includes("Nbgrader") && app.commands.hasCommand("nbgrader:open-formgrader")
    && Array.from(app.shell.widgets("right")).some((w) => w.id === "{CREATE_ASSIGNMENT_PANEL}")
    && app.shell.currentWidget.content.model.cells.length > 0;
}}
"""


# Once the kernel's info and spec have arrived, JupyterLab's own handlers (registered on the same promises when
# the kernel connected, so run before this continuation) have written them into the notebook's metadata:
# whatever differed from the stored values has made the notebook dirty by now (test_clean_open_browser.py
# shows it does, with a control notebook).
_SETTLED_DIRTY_JS = """
async () => {
  const panel = window.jupyterapp.shell.currentWidget;
  await panel.sessionContext.session.kernel.info;
  await panel.sessionContext.session.kernel.spec;
  await new Promise((resolve) => setTimeout(resolve, 0));
  return panel.context.model.dirty;
}
"""


@pytest.mark.browser
@pytest.mark.slow
def test_student_view_hides_the_instructor_tools_and_keeps_validate(course, chromium, tmp_path):
    work = tmp_path / "work"
    prepare_student_folder(work, root=course)
    config = write_lab_config(tmp_path / "config", instructor=False)
    with browser.LabServer(work, config_dir=config) as server:
        context, page = _open(chromium, server, NB_REL, "lab-student-view", ready_js=_STUDENT_READY_JS)
        try:
            # the student's copy of the release opens without the unsaved marker
            assert page.evaluate(_SETTLED_DIRTY_JS) is False
            view = page.evaluate(_VIEW_JS)
            assert view["title"] == f"{NOTEBOOK}.ipynb"
            text = "\n".join(view["sources"])
            assert "def pendulum_rhs(t, z, p):" in text and "raise NotImplementedError" in text
            assert SOLUTION_MARKER not in text
            assert "Nbgrader" not in view["menus"] and "File" in view["menus"]
            assert CREATE_ASSIGNMENT_PANEL not in view["right"]
            assert view["commands"] == []
            assert _status(server.url("formgrader")) == 404
            assert _status(server.url("formgrader/api/assignments")) == 404

            button = page.locator(".jp-NotebookPanel-toolbar .validate-button")
            assert button.count() == 1 and button.is_visible()
            button.click()  # nbgrader validates the saved notebook in the server: the blank release fails
            dialog = page.locator(".jp-Dialog")
            dialog.wait_for(state="visible", timeout=120_000)
            page.wait_for_function(
                "() => { const d = document.querySelector('.jp-Dialog');"
                " return !!d && /Validation Results|failed|passed/.test(d.innerText); }",
                timeout=120_000, polling=250)
            report = dialog.inner_text()
            page.screenshot(path=str(browser.SCREENSHOT_DIR / "lab-student-validate.png"))
            assert "failed" in report and "NotImplementedError" in report, report
        finally:
            context.close()


@pytest.mark.browser
@pytest.mark.slow
def test_instructor_view_has_the_nbgrader_menu_create_assignment_and_formgrader(course, chromium, tmp_path):
    config = write_lab_config(tmp_path / "config", instructor=True)
    with browser.LabServer(course, config_dir=config) as server:
        context, page = _open(chromium, server, f"source/{NB_REL}", "lab-instructor-view",
                              ready_js=_INSTRUCTOR_READY_JS)
        try:
            view = page.evaluate(_VIEW_JS)
            assert SOLUTION_MARKER in "\n".join(view["sources"])  # the source notebook, solutions and all
            assert "Nbgrader" in view["menus"]
            assert CREATE_ASSIGNMENT_PANEL in view["right"]
            assert "nbgrader:open-formgrader" in view["commands"]
            assert _status(server.url("formgrader")) == 200
            with urllib.request.urlopen(server.url("formgrader/api/assignments"), timeout=browser.WAIT_S) as r:
                assignments = json.loads(r.read())
            assert ASSIGNMENT in [a["name"] for a in assignments]
        finally:
            context.close()
