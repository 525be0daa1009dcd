"""The rotating-frame explorer (chapter 04-rotating-frames): the parts of the absolute acceleration.

Two scenes, switched with the buttons at the top:

* **rotating table** -- a mass on a concentric track of a turning table (the guide's 6.3).  Sliders
  set the table's rate and angular acceleration, the track radius, the mass's speed relative to the
  table and its place on the track.  The top view draws the relative, Coriolis, centripetal and Euler
  parts of the acceleration and their sum as arrows at the mass; the table lists them in radial and
  tangential components with the force the track must supply.
* **bead on a spinning hoop** -- sliders set the spin rate, the hoop radius and the bead's angle and
  rate along the hoop.  A 3-D view draws the parts at the bead (the Coriolis part sticks out of the
  hoop's plane), and a second plot shows the equilibrium angle against the spin rate, with the
  critical speed sqrt(g/R) where the bottom stops being stable.

View technology: **ipympl**.  The hoop needs a 3-D view (bqplot has none) and one technology for both
scenes keeps the widget light; the arrows are quivers and 3-D lines made once and moved in place,
slider streams are throttled, and a slider step repaints only the moving artists over a saved copy of
the rest (:class:`dyncourse.widgets._drawing.Blitter`): the text of ticks, titles and legends, most of a full
render, is drawn again only when the track or hoop radius changes the background.  The numbers come from
:mod:`dyncourse.widgets.rotating_frame_model`.
"""

from __future__ import annotations

import math

import ipywidgets as ipw
import numpy as np
from matplotlib.patches import Circle

from dyncourse.systems import HOOP

from ._controls import MessageLine, Throttle, flow_row
from ._drawing import Blitter, fmt, ipympl_figure, readout_table
from .lookahead import attach
from .rotating_frame_model import (
    PART_NAMES,
    HoopSnapshot,
    TableSnapshot,
    critical_speed,
    equilibrium_curve,
    hoop_snapshot,
    table_snapshot,
)

__all__ = ["RotatingFrameExplorer", "rotating_frame_explorer"]

PART_COLORS = {"relative": "#2ca02c", "Coriolis": "#d62728", "centripetal": "#1f77b4", "Euler": "#ff7f0e",
               "total": "black"}
FORMULAS = {"relative": "a<sub>rel</sub>", "Coriolis": "2 &omega; &times; v<sub>rel</sub>",
            "centripetal": "&omega; &times; (&omega; &times; r)", "Euler": "&alpha; &times; r",
            "total": "a (absolute)"}
ARROW_LENGTH = 0.8  # fraction of the hoop radius drawn for the longest arrow
TABLE_ARROW = 0.95  # the same for the track radius
TINY = 1e-12
SCENES = ("rotating table", "bead on hoop")


def _slider(description, value, low, high, step, fmt_=".2f"):
    return ipw.FloatSlider(value=float(np.clip(value, low, high)), min=low, max=high, step=step,
                           description=description, readout_format=fmt_,
                           style={"description_width": "170px"}, layout=ipw.Layout(width="430px"))


