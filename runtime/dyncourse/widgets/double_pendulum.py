"""The double pendulum animator (chapter 00-simulation, the guide's 5.3 animation): two bobs, trails, chaos.

The student sets the two release angles, the second mass and the second rod's length, and sees

* the two rods and bobs animated by a Play button linked to a frame slider, each bob drawing a fading
  trail of its last second or so,
* a twin run started ``1e-9`` rad away in the first angle, drawn faintly, and the separation of the two
  runs against time on a logarithmic axis: a straight rising line is exponential growth, the mark of chaos.

View technology: **bqplot**, like the pendulum explorer: each animation frame moves a handful of marks
and only those numbers travel to the browser.  The physics is in :mod:`dyncourse.widgets.double_pendulum_model`,
which integrates the bobs in Cartesian coordinates with the rod tensions as unknowns (not the angle
equations the exercise asks for); this module only lays out and updates marks.
"""

from __future__ import annotations

import math

import bqplot as bq
import ipywidgets as ipw
import numpy as np

from ._controls import MessageLine, Throttle, flow_row
from ._drawing import fmt
from .double_pendulum_model import DoublePendulumRun, separation, simulate_double_pendulum

__all__ = ["DoublePendulumAnimator", "double_pendulum_animator"]

N_FRAMES = 501
T_END = 20.0
TRAIL_FRAMES = 30  # about 1.2 s of path behind each bob
OFFSET = 1e-9  # rad, the twin run's head start in theta1
BLUE, ORANGE, GREY = "#1f77b4", "#ff7f0e", "#bbbbbb"


