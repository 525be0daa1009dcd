"""Top animator (chapter 05): a 3D heavy top, the trace of its axis tip, and its Euler angles against time.

View technology: anywidget, with a canvas drawn by this package's own ``static/top.js``.  A smooth
animation cannot wait for the kernel on every frame, so the kernel integrates the whole run once and
sends it (float32, about 40 bytes a frame) in one message; the browser then plays it back with
``requestAnimationFrame``, in real time or slower, drawing the top, the trace and the angle plots with
a cursor.  The frame index is a synced trait (scrub from Python or with the range input) and the
drawing rate comes back in the ``fps`` trait.  bqplot or ipympl would need a kernel round trip per
frame.  Sliders use ``continuous_update=False``: each release runs one simulation.  A run of several
seconds takes the kernel a good fraction of a second, so its first half second is integrated and sent
first (the new start and the beginning of its trace, drawn at once) and the whole run follows it.

It replays a student's own ``top_rhs`` too (``top_animator(rhs=my_top_rhs)`` or ``.replay(my_top_rhs)``):
their run is drawn over the reference's axis path (grey), with how far their axis strays and how well
their run keeps the three integrals of motion.
"""

from __future__ import annotations

import html
import math
from pathlib import Path

import anywidget
import ipywidgets as W
import numpy as np
import traitlets

from ._controls import MessageLine, Throttle, flow_row, labelled_slider
from .lookahead import attach
from .top_model import PRESETS, axis_deviation, preset, top_trajectory

__all__ = ["TopAnimator", "TopCanvas", "top_animator"]

_STATIC = Path(__file__).parent / "static"
PREVIEW_S = 0.5  # [s] of a new run shown while the rest of it is integrated


class TopCanvas(anywidget.AnyWidget):
    """The browser side of the animator: receives a run once, plays it back on a canvas.

    Traits
    ------
    frames : bytes
        float32 records ``[t, phi, theta, psi, b1 (3), b3 (3)]``, ``n_frames`` of them.
    ghost : bytes
        float32 ``[x, y, z]`` points of a reference axis-tip path (empty for none).
    frame : int
        Current frame (synced both ways).
    playing, loop : bool
    speed : float
        Simulated seconds per real second.
    fps : float
        Drawing rate measured in the browser while playing [1/s].
    label : str
        Shown next to the controls.
    """

    _esm = _STATIC / "top.js"
    _css = _STATIC / "top.css"
    frames = traitlets.Bytes(b"").tag(sync=True)
    n_frames = traitlets.Int(0).tag(sync=True)
    ghost = traitlets.Bytes(b"").tag(sync=True)
    frame = traitlets.Int(0).tag(sync=True)
    playing = traitlets.Bool(False).tag(sync=True)
    loop = traitlets.Bool(True).tag(sync=True)
    speed = traitlets.Float(1.0).tag(sync=True)
    fps = traitlets.Float(0.0).tag(sync=True)
    label = traitlets.Unicode("").tag(sync=True)

    def show(self, trajectory, ghost=None, label: str = "") -> None:
        """Send a :class:`~dyncourse.widgets.top_model.TopTrajectory` (and an optional reference one) to the browser."""
        records = trajectory.frames()
        with self.hold_sync():
            self.playing = False
            self.frame = 0
            self.label = label
            self.n_frames = int(records.shape[0])
            self.frames = np.ascontiguousarray(records, dtype="<f4").tobytes()
            self.ghost = b"" if ghost is None else np.ascontiguousarray(ghost.axis, dtype="<f4").tobytes()


