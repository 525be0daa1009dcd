"""Student markdown in the autograded notebook: no script links, and a rendering cost linear in its size.

The cost of rendering is counted, not timed: the number of Python lines mistune executes while
nbconvert's markdown filter renders a cell (deterministic for a given text and mistune version), against
a plain-prose cell of the same size counted the same way.  Links are judged from the rendered HTML,
parsed with :mod:`html.parser`, by a browser's reading of the URL written out here.
"""

from __future__ import annotations

import re
import sys
from html import unescape as html_unescape
from html.parser import HTMLParser

import nbformat
import pytest

from autograder.authoring import manual_answer, markdown, notebook
from autograder.grading.autograded import autograded_notebook
from autograder.student_text import (
    LINK_OPENERS,
    MARKDOWN_CHARS,
    MARKUP_RUNS,
    MATH_OPENERS,
    NOTEBOOK_CHARS,
    SHOWN_CHARS,
    StudentTextBudget,
    allowed_url,
    escape_student_html,
    render_markdown,
    student_markdown,
)
from autograder.submission import released_layout

ATTACK = "*a **a "  # the report's pattern: ATTACK * n + "b" + CLOSE * n
CLOSE = " a** a*"


def attack(n: int) -> str:
    return ATTACK * n + "b" + CLOSE * n


