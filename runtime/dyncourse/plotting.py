"""Plotting helpers for simulation results: axes labelled with state names and units.

Tools, not answers: these draw any :class:`~dyncourse.simulate.SimulationResult` on a matplotlib ``Axes``
and return the artists they made, so that a widget can update them in place instead of redrawing.
Units come from a :class:`~dyncourse.model.Model` or a plain ``{state name: unit}`` dict.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from .model import Model
from .simulate import SimulationResult

__all__ = ["axis_label", "phase_portrait", "time_series", "units_of"]


def units_of(units: Model | Mapping[str, str] | None) -> dict[str, str]:
    """``{state name: unit}`` from a :class:`Model`, a mapping, or nothing."""
    if units is None:
        return {}
    if isinstance(units, Model):
        return {s.name: s.unit for s in units.states}
    if isinstance(units, Mapping):
        return {str(k): str(v) for k, v in units.items()}
    raise ValueError(f"units must be a Model or a dict of state name -> unit, got {type(units).__name__}")


def axis_label(name: str, unit: str | None) -> str:
    """``"theta [rad]"``; just the name when the unit is unknown, ``"[-]"`` for dimensionless."""
    if unit is None:
        return name
    return f"{name} [{unit or '-'}]"


def _column(result: SimulationResult, name: str):
    if not isinstance(result, SimulationResult):
        raise ValueError(f"result must be a SimulationResult, got {type(result).__name__}")
    if name not in result.state_names:
        raise ValueError(f"no state named {name!r}; states are {result.state_names}")
    return result[name]


def phase_portrait(ax, result: SimulationResult, x: str, y: str, *, units=None, mark_start=True, **line_kw):
    """Plot state ``y`` against state ``x`` (a trajectory in the phase plane).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    result : SimulationResult
        From :func:`~dyncourse.simulate.simulate`.
    x, y : str
        State names for the horizontal and vertical axes, e.g. ``"theta"``, ``"thetadot"``.
    units : Model or dict, optional
        Where the axis units come from.
    mark_start : bool
        Mark the initial state with a dot.
    **line_kw
        Passed to ``ax.plot``.

    Returns
    -------
    list of matplotlib.lines.Line2D
        The trajectory line, then the start marker if drawn.
    """
    xs, ys = _column(result, x), _column(result, y)
    u = units_of(units)
    lines = ax.plot(xs, ys, **line_kw)
    if mark_start and xs.size:
        lines += ax.plot(xs[:1], ys[:1], "o", color=lines[0].get_color(), label=f"start ({x}0, {y}0)")
    ax.set_xlabel(axis_label(x, u.get(x)))
    ax.set_ylabel(axis_label(y, u.get(y)))
    return lines


def time_series(ax, result: SimulationResult, names: Sequence[str] | str, *, units=None, **line_kw):
    """Plot the named states against time, one line each, with a legend.

    The y axis shows the unit when all plotted states share it; otherwise each legend entry carries its
    own unit.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per name, in order.
    """
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        raise ValueError("names must list at least one state")
    u = units_of(units)
    shared = {u.get(n) for n in names}
    one_unit = len(shared) == 1 and None not in shared
    lines = []
    for name in names:
        label = name if one_unit else axis_label(name, u.get(name))
        values = _column(result, name)
        lines += ax.plot(result.t, values, label=label, **line_kw)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(axis_label(", ".join(names), shared.pop()) if one_unit else "state")
    ax.legend()
    return lines
