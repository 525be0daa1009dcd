"""A student's feedback page, opened as a file in headless Chromium with the network cut off.

A shipped sample submission (``ada``'s 00-simulation) is graded with ``dyncourse grade`` and its
feedback page is opened from disk with every request other than ``file://`` aborted: the page must
need nothing from the network.  Then its formulas are laid-out MathML (no raw TeX left in the text
of the markdown cells), the student's figures from the sealed run are decoded images, and the
contents list names the exercises.  As a control, the same autograded notebook rendered with
nbgrader's own feedback template asks the network for MathJax and, cut off, shows raw TeX.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest
from fixture_course import read_csv, run_cli

from autograder import registry

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "widgets"))
import browser  # noqa: E402  (Chromium's path and launch flags)

pytestmark = [pytest.mark.browser, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
ASSIGNMENT = "00-simulation"
STUDENT = "ada"

_PAGE_FACTS_JS = """
() => {
  const maths = Array.from(document.querySelectorAll("math"));
  const boxes = maths.map((m) => m.getBoundingClientRect());
  const cells = Array.from(document.querySelectorAll(".text_cell_render"));
  const figures = Array.from(document.querySelectorAll(".output_png img"));
  return {
    maths: maths.length,
    mathml: maths.filter((m) => m instanceof MathMLElement).length,
    empty: boxes.filter((b) => !(b.width > 0 && b.height > 0)).length,
    fraction_taller: (() => {
      const f = document.querySelector("math mfrac");
      const i = document.querySelector("math mi");
      return f && i ? f.getBoundingClientRect().height > 1.5 * i.getBoundingClientRect().height : null;
    })(),
    texts: cells.map((c) => c.innerText),
    figures: figures.map((img) => ({complete: img.complete, width: img.naturalWidth, height: img.naturalHeight})),
    contents: Array.from(document.querySelectorAll("#toc li a")).map((a) => a.textContent.trim()),
  };
}
"""


@pytest.fixture(scope="module")
def graded(tmp_path_factory) -> Path:
    """The output folder of ``dyncourse grade`` on ada's 00-simulation sample, feedback included."""
    sample = ROOT / "assignments" / "samples" / STUDENT / ASSIGNMENT
    if not sample.is_dir():
        pytest.skip("the sample submissions are not built (python -m autograder.samples)")
    subs = tmp_path_factory.mktemp("subs")
    shutil.copytree(sample, subs / STUDENT / ASSIGNMENT)
    out = tmp_path_factory.mktemp("feedback") / "out"
    rc, _, stderr = run_cli(["grade", ASSIGNMENT, "--submissions", str(subs), "--out", str(out), "--workers", "1",
                             "--quiet"])
    assert rc == 0, stderr[-2000:]
    assert any(r["status"] == "passed" for r in read_csv(out / "grades.csv"))
    return out


def open_offline(chromium, path: Path, name: str):
    """Open ``path`` as a file with every other request aborted; returns (page facts, aborted URLs)."""
    aborted: list[str] = []

    def gate(route):
        if route.request.url.startswith("file://"):
            route.continue_()
        else:
            aborted.append(route.request.url)
            route.abort()

    context = chromium.new_context()
    try:
        page = context.new_page()
        page.route("**/*", gate)
        page.goto(path.resolve().as_uri(), wait_until="load", timeout=browser.WAIT_S * 1000)
        page.wait_for_function("() => Array.from(document.images).every((img) => img.complete)",
                               timeout=browser.WAIT_S * 1000)
        facts = page.evaluate(_PAGE_FACTS_JS)
        browser.SCREENSHOT_DIR.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(browser.SCREENSHOT_DIR / f"{name}.png"))
    finally:
        context.close()
    return facts, aborted


@pytest.fixture(scope="module")
def feedback_page(chromium, graded):
    """(facts, aborted requests) of ada's feedback page, opened once."""
    page = graded / "feedback" / STUDENT / ASSIGNMENT / f"{ASSIGNMENT}.html"
    return open_offline(chromium, page, "feedback-offline")


def test_feedback_page_needs_no_network_and_renders_its_formulas(feedback_page):
    facts, aborted = feedback_page
    assert aborted == []
    assert facts["maths"] > 100 and facts["mathml"] == facts["maths"]
    assert facts["empty"] == 0  # every formula is laid out
    assert facts["fraction_taller"] is True  # as mathematics: a fraction stands taller than a letter
    raw = [(n, token) for n, text in enumerate(facts["texts"])
           for token in ("\\frac", "\\dot", "\\begin", "\\theta", "$") if token in text]
    assert raw == [], raw


def test_feedback_page_shows_the_students_figures(feedback_page):
    facts, _ = feedback_page
    assert len(facts["figures"]) >= 5  # the sample's plotting cells
    assert all(f["complete"] and f["width"] > 0 and f["height"] > 0 for f in facts["figures"]), facts["figures"]


def test_feedback_contents_list_names_the_exercises(feedback_page):
    facts, _ = feedback_page
    assert "Test cell" not in facts["contents"]
    functions = {ex.function for ex in registry.by_assignment(ASSIGNMENT)}
    named = {entry.split(":")[0] for entry in facts["contents"]}
    assert functions <= named, (functions, facts["contents"])


def test_control_nbgraders_own_page_needs_the_network_for_its_formulas(chromium, graded, tmp_path):
    # nbgrader's own generate_feedback (its template, MathJax from a CDN) on a copy of the same output folder
    from autograder.nbgrader_course import api

    out = tmp_path / "out"
    shutil.copytree(graded, out)
    shutil.rmtree(out / "feedback")
    result = api(out).generate_feedback(ASSIGNMENT, STUDENT)
    assert result.get("success"), result
    facts, aborted = open_offline(chromium, out / "feedback" / STUDENT / ASSIGNMENT / f"{ASSIGNMENT}.html",
                                  "feedback-offline-nbgrader-control")
    assert any("mathjax" in url.lower() for url in aborted)
    assert facts["maths"] == 0 and any("\\frac" in text for text in facts["texts"])