class TopAnimator(W.VBox):
    """The top animator widget; see :func:`top_animator`.

    Attributes
    ----------
    canvas : TopCanvas
    trajectory : TopTrajectory
        The run on show (the student's when one is replayed).
    reference : TopTrajectory
        The reference run from the same start.
    sliders : dict
        ``spin``, ``precession``, ``tilt`` (degrees) and ``duration`` sliders.
    """

    def __init__(self, *, preset_name: str = "cusped", spin=None, precession=None, tilt=None, duration=None,
                 rhs=None, params=None, autoplay: bool = False):
        start = preset(preset_name, None)
        values = {"spin": spin, "precession": precession, "tilt": tilt, "duration": duration}
        values = {k: (start[k] if v is None else float(v)) for k, v in values.items()}
        self.params = params
        self.rhs = rhs
        self.sliders = {
            "spin": labelled_slider("spin rate ψ̇0", values["spin"], 0.0, 150.0, unit="rad/s", step=0.5,
                                    continuous_update=False),
            "precession": labelled_slider("precession rate φ̇0", values["precession"], -10.0, 10.0,
                                          unit="rad/s", step=0.01, continuous_update=False),
            "tilt": labelled_slider("tilt θ0", values["tilt"], 1.0, 179.0, unit="deg", step=0.5,
                                    continuous_update=False),
            "duration": labelled_slider("duration", values["duration"], 1.0, 30.0, unit="s", step=0.5,
                                        continuous_update=False),
        }
        for name, s in self.sliders.items():
            s.add_class(f"dyncourse-slider-{name}")
        self.presets = W.ToggleButtons(options=list(PRESETS), value=preset_name if preset_name in PRESETS else None,
                                       description="start:", style={"button_width": "140px"})
        self.readout = W.HTML()
        self.readout.add_class("dyncourse-top-readout")
        self.message = MessageLine()
        self.canvas = TopCanvas()
        self._syncing = False
        self._update = Throttle(self._recompute, 0.1)
        for s in self.sliders.values():
            s.observe(self._on_slider, names="value")
        self.presets.observe(self._on_preset, names="value")
        super().__init__(children=[
            self.presets,
            flow_row([W.VBox([self.sliders["spin"], self.sliders["precession"]]),
                      W.VBox([self.sliders["tilt"], self.sliders["duration"]])]),
            self.canvas,
            self.readout,
            self.message,
        ])
        self.add_class("dyncourse-top-animator")
        self._recompute()
        if autoplay:
            self.canvas.playing = True
        self.lookahead = attach(self, exclude=[self.presets], steps_other=2)

    # --- public --------------------------------------------------------------------------------------
    def replay(self, rhs=None) -> str:
        """Play the run of ``rhs`` (a student's ``top_rhs``) over the reference; ``None`` for the reference.

        Returns the message shown (what went wrong, or ``""``).
        """
        self.rhs = rhs
        return self._recompute()

    def set(self, **values) -> str:
        """Set ``spin``, ``precession`` [rad/s], ``tilt`` [deg] and/or ``duration`` [s], then rerun."""
        unknown = set(values) - set(self.sliders)
        if unknown:
            msg = f"refused: unknown setting(s) {sorted(unknown)}; use {sorted(self.sliders)}"
            self.message.show(msg, level="error")
            return msg
        self._set_quietly(values)
        return self._recompute()

    @property
    def fps(self) -> float:
        """Frames per second the browser reported while playing (0 before it has played)."""
        return self.canvas.fps

    # --- events --------------------------------------------------------------------------------------
    def _on_slider(self, change) -> None:
        if self._syncing:
            return
        self._syncing = True
        try:
            self.presets.value = None  # the sliders no longer show a preset
        finally:
            self._syncing = False
        self._update()

    def _on_preset(self, change) -> None:
        if self._syncing or change["new"] is None:
            return
        self._set_quietly(preset(change["new"], self.params))
        self._recompute()

    def _set_quietly(self, values: dict) -> None:
        self._syncing = True
        try:
            for name, v in values.items():
                s = self.sliders[name]
                s.value = min(max(float(v), s.min), s.max)
        finally:
            self._syncing = False

    # --- the run -----------------------------------------------------------------------------------------
    def _recompute(self) -> str:
        s = {name: sl.value for name, sl in self.sliders.items()}
        self.message.show("integrating the run ...", level="info")  # reaches the page before the result
        kwargs = dict(duration=s["duration"], params=self.params)
        if self.rhs is None and s["duration"] > 2.0 * PREVIEW_S:
            self._preview(s)
        try:
            self.reference = top_trajectory(s["spin"], s["precession"], math.radians(s["tilt"]), **kwargs)
        except ValueError as exc:
            msg = f"refused: {exc}"
            self.message.show(msg, level="error")
            return msg
        self.trajectory = self.reference
        ghost = None
        if self.rhs is not None:
            self.trajectory = top_trajectory(s["spin"], s["precession"], math.radians(s["tilt"]),
                                             rhs=self.rhs, **kwargs)
            ghost = self.reference
        tr = self.trajectory
        label = f"{tr.source}: {tr.kind} nutation"
        self.canvas.show(tr, ghost=ghost, label=label)
        self.readout.value = self._readout_html()
        msg = tr.message or self.reference.message
        self.message.show(msg, level="warning")
        return msg

    def _preview(self, s: dict) -> None:
        """Send the first :data:`PREVIEW_S` seconds of the reference run from the sliders' start."""
        try:
            head = top_trajectory(s["spin"], s["precession"], math.radians(s["tilt"]), duration=PREVIEW_S,
                                  params=self.params)
        except ValueError:
            return  # the whole run refuses it and says why
        self.canvas.show(head, label=f"the first {PREVIEW_S:g} s; integrating the rest ...")

    def _readout_html(self) -> str:
        ref, tr = self.reference, self.trajectory
        lo, hi = (math.degrees(x) for x in ref.theta_range)
        sim_lo, sim_hi = math.degrees(float(np.min(ref.theta))), math.degrees(float(np.max(ref.theta)))
        rates = ref.steady_rates
        if rates is None:
            steady = "none: the top spins too slowly to precess steadily at this tilt"
        else:
            steady = f"{rates[0]:.3g} or {rates[1]:.3g} rad/s"
        rows = [
            ("nutation", f"<b>{ref.kind}</b>"),
            ("θ range predicted (energy cubic)", f"{lo:.2f}° to {hi:.2f}°"),
            ("θ range simulated", f"{sim_lo:.2f}° to {sim_hi:.2f}°"),
            ("steady precession rates at θ0", steady),
        ]
        drift = tr.drift
        names = ("energy", "H<sub>z</sub> (about the vertical)", "H<sub>3</sub> (about the axis)")
        kept = ", ".join(f"{name} {d:.1e}" for name, d in zip(names, drift, strict=True))
        rows.append((f"relative drift of the integrals ({html.escape(tr.source)})", kept))
        if tr is not ref:
            dev = math.degrees(axis_deviation(tr, ref))
            verdict = "agrees with the reference" if dev < 0.1 else "departs from the reference (grey path)"
            rows.append(("your axis vs the reference", f"up to {dev:.3g}° apart: {verdict}"))
            bad = [name for name, d in zip(("energy", "H_z", "H_3"), drift, strict=True) if d > 1e-4]
            if bad:
                rows.append(("check", f"your run does not conserve {', '.join(bad)}: the exact motion does"))
        body = "".join(f"<tr><td>{a}</td><td>{b}</td></tr>" for a, b in rows)
        return f"<table style='font-size:0.95em'>{body}</table>"


def top_animator(*, rhs=None, **kwargs) -> TopAnimator:
    """A heavy symmetric top animated in the browser, with its axis trace and Euler angles vs time.

    Parameters
    ----------
    rhs : callable, optional
        A student's ``top_rhs(t, z, p)`` to replay over the reference (same state and parameters).
    preset_name : str
        Starting conditions: ``"cusped"`` (default), ``"looping"``, ``"monotonic"``, ``"steady precession"``
        or ``"guide's gyroscope"``.
    spin, precession : float
        ``psidot0`` and ``phidot0`` [rad/s] (override the preset).
    tilt : float
        ``theta0`` [deg] from the upward vertical.
    duration : float
        Length of the run [s].
    params : dict
        Overrides of ``HEAVY_TOP``'s ``I1, I3, m, g, l``.
    autoplay : bool
        Start playing at once.

    Returns
    -------
    TopAnimator
    """
    return TopAnimator(rhs=rhs, **kwargs)
