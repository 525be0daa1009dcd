"""Model of the damping explorer: the forced mass-spring-damper ``m x'' + c x' + k x = F0 cos(omega t)``.

:func:`damping_response` turns parameters into a :class:`DampingResponse`: the two roots of
``m s^2 + c s + k`` (python-control's poles of the state-space system), the damping class and ratio, the
motion ``x(t)`` from ``x(0) = x0``, ``x'(0) = v0``, the resonance curve ``|X/F0|(omega)`` and the
base-excitation transmissibility ``|X/Y|(omega)`` with its isolation region ``omega > sqrt(2) omega_n``.

Everything is python-control's view of the system.  The state ``[x, v]`` obeys ``z' = A z + B F`` with
``A = [[0, 1], [-k/m, -c/m]]`` and ``B = [0, 1/m]``; ``omega_n`` and ``zeta`` come from the poles'
natural frequencies and damping ratios (``StateSpace.damp``): their product is ``omega_n^2`` and the sum of
``zeta_i omega_i`` is ``2 zeta omega_n``, which holds for a complex pair and two real poles alike.  The
motion is the initial-condition response (``control.initial_response``, exact matrix exponentials) of that
system joined to a harmonic oscillator ``u'' = -omega^2 u``, ``u(0) = F0``, ``u'(0) = 0`` that generates
the force, so the transient, the steady state and the undamped resonance ``F0 t sin(omega_n t) / (2 m
omega_n)`` all come out of one linear system.  Amplitude and lag of the steady state, the resonance curve
and the transmissibility are ``control.frequency_response`` of the force-to-displacement and
base-to-displacement transfer functions.

:class:`DampingModel` holds the current parameters for the view: an update with a value physics
forbids (``m <= 0``, ``k <= 0``, ``c < 0``, anything not finite) is refused with a message and the
previous, valid state is kept.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import expm

from dyncourse.systems import MCK
from dyncourse.validation import require_finite, require_nonnegative, require_positive

from .pole_zero_model import _one_blas_thread

__all__ = [
    "CASE_ZETAS",
    "DampingModel",
    "DampingResponse",
    "damping_cases",
    "damping_response",
    "response_span",
]

CASE_ZETAS = {"undamped": 0.0, "underdamped": 0.2, "critically damped": 1.0, "overdamped": 2.0}
"""Damping ratios of the four cases overlaid on request (same m, k, x0, v0 as the current system)."""

DEFAULTS = {**MCK.defaults(), "x0": 0.1, "v0": 0.0}
"""The course's mass-spring-damper (m = 1 kg, c = 0.4 N s/m, k = 4 N/m, F0 = 1 N, omega = 1.5 rad/s) released
from x0 = 0.1 m."""
UNITS = {"m": "kg", "c": "N s/m", "k": "N/m", "x0": "m", "v0": "m/s", "F0": "N", "omega": "rad/s"}

CRITICAL_BAND = 1e-9
"""The label says "critically damped" when ``|zeta - 1|`` is at most this (the course's convention: ``zeta``
from typed-in or rounded ``m, c, k`` is almost never exactly 1, and inside the band the motions of the
three damped cases differ far below anything a plot can show)."""


def response_span(m: float, c: float, k: float, omega: float = 0.0) -> float:
    """A time span [s] that shows the transient dying out and a few forcing periods.

    Six time constants of the slower root, at least 4 and at most 25 natural periods, stretched to three
    forcing periods when the forcing is slower (at most 200 s).
    """
    wn = math.sqrt(k / m)
    a = c / (2.0 * m)
    disc = a * a - wn * wn
    slow = a if disc < 0 else wn * wn / (a + math.sqrt(disc))  # decay rate of the slower root
    period = 2.0 * math.pi / wn
    span = 6.0 / slow if slow > 0 else math.inf
    span = min(max(span, 4.0 * period), 25.0 * period)
    if omega > 0:
        span = max(span, min(3.0 * 2.0 * math.pi / omega, 200.0))
    return span


@dataclass(frozen=True)
class DampingResponse:
    """What the damping explorer shows for one set of parameters.

    Attributes
    ----------
    m, c, k, x0, v0, F0, omega : float
        The parameters (SI units: kg, N s/m, N/m, m, m/s, N, rad/s).
    zeta, omega_n : float
        Damping ratio [-] and natural frequency [rad/s].
    omega_d : float
        Damped natural frequency ``omega_n sqrt(1 - zeta^2)`` [rad/s]; NaN unless ``zeta < 1``.
    label : str
        "undamped" (``c = 0``), "underdamped", "critically damped" (``|zeta - 1| <= CRITICAL_BAND``) or
        "overdamped".
    roots : ndarray of complex, shape (2,)
        Roots of ``m s^2 + c s + k``, the poles of the state-space system (eigenvalues of ``A``) [1/s].
    t, x : ndarray
        Times [s] and displacement [m] from ``x(0) = x0``, ``x'(0) = v0`` under the forcing.
    x_particular : ndarray
        The steady-state part ``X cos(omega t - phi)`` (or the growing resonance solution) [m].
    amplitude, phase : float
        Steady-state ``X`` [m] and lag ``phi`` [rad]; ``inf`` and ``pi/2`` at undamped resonance.
    freq, receptance : ndarray
        Forcing frequencies [rad/s] and ``|X/F0| = 1/sqrt((k - m w^2)^2 + (c w)^2)`` [m/N], python-control's
        frequency response of ``1 / (m s^2 + c s + k)`` (finite: capped at undamped resonance).
    peak_frequency : float or None
        Where the resonance curve peaks, ``omega_n sqrt(1 - 2 zeta^2)``, if ``zeta < 1/sqrt(2)``.
    transmissibility : ndarray
        ``|X/Y|`` at ``freq`` when the base moves as ``Y cos(omega t)`` instead of a force acting: python-control's
        frequency response of ``(c s + k) / (m s^2 + c s + k)`` (capped like ``receptance``).
    gain_at_omega : float
        ``|X/F|`` at the forcing frequency [m/N], ``inf`` at undamped resonance (see
        :attr:`receptance_at_omega`).
    isolation_frequency : float
        ``sqrt(2) omega_n`` [rad/s]: above it ``|X/Y| < 1`` whatever the damping.
    message : str
        What is unusual about this case ("" if nothing).
    """

    m: float
    c: float
    k: float
    x0: float
    v0: float
    F0: float
    omega: float
    zeta: float
    omega_n: float
    omega_d: float
    label: str
    roots: np.ndarray
    t: np.ndarray
    x: np.ndarray
    x_particular: np.ndarray
    amplitude: float
    phase: float
    freq: np.ndarray
    receptance: np.ndarray
    peak_frequency: float | None
    transmissibility: np.ndarray
    isolation_frequency: float
    message: str = ""
    gain_at_omega: float = math.nan

    @property
    def receptance_at_omega(self) -> float:
        """``|X/F0|`` at the current forcing frequency [m/N] (``inf`` at undamped resonance)."""
        return self.gain_at_omega


def _check(m, c, k, x0, v0, F0, omega):
    return (require_positive("m", m), require_nonnegative("c", c), require_positive("k", k),
            require_finite("x0", x0), require_finite("v0", v0), require_nonnegative("F0", F0),
            require_nonnegative("omega", omega))


def _times(t) -> np.ndarray:
    tt = np.asarray(t, dtype=float)
    if tt.ndim > 1:
        raise ValueError(f"t must be a number or a 1-D array of times, got shape {tt.shape}")
    if not np.all(np.isfinite(tt)):
        raise ValueError("t must be finite")
    if np.any(tt < 0.0):
        raise ValueError(f"t must be non-negative (time since release), got min {tt.min()}")
    return tt


def _first_state(A: np.ndarray, z0, t: np.ndarray) -> np.ndarray:
    """First component of ``z(t)`` for ``z' = A z``, ``z(0) = z0``, shaped like ``t``.

    On an even grid from 0 (the usual case) the samples are ``z_j = Phi^j z0`` with python-control's exact
    zero-order-hold discretisation ``Phi = expm(A dt)`` (``StateSpace.sample``), the recursion
    ``control.initial_response`` runs one step at a time; here the powers are applied in ``log2(n)`` blocks
    (``z_(j + 2^i) = Phi^(2^i) z_j``), which gives the same samples without a Python loop over time.
    Other times are sampled with ``expm(A t)`` directly.
    """
    A = np.asarray(A, dtype=float)
    z0 = np.asarray(z0, dtype=float)
    flat = np.atleast_1d(t)
    n = A.shape[0]
    step = flat[1] - flat[0] if flat.size > 1 else 0.0
    if flat.size > 1 and flat[0] == 0.0 and step > 0.0 and np.allclose(np.diff(flat), step, rtol=1e-9, atol=0.0):
        sys = control.ss(A, np.zeros((n, 1)), np.eye(1, n), np.zeros((1, 1)))
        power = np.asarray(sys.sample(step, method="zoh").A, dtype=float)
        z = np.empty((n, flat.size))
        z[:, 0] = z0
        done = 1
        while done < flat.size:
            more = min(done, flat.size - done)
            z[:, done:done + more] = power @ z[:, :more]
            done += more
            if done < flat.size:
                power = power @ power
        out = z[0]
    else:
        out = np.array([(expm(A * ti) @ z0)[0] for ti in flat])
    return out.reshape(np.shape(t))


@dataclass(frozen=True)
class _Oscillator:
    """python-control's picture of one mass-spring-damper and what its poles say about it.

    ``sys`` is ``z' = A z + B F``, ``x = C z`` with ``z = [x, v]``, ``A = [[0, 1], [-k/m, -c/m]]``,
    ``B = [0, 1/m]``, ``C = [1, 0]``.  ``StateSpace.damp`` gives each pole's ``|p_i|`` and ``-Re p_i / |p_i|``;
    ``omega_n^2 = p_1 p_2 = |p_1| |p_2|`` and ``2 zeta omega_n = -(p_1 + p_2)``, whether the poles are a
    complex pair or two real ones.
    """

    sys: control.StateSpace
    roots: np.ndarray
    omega_n: float
    zeta: float
    label: str

    @classmethod
    def of(cls, m: float, c: float, k: float) -> _Oscillator:
        A = np.array([[0.0, 1.0], [-k / m, -c / m]])
        sys = control.ss(A, [[0.0], [1.0 / m]], [[1.0, 0.0]], [[0.0]])
        wn_i, zeta_i, poles = sys.damp()
        wn = math.sqrt(float(np.prod(wn_i)))
        undamped = A[1, 1] == 0.0  # no damper: the poles sit on the imaginary axis
        zeta = 0.0 if undamped else float(np.sum(zeta_i * wn_i)) / (2.0 * wn)
        if undamped:
            label = "undamped"
        elif abs(zeta - 1.0) <= CRITICAL_BAND:
            label = "critically damped"
        else:
            label = "underdamped" if zeta < 1.0 else "overdamped"
        return cls(sys=sys, roots=np.asarray(poles, dtype=complex), omega_n=wn, zeta=zeta, label=label)

    def free(self, t: np.ndarray, x0: float, v0: float) -> np.ndarray:
        """``x(t)`` released from ``x0, v0`` with no force: the initial response of ``sys``."""
        return _first_state(self.sys.A, [x0, v0], t)

    def forced(self, t: np.ndarray, x0: float, v0: float, F0: float, omega: float) -> np.ndarray:
        """``x(t)`` from ``x0, v0`` under ``F0 cos(omega t)``.

        The force is the first state of a generator ``u' = w``, ``w' = -omega^2 u`` started at ``(F0, 0)``
        and fed to ``B``; the joined four-state system is autonomous, so this is its initial response.
        """
        A = np.zeros((4, 4))
        A[:2, :2] = self.sys.A
        A[:2, 2] = np.asarray(self.sys.B, dtype=float)[:, 0]
        A[2, 3], A[3, 2] = 1.0, -omega * omega
        return _first_state(A, [x0, v0, F0, 0.0], t)


def damping_response(m=1.0, c=0.4, k=4.0, x0=0.1, v0=0.0, F0=1.0, omega=1.5, *, t=None,
                     n_freq: int = 600, freq_max: float | None = None) -> DampingResponse:
    """Roots, damping class, motion and resonance curve of ``m x'' + c x' + k x = F0 cos(omega t)``.

    Parameters
    ----------
    m, c, k : float
        Mass [kg] > 0, damping [N s/m] >= 0, stiffness [N/m] > 0.
    x0, v0 : float
        Initial displacement [m] and velocity [m/s].
    F0, omega : float
        Forcing amplitude [N] >= 0 and frequency [rad/s] >= 0.
    t : array_like, optional
        Times [s] (default: :func:`response_span` sampled finely enough for every oscillation in it).
    n_freq : int
        Points of the resonance curve.
    freq_max : float, optional
        Right end of the resonance curve [rad/s] (default ``max(20, 2.5 omega_n, 1.2 omega)``).

    Returns
    -------
    DampingResponse

    Raises
    ------
    ValueError
        For a parameter physics forbids (see :class:`DampingModel` for the refusing variant).
    """
    m, c, k, x0, v0, F0, omega = _check(m, c, k, x0, v0, F0, omega)
    with _one_blas_thread():
        return _response(m, c, k, x0, v0, F0, omega, t, n_freq, freq_max)


def _response(m, c, k, x0, v0, F0, omega, t, n_freq, freq_max) -> DampingResponse:
    osc = _Oscillator.of(m, c, k)
    wn, zeta = osc.omega_n, osc.zeta
    if t is None:
        span = response_span(m, c, k, omega)
        fastest = max(wn, omega)
        n = int(np.clip(20.0 * span * fastest / (2.0 * math.pi), 800, 6000))
        t = np.linspace(0.0, span, n)
    t = _times(t)
    # Force -> displacement and base motion -> displacement, both over m s^2 + c s + k.
    den = [m, c, k]
    curves = control.tf([[[1.0]], [[c, k]]], [[den], [den]])
    message = ""
    x = osc.forced(t, x0, v0, F0, omega)
    if c == 0.0 and math.isclose(omega, wn, rel_tol=1e-12, abs_tol=0.0):
        # Undamped resonance: no steady state; the forced part from rest is F0 t sin(wn t) / (2 m wn).
        gain = math.inf
        amplitude, phase = (math.inf if F0 > 0.0 else 0.0), 0.5 * math.pi
        xp = osc.forced(t, 0.0, 0.0, F0, omega)
        if F0 > 0.0:
            message = ("undamped and forced at its natural frequency: no steady state, the amplitude grows "
                       "linearly without bound (x_p = F0 t sin(omega_n t) / (2 m omega_n))")
    else:
        g = complex(np.asarray(control.frequency_response(curves, [omega], squeeze=False).complex)[0, 0, 0])
        gain = abs(g)
        # G(i omega) = 1 / (k - m omega^2 + i c omega) has its angle in [-pi, 0]: the lag is its size.
        amplitude, phase = F0 * gain, abs(math.atan2(g.imag, g.real))
        xp = amplitude * np.cos(omega * t - phase)
        if c == 0.0 and F0 > 0.0:
            message = "undamped: the free oscillation never dies out, so x(t) never settles to the steady state"
    fmax = freq_max if freq_max is not None else max(20.0, 2.5 * wn, 1.2 * omega)
    freq = np.linspace(0.0, fmax, n_freq)
    with warnings.catch_warnings():  # undamped: the grid may hit the pole at omega_n (inf, capped below)
        warnings.simplefilter("ignore", RuntimeWarning)
        mags = np.asarray(control.frequency_response(curves, freq, squeeze=False).magnitude, dtype=float)
    rec, base = mags[0, 0], mags[1, 0]
    # Cap the undamped peak (infinite at omega_n) so it can be drawn on a log scale.
    cap = 1e3 / k
    rec = np.where(np.isfinite(rec), np.minimum(rec, cap), cap)
    base = np.where(np.isfinite(base), np.minimum(base, 1e3), 1e3)
    omega_d = wn * math.sqrt(1.0 - zeta * zeta) if zeta < 1.0 else math.nan
    peak = wn * math.sqrt(1.0 - 2.0 * zeta * zeta) if zeta < 1.0 / math.sqrt(2.0) else None
    return DampingResponse(
        m=m, c=c, k=k, x0=x0, v0=v0, F0=F0, omega=omega, zeta=zeta, omega_n=wn, omega_d=omega_d,
        label=osc.label, roots=osc.roots, t=t, x=x, x_particular=xp, amplitude=amplitude, phase=phase,
        freq=freq, receptance=rec, peak_frequency=peak, transmissibility=base,
        isolation_frequency=math.sqrt(2.0) * wn, message=message, gain_at_omega=gain,
    )


def damping_cases(m, k, x0, v0, t) -> dict[str, dict]:
    """The free motion from ``x0, v0`` for each of the four damping cases, with the same ``m`` and ``k``.

    Parameters
    ----------
    m, k : float
        Mass [kg] > 0 and stiffness [N/m] > 0.
    x0, v0 : float
        Initial displacement [m] and velocity [m/s].
    t : array_like
        Times [s], ``>= 0``.

    Returns
    -------
    dict
        Case name -> ``{"zeta", "c", "label", "x", "roots"}``; ``label`` is the damping class of that ``c``.
    """
    m, k = require_positive("m", m), require_positive("k", k)
    x0, v0 = require_finite("x0", x0), require_finite("v0", v0)
    t = _times(t)
    out = {}
    with _one_blas_thread():
        for name, zeta in CASE_ZETAS.items():
            c = 2.0 * zeta * math.sqrt(k * m)
            osc = _Oscillator.of(m, c, k)
            out[name] = {"zeta": zeta, "c": c, "label": osc.label, "x": osc.free(t, x0, v0), "roots": osc.roots}
    return out


class DampingModel:
    """The explorer's current parameters; refuses what physics forbids instead of raising.

    Parameters
    ----------
    **params
        Any of ``m, c, k, x0, v0, F0, omega`` (defaults: the course's MCK values, x0 = 0.1 m).

    Raises
    ------
    ValueError
        If the initial parameters are invalid (later updates refuse instead).
    """

    def __init__(self, **params):
        unknown = set(params) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"unknown parameter(s) {sorted(unknown)}; known: {sorted(DEFAULTS)}")
        self.params = {**DEFAULTS, **{k: float(v) for k, v in params.items()}}
        _check(**self.params)
        self.message = ""
        self._cache: DampingResponse | None = None

    def update(self, **changes) -> str:
        """Change parameters; return ``""``, or the reason for refusing (the model is then unchanged)."""
        unknown = set(changes) - set(DEFAULTS)
        if unknown:
            self.message = f"refused: unknown parameter(s) {sorted(unknown)}"
            return self.message
        trial = {**self.params, **changes}
        try:
            checked = _check(**trial)
        except ValueError as exc:
            self.message = f"refused: {exc}"
            return self.message
        self.params = dict(zip(("m", "c", "k", "x0", "v0", "F0", "omega"), checked, strict=True))
        self._cache = None
        self.message = ""
        return ""

    def set_zeta_omega_n(self, zeta, omega_n) -> str:
        """Choose ``c`` and ``k`` for a damping ratio ``zeta >= 0`` and natural frequency ``omega_n > 0``."""
        try:
            zeta, wn = require_nonnegative("zeta", zeta), require_positive("omega_n", omega_n)
        except ValueError as exc:
            self.message = f"refused: {exc}"
            return self.message
        m = self.params["m"]
        return self.update(c=2.0 * zeta * m * wn, k=m * wn * wn)

    def response(self) -> DampingResponse:
        """The current :class:`DampingResponse` (cached until the next accepted update)."""
        if self._cache is None:
            self._cache = damping_response(**self.params)
        return self._cache

    def cases(self) -> dict[str, dict]:
        """:func:`damping_cases` for the current ``m, k, x0, v0`` on the current time grid."""
        p = self.params
        return damping_cases(p["m"], p["k"], p["x0"], p["v0"], self.response().t)
