"""Wrong answers to the exercises of 06-laplace-poles that feedback can name: transfer functions, poles and
zeros, the impulse response (``course/laplace.py``).
"""

from __future__ import annotations

import math

import control
import numpy as np

from . import misconception


@misconception(
    "mck_transfer_function",
    "coefficients in ascending powers: [k, c, m] makes k s**2 + c s + m",
)
def tf_ascending(m, c, k):
    return control.tf([1.0], [k, c, m])


@misconception(
    "mck_transfer_function",
    "the mass left out of the denominator: 1/(s**2 + c s + k)",
)
def tf_no_mass(m, c, k):
    return control.tf([1.0], [1.0, c, k])


@misconception(
    "mck_transfer_function",
    "numerator and denominator swapped: F/X = m s**2 + c s + k, not X/F",
)
def tf_inverted(m, c, k):
    return control.tf([m, c, k], [1.0])


@misconception(
    "poles_and_zeros",
    "poles and zeros swapped: poles are the roots of the denominator",
)
def pz_swapped(num, den):
    return np.roots(num).astype(complex), np.roots(den).astype(complex)


@misconception(
    "poles_and_zeros",
    "coefficients read in ascending powers: the roots come out as reciprocals",
)
def pz_ascending(num, den):
    return np.roots(np.asarray(den, dtype=float)[::-1]).astype(complex), np.roots(
        np.asarray(num, dtype=float)[::-1]
    ).astype(complex)


@misconception(
    "pole_stability",
    "poles on the imaginary axis called stable: their oscillation never decays, that is marginal stability",
)
def stability_axis_is_stable(poles):
    p = np.asarray(poles, dtype=complex)
    return "unstable" if np.any(p.real > 1e-9) else "stable"


@misconception(
    "pole_stability",
    "repeated poles on the imaginary axis called marginally stable: 1/s**2 or 1/(s**2 + 1)**2 grow like t",
)
def stability_repeated_marginal(poles):
    p = np.asarray(poles, dtype=complex)
    if np.any(p.real > 1e-6):
        return "unstable"
    return "marginally stable" if np.any(np.abs(p.real) <= 1e-6) else "stable"


@misconception(
    "pole_stability",
    "the half-planes swapped: poles with positive real part are the unstable ones",
)
def stability_half_planes_swapped(poles):
    p = np.asarray(poles, dtype=complex)
    if np.any(p.real < -1e-6):
        return "unstable"
    return "marginally stable" if np.any(np.abs(p.real) <= 1e-6) else "stable"


@misconception(
    "damping_from_pole",
    "zeta = Re(s)/|s| has the wrong sign: a left-half-plane pole has positive damping",
)
def damping_sign(s):
    s = complex(s)
    return s.real / abs(s), abs(s)


@misconception(
    "damping_from_pole",
    "omega_n taken as Im(s), the damped frequency, instead of |s|",
)
def damping_imag_part(s):
    s = complex(s)
    return -s.real / abs(s), abs(s.imag)


@misconception(
    "damping_from_pole",
    "zeta = -Re(s)/Im(s), the ratio of the parts, instead of -Re(s)/|s|",
)
def damping_ratio_of_parts(s):
    s = complex(s)
    return (-s.real / s.imag if s.imag else math.inf), abs(s)


@misconception(
    "impulse_response",
    "the step response returned instead of the impulse response",
)
def impulse_is_step(num, den, t):
    t = np.asarray(t, dtype=float)
    return np.asarray(control.step_response(control.tf(num, den), T=t).outputs, dtype=float)


@misconception(
    "impulse_response",
    "coefficient lists read in ascending powers of s",
)
def impulse_ascending(num, den, t):
    t = np.asarray(t, dtype=float)
    num_r = np.trim_zeros(np.asarray(num, dtype=float)[::-1], "f")
    den_r = np.trim_zeros(np.asarray(den, dtype=float)[::-1], "f")
    if num_r.size > den_r.size:
        return np.full_like(t, np.nan)
    return np.asarray(control.impulse_response(control.tf(num_r, den_r), T=t).outputs, dtype=float)


@misconception(
    "step_overshoot",
    "the natural frequency |s| used where the damped frequency |Im s| belongs: exp(-pi zeta) instead of "
    "exp(-pi zeta / sqrt(1 - zeta^2)) (the peak comes at pi/omega_d, not pi/omega_n)",
)
def overshoot_natural_frequency(s):
    s = complex(s)
    return math.exp(math.pi * s.real / abs(s))


@misconception(
    "step_overshoot",
    "the peak value 1 + M returned instead of the overshoot M (how far the peak passes the final value 1)",
)
def overshoot_peak_value(s):
    s = complex(s)
    return 1.0 + (math.exp(math.pi * s.real / abs(s.imag)) if s.imag else 0.0)


@misconception(
    "step_overshoot",
    "the overshoot in percent: the answer is a fraction of the final value (0.16, not 16)",
)
def overshoot_percent(s):
    s = complex(s)
    return 100.0 * (math.exp(math.pi * s.real / abs(s.imag)) if s.imag else 0.0)
