"""Transfer functions, poles and zeros (chapter 06-laplace-poles; the guide's section 2.8).

The Laplace transform ``F(s) = integral_0^inf f(t) e^(-s t) dt`` turns a linear ODE with zero initial
conditions into algebra: ``m x'' + c x' + k x = f(t)`` becomes ``(m s**2 + c s + k) X(s) = F(s)``, so the
transfer function from force to displacement is ``X/F = 1 / (m s**2 + c s + k)``.  Its poles (roots of
the denominator) decide the free behaviour: a pole ``s = sigma + i omega`` contributes ``e^(sigma t)``
times an oscillation at ``omega``; its zeros (roots of the numerator) only weight the contributions.

All the linear algebra here is python-control's (``control.tf``, ``poles()``, ``zeros()``,
``impulse_response``); this module adds the course's conventions and checks.
"""

from __future__ import annotations

import math

import control
import numpy as np
from scipy.linalg import expm

from dyncourse.validation import require_finite, require_nonnegative, require_polynomial, require_positive

__all__ = [
    "AXIS_TOL",
    "damping_from_pole",
    "impulse_response",
    "mck_transfer_function",
    "pole_stability",
    "poles_and_zeros",
    "step_overshoot",
    "transfer_function",
]

AXIS_TOL = 1e-6
"""Relative tolerance of :func:`pole_stability`.

A pole counts as on the imaginary axis when ``|Re s| <= AXIS_TOL * max(1, max|s|)``, and two such poles
count as one repeated pole when they are closer than that.  Poles found as polynomial roots carry
rounding error, and a double root moves by about ``sqrt(machine epsilon) ~ 1.5e-8`` relative, so an
exact test would call ``(s**2 + 1)**2`` anything from stable to unstable at random.
"""


def transfer_function(num, den):
    """``num(s) / den(s)`` as a ``control.TransferFunction``, coefficients in descending powers of ``s``.

    Leading zeros are dropped; an all-zero ``num`` or ``den`` raises ``ValueError``.
    """
    return control.tf(require_polynomial("num", num), require_polynomial("den", den))


def mck_transfer_function(m, c, k):
    """Force-to-displacement transfer function ``X(s)/F(s) = 1 / (m s**2 + c s + k)``.

    Parameters
    ----------
    m : float
        Mass [kg], > 0.
    c : float
        Viscous damping [N s/m], >= 0.
    k : float
        Stiffness [N/m], > 0.

    Returns
    -------
    control.TransferFunction
    """
    m, c, k = require_positive("m", m), require_nonnegative("c", c), require_positive("k", k)
    return control.tf([1.0], [m, c, k])


def poles_and_zeros(num, den):
    """Poles and zeros of ``num(s) / den(s)``.

    Parameters
    ----------
    num, den : sequence of float
        Polynomial coefficients in descending powers of ``s`` (``[2, 1]`` is ``2 s + 1``).

    Returns
    -------
    (ndarray, ndarray)
        ``(poles, zeros)``, complex; a common factor of ``num`` and ``den`` is not cancelled.
    """
    sys = transfer_function(num, den)
    return np.asarray(sys.poles(), dtype=complex), np.asarray(sys.zeros(), dtype=complex)


