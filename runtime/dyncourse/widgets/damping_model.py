"""Model of the damping explorer: the forced mass-spring-damper ``m x'' + c x' + k x = F0 cos(omega t)``.

:func:`damping_response` turns parameters into a :class:`DampingResponse`: the two roots of
``m s^2 + c s + k`` (python-control's poles of ``X/F``), the damping class and ratio, the motion ``x(t)``
from ``x(0) = x0``, ``x'(0) = v0``, the resonance curve ``|X/F0|(omega)`` and the base-excitation
transmissibility ``|X/Y|(omega)`` with its isolation region ``omega > sqrt(2) omega_n``.

The motion is the course's closed forms: the steady state ``X cos(omega t - phi)``
(``course.vibration.steady_state_amplitude_phase``) plus the free response
(``course.vibration.free_response``) that makes up the difference in initial conditions.  For
``c = 0`` forced exactly at ``omega_n`` there is no steady state; the particular solution is then
``F0 t sin(omega_n t) / (2 m omega_n)``, which grows without bound, and the response says so.

:class:`DampingModel` holds the current parameters for the view: an update with a value physics
forbids (``m <= 0``, ``k <= 0``, ``c < 0``, anything not finite) is refused with a message and the
previous, valid state is kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from course.laplace import mck_transfer_function
from dyncourse.validation import require_finite, require_nonnegative, require_positive
from course.vibration import (
    MCK,
    damping_ratio,
    damping_type,
    free_response,
    natural_frequency,
    steady_state_amplitude_phase,
)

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
        ``course.vibration.damping_type``: "undamped", "underdamped", "critically damped", "overdamped".
    roots : ndarray of complex, shape (2,)
        Roots of ``m s^2 + c s + k`` (the poles of ``X/F``) [1/s].
    t, x : ndarray
        Times [s] and displacement [m] from ``x(0) = x0``, ``x'(0) = v0`` under the forcing.
    x_particular : ndarray
        The steady-state part ``X cos(omega t - phi)`` (or the growing resonance solution) [m].
    amplitude, phase : float
        Steady-state ``X`` [m] and lag ``phi`` [rad]; ``inf`` and ``pi/2`` at undamped resonance.
    freq, receptance : ndarray
        Forcing frequencies [rad/s] and ``|X/F0| = 1/sqrt((k - m w^2)^2 + (c w)^2)`` [m/N] (finite:
        capped at undamped resonance).
    peak_frequency : float or None
        Where the resonance curve peaks, ``omega_n sqrt(1 - 2 zeta^2)``, if ``zeta < 1/sqrt(2)``.
    transmissibility : ndarray
        ``|X/Y|`` at ``freq`` when the base moves as ``Y cos(omega t)`` instead of a force acting: python-control's
        frequency response of ``(c s + k) / (m s^2 + c s + k)`` (capped like ``receptance``).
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

    @property
    def receptance_at_omega(self) -> float:
        """``|X/F0|`` at the current forcing frequency [m/N] (``inf`` at undamped resonance)."""
        re, im = self.k - self.m * self.omega**2, self.c * self.omega
        return math.inf if re == 0.0 and im == 0.0 else 1.0 / math.hypot(re, im)


def _check(m, c, k, x0, v0, F0, omega):
    return (require_positive("m", m), require_nonnegative("c", c), require_positive("k", k),
            require_finite("x0", x0), require_finite("v0", v0), require_nonnegative("F0", F0),
            require_nonnegative("omega", omega))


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
    wn, zeta, label = natural_frequency(m, k), damping_ratio(m, c, k), damping_type(m, c, k)
    if t is None:
        span = response_span(m, c, k, omega)
        fastest = max(wn, omega)
        n = int(np.clip(20.0 * span * fastest / (2.0 * math.pi), 800, 6000))
        t = np.linspace(0.0, span, n)
    t = np.asarray(t, dtype=float)
    roots = np.asarray(mck_transfer_function(m, c, k).poles(), dtype=complex)
    message = ""
    if c == 0.0 and F0 > 0.0 and math.isclose(omega, wn, rel_tol=1e-12, abs_tol=0.0):
        # Undamped resonance: x_p = F0 t sin(wn t) / (2 m wn), with x_p(0) = x_p'(0) = 0.
        amplitude, phase = math.inf, 0.5 * math.pi
        xp = F0 * t * np.sin(wn * t) / (2.0 * m * wn)
        x = free_response(t, x0, v0, m, c, k) + xp
        message = ("undamped and forced at its natural frequency: no steady state, the amplitude grows "
                   "linearly without bound (x_p = F0 t sin(omega_n t) / (2 m omega_n))")
    else:
        amplitude, phase = steady_state_amplitude_phase(m, c, k, F0, omega)
        xp = amplitude * np.cos(omega * t - phase)
        # x_p(0) = X cos(phi), x_p'(0) = X omega sin(phi): the free part starts from what is left over.
        x = free_response(t, x0 - amplitude * math.cos(phase), v0 - amplitude * omega * math.sin(phase),
                          m, c, k) + xp
        if c == 0.0 and F0 > 0.0:
            message = "undamped: the free oscillation never dies out, so x(t) never settles to the steady state"
    fmax = freq_max if freq_max is not None else max(20.0, 2.5 * wn, 1.2 * omega)
    freq = np.linspace(0.0, fmax, n_freq)
    with np.errstate(divide="ignore", invalid="ignore"):
        rec = np.asarray(control.frequency_response(mck_transfer_function(m, c, k), freq).magnitude,
                         dtype=float).ravel()
        base = np.asarray(control.frequency_response(control.tf([c, k], [m, c, k]), freq).magnitude,
                          dtype=float).ravel()
    # Cap the undamped peak (infinite at omega_n) so it can be drawn on a log scale.
    cap = 1e3 / k
    rec = np.where(np.isfinite(rec), np.minimum(rec, cap), cap)
    base = np.where(np.isfinite(base), np.minimum(base, 1e3), 1e3)
    omega_d = wn * math.sqrt(1.0 - zeta * zeta) if zeta < 1.0 else math.nan
    peak = wn * math.sqrt(1.0 - 2.0 * zeta * zeta) if zeta < 1.0 / math.sqrt(2.0) else None
    return DampingResponse(
        m=m, c=c, k=k, x0=x0, v0=v0, F0=F0, omega=omega, zeta=zeta, omega_n=wn, omega_d=omega_d,
        label=label, roots=roots, t=t, x=x, x_particular=xp, amplitude=amplitude, phase=phase,
        freq=freq, receptance=rec, peak_frequency=peak, transmissibility=base,
        isolation_frequency=math.sqrt(2.0) * wn, message=message,
    )


def damping_cases(m, k, x0, v0, t) -> dict[str, dict]:
    """The free motion from ``x0, v0`` for each of the four damping cases, with the same ``m`` and ``k``.

    Returns
    -------
    dict
        Case name -> ``{"zeta", "c", "label", "x", "roots"}``; ``label`` is ``damping_type`` of that ``c``.
    """
    m, k = require_positive("m", m), require_positive("k", k)
    out = {}
    for name, zeta in CASE_ZETAS.items():
        c = 2.0 * zeta * math.sqrt(k * m)
        out[name] = {
            "zeta": zeta, "c": c, "label": damping_type(m, c, k),
            "x": free_response(t, x0, v0, m, c, k),
            "roots": np.asarray(mck_transfer_function(m, c, k).poles(), dtype=complex),
        }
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
