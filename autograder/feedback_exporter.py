"""The feedback page's exporter: nbconvert's HTML exporter without its second pass through an HTML parser.

nbconvert's :class:`~nbconvert.exporters.HTMLExporter` renders the page, then parses all of it again
with BeautifulSoup's pure-Python parser to give images without a description an ``alt`` text and
JupyterLab's cells a ``tabindex``; for a graded notebook that pass is about 40 % of the page's time.
The feedback template is the classic one (no JupyterLab cells), so only the ``alt`` text is left to
give, and a scan of the ``<img`` tags gives it.
"""

from __future__ import annotations

import re

from nbconvert.exporters import HTMLExporter, TemplateExporter
from nbconvert.filters.highlight import Highlight2HTML
from nbconvert.filters.widgetsdatatypefilter import WidgetsDataTypeFilter

__all__ = ["FeedbackExporter", "MISSING_ALT"]

MISSING_ALT = "A figure drawn by the notebook's code"
_IMG_WITHOUT_ALT = re.compile(r"<img(?![^>]*\balt=)", re.IGNORECASE)


class FeedbackExporter(HTMLExporter):
    """HTML exporter of the feedback pages (configured as ``GenerateFeedback.exporter_class``)."""

    def from_notebook_node(self, nb, resources=None, **kw):
        langinfo = nb.metadata.get("language_info", {})
        lexer = langinfo.get("pygments_lexer", langinfo.get("name", None))
        self.register_filter("highlight_code",
                             self.filters.get("highlight_code", Highlight2HTML(pygments_lexer=lexer, parent=self)))
        resources = self._init_resources(resources)
        self.register_filter("filter_data_type",
                             WidgetsDataTypeFilter(notebook_metadata=self._nb_metadata, parent=self,
                                                   resources=resources))
        html, resources = TemplateExporter.from_notebook_node(self, nb, resources, **kw)
        return _IMG_WITHOUT_ALT.sub(f'<img alt="{MISSING_ALT}"', html), resources
