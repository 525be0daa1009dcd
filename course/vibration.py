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

from dyncourse import systems
from dyncourse.validation import as_state, require_finite, require_nonnegative, require_params, require_positive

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
    "free_vibration_record",
    "log_decrement",
    "steady_state_amplitude_phase",
    "transmissibility",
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
    k = require_finite("k", k)
    if k <= 0.0:
        # Not a damping case at all: with k < 0 the "spring" pushes the mass away from equilibrium and
        # m s^2 + c s + k has a real positive root, so every motion but one diverges (the guide's 2.9).
        raise ValueError(
            f"k must be positive, got {k}: with k <= 0 the spring does not pull the mass back, a root of "
            "m s^2 + c s + k is >= 0 and the motion is unstable (it diverges), which is none of the four "
            "damping cases"
        )
    return require_positive("m", m), require_nonnegative("c", c), k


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

    Raises
    ------
    ValueError
        If ``k <= 0``: the system is then unstable (a real root ``>= 0``), not one of the four cases;
        also if ``m <= 0`` or ``c < 0``.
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


RECORD_NOISE = 2e-4
"""Standard deviation of the measurement noise of :func:`free_vibration_record`, as a fraction of ``x0``."""

RECORD_SAMPLES_PER_PERIOD = 200
"""Samples per damped period in :func:`free_vibration_record`."""


def free_vibration_record(rng, zeta, omega_n, x0, *, noise=RECORD_NOISE, min_envelope=0.05, max_periods=10.0):
    """A simulated measurement: a release from rest at ``x0``, sampled, with additive Gaussian noise.

    The noise model: ``x_measured = x(t_i) + e_i`` with independent ``e_i ~ N(0, (noise * |x0|)**2)``,
    ``RECORD_SAMPLES_PER_PERIOD`` equally spaced samples per damped period, from ``t = 0`` until the
    envelope ``|x0| e^(-zeta omega_n t)`` has fallen to ``min_envelope * |x0|`` (but at least two
    and a half periods and at most ``max_periods``).

    Parameters
    ----------
    rng : numpy.random.Generator
        Source of the noise (seed it for a reproducible record).
    zeta : float
        Damping ratio, ``0 < zeta < 1``.
    omega_n : float
        Natural frequency, rad/s, > 0.
    x0 : float
        Initial displacement, m (non-zero).

    Returns
    -------
    (ndarray, ndarray)
        Sample times ``t`` [s] and measured displacements ``x`` [m].
    """
    zeta, omega_n, x0 = require_finite("zeta", zeta), require_positive("omega_n", omega_n), require_finite("x0", x0)
    if not 0.0 < zeta < 1.0:
        raise ValueError(f"a free-vibration record needs an underdamped system, 0 < zeta < 1, got {zeta}")
    if x0 == 0.0:
        raise ValueError("x0 must be non-zero: released at equilibrium the mass never moves")
    wd = omega_n * math.sqrt(1.0 - zeta * zeta)
    period = 2.0 * math.pi / wd
    periods = min(max_periods, max(2.5, math.log(1.0 / min_envelope) / (zeta * omega_n * period)))
    t = np.arange(0.0, periods * period, period / RECORD_SAMPLES_PER_PERIOD)
    a = zeta * omega_n
    x = np.exp(-a * t) * x0 * (np.cos(wd * t) + a / wd * np.sin(wd * t))
    return t, x + rng.normal(0.0, noise * abs(x0), t.size)


def _extrema(t, x):
    """Times and absolute values of the extrema of an oscillating record, one per half cycle.

    The record is cut into lobes where its sign changes; the sign only counts as changed when ``|x|``
    exceeds 2 % of the largest ``|x|``, so noise about a zero crossing cannot start a lobe of its own.
    Each lobe contributes its largest ``|x|``; a lobe cut off by the end of the record is left out.
    """
    big = 0.02 * np.max(np.abs(x))
    sign = np.zeros(x.size, dtype=int)
    current = 0
    for i, xi in enumerate(x):
        if xi > big:
            current = 1
        elif xi < -big:
            current = -1
        sign[i] = current
    edges = np.concatenate([[0], np.nonzero(np.diff(sign))[0] + 1, [x.size]])
    peaks = [lo + int(np.argmax(sign[lo] * x[lo:hi])) for lo, hi in zip(edges[:-1], edges[1:], strict=True)
             if sign[lo] != 0]
    if peaks and peaks[-1] == x.size - 1:
        peaks = peaks[:-1]
    idx = np.array(peaks, dtype=int)
    return t[idx], np.abs(x[idx])