class RotatingFrameExplorer(ipw.VBox):
    """The explorer widget; see :func:`rotating_frame_explorer`.  ``table`` and ``hoop`` hold the models."""

    def __init__(self, scene: str = "rotating table", Omega: float = 1.0, alpha: float = 0.3, r: float = 1.0,
                 v: float = 0.5, beta_deg: float = 30.0, m: float = 1.0, hoop_Omega: float = 6.0,
                 R: float = 0.5, theta_deg: float = 40.0, thetadot: float = 1.0, g: float = 9.81):
        if scene not in SCENES:
            raise ValueError(f"scene must be one of {SCENES}, got {scene!r}")
        self.m = float(m)
        self.g = HOOP.parameter("g").check(g)
        self.scene = ipw.ToggleButtons(options=list(SCENES), value=scene, style={"button_width": "130px"})

        # --- rotating table -------------------------------------------------------------------
        self.Omega = _slider("table rate Ω (rad/s)", Omega, -3.0, 3.0, 0.1)
        self.alpha = _slider("table accel. α (rad/s²)", alpha, -2.0, 2.0, 0.1)
        self.r = _slider("track radius r (m)", r, 0.2, 1.5, 0.05)
        self.v = _slider("relative speed v (m/s)", v, -2.0, 2.0, 0.05)
        self.beta = _slider("place on track β (deg)", beta_deg, -180.0, 180.0, 1.0, ".0f")
        self.table_readout = ipw.HTML()
        self.table_readout.add_class("dc-table-readout")
        self.table_figure = fig = ipympl_figure((5.0, 5.0), layout="constrained")
        ax = self.table_ax = fig.add_subplot()
        ax.set_aspect("equal")
        ax.set(xlim=(-2.1, 2.1), ylim=(-2.1, 2.1), xlabel="x (m)", ylabel="y (m)",
               title="top view; arrows: parts of a at the mass")
        self._disk = Circle((0, 0), 1.6, color="#f2e6d0", zorder=0)
        ax.add_patch(self._disk)
        self._track = Circle((0, 0), 1.0, fill=False, color="0.4", lw=1.5, ls="--")
        ax.add_patch(self._track)
        ax.plot([0, 1.6], [0, 0], color="#b08d57", lw=1)  # a line painted on the table (its b1 axis now)
        (self._mass,) = ax.plot([], [], "o", color="k", ms=7, zorder=5)
        (self._omega_arc,) = ax.plot([], [], color="#8c564b", lw=1.5, marker="o", ms=3, markevery=[-1])
        self._omega_label = ax.text(0.0, 0.42, "Ω", color="#8c564b", ha="center", fontsize=10)
        names = (*PART_NAMES, "total")
        # The total underneath, wide and pale; the four parts on top of it, side by side.
        self._total_quiver = ax.quiver([0.0], [0.0], [0.0], [0.0], angles="xy", scale_units="xy", scale=1.0,
                                       width=0.03, color="black", alpha=0.35, zorder=3)
        self._quiver = ax.quiver(np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4), angles="xy",
                                 scale_units="xy", scale=1.0, width=0.011,
                                 color=[PART_COLORS[n] for n in PART_NAMES], zorder=4)
        for n in names:
            ax.plot([], [], color=PART_COLORS[n], lw=3, label=n if n != "total" else "total (pale)",
                    alpha=0.35 if n == "total" else 1.0)
        ax.legend(loc="lower left", fontsize=8, ncol=2)
        self._table_caption = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize=8)
        # A slider step moves only these; the table, ticks and legend are copied back (see Blitter).
        self._table_blit = Blitter(fig, [self._mass, self._omega_arc, self._omega_label, self._total_quiver,
                                         self._quiver, self._table_caption])
        self._table_drawn_r = None
        table_controls = ipw.VBox([self.Omega, self.alpha, self.r, self.v, self.beta, self.table_readout])
        self.table_box = flow_row([table_controls, fig.canvas])
        self.table_box.add_class("dc-table-scene")

        # --- bead on a spinning hoop ------------------------------------------------------------
        self.hoop_Omega = _slider("hoop spin Ω (rad/s)", hoop_Omega, 0.0, 15.0, 0.1)
        self.R = _slider("hoop radius R (m)", R, 0.1, 2.0, 0.05)
        self.theta = _slider("bead angle θ (deg)", theta_deg, -180.0, 180.0, 1.0, ".0f")
        self.thetadot = _slider("bead rate dθ/dt (rad/s)", thetadot, -10.0, 10.0, 0.1)
        self.hoop_readout = ipw.HTML()
        self.hoop_readout.add_class("dc-hoop-readout")
        # Two figures, not one wide one, so that they can stand side by side or one under the other.
        self.hoop_figure = fig = ipympl_figure((5.2, 4.6))
        ax3 = self.hoop_ax = fig.add_subplot(projection="3d")
        fig.subplots_adjust(left=0.0, right=0.95, bottom=0.04, top=0.92)
        ax3.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
        ax3.view_init(elev=18, azim=-62)
        ax3.set_box_aspect((1, 1, 1))
        (self._hoop_line,) = ax3.plot([], [], [], color="0.45", lw=2)
        (self._spin_axis,) = ax3.plot([], [], [], color="#8c564b", lw=1, ls="--")
        (self._bead,) = ax3.plot([], [], [], "o", color="k", ms=7)
        self._hoop_arrows = {}
        for n in names:
            (line,) = ax3.plot([], [], [], color=PART_COLORS[n], lw=2.4 if n == "total" else 2, marker="o",
                               ms=3, markevery=[1], label=n)
            self._hoop_arrows[n] = line
        ax3.legend(loc="upper left", fontsize=7)
        ax3.set_title("hoop in the x-z plane at this instant", fontsize=9)
        self.eq_figure = ipympl_figure((5.2, 4.6), layout="constrained")
        axe = self.eq_ax = self.eq_figure.add_subplot()
        (self._eq_branch,) = axe.plot([], [], color="C0", lw=2, label="cos θ = g/(R Ω²) (stable)")
        (self._bottom_stable,) = axe.plot([], [], color="C0", lw=2)
        (self._bottom_unstable,) = axe.plot([], [], color="C0", lw=1.2, ls="--", label="θ = 0 (unstable)")
        (self._top,) = axe.plot([], [], color="0.5", lw=1.2, ls=":", label="θ = 180° (unstable)")
        self._crit_line = axe.axvline(0.0, color="C3", lw=1, ls="-.", label="critical speed √(g/R)")
        self._omega_line = axe.axvline(0.0, color="k", lw=0.8)
        (self._bead_point,) = axe.plot([], [], "o", color="k", ms=6, label="bead now")
        axe.set(xlim=(0.0, 15.0), ylim=(-5.0, 185.0), xlabel="spin rate Ω (rad/s)",
                ylabel="equilibrium angle θ (deg)", title="equilibria of the bead")
        axe.legend(loc="center right", fontsize=7)
        axe.grid(alpha=0.3)
        self._hoop_blit = Blitter(self.hoop_figure, [self._bead, *self._hoop_arrows.values()])
        self._eq_blit = Blitter(self.eq_figure, [self._omega_line, self._bead_point])
        self._hoop_drawn = None  # (R, right end of the Ω axis) of the copied backgrounds
        hoop_controls = ipw.VBox([self.hoop_Omega, self.R, self.theta, self.thetadot])
        self.hoop_box = ipw.VBox([flow_row([hoop_controls, self.hoop_readout]),
                                  flow_row([fig.canvas, self.eq_figure.canvas])])
        self.hoop_box.add_class("dc-hoop-scene")

        self.message = MessageLine()
        self.table: TableSnapshot | None = None
        self.hoop: HoopSnapshot | None = None
        self._table_redraw = Throttle(self._draw_table, interval=0.08)
        self._hoop_redraw = Throttle(self._draw_hoop, interval=0.08)
        for w in (self.Omega, self.alpha, self.r, self.v, self.beta):
            w.observe(lambda change: self._table_redraw(), names="value")
        for w in (self.hoop_Omega, self.R, self.theta, self.thetadot):
            w.observe(lambda change: self._hoop_redraw(), names="value")
        self.scene.observe(lambda change: self._show_scene(), names="value")

        super().__init__([self.scene, self.table_box, self.hoop_box, self.message])
        self.add_class("dc-rotating-explorer")
        self._draw_table()
        self._draw_hoop()
        self._show_scene()
        self.lookahead = attach(self, figures=[self.table_figure, self.hoop_figure, self.eq_figure])

    def update(self) -> None:
        """Redraw both scenes now with the current control values (skipping the throttle)."""
        self._table_redraw.flush()
        self._hoop_redraw.flush()
        self._draw_table()
        self._draw_hoop()
        self._show_scene()

    def _show_scene(self) -> None:
        table = self.scene.value == SCENES[0]
        self.table_box.layout.display = None if table else "none"
        self.hoop_box.layout.display = "none" if table else None
        snap = self.table if table else self.hoop
        self.message.show(snap.message if snap is not None else "", "info")

    # -- rotating table --------------------------------------------------------------------------
    def _draw_table(self) -> None:
        try:
            snap = table_snapshot(self.Omega.value, self.r.value, self.v.value, math.radians(self.beta.value),
                                  alpha=self.alpha.value, m=self.m)
        except ValueError as exc:
            self.message.show(str(exc), "error")
            return
        self.table = snap
        r = snap.r
        self._track.set_radius(r)
        self._disk.set_radius(max(1.6, 1.1 * r))
        p = snap.position
        self._mass.set_data([p[0]], [p[1]])
        vectors = [vec for _, vec in snap.parts.items()] + [snap.parts.total]
        longest = max(float(np.linalg.norm(vec)) for vec in vectors)
        scale = TABLE_ARROW * r / longest if longest > 0 else 0.0
        uv = np.array([vec[:2] for vec in vectors]) * scale
        # Side by side across the track, so that parts along the same line do not hide each other.
        shift = np.array([-1.5, -0.5, 0.5, 1.5])[:, None] * 0.1 * r * snap.e_theta[:2]
        self._quiver.set_offsets(p[:2] + shift)
        self._quiver.set_UVC(uv[:4, 0], uv[:4, 1])
        self._total_quiver.set_offsets(p[None, :2])
        self._total_quiver.set_UVC(uv[4:, 0], uv[4:, 1])
        # A quarter-circle arrow-like arc showing the sense of the table's rotation.
        sense = 1.0 if snap.Omega >= 0 else -1.0
        arc = np.linspace(0.0, sense * 0.5 * math.pi, 30) + math.pi / 4
        self._omega_arc.set_data(0.35 * np.cos(arc), 0.35 * np.sin(arc))
        self._omega_arc.set_visible(snap.Omega != 0.0)
        self._omega_label.set_visible(snap.Omega != 0.0)
        self._table_caption.set_text(f"arrow scale: the longest is {longest:.3g} m/s²")
        if r != self._table_drawn_r:  # the track and the disk are part of the copied background
            self._table_drawn_r = r
            self._table_blit.redraw(now=True)
        else:
            self._table_blit.update()

        rows = []
        for name in (*PART_NAMES, "total"):
            radial, tangential = snap.components[name]
            rows.append([f"<b style='color:{PART_COLORS[name]}'>{name}</b>", FORMULAS[name],
                         f"{fmt(radial, 4, TINY)} m/s²", f"{fmt(tangential, 4, TINY)} m/s²"])
        reaction = snap.reaction
        text = (f"Force from the track on the mass (m = {fmt(snap.m, 3)} kg): "
                f"radial {fmt(reaction[0], 4, TINY)} N, tangential {fmt(reaction[1], 4, TINY)} N.")
        guide = snap.course_reaction
        if guide is not None:
            text += f" Guide 6.3 (constant Ω and v): &minus;m (v + Ω r)²/r = {fmt(guide[0], 4)} N."
        else:
            text += (" The guide's 6.3 assumes a constant Ω; with α &ne; 0 the track must also push "
                     f"m α r = {fmt(snap.m * snap.alpha * snap.r, 4, TINY)} N along the track.")
        self.table_readout.value = (
            readout_table(["part", "", "radial (out)", "tangential (ccw)"], rows, "dc-parts-table")
            + f"<div style='font-size:13px;max-width:430px'>{text}</div>")
        if self.scene.value == SCENES[0]:
            self.message.show(snap.message, "info")

    # -- bead on a hoop ----------------------------------------------------------------------------
    def _draw_hoop(self) -> None:
        try:
            snap = hoop_snapshot(self.hoop_Omega.value, math.radians(self.theta.value), self.thetadot.value,
                                 R=self.R.value, g=self.g)
        except ValueError as exc:
            self.message.show(str(exc), "error")
            return
        self.hoop = snap
        R = snap.R
        ring = np.linspace(0.0, 2 * math.pi, 121)
        self._hoop_line.set_data_3d(R * np.sin(ring), np.zeros_like(ring), -R * np.cos(ring))
        self._spin_axis.set_data_3d([0.0, 0.0], [0.0, 0.0], [-1.3 * R, 1.3 * R])
        p = snap.position
        self._bead.set_data_3d([p[0]], [p[1]], [p[2]])
        vectors = dict(snap.parts.items()) | {"total": snap.parts.total}
        longest = max(float(np.linalg.norm(vec)) for vec in vectors.values())
        scale = ARROW_LENGTH * R / longest if longest > 0 else 0.0
        for name, vec in vectors.items():
            tip = p + scale * vec
            self._hoop_arrows[name].set_data_3d(*np.column_stack([p, tip]))
        lim = 1.35 * R
        self.hoop_ax.set(xlim=(-lim, lim), ylim=(-lim, lim), zlim=(-lim, lim))

        Om_max = max(15.0, 1.2 * snap.critical, 1.05 * snap.Omega)
        Om, th = equilibrium_curve(snap.g, R, Om_max)
        crit = critical_speed(snap.g, R)
        self._eq_branch.set_data(Om, np.degrees(th))
        below = Om <= crit
        self._bottom_stable.set_data(Om[below], np.zeros(int(below.sum())))
        self._bottom_unstable.set_data(Om[~below], np.zeros(int((~below).sum())))
        self._top.set_data(Om, np.full_like(Om, 180.0))
        self._crit_line.set_xdata([crit, crit])
        self._omega_line.set_xdata([snap.Omega, snap.Omega])
        self._bead_point.set_data([snap.Omega], [abs(self.theta.value)])
        self.eq_ax.set_xlim(0.0, Om_max)
        if (R, Om_max) != self._hoop_drawn:  # the hoop, the axes and the curves are in the backgrounds
            self._hoop_drawn = (R, Om_max)
            self._hoop_blit.redraw(now=True)
            self._eq_blit.redraw(now=True)
        else:
            self._hoop_blit.update()
            self._eq_blit.update()

        t, n, b = snap.tangent, -snap.position / R, np.array([0.0, 1.0, 0.0])
        rows = []
        for name, vec in vectors.items():
            rows.append([f"<b style='color:{PART_COLORS[name]}'>{name}</b>", FORMULAS[name],
                         fmt(vec @ t, 4, TINY), fmt(vec @ n, 4, TINY), fmt(vec @ b, 4, TINY)])
        f = snap.hoop_force
        eq = ", ".join(f"{math.degrees(a):.1f}° ({'stable' if stable else 'unstable'})"
                       for a, stable in snap.equilibria)
        self.hoop_readout.value = (
            readout_table(["part (m/s²)", "", "along hoop", "to centre", "out of plane"], rows,
                          "dc-hoop-table")
            + "<div style='font-size:13px;max-width:430px'>"
              f"d²θ/dt² = {fmt(snap.thetaddot, 4, TINY)} rad/s² (from the equation of motion); "
              f"hoop force per unit mass: {fmt(f @ n, 4, TINY)} N/kg to centre, {fmt(f @ b, 4, TINY)} N/kg "
              f"out of plane, {fmt(f @ t, 2, 1e-9)} N/kg along the hoop (frictionless).<br>"
              f"Critical speed √(g/R) = {fmt(crit, 4)} rad/s; equilibria: {eq}.</div>")
        if self.scene.value == SCENES[1]:
            self.message.show(snap.message, "info")


