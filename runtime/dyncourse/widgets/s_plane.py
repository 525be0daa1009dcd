"""A bqplot s-plane shared by the pole-zero plotter and the damping explorer.

bqplot draws in the browser (SVG) from arrays the kernel sends, so moving a pole costs one small message
and no server-side rendering; its Scatter mark can be dragged and clicked, which is what an s-plane
editor needs.  The plane shows the stable (left) half-plane shaded, the axes, rays of constant damping
ratio and half-circles of constant natural frequency, labelled.  Guides and shading ignore the mouse
(a CSS rule), so clicks fall through to the plane and drags reach the poles.
"""

from __future__ import annotations

import math

import bqplot as bq
import ipywidgets as W
import numpy as np

from .pole_zero_model import nice_steps, s_plane_guides

__all__ = ["SPlane", "nice_radius"]

GUIDE_COLOUR = "#b0b0b0"
STABLE_FILL = "#e6f4ea"

# Lines and labels must not catch clicks, or "click to add" would only work outside
# the shaded half-plane.  bqplot has no per-mark switch for that, hence a rule scoped to our figures.
_CSS = """
<style>
.dyncourse-splane g.curve, .dyncourse-splane g.curve *, .dyncourse-splane .object_grp text {
  pointer-events: none;
}
.dyncourse-splane .plotarea_background { cursor: crosshair; }
.dyncourse-splane path.dot { cursor: grab; }
</style>
"""


def nice_radius(extent: float) -> float:
    """The round number (1, 2, 2.5 or 5 times a power of ten) just above ``extent``."""
    extent = max(float(extent), 1e-3)
    mag = 10 ** math.floor(math.log10(extent))
    for m in (1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10):
        if m * mag >= extent:
            return m * mag
    return 10 * mag


def _tick_step(span: float, n: int) -> float:
    """A round tick spacing (1, 2 or 5 times a power of ten) giving about ``n`` ticks over ``span``."""
    raw = span / n
    mag = 10 ** math.floor(math.log10(raw))
    return min((m * mag for m in (1, 2, 5, 10)), key=lambda v: abs(math.log(v / raw)))


