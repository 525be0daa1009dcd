"""The mass-spring-damper against the matrix exponential, long simulations and python-control."""

from __future__ import annotations

import cmath
import math

import control
import numpy as np
import pytest
from scipy.linalg import expm

from autograder.misconceptions import ch07_harmonic_response as wrong
from course.laplace import mck_transfer_function
from course.vibration import (
    CRITICAL_RTOL,
    MCK,
    RECORD_NOISE,
    RECORD_SAMPLES_PER_PERIOD,
    damping_ratio,
    damping_type,
    free_response,
    free_vibration_record,
    log_decrement,
    mck_jacobian,
    mck_rhs,
    natural_frequency,
    steady_state_amplitude_phase,
    transmissibility,
)
from dyncourse.simulate import simulate

M, K = 2.0, 8.0  # omega_n = 2 rad/s
WN = 2.0
T = np.linspace(0.0, 15.0, 301)


def c_for(zeta, m=M, k=K):
    return zeta * 2.0 * math.sqrt(k * m)


def expm_response(t, x0, v0, m, c, k):
    """x(t) from the state-transition matrix e^(A t), A = [[0, 1], [-k/m, -c/m]]."""
    A = np.array([[0.0, 1.0], [-k / m, -c / m]])
    return np.array([(expm(A * ti) @ [x0, v0])[0] for ti in np.atleast_1d(t)])


def critical_response(t, x0, v0, wn):
    """The repeated-root solution x = (x0 + (v0 + wn x0) t) e^(-wn t), written out by hand."""
    return (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t)


# --- free response -------------------------------------------------------------------------------------

ZETAS = [0.0, 0.05, 0.5, 1 - 1e-6, 1 - 1e-9, 1.0, 1 + 1e-9, 1 + 1e-6, 2.0, 20.0]


@pytest.mark.parametrize("zeta", ZETAS)
@pytest.mark.parametrize(("x0", "v0"), [(0.7, -1.3), (0.0, 2.0), (-1.0, 0.0)])
def test_free_response_matches_matrix_exponential(zeta, x0, v0):
    c = c_for(zeta)
    np.testing.assert_allclose(free_response(T, x0, v0, M, c, K), expm_response(T, x0, v0, M, c, K),
                               rtol=1e-10, atol=1e-11)


@pytest.mark.parametrize("offset", [1e-9, -1e-9, 1e-6, -1e-6, 1e-12, -1e-12])
def test_free_response_is_continuous_through_critical_damping(offset):
    x0, v0 = 0.7, -1.3
    near = free_response(T, x0, v0, M, c_for(1.0 + offset), K)
    # within |offset| * O(1) of the repeated-root solution: no loss of digits next to zeta = 1
    np.testing.assert_allclose(near, critical_response(T, x0, v0, WN), rtol=0, atol=3 * abs(offset) + 1e-15)


def test_free_response_scalar_time_and_initial_values():
    c = c_for(0.3)
    assert isinstance(free_response(0.4, 0.7, -1.3, M, c, K), float)
    assert free_response(0.0, 0.7, -1.3, M, c, K) == pytest.approx(0.7)
    h = 1e-6  # initial slope is v0
    slope = (free_response(h, 0.7, -1.3, M, c, K) - free_response(0.0, 0.7, -1.3, M, c, K)) / h
    assert slope == pytest.approx(-1.3, rel=1e-5)


def test_heavily_overdamped_response_for_long_times():
    # zeta = 50 and t up to 1e4 s: cosh(g t) alone would overflow; the slow mode e^(-t k/c) remains.
    t = np.array([0.0, 10.0, 1e3, 1e4])
    c = c_for(50.0)
    x = free_response(t, 1.0, 0.0, M, c, K)
    assert np.all(np.isfinite(x))
    a, g = c / (2 * M), math.sqrt((c / (2 * M)) ** 2 - WN**2)
    slow, fast = a - g, a + g  # the two decay rates (a - g is fine in float here: a is only 100)
    exact = (fast * np.exp(-slow * t) - slow * np.exp(-fast * t)) / (fast - slow)  # x0 = 1, v0 = 0
    np.testing.assert_allclose(x, exact, rtol=1e-9)


