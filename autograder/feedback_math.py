"""Formulas of feedback pages as MathML, written when the page is made: no script, no network.

nbgrader's feedback page loads MathJax from a CDN, so opened offline, as a file or behind a proxy its
formulas stay raw LaTeX.  Here the markdown filter of the feedback template (:func:`markdown2html`)
turns every formula of a markdown cell into MathML with ``latex2mathml``; browsers draw MathML
themselves, so the page needs nothing from anywhere.

What ``latex2mathml`` returns is not trusted as markup: a formula may be a student's (``\\text{<img
...>}`` comes back as a raw ``<img>``, ``\\href`` and ``\\style`` as attributes), so its element tree
is written out again here (:func:`tex_to_mathml`) with MathML elements and presentation attributes
alone, every value checked and every text escaped.  A formula that does not convert completely (an
unknown command, an alignment ``&`` left as text) is shown as the TeX it is, escaped, in a
``<code class="tex">``.
"""

from __future__ import annotations

import html
import re

from jinja2 import pass_context
from nbconvert.filters.markdown_mistune import IPythonRenderer, MarkdownWithMath

from .feedback_exporter import bounded_memo

__all__ = ["MathMLRenderer", "markdown2html", "tex_to_mathml", "unconverted"]

# Presentation MathML as latex2mathml writes it; anything else (and every element of another
# namespace) makes the formula be shown as TeX.
_ELEMENTS = frozenset({
    "math", "mrow", "mi", "mn", "mo", "ms", "mtext", "mspace", "msub", "msup", "msubsup", "mfrac", "msqrt",
    "mroot", "mover", "munder", "munderover", "mtable", "mtr", "mtd", "mlabeledtr", "mstyle", "mpadded",
    "mphantom", "menclose", "merror", "mfenced", "mmultiscripts", "mprescripts", "none"})
# Attributes that only lay out: no link, style, class, id or event handler gets through.
_ATTRIBUTES = frozenset({
    "display", "mathvariant", "stretchy", "fence", "form", "separator", "lspace", "rspace", "largeop",
    "movablelimits", "accent", "accentunder", "displaystyle", "scriptlevel", "rowspacing", "columnspacing",
    "columnalign", "rowalign", "columnlines", "rowlines", "frame", "framespacing", "notation",
    "linethickness", "width", "height", "depth", "voffset", "minsize", "maxsize", "symmetric", "mathsize",
    "linebreak", "open", "close", "separators", "columnspan", "rowspan", "equalrows", "equalcolumns",
    "mathcolor", "mathbackground"})
_VALUE = re.compile(r"[A-Za-z0-9 .#%+\-]{0,100}\Z")  # lengths, keywords, colour names: no quote, colon or paren
_CHARREF = re.compile(r"&#(x[0-9A-Fa-f]{1,6}|[0-9]{1,7});")
_UNKNOWN_COMMAND = re.compile(r"\\[A-Za-z]")
_MATHML_NS = "{http://www.w3.org/1998/Math/MathML}"

# Commands the course's notebooks use that latex2mathml does not know, and environments it knows under
# another name (``aligned`` is ``split``'s layout: right- and left-aligned column pairs).
_OPERATOR_NAMES = ("arg", "Re", "Im", "sgn", "rank", "tr", "diag", "erf", "atan2")
_REWRITES = [(re.compile(rf"\\{name}(?![A-Za-z])"), rf"\\operatorname{{{name}}}") for name in _OPERATOR_NAMES]
_REWRITES += [(re.compile(r"\\(begin|end)\{aligned\}"), r"\\\1{split}")]
# Most characters of TeX converted per formula (written answers' formulas are a line or two); longer
# ones are shown as TeX, so a page's conversion time stays linear in its size.
MAX_TEX_CHARS = 5_000


def _prepare(tex: str) -> str:
    for pattern, replacement in _REWRITES:
        tex = pattern.sub(replacement, tex)
    return tex


def _text(value: str | None) -> str:
    """A text node of latex2mathml's tree as escaped HTML (it writes symbols as character references)."""
    if not value:
        return ""
    return html.escape(_CHARREF.sub(lambda m: html.unescape(m.group(0)), value), quote=False)


def _write(element, out: list[str]) -> bool:
    """Append ``element`` as checked MathML markup to ``out``; False if it holds anything not allowed."""
    tag = element.tag
    if not isinstance(tag, str):
        return False
    tag = tag.removeprefix(_MATHML_NS)
    if tag not in _ELEMENTS:
        return False
    attrs = ""
    for name, value in element.attrib.items():
        if name in _ATTRIBUTES and _VALUE.match(str(value)):
            attrs += f' {name}="{html.escape(str(value), quote=True)}"'
        # anything else (href, style, class, xmlns, on...) is dropped: it never changes what a formula says
    out.append(f"<{tag}{attrs}>{_text(element.text)}")
    for child in element:
        if not _write(child, out):
            return False
    out.append(f"</{tag}>{_text(element.tail)}")
    return True


