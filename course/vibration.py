"""The mass-spring-damper (chapter 07-harmonic-response; the guide's section 2.9).

``m x'' + c x' + k x = F0 cos(omega t)``, ``x`` the displacement from equilibrium.  Dividing by ``m``
gives ``x'' + 2 zeta omega_n x' + omega_n**2 x = (F0 / m) cos(omega t)`` with the natural frequency
``omega_n = sqrt(k / m)`` and the damping ratio ``zeta = c / (2 sqrt(k m))``.  Trying ``x = e^(lambda t)``
in the free equation gives ``lambda = -zeta omega_n +/- omega_n sqrt(zeta**2 - 1)``:

* ``zeta = 0``: undamped, ``lambda = +/- i omega_n``, oscillation that never decays;
* ``0 < zeta < 1``: underdamped, a decaying oscillation at ``omega_d = omega_n sqrt(1 - zeta**2)``;
* ``zeta = 1``: critically damped, a repeated root ``-omega_n``; ``x = (A + B t) e^(-omega_n t)``;
* ``zeta > 1``: overdamped, two negative real roots.

Critically and overdamped motions do not oscillate, but they can still pass through equilibrium once
when started towards it fast enough.  ``SKETCH`` below draws the system.
"""

from __future__ import annotations

import math

import numpy as np

from .model import Model, Parameter, State
from .validation import as_state, require_finite, require_nonnegative, require_params, require_positive

__all__ = [
    "CRITICAL_RTOL",
    "MCK",
    "STATE_NAMES",
    "damping_ratio",
    "damping_type",
    "free_response",
    "mck_jacobian",
    "mck_rhs",
    "natural_frequency",
    "steady_state_amplitude_phase",
]

STATE_NAMES = ("x", "v")

CRITICAL_RTOL = 1e-9
"""``damping_type`` calls a system critically damped when ``|zeta - 1| <= CRITICAL_RTOL``.

``zeta`` computed from measured or typed-in ``m, c, k`` is almost never exactly 1 in floating point
(``c = 2 sqrt(k m)`` is itself rounded), so exact equality would make the class depend on rounding.
Inside this band the three closed forms differ by about ``|zeta - 1| (omega_n t)**2``, far below
anything a plot or a measurement can show.
"""

SKETCH = r"""
   |/|        k                 F(t) = F0 cos(omega t)
   |/|----/\/\/\/\----+-----+   ---->
   |/|                |  m  |
   |/|-----[==  ]-----+-----+
   |/|        c        ------> x  (from equilibrium)
"""


def _mck(m, c, k) -> tuple[float, float, float]:
    return require_positive("m", m), require_nonnegative("c", c), require_positive("k", k)


def mck_rhs(t, z, p):
    """Right-hand side of the forced mass-spring-damper.

    Parameters
    ----------
    t : float
        Time [s].
    z : array_like, shape (2,)
        ``[x, v]``: displacement from equilibrium [m] and velocity [m/s].
    p : dict
        ``{"m": mass [kg] > 0, "c": damping [N s/m] >= 0, "k": stiffness [N/m] > 0,
        "F0": force amplitude [N], "omega": forcing frequency [rad/s]}``.

    Returns
    -------
    ndarray, shape (2,)
        ``[v, (F0 cos(omega t) - c v - k x) / m]``.
    """
    x, v = as_state(z, STATE_NAMES)
    q = require_params(p, ("m", "c", "k", "F0", "omega"), positive=("m", "k"), nonnegative=("c",))
    t = require_finite("t", t)
    force = q["F0"] * math.cos(q["omega"] * t) - q["c"] * v - q["k"] * x
    return np.array([v, force / q["m"]])


def mck_jacobian(t, z, p):
    """Jacobian of :func:`mck_rhs`: the constant matrix ``[[0, 1], [-k/m, -c/m]]``."""
    q = require_params(p, ("m", "c", "k"), positive=("m", "k"), nonnegative=("c",))
    return np.array([[0.0, 1.0], [-q["k"] / q["m"], -q["c"] / q["m"]]])


def natural_frequency(m, k):
    """Undamped natural frequency ``omega_n = sqrt(k / m)`` [rad/s] (not Hz: divide by 2 pi for that)."""
    m, k = require_positive("m", m), require_positive("k", k)
    return math.sqrt(k / m)


def damping_ratio(m, c, k):
    """Damping ratio ``zeta = c / c_crit``, the critical damping being ``c_crit = 2 sqrt(k m)`` [-]."""
    m, c, k = _mck(m, c, k)
    return c / (2.0 * math.sqrt(k * m))


def damping_type(m, c, k):
    """Classify the free response by its damping ratio.

    Returns
    -------
    str
        ``"undamped"`` if ``c == 0``; ``"critically damped"`` if ``|zeta - 1| <= CRITICAL_RTOL`` (see
        there why a tolerance); otherwise ``"underdamped"`` (``zeta < 1``) or ``"overdamped"``.
    """
    zeta = damping_ratio(m, c, k)
    if zeta == 0.0:
        return "undamped"
    if abs(zeta - 1.0) <= CRITICAL_RTOL:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"


