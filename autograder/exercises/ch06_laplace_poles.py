"""Exercises of 06-laplace-poles: transfer functions, poles and zeros, stability, damping, step and impulse responses.

Samplers build polynomials from chosen roots, so every case has known, well separated poles (no root
finder disagrees with another by more than rounding) and, for impulse responses, a decaying response
scaled to a peak of order one (so an absolute tolerance means the same thing on every case).
"""

from __future__ import annotations

import math

import numpy as np

from course.laplace import impulse_response as _reference_impulse
from course.vibration import MCK
from dyncourse.forms import ComplexSet, Real, Text, TransferFunction, Tuple, Vector

from .builders import function_exercise

A = "06-laplace-poles"
GUIDE_NUM, GUIDE_DEN = [2.0, 1.0], [1.0, 4.0, 5.0]  # the guide's F(s) = (2s + 1) / (s^2 + 4s + 5)
STABILITY = ("stable", "marginally stable", "unstable")


# --- roots and polynomials ---------------------------------------------------------------------------


def _separated(roots, new, gap: float) -> bool:
    return all(abs(new - r) > gap and abs(new.conjugate() - r) > gap for r in roots)


def _draw_roots(rng, n: int, *, re_range, im_range=(0.3, 5.0), gap: float = 0.25) -> np.ndarray:
    """``n`` roots closed under conjugation: real ones and conjugate pairs, pairwise ``gap`` apart."""
    roots: list[complex] = []
    while len(roots) < n:
        if n - len(roots) >= 2 and rng.random() < 0.5:
            s = complex(rng.uniform(*re_range), rng.uniform(*im_range))
            if _separated(roots, s, gap):
                roots += [s, s.conjugate()]
        else:
            s = complex(rng.uniform(*re_range), 0.0)
            if _separated(roots, s, gap):
                roots.append(s)
    return np.array(roots, dtype=complex)


def _poly(roots, gain: float) -> list[float]:
    return [float(c) for c in gain * np.real(np.poly(roots))] if len(roots) else [float(gain)]


def _gain(rng) -> float:
    return float(rng.uniform(0.5, 3.0) * (1 if rng.random() < 0.8 else -1))


# --- mck_transfer_function -----------------------------------------------------------------------------


def _mck_args(rng):
    p = MCK.sample_params(rng)
    return (p["m"], p["c"], p["k"])


# --- poles_and_zeros -----------------------------------------------------------------------------------


def _pz_args(rng):
    n = int(rng.integers(1, 5))
    m = int(rng.integers(0, n + 1))
    poles = _draw_roots(rng, n, re_range=(-5.0, 2.0))
    zeros = _draw_roots(rng, m, re_range=(-5.0, 3.0))
    return (_poly(zeros, _gain(rng)), _poly(poles, _gain(rng)))


# --- pole_stability ------------------------------------------------------------------------------------


def _lhp(rng, n: int) -> list[complex]:
    return list(_draw_roots(rng, n, re_range=(-6.0, -0.05), im_range=(0.2, 8.0))) if n else []


def _axis_poles(rng, n_entries: int) -> list[complex]:
    """``n_entries`` distinct simple entries on the imaginary axis: the origin or pairs +/- i w."""
    out: list[complex] = []
    used: list[float] = []
    while len(used) < n_entries:
        w = 0.0 if (not used and rng.random() < 0.3) else float(rng.uniform(0.3, 6.0))
        if all(abs(w - u) > 0.2 for u in used):
            used.append(w)
            out += [0j] if w == 0.0 else [1j * w, -1j * w]
    return out


def _stability_args(rng):
    kind = rng.choice(STABILITY)
    poles = _lhp(rng, int(rng.integers(1 if kind == "stable" else 0, 5)))
    if kind == "marginally stable":
        poles += _axis_poles(rng, int(rng.integers(1, 3)))
    elif kind == "unstable":
        if rng.random() < 0.6:  # a pole (or pair) in the right half-plane
            poles += list(_draw_roots(rng, int(rng.integers(1, 3)), re_range=(0.05, 3.0)))
            if rng.random() < 0.3:
                poles += _axis_poles(rng, 1)
        else:  # a repeated pole on the imaginary axis
            axis = _axis_poles(rng, 1)
            poles += axis + axis
    p = np.array(poles, dtype=complex)
    return (p[rng.permutation(p.size)],)


def _c(*values) -> np.ndarray:
    return np.array(values, dtype=complex)