def _convert(tex: str, display: bool):
    """``(element tree, None)`` for a formula that converts completely, else ``(None, why not)``."""
    from latex2mathml.converter import convert_to_element

    if len(tex) > MAX_TEX_CHARS:
        return None, f"longer than {MAX_TEX_CHARS:,} characters"
    try:
        tree = convert_to_element(_prepare(tex), display="block" if display else "inline")
    except Exception as exc:  # noqa: BLE001 - latex2mathml raises its own errors, and others on odd input
        return None, f"{type(exc).__name__}: {str(exc)[:120]}"
    for element in tree.iter():
        tag = element.tag.removeprefix(_MATHML_NS) if isinstance(element.tag, str) else ""
        if tag not in _ELEMENTS:
            return None, f"a <{tag or '?'}> element"
        text = element.text or ""
        if tag != "mtext" and _UNKNOWN_COMMAND.search(text):
            return None, f"the command {text.strip()[:40]} is not known"
        if tag in ("mi", "mo") and text.strip() == "&":
            return None, "an alignment & outside an environment that aligns"
    return tree, None


def unconverted(tex: str, *, display: bool = False) -> str | None:
    """Why ``tex`` would be shown as TeX rather than as MathML, or None when it converts completely.

    Parameters
    ----------
    tex : str
        The formula, without its delimiters.
    display : bool
        A displayed (block) formula.

    Returns
    -------
    str or None
    """
    return _convert(tex, display)[1]


def tex_to_mathml(tex: str, *, display: bool = False) -> str | None:
    """``tex`` as a checked ``<math>`` element, or None when it does not convert completely.

    Parameters
    ----------
    tex : str
        The formula, without its delimiters (``$``, ``\\[`` ...).
    display : bool
        A displayed (block) formula.

    Returns
    -------
    str or None
        MathML markup holding only presentation elements and layout attributes with plain values, its
        texts escaped; None when :func:`unconverted` gives a reason.
    """
    tree, _ = _convert(tex, display)
    out: list[str] = []
    return "".join(out) if tree is not None and _write(tree, out) else None


def _as_tex(tex: str, opening: str, closing: str) -> str:
    return f'<code class="tex">{html.escape(opening + tex + closing, quote=False)}</code>'


def _student_tex(body: str) -> str:
    """The TeX a student typed: a student's cell reaches the page with ``&`` and ``<`` escaped.

    :func:`autograder.student_text.escape_student_html` writes ``&`` as ``&amp;`` and ``<`` as ``&lt;``
    (MathJax used to read them back from the page's text); this undoes exactly that, and changes no
    TeX of the course's own (which has neither reference).
    """
    return body.replace("&lt;", "<").replace("&amp;", "&")


class MathMLRenderer(IPythonRenderer):
    """nbconvert's markdown renderer, writing each formula as MathML (or, failing that, as TeX)."""

    def _math(self, body: str, display: bool, opening: str, closing: str) -> str:
        tex = _student_tex(body)
        mathml = tex_to_mathml(tex, display=display)
        return mathml if mathml is not None else _as_tex(tex, opening, closing)

    def block_math(self, body: str) -> str:
        """A displayed formula (``$$...$$`` or ``\\[...\\]``)."""
        return self._math(body, True, "$$", "$$")

    def inline_math(self, body: str) -> str:
        """An inline formula (``$...$`` or ``\\(...\\)``)."""
        return self._math(body, False, "$", "$")

    def latex_environment(self, name: str, body: str) -> str:
        """A bare environment (``\\begin{aligned}...\\end{aligned}``) outside dollars: displayed."""
        return self._math(f"\\begin{{{name}}}{body}\\end{{{name}}}", True, "", "")


@pass_context
def markdown2html(context, source: str) -> str:
    """The feedback template's markdown filter: nbconvert's ``HTMLExporter.markdown2html``, formulas as MathML.

    Registered by :func:`autograder.nbgrader_course.generate_feedback` in place of nbconvert's; cell
    attachments are rendered as nbconvert renders them.
    """
    cell = context.get("cell", {})
    attachments = cell.get("attachments", {}) if hasattr(cell, "get") else {}

    def render() -> str:
        renderer = MathMLRenderer(escape=False, attachments=attachments, anchor_link_text="¶")
        return MarkdownWithMath(renderer=renderer).render(source)

    if attachments:  # rare; their images are part of the text
        return render()
    return bounded_memo(_RENDERED, source, render)  # a class's pages share their released prose


_RENDERED: dict[str, str] = {}