def free_response(t, x0, v0, m, c, k):
    """Displacement of the unforced system released with ``x(0) = x0``, ``x'(0) = v0``, in closed form.

    Every case is one formula, ``x(t) = e^(-a t) [x0 C(t) + (v0 + a x0) S(t)]`` with ``a = zeta omega_n``
    and ``C'' = (a**2 - omega_n**2) C``, ``C(0) = 1, C'(0) = 0``, ``S(0) = 0, S'(0) = 1``:

    * underdamped: ``C = cos(omega_d t)``, ``S = sin(omega_d t) / omega_d``;
    * critically damped: ``C = 1``, ``S = t``;
    * overdamped: ``C = cosh(g t)``, ``S = sinh(g t) / g`` with ``g = omega_n sqrt(zeta**2 - 1)``.

    ``S`` tends smoothly to ``t`` as ``omega_d`` or ``g`` tends to 0, so the answer stays accurate next to
    ``zeta = 1`` (no difference of two nearly equal exponentials divided by their small gap, as in the
    ``c1 e^(lambda1 t) + c2 e^(lambda2 t)`` form).  The overdamped branch is written with the slow root
    and ``expm1`` so that it neither cancels for small ``g`` nor overflows for large ``t``.

    Parameters
    ----------
    t : float or array_like
        Times [s], ``t >= 0``.
    x0, v0 : float
        Initial displacement [m] and velocity [m/s].
    m, c, k : float
        Mass > 0, damping >= 0, stiffness > 0.

    Returns
    -------
    float or ndarray
        ``x(t)`` [m], shaped like ``t``.
    """
    m, c, k = _mck(m, c, k)
    x0, v0 = require_finite("x0", x0), require_finite("v0", v0)
    tt = np.asarray(t, dtype=float)
    if not np.all(np.isfinite(tt)):
        raise ValueError("t must be finite")
    if np.any(tt < 0.0):
        raise ValueError(f"t must be non-negative (time since release), got min {tt.min()}")

    wn = math.sqrt(k / m)
    a = c / (2.0 * m)  # = zeta * omega_n
    disc = a * a - wn * wn  # = omega_n**2 (zeta**2 - 1)
    b = v0 + a * x0
    if disc < 0.0:
        wd = math.sqrt(-disc)
        x = np.exp(-a * tt) * (x0 * np.cos(wd * tt) + b * np.sin(wd * tt) / wd)
    elif disc == 0.0:
        x = np.exp(-a * tt) * (x0 + b * tt)
    else:
        g = math.sqrt(disc)
        slow = wn * wn / (a + g)  # = a - g without cancellation: the slower decay rate
        e = np.expm1(-2.0 * g * tt)  # e^(-2 g t) - 1
        # e^(-a t) cosh(g t) = e^(-slow t) (1 + e^(-2 g t)) / 2
        # e^(-a t) sinh(g t) = e^(-slow t) (1 - e^(-2 g t)) / 2
        x = np.exp(-slow * tt) * (x0 * (1.0 + 0.5 * e) - b * e / (2.0 * g))
    return float(x) if x.ndim == 0 else x


def steady_state_amplitude_phase(m, c, k, F0, omega):
    """Amplitude and phase lag of the steady response ``x_ss = X cos(omega t - phi)``.

    ``X = F0 / sqrt((k - m omega**2)**2 + (c omega)**2)`` and ``phi = atan2(c omega, k - m omega**2)``:
    the lag runs from 0 (slow forcing, in phase) through pi/2 (at ``omega = omega_n``) to pi (fast
    forcing, in anti-phase).  With ``c = 0`` this is the particular solution (the free oscillation then
    never dies out) and the lag jumps from 0 to pi at resonance, where no steady state exists.

    Parameters
    ----------
    m, c, k : float
        Mass > 0, damping >= 0, stiffness > 0.
    F0 : float
        Force amplitude [N], >= 0.
    omega : float
        Forcing frequency [rad/s], >= 0.

    Returns
    -------
    (float, float)
        ``X`` [m] and ``phi`` [rad] in ``[0, pi]``.
    """
    m, c, k = _mck(m, c, k)
    F0, omega = require_nonnegative("F0", F0), require_nonnegative("omega", omega)
    re, im = k - m * omega**2, c * omega
    if re == 0.0 and im == 0.0:
        raise ValueError("no steady state: with c = 0, forcing at omega = sqrt(k/m) grows without bound")
    return F0 / math.hypot(re, im), math.atan2(im, re)


def _sample_state(rng, p):
    wn = math.sqrt(p["k"] / p["m"])
    return np.array([rng.uniform(-1.0, 1.0), rng.uniform(-wn, wn)])


MCK = Model(
    name="mass-spring-damper",
    rhs=mck_rhs,
    states=(
        State("x", "m", "displacement from equilibrium"),
        State("v", "m/s", "velocity"),
    ),
    parameters=(
        Parameter("m", 1.0, "kg", 0.1, 10.0, "mass"),
        Parameter("c", 0.4, "N s/m", 0.0, 10.0, "viscous damping coefficient"),
        Parameter("k", 4.0, "N/m", 0.5, 100.0, "spring stiffness"),
        Parameter("F0", 1.0, "N", 0.0, 10.0, "forcing amplitude"),
        Parameter("omega", 1.5, "rad/s", 0.0, 20.0, "forcing frequency"),
    ),
    sample_state=_sample_state,
    jacobian=mck_jacobian,
    sketch=SKETCH,
)
"""The forced mass-spring-damper; energy is conserved only when ``c = F0 = 0``, so no invariant is listed."""