def test_free_response_satisfies_the_ode_in_simulation():
    # the same motion from the reference simulator
    c = c_for(0.2)
    p = {"m": M, "c": c, "k": K, "F0": 0.0, "omega": 0.0}
    res = simulate(mck_rhs, (0, 15), [0.5, 1.0], p, t_eval=T, method="DOP853", rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(res.z[:, 0], free_response(T, 0.5, 1.0, M, c, K), atol=1e-9)


# --- classification and parameters ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("zeta", "expected"),
    [
        (0.0, "undamped"),
        (1e-12, "underdamped"),
        (0.5, "underdamped"),
        (1 - 1e-6, "underdamped"),
        (1 - 0.5 * CRITICAL_RTOL, "critically damped"),
        (1.0, "critically damped"),
        (1 + 0.5 * CRITICAL_RTOL, "critically damped"),
        (1 + 1e-6, "overdamped"),
        (3.0, "overdamped"),
    ],
)
def test_damping_type(zeta, expected):
    assert damping_type(M, c_for(zeta), K) == expected


def test_damping_type_agrees_with_the_roots():
    # independent: the characteristic roots of m s^2 + c s + k from numpy
    rng = np.random.default_rng(3)
    for _ in range(100):
        m, k = rng.uniform(0.1, 10), rng.uniform(0.1, 100)
        c = rng.choice([0.0, rng.uniform(0, 4 * math.sqrt(k * m))])
        roots = np.roots([m, c, k])
        kind = damping_type(m, c, k)
        if kind == "undamped":
            assert np.allclose(roots.real, 0.0)
        elif kind == "underdamped":
            assert np.all(roots.real < 0) and np.all(roots.imag != 0)
        elif kind == "overdamped":
            assert np.all(roots.imag == 0) and np.all(roots.real < 0)


def test_natural_frequency_and_damping_ratio_match_python_control():
    for m, c, k in [(2.0, 0.8, 8.0), (0.3, 0.05, 12.0), (5.0, 3.0, 1.0), (1.0, 0.0, 4.0)]:
        wn, zeta, poles = control.damp(mck_transfer_function(m, c, k), doprint=False)
        assert natural_frequency(m, k) == pytest.approx(wn[0], rel=1e-10)
        assert damping_ratio(m, c, k) == pytest.approx(zeta[0], rel=1e-10, abs=1e-12)
        # and with the roots: -zeta wn +/- i wn sqrt(1 - zeta^2)
        z = damping_ratio(m, c, k)
        expected = -z * natural_frequency(m, k) + 1j * natural_frequency(m, k) * cmath.sqrt(1 - z * z)
        assert np.min(np.abs(poles - expected)) < 1e-9


def test_hand_values():
    assert natural_frequency(2.0, 8.0) == 2.0
    assert damping_ratio(2.0, 0.8, 8.0) == pytest.approx(0.1)
    assert steady_state_amplitude_phase(1.0, 0.0, 4.0, 3.0, 0.0) == (0.75, 0.0)  # static deflection F0/k


# --- steady state --------------------------------------------------------------------------------------


@pytest.mark.parametrize("omega", [0.7, 2.0, 3.1, 6.0])  # below, at and above omega_n = 2
def test_steady_state_matches_the_tail_of_a_long_simulation(omega):
    m, c, k, F0 = M, 0.8, K, 1.5  # zeta = 0.1: the transient decays like e^(-0.2 t)
    p = {"m": m, "c": c, "k": k, "F0": F0, "omega": omega}
    t_end = 180.0
    t_tail = np.linspace(t_end - 4 * 2 * math.pi / omega, t_end, 400)
    res = simulate(mck_rhs, (0, t_end), [0.3, -0.2], p, t_eval=t_tail, method="DOP853",
                   rtol=1e-11, atol=1e-13)
    # least-squares fit x = a cos(omega t) + b sin(omega t) = X cos(omega t - phi)
    basis = np.column_stack([np.cos(omega * t_tail), np.sin(omega * t_tail)])
    (a, b), *_ = np.linalg.lstsq(basis, res["z0"], rcond=None)
    X, phi = steady_state_amplitude_phase(m, c, k, F0, omega)
    assert X == pytest.approx(math.hypot(a, b), rel=1e-7)
    assert phi == pytest.approx(math.atan2(b, a), abs=1e-7)
    assert 0.0 <= phi <= math.pi


