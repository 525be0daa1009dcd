"""The projectile explorer (chapter 03-momentum): launch angle and speed, drag on/off, range and energy.

The student sets the launch (angle, speed, height) and the ball (mass, drag coefficient) and sees the
trajectory with drag next to the drag-free parabola, the ranges, and where the energy goes: kinetic,
potential, their total, and the work done against drag, whose sum with the total stays at the launch
energy.  The guide's baseball (0.145 kg, Cd 0.3, 45 m/s at 35 degrees from 1 m) is the default.

View technology: **ipympl**.  Nothing here animates; each control change redraws two static plots,
and Matplotlib gives the same look (legends, labels with units) as the chapter's own figures.  The
lines are created once and updated with ``set_data``, and a slider step repaints only them over a saved
copy of the axes and ticks (:class:`dyncourse.widgets._drawing.Blitter`), the legends on top.  The axis limits
move in round steps and only when the curves outgrow them or shrink to less than half of them, so
most steps keep the background; the others render the whole figure at once.  Slider streams are
throttled.  The numbers come from :mod:`dyncourse.widgets.projectile_model`.
"""

from __future__ import annotations

import math

import ipywidgets as ipw
import numpy as np

from dyncourse.systems import PROJECTILE

from ._controls import MessageLine, Throttle, flow_row
from ._drawing import Blitter, fmt, ipympl_figure, readout_table
from .lookahead import attach
from .projectile_model import ProjectileScene, projectile_scene

__all__ = ["ProjectileExplorer", "projectile_explorer"]

