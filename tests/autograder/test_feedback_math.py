"""Feedback's formulas as MathML (:mod:`autograder.feedback_math`): every formula of the course converts,
and a student's formula can put no element or attribute of its own on the page.
"""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path

import nbformat
import pytest
from nbconvert.filters.markdown_mistune import IPythonRenderer, MarkdownWithMath

from autograder.feedback_math import markdown2html, tex_to_mathml, unconverted
from autograder.student_text import student_markdown

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "assignments" / "source").glob("*/*.ipynb"))


class _Formulas(IPythonRenderer):
    """Collects the formulas of a markdown cell exactly as the feedback filter receives them."""

    def __init__(self):
        super().__init__(escape=False)
        self.found: list[tuple[str, bool]] = []

    def block_math(self, body):
        self.found.append((body, True))
        return ""

    def inline_math(self, body):
        self.found.append((body, False))
        return ""

    def latex_environment(self, name, body):
        self.found.append((f"\\begin{{{name}}}{body}\\end{{{name}}}", True))
        return ""


def course_formulas() -> list[tuple[str, str, bool]]:
    """``(notebook, tex, display)`` for every formula in the markdown of the course's notebooks."""
    out = []
    for path in NOTEBOOKS:
        renderer = _Formulas()
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "markdown":
                MarkdownWithMath(renderer=renderer).render(cell.source)
        out += [(path.stem, tex, display) for tex, display in renderer.found]
    return out


def test_every_formula_of_the_eight_notebooks_converts():
    assert len(NOTEBOOKS) == 8
    formulas = course_formulas()
    assert len(formulas) > 1000  # the course is full of maths: a collector that found none proves nothing
    failures = [(nb, tex[:120], why) for nb, tex, display in formulas
                if (why := unconverted(tex, display=display)) is not None]
    assert failures == [], "\n".join(f"{nb}: {tex!r}: {why}" for nb, tex, why in failures)


@pytest.mark.parametrize("tex, needle", [
    (r"\ddot\theta = -\frac{g}{l}\sin\theta", "<mfrac><mrow><mi>g</mi></mrow><mrow><mi>l</mi></mrow></mfrac>"),
    (r"\dot{\vec r}", "<mo>\u02d9</mo>"),
    (r"\boldsymbol{\omega}", '<mi mathvariant="bold-italic">\u03c9</mi>'),
    (r"\hat e_\rho", "<mo>^</mo>"),
    (r"\begin{bmatrix} a & b \\ c & d \end{bmatrix}", "<mtr><mtd><mi>a</mi></mtd><mtd><mi>b</mi></mtd></mtr>"),
    (r"\begin{aligned} a &= b \\ c &= d \end{aligned}", '<mtd columnalign="right"><mi>a</mi></mtd>'),
    (r"2|r|\cos(\omega t + \arg r)", "<mo>arg</mo>"),
])
def test_the_commands_the_notebooks_use_become_mathml(tex, needle):
    mathml = tex_to_mathml(tex, display=True)
    assert mathml is not None and mathml.startswith('<math display="block">')
    assert needle in mathml
    assert "\\" not in mathml and "&amp;" not in mathml  # no command and no alignment mark left as text


def test_the_aligned_control_is_what_latex2mathml_alone_gets_wrong():
    # Without the rewrite to split, latex2mathml leaves the & of aligned as text: the check sees that.
    from latex2mathml.converter import convert

    assert "<mi>&</mi>" in convert(r"\begin{aligned} a &= b \end{aligned}")
    assert unconverted(r"a &= b") is not None
    assert unconverted(r"\arg z") is None and unconverted(r"\foo z") is not None


# ---------------------------------------------------------------------------------------------
# Hostile student maths

MATHML = {"math", "mrow", "mi", "mn", "mo", "ms", "mtext", "mspace", "msub", "msup", "msubsup", "mfrac", "msqrt",
          "mroot", "mover", "munder", "munderover", "mtable", "mtr", "mtd", "mlabeledtr", "mstyle", "mpadded",
          "mphantom", "menclose", "merror", "mfenced", "mmultiscripts", "mprescripts", "none"}