def test_phase_is_a_quarter_turn_at_resonance_and_limits():
    assert steady_state_amplitude_phase(M, 0.8, K, 1.0, WN)[1] == pytest.approx(math.pi / 2)
    assert steady_state_amplitude_phase(M, 0.8, K, 1.0, 1e-6)[1] == pytest.approx(0.0, abs=1e-6)
    assert steady_state_amplitude_phase(M, 0.8, K, 1.0, 1e6)[1] == pytest.approx(math.pi, abs=1e-6)


def test_undamped_particular_solution_is_in_antiphase_above_resonance():
    omega, F0 = 3.0, 1.5
    X, phi = steady_state_amplitude_phase(M, 0.0, K, F0, omega)
    assert phi == math.pi and X == pytest.approx(F0 / abs(K - M * omega**2))
    # Started on it, the simulation stays on X cos(omega t - pi).
    t = np.linspace(0, 20, 201)
    p = {"m": M, "c": 0.0, "k": K, "F0": F0, "omega": omega}
    res = simulate(mck_rhs, (0, 20), [X * math.cos(-phi), 0.0], p, t_eval=t, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(res.z[:, 0], X * np.cos(omega * t - phi), atol=1e-9)


# --- the model and the rhs -----------------------------------------------------------------------------


def test_rhs_hand_values_and_jacobian():
    p = {"m": 2.0, "c": 0.5, "k": 8.0, "F0": 3.0, "omega": 2.0}
    t = 0.25 * math.pi  # cos(omega t) = cos(pi/2) = 0
    assert mck_rhs(t, [0.1, -0.4], p) == pytest.approx([-0.4, (0.0 + 0.2 - 0.8) / 2.0])
    assert mck_rhs(0.0, [0.0, 0.0], p) == pytest.approx([0.0, 1.5])  # F0/m at t = 0
    rng = np.random.default_rng(4)
    h = 1e-6
    for _ in range(5):
        z, q = MCK.sample(rng)
        fd = np.column_stack(
            [(mck_rhs(1.0, z + h * e, q) - mck_rhs(1.0, z - h * e, q)) / (2 * h) for e in np.eye(2)]
        )
        np.testing.assert_allclose(mck_jacobian(1.0, z, q), fd, rtol=1e-6, atol=1e-6)


def test_model_description():
    assert MCK.state_names == ("x", "v")
    assert set(MCK.parameter_names) == {"m", "c", "k", "F0", "omega"}
    assert MCK.rhs is mck_rhs and "k" in MCK.sketch
    assert not MCK.invariants  # energy is not conserved once c > 0 or F0 > 0
    rng = np.random.default_rng(5)
    for _ in range(100):
        z, p = MCK.sample(rng)
        assert np.all(np.isfinite(mck_rhs(0.0, z, p)))
        kinds = {"undamped", "underdamped", "critically damped", "overdamped"}
        assert damping_type(p["m"], p["c"], p["k"]) in kinds


# --- bad input -----------------------------------------------------------------------------------------

GOOD = {"m": 1.0, "c": 0.1, "k": 4.0, "F0": 1.0, "omega": 1.0}


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: mck_rhs(0.0, [1.0, 0.0], {**GOOD, "m": -1.0}), "parameter 'm' must be positive"),
        (lambda: mck_rhs(0.0, [1.0, 0.0], {**GOOD, "k": 0.0}), "parameter 'k' must be positive"),
        (lambda: mck_rhs(0.0, [1.0, 0.0], {**GOOD, "c": -0.1}), "parameter 'c' must be non-negative"),
        (lambda: mck_rhs(0.0, [1.0], GOOD), "state z must have 2 components"),
        (lambda: mck_rhs(0.0, [1.0, 0.0], {"m": 1.0, "c": 0.1, "k": 4.0}), "parameter 'F0' is missing"),
        (lambda: natural_frequency(0.0, 1.0), "m must be positive"),
        (lambda: natural_frequency(1.0, -4.0), "k must be positive"),
        (lambda: damping_ratio(1.0, -0.5, 4.0), "c must be non-negative"),
        (lambda: damping_type(-1.0, 0.5, 4.0), "m must be positive"),
        (lambda: free_response([0.0, 1.0], 1.0, 0.0, 1.0, 0.1, 0.0), "k must be positive"),
        (lambda: free_response([-1.0, 1.0], 1.0, 0.0, 1.0, 0.1, 4.0), "t must be non-negative"),
        (lambda: free_response(1.0, float("nan"), 0.0, 1.0, 0.1, 4.0), "x0 must be finite"),
        (lambda: steady_state_amplitude_phase(1.0, 0.1, 4.0, -1.0, 1.0), "F0 must be non-negative"),
        (lambda: steady_state_amplitude_phase(1.0, 0.1, 4.0, 1.0, -1.0), "omega must be non-negative"),
        (lambda: steady_state_amplitude_phase(1.0, 0.0, 4.0, 1.0, 2.0), "no steady state"),
    ],
)
def test_bad_input_raises_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- the guide's section 2.9 (course/errata/ch07_harmonic_response.md) ----------------------------------