def rotating_frame_explorer(scene: str = "rotating table", Omega: float = 1.0, alpha: float = 0.3,
                            r: float = 1.0, v: float = 0.5, beta_deg: float = 30.0, m: float = 1.0,
                            hoop_Omega: float = 6.0, R: float = 0.5, theta_deg: float = 40.0,
                            thetadot: float = 1.0, g: float = 9.81) -> RotatingFrameExplorer:
    """The rotating-frame explorer of chapter 04: a rotating table and a bead on a spinning hoop.

    Parameters
    ----------
    scene : {"rotating table", "bead on hoop"}
        The scene shown first (switchable in the widget).
    Omega, alpha : float
        Table rate (rad/s, -3 to 3) and angular acceleration (rad/s^2, -2 to 2).
    r : float
        Track radius, m (0.2 to 1.5).
    v : float
        Speed of the mass relative to the table, m/s (-2 to 2, counter-clockwise positive).
    beta_deg : float
        Place of the mass on the track, degrees from the x axis.
    m : float
        Mass on the table, kg (for the track's force).
    hoop_Omega : float
        Spin rate of the hoop, rad/s (0 to 15).
    R : float
        Hoop radius, m (0.1 to 2).
    theta_deg, thetadot : float
        Bead angle from the bottom (degrees) and its rate (rad/s).
    g : float
        Gravity, m/s^2.

    Returns
    -------
    RotatingFrameExplorer
        An ipywidgets ``VBox``; display it (end a cell with it).
    """
    return RotatingFrameExplorer(scene=scene, Omega=Omega, alpha=alpha, r=r, v=v, beta_deg=beta_deg, m=m,
                                 hoop_Omega=hoop_Omega, R=R, theta_deg=theta_deg, thetadot=thetadot, g=g)
