"""Transfer functions, poles and zeros: the guide's example checked with sympy, the rest with control."""

from __future__ import annotations

import math
import warnings

import control
import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from autograder.misconceptions import ch06_laplace_poles as wrong
from course.laplace import (
    AXIS_TOL,
    damping_from_pole,
    impulse_response,
    mck_transfer_function,
    pole_stability,
    poles_and_zeros,
    step_overshoot,
    transfer_function,
)

NUM, DEN = [2.0, 1.0], [1.0, 4.0, 5.0]  # the guide's F(s) = (2s + 1) / (s^2 + 4s + 5)


def seed_f(t):
    """The guide's f(t) = 2 e^(-2t) cos t - 3 e^(-2t) sin t."""
    return 2 * np.exp(-2 * t) * np.cos(t) - 3 * np.exp(-2 * t) * np.sin(t)


def same_roots(got, expected, tol=1e-9):
    """Equal as multisets of complex numbers (order does not matter)."""
    got, expected = np.sort_complex(np.asarray(got, complex)), np.sort_complex(np.asarray(expected, complex))
    return got.shape == expected.shape and np.allclose(got, expected, atol=tol)


# --- the guide's example -------------------------------------------------------------------------------


def test_sympy_confirms_the_seed_transform_pair():
    t, s = sp.symbols("t s")
    f = 2 * sp.exp(-2 * t) * sp.cos(t) - 3 * sp.exp(-2 * t) * sp.sin(t)
    F, abscissa, _ = sp.laplace_transform(f, t, s)
    assert sp.simplify(F - (2 * s + 1) / (s**2 + 4 * s + 5)) == 0
    assert abscissa == -2  # the transform converges for Re(s) > -2
    back = sp.inverse_laplace_transform((2 * s + 1) / (s**2 + 4 * s + 5), s, t)
    assert sp.simplify(back.subs(sp.Heaviside(t), 1) - f) == 0


def test_seed_poles_and_zero():
    poles, zeros = poles_and_zeros(NUM, DEN)
    assert poles.dtype == complex and zeros.dtype == complex
    assert same_roots(poles, [-2 + 1j, -2 - 1j])
    assert same_roots(zeros, [-0.5])


def test_seed_impulse_response_is_f():
    t = np.linspace(0, 6, 601)
    np.testing.assert_allclose(impulse_response(NUM, DEN, t), seed_f(t), atol=1e-12)


def test_impulse_response_agrees_with_sympy_inverse_at_scattered_times():
    t_sym, s = sp.symbols("t s", positive=True)
    f = sp.lambdify(t_sym, sp.inverse_laplace_transform((2 * s + 1) / (s**2 + 4 * s + 5), s, t_sym), "numpy")
    t = np.array([3.0, 0.0, 0.25, 1.7, 0.01])  # unsorted, uneven: the state-space path
    np.testing.assert_allclose(impulse_response(NUM, DEN, t), f(t), atol=1e-12)
    assert isinstance(impulse_response(NUM, DEN, 0.5), float)
    assert impulse_response(NUM, DEN, 0.5) == pytest.approx(seed_f(0.5), abs=1e-12)
    assert impulse_response(NUM, DEN, []).shape == (0,)


# --- more impulse responses ----------------------------------------------------------------------------


def test_mass_spring_damper_impulse_response():
    m, c, k = 2.0, 0.8, 8.0
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.linspace(0, 20, 401)
    tf = mck_transfer_function(m, c, k)
    num, den = tf.num[0][0], tf.den[0][0]
    expected = np.exp(-zeta * wn * t) * np.sin(wd * t) / (m * wd)  # a unit impulse gives v(0+) = 1/m
    np.testing.assert_allclose(impulse_response(num, den, t), expected, atol=1e-12)


def test_repeated_pole_impulse_response():
    t = np.linspace(0, 10, 101)
    np.testing.assert_allclose(impulse_response([1], [1, 2, 1], t), t * np.exp(-t), atol=1e-12)
    # double pole pair on the axis: 1/(s^2 + 1)^2 -> (sin t - t cos t) / 2, which grows
    np.testing.assert_allclose(impulse_response([1], [1, 0, 2, 0, 1], t), (np.sin(t) - t * np.cos(t)) / 2,
                               atol=1e-9)


def test_biproper_transfer_function_drops_only_the_delta():
    # (s + 2)/(s + 3) = 1 - 1/(s + 3): f = delta(t) - e^(-3t); the samples show -e^(-3t), no warning
    t = np.linspace(0, 3, 31)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = impulse_response([1, 2], [1, 3], t)
    np.testing.assert_allclose(got, -np.exp(-3 * t), atol=1e-12)
    np.testing.assert_allclose(impulse_response([5], [2], t), 0.0)  # a pure gain is all delta


