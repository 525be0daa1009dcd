"""The feedback page's memos: warmed from the release, they change no byte of a page and save its slow parts.

The truth each page is compared with is the same page rendered with every memo empty and no template
bytecode, in this process, by nbgrader's ``generate_feedback`` on a copy of the graded fixture class.
"""

from __future__ import annotations

import shutil

import pytest
from fixture_course import ASSIGNMENT, NOTEBOOK
from jinja2 import DictLoader, Environment

import autograder.feedback_exporter as fe
import autograder.feedback_math as fm
from autograder.nbgrader_course import generate_feedback, gradebook_url, warm_feedback

STUDENTS = ("alice", "bob", "blank")


def _forget_everything():
    fe._HIGHLIGHTED.clear()
    fm._RENDERED.clear()
    fe._BYTECODE.code.clear()


@pytest.fixture
def class_copy(graded_class, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(graded_class.out, out)
    yield out
    _forget_everything()  # no memo of this copy's pages is left to later tests


def _pages(out) -> dict[str, bytes]:
    db = gradebook_url(out, None)
    for student in STUDENTS:
        assert generate_feedback(out, ASSIGNMENT, student, db)["success"]
    return {s: (out / "feedback" / s / ASSIGNMENT / f"{NOTEBOOK}.html").read_bytes() for s in STUDENTS}


def test_pages_made_after_the_warm_up_are_byte_identical_to_pages_made_from_nothing(class_copy, monkeypatch):
    import nbconvert.filters.highlight as highlight

    _forget_everything()
    monkeypatch.setattr(fe, "_BYTECODE", None)  # no bytecode at all: each template compiled from its source
    truth = _pages(class_copy)
    monkeypatch.undo()
    _forget_everything()

    seconds = warm_feedback(sorted((class_copy / "release" / ASSIGNMENT).glob("*.ipynb")))
    assert seconds > 0
    assert fe._HIGHLIGHTED and fm._RENDERED and fe._BYTECODE.code  # the release filled all three

    calls = []
    real = highlight._pygments_highlight
    monkeypatch.setattr(highlight, "_pygments_highlight", lambda source, *a, **k: calls.append(source) or
                        real(source, *a, **k))
    assert _pages(class_copy) == truth
    # Only code the students wrote themselves was highlighted: the blank submission is the release's code.
    released_code = {c.source for c in __import__("nbformat").read(
        str(class_copy / "release" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"), as_version=4).cells
        if c.cell_type == "code"}
    assert calls, "alice's and bob's functions are their own"
    assert not any(source in released_code for source in calls)


def test_template_bytecode_is_reused_and_an_edited_template_is_compiled_again():
    cache = fe.TemplateBytecode()
    templates = {"page": "Score: {{ x }}"}

    def environment():
        env = Environment(loader=DictLoader(templates))
        env.bytecode_cache = cache
        compiled = []
        real = env.compile
        env.compile = lambda *a, **k: compiled.append(a[1] if len(a) > 1 else k.get("name")) or real(*a, **k)
        return env, compiled

    env, compiled = environment()
    assert env.get_template("page").render(x=3) == "Score: 3"
    assert compiled == ["page"] and len(cache.code) == 1

    env, compiled = environment()  # a new environment, as nbconvert makes for every page
    assert env.get_template("page").render(x=4) == "Score: 4"
    assert compiled == []  # loaded from the bytecode

    templates["page"] = "Points: {{ x }}"  # the template file edited: its checksum no longer matches
    env, compiled = environment()
    assert env.get_template("page").render(x=5) == "Points: 5"
    assert compiled == ["page"]


def test_a_memo_starts_again_at_its_bound(monkeypatch):
    monkeypatch.setattr(fe, "MEMO_ENTRIES", 3)
    memo, made = {}, []
    for key in "abcd":
        fe.bounded_memo(memo, key, lambda key=key: made.append(key) or key.upper())
    assert len(memo) == 1 and memo == {"d": "D"}  # emptied at three, then d
    assert fe.bounded_memo(memo, "d", lambda: made.append("again")) == "D"
    assert made == list("abcd")


def test_markdown_with_attachments_is_rendered_for_its_own_cell():
    # The same text with two different attached images: each page shows its own image.
    source = "![plot](attachment:plot.png)"
    one = {"plot.png": {"image/png": "aGVsbG8="}}
    two = {"plot.png": {"image/png": "d29ybGQ="}}
    fm._RENDERED.clear()
    first = fm.markdown2html({"cell": {"attachments": one}}, source)
    second = fm.markdown2html({"cell": {"attachments": two}}, source)
    assert "aGVsbG8=" in first and "d29ybGQ=" in second
    assert source not in fm._RENDERED
