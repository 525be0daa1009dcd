"""The pendulum explorer (chapter 00-simulation): amplitude, solver and tolerance, phase portrait, animation.

The student picks a release angle, the string length, the solver (``RK45`` is MATLAB's ``ode45``)
and its relative tolerance, and sees at once

* the swinging bob, animated by a Play button linked to a frame slider (scrub it by hand or keyboard),
* the phase portrait (theta against thetadot) with the separatrix that divides swinging from going
  over the top,
* theta against time, with the small-angle solution for comparison and the solver's own steps,
* the period measured from the simulation next to the exact (elliptic-integral) and small-angle
  periods, the energy drift and the number of right-hand-side evaluations.

View technology: **bqplot**.  The animation moves three marks twenty-five times a second; bqplot sends
only the changed numbers and draws in the browser, where ipympl would render and ship a new image of
the whole figure from the kernel for every frame.  All three plots are 2-D, bqplot's home ground.
The numbers come from :mod:`dyncourse.widgets.pendulum_model`; this module only lays out and updates marks.
"""

from __future__ import annotations

import math

import bqplot as bq
import ipywidgets as ipw
import numpy as np
from matplotlib.ticker import MaxNLocator

from dyncourse.systems import PENDULUM

from ._controls import MessageLine, Throttle, flow_row
from ._drawing import fmt, readout_table
from .lookahead import attach
from .pendulum_model import METHODS, PendulumRun, separatrix, simulate_pendulum

__all__ = ["PendulumExplorer", "pendulum_explorer"]

N_FRAMES = 200
MAX_STEP_MARKERS = 600  # beyond this the step dots would merge into a line and slow the browser
BLUE, ORANGE, GREY, RED = "#1f77b4", "#ff7f0e", "#999999", "#d62728"


def _set_range(figure, scale, lo, hi):
    """Set a scale's range and give its axis round tick values (bqplot would tick the raw limits)."""
    scale.min, scale.max = float(lo), float(hi)
    ticks = MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
    ticks = ticks[(ticks >= lo - 1e-12 * (hi - lo)) & (ticks <= hi + 1e-12 * (hi - lo))]
    ticks[np.abs(ticks) < 1e-12 * (hi - lo)] = 0.0  # an exact zero, not 2e-16
    for axis in figure.axes:
        if axis.scale is scale:
            axis.tick_values = ticks


def _figure(marks, x_scale, y_scale, x_label, y_label, title, width="370px"):
    axes = [bq.Axis(scale=x_scale, label=x_label, side="bottom", num_ticks=5, tick_format=".3~g"),
            bq.Axis(scale=y_scale, label=y_label, side="left", num_ticks=5, tick_format=".3~g",
                    label_offset="36px")]
    return bq.Figure(marks=marks, axes=axes, title=title, animation_duration=0,
                     fig_margin={"top": 36, "bottom": 44, "left": 56, "right": 12},
                     layout=ipw.Layout(width=width, height="330px"))