def test_leading_zero_coefficients_are_ignored():
    t = np.linspace(0, 4, 41)
    np.testing.assert_allclose(impulse_response([0, 0, 2, 1], [0, 1, 4, 5], t), seed_f(t), atol=1e-12)
    assert same_roots(poles_and_zeros([0, 2, 1], [0, 1, 4, 5])[0], [-2 + 1j, -2 - 1j])


# --- transfer functions, poles, zeros ------------------------------------------------------------------


def test_mck_transfer_function():
    m, c, k = 2.0, 0.8, 8.0
    tf = mck_transfer_function(m, c, k)
    assert isinstance(tf, control.TransferFunction)
    np.testing.assert_allclose(tf.num[0][0], [1.0])
    np.testing.assert_allclose(tf.den[0][0], [m, c, k])
    assert float(np.real(tf(0))) == pytest.approx(1 / k)  # static compliance
    w = 3.0  # |X/F(i w)| = 1 / sqrt((k - m w^2)^2 + (c w)^2)
    assert abs(tf(1j * w)) == pytest.approx(1 / math.hypot(k - m * w**2, c * w))


def test_poles_and_zeros_of_built_polynomials():
    zeros, poles = [-1.0, 2.0 + 3j, 2.0 - 3j], [-0.5, -1 + 2j, -1 - 2j, -4.0, 0.0]
    num, den = 3.0 * np.real(np.poly(zeros)), np.real(np.poly(poles))
    got_p, got_z = poles_and_zeros(num, den)
    assert same_roots(got_p, poles, 1e-8) and same_roots(got_z, zeros, 1e-8)
    # no cancellation of a common factor
    got_p, got_z = poles_and_zeros([1, 1], [1, 3, 2])
    assert same_roots(got_p, [-1, -2]) and same_roots(got_z, [-1])
    assert poles_and_zeros([4], [1, 1])[1].size == 0


def test_transfer_function_matches_control_tf():
    tf = transfer_function(NUM, DEN)
    ref = control.tf(NUM, DEN)
    for s in (0.3, 1j, -1 + 0.5j):
        assert tf(s) == pytest.approx(ref(s))


@pytest.mark.parametrize(
    ("poles", "expected"),
    [
        ([-2 + 1j, -2 - 1j], "stable"),
        ([-1e-3], "stable"),
        ([], "stable"),
        ([1j, -1j], "marginally stable"),
        ([0.0], "marginally stable"),
        ([0.0, -1.0, 2j, -2j], "marginally stable"),
        ([-1e-12 + 1j, -1e-12 - 1j], "marginally stable"),  # on the axis within AXIS_TOL
        ([0.0, 0.0], "unstable"),  # 1/s^2: a ramp
        ([1j, -1j, 1j, -1j], "unstable"),  # 1/(s^2+1)^2: t sin t
        ([0.1], "unstable"),
        ([-1.0, 0.01 + 5j, 0.01 - 5j], "unstable"),
    ],
)
def test_pole_stability_cases(poles, expected):
    assert pole_stability(poles) == expected


@pytest.mark.parametrize(
    "den",
    [
        [1, 3, 2],  # stable
        [1, 0, 4],  # simple pair on the axis
        [1, 1, 0],  # simple pole at 0 and one at -1
        [1, 0, 0],  # double pole at 0
        [1, 0, 2, 0, 1],  # double pair on the axis, as numerical roots
        [1, 0, 8, 0, 16],  # (s^2 + 4)^2
        [1, -1, 4],  # right half-plane pair
    ],
)
def test_stability_agrees_with_the_impulse_response(den):
    # Independent truth: decays -> stable; stays bounded without decaying -> marginal; grows -> unstable.
    poles, _ = poles_and_zeros([1], den)
    kind = pole_stability(poles)
    t = np.linspace(0, 200, 20001)
    h = np.abs(impulse_response([1], den, t))
    early, late = h[(t > 40) & (t < 60)].max(), h[t > 180].max()
    if kind == "stable":
        assert late < 1e-6
    elif kind == "marginally stable":
        assert 0.1 * early < late < 2 * early
    else:
        assert late > 2 * early


def test_axis_tolerance_scales_with_pole_size():
    assert pole_stability([-0.5 * AXIS_TOL * 1e3 + 1e3j, -0.5 * AXIS_TOL * 1e3 - 1e3j]) == "marginally stable"
    assert pole_stability([-2 * AXIS_TOL * 1e3 + 1e3j, -2 * AXIS_TOL * 1e3 - 1e3j]) == "stable"


