"""The frame explorer (chapter 01-coordinates): unit vectors and velocity/acceleration parts along a path.

A particle runs along a circle, a spiral, a helix or a parabola.  At its current point the explorer
draws the unit vectors of the chosen basis -- cylindrical (e_r, e_theta, e_z), spherical (e_rho,
e_phi, e_theta) or intrinsic (e_t, e_n, e_b) -- with the velocity and the acceleration and the
acceleration's components along those unit vectors, and lists every component with its unit.  The
position slider (or its Play button) moves the particle; the speed and the rate of change of speed
are the particle's at that point.

View technology: **ipympl** with Matplotlib's 3-D axes: the helix, the parabola in its vertical plane
and the spherical basis need 3-D, which bqplot does not draw.  Every line is created once and moved
with ``set_data_3d``, and a slider step repaints only the point, the arrows, their labels and the title
over a saved copy of the rest (:class:`dyncourse.widgets._drawing.Blitter`): the panes, ticks and
legend, most of a full render, are drawn again only for a new path or when the view is turned.  Slider
streams are throttled.  The numbers come from :mod:`dyncourse.widgets.frames_model`.
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np

from ._controls import MessageLine, Throttle, flow_row
from ._drawing import Blitter, fmt, ipympl_figure, readout_table
from .frames_model import BASES, PATHS, FrameSnapshot, frame_snapshot
from .lookahead import attach

__all__ = ["FrameExplorer", "frame_explorer"]

N_POSITIONS = 200  # Play steps along the path
UNIT_LENGTH = 0.5  # m drawn for a unit vector
TINY = 1e-12  # components below this are rounding noise (e.g. a_z on a flat path) and shown as 0
BASIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")
SYMBOLS = {"e_r": "e<sub>r</sub>", "e_theta": "e<sub>θ</sub>", "e_z": "e<sub>z</sub>",
           "e_rho": "e<sub>ρ</sub>", "e_phi": "e<sub>φ</sub>", "e_t": "e<sub>t</sub>",
           "e_n": "e<sub>n</sub>", "e_b": "e<sub>b</sub>"}
PLAIN = {"e_r": "e_r", "e_theta": "e_θ", "e_z": "e_z", "e_rho": "e_ρ", "e_phi": "e_φ",
         "e_t": "e_t", "e_n": "e_n", "e_b": "e_b"}


class FrameExplorer(ipw.VBox):
    """The explorer widget; see :func:`frame_explorer`.  ``snapshot`` holds the current model output."""

    def __init__(self, path: str = "helix", basis: str = "cylindrical", position: float = 0.3,
                 speed: float = 1.5, speed_rate: float = 0.0):
        if path not in PATHS:
            raise ValueError(f"path must be one of {sorted(PATHS)}, got {path!r}")
        if basis not in BASES:
            raise ValueError(f"basis must be one of {sorted(BASES)}, got {basis!r}")
        style = {"description_width": "170px"}
        wide = ipw.Layout(width="430px")
        self.path = ipw.Dropdown(options=list(PATHS), value=path, description="path", style=style)
        self.basis = ipw.ToggleButtons(options=list(BASES), value=basis, description="basis",
                                       style={"button_width": "90px"})
        self.position = ipw.FloatSlider(value=0.0, min=0.0, max=1.0, step=0.01, description="position s (m)",
                                        style=style, layout=wide, readout_format=".2f")
        self.play = ipw.Play(value=0, min=0, max=N_POSITIONS, step=1, interval=80, repeat=True,
                             description="move")
        self.speed = ipw.FloatSlider(value=float(np.clip(speed, -3.0, 3.0)), min=-3.0, max=3.0, step=0.1,
                                     description="speed ds/dt (m/s)", style=style, layout=wide)
        self.speed_rate = ipw.FloatSlider(value=float(np.clip(speed_rate, -3.0, 3.0)), min=-3.0, max=3.0,
                                          step=0.1, description="d²s/dt² (m/s²)", style=style, layout=wide)
        self.readout = ipw.HTML()
        self.readout.add_class("dc-frames-readout")
        self.caption = ipw.HTML(layout=ipw.Layout(width="430px"))  # wraps the text rather than widening the column
        self.message = MessageLine()

        self.figure = fig = ipympl_figure((5.6, 5.2))
        ax = self.ax = fig.add_subplot(projection="3d")
        fig.subplots_adjust(left=0.0, right=0.97, bottom=0.02, top=0.9)
        ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
        ax.view_init(elev=24, azim=-58)
        (self._path_line,) = ax.plot([], [], [], color="0.55", lw=1.2)
        (self._point,) = ax.plot([], [], [], "o", color="k", ms=6)
        self._units, self._unit_labels, self._parts = [], [], []
        for color in BASIS_COLORS:
            (line,) = ax.plot([], [], [], color=color, lw=2.2)
            self._units.append(line)
            self._unit_labels.append(ax.text(0, 0, 0, "", color=color, fontsize=10))
            (part,) = ax.plot([], [], [], color=color, lw=1.4, ls="--", marker="o", ms=3, markevery=[1])
            self._parts.append(part)
        (self._v_arrow,) = ax.plot([], [], [], color="k", lw=2.4, marker="o", ms=4, markevery=[1], label="v")
        (self._a_arrow,) = ax.plot([], [], [], color="#9467bd", lw=2.4, marker="o", ms=4, markevery=[1],
                                   label="a")
        ax.legend(loc="upper left", fontsize=8)
        self._title = ax.set_title("", fontsize=10)
        # A slider step moves only these; the path, panes, ticks and legend are copied back (see Blitter).
        self._blit = Blitter(fig, [self._point, *self._units, *self._unit_labels, *self._parts,
                                   self._v_arrow, self._a_arrow, self._title])
        self._background_stale = False

        self.snapshot: FrameSnapshot | None = None
        self._v_scale = self._a_scale = 1.0
        self._redraw = Throttle(self._draw, interval=0.08)
        self.path.observe(lambda change: self._new_path(), names="value")
        for w in (self.speed, self.speed_rate):
            w.observe(lambda change: self._rescale_and_draw(), names="value")
        self.basis.observe(lambda change: self._redraw(), names="value")
        self.position.observe(lambda change: self._redraw(), names="value")
        self.play.observe(self._on_play, names="value")

        controls = ipw.VBox([self.path, self.basis, ipw.HBox([self.play]), self.position, self.speed,
                             self.speed_rate, self.readout, self.caption])
        super().__init__([flow_row([controls, fig.canvas]), self.message])
        self.add_class("dc-frames-explorer")
        self.lookahead = attach(self, figures=[self.figure])
        self._new_path(fraction=float(np.clip(position, 0.0, 1.0)))

    def update(self) -> None:
        """Redraw now with the current control values (skipping the throttle)."""
        self._redraw.flush()
        self._draw()

    def _on_play(self, change) -> None:
        self.position.value = round(change["new"] / N_POSITIONS * self.position.max, 2)

    def _new_path(self, fraction: float | None = None) -> None:
        curve = PATHS[self.path.value]
        length = curve.length
        frac = self.position.value / self.position.max if fraction is None else fraction
        pts = curve.points()
        self._path_line.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        lo, hi = pts.min(axis=0) - 0.7, pts.max(axis=0) + 0.7
        centre, half = (lo + hi) / 2, max(hi - lo) / 2
        self.ax.set(xlim=(centre[0] - half, centre[0] + half), ylim=(centre[1] - half, centre[1] + half),
                    zlim=(centre[2] - half, centre[2] + half))
        self.ax.set_box_aspect((1, 1, 1))
        with self.position.hold_trait_notifications():
            self.position.max = round(length, 2)
            self.position.value = round(frac * self.position.max, 2)
        self._background_stale = True  # the path and the limits are in the copied background
        self._rescale_and_draw()

    def _rescale_and_draw(self) -> None:
        # One arrow scale per path and speed setting, from the largest |v| and |a| along the path, so
        # arrow lengths can be compared as the particle moves.
        name, sdot, sddot = self.path.value, self.speed.value, self.speed_rate.value
        samples = [frame_snapshot(name, s, sdot, sddot) for s in np.linspace(0, PATHS[name].length, 41)]
        v_max = max(float(np.linalg.norm(f.velocity)) for f in samples)
        a_max = max(float(np.linalg.norm(f.acceleration)) for f in samples)
        self._v_scale = 0.9 / v_max if v_max > 0 else 0.0
        self._a_scale = 0.9 / a_max if a_max > 0 else 0.0
        self._draw()

    def _draw(self) -> None:
        try:
            snap = frame_snapshot(self.path.value, self.position.value, self.speed.value,
                                  self.speed_rate.value)
        except ValueError as exc:
            self.message.show(str(exc), "error")
            return
        self.snapshot = snap
        basis = self.basis.value
        names = BASES[basis]
        p = snap.position
        self._point.set_data_3d([p[0]], [p[1]], [p[2]])
        units = snap.unit_vectors[basis]
        a_comp = snap.acceleration_components[basis]
        v_comp = snap.velocity_components[basis]
        for i in range(3):
            tip = p + UNIT_LENGTH * units[i]
            self._units[i].set_data_3d(*np.column_stack([p, tip]))
            self._unit_labels[i].set_position_3d(tuple(p + 1.15 * UNIT_LENGTH * units[i]))
            self._unit_labels[i].set_text(PLAIN[names[i]])
            part_tip = p + self._a_scale * a_comp[i] * units[i]
            self._parts[i].set_data_3d(*np.column_stack([p, part_tip]))
        self._v_arrow.set_data_3d(*np.column_stack([p, p + self._v_scale * snap.velocity]))
        self._a_arrow.set_data_3d(*np.column_stack([p, p + self._a_scale * snap.acceleration]))
        self._title.set_text(f"{PATHS[snap.path].description}\ns = {snap.s:.2f} m")
        if self._background_stale:
            self._background_stale = False
            self._blit.redraw(now=True)
        else:
            self._blit.update()

        rows = []
        for i, n in enumerate(names):
            u = ", ".join(f"{c:+.3f}".replace("-", "&minus;") for c in units[i])
            rows.append([f"<b style='color:{BASIS_COLORS[i]}'>{SYMBOLS[n]}</b>", f"({u})",
                         f"{fmt(v_comp[i], 4, tiny=TINY)} m/s", f"{fmt(a_comp[i], 4, tiny=TINY)} m/s²"])
        c = {k: fmt(x, 4, TINY) for k, x in snap.coordinates.items()}
        if basis == "cylindrical":
            coords = (f"r = {c['r']} m, θ = {c['theta']} rad, z = {c['z']} m; "
                      f"dr/dt = {c['rdot']} m/s, dθ/dt = {c['thetadot']} rad/s")
        elif basis == "spherical":
            coords = (f"ρ = {c['rho']} m, φ = {c['phi']} rad (from +z), θ = {c['theta']} rad; "
                      f"dρ/dt = {c['rhodot']} m/s, dφ/dt = {c['phidot']} rad/s")
        else:
            coords = (f"radius of curvature ρ = {fmt(snap.radius_of_curvature, 4)} m; "
                      f"a<sub>n</sub> = (ds/dt)²/ρ, a<sub>t</sub> = d²s/dt²")
        self.readout.value = (
            readout_table(["unit vector", "in x, y, z components", "velocity", "acceleration"], rows,
                          "dc-components-table")
            + f"<div style='font-size:13px'>{coords}<br>|v| = {fmt(np.linalg.norm(snap.velocity), 4)} m/s, "
              f"|a| = {fmt(np.linalg.norm(snap.acceleration), 4)} m/s²</div>")
        self.caption.value = (
            "<div style='font-size:12px;color:#555'>Arrows: black v, purple a, dashed the parts of a along "
            f"each unit vector; 1 m/s is drawn {fmt(self._v_scale, 3)} m long, 1 m/s² "
            f"{fmt(self._a_scale, 3)} m long.</div>")
        self.message.show(snap.message, "info")


def frame_explorer(path: str = "helix", basis: str = "cylindrical", position: float = 0.3, speed: float = 1.5,
                   speed_rate: float = 0.0) -> FrameExplorer:
    """The frame explorer of chapter 01: unit vectors and velocity/acceleration parts along a path.

    Parameters
    ----------
    path : {"circle", "spiral", "helix", "parabola"}
        The path the particle follows.
    basis : {"cylindrical", "spherical", "intrinsic"}
        The unit vectors drawn and tabulated first (switchable in the widget).
    position : float
        Where the particle starts, as a fraction of the path's length (0 to 1).
    speed : float
        Speed along the path, m/s (-3 to 3; negative runs back towards the start).
    speed_rate : float
        Rate of change of the speed, m/s^2 (-3 to 3).

    Returns
    -------
    FrameExplorer
        An ipywidgets ``VBox``; display it (end a cell with it).
    """
    return FrameExplorer(path=path, basis=basis, position=position, speed=speed, speed_rate=speed_rate)