def seed_two_exponentials(t, x0, v0, m, c, k):
    """The guide's x = c1 e^(l1 t) + c2 e^(l2 t), c1 = (x0 l2 - v0)/(l2 - l1), c2 = (v0 - x0 l1)/(l2 - l1)."""
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    l1 = -zeta * wn + wn * cmath.sqrt(zeta**2 - 1)
    l2 = -zeta * wn - wn * cmath.sqrt(zeta**2 - 1)
    with np.errstate(all="ignore"):
        gap = np.complex128(l2 - l1)
        c1, c2 = (x0 * l2 - v0) / gap, (v0 - x0 * l1) / gap
        return np.real(c1 * np.exp(l1 * t) + c2 * np.exp(l2 * t))


def test_seed_two_exponential_formula_fails_at_critical_damping():
    x0, v0 = 0.7, -1.3
    # Away from zeta = 1 the guide's c1, c2 are right ...
    for zeta in (0.0, 0.3, 3.0):
        np.testing.assert_allclose(seed_two_exponentials(T, x0, v0, M, c_for(zeta), K),
                                   expm_response(T, x0, v0, M, c_for(zeta), K), atol=1e-12)
    # ... at zeta = 1 they divide by zero: the repeated root needs the t e^(-wn t) solution
    assert np.all(np.isnan(seed_two_exponentials(T, x0, v0, M, c_for(1.0), K)))
    assert np.all(np.isfinite(free_response(T, x0, v0, M, c_for(1.0), K)))
    # ... and just above it they lose digits to cancellation, where the closed form does not
    c = c_for(1 + 1e-12)
    ref = expm_response(T, x0, v0, M, c, K)
    seed_err = np.max(np.abs(seed_two_exponentials(T, x0, v0, M, c, K) - ref))
    our_err = np.max(np.abs(free_response(T, x0, v0, M, c, K) - ref))
    assert our_err < 1e-14 and seed_err > 100 * our_err


@pytest.mark.parametrize("zeta", [1.0, 2.0])
def test_critically_and_overdamped_motion_can_cross_equilibrium_once(zeta):
    # Started towards equilibrium fast enough, the mass overshoots once before creeping back.
    x0, v0 = 1.0, -8.0
    t = np.linspace(0, 15, 3001)
    x = free_response(t, x0, v0, M, c_for(zeta), K)
    np.testing.assert_allclose(x, expm_response(t, x0, v0, M, c_for(zeta), K), atol=1e-11)
    signs = np.sign(x[np.abs(x) > 1e-12])
    assert np.count_nonzero(np.diff(signs)) == 1
    if zeta == 1.0:  # crossing where x0 + (v0 + wn x0) t = 0
        t_star = -x0 / (v0 + WN * x0)
        assert free_response(t_star, x0, v0, M, c_for(zeta), K) == pytest.approx(0.0, abs=1e-15)
        assert free_response(0.9 * t_star, x0, v0, M, c_for(zeta), K) > 0 > free_response(
            1.1 * t_star, x0, v0, M, c_for(zeta), K)