def log_decrement(t, x):
    """Damping ratio and damped frequency estimated from a sampled free-vibration record.

    The logarithmic decrement ``delta = ln(x_k / x_(k+1))`` between successive peaks one damped period
    apart is ``zeta omega_n T_d = 2 pi zeta / sqrt(1 - zeta**2)``, so ``zeta = delta / sqrt(4 pi**2 +
    delta**2)``; the damped frequency is ``omega_d = 2 pi / T_d``.  Here the extrema of every half cycle
    (both signs) give a first estimate (straight-line fits of ``ln|x|`` and of the extremum times
    against the half-cycle count, using the extrema above 3 % of the largest), which a least-squares
    fit of ``e^(-a t) (A cos(omega_d t) + B sin(omega_d t))`` to the whole record then refines; the fit
    uses every sample, so the answer is as good as the noise allows and serves as the yardstick for
    peak-by-peak estimates.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times [s], increasing.
    x : array_like, shape (N,)
        Measured displacement [m] about the equilibrium, an underdamped free vibration.

    Returns
    -------
    (float, float)
        ``zeta`` [-] and ``omega_d`` [rad/s].
    """
    from scipy.optimize import least_squares

    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    if t.ndim != 1 or t.shape != x.shape or t.size < 8:
        raise ValueError("t and x must be 1-D arrays of the same length (at least 8 samples)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        raise ValueError("t and x must be finite")
    tp, amp = _extrema(t, x)
    keep = amp > 0.03 * np.max(np.abs(x))
    tp, amp = tp[keep], amp[keep]
    if tp.size < 2:
        raise ValueError("the record holds fewer than two clear extrema: no decrement can be measured")
    count = np.arange(tp.size)
    half_decrement = -np.polyfit(count, np.log(amp), 1)[0]
    half_period = np.polyfit(count, tp, 1)[0]
    wd0, a0 = math.pi / half_period, half_decrement / half_period

    t0 = t - t[0]

    def residual(q):
        a, wd, ca, sb = q
        return np.exp(-a * t0) * (ca * np.cos(wd * t0) + sb * np.sin(wd * t0)) - x

    fit = least_squares(residual, [a0, wd0, x[0], 0.0], x_scale=[max(abs(a0), 1e-3 * wd0), wd0, 1.0, 1.0])
    a, wd = float(fit.x[0]), abs(float(fit.x[1]))
    return a / math.hypot(a, wd), wd


def transmissibility(zeta, r):
    """Displacement transmissibility of base excitation, ``|X / Y|`` at frequency ratio ``r``.

    The base moves as ``y = Y cos(omega t)``; the spring and damper act on the relative motion, so
    ``m x'' + c (x' - y') + k (x - y) = 0`` and ``X / Y = (k + i c omega) / (k - m omega**2 + i c omega)``,
    whose modulus with ``r = omega / omega_n`` is

    ``sqrt((1 + (2 zeta r)**2) / ((1 - r**2)**2 + (2 zeta r)**2))``.

    It is 1 at ``r = 0`` and at ``r = sqrt(2)`` for every ``zeta``, and below 1 (isolation) only for
    ``r > sqrt(2)``, where more damping makes the isolation *worse*.

    Parameters
    ----------
    zeta : float
        Damping ratio, >= 0.
    r : float or array_like
        Frequency ratio ``omega / omega_n``, >= 0.

    Returns
    -------
    float or ndarray
        ``|X / Y|``, shaped like ``r``.
    """
    zeta = require_nonnegative("zeta", zeta)
    rr = np.asarray(r, dtype=float)
    if not np.all(np.isfinite(rr)) or np.any(rr < 0.0):
        raise ValueError("r must be finite and non-negative")
    num = 1.0 + (2.0 * zeta * rr) ** 2
    den = (1.0 - rr * rr) ** 2 + (2.0 * zeta * rr) ** 2
    if np.any(den == 0.0):
        raise ValueError("no steady state: an undamped system driven at r = 1 grows without bound")
    out = np.sqrt(num / den)
    return float(out) if out.ndim == 0 else out


def _sample_state(rng, p):
    wn = math.sqrt(p["k"] / p["m"])
    return np.array([rng.uniform(-1.0, 1.0), rng.uniform(-wn, wn)])


MCK = systems.MCK.model(
    rhs=mck_rhs,
    sample_state=_sample_state,
    jacobian=mck_jacobian,
    sketch=SKETCH,
)
"""The forced mass-spring-damper; energy is conserved only when ``c = F0 = 0``, so no invariant is listed."""