# --- damping_from_pole ---------------------------------------------------------------------------------


def _damping_args(rng):
    """Mostly decaying pairs; some growing pairs (zeta < 0) and some real poles (zeta = +/- 1)."""
    wn, u = rng.uniform(0.2, 20.0), rng.random()
    if u < 0.15:
        return (complex(wn * (1 if rng.random() < 0.3 else -1), 0.0),)
    zeta = rng.uniform(-0.9, -0.05) if u < 0.35 else rng.uniform(0.02, 0.98)
    s = complex(-zeta * wn, wn * math.sqrt(1.0 - zeta**2))
    return (s if rng.random() < 0.5 else s.conjugate(),)


# --- step_overshoot ------------------------------------------------------------------------------------


def _overshoot_args(rng):
    """A decaying pair from light to heavy damping (overshoot from about 0.9 down to 1e-4), either member;
    now and then a real pole, which does not overshoot."""
    wn = rng.uniform(0.2, 20.0)
    if rng.random() < 0.1:
        return (complex(-wn, 0.0),)
    zeta = rng.uniform(0.03, 0.95)
    s = complex(-zeta * wn, wn * math.sqrt(1.0 - zeta**2))
    return (s if rng.random() < 0.5 else s.conjugate(),)


# --- impulse_response ----------------------------------------------------------------------------------

N_T = 201


def _impulse_args(rng):
    n = int(rng.integers(1, 5))
    poles = _draw_roots(rng, n, re_range=(-4.0, -0.3), im_range=(0.3, 6.0))
    zeros = _draw_roots(rng, int(rng.integers(0, n)), re_range=(-5.0, 3.0))
    num, den = _poly(zeros, 1.0), _poly(poles, _gain(rng))
    t = np.linspace(0.0, min(25.0, 6.0 / float(np.min(-poles.real))), N_T)
    peak = float(np.max(np.abs(_reference_impulse(num, den, t))))
    scale = float(rng.uniform(0.5, 5.0)) / peak  # a peak of order one: the absolute tolerance means the same
    return ([c * scale for c in num], den, t)


def _grid(t_end: float, n: int = N_T) -> np.ndarray:
    return np.linspace(0.0, t_end, n)


