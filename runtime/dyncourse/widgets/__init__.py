"""Interactive explorers, one per chapter: a pure-Python model and a thin ipywidgets view each.

Every factory returns a displayable widget when called with no arguments and takes its initial
parameters as keywords, so a notebook can set up a scenario::

    from dyncourse.widgets import damping_explorer
    damping_explorer(m=1.0, c=0.4, k=4.0)

Factories are imported lazily so that opening one explorer does not pay for the others.
"""

from importlib import import_module

_FACTORIES = {
    "pendulum_explorer": "pendulum",
    "frame_explorer": "frames",
    "euler_angle_explorer": "euler_angles",
    "projectile_explorer": "projectile",
    "rotating_frame_explorer": "rotating_frame",
    "top_animator": "top",
    "pole_zero_plotter": "pole_zero",
    "damping_explorer": "damping",
    "double_pendulum_animator": "double_pendulum",
}

__all__ = sorted(_FACTORIES)


def __getattr__(name):
    if name in _FACTORIES:
        return getattr(import_module(f"{__name__}.{_FACTORIES[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return __all__