# --- the catalogued misconceptions differ from the reference -------------------------------------------


def test_every_misconception_is_distinguishable():
    p = {"m": 2.0, "c": 0.5, "k": 8.0, "F0": 3.0, "omega": 1.3}
    z, t = [0.4, -0.7], 0.9
    for mc in (wrong.rhs_sin_forcing, wrong.rhs_damping_sign, wrong.rhs_no_mass,
               wrong.rhs_only_forcing_over_m, wrong.rhs_spring_sign):
        assert not np.allclose(mc(t, z, p), mck_rhs(t, z, p), rtol=1e-3), mc.name
    for mc in (wrong.wn_no_sqrt, wrong.wn_inverted, wrong.wn_hertz):
        assert mc(2.0, 8.0 * 1.7) != pytest.approx(natural_frequency(2.0, 8.0 * 1.7), rel=1e-3), mc.name
    for mc in (wrong.zeta_c_over_2k, wrong.zeta_no_two, wrong.zeta_decay_rate):
        assert mc(2.0, 0.5, 8.0 * 1.7) != pytest.approx(damping_ratio(2.0, 0.5, 8.0 * 1.7), rel=1e-3), mc.name
    cases = [(M, 0.0, K), (M, c_for(0.3), K), (M, c_for(2.0), K), (3.0, 9.0, 1.0)]
    for mc in (wrong.type_no_undamped, wrong.type_swapped, wrong.type_critical_2k):
        assert any(mc(*mck) != damping_type(*mck) for mck in cases), mc.name
    for mc in (wrong.free_two_exponentials, wrong.free_wn_for_wd, wrong.free_missing_decay_term):
        zeta = 1.0 if mc is wrong.free_two_exponentials else 0.3
        got = mc(T, 0.7, -1.3, M, c_for(zeta), K)
        assert not np.allclose(got, free_response(T, 0.7, -1.3, M, c_for(zeta), K), atol=1e-4), mc.name
    assert wrong.free_two_exponentials.errata == "ch07:1"
    for mc in (wrong.steady_arctan, wrong.steady_no_damping, wrong.steady_static):
        args = (M, 0.8, K, 1.5, 2.6)
        assert not np.allclose(mc(*args), steady_state_amplitude_phase(*args), rtol=1e-3), mc.name


def _settling_time(zeta, band=0.02, wn=1.0):
    """Last time |x| leaves the band, for a release from rest at x0 = 1 (dense grid, then bisection)."""
    from scipy.optimize import brentq

    from course.vibration import free_response

    m, k = 1.0, wn**2
    c = 2.0 * zeta * math.sqrt(k * m)
    t = np.linspace(0.0, 30.0, 30001)
    x = np.asarray(free_response(t, 1.0, 0.0, m, c, k))
    outside = np.nonzero(np.abs(x) > band)[0]
    i = outside[-1]
    return brentq(lambda s: abs(float(free_response(np.array([s]), 1.0, 0.0, m, c, k)[0])) - band, t[i], t[i + 1])


def test_critical_damping_is_not_the_fastest_to_settle():
    # Errata ch07:3 -- a slightly underdamped system enters the 2 % band first.
    t_under, t_crit = _settling_time(0.8), _settling_time(1.0)
    assert t_under < t_crit
    # Hand check at zeta = 1: (1 + t) e^(-t) = 0.02 at t ~ 5.834.
    assert t_crit == pytest.approx(5.8339, abs=1e-3)
    assert 3.0 < t_under < 4.5


# --- the best damping ratio for settling: 2 % and 5 % bands (issue: "zeta around 0.7 to 0.8") -----------


def _settling_on_grid(zetas, band, wn=1.0):
    """omega_n t_s on a fine time grid: the first sample after the last one outside the band (x0 = 1, at rest)."""
    t = np.linspace(0.0, 12.0, 24001)  # omega_n t, step 5e-4
    out = []
    for zeta in zetas:
        x = np.asarray(free_response(t, 1.0, 0.0, 1.0, 2.0 * zeta, 1.0))
        out.append(t[np.nonzero(np.abs(x) > band)[0][-1] + 1])
    return np.array(out)