_ROUND_STEPS = (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def _round_up(x: float) -> float:
    """The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten that is >= ``x`` > 0."""
    decade = 10.0 ** math.floor(math.log10(x))
    return next(m * decade for m in _ROUND_STEPS if m * decade >= x * (1.0 - 1e-12))


def _keep_or_grow(current: float | None, needed: float) -> float:
    """An axis end for data reaching ``needed`` > 0: ``current`` while it holds the data and is less than
    twice what it needs, else ``needed`` rounded up (so small slider steps do not move the axes)."""
    if current is not None and needed <= current < 2.0 * needed:
        return current
    return _round_up(needed)


class ProjectileExplorer(ipw.VBox):
    """The explorer widget; see :func:`projectile_explorer`.  ``scene`` holds the current flights."""

    def __init__(self, angle_deg: float = 35.0, v0: float = 45.0, y0: float = 1.0, drag: bool = True,
                 m: float = 0.145, Cd: float = 0.3, rho: float = 1.3, A: float = 4.2e-3, g: float = 9.81):
        self.fixed = {"rho": PROJECTILE.parameter("rho").check(rho), "A": PROJECTILE.parameter("A").check(A),
                      "g": PROJECTILE.parameter("g").check(g)}
        style = {"description_width": "140px"}
        wide = ipw.Layout(width="400px")
        mass, cd = PROJECTILE.parameter("m"), PROJECTILE.parameter("Cd")
        self.drag = ipw.Checkbox(value=bool(drag), description="air drag on", indent=False)
        self.angle = ipw.FloatSlider(value=float(np.clip(angle_deg, 0.0, 90.0)), min=0.0, max=90.0, step=1.0,
                                     description="launch angle (deg)", style=style, layout=wide,
                                     readout_format=".0f")
        self.speed = ipw.FloatSlider(value=float(np.clip(v0, 0.0, 100.0)), min=0.0, max=100.0, step=0.5,
                                     description="launch speed (m/s)", style=style, layout=wide)
        self.height = ipw.FloatSlider(value=float(np.clip(y0, 0.0, 50.0)), min=0.0, max=50.0, step=0.5,
                                      description="launch height (m)", style=style, layout=wide)
        self.mass = ipw.FloatLogSlider(value=mass.check(m), base=10, min=math.log10(mass.low),
                                       max=math.log10(mass.high), step=0.05, description="mass m (kg)",
                                       style=style, layout=wide, readout_format=".3g")
        self.cd = ipw.FloatSlider(value=cd.check(Cd), min=cd.low, max=cd.high, step=0.01,
                                  description="drag coeff. Cd", style=style, layout=wide)
        self.readout = ipw.HTML()
        self.readout.add_class("dc-projectile-readout")
        self.message = MessageLine()

        # One panel above the other: 560 px wide fits a notebook beside the file browser on a 1024 px screen.
        self.figure = fig = ipympl_figure((5.6, 6.4), layout="constrained")
        self.ax_path, self.ax_energy = fig.subplots(2, 1)
        ax = self.ax_path
        (self._vac_line,) = ax.plot([], [], "--", color="0.45", lw=1.5, label="no drag")
        (self._drag_line,) = ax.plot([], [], "-", color="C0", lw=2, label="with drag")
        (self._landings,) = ax.plot([], [], "v", color="C3", ms=7, label="landing")
        ax.axhline(0.0, color="0.2", lw=0.8)
        ax.set(xlabel="x (m)", ylabel="y (m)", title="trajectory")
        path_legend = ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
        ax = self.ax_energy
        (self._ke,) = ax.plot([], [], color="C1", label="kinetic")
        (self._pe,) = ax.plot([], [], color="C2", label="potential")
        (self._te,) = ax.plot([], [], color="C0", lw=2, label="total (mechanical)")
        (self._w,) = ax.plot([], [], color="C3", label="dissipated by drag")
        (self._balance,) = ax.plot([], [], ":", color="k", label="total + dissipated")
        ax.set(xlabel="t (s)", ylabel="energy (J)", title="energy")
        energy_legend = ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
        # A slider step moves only the curves; the axes and ticks are copied back (see Blitter).  The
        # legends are painted with the curves, after them (higher zorder), so that they stay on top.
        self._blit = Blitter(fig, [self._vac_line, self._drag_line, self._landings, self._ke, self._pe,
                                   self._te, self._w, self._balance, path_legend, energy_legend])
        self._ends: dict[str, float | None] = {"x": None, "y": None, "t": None, "e": None}

        self.scene: ProjectileScene | None = None
        self._recompute = Throttle(self._fly, interval=0.1)
        for w in (self.drag, self.angle, self.speed, self.height, self.mass, self.cd):
            w.observe(lambda change: self._recompute(), names="value")

        controls = flow_row([ipw.VBox([self.drag, self.angle, self.speed]),
                             ipw.VBox([self.height, self.mass, self.cd])])
        super().__init__([controls, fig.canvas, self.readout, self.message])
        self.add_class("dc-projectile-explorer")
        self._fly()
        self.lookahead = attach(self, figures=[self.figure])

    def update(self) -> None:
        """Recompute now with the current control values (skipping the throttle)."""
        self._recompute.flush()
        self._fly()

    def _fly(self) -> None:
        params = self.fixed | {"m": self.mass.value, "Cd": self.cd.value}
        try:
            scene = projectile_scene(self.speed.value, math.radians(self.angle.value), self.height.value,
                                     drag=self.drag.value, **params)
        except (ValueError, RuntimeError) as exc:
            self.message.show(str(exc), "error")
            return
        self.scene = scene
        vac, drg = scene.vacuum, scene.drag
        empty = np.array([])
        self._vac_line.set_data((vac.x, vac.y) if vac else (empty, empty))
        self._drag_line.set_data((drg.x, drg.y) if drg else (empty, empty))
        lands = [f for f in (vac, drg) if f is not None]
        self._landings.set_data([f.range for f in lands], [0.0] * len(lands))
        x_max = max([f.range for f in lands] + [1.0])
        y_max = max([f.apex for f in lands] + [scene.y0, 1.0])
        ends = dict(self._ends)
        ends["x"] = _keep_or_grow(ends["x"], 1.05 * x_max)
        ends["y"] = _keep_or_grow(ends["y"], 1.12 * y_max)
        title = self.ax_energy.get_title()

        shown = scene.shown
        if shown is not None:
            self._ke.set_data(shown.t, shown.kinetic)
            self._pe.set_data(shown.t, shown.potential)
            self._te.set_data(shown.t, shown.total)
            self._w.set_data(shown.t, shown.dissipated)
            self._balance.set_data(shown.t, shown.total + shown.dissipated)
            e0 = float(shown.total[0])
            ends["t"] = _keep_or_grow(ends["t"], max(shown.flight_time, 1e-3))
            ends["e"] = _keep_or_grow(ends["e"], 1.12 * max(e0, 1e-9))
            title = "energy, " + ("with drag" if shown.drag else "no drag")
        else:
            for line in (self._ke, self._pe, self._te, self._w, self._balance):
                line.set_data(empty, empty)
        if ends != self._ends or title != self.ax_energy.get_title():  # the background changes
            self._ends = ends
            self.ax_path.set_xlim(-0.03 * ends["x"], ends["x"])
            self.ax_path.set_ylim(-0.05 / 1.12 * ends["y"], ends["y"])
            if ends["t"] is not None:
                self.ax_energy.set_xlim(0.0, ends["t"])
                self.ax_energy.set_ylim(-0.04 / 1.12 * ends["e"], ends["e"])
            self.ax_energy.set_title(title)
            self._blit.redraw(now=True)
        else:
            self._blit.update()

        rows = []
        for label, f in (("with drag", drg), ("no drag", vac)):
            if f is None:
                why = "drag switched off" if label == "with drag" and vac is not None else "no flight"
                rows.append([label, why, "", "", "", ""])
                continue
            landing_speed = math.hypot(f.vx[-1], f.vy[-1])
            rows.append([label, f"{fmt(f.range, 5)} m", f"{fmt(f.flight_time, 4)} s", f"{fmt(f.apex, 4)} m",
                         f"{fmt(landing_speed, 4)} m/s", f"{fmt(f.dissipated[-1], 4)} J"])
        q = scene.params
        e_launch = q["m"] * (0.5 * scene.v0**2 + q["g"] * scene.y0)
        self.readout.value = (
            readout_table(["flight", "range", "time of flight", "apex height", "landing speed",
                           "work against drag"], rows, "dc-range-table")
            + f"<div style='font-size:13px'>launch energy {fmt(e_launch, 4)} J; terminal speed "
              f"&radic;(2 m g / (&rho; C<sub>d</sub> A)) = {fmt(scene.terminal_speed, 4)} m/s</div>")
        self.message.show(scene.message)


def projectile_explorer(angle_deg: float = 35.0, v0: float = 45.0, y0: float = 1.0, drag: bool = True,
                        m: float = 0.145, Cd: float = 0.3, rho: float = 1.3, A: float = 4.2e-3,
                        g: float = 9.81) -> ProjectileExplorer:
    """The projectile explorer of chapter 03: drag on/off, launch angle and speed, range, energy.

    Parameters
    ----------
    angle_deg : float
        Launch angle above the horizontal, degrees (0 to 90).
    v0 : float
        Launch speed, m/s (0 to 100).
    y0 : float
        Launch height, m (0 to 50).
    drag : bool
        Start with air drag switched on.
    m, Cd : float
        Mass (kg) and drag coefficient of the ball.
    rho, A, g : float
        Air density (kg/m^3), frontal area (m^2) and gravity (m/s^2); fixed while exploring.

    Returns
    -------
    ProjectileExplorer
        An ipywidgets ``VBox``; display it (end a cell with it).
    """
    return ProjectileExplorer(angle_deg=angle_deg, v0=v0, y0=y0, drag=drag, m=m, Cd=Cd, rho=rho, A=A, g=g)
