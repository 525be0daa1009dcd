"""Pole-zero plotter (chapter 06): drag, add and remove poles and zeros; see ``g(t)`` and ``|G(i omega)|``.

View technology: bqplot.  The s-plane must be edited with the mouse, and bqplot's Scatter mark already
drags points (``enable_move``, with ``restrict_x`` for poles that must stay on the real axis), adds a
point where the plane is clicked (``interactions={"click": "add"}``) and reports clicks on a point; it
draws in the browser from the arrays the kernel sends, so a drag costs a few kilobytes per update and
no server-side rendering (an ipympl figure would re-rasterise all three plots on every event).

The figures are built once.  A drag event moves the pole in :class:`PoleZeroModel`, then the view
replaces the data arrays of the existing marks (throttled to 25 updates a second).  The LaTeX formula
is re-typeset only when a drag ends, since typesetting is the slowest part of an update.  While a point
is dragged, the browser draws the two responses itself from the poles and zeros
(:mod:`dyncourse.widgets.pole_zero_guess`) before the kernel's answer arrives.

The kernel's model is the only truth about where the poles and zeros are; the marks' arrays are its
picture.  The browser writes those arrays too: click-to-add appends a point, and at the end of a drag
bqplot writes back its own copy, with the dragged point at the drop and its conjugate wherever the
browser last drew it.  ipywidgets may hold that write-back while an earlier state message of the mark
is unanswered (a hover, say) and sends bqplot's ``drag_end`` at once, so the stale copy can arrive after
the drag is over, and its echo would then be the last word.  Every write from the browser other than
an addition is therefore answered, right after its echo, with the model's points: whatever order the
messages take, the last positions the browser receives are the model's.
"""

from __future__ import annotations

import html
from functools import partial

import bqplot as bq
import ipywidgets as W
import numpy as np

from ..numbers import format_number
from ._controls import MessageLine, Throttle, flow_row
from .pole_zero_guess import PoleZeroGuess
from .pole_zero_model import DEFAULT_DEN, DEFAULT_NUM, PoleZeroModel
from .s_plane import SPlane, nice_radius

__all__ = ["PoleZeroPlotter", "pole_zero_plotter"]

POLE_COLOUR = "#c62828"
ZERO_COLOUR = "#1565c0"
MODES = ("drag", "add pole", "add zero", "remove")
_STABILITY_COLOURS = {"stable": "#2e7d32", "marginally stable": "#8a5300", "unstable": "#a01010"}


def _entry(e) -> str:
    """A pole or zero of the readout (a conjugate pair as one entry, ``-1 ± 2i``)."""
    return format_number(complex(e.value), 3, style="math", pair=e.pair)


def _parse_coefficients(text: str) -> list[float]:
    parts = [p for p in text.replace(",", " ").replace(";", " ").split() if p]
    if not parts:
        raise ValueError("no coefficients given")
    return [float(p) for p in parts]