class DoublePendulumAnimator(ipw.VBox):
    """The animator widget; see :func:`double_pendulum_animator`.  ``run`` and ``twin`` hold the motions."""

    def __init__(self, theta1_deg: float = 120.0, theta2_deg: float = 120.0, m2: float = 1.0, l2: float = 1.0,
                 m1: float = 1.0, l1: float = 1.0, g: float = 9.81):
        style = {"description_width": "150px"}
        wide = ipw.Layout(width="400px")

        def slider(description, value, low, high, step):
            return ipw.FloatSlider(value=float(np.clip(value, low, high)), min=low, max=high, step=step,
                                   description=description, style=style, layout=wide, continuous_update=False)

        self.m1, self.l1, self.g = m1, l1, g
        self.theta1 = slider("θ₁ at release (deg)", theta1_deg, -180.0, 180.0, 1.0)
        self.theta2 = slider("θ₂ at release (deg)", theta2_deg, -180.0, 180.0, 1.0)
        self.mass2 = slider("second mass m₂ (kg)", m2, 0.1, 5.0, 0.1)
        self.length2 = slider("second rod l₂ (m)", l2, 0.2, 2.0, 0.05)
        self.play = ipw.Play(value=0, min=0, max=N_FRAMES - 1, step=1, interval=40, repeat=True,
                             description="play")
        self.frame = ipw.IntSlider(value=0, min=0, max=N_FRAMES - 1, description="frame", style=style,
                                   layout=wide)
        ipw.jslink((self.play, "value"), (self.frame, "value"))
        self.frame_readout = ipw.HTML()
        self.readout = ipw.HTML()
        self.readout.add_class("dc-double-readout")
        self.frame_readout.add_class("dc-double-frame")
        self.message = MessageLine()

        self._bx, self._by = bq.LinearScale(), bq.LinearScale()
        bs = {"x": self._bx, "y": self._by}
        self._twin_rods = bq.Lines(x=[0.0], y=[0.0], scales=bs, colors=[GREY], stroke_width=2)
        self._trail1 = bq.Lines(x=[0.0], y=[0.0], scales=bs, colors=[BLUE], opacities=[0.4])
        self._trail2 = bq.Lines(x=[0.0], y=[0.0], scales=bs, colors=[ORANGE], opacities=[0.6])
        self._rods = bq.Lines(x=[0.0], y=[0.0], scales=bs, colors=["#333333"], stroke_width=3)
        self._bobs = bq.Scatter(x=[0.0, 0.0], y=[0.0, 0.0], scales=bs, colors=[BLUE, ORANGE], default_size=200)
        pivot = bq.Scatter(x=[0.0], y=[0.0], scales=bs, colors=["black"], default_size=30, marker="square")
        axes = [bq.Axis(scale=self._bx, label="x (m)"), bq.Axis(scale=self._by, label="y (m)", side="left")]
        self.bob_figure = bq.Figure(marks=[self._twin_rods, self._trail1, self._trail2, self._rods, pivot,
                                           self._bobs], axes=axes, title="two bobs (grey: the twin run)",
                                    animation_duration=0, min_aspect_ratio=1.0, max_aspect_ratio=1.0,
                                    layout=ipw.Layout(width="380px", height="380px"))

        self._sx, self._sy = bq.LinearScale(min=0.0, max=T_END), bq.LogScale(min=1e-10, max=10.0)
        ss = {"x": self._sx, "y": self._sy}
        self._sep = bq.Lines(x=[0.0], y=[1.0], scales=ss, colors=[BLUE], stroke_width=2)
        self._cursor = bq.Lines(x=[0.0, 0.0], y=[1e-10, 10.0], scales=ss, colors=["#d62728"], stroke_width=1)
        s_axes = [bq.Axis(scale=self._sx, label="t (s)"),
                  bq.Axis(scale=self._sy, label="separation (rad)", side="left", tick_format=".0e")]
        self.separation_figure = bq.Figure(marks=[self._sep, self._cursor], axes=s_axes,
                                           title=f"twin runs {OFFSET:.0e} rad apart at t = 0",
                                           animation_duration=0, layout=ipw.Layout(width="440px", height="380px"))

        self.run: DoublePendulumRun | None = None
        self.twin: DoublePendulumRun | None = None
        self.separation: np.ndarray | None = None
        self._recompute = Throttle(self._simulate, interval=0.1)
        for w in (self.theta1, self.theta2, self.mass2, self.length2):
            w.observe(lambda change: self._recompute(), names="value")
        self.frame.observe(lambda change: self._show_frame(), names="value")

        controls = flow_row([ipw.VBox([self.theta1, self.theta2]), ipw.VBox([self.mass2, self.length2])])
        animation = flow_row([self.play, self.frame, self.frame_readout])
        super().__init__([controls, animation, flow_row([self.bob_figure, self.separation_figure]),
                          self.readout, self.message])
        self.add_class("dc-double-pendulum")
        self._simulate()

    def update(self) -> None:
        """Recompute now with the current control values (skipping the throttle)."""
        self._recompute.flush()
        self._simulate()

    def _simulate(self) -> None:
        kw = {"m1": self.m1, "m2": self.mass2.value, "l1": self.l1, "l2": self.length2.value, "g": self.g,
              "t_end": T_END, "n_frames": N_FRAMES}
        th1, th2 = math.radians(self.theta1.value), math.radians(self.theta2.value)
        try:
            run = simulate_double_pendulum(th1, th2, **kw)
            twin = simulate_double_pendulum(th1 + OFFSET, th2, **kw)
        except (ValueError, RuntimeError) as exc:
            self.message.show(str(exc), "error")
            return
        self.run, self.twin = run, twin
        self.separation = np.maximum(separation(run, twin), 1e-12)  # a log axis cannot show 0
        reach = 1.1 * (self.l1 + self.length2.value)
        self._bx.min, self._bx.max = -reach, reach
        self._by.min, self._by.max = -reach, reach
        with self._sep.hold_sync():
            self._sep.x, self._sep.y = run.t, self.separation
        grown = self.separation > 1e-2
        when = f"{run.t[np.argmax(grown)]:.1f} s" if grown.any() else f"not within {T_END:g} s"
        self.readout.value = (
            f"<div style='font-size:13px'>separation reaches 0.01 rad after {when}; energy drift "
            f"{fmt(run.energy_drift, 2)} of (m₁ + m₂) g (l₁ + l₂); rod lengths held to "
            f"{fmt(run.length_error, 2)}; {run.nfev} right-hand-side evaluations</div>")
        self.message.clear()
        self._show_frame()

    def _show_frame(self) -> None:
        run, twin = self.run, self.twin
        if run is None:
            return
        k = min(self.frame.value, run.t.size - 1)
        with self._rods.hold_sync():
            self._rods.x, self._rods.y = [0.0, run.x1[k], run.x2[k]], [0.0, run.y1[k], run.y2[k]]
        with self._twin_rods.hold_sync():
            self._twin_rods.x, self._twin_rods.y = [0.0, twin.x1[k], twin.x2[k]], [0.0, twin.y1[k], twin.y2[k]]
        with self._bobs.hold_sync():
            self._bobs.x, self._bobs.y = [run.x1[k], run.x2[k]], [run.y1[k], run.y2[k]]
        lo = max(0, k - TRAIL_FRAMES + 1)
        with self._trail1.hold_sync():
            self._trail1.x, self._trail1.y = run.x1[lo:k + 1], run.y1[lo:k + 1]
        with self._trail2.hold_sync():
            self._trail2.x, self._trail2.y = run.trail(k, TRAIL_FRAMES)
        with self._cursor.hold_sync():
            self._cursor.x = [run.t[k], run.t[k]]
        self.frame_readout.value = (
            f"<span style='font-size:13px'>t = {run.t[k]:.2f} s, θ₁ = {fmt(run.theta1[k], 3)} rad, "
            f"θ₂ = {fmt(run.theta2[k], 3)} rad, separation {self.separation[k]:.1e} rad</span>")


def double_pendulum_animator(theta1_deg: float = 120.0, theta2_deg: float = 120.0, m2: float = 1.0,
                             l2: float = 1.0, m1: float = 1.0, l1: float = 1.0,
                             g: float = 9.81) -> DoublePendulumAnimator:
    """The double pendulum animator of chapter 00: two bobs with trails, and the chaos of twin starts.

    Parameters
    ----------
    theta1_deg, theta2_deg : float
        Release angles of the two rods from the downward vertical, degrees (released from rest).
    m2, l2 : float
        Second mass (kg, 0.1 to 5) and second rod length (m, 0.2 to 2); sliders.
    m1, l1, g : float
        First mass (kg), first rod length (m), gravity (m/s^2); fixed.

    Returns
    -------
    DoublePendulumAnimator
        An ipywidgets ``VBox``; display it (end a cell with it).
    """
    return DoublePendulumAnimator(theta1_deg=theta1_deg, theta2_deg=theta2_deg, m2=m2, l2=l2, m1=m1, l1=l1, g=g)
