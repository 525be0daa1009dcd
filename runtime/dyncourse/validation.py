"""Input checks shared by every model: clear ``ValueError`` messages that name the culprit.

The models are called by students, by widgets with slider values at their extremes and by the
autograder with sampled inputs.  A bad value must fail loudly with the parameter's name, never turn
into a silent NaN a few steps later.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

__all__ = [
    "as_state",
    "as_vector",
    "require_finite",
    "require_nonnegative",
    "require_params",
    "require_polynomial",
    "require_positive",
]


def require_finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name`` if it is not finite."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


def require_positive(name: str, value) -> float:
    """Return ``value`` as a float if it is finite and > 0; otherwise raise ``ValueError``."""
    x = require_finite(name, value)
    if x <= 0.0:
        raise ValueError(f"{name} must be positive, got {x}")
    return x


def require_nonnegative(name: str, value) -> float:
    """Return ``value`` as a float if it is finite and >= 0; otherwise raise ``ValueError``."""
    x = require_finite(name, value)
    if x < 0.0:
        raise ValueError(f"{name} must be non-negative, got {x}")
    return x


def require_params(p: Mapping, names: Iterable[str], *, positive: Iterable[str] = (),
                   nonnegative: Iterable[str] = ()) -> dict[str, float]:
    """Check a parameter dict: every key in ``names`` present and finite, signs as required.

    Parameters
    ----------
    p : mapping
        The parameters, e.g. ``{"g": 9.81, "l": 1.0}``.
    names : iterable of str
        Keys that must be present.
    positive, nonnegative : iterable of str
        Keys that must be > 0, respectively >= 0.

    Returns
    -------
    dict
        The requested parameters as floats.
    """
    if not isinstance(p, Mapping):
        raise ValueError(f"p must be a dict of parameters, got {type(p).__name__}")
    out = {}
    for name in names:
        if name not in p:
            raise ValueError(f"parameter {name!r} is missing from p (keys: {sorted(p)})")
        out[name] = require_finite(f"parameter {name!r}", p[name])
    for name in positive:
        require_positive(f"parameter {name!r}", out[name])
    for name in nonnegative:
        require_nonnegative(f"parameter {name!r}", out[name])
    return out


def as_state(z, names: Sequence[str]) -> np.ndarray:
    """Return the state ``z`` as a 1-D float array of ``len(names)``; raise ``ValueError`` otherwise."""
    arr = np.asarray(z, dtype=float)
    if arr.shape != (len(names),):
        raise ValueError(
            f"state z must have {len(names)} components [{', '.join(names)}], got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        bad = [n for n, v in zip(names, arr, strict=True) if not np.isfinite(v)]
        raise ValueError(f"state z has non-finite components: {', '.join(bad)}")
    return arr


def as_vector(name: str, v, length: int | tuple[int, ...] = 3) -> np.ndarray:
    """Return ``v`` as a finite float vector of the given length (or one of several lengths)."""
    arr = np.asarray(v, dtype=float)
    lengths = (length,) if isinstance(length, int) else tuple(length)
    if arr.ndim != 1 or arr.shape[0] not in lengths:
        want = " or ".join(str(n) for n in lengths)
        raise ValueError(f"{name} must be a vector of length {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr


def require_polynomial(name: str, coeffs) -> np.ndarray:
    """Real polynomial coefficients in descending powers, leading zeros dropped.

    Raises
    ------
    ValueError
        Naming ``name``, when ``coeffs`` is not a non-empty 1-D list of finite numbers or is all zeros.
    """
    arr = np.atleast_1d(np.asarray(coeffs, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a 1-D list of polynomial coefficients, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must have finite coefficients, got {arr}")
    arr = np.trim_zeros(arr, "f")
    if arr.size == 0:
        raise ValueError(f"{name} must not be the zero polynomial")
    return arr
