"""The feedback page's exporter: nbconvert's HTML exporter without its second pass through an HTML parser.

nbconvert's :class:`~nbconvert.exporters.HTMLExporter` renders the page, then parses all of it again
with BeautifulSoup's pure-Python parser to give images without a description an ``alt`` text and
JupyterLab's cells a ``tabindex``; for a graded notebook that pass is about 40 % of the page's time.
The feedback template is the classic one (no JupyterLab cells), so only the ``alt`` text is left to
give, and a scan of the ``<img`` tags gives it.

A class's pages share most of their text (the released prose, setup and check cells), so the page's
slow parts are memoised for the process: the compiled templates (:class:`TemplateBytecode`) and the
highlighted code cells (:class:`MemoHighlight`; the markdown cells are memoised by
:func:`autograder.feedback_math.markdown2html`).  The grader fills these once from the release
(:func:`autograder.nbgrader_course.warm_feedback`) and every feedback process it forks starts with them.
"""

from __future__ import annotations

import re

from jinja2 import BytecodeCache
from nbconvert.exporters import HTMLExporter, TemplateExporter
from nbconvert.filters.highlight import Highlight2HTML
from nbconvert.filters.widgetsdatatypefilter import WidgetsDataTypeFilter

__all__ = ["FeedbackExporter", "MISSING_ALT", "MemoHighlight", "TemplateBytecode", "bounded_memo"]

MISSING_ALT = "A figure drawn by the notebook's code"
_IMG_WITHOUT_ALT = re.compile(r"<img(?![^>]*\balt=)", re.IGNORECASE)


MEMO_ENTRIES = 20_000
"""Most texts a memo of :func:`bounded_memo` keeps; past it the memo starts again (memory stays bounded)."""


def bounded_memo(memo: dict, key, make):
    """``memo[key]``, made by ``make()`` when missing; the memo is emptied when it reaches :data:`MEMO_ENTRIES`."""
    try:
        return memo[key]
    except KeyError:
        pass
    value = make()
    if len(memo) >= MEMO_ENTRIES:
        memo.clear()
    memo[key] = value
    return value


class TemplateBytecode(BytecodeCache):
    """Jinja bytecode of the page's templates, kept in memory for the process and the processes it forks.

    nbconvert builds a new Jinja environment for every exporter, so every page compiled its nine
    templates again (about 0.3 s).  Jinja checks each template's source checksum against the bytecode,
    so an edited template is compiled again.
    """

    def __init__(self):
        self.code: dict[str, bytes] = {}

    def load_bytecode(self, bucket):
        code = self.code.get(bucket.key)
        if code is not None:
            bucket.bytecode_from_string(code)

    def dump_bytecode(self, bucket):
        self.code[bucket.key] = bucket.bytecode_to_string()


_BYTECODE = TemplateBytecode()
_HIGHLIGHTED: dict = {}


class MemoHighlight(Highlight2HTML):
    """nbconvert's code highlighter, memoised by the cell's source and language (pygments is pure Python)."""

    def __call__(self, source, language=None, metadata=None):
        magics = metadata.get("magics_language") if hasattr(metadata, "get") else None
        key = (source, language or self.pygments_lexer, magics, repr(sorted(self.extra_formatter_options.items())))
        return bounded_memo(_HIGHLIGHTED, key, lambda: super(MemoHighlight, self).__call__(source, language, metadata))


class FeedbackExporter(HTMLExporter):
    """HTML exporter of the feedback pages (configured as ``GenerateFeedback.exporter_class``)."""

    def _create_environment(self):
        environment = super()._create_environment()
        environment.bytecode_cache = _BYTECODE
        return environment

    def from_notebook_node(self, nb, resources=None, **kw):
        langinfo = nb.metadata.get("language_info", {})
        lexer = langinfo.get("pygments_lexer", langinfo.get("name", None))
        self.register_filter("highlight_code",
                             self.filters.get("highlight_code", MemoHighlight(pygments_lexer=lexer, parent=self)))
        resources = self._init_resources(resources)
        self.register_filter("filter_data_type",
                             WidgetsDataTypeFilter(notebook_metadata=self._nb_metadata, parent=self,
                                                   resources=resources))
        html, resources = TemplateExporter.from_notebook_node(self, nb, resources, **kw)
        return _IMG_WITHOUT_ALT.sub(f'<img alt="{MISSING_ALT}"', html), resources
