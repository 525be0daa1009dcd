"""The Euler-angle explorer (chapter 02-rotations): 3-1-3 and 3-2-1 frames, the matrix, gimbal lock.

Three sliders turn a body through a 3-1-3 (precession, nutation, spin) or a 3-2-1 (yaw, pitch, roll)
sequence.  The 3-D view draws the inertial frame, the two intermediate frames (each turn is about
an axis of the frame left by the turn before) and the body frame with a box fixed in the body; the
table shows the rotation matrix from inertial to body components, and a warning line appears when
the sequence is at or near gimbal lock (``sin(theta) = 0`` for 3-1-3, ``cos(theta) = 0`` for 3-2-1).

View technology: **ipympl** with Matplotlib's 3-D axes: the frames are 3-D and can be turned with the
mouse; bqplot has no 3-D marks.  The axis lines, labels and box are made once and moved with
``set_data_3d``/``set_position_3d``, and a slider step repaints only them and the title over a saved
copy of the panes and ticks (:class:`dyncourse.widgets._drawing.Blitter`), which are drawn again
only when the view is turned.  Slider streams are throttled.
The matrices come from :mod:`dyncourse.widgets.euler_angles_model`.
"""

from __future__ import annotations

import math

import ipywidgets as ipw
import numpy as np

from ._controls import MessageLine, Throttle, flow_row
from ._drawing import Blitter, ipympl_figure, readout_table
from .euler_angles_model import SEQUENCES, EulerFrames, euler_frames
from .lookahead import attach

__all__ = ["EulerAngleExplorer", "euler_angle_explorer"]

FRAME_NAMES = ("n", "a", "a′", "b")  # inertial, after turn 1, after turn 2, body
FRAME_STYLE = (
    {"color": "0.55", "ls": "--", "lw": 1.0, "length": 1.0},
    {"color": "#9ecae1", "ls": ":", "lw": 1.3, "length": 0.75},
    {"color": "#6baed6", "ls": "-.", "lw": 1.3, "length": 0.85},
    {"color": None, "ls": "-", "lw": 2.6, "length": 1.0},
)
BODY_COLORS = ("#d62728", "#2ca02c", "#1f77b4")  # body axes 1, 2, 3
GREEK = {"phi": "φ", "theta": "θ", "psi": "ψ"}
PRIMES = ("", "′", "″")

# A box fixed in the body, longest along body axis 1: its 12 edges as one polyline with NaN breaks.
_HALF = np.array([0.55, 0.3, 0.12])
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * _HALF
_EDGES = [(i, j) for i in range(8) for j in range(i + 1, 8) if np.sum(_CORNERS[i] != _CORNERS[j]) == 1]


def _box_polyline(frame: np.ndarray) -> np.ndarray:
    """Box edges in inertial coordinates: body point p has inertial coordinates ``frame.T @ p``."""
    pts = []
    for i, j in _EDGES:
        pts += [frame.T @ _CORNERS[i], frame.T @ _CORNERS[j], [np.nan] * 3]
    return np.array(pts)


