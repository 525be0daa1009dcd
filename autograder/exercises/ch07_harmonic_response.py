"""Exercises of 07-harmonic-response: the mass-spring-damper, its damping cases and its harmonic response."""

from __future__ import annotations

import math

import numpy as np

from course.vibration import MCK, free_vibration_record
from dyncourse.forms import Real, Text, Tuple, Vector

from .builders import function_exercise, rhs_exercise

A = "07-harmonic-response"
GUIDE = {"m": 1.0, "c": 0.4, "k": 4.0, "F0": 1.0, "omega": 1.5}
TYPES = ("undamped", "underdamped", "critically damped", "overdamped")


def _mk(rng) -> tuple[float, float]:
    m, k = MCK.parameter("m"), MCK.parameter("k")
    return float(rng.uniform(m.low, m.high)), float(rng.uniform(k.low, k.high))


def _damped_system(rng) -> tuple[float, float, float]:
    """``(m, c, k)`` of every damping class: undamped, under-, critically (exactly) and overdamped.

    ``c`` is drawn through ``zeta`` so that every class turns up; uniform ``c`` would give almost
    no undamped or critical systems.  The critical ``c = 2 sqrt(k m)`` is the textbook expression
    itself, so a correct ``zeta`` is 1 to the last bit or two.
    """
    m, k = _mk(rng)
    u = rng.random()
    if u < 0.1:
        zeta = 0.0
    elif u < 0.55:
        zeta = float(rng.uniform(0.02, 0.95))
    elif u < 0.7:
        zeta = 1.0
    else:
        zeta = float(rng.uniform(1.05, 4.0))
    c = 2.0 * math.sqrt(k * m) if zeta == 1.0 else zeta * 2.0 * math.sqrt(k * m)
    return m, c, k


def _free_args(rng):
    m, c, k = _damped_system(rng)
    wn = math.sqrt(k / m)
    t = np.linspace(0.0, float(rng.uniform(2.0, 5.0)) * 2.0 * math.pi / wn, 25)
    return t, float(rng.uniform(-1.0, 1.0)), float(rng.uniform(-wn, wn)), m, c, k


def _steady_args(rng):
    m, k = _mk(rng)
    wn = math.sqrt(k / m)
    c = float(rng.uniform(0.02, 1.5)) * 2.0 * math.sqrt(k * m)  # zeta from 0.02 to 1.5
    return m, c, k, float(rng.uniform(0.1, 10.0)), float(rng.uniform(0.0, 3.0)) * wn


def _record(rng, zeta=None, omega_n=None):
    """A noisy free-vibration record (the noise model of ``course.vibration.free_vibration_record``).

    ``zeta`` reaches 0.35 so that leaving out the square root of ``delta = 2 pi zeta / sqrt(1 - zeta**2)``
    (a 0.5 zeta**2 relative error) or returning omega_n for omega_d shows beyond the tolerance.
    """
    zeta = float(rng.uniform(0.02, 0.35)) if zeta is None else zeta
    omega_n = float(rng.uniform(1.0, 30.0)) if omega_n is None else omega_n
    return free_vibration_record(rng, zeta, omega_n, float(rng.uniform(0.005, 0.05)))


def _edge_record(seed, zeta, omega_n):
    return _record(np.random.default_rng(seed), zeta, omega_n)


def _transmissibility_args(rng):
    zeta = 0.0 if rng.random() < 0.1 else float(rng.uniform(0.01, 1.0))
    r = float(rng.uniform(0.0, 4.0))
    if zeta == 0.0 and abs(r - 1.0) < 0.05:  # undamped resonance has no steady state
        r += 0.2
    return zeta, r


def _times(t_end: float, n: int = 25) -> np.ndarray:
    return np.linspace(0.0, t_end, n)