def _zeta_where_overshoot_equals(band):
    """The separate method: the single overshoot exp(-zeta pi / sqrt(1 - zeta^2)) equals the band."""
    from scipy.optimize import brentq

    return brentq(lambda z: math.exp(-z * math.pi / math.sqrt(1.0 - z * z)) - band, 0.05, 0.999, xtol=1e-12)


@pytest.mark.parametrize(("band", "zeta_star"), [(0.02, 0.78), (0.05, 0.69)])
def test_the_fastest_settling_damping_ratio_is_where_the_overshoot_equals_the_band(band, zeta_star):
    best = _zeta_where_overshoot_equals(band)
    assert round(best, 2) == zeta_star
    # The overshoot of a release from rest really is that exponential: the first minimum, at omega_d t = pi.
    wd = math.sqrt(1 - best**2)
    assert free_response(math.pi / wd, 1.0, 0.0, 1.0, 2 * best, 1.0) == pytest.approx(-band, rel=1e-9)
    # The fine-grid minimum of the settling time sits at that zeta (grid step 1e-3).
    zetas = np.arange(0.40, 1.001, 0.001)
    ts = _settling_on_grid(zetas, band)
    assert abs(zetas[np.argmin(ts)] - best) <= 1.5e-3
    # Just below it the overshoot leaves the band and the settling time jumps up by a whole half cycle.
    below, above = _settling_on_grid([best - 2e-3, best + 2e-3], band)
    assert below > above + 1.0


def test_just_below_the_optimum_underdamping_is_no_faster_than_critical():
    t_crit = _settling_on_grid([1.0], 0.02)[0]
    assert t_crit == pytest.approx(5.834, abs=2e-3)  # (1 + u) e^(-u) = 0.02
    slow = _settling_on_grid(np.arange(0.56, 0.731, 0.01), 0.02)
    assert np.all(slow > t_crit)  # zeta = 0.56 ... 0.73: slower than zeta = 1
    near = _settling_on_grid(np.arange(0.54, 0.771, 0.01), 0.02)
    assert np.all(near > 0.9 * t_crit)  # ... and up to 0.77 at most 10 % faster
    best = _settling_on_grid([_zeta_where_overshoot_equals(0.02) + 1e-9], 0.02)[0]
    assert best == pytest.approx(3.60, abs=0.01)
    # The 5 % band: optimum 0.69 settles at omega_n t = 2.86, critical damping at 4.74.
    assert _settling_on_grid([_zeta_where_overshoot_equals(0.05) + 1e-9], 0.05)[0] == pytest.approx(2.86, abs=0.01)
    assert _settling_on_grid([1.0], 0.05)[0] == pytest.approx(4.744, abs=2e-3)


def test_the_overdamped_throw_needs_almost_twice_the_speed_to_cross():
    """m = 1, k = 4, c = 10 (zeta = 2.5), x0 = 1: with v0 = -5, v0 + zeta omega_n x0 = 0 exactly."""
    m, c, k, x0 = 1.0, 10.0, 4.0, 1.0
    a, g = c / (2 * m), math.sqrt((c / (2 * m)) ** 2 - k / m)
    assert -5.0 + a * x0 == 0.0
    threshold = -(a + g) * x0  # the fast root times x0: x = 0 needs tanh(g t) = -g x0 / (v0 + a x0) < 1
    assert threshold == pytest.approx(-9.58, abs=5e-3)
    t = np.linspace(0.0, 6.0, 601)  # a crossing, if any, is before 1 s; after it x only creeps back
    for v0, crosses in ((-5.0, False), (threshold + 0.05, False), (threshold - 0.05, True)):
        x = expm_response(t, x0, v0, m, c, k)  # independent of free_response
        assert bool(np.any(x < 0)) is crosses, v0
        np.testing.assert_allclose(free_response(t, x0, v0, m, c, k), x, atol=1e-12)


# --- k < 0: the unstable "spring" ------------------------------------------------------------------------


