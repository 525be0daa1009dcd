"""Misconception catalogues, one module per course module (``pendulum``, ``projectile``, ...).

Each module defines :class:`~autograder.misconception.Misconception` objects at top level;
:func:`catalogue` collects them by graded function name.
"""

from __future__ import annotations

import pkgutil
from importlib import import_module

from ..misconception import Misconception


def catalogue() -> dict[str, list[Misconception]]:
    """Every catalogued misconception, keyed by the graded function it answers."""
    out: dict[str, list[Misconception]] = {}
    for info in pkgutil.iter_modules(__path__):
        module = import_module(f"{__name__}.{info.name}")
        for value in vars(module).values():
            if isinstance(value, Misconception):
                out.setdefault(value.function, []).append(value)
    return out