def pole_stability(poles):
    """Classify a linear system by its poles.

    Returns
    -------
    str
        ``"unstable"`` if any pole lies in the right half-plane or a pole on the imaginary axis is
        repeated (``1/s**2`` gives ``t``, ``1/(s**2 + 1)**2`` gives ``t sin t``); ``"marginally stable"``
        if the rest lie in the left half-plane and those on the axis are simple; else ``"stable"``
        (also for no poles at all).  On-axis and repeated are judged with :data:`AXIS_TOL`.
    """
    p = np.atleast_1d(np.asarray(poles, dtype=complex))
    if p.ndim != 1:
        raise ValueError(f"poles must be a 1-D sequence of complex numbers, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"poles must be finite, got {p}")
    if p.size == 0:
        return "stable"
    tol = AXIS_TOL * max(1.0, float(np.max(np.abs(p))))
    if np.any(p.real > tol):
        return "unstable"
    axis = p[np.abs(p.real) <= tol]
    if axis.size == 0:
        return "stable"
    gaps = np.abs(axis[:, None] - axis[None, :]) + np.diag(np.full(axis.size, np.inf))
    return "unstable" if np.any(gaps <= tol) else "marginally stable"


def _finite_complex(s) -> complex:
    """``s`` as a finite complex number, or ValueError saying what it was."""
    try:
        s = complex(s)
    except (TypeError, ValueError):
        raise ValueError(f"s must be a complex number, got {s!r}") from None
    require_finite("Re(s)", s.real)
    require_finite("Im(s)", s.imag)
    return s


def damping_from_pole(s):
    """Damping ratio and natural frequency of a pole ``s`` (and its conjugate).

    ``s = -zeta omega_n +/- i omega_n sqrt(1 - zeta**2)`` gives ``omega_n = |s|`` and
    ``zeta = -Re(s) / |s|``.  A real pole ``-a`` gives ``zeta = 1`` (``-1`` for ``+a``); a right-half-plane
    pair a negative ``zeta``.  These are ``control.damp``'s conventions.

    Returns
    -------
    (float, float)
        ``(zeta, omega_n)``; ``omega_n`` in rad/s.
    """
    s = _finite_complex(s)
    wn = abs(s)
    if wn == 0.0:
        raise ValueError("s = 0 has no damping ratio (a pole at the origin is a pure integrator)")
    return -s.real / wn, wn


def step_overshoot(s):
    """Overshoot of the unit-step response of the second-order system with poles ``s`` and its conjugate.

    The system is ``G(s) = omega_n**2 / (s**2 + 2 zeta omega_n s + omega_n**2)``, of unit static gain and
    no zeros.  For a complex pair ``s = sigma +/- i omega_d`` its step response
    ``1 - e^(sigma t) (cos(omega_d t) - sigma / omega_d sin(omega_d t))`` first peaks at
    ``t = pi / omega_d``, at ``1 + e^(sigma pi / omega_d)``: the overshoot, as a fraction of the final
    value, is ``exp(pi Re(s) / |Im(s)|) = exp(-pi zeta / sqrt(1 - zeta**2))``.  A real pole is a double
    pole (critical damping) and does not overshoot: 0.

    Parameters
    ----------
    s : complex
        One pole of the pair, in the open left half-plane (a system that does not settle has no
        overshoot).

    Returns
    -------
    float
        ``(peak - final) / final``, in ``[0, 1)``.
    """
    s = _finite_complex(s)
    if not s.real < 0.0:
        raise ValueError(f"s = {s} is not in the open left half-plane: the step response does not settle")
    if s.imag == 0.0:
        return 0.0
    return math.exp(math.pi * s.real / abs(s.imag))


def impulse_response(num, den, t):
    """Inverse Laplace transform of ``num(s) / den(s)`` sampled at times ``t``: the impulse response.

    Parameters
    ----------
    num, den : sequence of float
        Coefficients in descending powers of ``s``; ``num`` of no higher degree than ``den``.
    t : float or array_like
        Times [s], ``>= 0``, in any order.

    Returns
    -------
    float or ndarray
        ``f(t)``, shaped like ``t``.

    Notes
    -----
    When ``num`` and ``den`` have the same degree, ``F = D + (a strictly proper part)`` and ``f`` holds a
    Dirac impulse ``D delta(t)`` that no sample can show; the samples are those of the strictly proper
    part (what ``control.impulse_response`` returns too, with a warning).  A numerator of higher degree
    than the denominator (improper) would need derivatives of ``delta`` and raises ``ValueError``.
    """
    num, den = require_polynomial("num", num), require_polynomial("den", den)
    if num.size > den.size:
        raise ValueError(
            f"improper transfer function: num has degree {num.size - 1} > den degree {den.size - 1}"
        )
    tt = np.asarray(t, dtype=float)
    if tt.ndim > 1:
        raise ValueError(f"t must be a number or a 1-D array of times, got shape {tt.shape}")
    flat = np.atleast_1d(tt)
    if not np.all(np.isfinite(flat)) or np.any(flat < 0.0):
        raise ValueError("t must be finite and non-negative (the transform is one-sided)")

    if num.size == den.size:  # strip the feedthrough D: its delta(t) cannot be sampled
        _, num = np.polydiv(num, den)
        num = np.trim_zeros(num, "f")
    if flat.size == 0:
        return np.zeros(0)
    step = flat[1] - flat[0] if flat.size > 1 else 0.0
    even_from_zero = flat[0] == 0.0 and step > 0.0 and np.allclose(np.diff(flat), step, rtol=1e-9, atol=0.0)
    if num.size == 0 or not np.any(num):
        out = np.zeros_like(flat)
    elif even_from_zero:
        # The usual case, an even grid from 0: python-control's own impulse response.
        out = np.asarray(control.impulse_response(control.tf(num, den), T=flat).outputs, dtype=float)
    else:
        # Scattered times: sample C e^(A t) B of python-control's state-space realisation.
        ss = control.ss(control.tf(num, den))
        A, B, C = (np.asarray(x, dtype=float) for x in (ss.A, ss.B, ss.C))
        out = np.array([(C @ expm(A * ti) @ B).item() for ti in flat])
    return float(out[0]) if tt.ndim == 0 else out