def test_damping_type_refuses_a_negative_spring_and_the_motion_diverges():
    with pytest.raises(ValueError, match="unstable"):
        damping_type(1.0, 0.4, -4.0)
    with pytest.raises(ValueError, match="unstable"):
        damping_type(1.0, 0.4, 0.0)
    # The motion it refuses to classify: one real positive root, and e^(A t) grows like it.
    roots = np.roots([1.0, 0.4, -4.0])
    assert np.all(roots.imag == 0) and max(roots.real) > 0 > min(roots.real)
    lam = max(roots.real)
    x = expm_response(np.array([10.0, 11.0]), 0.01, 0.0, 1.0, 0.4, -4.0)
    assert x[1] / x[0] == pytest.approx(math.exp(lam), rel=1e-6)


# --- log_decrement on simulated measurements ---------------------------------------------------------


def _peaks_by_find_peaks(t, x):
    """An independent peak-by-peak estimate: scipy's find_peaks, first and last positive peak."""
    from scipy.signal import find_peaks

    x = np.asarray(x)
    peaks, _ = find_peaks(x, prominence=0.05 * x.max())
    peaks = np.r_[0, peaks]  # released from rest: the record starts on a peak
    n = peaks.size - 1
    delta = math.log(x[peaks[0]] / x[peaks[-1]]) / n
    return delta / math.sqrt(4 * math.pi**2 + delta**2), 2 * math.pi * n / (t[peaks[-1]] - t[peaks[0]])


def test_the_record_follows_its_noise_model():
    rng = np.random.default_rng(5)
    zeta, wn, x0 = 0.05, 3.0, 0.02
    t, x = free_vibration_record(rng, zeta, wn, x0)
    wd = wn * math.sqrt(1 - zeta**2)
    assert t[1] - t[0] == pytest.approx(2 * math.pi / wd / RECORD_SAMPLES_PER_PERIOD, rel=1e-12)
    clean = free_response(t, x0, 0.0, 1.0, 2 * zeta * wn, wn**2)  # tested against expm above
    resid = x - clean
    assert np.std(resid) == pytest.approx(RECORD_NOISE * x0, rel=0.1)
    assert abs(np.mean(resid)) < 5 * RECORD_NOISE * x0 / math.sqrt(t.size)
    assert x0 * math.exp(-zeta * wn * t[-1]) == pytest.approx(0.05 * x0, rel=0.01)  # runs down to 5 %
    with pytest.raises(ValueError, match="underdamped"):
        free_vibration_record(rng, 1.0, 3.0, 0.02)


@pytest.mark.parametrize(("zeta", "wn"), [(0.01, 2.0), (0.05, 10.0), (0.2, 1.0), (0.35, 25.0), (0.6, 4.0)])
def test_log_decrement_recovers_the_parameters_of_noisy_and_clean_records(zeta, wn):
    wd = wn * math.sqrt(1 - zeta**2)
    t, x = free_vibration_record(np.random.default_rng(11), zeta, wn, 0.03)
    z_est, wd_est = log_decrement(t, x)
    assert z_est == pytest.approx(zeta, rel=2e-3) and wd_est == pytest.approx(wd, rel=1e-3)
    t, x = free_vibration_record(np.random.default_rng(11), zeta, wn, 0.03, noise=0.0)
    z_est, wd_est = log_decrement(t, x)
    assert z_est == pytest.approx(zeta, rel=1e-7) and wd_est == pytest.approx(wd, rel=1e-8)


def test_a_peak_by_peak_estimate_meets_the_grading_tolerance():
    """The exercise accepts 2 %: an independent first-and-last-peak estimate stays inside it."""
    rng = np.random.default_rng(2024)
    for _ in range(60):
        zeta, wn = rng.uniform(0.02, 0.35), rng.uniform(1.0, 30.0)
        t, x = free_vibration_record(rng, zeta, wn, rng.uniform(0.005, 0.05))
        ref, est = log_decrement(t, x), _peaks_by_find_peaks(t, x)
        assert est[0] == pytest.approx(ref[0], rel=0.02) and est[1] == pytest.approx(ref[1], rel=0.02)


