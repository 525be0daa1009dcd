"""Written answers against the pages that show them: nbgrader's feedback HTML and formgrader.

One small class is graded with feedback (``dyncourse``'s pipeline, nbgrader's ``generate_feedback``):

* ``linker`` writes its answer with every way markdown has of making a link or an image whose target
  is a script (inline, reference-style, autolink, image source, ``data:``, ``vbscript:``, entity- and
  whitespace-obfuscated spellings);
* ``slow_markdown`` writes the 35 KB emphasis pattern that nbconvert's markdown renderer takes
  super-linear time on (``"*a **a " * n + "b" + " a** a*" * n``);
* ``plain`` writes an ordinary answer with an http link, a mailto link and an in-page anchor.

The pages are parsed with :mod:`html.parser`, and every ``href`` and ``src`` is read the way a browser
reads a URL (below, independently of :mod:`autograder.student_text`).  Stock nbgrader's rendering of the
same submission (the student's markdown as submitted, which is what ``nbgrader autograde`` keeps) is the
control: it does hold the live ``javascript:`` link.
"""

from __future__ import annotations

import re
import time
from html.parser import HTMLParser
from pathlib import Path

import pytest
from adversarial_course import ASSIGNMENT, GOOD, LIMITS, MANUAL_ID, NOTEBOOK, copy_prepared, derive, find_cell
from nbformat.v4 import new_markdown_cell

HOSTILE_ANSWER = """\
[See my derivation](javascript:alert(document.domain))
[case](JaVaScRiPt:alert(1)) [spaced]( javascript:alert(2)) [entity](java&#x09;script:alert(3))
[named](javascript&colon;alert(4)) [escaped colon](javascript\\:alert(5)) [decimal](&#106;avascript:alert(6))
[vb](vbscript:msgbox(7)) [page](data:text/html;base64,PHNjcmlwdD5hbGVydCg4KTwvc2NyaXB0Pg==)
<javascript:alert(9)> [ref][r] [ref2]

![img](javascript:alert(10)) ![svg](data:image/svg+xml;base64,PHN2ZyBvbmxvYWQ9YWxlcnQoMTEpPjwvc3ZnPg==)

[r]: javascript:alert(12)
[ref2]: <javascript:alert(13)>
"""
EXTRA_CELL = "More: [x](\x01javascript:alert(14)) [y](\tjavascript:alert(15)) <a href=\"javascript:alert(16)\">a</a>"
PLAIN_ANSWER = ("The energy $E = \\tfrac12 m l^2 \\dot\\theta^2 - m g l \\cos\\theta$ is *conserved*, see "
                "[the notes](https://example.org/notes?ch=0#energy), [mail me](mailto:ada@example.org) "
                "and [the top](#top).")
SLOW_N = 2500  # 35 KB, as in the report (28.8 s in feedback, 20 s in formgrader before)
SLOW_ANSWER = "*a **a " * SLOW_N + "b" + " a** a*" * SLOW_N

ALLOWED = ("http", "https", "mailto")
FORMGRADE_RESOURCES = {"assignment_id": ASSIGNMENT, "notebook_id": NOTEBOOK, "submission_id": "x", "index": 0,
                       "total": 1, "base_url": "", "student": "s", "last_name": "", "first_name": "",
                       "notebook_path": "/notebooks/x.ipynb"}


def browser_scheme(url: str) -> str | None:
    """The scheme a browser sees in an attribute value (charrefs already decoded), or None if relative.

    WHATWG URL parsing: leading and trailing C0 controls and spaces are stripped, tab and newline removed
    anywhere, and the scheme is ASCII letters then letters, digits, ``+ - .``, ended by ``:``.
    """
    u = re.sub(r"[\t\n\r]", "", url.strip("".join(chr(c) for c in range(0x21))))
    m = re.match(r"([A-Za-z][A-Za-z0-9+.\-]*):", u)
    return m.group(1).lower() if m else None