EXERCISES = [
    function_exercise(
        function="mck_transfer_function",
        assignment=A,
        reference="course.laplace:mck_transfer_function",
        form=TransferFunction(rtol=1e-6),
        points=2,
        description="X(s)/F(s) of the mass-spring-damper m x'' + c x' + k x = f(t), as a control.TransferFunction",
        sample=_mck_args,
        n_sampled=15,
        edge=[
            ((1.0, 4.0, 5.0), "m = 1, c = 4, k = 5: the guide's denominator s^2 + 4s + 5"),
            ((2.0, 0.0, 8.0), "undamped: poles at +/- 2i"),
            ((0.5, 2.0, 2.0), "critically damped: a double pole at -2"),
            ((4.0, 10.0, 0.5), "heavily overdamped"),
        ],
    ),
    function_exercise(
        function="poles_and_zeros",
        assignment=A,
        reference="course.laplace:poles_and_zeros",
        form=Tuple((ComplexSet(rtol=1e-6, atol=1e-8), ComplexSet(rtol=1e-6, atol=1e-8)),
                   names=("poles", "zeros")),
        points=2,
        description="(poles, zeros) of num(s)/den(s) as complex arrays, in any order",
        sample=_pz_args,
        n_sampled=20,
        edge=[
            ((GUIDE_NUM, GUIDE_DEN), "the guide's (2s + 1)/(s^2 + 4s + 5): poles -2 +/- i, zero -1/2"),
            (([3.0], [1.0, 0.0, 4.0]), "3/(s^2 + 4): no zeros, poles +/- 2i"),
            (([1.0, 1.0], [1.0, 3.0, 2.0, 0.0]), "(s + 1)/(s^3 + 3s^2 + 2s): a pole at the origin"),
            (([1.0, 1.0], [1.0, 3.0, 2.0]), "(s + 1)/((s + 1)(s + 2)): the common factor stays"),
            (([1.0, 0.0, 1.0], [2.0, 4.0, 10.0]), "(s^2 + 1)/(2s^2 + 4s + 10): as many zeros as poles"),
            (([5.0], [1.0, 2.0, 1.0]), "5/(s + 1)^2: a double pole"),
        ],
    ),
    function_exercise(
        function="pole_stability",
        assignment=A,
        reference="course.laplace:pole_stability",
        form=Text(choices=STABILITY),
        points=3,
        description='"stable", "marginally stable" or "unstable" from a system\'s poles',
        sample=_stability_args,
        n_sampled=24,
        edge=[
            ((_c(-2 + 1j, -2 - 1j),), "the guide's poles -2 +/- i"),
            ((_c(2j, -2j),), "+/- 2i: an undamped oscillator"),
            ((_c(0.0),), "a single pole at the origin (an integrator)"),
            ((_c(0.0, 0.0),), "a double pole at the origin: 1/s^2 gives t"),
            ((np.roots([1.0, 0.0, 2.0, 0.0, 1.0]).astype(complex),),
             "the roots of (s^2 + 1)^2 as np.roots finds them: +/- i twice, with rounding"),
            ((_c(2e-12 + 2j, 2e-12 - 2j, -1.0),), "+/- 2i with a rounding error of 2e-12: on the axis"),
            ((_c(-1.0, -1.0, -3 + 2j, -3 - 2j),), "a repeated pole in the left half-plane"),
            ((_c(0.001 + 5j, 0.001 - 5j, -1.0),), "a pair just right of the axis"),
            ((_c(0.5, -3.0),), "one pole in the right half-plane"),
        ],
        rubric={"sampled": 0.6, "edge": 0.4},
    ),
    function_exercise(
        function="damping_from_pole",
        assignment=A,
        reference="course.laplace:damping_from_pole",
        form=Tuple((Real(rtol=1e-8, atol=1e-10), Real(rtol=1e-8, atol=1e-10)), names=("zeta", "omega_n")),
        points=2,
        description="(zeta, omega_n) of the pole s and its conjugate",
        sample=_damping_args,
        n_sampled=20,
        edge=[
            ((-2 + 1j,), "the guide's pole -2 + i: zeta = 2/sqrt(5), omega_n = sqrt(5)"),
            ((-2 - 1j,), "its conjugate -2 - i: the same zeta and omega_n"),
            ((3j,), "on the imaginary axis: zeta = 0"),
            ((-4 + 0j,), "a real pole -4: zeta = 1"),
            ((0.5 + 2j,), "right half-plane: zeta < 0"),
            ((2 + 0j,), "a real pole +2: zeta = -1"),
        ],
    ),
    function_exercise(
        function="impulse_response",
        assignment=A,
        reference="course.laplace:impulse_response",
        form=Vector(length=None, rtol=1e-6, atol=1e-7, samples_at="t"),
        points=3,
        description="the inverse Laplace transform of num(s)/den(s), sampled on an even grid t from 0",
        sample=_impulse_args,
        n_sampled=15,
        edge=[
            ((GUIDE_NUM, GUIDE_DEN, _grid(6.0)), "the guide's F(s): f = 2 e^(-2t) cos t - 3 e^(-2t) sin t"),
            (([1.0], [2.0, 0.8, 8.0], _grid(20.0)), "1/(2 s^2 + 0.8 s + 8): a lightly damped mass"),
            (([1.0], [1.0, 2.0, 1.0], _grid(10.0)), "1/(s + 1)^2: t e^(-t)"),
            (([1.0], [1.0, 0.0, 4.0], _grid(10.0)), "1/(s^2 + 4): sin(2t)/2, never decays"),
            (([1.0], [1.0, 0.0], _grid(5.0, 51)), "1/s: the unit step"),
            (([1.0, 3.0], [1.0, 1.0], _grid(5.0)), "(s + 3)/(s + 1) = 1 + 2/(s + 1): samples 2 e^(-t)"),
        ],
    ),
    function_exercise(
        function="step_overshoot",
        assignment=A,
        reference="course.laplace:step_overshoot",
        form=Real(rtol=1e-8, atol=1e-12),
        points=2,
        description="overshoot (a fraction) of the unit-step response of the pole pair s, conj(s)",
        sample=_overshoot_args,
        n_sampled=20,
        edge=[
            ((-2 + 1j,), "the guide's poles -2 +/- i: exp(-2 pi), barely any"),
            ((-0.1 - 2j,), "a lightly damped pair, given by its lower member: 85 %"),
            ((complex(-0.5 * 2, 2 * math.sqrt(0.75)),), "zeta = 0.5: exp(-pi/sqrt(3)), 16 %"),
            ((-3 + 0j,), "a real (double) pole, critically damped: no overshoot"),
        ],
    ),
]