PROSE = {"p", "code", "em", "strong"}
# Only layout attributes on maths, only the fallback's class on code; never a link, style or handler.
SAFE_ATTRIBUTES = {"display", "mathvariant", "stretchy", "fence", "form", "separator", "lspace", "rspace",
                   "largeop", "movablelimits", "accent", "accentunder", "displaystyle", "scriptlevel",
                   "rowspacing", "columnspacing", "columnalign", "rowalign", "columnlines", "rowlines", "frame",
                   "framespacing", "notation", "linethickness", "width", "height", "depth", "voffset",
                   "minsize", "maxsize", "symmetric", "mathsize", "linebreak", "mathcolor", "mathbackground"}

HOSTILE = [
    "$<img src=x onerror=alert(1)>$",
    "$$<script>alert(1)</script>$$",
    r"$\href{javascript:alert(1)}{click}$",
    r"$\style{background:url(javascript:alert(1))}{x}$",
    r"$\class{navbar}{x}$",
    r"$\text{<img src=x onerror=alert(1)>}$",
    r"$\mathrm{<svg onload=alert(1)>}$",
    r"$\operatorname{<iframe src=javascript:alert(1)>}$",
    r'$\mathcolor{red" onmouseover="alert(1)}{x}$',
    r'$\color{url(javascript:alert(1))} x$',
    r"$\colorbox{red}{x} \fcolorbox{red}{blue}{y}$",
    r"$x</math><img src=x onerror=alert(1)><math>$",
    r"$\text{&lt;b&gt;}$ and $\text{&#60;script&#62;}$",
    r"\begin{aligned}<img src=x onerror=alert(1)> &= 1\end{aligned}",
    r"\\(<a href='javascript:alert(1)'>x</a>\\)",
    r"$\unknowncommand{<b onclick=alert(1)>}$",
    r"$\href{https://example.org}{\style{color:red}{\text{<u>x</u>}}}$",
]


class _Tags(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tags, self.attributes, self.text = [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.attributes += [(tag, name, value) for name, value in attrs]

    handle_startendtag = handle_starttag

    def handle_data(self, data):
        self.text.append(data)


def rendered(student_text: str) -> _Tags:
    """What the feedback page holds for a student's markdown cell: escaped, then rendered by our filter."""
    source, _ = student_markdown(student_text)
    parsed = _Tags()
    parsed.feed(markdown2html({"cell": {}}, source))
    parsed.close()
    return parsed


@pytest.mark.parametrize("text", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_student_maths_puts_no_element_or_attribute_on_the_page(text):
    page = rendered(text)
    assert set(page.tags) <= MATHML | PROSE, page.tags
    for tag, name, value in page.attributes:
        if tag == "code":
            assert (name, value) == ("class", "tex")
        else:
            assert name in SAFE_ATTRIBUTES, (tag, name, value)
            assert not any(c in (value or "") for c in "\"'():;<>&"), (tag, name, value)


def test_hostile_maths_is_still_readable_as_what_the_student_typed():
    page = rendered("$<img src=x onerror=alert(1)>$")
    assert "math" in page.tags and "img" not in page.tags
    assert "".join(page.text).startswith("<img")  # the student's < is a character of the formula
    page = rendered(r"$\text{<img src=x onerror=alert(1)>}$")
    assert "<img\u00a0src=x\u00a0onerror=alert(1)>" in "".join(page.text)


def test_the_control_latex2mathml_alone_would_inject_markup():
    # What the filter guards against: latex2mathml writes \text's content and \href as markup.
    from latex2mathml.converter import convert

    assert "<img" in convert(r"\text{<img src=x onerror=alert(1)>}")
    assert 'href="javascript:' in convert(r"\href{javascript:alert(1)}{x}")


def test_a_formula_that_does_not_convert_is_shown_as_escaped_tex():
    page = rendered(r"Look: $\unknowncommand{<b>}$.")
    assert "code" in page.tags and "math" not in page.tags
    assert "$\\unknowncommand{<b>}$" in "".join(page.text)
    assert "b" not in page.tags


def test_a_student_formula_reads_back_as_typed():
    html = markdown2html({"cell": {}}, student_markdown("If $a<b$ and $x \\& y$, then ...")[0])
    assert "<mo>&lt;</mo>" in html and "&amp;lt;" not in html