@pytest.mark.parametrize(
    "den", [[1, 0.4, 4], [2, 0.8, 8], [1, 6, 5], [1, -1, 4], [1, 2, 1], [3, 0, 12], [1, 0.2, 100]]
)
def test_damping_from_pole_matches_control_damp(den):
    wn, zeta, poles = control.damp(control.tf([1], den), doprint=False)
    for p, w, z in zip(poles, wn, zeta, strict=True):
        got_z, got_w = damping_from_pole(p)
        assert got_w == pytest.approx(w, rel=1e-12)
        assert got_z == pytest.approx(z, rel=1e-12, abs=1e-14)


def test_damping_from_pole_reconstructs_the_pole():
    zeta, wn = 0.3, 5.0
    s = -zeta * wn + 1j * wn * math.sqrt(1 - zeta**2)
    assert damping_from_pole(s) == pytest.approx((zeta, wn))
    assert damping_from_pole(np.conj(s)) == pytest.approx((zeta, wn))
    assert damping_from_pole(-2.0) == (1.0, 2.0)
    assert damping_from_pole(3j) == (0.0, 3.0)


# --- the overshoot of the step response ----------------------------------------------------------------


def test_the_step_response_of_a_pole_pair_peaks_where_the_overshoot_formula_says():
    """sympy: y(t) = 1 - e^(-a t) (cos(w t) + a/w sin(w t)) is the inverse transform of G(s)/s for
    G = (a^2 + w^2) / ((s + a)^2 + w^2); its slope is proportional to e^(-a t) sin(w t), so its first peak
    is at t = pi/w, at 1 + e^(-a pi / w)."""
    t, s, a, w = sp.symbols("t s a omega", positive=True)
    y = 1 - sp.exp(-a * t) * (sp.cos(w * t) + a / w * sp.sin(w * t))
    G = (a**2 + w**2) / ((s + a) ** 2 + w**2)
    assert sp.simplify(sp.laplace_transform(y, t, s, noconds=True) - G / s) == 0
    assert sp.simplify(sp.diff(y, t) - (a**2 + w**2) / w * sp.exp(-a * t) * sp.sin(w * t)) == 0
    assert sp.simplify(y.subs(t, sp.pi / w) - 1 - sp.exp(-a * sp.pi / w)) == 0
    for pole in (-0.7 + 2.5j, -0.7 - 2.5j, -3.0 + 0.4j):
        assert step_overshoot(pole) == pytest.approx(
            float((y.subs(t, sp.pi / w) - 1).subs({a: -pole.real, w: abs(pole.imag)})), rel=1e-14)


@pytest.mark.parametrize("zeta, wn", [(0.05, 2.0), (0.3, 5.0), (0.7, 0.8), (0.95, 12.0)])
def test_step_overshoot_matches_the_peak_of_controls_step_response(zeta, wn):
    pole = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    G = control.tf([wn**2], [1.0, 2 * zeta * wn, wn**2])
    t = np.linspace(0.0, 3 * math.pi / pole.imag, 30001)
    y = np.asarray(control.step_response(G, T=t).outputs, dtype=float)
    assert step_overshoot(pole) == pytest.approx(y.max() - 1.0, rel=1e-6, abs=1e-12)
    assert step_overshoot(pole.conjugate()) == step_overshoot(pole)
    assert step_overshoot(pole) == pytest.approx(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-12)


def test_step_overshoot_limits():
    # A real (double) pole is critically damped: the step response rises without overshoot.
    t = np.linspace(0.0, 10.0, 2001)
    y = np.asarray(control.step_response(control.tf([4.0], [1.0, 4.0, 4.0]), T=t).outputs, dtype=float)
    assert step_overshoot(-2.0) == 0.0 and y.max() <= 1.0 + 1e-12
    # Towards the imaginary axis the overshoot approaches 100 %, towards the real axis 0.
    assert step_overshoot(-1e-6 + 1j) == pytest.approx(1.0, abs=1e-5)
    assert step_overshoot(-1.0 + 1e-3j) < 1e-300