class PendulumExplorer(ipw.VBox):
    """The explorer widget; see :func:`pendulum_explorer`.  ``run`` holds the current simulation."""

    def __init__(self, amplitude_deg: float = 90.0, l: float = 1.0, rtol: float = 1e-4, method: str = "RK45",
                 g: float = 9.81, m: float = 0.3):
        length = PENDULUM.parameter("l")
        self.g, self.m = PENDULUM.parameter("g").check(g), PENDULUM.parameter("m").check(m)
        if method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {method!r}")
        style = {"description_width": "130px"}
        wide = ipw.Layout(width="420px")
        self.amplitude = ipw.FloatSlider(
            value=float(np.clip(amplitude_deg, 0.0, 180.0)), min=0.0, max=180.0, step=1.0,
            description="amplitude θ₀ (deg)", style=style, layout=wide, readout_format=".0f")
        self.length = ipw.FloatSlider(value=length.check(l), min=length.low, max=length.high, step=0.05,
                                      description="string length l (m)", style=style, layout=wide)
        # Tight tolerances with a low-order method take a second or more: solve on release, not per pixel.
        self.rtol = ipw.FloatLogSlider(value=rtol, base=10, min=-10, max=-2, step=0.5,
                                       description="solver rtol", style=style, layout=wide,
                                       readout_format=".0e", continuous_update=False)
        self.method = ipw.Dropdown(options=METHODS, value=method, description="solver method", style=style,
                                   layout=ipw.Layout(width="300px"))
        self.play = ipw.Play(value=0, min=0, max=N_FRAMES - 1, step=1, interval=40, repeat=True,
                             description="play")
        self.frame = ipw.IntSlider(value=0, min=0, max=N_FRAMES - 1, description="frame", style=style,
                                   layout=wide)
        ipw.jslink((self.play, "value"), (self.frame, "value"))
        self.frame_readout = ipw.HTML()
        self.readout = ipw.HTML()
        self.readout.add_class("dc-pendulum-readout")
        self.frame_readout.add_class("dc-pendulum-frame")
        self.message = MessageLine()

        # Bob: rod, bob, and the pivot; equal scales keep the circle round.
        self._bx, self._by = bq.LinearScale(min=-1.2, max=1.2), bq.LinearScale(min=-1.2, max=1.2)
        bs = {"x": self._bx, "y": self._by}
        self._rod = bq.Lines(x=[0.0, 0.0], y=[0.0, -1.0], scales=bs, colors=["#444444"], stroke_width=2)
        self._trace = bq.Lines(x=[0.0], y=[0.0], scales=bs, colors=[GREY], line_style="dashed")
        self._bob = bq.Scatter(x=[0.0], y=[-1.0], scales=bs, colors=[BLUE], default_size=220)
        pivot = bq.Scatter(x=[0.0], y=[0.0], scales=bs, colors=["black"], default_size=30, marker="square")
        self.bob_figure = _figure([self._trace, self._rod, pivot, self._bob], self._bx, self._by,
                                  "x (m)", "y (m)", "swinging bob", width="340px")
        self.bob_figure.min_aspect_ratio = self.bob_figure.max_aspect_ratio = 1.0

        # Phase portrait: separatrix (both branches), the orbit, the current state.
        self._px, self._py = bq.LinearScale(), bq.LinearScale()
        ps = {"x": self._px, "y": self._py}
        self._sep = bq.Lines(x=[[0.0], [0.0]], y=[[0.0], [0.0]], scales=ps, colors=[GREY, GREY],
                             line_style="dashed", labels=["separatrix", ""], display_legend=False)
        self._orbit = bq.Lines(x=[0.0], y=[0.0], scales=ps, colors=[BLUE], stroke_width=2)
        self._state = bq.Scatter(x=[0.0], y=[0.0], scales=ps, colors=[RED], default_size=60)
        self.phase_figure = _figure([self._sep, self._orbit, self._state], self._px, self._py,
                                    "θ (rad)", "dθ/dt (rad/s)", "phase portrait (dashed: separatrix)")

        # Time series: simulated theta, the small-angle solution, solver steps, a time cursor.
        self._tx, self._ty = bq.LinearScale(), bq.LinearScale()
        ts = {"x": self._tx, "y": self._ty}
        self._small = bq.Lines(x=[0.0], y=[0.0], scales=ts, colors=[ORANGE], line_style="dashed")
        self._theta = bq.Lines(x=[0.0], y=[0.0], scales=ts, colors=[BLUE], stroke_width=2)
        self._steps = bq.Scatter(x=[0.0], y=[0.0], scales=ts, colors=[BLUE], default_size=10, opacities=[0.6])
        self._cursor = bq.Lines(x=[0.0, 0.0], y=[-1.0, 1.0], scales=ts, colors=[RED], stroke_width=1)
        self.time_figure = _figure([self._small, self._theta, self._steps, self._cursor], self._tx, self._ty,
                                   "t (s)", "θ (rad)", "θ(t); dashed: small angle; dots: steps")

        self.run: PendulumRun | None = None
        self._recompute = Throttle(self._simulate, interval=0.1)
        for w in (self.amplitude, self.length, self.rtol, self.method):
            w.observe(lambda change: self._recompute(), names="value")
        self.frame.observe(lambda change: self._show_frame(), names="value")

        controls = flow_row([ipw.VBox([self.amplitude, self.length]), ipw.VBox([self.rtol, self.method])])
        animation = flow_row([self.play, self.frame, self.frame_readout])
        figures = flow_row([self.bob_figure, self.phase_figure, self.time_figure])
        super().__init__([controls, animation, figures, self.readout, self.message])
        self.add_class("dc-pendulum-explorer")
        self.lookahead = attach(self)
        self._simulate()

    def update(self) -> None:
        """Recompute now with the current control values (skipping the throttle)."""
        self._recompute.flush()
        self._simulate()

    def _simulate(self) -> None:
        try:
            run = simulate_pendulum(math.radians(self.amplitude.value), g=self.g, l=self.length.value,
                                    m=self.m, rtol=self.rtol.value, method=self.method.value,
                                    n_frames=N_FRAMES)
        except (ValueError, RuntimeError) as exc:
            self.message.show(str(exc), "error")
            return
        self.run = run
        l, g = run.l, run.g
        for scale in (self._bx, self._by):
            _set_range(self.bob_figure, scale, -1.2 * l, 1.2 * l)
        th_sep, w_sep = separatrix(g, l)
        w_max = 2.0 * math.sqrt(g / l)
        x_half = max(1.1 * math.pi, 1.05 * float(np.max(np.abs(run.theta))))
        y_half = 1.15 * max(w_max, float(np.max(np.abs(run.thetadot))))
        with self._sep.hold_sync():
            self._sep.x, self._sep.y = [th_sep, th_sep], [w_sep, -w_sep]
        with self._orbit.hold_sync():
            self._orbit.x, self._orbit.y = run.theta, run.thetadot
        _set_range(self.phase_figure, self._px, -x_half, x_half)
        _set_range(self.phase_figure, self._py, -y_half, y_half)

        amp = max(float(np.max(np.abs(run.theta))), 0.05)
        with self._theta.hold_sync():
            self._theta.x, self._theta.y = run.t, run.theta
        with self._small.hold_sync():
            self._small.x, self._small.y = run.t, run.small_angle_theta
        keep = run.step_t.size <= MAX_STEP_MARKERS
        with self._steps.hold_sync():
            self._steps.x = run.step_t if keep else run.step_t[:1]
            self._steps.y = run.step_theta if keep else run.step_theta[:1]
            self._steps.visible = keep
        _set_range(self.time_figure, self._tx, 0.0, float(run.t[-1]))
        _set_range(self.time_figure, self._ty, -1.15 * amp, 1.15 * amp)
        with self._trace.hold_sync():
            self._trace.x, self._trace.y = run.bob

        err = run.period - run.period_exact
        rows = [
            ["simulated (events on dθ/dt)", f"{fmt(run.period, 7)} s",
             f"error {fmt(err, 2)} s" if math.isfinite(err) else ""],
            ["exact, 4 &radic;(l/g) K(sin<sup>2</sup>(θ<sub>0</sub>/2))", f"{fmt(run.period_exact, 7)} s",
             f"{fmt(run.period_exact / run.period_small, 4)} &times; small-angle"],
            ["small-angle, 2&pi; &radic;(l/g)", f"{fmt(run.period_small, 7)} s", ""],
        ]
        steps = f"{run.step_t.size - 1} steps" + ("" if keep else " (too many to mark)")
        self.readout.value = (
            readout_table(["period", "value", ""], rows, "dc-period-table")
            + f"<div style='font-size:13px'>{run.method}, rtol {run.rtol:.0e}: {steps}, {run.nfev} "
              f"right-hand-side evaluations; energy drift max|E &minus; E<sub>0</sub>|/(m g l) = "
              f"{fmt(run.energy_drift, 2)}</div>")
        self.message.show(run.message)
        self._show_frame()

    def _show_frame(self) -> None:
        run = self.run
        if run is None:
            return
        k = min(self.frame.value, run.t.size - 1)
        x, y = run.bob
        with self._rod.hold_sync():
            self._rod.x, self._rod.y = [0.0, x[k]], [0.0, y[k]]
        with self._bob.hold_sync():
            self._bob.x, self._bob.y = [x[k]], [y[k]]
        with self._state.hold_sync():
            self._state.x, self._state.y = [run.theta[k]], [run.thetadot[k]]
        with self._cursor.hold_sync():
            self._cursor.x, self._cursor.y = [run.t[k], run.t[k]], [self._ty.min, self._ty.max]
        self.frame_readout.value = (
            f"<span style='font-size:13px'>t = {run.t[k]:.2f} s, θ = {fmt(run.theta[k], 3)} rad, "
            f"dθ/dt = {fmt(run.thetadot[k], 3)} rad/s, string tension {fmt(run.tension[k], 3)} N</span>")


def pendulum_explorer(amplitude_deg: float = 90.0, l: float = 1.0, rtol: float = 1e-4, method: str = "RK45",
                      g: float = 9.81, m: float = 0.3) -> PendulumExplorer:
    """The pendulum explorer of chapter 00: release angle, solver, tolerance, phase portrait, animation.

    Parameters
    ----------
    amplitude_deg : float
        Release angle from the downward vertical, degrees, 0 to 180 (released from rest).
    l : float
        String length, m.
    rtol : float
        Relative tolerance of the solver, 1e-10 to 1e-2.
    method : str
        ``solve_ivp`` method: one of ``RK45`` (ode45), ``DOP853``, ``RK23``, ``LSODA``, ``Radau``, ``BDF``.
    g : float
        Gravitational acceleration, m/s^2.
    m : float
        Bob mass, kg (only the string tension depends on it).

    Returns
    -------
    PendulumExplorer
        An ipywidgets ``VBox``; display it (end a cell with it).
    """
    return PendulumExplorer(amplitude_deg=amplitude_deg, l=l, rtol=rtol, method=method, g=g, m=m)
