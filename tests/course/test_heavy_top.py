"""The heavy symmetric top: independent derivations, the three integrals, nutation bounds, steady and
torque-free precession, and the guide's gyroscope program shown wrong."""

import math

import numpy as np
import pytest
import sympy as sp
import sympy.physics.mechanics as me
from scipy.spatial.transform import Rotation

from autograder.misconceptions import ch05_euler_equations as catalogue
from course.heavy_top import (
    GYROSCOPE_Z0,
    HEAVY_TOP,
    nutation_bounds,
    steady_precession_rates,
    symmetry_axis,
    top_euler_rates,
    top_initial_state,
    top_invariants,
    top_rhs,
)
from dyncourse.simulate import Event, simulate

P = HEAVY_TOP.defaults()


def _run(z0, p, t_end, *, method="DOP853", rtol=1e-11, atol=1e-11, **kw):
    res = simulate(top_rhs, (0.0, t_end), z0, p, method=method, rtol=rtol, atol=atol,
                   state_names=HEAVY_TOP.state_names, **kw)
    assert res.success, res.message
    return res


def _relative_drift(values):
    values = np.asarray(values)
    return np.max(np.abs(values - values[0]), axis=0) / np.abs(values[0])


def _frame_matrix(angles):
    """Inertial-to-body matrix of 3-1-3 angles, from scipy alone."""
    return Rotation.from_euler("ZXZ", angles).as_matrix().T


# --- independent derivation 1: Lagrange's equations from sympy.physics.mechanics ------------------------

@pytest.fixture(scope="module")
def lagrange_wdot():
    """(w1', w2', w3') from Lagrange's equations, as a function of (angles, angle rates, I1, I3, m, g, l)."""
    phi, theta, psi = me.dynamicsymbols("phi theta psi")
    I1, I3, m, g, l = sp.symbols("I1 I3 m g l", positive=True)
    N = me.ReferenceFrame("N")
    B = me.ReferenceFrame("B")
    B.orient_body_fixed(N, (phi, theta, psi), "313")
    O = me.Point("O")
    O.set_vel(N, 0)
    G = O.locatenew("G", l * B.z)
    G.v2pt_theory(O, N, B)
    # I1 is about the pivot; the central moment follows from the parallel-axis theorem.
    top = me.RigidBody("top", G, B, m, (me.inertia(B, I1 - m * l**2, I1 - m * l**2, I3), G))
    top.potential_energy = m * g * G.pos_from(O).dot(N.z)
    lm = me.LagrangesMethod(me.Lagrangian(N, top), [phi, theta, psi])
    lm.form_lagranges_equations()
    q = [phi, theta, psi]
    qd = [x.diff() for x in q]
    qdd = list(lm.rhs()[3:])
    # the state's w, defined by the spec from the angle rates, and their time derivatives
    w = [qd[1], qd[0] * sp.sin(theta), qd[0] * sp.cos(theta) + qd[2]]
    wdot = [wi.diff() for wi in w]
    wdot = [e.subs({qd[i].diff(): qdd[i] for i in range(3)}) for e in wdot]
    xs = sp.symbols("x0:6")
    wdot = [e.subs(dict(zip(qd, xs[3:], strict=True))).subs(dict(zip(q, xs[:3], strict=True))) for e in wdot]
    return sp.lambdify((*xs, I1, I3, m, g, l), wdot, "math")


def test_rhs_matches_lagrange_equations(lagrange_wdot):
    rng = np.random.default_rng(1)
    for _ in range(30):
        z, p = HEAVY_TOP.sample(rng)
        phi, theta, psi, w1, w2, w3 = z
        rates = [w2 / math.sin(theta), w1, w3 - w2 * math.cos(theta) / math.sin(theta)]
        got = top_rhs(0.0, z, p)
        np.testing.assert_allclose(got[:3], rates, rtol=1e-13, atol=1e-13)
        truth = lagrange_wdot(phi, theta, psi, *rates, p["I1"], p["I3"], p["m"], p["g"], p["l"])
        np.testing.assert_allclose(got[3:], truth, rtol=1e-10, atol=1e-10 * (1 + np.max(np.abs(truth))))


# --- independent derivation 2: body-frame Euler equations, spin angle kept -------------------------------

