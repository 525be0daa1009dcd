"""Damping explorer (chapter 07): m, c, k (or zeta, omega_n), x0, v0 and the forcing; roots, x(t), resonance.

View technology: bqplot, like the pole-zero plotter, whose s-plane it reuses.  Every slider event changes
only data arrays (the two roots, x(t), the marker on the resonance curve), which bqplot redraws in the
browser; the kernel sends a few kilobytes and renders nothing.  ipympl would re-rasterise three panels
on the server for every step of a slider, which is what the benchmark's baseline measures.

The figures are built once; slider events are throttled (25 updates a second) and each update replaces
the arrays of the existing marks.  Below the s-plane, the transmissibility |X/Y| of the same system excited
through its base, with the isolation region omega > sqrt(2) omega_n shaded (|X/Y| < 1 there, for any damping).
The four damping cases (same m, k, x0, v0) are drawn as extra lines
and roots when the "overlay" box is ticked.
"""

from __future__ import annotations

import html
import math

import bqplot as bq
import ipywidgets as W
import numpy as np

from dyncourse.systems import MCK

from ..numbers import format_number
from ._controls import MessageLine, Throttle, flow_row, labelled_slider, slider_for
from .damping_model import CASE_ZETAS, DampingModel
from .lookahead import attach
from .s_plane import SPlane, nice_radius

__all__ = ["DampingExplorer", "damping_explorer"]

LABEL_COLOURS = {"undamped": "#6a1b9a", "underdamped": "#1565c0", "critically damped": "#2e7d32",
                 "overdamped": "#c62828"}
CASE_COLOURS = [LABEL_COLOURS[name] for name in CASE_ZETAS]