EXERCISES = [
    rhs_exercise(
        function="mck_rhs",
        assignment=A,
        reference="course.vibration:mck_rhs",
        model=MCK,
        points=3,
        description="derivative of [x, v] for m x'' + c x' + k x = F0 cos(omega t)",
        edge=[
            (0.0, [0.0, 0.0], GUIDE, "at rest at t = 0: only the force F0 acts"),
            (1.3, [0.5, 0.0], {**GUIDE, "F0": 0.0}, "unforced, displaced, at rest: only the spring acts"),
            (0.7, [0.0, 2.0], {**GUIDE, "F0": 0.0}, "unforced, at equilibrium, moving: only the damper"),
            (2.0, [-0.3, 1.0], {**GUIDE, "c": 0.0}, "undamped, forced"),
            (4.0, [0.2, -0.5], {"m": 2.5, "c": 1.0, "k": 10.0, "F0": 3.0, "omega": 2.0}, "m not 1"),
        ],
        t_end=3.0,
    ),
    function_exercise(
        function="natural_frequency",
        assignment=A,
        reference="course.vibration:natural_frequency",
        form=Real(rtol=1e-9, atol=1e-12),
        points=1,
        description="undamped natural frequency omega_n in rad/s",
        sample=_mk,
        edge=[
            ((1.0, 4.0), "m = 1 kg, k = 4 N/m: omega_n = 2 rad/s"),
            ((2.0, 2.0), "m = k: omega_n = 1 rad/s"),
            ((9.0, 1.0), "heavy and soft: omega_n = 1/3 rad/s"),
        ],
    ),
    function_exercise(
        function="damping_ratio",
        assignment=A,
        reference="course.vibration:damping_ratio",
        form=Real(rtol=1e-9, atol=1e-12),
        points=1,
        description="damping ratio zeta = c / (2 sqrt(k m))",
        sample=_damped_system,
        edge=[
            ((1.0, 0.0, 4.0), "no damper: zeta = 0"),
            ((1.0, 4.0, 4.0), "c = 2 sqrt(k m): zeta = 1"),
            ((1.0, 0.4, 4.0), "the chapter's example: zeta = 0.1"),
            ((4.0, 1.0, 1.0), "m not 1: zeta = 0.25"),
        ],
    ),
    function_exercise(
        function="damping_type",
        assignment=A,
        reference="course.vibration:damping_type",
        form=Text(choices=TYPES),
        points=2,
        description='"undamped", "underdamped", "critically damped" or "overdamped" (k > 0; k <= 0 is refused)',
        sample=_damped_system,
        n_sampled=30,
        edge=[
            ((1.0, 0.0, 4.0), "c = 0"),
            ((1.0, 4.0, 4.0), "c = 2 sqrt(k m) exactly"),
            ((3.0, 2.0 * math.sqrt(3.0) * math.sqrt(7.0), 7.0),
             "c = 2 sqrt(k) sqrt(m): critical, though zeta may be off 1 in the last bits"),
            ((1.0, 4.0 * (1.0 + 1e-12), 4.0), "zeta = 1 + 1e-12: critical within rounding (zeta == 1 fails)"),
            ((1.0, 3.99, 4.0), "just below critical"),
            ((1.0, 4.0 * (1.0 + 1e-6), 4.0), "zeta = 1 + 1e-6: just above critical"),
            ((1.0, 10.0, 4.0), "heavily damped"),
            ((2.0, 0.1, 50.0), "lightly damped"),
        ],
    ),
    function_exercise(
        function="free_response",
        assignment=A,
        reference="course.vibration:free_response",
        form=Vector(rtol=1e-6, atol=1e-9, samples_at="t"),
        points=4,
        description="closed-form x(t) of the unforced system from x(0) = x0, x'(0) = v0, every damping case",
        sample=_free_args,
        n_sampled=24,
        edge=[
            ((_times(6.0), 1.0, 0.0, 1.0, 0.0, 4.0), "undamped, released from rest: x0 cos(2 t)"),
            ((_times(6.0), 1.0, 0.0, 1.0, 0.4, 4.0), "the chapter's example, zeta = 0.1"),
            ((_times(6.0), 1.0, 0.0, 1.0, 4.0, 4.0), "critically damped, from rest"),
            ((_times(6.0), 1.0, -5.0, 1.0, 4.0, 4.0),
             "critically damped, thrown towards equilibrium: it crosses once"),
            ((_times(6.0), 0.5, 1.0, 1.0, 4.0 * (1.0 + 1e-7), 4.0), "zeta = 1 + 1e-7, next to critical"),
            ((_times(6.0), 0.5, 1.0, 1.0, 4.0 * (1.0 - 1e-7), 4.0), "zeta = 1 - 1e-7, next to critical"),
            ((_times(20.0), -0.2, 3.0, 2.0, 20.0, 8.0), "overdamped, zeta = 2.5"),
            ((_times(2.0), 0.0, 0.0, 1.0, 0.4, 4.0), "at rest at equilibrium: it stays there"),
        ],
    ),
    function_exercise(
        function="steady_state_amplitude_phase",
        assignment=A,
        reference="course.vibration:steady_state_amplitude_phase",
        form=Tuple((Real(rtol=1e-8, atol=1e-12), Real(rtol=1e-8, atol=1e-9)), names=("X", "phase lag"),
                   periods=(None, 2.0 * math.pi)),
        points=3,
        description="amplitude X and phase lag phi of x_ss = X cos(omega t - phi), phi in [0, pi]",
        sample=_steady_args,
        edge=[
            ((1.0, 0.4, 4.0, 1.0, 0.0), "static load (omega = 0): X = F0/k, no lag"),
            ((1.0, 0.4, 4.0, 1.0, 2.0), "at omega = omega_n: lag pi/2, X = F0/(c omega_n)"),
            ((1.0, 0.4, 4.0, 1.0, 6.0), "well above resonance: lag close to pi"),
            ((1.0, 0.0, 4.0, 1.0, 1.0), "undamped, below resonance: in phase"),
            ((1.0, 0.0, 4.0, 1.0, 3.0), "undamped, above resonance: lag pi"),
            ((2.0, 12.0, 8.0, 5.0, 1.0), "overdamped system, forced"),
        ],
    ),
    function_exercise(
        function="log_decrement",
        assignment=A,
        reference="course.vibration:log_decrement",
        # A peak-by-peak estimate on these records is within about 1 % of the least-squares reference;
        # the tolerance leaves room for that and still catches a 0.5 zeta**2 error once zeta > 0.2.
        form=Tuple((Real(rtol=0.02, atol=0.0), Real(rtol=0.02, atol=0.0)), names=("zeta", "omega_d")),
        points=4,
        description="(zeta, omega_d) from a sampled, noisy free-vibration record (release from rest)",
        sample=_record,
        n_sampled=14,
        edge=[
            (_edge_record(701, 0.3, 5.0), "zeta = 0.3: the square root in zeta(delta) matters"),
            (_edge_record(702, 0.05, 2.0), "lightly damped, ten periods"),
            (_edge_record(703, 0.35, 12.0), "heavily damped: only two periods above the noise"),
            (_edge_record(704, 0.15, 25.0), "a fast oscillation"),
        ],
    ),
    function_exercise(
        function="transmissibility",
        assignment=A,
        reference="course.vibration:transmissibility",
        form=Real(rtol=1e-9, atol=1e-12),
        points=2,
        description="displacement transmissibility |X/Y| of base excitation at frequency ratio r",
        sample=_transmissibility_args,
        edge=[
            ((0.1, 0.0), "r = 0: the mass follows the base, |X/Y| = 1"),
            ((0.3, math.sqrt(2.0)), "r = sqrt(2): |X/Y| = 1 whatever the damping"),
            ((0.1, 1.0), "at resonance: sqrt(1 + 4 zeta^2) / (2 zeta)"),
            ((0.0, 3.0), "undamped, well above resonance: 1 / (r^2 - 1)"),
            ((0.7, 3.0), "heavy damping spoils the isolation"),
        ],
    ),
]