def _body_frame_top(t, y, p):
    """State [phi, theta, psi, wb1, wb2, wb3] with wb the BODY components; torque and rates via scipy."""
    angles, wb = y[:3], y[3:]
    C = _frame_matrix(angles)
    inertia = np.array([p["I1"], p["I1"], p["I3"]])
    moment = np.cross([0.0, 0.0, p["l"]], C @ [0.0, 0.0, -p["m"] * p["g"]])
    wb_dot = (moment - np.cross(wb, inertia * wb)) / inertia
    # omega = phidot n3 + thetadot a1 + psidot b3, each axis in body components
    a1 = Rotation.from_euler("z", angles[2]).as_matrix().T @ [1.0, 0.0, 0.0]
    rates = np.linalg.solve(np.column_stack([C @ [0.0, 0.0, 1.0], a1, [0.0, 0.0, 1.0]]), wb)
    return np.concatenate([rates, wb_dot])


@pytest.mark.parametrize("case", ["gyroscope", "sampled"])
def test_rhs_matches_body_frame_euler_equations(case):
    if case == "gyroscope":
        z0, p, t_end = GYROSCOPE_Z0, P, 2.0
    else:
        z0, p = HEAVY_TOP.sample(np.random.default_rng(2))
        t_end = 5.0
    t = np.linspace(0.0, t_end, 41)
    res = _run(z0, p, t_end, t_eval=t)
    wb0 = Rotation.from_euler("z", z0[2]).as_matrix().T @ z0[3:]  # body = rot3(psi) @ axis-frame
    ref = simulate(_body_frame_top, (0.0, t_end), np.concatenate([z0[:3], wb0]), p, t_eval=t,
                   method="DOP853", rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(res.z[:, :3], ref.z[:, :3], atol=1e-7)
    for z, y in zip(res.z, ref.z, strict=True):
        np.testing.assert_allclose(Rotation.from_euler("z", z[2]).as_matrix().T @ z[3:], y[3:], atol=1e-6)


def test_non_spinning_top_falls_like_an_inverted_compound_pendulum():
    # No spin: I1 thetaddot = m g l sin(theta), away from the vertical (centre of mass above the pivot).
    for theta in (0.3, 1.2, 2.5):
        got = top_rhs(0.0, [0.4, theta, 0.1, 0.0, 0.0, 0.0], P)
        assert got[3] == pytest.approx(P["m"] * P["g"] * P["l"] * math.sin(theta) / P["I1"], rel=1e-14)
        np.testing.assert_array_equal(got[[0, 1, 2, 4, 5]], 0.0)


# --- integrals, nutation, precession --------------------------------------------------------------------

@pytest.fixture(scope="module")
def gyroscope_30s():
    return _run(GYROSCOPE_Z0, P, 30.0)


def test_invariants_match_their_vector_definitions():
    rng = np.random.default_rng(3)
    for _ in range(10):
        z, p = HEAVY_TOP.sample(rng)
        C = _frame_matrix(z[:3])
        wb = Rotation.from_euler("z", z[2]).as_matrix().T @ z[3:]
        inertia = np.diag([p["I1"], p["I1"], p["I3"]])
        H_inertial = C.T @ inertia @ wb
        height = p["l"] * (C.T @ [0.0, 0.0, 1.0])[2]  # centre of mass above the pivot
        energy = 0.5 * wb @ inertia @ wb + p["m"] * p["g"] * height
        np.testing.assert_allclose(top_invariants(z, p), [energy, H_inertial[2], (inertia @ wb)[2]],
                                   rtol=1e-12, atol=1e-12)


def test_gyroscope_conserves_its_three_integrals_over_30_s(gyroscope_30s):
    inv = np.array([top_invariants(z, P) for z in gyroscope_30s.z])
    drift = _relative_drift(inv)
    assert np.all(drift < 1e-8), drift
    # the energy also to 1e-8 of its part that is not the (constant) spin energy
    tilt_energy = inv[:, 0] - 0.5 * inv[:, 2] ** 2 / P["I3"]
    assert np.max(np.abs(tilt_energy - tilt_energy[0])) < 1e-8 * abs(tilt_energy[0])


def test_sampled_tops_conserve_their_integrals_over_30_s():
    rng = np.random.default_rng(4)
    for _ in range(2):
        z0, p = HEAVY_TOP.sample(rng)
        res = _run(z0, p, 30.0)
        values = HEAVY_TOP.invariant_values(res.z, p)
        for name, v in values.items():
            assert _relative_drift(v) < 1e-8, (name, _relative_drift(v))


def _turning_points(z0, p, t_end):
    def thetadot(t, z, p):
        return z[3]

    res = _run(z0, p, t_end, rtol=1e-12, atol=1e-12, events=Event(thetadot, name="turn"),
               dense_output=True)
    return res, res.z_events["turn"][:, 1]


@pytest.mark.parametrize("case", ["gyroscope", "sampled"])
def test_nutation_turns_at_the_roots_of_the_cubic(case):
    if case == "gyroscope":
        z0, p = GYROSCOPE_Z0, P
    else:
        z0, p = HEAVY_TOP.sample(np.random.default_rng(5))
        assert z0[3] != 0.0  # starts mid-nod
    bounds = nutation_bounds(z0, p)
    assert bounds.theta_max - bounds.theta_min > 1e-3
    res, turns = _turning_points(z0, p, 5.0)
    assert turns.size >= 4
    # every turning point is one of the two roots ...
    at_root = np.minimum(np.abs(turns - bounds.theta_min), np.abs(turns - bounds.theta_max))
    assert np.max(at_root) < 1e-8, at_root
    assert np.any(np.abs(turns - bounds.theta_min) < 1e-8) and np.any(np.abs(turns - bounds.theta_max) < 1e-8)
    # ... and in between theta stays inside the band
    theta = res.sol(np.linspace(0.0, 5.0, 20001))[1]
    assert theta.min() > bounds.theta_min - 1e-9 and theta.max() < bounds.theta_max + 1e-9


def test_guide_gyroscope_nods_by_several_degrees():
    # The default disc and the guide's start give a visible nutation (the docstring's 26.3 to 30 deg).
    bounds = nutation_bounds(GYROSCOPE_Z0, P)
    assert math.degrees(bounds.theta_max) == pytest.approx(30.0, abs=1e-9)
    assert math.degrees(bounds.theta_min) == pytest.approx(26.29, abs=0.01)


@pytest.mark.parametrize("root", [0, 1])
def test_steady_precession_stays_steady(root):
    theta0, w3 = 1.0, 40.0
    rate = steady_precession_rates(theta0, w3, P)[root]
    z0 = [0.0, theta0, 0.0, 0.0, rate * math.sin(theta0), w3]
    t = np.linspace(0.0, 10.0, 101)
    res = _run(z0, P, 10.0, t_eval=t)
    assert np.max(np.abs(res["theta"] - theta0)) < 1e-8
    np.testing.assert_allclose(res["phi"], rate * t, rtol=1e-9, atol=1e-9)
    bounds = nutation_bounds(z0, P)
    assert bounds.theta_max - bounds.theta_min < 1e-6
    # A start 5 % off the steady rate nods visibly, so the check above can tell.
    z_off = [0.0, theta0, 0.0, 0.0, 1.05 * rate * math.sin(theta0), w3]
    assert np.ptp(_run(z_off, P, 2.0)["theta"]) > 1e-4


def test_steady_precession_in_terms_of_psidot_gives_the_same_rates():
    theta0, w3 = 0.8, 30.0
    for rate in steady_precession_rates(theta0, w3, P):
        psidot = w3 - rate * math.cos(theta0)
        assert any(r == pytest.approx(rate, rel=1e-10) for r in
                   steady_precession_rates(theta0, psidot, P, spin_is="psidot"))


def test_fast_top_precession_rates_approach_the_gyroscope_limits():
    # For a fast top: slow ~ m g l / (I3 w3), fast ~ I3 w3 / (I1 cos(theta)).
    theta0, w3 = 0.5, 1e4
    slow, fast = steady_precession_rates(theta0, w3, P)
    mgl = P["m"] * P["g"] * P["l"]
    assert slow == pytest.approx(mgl / (P["I3"] * w3), rel=1e-6)
    assert fast == pytest.approx(P["I3"] * w3 / (P["I1"] * math.cos(theta0)), rel=1e-6)


def test_torque_free_top_precesses_at_the_analytic_rate():
    # No gravity and H along the vertical: the axis cones round it at Omega_p = I3 w3 / (I1 cos(theta))
    # in space, and the body spins relative to the axis frame at (I1 - I3) / I1 * w3.
    p = dict(P, g=0.0)
    theta0, w3 = 0.7, 5.0
    w2 = p["I3"] * w3 * math.tan(theta0) / p["I1"]  # I1 w2 / sin = I3 w3 / cos: H has no e1, e2 part off n3
    omega_p = p["I3"] * w3 / (p["I1"] * math.cos(theta0))
    t = np.linspace(0.0, 10.0, 101)
    res = _run([0.2, theta0, -0.3, 0.0, w2, w3], p, 10.0, t_eval=t)
    np.testing.assert_allclose(res["theta"], theta0, atol=1e-10)
    np.testing.assert_allclose(res["phi"], 0.2 + omega_p * t, rtol=1e-10, atol=1e-9)
    body_rate = (p["I1"] - p["I3"]) / p["I1"] * w3
    np.testing.assert_allclose(res["psi"], -0.3 + body_rate * t, rtol=1e-10, atol=1e-9)
    assert steady_precession_rates(theta0, w3, p) == pytest.approx((0.0, omega_p), rel=1e-12)


# --- helpers used by the animator -----------------------------------------------------------------------

def test_initial_state_is_the_body_angular_velocity_in_the_axis_frame():
    rng = np.random.default_rng(6)
    h = 1e-6
    for _ in range(10):
        angles = rng.uniform(-math.pi, math.pi, 3)
        angles[1] = rng.uniform(0.2, 2.9)
        rates = rng.uniform(-5.0, 5.0, 3)
        C = _frame_matrix(angles)
        Cdot = (_frame_matrix(angles + h * rates) - _frame_matrix(angles - h * rates)) / (2 * h)
        W = -Cdot @ C.T
        wb = np.array([W[2, 1], W[0, 2], W[1, 0]])
        w_axis_frame = Rotation.from_euler("z", angles[2]).as_matrix() @ wb
        z0 = top_initial_state(*angles, *rates)
        np.testing.assert_allclose(z0[:3], angles, rtol=0, atol=0)
        np.testing.assert_allclose(z0[3:], w_axis_frame, atol=1e-7)
        np.testing.assert_allclose(top_euler_rates(z0), rates, atol=1e-12)


def test_symmetry_axis_matches_scipy():
    rng = np.random.default_rng(7)
    for phi, theta, psi in rng.uniform(-3.0, 3.0, size=(10, 3)):
        axis = Rotation.from_euler("ZXZ", [phi, theta, psi]).apply([0.0, 0.0, 1.0])
        np.testing.assert_allclose(symmetry_axis(phi, theta), axis, atol=1e-15)


# --- bad input ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("theta", [0.0, math.pi])
def test_theta_on_the_vertical_is_refused(theta):
    with pytest.raises(ValueError, match="theta"):
        top_rhs(0.0, [0.0, theta, 0.0, 0.1, 0.2, 3.0], P)
    with pytest.raises(ValueError, match="theta0"):
        top_initial_state(0.0, theta, 0.0, 1.0, 0.0, 10.0)


def test_bad_parameters_and_states_are_named():
    z = GYROSCOPE_Z0
    with pytest.raises(ValueError, match="'I1'"):
        top_rhs(0.0, z, dict(P, I1=-2.5))
    with pytest.raises(ValueError, match="'I3'"):
        top_invariants(z, dict(P, I3=0.0))
    with pytest.raises(ValueError, match="'l' is missing"):
        top_rhs(0.0, z, {k: v for k, v in P.items() if k != "l"})
    with pytest.raises(ValueError, match="6 components"):
        top_rhs(0.0, z[:5], P)
    with pytest.raises(ValueError, match="non-finite components: w2"):
        top_rhs(0.0, [0.0, 0.5, 0.0, 0.0, math.nan, 1.0], P)
    with pytest.raises(ValueError, match="too slowly"):
        steady_precession_rates(0.5, 1.0, P)
    with pytest.raises(ValueError, match="spin_is"):
        steady_precession_rates(0.5, 100.0, P, spin_is="omega")


def test_sampler_keeps_away_from_gimbal_lock():
    rng = np.random.default_rng(8)
    for _ in range(50):
        z, p = HEAVY_TOP.sample(rng)
        assert 0.2 <= z[1] <= 2.9
        assert np.all(np.isfinite(top_rhs(0.0, z, p)))
        assert set(HEAVY_TOP.invariant_values(z, p)) == {"energy", "H_vertical", "H_axis"}


# --- the guide's gyroscope (sections 6.5 and 7.2) -------------------------------------------------------

SEED = {"I1": 2.5, "I3": 1.0, "m": 0.01, "l": 0.02, "g": 9.81e-2, "mglI": 196 / 2.52, "reltol": 10e-6}


def _seed_rotating_top(t, zz, k):
    """The guide's rotating_top_fun, equations (147)-(149) and (154)-(156), transcribed."""
    I1, I3, mglI = k["I1"], k["I3"], k["mglI"]
    st = math.sin(zz[1])
    return [zz[4] / st,
            zz[3],
            -zz[4] / math.tan(zz[1]) + zz[5],
            (1 - I3 / I1) * zz[4] * zz[5] - mglI * st,
            (I3 / I1 - 1) * zz[5] * zz[3],
            0.0]


def _seed_run(t_end=30.0):
    z0 = top_initial_state(0.0, math.radians(30.0), 0.0, 3.0, 0.0, 100.0)  # the guide's start
    res = simulate(_seed_rotating_top, (0.0, t_end), z0, SEED, method="DOP853", rtol=1e-11, atol=1e-11)
    assert res.success
    return res


def _h_vertical(z, I1, I3):
    return I1 * z[:, 4] * np.sin(z[:, 1]) + I3 * z[:, 5] * np.cos(z[:, 1])


def test_seed_gyroscope_does_not_conserve_vertical_angular_momentum(gyroscope_30s):
    seed = _seed_run()
    assert _relative_drift(_h_vertical(seed.z, SEED["I1"], SEED["I3"])) > 1e-2
    # the same measure on the course's top, from the same start, is at round-off level
    assert _relative_drift(_h_vertical(gyroscope_30s.z, P["I1"], P["I3"])) < 1e-10


def test_seed_gravity_sign_makes_a_hanging_top():
    # At rest the guide's top rises toward the vertical instead of falling away from it ...
    z = [0.0, 0.5, 0.0, 0.0, 0.0, 0.0]
    assert _seed_rotating_top(0.0, z, SEED)[3] < 0.0 < top_rhs(0.0, z, P)[3]
    # ... and the energy its equations keep is that of a centre of mass BELOW the pivot.
    seed = _seed_run()
    w, theta = seed.z[:, 3:], seed.z[:, 1]
    kinetic = 0.5 * SEED["I1"] * (w[:, 0] ** 2 + w[:, 1] ** 2) + 0.5 * SEED["I3"] * w[:, 2] ** 2
    mgl = SEED["mglI"] * SEED["I1"]
    assert _relative_drift(kinetic - mgl * np.cos(theta)) < 1e-9
    assert _relative_drift(kinetic + mgl * np.cos(theta)) > 1e-5


def test_seed_gyroscope_constants_are_inconsistent():
    m, l, g, I1 = SEED["m"], SEED["l"], SEED["g"], SEED["I1"]
    # 9.81e-2 is neither 9.81 m/s^2 nor 981 cm/s^2.
    assert not math.isclose(g, 9.81) and not math.isclose(g, 981.0)
    # 196 is m [g] * g [m/s^2] * l [cm], a mix of units; in any one system mgl/I1 is far from 196/2.52.
    assert (m * 1000) * 9.81 * (l * 100) == pytest.approx(196.0, rel=2e-3)
    for mgl_over_I1 in (m * 9.81 * l / I1, (m * 1000) * 981 * (l * 100) / I1, m * g * l / I1):
        assert not 0.1 < mgl_over_I1 / SEED["mglI"] < 10.0


def test_course_defaults_are_one_real_body():
    # A thin uniform disc: I3 = m r^2 / 2 gives r; then I1 about the pivot must be m r^2 / 4 + m l^2.
    r2 = 2.0 * P["I3"] / P["m"]
    assert P["I1"] == pytest.approx(P["m"] * r2 / 4 + P["m"] * P["l"] ** 2, rel=1e-12)
    assert P["g"] == 9.81


def test_seed_reltol_is_looser_than_it_reads_and_too_loose(gyroscope_30s):
    assert SEED["reltol"] == 1e-5  # MATLAB reads 10e-6 as 10 * 10^-6, as Python does
    loose = _run(GYROSCOPE_Z0, P, 30.0, method="LSODA", rtol=SEED["reltol"], atol=1e-6)
    h_z = [top_invariants(z, P)[1] for z in loose.z]
    assert _relative_drift(h_z) > 1e-6
    tight = [top_invariants(z, P)[1] for z in gyroscope_30s.z]
    assert _relative_drift(tight) < 1e-8


def test_seed_rate_plot_shows_the_angular_velocity_not_the_euler_rates():
    """7.2 plots zout(:,4:6) as "phi dot, theta dot, psi dot": they are w1 = thetadot, w2 = phidot sin(theta)
    and w3 = phidot cos(theta) + psidot. The Euler rates here come from central differences of the angles."""
    t = np.linspace(0.0, 0.5, 5001)
    res = _run(GYROSCOPE_Z0, P, 0.5, t_eval=t)
    phi, theta, psi, w1, w2, w3 = res.z.T
    phidot, thetadot, psidot = (np.gradient(a, t)[2:-2] for a in (phi, theta, psi))
    inner = slice(2, -2)
    scale = np.max(np.abs(w2))
    # What the columns are ...
    np.testing.assert_allclose(w1[inner], thetadot, atol=1e-3 * scale)
    np.testing.assert_allclose(w2[inner], phidot * np.sin(theta[inner]), atol=1e-3 * scale)
    np.testing.assert_allclose(w3[inner], phidot * np.cos(theta[inner]) + psidot, atol=1e-3 * np.max(np.abs(w3)))
    # ... and what the labels say they are, off by far more than the differencing error.
    assert np.max(np.abs(w1[inner] - phidot)) > 0.5 * np.max(np.abs(phidot))
    assert np.max(np.abs(w2[inner] - phidot)) > 0.4 * np.max(np.abs(phidot))   # sin(30 deg) = 0.5
    assert np.ptp(w3) < 1e-9 * abs(w3[0]) and np.ptp(psidot) > 1.0                # w3 constant, psidot nods


def _nutation_frequency(z0, p):
    """1 / period of theta, from the cubic: T = 2 * integral of du / sqrt(f(u)) between its roots."""
    from scipy.integrate import quad

    I1, I3, mgl = p["I1"], p["I3"], p["m"] * p["g"] * p["l"]
    _, theta, _, w1, w2, w3 = z0
    energy = 0.5 * I1 * (w1**2 + w2**2) + 0.5 * I3 * w3**2 + mgl * math.cos(theta)
    h_z, h_3 = I1 * w2 * math.sin(theta) + I3 * w3 * math.cos(theta), I3 * w3
    alpha, beta, a, b = (2 * energy - h_3**2 / I3) / I1, 2 * mgl / I1, h_z / I1, h_3 / I1
    roots = np.sort(np.roots([beta, -(alpha + b * b), 2 * a * b - beta, alpha - a * a]).real)
    u_lo, u_hi = roots[:2]

    def integrand(u):
        return 1.0 / math.sqrt(max((alpha - beta * u) * (1 - u * u) - (a - b * u) ** 2, 1e-300))

    return 1.0 / (2.0 * quad(integrand, u_lo, u_hi, limit=400)[0])


def _dominant_frequency(t, x):
    """Frequency of the largest peak of the zero-padded periodogram of x, sampled at the uniform times t."""
    dt = t[1] - t[0]
    n = 64 * len(x)
    spectrum = np.abs(np.fft.rfft(x - np.mean(x), n))
    return np.fft.rfftfreq(n, dt)[np.argmax(spectrum)]


def test_seed_output_once_a_second_aliases_the_nutation():
    """7.2 samples at t_span = [0:30]: the top nods at 6.4 Hz, above the 0.5 Hz that 1 Hz samples can show,
    so the samples wobble at the alias |f - 6| = 0.43 Hz. 200 samples a second show the true nodding."""
    f_nut = _nutation_frequency(GYROSCOPE_Z0, P)
    assert 6.3 < f_nut < 6.5
    alias = abs(f_nut - round(f_nut))
    assert 0.40 < alias < 0.45
    # An alias this close to the Nyquist frequency zig-zags; its envelope |cos| repeats every 1 / (2 (0.5 - alias)).
    assert 1.0 / (2.0 * (0.5 - alias)) == pytest.approx(6.9, abs=0.3)

    coarse_t = np.arange(0.0, 31.0)                 # the guide's [0:30]
    coarse = _run(GYROSCOPE_Z0, P, 30.0, t_eval=coarse_t)
    f_seen = _dominant_frequency(coarse_t, coarse.z[:, 1])
    assert f_seen < 0.5 < f_nut
    assert f_seen == pytest.approx(alias, abs=1.0 / 31.0)   # within one bin of the record's resolution

    fine_t = np.linspace(0.0, 10.0, 2001)           # the course's sampling
    fine = _run(GYROSCOPE_Z0, P, 10.0, t_eval=fine_t)
    assert _dominant_frequency(fine_t, fine.z[:, 1]) == pytest.approx(f_nut, abs=0.1)


def test_free_body_diagram_of_the_top_puts_the_weight_where_the_equations_do():
    """The course's drawing of the top: G on the axis at l, tilted theta from the vertical, the weight straight
    down, and its moment about O along +e1 (into the page), the sign top_rhs uses (a resting top falls)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dyncourse.diagrams import top_free_body_diagram

    theta, lever = math.radians(35.0), 0.8
    ax, geo = top_free_body_diagram(theta=theta, lever=lever)
    try:
        G, O, W, e2, e3 = (np.asarray(geo[k]) for k in ("G", "O", "weight", "e2", "e3"))
        np.testing.assert_allclose(G - O, lever * np.array([math.sin(theta), math.cos(theta)]), atol=1e-12)
        assert W[0] == 0.0 and W[1] < 0.0
        # n3 = sin(theta) e2 + cos(theta) e3, and (e2, e3) is orthonormal.
        np.testing.assert_allclose(math.sin(theta) * e2 + math.cos(theta) * e3, [0.0, 1.0], atol=1e-12)
        assert abs(e2 @ e3) < 1e-12 and np.isclose(np.linalg.norm(e2), 1.0) and np.isclose(np.linalg.norm(e3), 1.0)
        # In the page (x right, y up, z out), e1 = e2 x e3 has z-component e2_x e3_y - e2_y e3_x: -1 means into it.
        assert geo["e1_into_page"] and e2[0] * e3[1] - e2[1] * e3[0] == pytest.approx(-1.0)
        # The weight's moment about O, (G - O) x W, also points into the page: along +e1 ...
        moment_z = (G - O)[0] * W[1] - (G - O)[1] * W[0]
        assert moment_z < 0.0
        # ... and top_rhs, at rest, accelerates w1 = thetadot positively: the top falls away from the vertical.
        z_rest = top_initial_state(0.0, theta, 0.0, 0.0, 0.0, 0.0)
        assert top_rhs(0.0, z_rest, P)[3] > 0.0
        with pytest.raises(ValueError, match="theta"):
            top_free_body_diagram(theta=0.0)
    finally:
        plt.close(ax.figure)


def test_catalogued_misconceptions_are_wrong():
    rng = np.random.default_rng(9)
    refs = {"top_rhs": top_rhs, "top_initial_state": top_initial_state, "top_invariants": top_invariants}
    found = [v for v in vars(catalogue).values() if hasattr(v, "implementation") and v.function in refs]
    assert {m.function for m in found} == set(refs)
    for m in found:
        z, p = HEAVY_TOP.sample(rng)
        if m.function == "top_rhs":
            args = (0.0, z, p)
        elif m.function == "top_invariants":
            args = (z, p)
        else:
            args = (*z[:3], *rng.uniform(-3.0, 3.0, 3))
        assert not np.allclose(m(*args), refs[m.function](*args), rtol=1e-6, atol=1e-9), m.name


def test_nutation_band_of_a_nearly_steady_fast_top_is_not_empty():
    # A fast top released at rest in theta at 1 degree nods by less than 0.01 degree: the root at
    # cos(theta0) is computed within rounding of u0, on either side; the band must still be found.
    p = HEAVY_TOP.defaults()
    z0 = top_initial_state(0.0, math.radians(1.0), 0.0, 0.0, 0.0, 150.0)
    bounds = nutation_bounds(z0, p)
    assert bounds.theta_min == pytest.approx(math.radians(1.0), abs=1e-9)  # gravity tips it further
    assert 0.0 < bounds.theta_max - bounds.theta_min < math.radians(0.05)
    res = simulate(top_rhs, (0.0, 0.5), z0, p, method="DOP853", rtol=1e-11, atol=1e-13)
    theta = res.z[:, 1]
    assert theta.min() >= bounds.theta_min - 1e-9 and theta.max() <= bounds.theta_max + 1e-9
