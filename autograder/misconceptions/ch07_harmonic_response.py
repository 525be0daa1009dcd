"""Wrong answers to the exercises of 07-harmonic-response that feedback can name: the mass-spring-damper
(``course/vibration.py``).
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from . import misconception


@misconception(
    "mck_rhs",
    "the forcing uses sin(omega t) instead of cos(omega t)",
)
def rhs_sin_forcing(t, z, p):
    return [z[1], (p["F0"] * math.sin(p["omega"] * t) - p["c"] * z[1] - p["k"] * z[0]) / p["m"]]


@misconception(
    "mck_rhs",
    "the damping force has the wrong sign: +c*v feeds energy in instead of taking it out",
)
def rhs_damping_sign(t, z, p):
    return [z[1], (p["F0"] * math.cos(p["omega"] * t) + p["c"] * z[1] - p["k"] * z[0]) / p["m"]]


@misconception(
    "mck_rhs",
    "the forces are not divided by the mass m: that is m*x'', not x''",
)
def rhs_no_mass(t, z, p):
    return [z[1], p["F0"] * math.cos(p["omega"] * t) - p["c"] * z[1] - p["k"] * z[0]]


@misconception(
    "mck_rhs",
    "only the forcing is divided by m: the spring and damper terms must be divided by m too",
)
def rhs_only_forcing_over_m(t, z, p):
    return [z[1], p["F0"] / p["m"] * math.cos(p["omega"] * t) - p["c"] * z[1] - p["k"] * z[0]]


@misconception(
    "mck_rhs",
    "the spring force has the wrong sign: +k*x pushes the mass away from equilibrium",
)
def rhs_spring_sign(t, z, p):
    return [z[1], (p["F0"] * math.cos(p["omega"] * t) - p["c"] * z[1] + p["k"] * z[0]) / p["m"]]


@misconception(
    "natural_frequency",
    "k/m without the square root",
)
def wn_no_sqrt(m, k):
    return k / m


@misconception(
    "natural_frequency",
    "sqrt(m/k) instead of sqrt(k/m)",
)
def wn_inverted(m, k):
    return math.sqrt(m / k)


@misconception(
    "natural_frequency",
    "the frequency in Hz (divided by 2 pi) where rad/s are asked for",
)
def wn_hertz(m, k):
    return math.sqrt(k / m) / (2.0 * math.pi)


@misconception(
    "damping_ratio",
    "c/(2k) instead of c/(2 sqrt(k m))",
)
def zeta_c_over_2k(m, c, k):
    return c / (2.0 * k)


@misconception(
    "damping_ratio",
    "the factor 2 is missing: c/sqrt(k m)",
)
def zeta_no_two(m, c, k):
    return c / math.sqrt(k * m)


@misconception(
    "damping_ratio",
    "c/(2m), the decay rate zeta*omega_n, instead of the dimensionless ratio",
)
def zeta_decay_rate(m, c, k):
    return c / (2.0 * m)


@misconception(
    "damping_type",
    "c = 0 is called underdamped: with no damping at all the system is undamped",
)
def type_no_undamped(m, c, k):
    zeta = c / (2.0 * math.sqrt(k * m))
    if abs(zeta - 1.0) <= 1e-9:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"


@misconception(
    "damping_type",
    "underdamped and overdamped swapped (zeta > 1 is the non-oscillating case)",
)
def type_swapped(m, c, k):
    zeta = c / (2.0 * math.sqrt(k * m))
    if zeta == 0.0:
        return "undamped"
    if abs(zeta - 1.0) <= 1e-9:
        return "critically damped"
    return "overdamped" if zeta < 1.0 else "underdamped"


@misconception(
    "damping_type",
    "the critical damping taken as c = 2k instead of c = 2 sqrt(k m)",
)
def type_critical_2k(m, c, k):
    zeta = c / (2.0 * k)
    if zeta == 0.0:
        return "undamped"
    if abs(zeta - 1.0) <= 1e-9:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"


def _roots(m, c, k):
    wn = math.sqrt(k / m)
    zeta = c / (2.0 * math.sqrt(k * m))
    root = cmath.sqrt(zeta * zeta - 1.0)
    return -zeta * wn + wn * root, -zeta * wn - wn * root, zeta, wn


@misconception(
    "free_response",
    "x = c1 e^(lambda1 t) + c2 e^(lambda2 t) used for every case: at critical damping the two roots "
    "coincide, c1 and c2 divide by zero, and the t e^(-omega_n t) solution is missed",
    errata="ch07:1",
)
def free_two_exponentials(t, x0, v0, m, c, k):
    l1, l2, _, _ = _roots(m, c, k)
    tt = np.asarray(t, dtype=float)
    with np.errstate(all="ignore"):
        gap = l2 - l1
        c1 = (x0 * l2 - v0) / gap if gap != 0 else complex("nan")
        c2 = (v0 - x0 * l1) / gap if gap != 0 else complex("nan")
        return np.real(c1 * np.exp(l1 * tt) + c2 * np.exp(l2 * tt))


@misconception(
    "free_response",
    "the oscillation runs at omega_n instead of the damped frequency omega_d = omega_n sqrt(1 - zeta**2)",
)
def free_wn_for_wd(t, x0, v0, m, c, k):
    _, _, zeta, wn = _roots(m, c, k)
    tt = np.asarray(t, dtype=float)
    a = zeta * wn
    return np.exp(-a * tt) * (x0 * np.cos(wn * tt) + (v0 + a * x0) / wn * np.sin(wn * tt))


@misconception(
    "free_response",
    "the sine coefficient is v0/omega_d: the zeta*omega_n*x0 part from differentiating e^(-zeta omega_n t) "
    "is missing",
)
def free_missing_decay_term(t, x0, v0, m, c, k):
    _, _, zeta, wn = _roots(m, c, k)
    tt = np.asarray(t, dtype=float)
    a = zeta * wn
    wd = wn * math.sqrt(max(1.0 - zeta * zeta, 0.0))
    s = np.sin(wd * tt) / wd if wd > 0 else tt
    return np.exp(-a * tt) * (x0 * np.cos(wd * tt) + v0 * s)


@misconception(
    "steady_state_amplitude_phase",
    "the phase from arctan(c omega / (k - m omega**2)) lands in (-pi/2, pi/2): above resonance the lag "
    "is more than pi/2, use atan2",
)
def steady_arctan(m, c, k, F0, omega):
    re, im = k - m * omega**2, c * omega
    phase = math.atan(im / re) if re != 0 else math.pi / 2.0
    return F0 / math.hypot(re, im), phase


@misconception(
    "steady_state_amplitude_phase",
    "the damping term is left out of the amplitude: F0/|k - m omega**2|",
)
def steady_no_damping(m, c, k, F0, omega):
    re = k - m * omega**2
    return F0 / abs(re) if re != 0 else math.inf, math.atan2(c * omega, re)


@misconception(
    "steady_state_amplitude_phase",
    "the static deflection F0/k given as the amplitude at every frequency",
)
def steady_static(m, c, k, F0, omega):
    return F0 / k, math.atan2(c * omega, k - m * omega**2)


def _positive_peaks(t, x):
    """Times and heights of the positive peaks of a free-vibration record, one per damped period.

    Each positive lobe of the record (sign changes counted only beyond 2 % of the largest |x|, so that
    noise at a zero crossing does not split a lobe) gives its largest sample; lobes below 3 % of the
    largest peak are too close to the noise and are left out.
    """
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    big = 0.02 * np.max(np.abs(x))
    peaks, current, best = [], 0, None
    for i, xi in enumerate(x):
        if xi > big and current <= 0:
            current, best = 1, i
        elif xi < -big and current >= 0:
            if current == 1:
                peaks.append(best)
            current = -1
        elif current == 1 and xi > x[best]:
            best = i
    idx = np.array(peaks, dtype=int)
    idx = idx[x[idx] > 0.03 * np.max(x)]
    return t[idx], x[idx]


def _peak_estimate(t, x):
    """(delta, T_d, n): the decrement per period and the period from the first and last positive peak."""
    tp, xp = _positive_peaks(t, x)
    n = tp.size - 1
    return math.log(xp[0] / xp[-1]) / n, (tp[-1] - tp[0]) / n, n


@misconception(
    "log_decrement",
    "zeta = delta / (2 pi): the decrement is 2 pi zeta / sqrt(1 - zeta**2), so zeta = delta / "
    "sqrt(4 pi**2 + delta**2)",
)
def logdec_no_sqrt(t, x):
    delta, period, _ = _peak_estimate(t, x)
    return delta / (2.0 * math.pi), 2.0 * math.pi / period


@misconception(
    "log_decrement",
    "the peaks counted instead of the periods between them: n + 1 peaks span n periods",
)
def logdec_counts_peaks(t, x):
    delta, period, n = _peak_estimate(t, x)
    delta, period = delta * n / (n + 1), period * n / (n + 1)
    return delta / math.sqrt(4.0 * math.pi**2 + delta**2), 2.0 * math.pi / period


@misconception(
    "log_decrement",
    "successive extrema of both signs taken one period apart: they are half a period apart",
)
def logdec_half_periods(t, x):
    delta, period, _ = _peak_estimate(t, x)
    delta, period = delta / 2.0, period / 2.0
    return delta / math.sqrt(4.0 * math.pi**2 + delta**2), 2.0 * math.pi / period


@misconception(
    "log_decrement",
    "the natural frequency omega_n = omega_d / sqrt(1 - zeta**2) returned where the measured damped "
    "frequency omega_d is asked",
)
def logdec_returns_wn(t, x):
    delta, period, _ = _peak_estimate(t, x)
    zeta = delta / math.sqrt(4.0 * math.pi**2 + delta**2)
    return zeta, 2.0 * math.pi / period / math.sqrt(1.0 - zeta**2)


@misconception(
    "log_decrement",
    "the frequency in Hz (1 / T_d) where rad/s (2 pi / T_d) are asked",
)
def logdec_hertz(t, x):
    delta, period, _ = _peak_estimate(t, x)
    return delta / math.sqrt(4.0 * math.pi**2 + delta**2), 1.0 / period


@misconception(
    "transmissibility",
    "the force-excitation magnification 1 / sqrt((1 - r**2)**2 + (2 zeta r)**2): with base excitation the "
    "damper also pushes on the mass, which adds (2 zeta r)**2 to the numerator",
)
def transmissibility_magnification(zeta, r):
    return 1.0 / math.sqrt((1.0 - r * r) ** 2 + (2.0 * zeta * r) ** 2)


@misconception(
    "transmissibility",
    "the factor 2 is missing: zeta r where 2 zeta r belongs",
)
def transmissibility_no_two(zeta, r):
    return math.sqrt((1.0 + (zeta * r) ** 2) / ((1.0 - r * r) ** 2 + (zeta * r) ** 2))


@misconception(
    "transmissibility",
    "the squared ratio: |X/Y|**2 instead of |X/Y| (the square root is missing)",
)
def transmissibility_squared(zeta, r):
    return (1.0 + (2.0 * zeta * r) ** 2) / ((1.0 - r * r) ** 2 + (2.0 * zeta * r) ** 2)