def plain(size: int) -> str:
    return ("lorem ipsum dolor sit amet " * (size // 27 + 1))[:size]


class _Budget(Exception):
    pass


def mistune_lines(text: str, budget: int | None = None) -> int:
    """Python lines mistune runs rendering ``text`` with nbconvert's filter (stops past ``budget``)."""
    count = 0

    def local(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
            if budget is not None and count > budget:
                raise _Budget
        return local

    def calls(frame, event, arg):
        return local if "mistune" in frame.f_code.co_filename else None

    sys.settrace(calls)
    try:
        render_markdown(text)
    except _Budget:
        pass
    finally:
        sys.settrace(None)
    return count


def autograded_answer(answer: str, *extra: str) -> list[str]:
    """Sources of the student's markdown cells in the autograded notebook of a submission."""
    released = notebook([markdown("The question, in the instructor's words."), manual_answer("answer_x", 2)])
    submitted = nbformat.from_dict(nbformat.reads(nbformat.writes(released), as_version=4))
    submitted.cells[1].source = answer
    submitted.cells.extend(nbformat.v4.new_markdown_cell(e) for e in extra)
    out = autograded_notebook(submitted, released, released_layout(released), {})
    out = nbformat.reads(nbformat.writes(out), as_version=4)
    return [c.source for c in out.cells[1:]]


# ---------------------------------------------------------------------------------------------
# Item 4: rendering cost


def test_the_emphasis_attack_renders_in_linear_time_once_in_the_autograded_notebook():
    # 3.5 KB to 14 KB (n = 250 .. 1000).  Before, mistune's work grew about as n**3 (14 KB took 2.1 s on
    # the reporter's machine, 42 KB 30.9 s): counted here, it overruns 20 plain cells' worth long before.
    counts = {}
    for n in (250, 500, 1000):
        (source,) = autograded_answer(attack(n))
        reference = mistune_lines(plain(len(attack(n))))
        counts[n] = mistune_lines(source, budget=20 * reference)
        assert counts[n] <= 20 * reference, (n, counts[n], reference)
    assert counts[1000] <= 4 * 2 * counts[250]  # linear (with a margin of 2) in the size


@pytest.mark.parametrize("text", [
    attack(120), "*a _a " * 150 + "b" + " a_ a*" * 150, "***a " * 300 + "b" + " a***" * 300,
    "[*a " * 300 + "b" + " a*]" * 300, "*a **a\n" * 150 + "b" + " a** a*\n" * 150,
], ids=["nested", "mixed", "triple", "brackets", "lines"])
def test_emphasis_runs_beyond_the_limit_are_shown_as_typed(text):
    (source,) = autograded_answer(text)
    assert "shown as typed" in source
    assert mistune_lines(source) <= 20 * mistune_lines(plain(len(text)))


def test_maths_openers_and_brackets_beyond_the_limit_are_shown_as_typed():
    # Unclosed \begin{..}, \\[ and \\( each make nbconvert's maths patterns scan to the end of the cell
    # (quadratic, in the regular-expression engine); many link brackets are quadratic in mistune.
    for text in ("\\begin{a}\n\n" * (MATH_OPENERS + 1), "\\\\[ x\n\n" * (MATH_OPENERS + 1),
                 "[a [b](c) " * (LINK_OPENERS + 1)):
        (source,) = autograded_answer(text)
        assert source.startswith("*This answer is shown as typed")


def test_limits_leave_room_for_a_long_maths_heavy_answer():
    # A real derivation: subscripts inside words and maths, some emphasis, a few environments.
    line = ("From $\\omega_1 = \\dot\\phi_1$ and r_P = r_O + *rho*, the **Coriolis** term $2\\omega_{z} v_{r}$ "
            "follows; see \\begin{aligned} a_x &= \\ddot x \\end{aligned}.\n")
    text = line * 40
    assert len(text) < MARKDOWN_CHARS
    (source,) = autograded_answer(text)
    assert source == escape_student_html(text)


def test_a_long_cell_is_shown_as_typed_and_cut_at_the_cell_and_notebook_limits():
    (source,) = autograded_answer(plain(MARKDOWN_CHARS + 1))
    assert source.startswith("*This answer is shown as typed") and plain(MARKDOWN_CHARS + 1) in source

    huge = plain(SHOWN_CHARS + 5000)
    (source,) = autograded_answer(huge)
    assert huge[:SHOWN_CHARS] in source and huge[:SHOWN_CHARS + 1] not in source
    assert "5,000 more characters are in the submitted notebook" in source

    cells = autograded_answer(*[plain(SHOWN_CHARS)] * (NOTEBOOK_CHARS // SHOWN_CHARS + 2))
    shown = sum(len(m) for c in cells for m in re.findall(r"(?:lorem ipsum dolor sit amet ?)+", c))
    assert shown <= NOTEBOOK_CHARS
    assert "longer than feedback shows" in cells[-1] and "lorem" not in cells[-1]


def test_the_notebook_budget_of_marks_stops_many_small_heavy_cells():
    cell = attack(MARKUP_RUNS // 4)  # exactly at the per-cell limit
    budget = StudentTextBudget()
    sources = [student_markdown(cell, None, budget)[0] for _ in range(8)]
    rendered = [s for s in sources if "shown as typed" not in s]
    assert len(rendered) == 5 and all(s == escape_student_html(cell) for s in rendered)


def test_shown_as_typed_cannot_be_closed_or_escaped():
    text = "```\n</code></pre><script>alert(1)</script>\n````\n[x](javascript:alert(2))\n" + "*a " * 1000
    (source,) = autograded_answer(text)
    html = render_markdown(source)
    assert "<script>" not in html and "href" not in html
    (block,) = re.findall(r"<pre><code>(.*?)</code></pre>", html, re.S)
    assert html_unescape(block) == text + "\n"  # all of it, in one block


# ---------------------------------------------------------------------------------------------
# Item 5: links


def browser_scheme(url: str) -> str | None:
    """The scheme a browser reads from an attribute value (WHATWG: controls and spaces stripped at the
    ends, tabs and newlines dropped, case-insensitive), or None for a relative URL."""
    u = re.sub(r"[\t\n\r]", "", url.strip("".join(chr(c) for c in range(0x21))))
    m = re.match(r"([A-Za-z][A-Za-z0-9+.\-]*):", u)
    return m.group(1).lower() if m else None


class Urls(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.found = []

    def handle_starttag(self, tag, attrs):
        self.found += [(tag, v or "") for k, v in attrs if k in ("href", "src")]


def urls(html: str) -> list[tuple[str, str]]:
    p = Urls()
    p.feed(html)
    return p.found


HOSTILE = {
    "inline": "[See my derivation](javascript:alert(document.domain))",
    "case": "[a](JaVaScRiPt:alert(1))",
    "leading space": "[a]( javascript:alert(1))",
    "tab entity": "[a](java&#x09;script:alert(1))",
    "named entity colon": "[a](javascript&colon;alert(1))",
    "decimal entity": "[a](&#106;avascript:alert(1))",
    "escaped colon": "[a](javascript\\:alert(1))",
    "control char": "[a](\x01javascript:alert(1))",
    "reference": "[a][r]\n\n[r]: javascript:alert(1)",
    "collapsed reference": "[r][]\n\n[r]: JAVASCRIPT:alert(1)",
    "angle reference": "[r]\n\n[r]: <javascript:alert(1)>",
    "autolink": "<javascript:alert(1)>",
    "image": "![a](javascript:alert(1))",
    "vbscript": "[a](vbscript:msgbox(1))",
    "data page": "[a](data:text/html;base64,PHNjcmlwdD5hbGVydCgxKTwvc2NyaXB0Pg==)",
    "data svg image": "![a](data:image/svg+xml;base64,PHN2ZyBvbmxvYWQ9YWxlcnQoMSk+PC9zdmc+)",
    "raw html": '<a href="javascript:alert(1)">a</a> <img src=x onerror=alert(1)>',
    "relative path": "[a](../../gradebook.db)",
}


@pytest.mark.parametrize("name", list(HOSTILE))
def test_no_link_or_image_in_a_written_answer_has_a_disallowed_target(name):
    (source,) = autograded_answer(HOSTILE[name])
    html = render_markdown(source)
    for tag, url in urls(html):
        assert url.startswith("#") or browser_scheme(url) in ("http", "https", "mailto"), (tag, url)
    assert "onerror" not in re.sub(r"&lt;.*?(&gt;|$)", "", html)  # only as escaped text


def test_before_the_fix_these_answers_rendered_live_script_links():
    # The control for the test above: with HTML escaped only (the code before), mistune makes live links.
    live = [name for name, text in HOSTILE.items()
            if any(browser_scheme(u) in ("javascript", "vbscript", "data") for _, u in
                   urls(render_markdown(escape_student_html(text))))]
    assert {"inline", "case", "leading space", "escaped colon", "reference", "image", "vbscript"} <= set(live)


def test_ordinary_links_and_formatting_survive_unchanged():
    text = ("See [the notes](https://example.org/a?b=1#c), <https://example.org>, https://example.org/x, "
            "[mail](mailto:a@example.org), [up](#top), ![plot](https://example.org/p.png), *em*, $a<b$.\n\n"
            "| a | b |\n|---|---|\n| 1 | 2 |\n\n- [x] done\n\n# A heading")
    (source,) = autograded_answer(text)
    assert source == escape_student_html(text)
    found = [u for _, u in urls(render_markdown(source))]
    assert {"https://example.org/a?b=1#c", "https://example.org/x", "mailto:a@example.org", "#top",
            "https://example.org/p.png"} <= set(found)


def test_a_pasted_picture_stays_and_other_attachments_go():
    png = "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="
    source, kept = student_markdown("![my sketch](attachment:sketch.png)",
                                    {"sketch.png": {"image/png": png, "image/svg+xml": "PHN2Zz4="},
                                     "page.html": {"text/html": "PHNjcmlwdD4="}})
    assert kept == {"sketch.png": {"image/png": png}}
    assert urls(render_markdown(source, kept)) == [("img", f"data:image/png;base64,{png}")]
    # an image of an attachment the cell does not have makes nbconvert raise; shown as typed instead
    source, kept = student_markdown("![x](attachment:missing.png)", {})
    assert "shown as typed" in source and render_markdown(source)
    # attachments of the wrong shape are dropped, not an error of the grader
    for junk in ([1, 2], "x", {"a.png": "not a bundle"}, {"a.png": {"image/png": 7}}):
        assert student_markdown("text", junk) == ("text", {})


@pytest.mark.parametrize("url,image,ok", [
    ("https://example.org", False, True), ("HTTP://example.org", False, True), ("mailto:a@b.c", False, True),
    ("#top", False, True), (" javascript:alert(1)", False, False), ("java\tscript:alert(1)", False, False),
    ("\x00javascript:x", False, False), ("vbscript:x", False, False), ("data:text/html,x", False, False),
    ("data:image/png;base64,AAAA", False, False), ("data:image/png;base64,AAAA", True, True),
    ("data:image/svg+xml;base64,AAAA", True, False), ("//example.org", False, False), ("notes.html", False, False),
])
def test_allowed_url(url, image, ok):
    assert allowed_url(url, image=image) is ok