class PoleZeroPlotter(W.VBox):
    """The pole-zero plotter widget; see :func:`pole_zero_plotter`.

    Attributes
    ----------
    model : PoleZeroModel
        The transfer function being edited.
    plane : SPlane
        The s-plane figure.
    marks : dict
        ``(kind, part) -> bqplot.Scatter`` for kind ``"pole"``/``"zero"`` and part ``"real"``/``"pair"``.
    response_line, magnitude_line : bqplot.Lines
        The time response (impulse or step) and ``|G(i omega)|`` in dB.
    readout, formula, message : ipywidgets widgets
        Poles with their damping, ``G(s)`` typeset, and refusals or warnings.
    """

    def __init__(self, num=DEFAULT_NUM, den=DEFAULT_DEN, *, response: str = "impulse",
                 throttle: float = 0.04, size: int = 420):
        self.model = PoleZeroModel(num, den)
        r = self.model.response()
        extent = np.abs(np.concatenate([r.poles, r.zeros, [1.0]]))
        self.plane = SPlane(nice_radius(1.3 * float(np.max(extent))), title="s-plane: × poles, ○ zeros",
                            size=size)
        sc = {"x": self.plane.sx, "y": self.plane.sy}
        rot = bq.LinearScale(min=0.0, max=180.0)
        self.marks: dict[tuple[str, str], bq.Scatter] = {}
        for kind in ("pole", "zero"):
            for part in ("real", "pair"):
                if kind == "pole":
                    mark = bq.Scatter(scales={**sc, "rotation": rot}, marker="cross", colors=[POLE_COLOUR],
                                      default_size=170, stroke=POLE_COLOUR, stroke_width=1.0)
                else:
                    mark = bq.Scatter(scales=sc, marker="circle", fill=False, colors=[ZERO_COLOUR],
                                      stroke=ZERO_COLOUR, stroke_width=2.5, default_size=110)
                mark.set_trait("interactions", {})
                mark.enable_move = True
                mark.restrict_x = part == "real"
                mark.drag_size = 1.3
                mark.on_drag(partial(self._on_drag, kind, part))
                mark.on_drag_end(partial(self._on_drag_end, kind, part))
                mark.on_element_click(partial(self._on_click, kind, part))
                mark.observe(partial(self._on_points, kind, part), names=["x", "y"])
                self.marks[(kind, part)] = mark
        self.plane.add_marks(*self.marks.values())
        self._index: dict[tuple[str, str], list[int]] = {}
        self._syncing = False
        self._drag = Throttle(self._apply_drag, throttle)

        # Time response and frequency response, built once.
        tx, ty = bq.LinearScale(), bq.LinearScale()
        self.response_line = bq.Lines(scales={"x": tx, "y": ty}, colors=["#37474f"], stroke_width=2)
        zero_line = bq.Lines(x=[0.0, 1e3], y=[0.0, 0.0], scales={"x": tx, "y": ty}, colors=["#b0b0b0"],
                             stroke_width=1)
        self._t_scale = tx
        self.response_axis = bq.Axis(scale=ty, orientation="vertical", label="g(t) [1/s]", label_offset="45px")
        self.response_figure = bq.Figure(
            marks=[zero_line, self.response_line],
            axes=[bq.Axis(scale=tx, label="t [s]"), self.response_axis],
            title="impulse response g(t)", animation_duration=0,
            fig_margin={"top": 35, "bottom": 45, "left": 65, "right": 15},
            layout=W.Layout(width="480px", height=f"{size // 2 + 10}px"),
        )
        fx, fy = bq.LogScale(), bq.LinearScale()
        self._omega_axis = bq.Axis(scale=fx, label="ω [rad/s]", tick_format="~g")
        self.magnitude_line = bq.Lines(scales={"x": fx, "y": fy}, colors=["#6a1b9a"], stroke_width=2)
        self.frequency_figure = bq.Figure(
            marks=[self.magnitude_line],
            axes=[self._omega_axis,
                  bq.Axis(scale=fy, orientation="vertical", label="|G(iω)| [dB]", label_offset="45px")],
            title="frequency response magnitude", animation_duration=0,
            fig_margin={"top": 35, "bottom": 45, "left": 65, "right": 15},
            layout=W.Layout(width="480px", height=f"{size // 2 + 10}px"),
        )

        # Controls.
        self.mode = W.ToggleButtons(options=list(MODES), value="drag", description="mouse:",
                                    tooltips=["drag a pole or zero (a conjugate follows)",
                                              "click the plane to add a pole (or a pair off the real axis)",
                                              "click the plane to add a zero (or a pair)",
                                              "click a pole or zero to remove it (a pair goes together)"],
                                    style={"button_width": "90px"})
        self.mode.observe(self._on_mode, names="value")
        self.kind = W.ToggleButtons(options=["impulse", "step"], value=response, description="response:",
                                    style={"button_width": "80px"})
        self.kind.observe(lambda _: self._refresh(final=False), names="value")
        self.num_text = W.Text(description="num:", layout=W.Layout(width="220px"))
        self.den_text = W.Text(description="den:", layout=W.Layout(width="220px"))
        self.apply_button = W.Button(description="set G(s)", tooltip="coefficients in descending powers of s")
        self.apply_button.on_click(lambda _: self.set_transfer_function(self.num_text.value, self.den_text.value))
        self.formula = W.HTMLMath()
        self.readout = W.HTML()
        self.readout.add_class("dyncourse-pz-readout")
        self.message = MessageLine()
        self._last_points = {key: 0 for key in self.marks}

        super().__init__(children=[
            self.plane.style,
            W.HBox([self.mode, self.kind]),
            flow_row([self.plane.figure, W.VBox([self.response_figure, self.frequency_figure])]),
            self.formula,
            self.readout,
            W.HBox([self.num_text, self.den_text, self.apply_button]),
            self.message,
        ])
        self.add_class("dyncourse-pole-zero")
        self.guess = PoleZeroGuess(marks=[self.marks[k] for k in (("pole", "real"), ("pole", "pair"),
                                                                   ("zero", "real"), ("zero", "pair"))],
                                   response_line=self.response_line, magnitude_line=self.magnitude_line,
                                   t_scale=self._t_scale, omega_axis=self._omega_axis)
        self._refresh(final=True)

    # --- public operations (what the mouse does, callable from code) -------------------------------
    def move(self, kind: str, index: int, s) -> str:
        """Move pole or zero entry ``index`` to ``s`` (its conjugate follows) and update the plots."""
        msg = self.model.move(kind, index, s)
        self._refresh(final=False, message=msg)
        return msg

    def add(self, kind: str, s) -> str:
        """Add a pole or zero at ``s`` (with its conjugate when off the real axis)."""
        snap = 0.03 * self.plane.radius
        msg = self.model.add_pole(s, snap=snap) if kind == "pole" else self.model.add_zero(s, snap=snap)
        self._refresh(final=True, message=msg)
        return msg

    def remove(self, kind: str, index: int) -> str:
        """Remove pole or zero entry ``index`` (a pair as a whole)."""
        msg = self.model.remove(kind, index)
        self._refresh(final=True, message=msg)
        return msg

    def set_transfer_function(self, num, den) -> str:
        """Start again from ``num(s)/den(s)``; strings such as ``"2, 1"`` are accepted."""
        try:
            num = _parse_coefficients(num) if isinstance(num, str) else num
            den = _parse_coefficients(den) if isinstance(den, str) else den
        except ValueError as exc:
            msg = f"refused: {exc} (type coefficients like 1, 4, 5)"
            self.message.show(msg)
            return msg
        msg = self.model.set_transfer_function(num, den)
        self._refresh(final=True, message=msg, refit=not msg)
        return msg

    # --- event handlers ------------------------------------------------------------------------------
    def _entry(self, kind: str, part: str, point) -> int | None:
        ids = self._index.get((kind, part), [])
        try:
            return ids[int(point)]
        except (IndexError, TypeError, ValueError):
            return None

    def _on_drag(self, kind, part, _mark, content):
        entry = self._entry(kind, part, content.get("index"))
        point = content.get("point") or {}
        if entry is not None and "x" in point and "y" in point:
            self._drag(kind, entry, complex(point["x"], point["y"]))

    def _apply_drag(self, kind, entry, s):
        self.model.move(kind, entry, s)
        self._refresh(final=False, message=self.model.message)

    def _on_drag_end(self, kind, part, _mark, content):
        self._drag.flush()
        entry = self._entry(kind, part, content.get("index"))
        point = content.get("point") or {}
        msg = ""
        if entry is not None and "x" in point and "y" in point:
            msg = self.model.move(kind, entry, complex(point["x"], point["y"]))
        self._refresh(final=True, message=msg)

    def _on_click(self, kind, part, _mark, content):
        if self.mode.value != "remove":
            return
        data = content.get("data") or {}
        entry = self._entry(kind, part, data.get("index"))
        if entry is not None:
            self.remove(kind, entry)

    def _on_points(self, kind, part, change):
        # The browser wrote this mark's arrays.  bqplot's click-to-add appends the clicked point; anything
        # else (the write-back at the end of a drag, possibly late and stale) is answered with the model's
        # points, so it cannot leave the view showing a state the model is not in.
        if self._syncing:
            return
        mark = self.marks[(kind, part)]
        x, y = np.asarray(mark.x, dtype=float), np.asarray(mark.y, dtype=float)
        if x.size != y.size:
            return  # half of an update: bqplot sends x and y together, the other one is on its way
        if x.size == self._last_points[(kind, part)] + 1:
            self.add(kind, complex(x[-1], y[-1]))
        else:
            self._sync_marks()

    def _on_mode(self, change):
        mode = change["new"]
        for (kind, part), mark in self.marks.items():
            adding = (mode == "add pole" and kind == "pole") or (mode == "add zero" and kind == "zero")
            with mark.hold_sync():
                mark.enable_move = mode == "drag"
                mark.interactions = {"click": "add"} if adding and part == "pair" else {}
        hints = {"drag": "", "add pole": "click the s-plane to add a pole; off the real axis a conjugate pair",
                 "add zero": "click the s-plane to add a zero; off the real axis a conjugate pair",
                 "remove": "click a pole or zero to remove it"}
        self.message.show(hints[mode], level="info")

    # --- drawing -----------------------------------------------------------------------------------
    def _refresh(self, *, final: bool, message: str = "", refit: bool = False) -> None:
        r = self.model.response()
        if refit:
            self.plane.fit(np.concatenate([r.poles, r.zeros, [1.0 + 0j]]), shrink_below=0.25)
        self._sync_marks()
        self._draw_responses(r, final=final, message=message)
        self.guess.show(self.model, self._index, self.kind.value)

    def _sync_marks(self) -> None:
        """Set every pole and zero mark's arrays to the model's points (a message only where they differ)."""
        self._syncing = True
        try:
            for kind, entries in (("pole", self.model.poles), ("zero", self.model.zeros)):
                for part in ("real", "pair"):
                    ids, xs, ys = [], [], []
                    for i, e in enumerate(entries):
                        if e.pair != (part == "pair"):
                            continue
                        for s in e.members():
                            ids.append(i)
                            xs.append(s.real)
                            ys.append(s.imag)
                    mark = self.marks[(kind, part)]
                    with mark.hold_sync():
                        mark.x, mark.y = np.array(xs, dtype=float), np.array(ys, dtype=float)
                        if kind == "pole":
                            mark.rotation = np.full(len(xs), 45.0)
                    self._index[(kind, part)] = ids
                    self._last_points[(kind, part)] = len(xs)
        finally:
            self._syncing = False

    def _draw_responses(self, r, *, final: bool, message: str) -> None:
        y = r.impulse if self.kind.value == "impulse" else r.step
        with self.response_line.hold_sync():
            self.response_line.x, self.response_line.y = r.t, y
        self._t_scale.min, self._t_scale.max = 0.0, float(r.t[-1])
        title = "impulse response g(t)" if self.kind.value == "impulse" else "unit-step response"
        self.response_figure.title = title
        self.response_axis.label = "g(t) [1/s]" if self.kind.value == "impulse" else "y(t)"
        decades = np.arange(np.ceil(np.log10(r.omega[0]) - 1e-9), np.floor(np.log10(r.omega[-1]) + 1e-9) + 1)
        self._omega_axis.tick_values = 10.0 ** decades
        with self.magnitude_line.hold_sync():
            self.magnitude_line.x, self.magnitude_line.y = r.omega, np.clip(r.magnitude_db, -300.0, 300.0)
        self.readout.value = self._readout_html(r)
        if final:
            self.formula.value = f"$${r.latex}$$"
            self.num_text.value = ", ".join(f"{c:.6g}" for c in r.num)
            self.den_text.value = ", ".join(f"{c:.6g}" for c in r.den)
        if message:
            self.message.show(message, level="error" if message.startswith("refused") else "warning")
        elif final and self.mode.value == "drag":
            self.message.clear()

    def _readout_html(self, r) -> str:
        colour = _STABILITY_COLOURS.get(r.stability, "#000")
        rows = []
        damping = iter(r.pole_damping)  # (pole, zeta, omega_n) for every pole entry but s = 0
        for e in self.model.poles:
            if abs(e.value) == 0.0:
                rows.append(f"<li>pole {_entry(e)}: integrator (ω<sub>n</sub> = 0)</li>")
                continue
            _, zeta, wn = next(damping)
            rows.append(f"<li>pole {_entry(e)}: ζ = {zeta:.3g}, "
                        f"ω<sub>n</sub> = {wn:.3g} rad/s</li>")
        zeros = ", ".join(_entry(e) for e in self.model.zeros) or "none"
        notes = "".join(f"<li><i>{html.escape(n)}</i></li>" for n in r.notes)
        return (f'<b style="color:{colour}" class="dyncourse-pz-stability">{r.stability}</b> '
                f"({self.model.n_poles} poles, {self.model.n_zeros} zeros, gain K = {r.gain:.4g})"
                f"<ul style='margin:2px 0'>{''.join(rows)}<li>zeros: {zeros}</li>{notes}</ul>")


def pole_zero_plotter(num=DEFAULT_NUM, den=DEFAULT_DEN, **kwargs) -> PoleZeroPlotter:
    """An s-plane editor linked to the impulse (or step) response and the frequency response.

    Parameters
    ----------
    num, den : sequence of float
        Initial transfer function ``num(s)/den(s)`` (descending powers); default the guide's
        ``(2s + 1) / (s^2 + 4s + 5)``.
    response : {"impulse", "step"}
        Which time response to show first.
    throttle : float
        Minimum seconds between two updates while dragging.
    size : int
        Side of the s-plane in pixels.

    Returns
    -------
    PoleZeroPlotter
        A displayable widget; its ``model`` is the :class:`~dyncourse.widgets.pole_zero_model.PoleZeroModel`.
    """
    return PoleZeroPlotter(num, den, **kwargs)
