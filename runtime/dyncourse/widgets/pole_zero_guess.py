"""The pole-zero plotter's responses, computed in the browser while a pole or zero is dragged.

A drag moves a point in bqplot's s-plane at once, but the impulse (or step) response and the frequency
response come from the kernel, a round trip per mouse move.  This widget, never displayed, gives the
browser what it needs to compute them itself (``static/pole_zero_guess.js``): the poles and zeros as
entries, the gain, which point of which mark is which entry, and the response's kind and length.  The
browser sets the two response lines (and the time scale and frequency ticks) from the same formulas
the kernel's rules give, the moment bqplot sends its drag message.  The kernel's answer, computed
with python-control, replaces them when it arrives.

``tests/widgets/test_browser_pole_zero_guess.py`` holds the browser's numbers to python-control's.
"""

from __future__ import annotations

from pathlib import Path

import anywidget
import bqplot as bq
import ipywidgets as W
import traitlets

__all__ = ["PoleZeroGuess"]

_STATIC = Path(__file__).parent / "static"


class PoleZeroGuess(anywidget.AnyWidget):
    """Traits: the marks and views it writes to, and ``system``, the transfer function as shown.

    ``system`` holds ``poles`` and ``zeros`` (``[re, im, pair]`` entries, ``im >= 0``), ``gain``
    (``num = gain * prod(s - z)``, ``den = prod(s - p)``), ``index`` (for each of ``"pole real"``,
    ``"pole pair"``, ``"zero real"`` and ``"zero pair"``, the entry each of that mark's points belongs
    to), ``kind`` (``"impulse"`` or ``"step"``) and ``n`` (samples of the time response).
    """

    _esm = _STATIC / "pole_zero_guess.js"
    marks = traitlets.List(trait=traitlets.Instance(bq.Scatter)).tag(sync=True, **W.widget_serialization)
    response_line = traitlets.Instance(bq.Lines).tag(sync=True, **W.widget_serialization)
    magnitude_line = traitlets.Instance(bq.Lines).tag(sync=True, **W.widget_serialization)
    t_scale = traitlets.Instance(bq.LinearScale).tag(sync=True, **W.widget_serialization)
    omega_axis = traitlets.Instance(bq.Axis).tag(sync=True, **W.widget_serialization)
    system = traitlets.Dict().tag(sync=True)

    def show(self, model, index: dict, kind: str) -> None:
        """Describe ``model`` (a :class:`~dyncourse.widgets.pole_zero_model.PoleZeroModel`) to the browser."""
        def entries(es):
            return [[float(e.value.real), abs(float(e.value.imag)), bool(e.pair)] for e in es]

        self.system = {
            "poles": entries(model.poles), "zeros": entries(model.zeros), "gain": float(model.response().gain),
            "index": {f"{k} {p}": list(map(int, ids)) for (k, p), ids in index.items()},
            "kind": kind, "n": int(model.n_samples),
        }
