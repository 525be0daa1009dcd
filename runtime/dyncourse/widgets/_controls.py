"""View helpers shared by the explorers: throttling, labelled sliders, a message line.

Kept deliberately small; the explorers' physics lives in their ``*_model`` modules.
"""

from __future__ import annotations

import asyncio
import html
import time
from collections.abc import Callable, Sequence

import ipywidgets as W

__all__ = ["MessageLine", "Throttle", "flow_row", "labelled_slider", "slider_for"]


class Throttle:
    """Call ``fn`` at most once per ``interval`` seconds, and always with the latest arguments.

    A slider dragged with the mouse or a point dragged on a plot sends tens of events a second.  The
    first event of a burst goes through at once (so a single key press updates immediately); later
    ones within ``interval`` are folded into one trailing call scheduled on the kernel's event loop.
    Outside a running event loop (plain scripts, tests) every call goes straight through.

    Parameters
    ----------
    fn : callable
        The update to run.
    interval : float
        Minimum time between two calls [s].
    """

    def __init__(self, fn: Callable, interval: float = 0.04):
        self.fn = fn
        self.interval = float(interval)
        self._last = -float("inf")
        self._pending: tuple | None = None
        self._timer: asyncio.TimerHandle | None = None

    def __call__(self, *args, **kwargs) -> None:
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            loop = None
        now = time.monotonic()
        if loop is None:
            self._run(now, args, kwargs)
            return
        wait = self._last + self.interval - now
        if wait <= 0.0 and self._timer is None:
            self._run(now, args, kwargs)
            return
        self._pending = (args, kwargs)
        if self._timer is None:
            self._timer = loop.call_later(max(wait, 0.0), self._fire)

    def _fire(self) -> None:
        self._timer = None
        if self._pending is not None:
            args, kwargs = self._pending
            self._pending = None
            self._run(time.monotonic(), args, kwargs)

    def _run(self, now: float, args, kwargs) -> None:
        self._last = now
        self.fn(*args, **kwargs)

    def flush(self) -> None:
        """Run a pending trailing call now (e.g. at the end of a drag)."""
        if self._timer is not None:
            self._timer.cancel()
        self._fire()


def labelled_slider(description: str, value: float, low: float, high: float, *, unit: str = "",
                    step: float | None = None, readout_format: str = ".3g",
                    continuous_update: bool = True, width: str = "420px",
                    description_width: str = "initial") -> W.FloatSlider:
    """A ``FloatSlider`` whose label carries the unit, e.g. ``m [kg]``; the value is clipped into range.

    Sliders are keyboard-usable as they are: focus one and press the arrow keys.
    """
    step = step if step is not None else (high - low) / 200.0
    label = f"{description} [{unit}]" if unit else description
    return W.FloatSlider(
        value=min(max(float(value), low), high), min=low, max=high, step=step, description=label,
        readout_format=readout_format, continuous_update=continuous_update,
        style={"description_width": description_width}, layout=W.Layout(width=width),
    )


def slider_for(parameter, value: float | None = None, **kwargs) -> W.FloatSlider:
    """A :func:`labelled_slider` for a :class:`dyncourse.model.Parameter` (its range, unit and default)."""
    return labelled_slider(
        parameter.description or parameter.name, parameter.default if value is None else value,
        parameter.low, parameter.high, unit=parameter.unit, **kwargs
    )


class MessageLine(W.HTML):
    """One line of text under a widget for what physics forbids or what the model refused.

    ``show(text)`` displays it (``level`` is ``"info"``, ``"warning"`` or ``"error"``); ``clear()`` hides it.
    The text is HTML-escaped.
    """

    _COLOURS = {"info": "#1f4e79", "warning": "#8a5300", "error": "#a01010"}

    def __init__(self, **kwargs):
        super().__init__(value="", **kwargs)
        self.add_class("dyncourse-message")
        self.text = ""

    def show(self, text: str, level: str = "warning") -> None:
        self.text = text
        if not text:
            self.value = ""
            return
        colour = self._COLOURS.get(level, self._COLOURS["warning"])
        self.value = f'<span style="color:{colour}">{html.escape(text)}</span>'

    def clear(self) -> None:
        self.show("")


def flow_row(children: Sequence[W.Widget], gap: str = "4px 18px", **layout) -> W.HBox:
    """An ``HBox`` whose children keep their own size and wrap onto a new line when the row is too narrow.

    A plain ``HBox`` squeezes its children instead: a column of fixed-width sliders shrinks below their
    width and the figure beside it is drawn over their readouts.  Here every child is ``flex: 0 0 auto``
    (never shrunk) and the row wraps, so with a narrow notebook (a small screen, the file browser open)
    a figure moves under the controls rather than over them.  ``layout`` adds to the row's ``Layout``.
    """
    for child in children:
        child.layout.flex = "0 0 auto"
    return W.HBox(list(children), layout=W.Layout(flex_flow="row wrap", align_items="flex-start",
                                                   grid_gap=gap, **layout))