class DampingExplorer(W.VBox):
    """The damping explorer widget; see :func:`damping_explorer`.

    Attributes
    ----------
    model : DampingModel
        Current parameters and responses.
    sliders : dict
        Name -> FloatSlider for ``m, c, k, zeta, omega_n, x0, v0, F0, omega``.
    label, readout, message : ipywidgets.HTML
        The damping type, the numbers, and refusals or warnings.
    root_marks, x_line, resonance_line, omega_mark : bqplot marks
    transmissibility_line, isolation_band, transmissibility_mark : bqplot marks
        The base-excitation curve, the shaded isolation region and the marker at the forcing frequency.
    """

    def __init__(self, *, throttle: float = 0.04, **params):
        self.model = DampingModel(**params)
        p = self.model.params
        look = {"description_width": "235px", "width": "440px"}
        self.sliders = {
            "m": slider_for(MCK.parameter("m"), p["m"], step=0.05, **look),
            "c": slider_for(MCK.parameter("c"), p["c"], step=0.05, **look),
            "k": slider_for(MCK.parameter("k"), p["k"], step=0.25, **look),
            "zeta": labelled_slider("damping ratio ζ", 0.0, 0.0, 3.0, step=0.01, **look),
            "omega_n": labelled_slider("natural frequency ωn", 1.0, 0.25, 30.0, unit="rad/s", step=0.05, **look),
            "x0": labelled_slider("initial displacement x0", p["x0"], -1.0, 1.0, unit="m", step=0.01, **look),
            "v0": labelled_slider("initial velocity v0", p["v0"], -5.0, 5.0, unit="m/s", step=0.05, **look),
            "F0": slider_for(MCK.parameter("F0"), p["F0"], step=0.05, **look),
            "omega": slider_for(MCK.parameter("omega"), p["omega"], step=0.05, **look),
        }
        for name, s in self.sliders.items():
            s.add_class(f"dyncourse-slider-{name}")
        self.by = W.ToggleButtons(options=["m, c, k", "ζ, ωn"], value="m, c, k", description="set by:",
                                  style={"button_width": "70px"})
        self.overlay = W.Checkbox(value=False, description="overlay the four damping cases (free motion)",
                                  indent=False)
        self.label = W.HTML()
        self.label.add_class("dyncourse-damping-label")
        self.readout = W.HTML()
        self.readout.add_class("dyncourse-damping-readout")
        self.message = MessageLine()
        self._build_figures()
        self._syncing = False
        self._throttled = Throttle(self._apply_sliders, throttle)
        for s in self.sliders.values():
            s.observe(self._on_slider, names="value")
        self.by.observe(self._on_by, names="value")
        self.overlay.observe(lambda _: self._refresh(), names="value")

        self._mck_box = W.VBox([self.sliders["c"], self.sliders["k"]])
        self._zeta_box = W.VBox([self.sliders["zeta"], self.sliders["omega_n"]],
                                layout=W.Layout(display="none"))
        controls = W.VBox([
            self.by, self.sliders["m"], self._mck_box, self._zeta_box, self.sliders["x0"], self.sliders["v0"],
            self.sliders["F0"], self.sliders["omega"], self.overlay,
        ], layout=W.Layout(width="450px"))
        super().__init__(children=[
            self.plane.style,
            flow_row([controls, W.VBox([self.label, self.readout], layout=W.Layout(width="520px"))]),
            flow_row([W.VBox([self.plane.figure, self.transmissibility_figure]),
                      W.VBox([self.x_figure, self.case_legend, self.resonance_figure])]),
            self.message,
        ])
        self.add_class("dyncourse-damping")
        self._sync_zeta_sliders()
        self._refresh()
        self.lookahead = attach(self)

    # --- figures -----------------------------------------------------------------------------------
    def _build_figures(self) -> None:
        r = self.model.response()
        self.plane = SPlane(nice_radius(1.3 * max(np.max(np.abs(r.roots)), 1.0)),
                            title="roots of m s² + c s + k", size=360)
        sc = {"x": self.plane.sx, "y": self.plane.sy}
        self.locus_line = bq.Lines(scales=sc, colors=["#ef9a9a"], stroke_width=1.5, line_style="dash_dotted")
        self.case_root_marks = bq.Scatter(scales=sc, marker="circle", default_size=40, colors=CASE_COLOURS,
                                          visible=False, enable_hover=False, interactions={})
        self.root_marks = bq.Scatter(scales={**sc, "rotation": bq.LinearScale(min=0.0, max=180.0)},
                                     marker="cross", colors=["#c62828"], default_size=150,
                                     enable_hover=False, interactions={})
        self.plane.add_marks(self.locus_line, self.case_root_marks, self.root_marks)

        tx, ty = bq.LinearScale(), bq.LinearScale()
        self.x_line = bq.Lines(scales={"x": tx, "y": ty}, colors=["#263238"], stroke_width=2,
                               labels=["x(t)"])
        self.steady_line = bq.Lines(scales={"x": tx, "y": ty}, colors=["#9e9e9e"], line_style="dashed",
                                    stroke_width=1.5, labels=["steady state"])
        self.case_lines = bq.Lines(scales={"x": tx, "y": ty}, colors=CASE_COLOURS, stroke_width=1.5,
                                   labels=list(CASE_ZETAS), visible=False)
        items = " &nbsp; ".join(f'<span style="color:{col}">━ {name} (ζ = {z:g})</span>'
                                for (name, z), col in zip(CASE_ZETAS.items(), CASE_COLOURS, strict=True))
        self.case_legend = W.HTML(f"<small>free motion, same m, k, x0, v0: {items}</small>",
                                  layout=W.Layout(display="none"))
        self.x_figure = bq.Figure(
            marks=[self.steady_line, self.case_lines, self.x_line],
            axes=[bq.Axis(scale=tx, label="t [s]"),
                  bq.Axis(scale=ty, orientation="vertical", label="x [m]", label_offset="45px")],
            title="displacement x(t)", animation_duration=0,
            fig_margin={"top": 35, "bottom": 45, "left": 65, "right": 15},
            layout=W.Layout(width="540px", height="235px"),
        )
        fx, fy = bq.LinearScale(), bq.LogScale()
        self.resonance_line = bq.Lines(scales={"x": fx, "y": fy}, colors=["#6a1b9a"], stroke_width=2)
        self.omega_line = bq.Lines(scales={"x": fx, "y": fy}, colors=["#ff8f00"], stroke_width=1.5)
        self.omega_n_line = bq.Lines(scales={"x": fx, "y": fy}, colors=["#9e9e9e"], line_style="dashed",
                                     stroke_width=1)
        self.omega_mark = bq.Scatter(scales={"x": fx, "y": fy}, colors=["#ff8f00"], default_size=70,
                                     enable_hover=False, interactions={})
        self._freq_scales = (fx, fy)
        self._receptance_axis = bq.Axis(scale=fy, orientation="vertical", label="|X/F0| [m/N]",
                                        label_offset="50px", tick_format="~g")
        self.resonance_figure = bq.Figure(
            marks=[self.omega_n_line, self.resonance_line, self.omega_line, self.omega_mark],
            axes=[bq.Axis(scale=fx, label="forcing frequency ω [rad/s]"),
                  self._receptance_axis],
            title="resonance curve (steady amplitude per newton)", animation_duration=0,
            fig_margin={"top": 35, "bottom": 45, "left": 70, "right": 15},
            layout=W.Layout(width="540px", height="235px"),
        )

        bx, by = bq.LinearScale(), bq.LogScale()
        self._base_scales = (bx, by)
        self.isolation_band = bq.Lines(scales={"x": bx, "y": by}, fill="inside", fill_colors=["#a5d6a7"],
                                       fill_opacities=[0.45], colors=["#a5d6a7"], stroke_width=0)
        self.unity_line = bq.Lines(scales={"x": bx, "y": by}, colors=["#9e9e9e"], line_style="dashed",
                                   stroke_width=1)
        self.transmissibility_line = bq.Lines(scales={"x": bx, "y": by}, colors=["#00695c"], stroke_width=2)
        self.transmissibility_mark = bq.Scatter(scales={"x": bx, "y": by}, colors=["#ff8f00"], default_size=70,
                                                enable_hover=False, interactions={})
        self._transmissibility_axis = bq.Axis(scale=by, orientation="vertical", label="|X/Y|",
                                              label_offset="45px", tick_format="~g")
        self.transmissibility_figure = bq.Figure(
            marks=[self.isolation_band, self.unity_line, self.transmissibility_line, self.transmissibility_mark],
            axes=[bq.Axis(scale=bx, label="base frequency ω [rad/s]"), self._transmissibility_axis],
            title="base excitation: |X/Y|, isolation shaded (ω > √2 ωn)", animation_duration=0,
            fig_margin={"top": 35, "bottom": 45, "left": 60, "right": 15},
            layout=W.Layout(width="360px", height="235px"),
        )

    # --- events ------------------------------------------------------------------------------------
    def _on_slider(self, change) -> None:
        if not self._syncing:
            self._throttled()

    def _on_by(self, change) -> None:
        by_zeta = change["new"] == "ζ, ωn"
        self._mck_box.layout.display = "none" if by_zeta else None
        self._zeta_box.layout.display = None if by_zeta else "none"
        clipped = self._sync_zeta_sliders() if by_zeta else self._sync_mck_sliders()
        if clipped:
            self.message.show(f"{', '.join(clipped)} beyond the slider's range: the slider shows its end "
                              "value, and moving any slider applies what the sliders show", level="info")

    def _apply_sliders(self) -> None:
        s = {name: sl.value for name, sl in self.sliders.items()}
        common = {name: s[name] for name in ("m", "x0", "v0", "F0", "omega")}
        if self.by.value == "m, c, k":
            msg = self.model.update(c=s["c"], k=s["k"], **common)
            self._sync_zeta_sliders()
        else:
            msg = self.model.update(**common) or self.model.set_zeta_omega_n(s["zeta"], s["omega_n"])
            self._sync_mck_sliders()
        self._refresh(message=msg)

    def set(self, **params) -> str:
        """Set parameters from code (``m, c, k, x0, v0, F0, omega``); returns a refusal message or ``""``."""
        msg = self.model.update(**params)
        self._sync_mck_sliders()
        self._sync_zeta_sliders()
        self._refresh(message=msg)
        return msg

    def _sync_zeta_sliders(self) -> list[str]:
        r = self.model.response()
        return self._set_quietly({"zeta": r.zeta, "omega_n": r.omega_n})

    def _sync_mck_sliders(self) -> list[str]:
        p = self.model.params
        return self._set_quietly({name: p[name] for name in ("m", "c", "k", "x0", "v0", "F0", "omega")})

    def _set_quietly(self, values: dict) -> list[str]:
        """Show ``values`` on the sliders without triggering updates; return those out of range."""
        clipped = []
        self._syncing = True
        try:
            for name, v in values.items():
                s = self.sliders[name]
                if not s.min <= v <= s.max:
                    clipped.append(f"{name} = {v:.3g}")
                s.value = min(max(v, s.min), s.max)
        finally:
            self._syncing = False
        return clipped

    # --- drawing -----------------------------------------------------------------------------------
    def _refresh(self, message: str = "") -> None:
        r = self.model.response()
        wn = r.omega_n
        roots = r.roots
        overlay = self.overlay.value
        cases = self.model.cases() if overlay else None
        view = np.concatenate([roots, [1j * wn, -1j * wn]])
        if cases:
            view = np.concatenate([view, *[c["roots"] for c in cases.values()]])
        self.plane.fit(view)
        # Root locus as c grows from 0 (m, k fixed): the half-circle |s| = omega_n, then the real axis.
        ang = np.linspace(0.5 * math.pi, 1.5 * math.pi, 61)
        x0_view = self.plane.limits[0]
        with self.locus_line.hold_sync():
            self.locus_line.x = np.array([wn * np.cos(ang), np.linspace(x0_view, 0.0, ang.size)])
            self.locus_line.y = np.array([wn * np.sin(ang), np.zeros(ang.size)])
        with self.root_marks.hold_sync():
            self.root_marks.x, self.root_marks.y = roots.real, roots.imag
            self.root_marks.rotation = np.full(roots.size, 45.0)
        with self.x_line.hold_sync():
            self.x_line.x, self.x_line.y = r.t, r.x
        with self.steady_line.hold_sync():
            self.steady_line.visible = r.F0 > 0 and math.isfinite(r.amplitude)
            self.steady_line.x, self.steady_line.y = r.t, r.x_particular
        with self.case_lines.hold_sync(), self.case_root_marks.hold_sync():
            self.case_lines.visible = self.case_root_marks.visible = overlay
            self.case_legend.layout.display = None if overlay else "none"
            if cases:
                self.case_lines.x, self.case_lines.y = r.t, np.array([c["x"] for c in cases.values()])
                cr = [c["roots"] for c in cases.values()]
                self.case_root_marks.x = np.concatenate([c.real for c in cr])
                self.case_root_marks.y = np.concatenate([c.imag for c in cr])
                self.case_root_marks.colors = [col for col, c in zip(CASE_COLOURS, cr, strict=True)
                                               for _ in range(c.size)]
        fx, fy = self._freq_scales
        lo, hi = float(np.min(r.receptance)), float(np.max(r.receptance))
        with fy.hold_sync():
            fy.min, fy.max = lo / 1.5, hi * 1.5
        decades = np.arange(math.ceil(math.log10(lo / 1.5)), math.floor(math.log10(hi * 1.5)) + 1)
        self._receptance_axis.tick_values = 10.0 ** decades
        with self.resonance_line.hold_sync():
            self.resonance_line.x, self.resonance_line.y = r.freq, r.receptance
        rec = min(r.receptance_at_omega, hi)
        with self.omega_line.hold_sync():
            self.omega_line.x, self.omega_line.y = [r.omega, r.omega], [lo / 1.5, hi * 1.5]
        with self.omega_n_line.hold_sync():
            self.omega_n_line.x, self.omega_n_line.y = [wn, wn], [lo / 1.5, hi * 1.5]
        with self.omega_mark.hold_sync():
            self.omega_mark.x, self.omega_mark.y = [r.omega], [rec]
        self._draw_transmissibility(r)
        colour = LABEL_COLOURS.get(r.label, "#000")
        self.label.value = (f'<span style="font-size:1.6em;font-weight:bold;color:{colour}">{r.label}</span>'
                            f'<span style="font-size:1.2em"> &nbsp;ζ = {r.zeta:.3g}</span>')
        self.readout.value = self._readout_html(r)
        text = message or r.message
        if not text and overlay and r.x0 == 0.0 and r.v0 == 0.0:
            text = "the four cases are free motions: give x0 or v0 a value to see them differ"
        self.message.show(text, level="error" if text.startswith("refused") else "warning")

    def _draw_transmissibility(self, r) -> None:
        """Move the base-excitation curve, the isolation band and the marker (arrays only, no new marks)."""
        bx, by = self._base_scales
        lo, hi = float(np.min(r.transmissibility)), float(np.max(r.transmissibility))
        lo, hi = min(lo, 0.5) / 1.5, max(hi, 2.0) * 1.5
        fmax = float(r.freq[-1])
        with bx.hold_sync(), by.hold_sync():
            bx.min, bx.max = 0.0, fmax
            by.min, by.max = lo, hi
        decades = np.arange(math.ceil(math.log10(lo)), math.floor(math.log10(hi)) + 1)
        self._transmissibility_axis.tick_values = 10.0 ** decades
        edge = min(r.isolation_frequency, fmax)
        with self.isolation_band.hold_sync():
            self.isolation_band.x = [edge, fmax, fmax, edge]
            self.isolation_band.y = [lo, lo, 1.0, 1.0]
        with self.unity_line.hold_sync():
            self.unity_line.x, self.unity_line.y = [0.0, fmax], [1.0, 1.0]
        with self.transmissibility_line.hold_sync():
            self.transmissibility_line.x, self.transmissibility_line.y = r.freq, r.transmissibility
        here = float(np.interp(r.omega, r.freq, r.transmissibility))
        with self.transmissibility_mark.hold_sync():
            self.transmissibility_mark.x, self.transmissibility_mark.y = [r.omega], [min(max(here, lo), hi)]

    @staticmethod
    def _readout_html(r) -> str:
        wd = f"{r.omega_d:.3g} rad/s" if math.isfinite(r.omega_d) else "none (no oscillation)"
        amp = "unbounded (resonance)" if not math.isfinite(r.amplitude) else f"{r.amplitude:.3g} m"
        peak = f"{r.peak_frequency:.3g} rad/s" if r.peak_frequency is not None else "at ω = 0 (ζ ≥ 0.707)"
        rows = [
            ("natural frequency ω<sub>n</sub>", f"{r.omega_n:.3g} rad/s"),
            ("damped frequency ω<sub>d</sub>", wd),
            ("roots", ", ".join(format_number(complex(s), 3, style="math") for s in r.roots) + " 1/s"),
            ("c, k", f"{r.c:.3g} N s/m, {r.k:.3g} N/m"),
            ("steady amplitude X", amp),
            ("phase lag φ", f"{math.degrees(r.phase):.1f}°"),
            ("resonance peak", peak),
            ("isolation (|X/Y| < 1)", f"ω > √2 ωn = {r.isolation_frequency:.3g} rad/s"),
        ]
        body = "".join(f"<tr><td>{html.escape(a) if '<' not in a else a}</td><td>{b}</td></tr>"
                       for a, b in rows)
        return f"<table style='font-size:0.95em'>{body}</table>"


def damping_explorer(**params) -> DampingExplorer:
    """Explore the forced mass-spring-damper ``m x'' + c x' + k x = F0 cos(omega t)``.

    Parameters
    ----------
    m, c, k : float
        Mass [kg], damping [N s/m], stiffness [N/m] (defaults 1, 0.4, 4).
    x0, v0 : float
        Initial displacement [m] and velocity [m/s] (defaults 0.1, 0).
    F0, omega : float
        Forcing amplitude [N] and frequency [rad/s] (defaults 1, 1.5).
    throttle : float
        Minimum seconds between two updates while a slider moves.

    Returns
    -------
    DampingExplorer
        A displayable widget; its ``model`` is the :class:`~dyncourse.widgets.damping_model.DampingModel`.
    """
    return DampingExplorer(**params)