# --- bad input -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: mck_transfer_function(-1.0, 0.1, 1.0), "m must be positive"),
        (lambda: mck_transfer_function(1.0, -0.1, 1.0), "c must be non-negative"),
        (lambda: mck_transfer_function(1.0, 0.1, 0.0), "k must be positive"),
        (lambda: poles_and_zeros([1], [0, 0]), "den must not be the zero polynomial"),
        (lambda: poles_and_zeros([0], [1, 1]), "num must not be the zero polynomial"),
        (lambda: poles_and_zeros([1], [1, float("nan")]), "den must have finite coefficients"),
        (lambda: poles_and_zeros([[1, 2]], [1, 1]), "num must be a 1-D list"),
        (lambda: pole_stability([[1, 2]]), "poles must be a 1-D sequence"),
        (lambda: pole_stability([complex("nan")]), "poles must be finite"),
        (lambda: damping_from_pole(0.0), "s = 0 has no damping ratio"),
        (lambda: damping_from_pole("pole"), "s must be a complex number"),
        (lambda: step_overshoot(0.5 + 2j), "not in the open left half-plane"),
        (lambda: step_overshoot(2j), "not in the open left half-plane"),
        (lambda: step_overshoot(complex("nan")), "Re\\(s\\) must be finite"),
        (lambda: impulse_response([1, 2, 3], [1, 3], [0, 1]), "improper transfer function"),
        (lambda: impulse_response([1], [1, 3], [-1.0, 0.0]), "t must be finite and non-negative"),
        (lambda: impulse_response([1], [1, 3], [[0.0, 1.0]]), "t must be a number or a 1-D array"),
    ],
)
def test_bad_input_raises_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- the guide's section 2.8 (course/errata/ch06_laplace_poles.md) --------------------------------------


def fourier_of_weighted(sigma, omega, t_end):
    """integral_0^t_end f(t) e^(-sigma t) e^(-i omega t) dt, by quadrature."""
    def part(fn):
        return quad(lambda t: seed_f(t) * math.exp(-sigma * t) * fn(omega * t), 0, t_end, limit=400)[0]

    return part(math.cos) - 1j * part(math.sin)


def test_laplace_is_a_fourier_transform_only_inside_the_region_of_convergence():
    def F(s):
        return (2 * s + 1) / (s**2 + 4 * s + 5)

    # For Re(s) = sigma > -2, F(sigma + i omega) is the Fourier transform of f(t) e^(-sigma t) ...
    for sigma, omega in [(0.0, 1.5), (0.5, -2.0), (-1.5, 0.7)]:
        assert fourier_of_weighted(sigma, omega, 80.0) == pytest.approx(F(sigma + 1j * omega), abs=1e-8)
    # ... but for sigma < -2 the weighted f grows and its Fourier integral does not exist, although the
    # rational formula still gives a number there.
    partial = [abs(fourier_of_weighted(-3.0, 1.0, t_end)) for t_end in (10.0, 20.0, 30.0)]
    assert partial[0] > 1e3 and partial[1] > 1e3 * partial[0] and partial[2] > 1e3 * partial[1]
    assert abs(F(-3.0 + 1j)) < 10


# --- the catalogued misconceptions differ from the reference -------------------------------------------


def test_every_misconception_is_distinguishable():
    m, c, k = 2.0, 0.8, 8.0
    ref = mck_transfer_function(m, c, k)
    for mc in (wrong.tf_ascending, wrong.tf_no_mass, wrong.tf_inverted):
        assert mc(m, c, k)(1j) != pytest.approx(ref(1j), rel=1e-3), mc.name
    poles, zeros = poles_and_zeros(NUM, DEN)
    for mc in (wrong.pz_swapped, wrong.pz_ascending):
        got_p, got_z = mc(NUM, DEN)
        assert not (same_roots(got_p, poles) and same_roots(got_z, zeros)), mc.name
    cases = [[1j, -1j], [0.0, 0.0], [1j, -1j, 1j, -1j], [-1.0, -2.0], [0.5]]
    for mc in (wrong.stability_axis_is_stable, wrong.stability_repeated_marginal,
               wrong.stability_half_planes_swapped):
        assert any(mc(p) != pole_stability(p) for p in cases), mc.name
    s = -1.0 + 2.0j
    for mc in (wrong.damping_sign, wrong.damping_imag_part, wrong.damping_ratio_of_parts):
        assert not np.allclose(mc(s), damping_from_pole(s), rtol=1e-3), mc.name
    for mc in (wrong.overshoot_natural_frequency, wrong.overshoot_peak_value, wrong.overshoot_percent):
        assert mc(s) != pytest.approx(step_overshoot(s), rel=1e-3), mc.name
    t = np.linspace(0, 5, 51)
    for mc in (wrong.impulse_is_step, wrong.impulse_ascending):
        assert not np.allclose(mc(NUM, DEN, t), impulse_response(NUM, DEN, t), atol=1e-3), mc.name
