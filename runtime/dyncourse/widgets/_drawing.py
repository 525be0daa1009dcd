"""Pieces the chapter 00-04 explorer views share beyond :mod:`dyncourse.widgets._controls`: ipympl figures, readouts.

Nothing here knows any physics; the models live in the ``*_model`` modules next to each view.
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence

from matplotlib.figure import Figure

__all__ = ["Blitter", "fmt", "ipympl_figure", "readout_table"]


def ipympl_figure(figsize: tuple[float, float], **kwargs) -> Figure:
    """A Matplotlib figure whose canvas is an ipympl widget, whatever backend the notebook uses.

    The figure is made outside pyplot (so it never shows up in a later ``plt.show()`` and needs no
    ``%matplotlib widget``); display ``fig.canvas``.  The header and the resize handle are hidden: the
    explorer lays its figures out itself.
    """
    from ipympl.backend_nbagg import Canvas, FigureManager

    fig = Figure(figsize=figsize, **kwargs)
    canvas = Canvas(fig)
    FigureManager(canvas, 0)
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.resizable = False
    canvas.toolbar_position = "left"
    return fig


def fmt(x: float, digits: int = 4, tiny: float = 0.0) -> str:
    """A number for a readout: ``digits`` significant figures, a true minus sign, ``inf``/``nan`` spelled.

    Values smaller in magnitude than ``tiny`` (rounding noise in a component that is zero) print as 0.
    """
    if x is None or math.isnan(x):
        return "&ndash;"
    if math.isinf(x):
        return "&infin;" if x > 0 else "&minus;&infin;"
    if abs(x) <= tiny or x == 0.0:
        x = 0.0
    return f"{x:.{digits}g}".replace("-", "&minus;")


def readout_table(header: Sequence[str], rows: Sequence[Sequence[str]], css_class: str = "") -> str:
    """HTML for a small readout table; cells are HTML already (use :func:`fmt` for numbers)."""
    head = "".join(f"<th style='padding:1px 8px;text-align:left'>{h}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td style='padding:1px 8px'>{c}</td>" for c in row) + "</tr>" for row in rows
    )
    return (f"<table class='{html.escape(css_class)}' style='border-collapse:collapse;font-size:13px'>"
            f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")


class Blitter:
    """Redraw only the moving artists of an ipympl figure; the rest is drawn once and copied back.

    Rendering a whole figure costs mostly text (tick labels, titles, the legend), which does not change
    when a slider moves an arrow.  The given artists are marked animated: a full draw (the first one,
    a resize, :meth:`redraw`) paints everything else, keeps a copy of it and paints the artists on top;
    :meth:`update` pastes the copy back, paints the artists and sends only that (``canvas.blit``; ipympl
    then ships the changed pixels).  Until the browser has asked for the first full draw there is no
    copy, and :meth:`update` asks for a full draw instead.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        A figure made by :func:`ipympl_figure`.
    artists : iterable of matplotlib.artist.Artist
        The artists that change from one update to the next.
    """

    def __init__(self, figure: Figure, artists):
        self.figure = figure
        self.artists = sorted(artists, key=lambda a: a.get_zorder())
        for a in self.artists:
            a.set_animated(True)
        self._background = None
        self._current = False  # whether the canvas's buffer shows the artists' present state
        figure.canvas.mpl_connect("draw_event", self._on_draw)
        figure._dyncourse_blitter = self  # read by the look-ahead, which renders the figure itself

    def _on_draw(self, event) -> None:
        self._background = self.figure.canvas.copy_from_bbox(self.figure.bbox)
        self._paint()

    def _paint(self) -> None:
        for a in self.artists:
            self.figure.draw_artist(a)
        self._current = True

    def update(self) -> None:
        """Show the artists' current state."""
        canvas = self.figure.canvas
        if self._background is None:
            self._current = False
            canvas.draw_idle()
            return
        canvas.restore_region(self._background)
        self._paint()
        canvas.blit(self.figure.bbox)

    def paint_buffer(self) -> None:
        """Leave the figure's whole picture in the canvas's buffer without sending it anywhere.

        Nothing to do when the last :meth:`update` painted it; else a full draw (which paints the
        artists too, through the draw event).
        """
        if not self._current:
            self.figure.canvas.draw()

    def redraw(self, now: bool = False) -> None:
        """Draw everything again (call when something outside ``artists`` changed).

        ``draw_idle`` asks the browser to ask for a draw, a round trip before anything is rendered;
        ``now=True`` renders at once and sends the picture, for a redraw that answers a slider step
        (before the browser's first draw there is nobody to send it to, and it waits for that draw).
        """
        drawn = self._background is not None
        self._background = None
        self._current = False
        if now and drawn:
            self.figure.canvas.draw()
        else:
            self.figure.canvas.draw_idle()