class EulerAngleExplorer(ipw.VBox):
    """The explorer widget; see :func:`euler_angle_explorer`.  ``frames`` holds the current model."""

    def __init__(self, sequence: str = "3-1-3", angles_deg=(30.0, 40.0, 20.0),
                 show_intermediate: bool = True):
        if sequence not in SEQUENCES:
            raise ValueError(f"sequence must be one of {sorted(SEQUENCES)}, got {sequence!r}")
        if len(angles_deg) != 3:
            raise ValueError(f"angles_deg must hold three angles, got {len(angles_deg)}")
        style = {"description_width": "190px"}
        self.sequence = ipw.ToggleButtons(options=list(SEQUENCES), value=sequence, description="sequence",
                                          style={"button_width": "70px"})
        self.sliders = [
            ipw.FloatSlider(value=float(np.clip(a, -180.0, 180.0)), min=-180.0, max=180.0, step=1.0,
                            style=style, layout=ipw.Layout(width="470px"), readout_format=".0f")
            for a in angles_deg
        ]
        self.intermediate = ipw.Checkbox(value=bool(show_intermediate), indent=False,
                                         description="show intermediate frames")
        self.matrix = ipw.HTML(layout=ipw.Layout(width="470px"))  # wraps the text rather than widening the column
        self.matrix.add_class("dc-euler-matrix")
        self.message = MessageLine()
        self.message.add_class("dc-gimbal")

        self.figure = fig = ipympl_figure((5.2, 5.0))
        ax = self.ax = fig.add_subplot(projection="3d")
        fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.94)
        ax.set(xlim=(-1.1, 1.1), ylim=(-1.1, 1.1), zlim=(-1.1, 1.1),
               xlabel="n1 (x)", ylabel="n2 (y)", zlabel="n3 (z)")
        ax.set_box_aspect((1, 1, 1))
        ax.set(xticks=[-1, 0, 1], yticks=[-1, 0, 1], zticks=[-1, 0, 1])
        ax.view_init(elev=22, azim=35)
        self._axis_lines, self._axis_labels = [], []
        for k, (name, st) in enumerate(zip(FRAME_NAMES, FRAME_STYLE, strict=True)):
            lines, labels = [], []
            for i in range(3):
                color = st["color"] or BODY_COLORS[i]
                (line,) = ax.plot([0, 0], [0, 0], [0, 0], color=color, ls=st["ls"], lw=st["lw"])
                text = ax.text(0, 0, 0, f"{name}{i + 1}", color=color, fontsize=9 if k in (0, 3) else 8)
                lines.append(line)
                labels.append(text)
            self._axis_lines.append(lines)
            self._axis_labels.append(labels)
        (self._box,) = ax.plot([], [], [], color="0.3", lw=0.9)
        self._title = ax.set_title("", fontsize=10)
        # Everything that moves; the panes and ticks are copied back (see Blitter).
        self._blit = Blitter(fig, [*(a for lines in self._axis_lines for a in lines),
                                   *(t for labels in self._axis_labels for t in labels), self._box, self._title])

        self.frames: EulerFrames | None = None
        self._redraw = Throttle(self._draw, interval=0.08)
        for w in (*self.sliders, self.intermediate):
            w.observe(lambda change: self._redraw(), names="value")
        self.sequence.observe(lambda change: self._relabel(), names="value")

        controls = ipw.VBox([self.sequence, *self.sliders, self.intermediate, self.matrix])
        super().__init__([flow_row([controls, fig.canvas]), self.message])
        self.add_class("dc-euler-explorer")
        self.lookahead = attach(self, figures=[self.figure])
        self._relabel()

    def update(self) -> None:
        """Redraw now with the current control values (skipping the throttle)."""
        self._redraw.flush()
        self._draw()

    def _relabel(self) -> None:
        spec = SEQUENCES[self.sequence.value]
        for i, (slider, name, role, axis) in enumerate(
                zip(self.sliders, spec["names"], spec["roles"], spec["axes"], strict=True)):
            slider.description = f"{GREEK[name]} {role}, about {axis}{PRIMES[i]} (deg)"
        self._draw()

    def _draw(self) -> None:
        seq = self.sequence.value
        try:
            frames = euler_frames(seq, [math.radians(s.value) for s in self.sliders])
        except ValueError as exc:
            self.message.show(str(exc), "error")
            return
        self.frames = frames
        for k, frame in enumerate(frames.frames):
            visible = k in (0, 3) or self.intermediate.value
            length = FRAME_STYLE[k]["length"]
            for i in range(3):
                tip = length * frame[i]
                self._axis_lines[k][i].set_data_3d([0.0, tip[0]], [0.0, tip[1]], [0.0, tip[2]])
                self._axis_lines[k][i].set_visible(visible)
                self._axis_labels[k][i].set_position_3d(tuple(1.08 * tip))
                self._axis_labels[k][i].set_visible(visible)
        box = _box_polyline(frames.matrix)
        self._box.set_data_3d(box[:, 0], box[:, 1], box[:, 2])
        names = [GREEK[n] for n in frames.names]
        formula = " ".join(f"rot{a}({n})" for a, n in reversed(list(zip(SEQUENCES[seq]["axes"], names,
                                                                           strict=True))))
        self._title.set_text(f"{seq}: C = {formula}")
        self._blit.update()

        C = frames.matrix
        rows = [[f"<b>b{i + 1}</b>"] + [f"{C[i, j]:+.4f}".replace("-", "&minus;") for j in range(3)]
                for i in range(3)]
        self.matrix.value = (
            f"<div style='font-size:13px;margin-top:6px'>C = R{seq.replace('-', '')}"
            f"({', '.join(names)}): body components = C &middot; inertial components; "
            "row i is body axis b<sub>i</sub> in inertial components</div>"
            + readout_table(["", "n1", "n2", "n3"], rows, "dc-matrix-table"))
        self.message.show(frames.message, "error" if frames.locked else "warning")


def euler_angle_explorer(sequence: str = "3-1-3", angles_deg=(30.0, 40.0, 20.0),
                         show_intermediate: bool = True) -> EulerAngleExplorer:
    """The Euler-angle explorer of chapter 02: frames for 3-1-3 and 3-2-1, the matrix, gimbal lock.

    Parameters
    ----------
    sequence : {"3-1-3", "3-2-1"}
        The starting sequence (switchable in the widget).
    angles_deg : sequence of 3 floats
        The three angles in degrees, in the order they are applied: ``(phi, theta, psi)`` for 3-1-3,
        ``(psi, theta, phi)`` (yaw, pitch, roll) for 3-2-1.  Each slider spans -180 to 180 degrees.
    show_intermediate : bool
        Draw the two intermediate frames as well as the inertial and body frames.

    Returns
    -------
    EulerAngleExplorer
        An ipywidgets ``VBox``; display it (end a cell with it).
    """
    return EulerAngleExplorer(sequence=sequence, angles_deg=angles_deg, show_intermediate=show_intermediate)