class SPlane:
    """The plane ``s = sigma + i omega`` as a bqplot figure with guides; add your own marks to it.

    Parameters
    ----------
    radius : float
        Half the height of the view [rad/s]; the real axis runs from ``-1.25 radius`` to ``0.75 radius``.
    title : str
        Figure title.
    size : int
        Width and height in pixels.

    Attributes
    ----------
    figure : bqplot.Figure
    sx, sy : bqplot.LinearScale
        Scales for marks placed on the plane.
    style : ipywidgets.HTML
        The CSS the figure needs; display it next to the figure (it is invisible).
    """

    def __init__(self, radius: float = 5.0, *, title: str = "s-plane", size: int = 420):
        self.radius = float(radius)
        self.sx = bq.LinearScale()
        self.sy = bq.LinearScale()
        sc = {"x": self.sx, "y": self.sy}
        self._shade = bq.Lines(scales=sc, fill="inside", fill_colors=[STABLE_FILL], colors=[STABLE_FILL],
                               fill_opacities=[1.0], interactions={})
        self._axes_lines = bq.Lines(scales=sc, colors=["#606060"], stroke_width=1.2, interactions={})
        self._zeta = bq.Lines(scales=sc, colors=[GUIDE_COLOUR], line_style="dashed", stroke_width=1,
                              interactions={})
        self._omega = bq.Lines(scales=sc, colors=[GUIDE_COLOUR], line_style="dotted", stroke_width=1,
                               interactions={})
        self._labels = bq.Label(scales=sc, colors=["#808080"], interactions={},
                                default_size=11, align="middle")
        self._stable_label = bq.Label(scales=sc, colors=["#2e7d32"], default_size=12, interactions={},
                                      text=["stable: Re s < 0"], align="start")
        # Explicit round tick values: bqplot's num_ticks spreads ticks evenly over the domain and rounds
        # their labels, which then lie.
        self._x_axis = bq.Axis(scale=self.sx, label="σ = Re s [1/s]", grid_lines="none", tick_format="~g")
        self._y_axis = bq.Axis(scale=self.sy, label="ω = Im s [rad/s]", orientation="vertical",
                               grid_lines="none", label_offset="40px", tick_format="~g")
        axes = [self._x_axis, self._y_axis]
        self.figure = bq.Figure(
            marks=[self._shade, self._axes_lines, self._zeta, self._omega, self._labels, self._stable_label],
            axes=axes, title=title, animation_duration=0,
            fig_margin={"top": 40, "bottom": 45, "left": 60, "right": 15},
            layout=W.Layout(width=f"{size}px", height=f"{size}px"),
            min_aspect_ratio=0.01, max_aspect_ratio=100,
        )
        self.figure.add_class("dyncourse-splane")
        self.style = W.HTML(_CSS, layout=W.Layout(height="0px", overflow="hidden", margin="0"))
        self.set_radius(self.radius, force=True)

    @property
    def limits(self) -> tuple[float, float, float, float]:
        """``(sigma_min, sigma_max, omega_min, omega_max)`` of the view."""
        r = self.radius
        return -1.25 * r, 0.75 * r, -r, r

    def add_marks(self, *marks) -> None:
        """Draw ``marks`` (built with ``scales={"x": self.sx, "y": self.sy}``) above the guides."""
        self.figure.marks = [*self.figure.marks, *marks]

    def contains(self, points, margin: float = 0.92) -> bool:
        """Whether every complex number in ``points`` lies inside the view (less a small border)."""
        p = np.atleast_1d(np.asarray(points, dtype=complex))
        x0, x1, y0, y1 = self.limits
        return bool(np.all((p.real > x0 * margin) & (p.real < x1 * margin) & (np.abs(p.imag) < y1 * margin)))

    def fit(self, points, *, shrink_below: float = 0.2) -> bool:
        """Rescale so ``points`` are in view (zoom in when they shrank to a corner); say if it changed."""
        p = np.atleast_1d(np.asarray(points, dtype=complex))
        p = p[np.isfinite(p)]
        if p.size == 0:
            return False
        extent = max(float(np.max(np.abs(p.imag))), float(np.max(-p.real)) / 1.2,
                     float(np.max(p.real)) / 0.7, 1e-3)
        if self.contains(p) and extent > shrink_below * self.radius:
            return False
        return self.set_radius(nice_radius(1.15 * extent))

    def set_radius(self, radius: float, *, force: bool = False) -> bool:
        """Set the view's half-height [rad/s] and redraw the guides for it."""
        radius = float(radius)
        if not force and math.isclose(radius, self.radius):
            return False
        self.radius = radius
        x0, x1, y0, y1 = self.limits
        g = s_plane_guides(radius * 1.05, n_circles=4)
        with self.sx.hold_sync(), self.sy.hold_sync():
            self.sx.min, self.sx.max = x0, x1
            self.sy.min, self.sy.max = y0, y1
        step = _tick_step(2.0 * radius, 6)
        ticks = step * np.arange(math.ceil(x0 / step), math.floor(x1 / step) + 1)
        self._x_axis.tick_values = ticks
        self._y_axis.tick_values = step * np.arange(math.ceil(y0 / step), math.floor(y1 / step) + 1)
        with self._shade.hold_sync():
            self._shade.x, self._shade.y = [x0, 0.0, 0.0, x0], [y0, y0, y1, y1]
        with self._axes_lines.hold_sync():
            self._axes_lines.x, self._axes_lines.y = [[x0, x1], [0.0, 0.0]], [[0.0, 0.0], [y0, y1]]
        with self._zeta.hold_sync():
            self._zeta.x, self._zeta.y = g["zeta_x"], g["zeta_y"]
        with self._omega.hold_sync():
            self._omega.x, self._omega.y = g["omega_x"], g["omega_y"]
        # Label the rays where they leave the view and the circles where they cross the negative real axis.
        lx, ly, text = [], [], []
        for z in g["zetas"]:
            reach = 0.97 * min(y1 / max(math.sqrt(1 - z * z), 1e-9), -x0 / max(z, 1e-9))
            lx.append(-z * reach)
            ly.append(math.sqrt(1 - z * z) * reach)
            text.append(f"ζ={z:g}")
        for w in nice_steps(radius * 1.05, 4):
            if w <= -x0:
                lx.append(-w)
                ly.append(-0.06 * radius)
                text.append(f"{w:g}")
        with self._labels.hold_sync():
            self._labels.x, self._labels.y, self._labels.text = lx, ly, text
        with self._stable_label.hold_sync():
            self._stable_label.x, self._stable_label.y = [x0 + 0.04 * (x1 - x0)], [y0 + 0.05 * (y1 - y0)]
        return True