class Links(HTMLParser):
    """Every URL-bearing attribute of a page, with its tag."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.urls: list[tuple[str, str, str]] = []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("href", "src", "action", "formaction", "srcset", "xlink:href", "poster", "data"):
                self.urls.append((tag, name, value or ""))

    handle_startendtag = handle_starttag


def urls_of(html: str) -> list[tuple[str, str, str]]:
    parser = Links()
    parser.feed(html)
    parser.close()
    return parser.urls


def bad_urls(html: str, machinery: frozenset = frozenset()) -> list[tuple[str, str, str]]:
    """URLs on the page that are not http(s), mailto or an anchor, other than the page's own ``machinery``.

    ``machinery`` is what the same template puts on the page for the released notebook (formgrader's
    scripts and style sheets are relative URLs); every other URL comes from the submission.
    """
    out = []
    for tag, name, url in urls_of(html):
        scheme = browser_scheme(url)
        if url.strip().startswith("#") or scheme in ALLOWED or (tag, name, url) in machinery:
            continue
        if tag == "img" and re.match(r"data:image/(png|jpeg|gif);base64,", url.strip()):
            continue
        out.append((tag, name, url))
    return out


@pytest.fixture(scope="module")
def markdown_class(adv_course, adv_template, tmp_path_factory):
    """The three students graded with feedback, and the paths of their pages."""
    from autograder.grading import grade_assignment

    template, released = adv_template
    base = tmp_path_factory.mktemp("markdown")
    out, subs = copy_prepared(template, base / "out"), base / "submissions"

    def extra(nb):
        nb.cells.insert(find_cell(nb, MANUAL_ID) + 1, new_markdown_cell(EXTRA_CELL))

    derive(released, subs / "linker", functions=GOOD, answer=HOSTILE_ANSWER, edit=extra)
    derive(released, subs / "slow_markdown", functions=GOOD, answer=SLOW_ANSWER)
    derive(released, subs / "plain", functions=GOOD, answer=PLAIN_ANSWER)
    t0 = time.monotonic()
    report = grade_assignment(ASSIGNMENT, subs, out, workers=2, source_root=adv_course, feedback=True, limits=LIMITS)
    machinery = frozenset(urls_of(render_with_template(released, "formgrade", FORMGRADE_RESOURCES)))
    return {"out": out, "subs": subs, "released": released, "report": report, "seconds": time.monotonic() - t0,
            "machinery": machinery}


def feedback_html(run, student: str) -> str:
    return (run["out"] / "feedback" / student / ASSIGNMENT / f"{NOTEBOOK}.html").read_text(encoding="utf-8")


def formgrader_html(run, student: str) -> str:
    """The page formgrader serves for a submission: its ``formgrade`` template on the autograded notebook."""
    return render_with_template(run["out"] / "autograded" / student / ASSIGNMENT / f"{NOTEBOOK}.ipynb", "formgrade",
                                {**FORMGRADE_RESOURCES, "student": student})


def render_with_template(path: Path, template: str, resources: dict) -> str:
    import nbgrader
    from nbconvert.exporters import HTMLExporter
    from traitlets.config import Config

    c = Config()
    c.HTMLExporter.template_name = template
    c.HTMLExporter.extra_template_basedirs = [str(Path(nbgrader.__file__).parent / "server_extensions" /
                                                   "formgrader" / "templates")]
    html, _ = HTMLExporter(config=c).from_filename(str(path), resources=resources)
    return html


def test_every_student_is_graded_and_gets_feedback(markdown_class):
    report = markdown_class["report"]
    assert sorted(report.graded) == ["linker", "plain", "slow_markdown"]
    for student in report.graded:
        assert "</html>" in feedback_html(markdown_class, student)


@pytest.mark.parametrize("page", ["feedback", "formgrader"])
def test_no_script_link_reaches_feedback_or_formgrader(markdown_class, page):
    render = feedback_html if page == "feedback" else formgrader_html
    for student in ("linker", "plain", "slow_markdown"):
        html = render(markdown_class, student)
        assert bad_urls(html, markdown_class["machinery"]) == [], (student, page)
        assert "<script>alert" not in html
    html = render(markdown_class, "linker")
    # the answer is still there for the instructor to read, as typed
    assert "See my derivation" in html and "javascript:alert(document.domain)" in html


def test_stock_nbgrader_renders_the_same_answer_as_a_live_script_link(markdown_class):
    # Control: the student's notebook as submitted (what stock nbgrader's autograde keeps), through the same
    # formgrade template, has the live links this test looks for.
    path = markdown_class["subs"] / "linker" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
    html = render_with_template(path, "formgrade", FORMGRADE_RESOURCES)
    schemes = {browser_scheme(url) for _, _, url in bad_urls(html, markdown_class["machinery"])}
    assert "javascript" in schemes and "vbscript" in schemes


@pytest.mark.parametrize("page", ["feedback", "formgrader"])
def test_an_ordinary_answer_keeps_its_links_and_formatting(markdown_class, page):
    html = (feedback_html if page == "feedback" else formgrader_html)(markdown_class, "plain")
    hrefs = [url for tag, name, url in urls_of(html) if tag == "a" and name == "href"]
    assert "https://example.org/notes?ch=0#energy" in hrefs
    assert "mailto:ada@example.org" in hrefs and "#top" in hrefs
    assert "<em>conserved</em>" in html
    if page == "formgrader":
        assert "\\dot\\theta^2" in html  # the maths is left for the Jupyter server's MathJax
    else:  # feedback writes it as MathML (autograder.feedback_math): theta with a dot over it, squared
        assert "<msup><mover><mi>\u03b8</mi><mo>\u02d9</mo></mover><mn>2</mn></msup>" in html
        assert "\\dot\\theta" not in html


def test_slow_markdown_is_shown_as_typed_in_a_preformatted_block(markdown_class):
    for html in (feedback_html(markdown_class, "slow_markdown"), formgrader_html(markdown_class, "slow_markdown")):
        assert "shown as typed" in html
        blocks = [b.strip() for b in re.findall(r"<pre><code>(.*?)</code></pre>", html, re.S)]
        assert SLOW_ANSWER in blocks


def test_feedback_generation_has_a_deadline_and_the_others_go_on(markdown_class, monkeypatch, capsys):
    # A render that never ends (simulated: the forked feedback process sleeps) is stopped at the deadline;
    # its stale page is removed and the other student's feedback is written.
    import autograder.grading.feedback as feedback

    out = markdown_class["out"]
    real = feedback.feedback_one

    def stuck_or_real(args):
        if args[2] == "linker":
            time.sleep(3600)
        return real(args)

    monkeypatch.setattr(feedback, "feedback_one", stuck_or_real)
    stale = out / "feedback" / "linker" / ASSIGNMENT / f"{NOTEBOOK}.html"
    fresh = out / "feedback" / "plain" / ASSIGNMENT / f"{NOTEBOOK}.html"
    assert stale.exists()
    fresh.unlink()
    t0 = time.monotonic()
    results = feedback.write_feedback(out, ASSIGNMENT, ["linker", "plain"], f"sqlite:///{out / 'gradebook.db'}",
                                      2, seconds_per_notebook=30)
    elapsed = time.monotonic() - t0
    assert [(s, ok) for s, ok, _ in results] == [("linker", False), ("plain", True)]
    assert "longer than 30 s" in results[0][2]
    assert not stale.exists() and fresh.exists()
    assert elapsed < 600  # stopped, not slept out (the sleep is an hour)
    assert "no feedback for linker" in capsys.readouterr().err


def test_dyncourse_feedback_rewrites_every_page_within_its_deadline(markdown_class, capsys):
    from autograder.cli import main

    out = markdown_class["out"]
    page = out / "feedback" / "slow_markdown" / ASSIGNMENT / f"{NOTEBOOK}.html"
    page.unlink()
    rc = main(["feedback", ASSIGNMENT, "--out", str(out), "--timeout", "120", "--workers", "2"])
    lines = capsys.readouterr().out.splitlines()
    assert rc == 0
    assert sorted(lines) == [f"{s}: feedback written" for s in ("linker", "plain", "slow_markdown")]
    assert "shown as typed" in page.read_text(encoding="utf-8")


def test_feedback_contents_name_each_exercise(markdown_class):
    # Issue 15: nbgrader's contents list says "Test cell (Score: ...)" for every check; ours names the exercise.
    from autograder.registry import get

    html = feedback_html(markdown_class, "plain")
    toc = re.search(r'<div id="toc">(.*?)</div>', html, re.S).group(1)
    entries = [re.sub(r"\s+", " ", e).strip() for e in re.findall(r"<li>(.*?)</li>", toc, re.S)]
    for fn in ("pendulum_rhs", "pendulum_tension", "pendulum_period"):
        title = f"{fn}: {get(fn).description}"
        assert any(f'<a href="#test_{fn}">{title}</a> (Score: 3.0 / 3.0)' in e or
                   f'<a href="#test_{fn}">{title}</a> (Score: 2.0 / 2.0)' in e for e in entries), (fn, entries)
    assert "Test cell" not in toc