def test_log_decrement_misconceptions_miss_by_more_than_the_tolerance():
    zeta, wn = 0.3, 5.0
    t, x = free_vibration_record(np.random.default_rng(3), zeta, wn, 0.02)
    ref = log_decrement(t, x)
    # the uncorrected zeta = delta / 2 pi is zeta / sqrt(1 - zeta^2): 4.8 % high at zeta = 0.3
    assert wrong.logdec_no_sqrt(t, x)[0] == pytest.approx(zeta / math.sqrt(1 - zeta**2), rel=0.01)
    for mc in (wrong.logdec_no_sqrt, wrong.logdec_counts_peaks, wrong.logdec_half_periods, wrong.logdec_returns_wn,
               wrong.logdec_hertz):
        got = mc(t, x)
        assert any(abs(g / r - 1) > 0.03 for g, r in zip(got, ref, strict=True)), mc.name


# --- transmissibility against a simulated base excitation --------------------------------------------


def _base_rhs(t, z, p):
    """m x'' = -c (x' - y') - k (x - y), y = Y cos(omega t): spring and damper act on the relative motion."""
    y, ydot = p["Y"] * math.cos(p["omega"] * t), -p["Y"] * p["omega"] * math.sin(p["omega"] * t)
    return [z[1], (-p["c"] * (z[1] - ydot) - p["k"] * (z[0] - y)) / p["m"]]


@pytest.mark.parametrize(("zeta", "r"), [(0.05, 0.5), (0.1, 1.0), (0.2, math.sqrt(2)), (0.3, 2.5), (0.7, 3.0),
                                         (1.5, 0.8)])
def test_transmissibility_is_the_steady_amplitude_of_a_simulated_base_excitation(zeta, r):
    m, k, Y = 2.0, 18.0, 0.01  # omega_n = 3 rad/s
    wn = math.sqrt(k / m)
    p = {"m": m, "c": 2 * zeta * math.sqrt(k * m), "k": k, "Y": Y, "omega": r * wn}
    slowest = wn * (zeta - math.sqrt(zeta**2 - 1)) if zeta > 1 else zeta * wn  # decay rate of the transient
    settle = 12.0 / slowest  # the transient has decayed to e^-12
    period = 2 * math.pi / p["omega"]
    t_eval = np.linspace(settle, settle + 3 * period, 3001)
    run = simulate(_base_rhs, (0.0, settle + 3 * period), [0.0, 0.0], p, t_eval=t_eval, rtol=1e-10, atol=1e-13)
    measured = 0.5 * np.ptp(run.z[:, 0]) / Y
    assert transmissibility(zeta, r) == pytest.approx(measured, rel=1e-4)


def test_transmissibility_hand_values_and_python_control():
    assert transmissibility(0.3, 0.0) == 1.0
    for zeta in (0.0, 0.1, 0.5, 2.0):
        assert transmissibility(zeta, math.sqrt(2)) == pytest.approx(1.0, rel=1e-14)
    assert transmissibility(0.1, 1.0) == pytest.approx(math.sqrt(1.04) / 0.2, rel=1e-14)
    assert transmissibility(0.0, 3.0) == pytest.approx(1 / 8, rel=1e-14)
    # |(c s + k) / (m s^2 + c s + k)| on s = i omega
    m, c, k = 1.5, 0.9, 6.0
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    omegas = np.linspace(0.1, 10.0, 50)
    resp = control.frequency_response(control.tf([c, k], [m, c, k]), omegas)
    np.testing.assert_allclose(transmissibility(zeta, omegas / wn), np.ravel(resp.magnitude), rtol=1e-12)
    # isolation (|X/Y| < 1) exactly where r > sqrt(2), and more damping isolates worse there
    r = np.linspace(0.0, 5.0, 501)
    assert np.array_equal(transmissibility(0.2, r) < 1 - 1e-12, r > math.sqrt(2) + 1e-9)
    assert np.all(transmissibility(0.5, r[r > 1.5]) > transmissibility(0.1, r[r > 1.5]))
    with pytest.raises(ValueError, match="no steady state"):
        transmissibility(0.0, 1.0)


def test_transmissibility_misconceptions_are_wrong():
    for mc in (wrong.transmissibility_magnification, wrong.transmissibility_no_two, wrong.transmissibility_squared):
        assert mc(0.3, 2.0) != pytest.approx(transmissibility(0.3, 2.0), rel=1e-3), mc.name
