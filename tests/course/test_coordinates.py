"""Cylindrical, spherical and intrinsic kinematics against sympy derivations from Cartesian positions."""

import math

import numpy as np
import pytest
import sympy as sp

import course.coordinates as ref
from autograder.misconceptions import Misconception
from autograder.misconceptions import ch01_coordinates as catalogue
from course.coordinates import (
    cylindrical_acceleration,
    cylindrical_unit_vectors,
    cylindrical_velocity,
    intrinsic_acceleration,
    radius_of_curvature,
    spherical_acceleration,
    spherical_to_cartesian,
    spherical_unit_vectors,
    spherical_velocity,
)

t = sp.symbols("t")


def _lambdify(exprs, funcs):
    """Numeric function of (f, f', f'') of each function in ``funcs``, in that order."""
    syms, reps = [], []
    for f in funcs:
        jet = sp.symbols(f"{f.func.__name__}_0:3")
        reps += [(f.diff(t, 2), jet[2]), (f.diff(t), jet[1]), (f, jet[0])]  # highest derivative first
        syms += list(jet)
    fn = sp.lambdify(syms, [e.subs(reps) for e in exprs], "math")
    return lambda jets: np.array(fn(*[x for jet in jets for x in jet]), dtype=float)


@pytest.fixture(scope="module")
def cylindrical_truth():
    """Acceleration of r(t) = (r cos th, r sin th, z), projected on the cylindrical unit vectors."""
    r, th, z = (sp.Function(n)(t) for n in ("r", "th", "z"))
    pos = sp.Matrix([r * sp.cos(th), r * sp.sin(th), z])
    vel, acc = pos.diff(t), pos.diff(t, 2)
    e_r = sp.Matrix([sp.cos(th), sp.sin(th), 0])
    e_th = sp.Matrix([-sp.sin(th), sp.cos(th), 0])
    e_z = sp.Matrix([0, 0, 1])
    funcs = (r, th, z)
    return (_lambdify([vel.dot(e) for e in (e_r, e_th, e_z)], funcs),
            _lambdify([acc.dot(e) for e in (e_r, e_th, e_z)], funcs))


@pytest.fixture(scope="module")
def spherical_truth():
    rho, ph, th = (sp.Function(n)(t) for n in ("rho", "ph", "th"))
    pos = rho * sp.Matrix([sp.sin(ph) * sp.cos(th), sp.sin(ph) * sp.sin(th), sp.cos(ph)])
    vel, acc = pos.diff(t), pos.diff(t, 2)
    # Unit vectors as normalised partial derivatives of the position: independent of the module's triad.
    q = sp.symbols("q_rho q_ph q_th")
    plain = pos.subs({rho: q[0], ph: q[1], th: q[2]})
    units = []
    for qi, scale in zip(q, (1, q[0], q[0] * sp.sin(q[1])), strict=True):
        units.append((plain.diff(qi) / scale).subs({q[0]: rho, q[1]: ph, q[2]: th}))
    funcs = (rho, ph, th)
    return _lambdify([vel.dot(e) for e in units], funcs), _lambdify([acc.dot(e) for e in units], funcs)


def test_cylindrical_acceleration_matches_sympy(cylindrical_truth):
    v_truth, a_truth = cylindrical_truth
    rng = np.random.default_rng(1)
    for _ in range(15):
        r0 = rng.uniform(0.1, 3.0)
        jets = [(r0, rng.normal(), rng.normal()), (rng.uniform(-3, 3), rng.normal(), rng.normal()),
                (rng.normal(), rng.normal(), rng.normal())]
        (r, rd, rdd), (_, thd, thdd), (_, zd, zdd) = jets
        got = cylindrical_acceleration(r, rd, rdd, thd, thdd, zdd)
        np.testing.assert_allclose(got, a_truth(jets), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(cylindrical_velocity(r, rd, thd, zd), v_truth(jets),
                                   rtol=1e-12, atol=1e-12)


def test_spherical_acceleration_matches_sympy(spherical_truth):
    v_truth, a_truth = spherical_truth
    rng = np.random.default_rng(2)
    for _ in range(15):
        jets = [(rng.uniform(0.1, 3.0), rng.normal(), rng.normal()),
                (rng.uniform(0.05, math.pi - 0.05), rng.normal(), rng.normal()),
                (rng.uniform(-3, 3), rng.normal(), rng.normal())]
        (rho, rhod, rhodd), (ph, phd, phdd), (_, thd, thdd) = jets
        got = spherical_acceleration(rho, rhod, rhodd, ph, phd, phdd, thd, thdd)
        np.testing.assert_allclose(got, a_truth(jets), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(spherical_velocity(rho, rhod, ph, phd, thd), v_truth(jets),
                                   rtol=1e-12, atol=1e-12)


def test_unit_vectors_are_right_handed_and_match_position():
    rng = np.random.default_rng(3)
    for _ in range(10):
        ph, th, rho = rng.uniform(0.1, 3.0), rng.uniform(-3, 3), rng.uniform(0.5, 2)
        E = spherical_unit_vectors(ph, th)
        np.testing.assert_allclose(E @ E.T, np.eye(3), atol=1e-14)
        np.testing.assert_allclose(np.cross(E[0], E[1]), E[2], atol=1e-14)
        np.testing.assert_allclose(spherical_to_cartesian(rho, ph, th), rho * E[0], atol=1e-14)
        C = cylindrical_unit_vectors(th)
        np.testing.assert_allclose(np.cross(C[0], C[1]), C[2], atol=1e-14)
        np.testing.assert_allclose(C[0], [math.cos(th), math.sin(th), 0.0], atol=1e-15)


def test_radius_of_curvature_circle_and_parabola():
    R = 2.5
    for x in np.linspace(-2.4, 2.4, 9):
        # Upper half of the circle y = sqrt(R^2 - x^2): y' = -x/y, y'' = -R^2/y^3.
        y = math.sqrt(R * R - x * x)
        assert radius_of_curvature(-x / y, -(R**2) / y**3) == pytest.approx(R, rel=1e-12)
    a = 0.7
    assert radius_of_curvature(0.0, 2 * a) == pytest.approx(1 / (2 * a), rel=1e-15)
    assert radius_of_curvature(0.0, -2 * a) == pytest.approx(1 / (2 * a), rel=1e-15)  # positive either way
    assert radius_of_curvature(3.0, 0.0) == math.inf


def test_radius_of_curvature_matches_parametric_ellipse():
    # Ellipse (a cos u, b sin u): rho = (a^2 sin^2 u + b^2 cos^2 u)^(3/2) / (a b).
    a, b = 3.0, 1.2
    u = np.linspace(0.2, math.pi - 0.2, 11)
    x_u, y_u = -a * np.sin(u), b * np.cos(u)
    x_uu, y_uu = -a * np.cos(u), -b * np.sin(u)
    dydx = y_u / x_u
    d2ydx2 = (y_uu * x_u - y_u * x_uu) / x_u**3
    truth = (a**2 * np.sin(u) ** 2 + b**2 * np.cos(u) ** 2) ** 1.5 / (a * b)
    np.testing.assert_allclose(radius_of_curvature(dydx, d2ydx2), truth, rtol=1e-12)


@pytest.mark.parametrize("shape", ["parabola", "sine"])
def test_intrinsic_acceleration_along_a_path(shape):
    """A point moving along y = f(x) with x(t) = t + 0.3 t^2: its Cartesian acceleration split into the
    tangential and normal parts must equal [sddot, sdot^2/rho] with rho from radius_of_curvature."""
    X = sp.symbols("X")
    f = 0.8 * X**2 if shape == "parabola" else sp.sin(X)
    x_t = t + sp.Rational(3, 10) * t**2 - 0.5
    pos = sp.Matrix([x_t, f.subs(X, x_t)])
    vel, acc = pos.diff(t), pos.diff(t, 2)
    speed = sp.sqrt(vel.dot(vel))
    for tv in (0.1, 0.4, 0.9, 1.7):
        v = np.array(vel.subs(t, tv), dtype=float).ravel()
        a = np.array(acc.subs(t, tv), dtype=float).ravel()
        e_t = v / np.linalg.norm(v)
        a_t = a @ e_t
        a_n = np.linalg.norm(a - a_t * e_t)
        xv = float(x_t.subs(t, tv))
        rho = radius_of_curvature(float(f.diff(X).subs(X, xv)), float(f.diff(X, 2).subs(X, xv)))
        got = intrinsic_acceleration(float(speed.subs(t, tv)), float(speed.diff(t).subs(t, tv)), rho)
        np.testing.assert_allclose(got, [a_t, a_n], rtol=1e-10, atol=1e-12)


def test_intrinsic_straight_line_has_no_normal_part():
    np.testing.assert_array_equal(intrinsic_acceleration(4.0, -1.5, math.inf), [-1.5, 0.0])


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: cylindrical_acceleration(-1.0, 0, 0, 0, 0, 0), "r"),
        (lambda: cylindrical_acceleration(1.0, 0, float("nan"), 0, 0, 0), "rddot"),
        (lambda: spherical_acceleration(-0.1, 0, 0, 1, 0, 0, 0, 0), "rho"),
        (lambda: spherical_acceleration(1, 0, 0, "polar", 0, 0, 0, 0), "phi"),
        (lambda: intrinsic_acceleration(1.0, 0.0, 0.0), "rho"),
        (lambda: intrinsic_acceleration(1.0, 0.0, -2.0), "rho"),
        (lambda: radius_of_curvature(float("inf"), 1.0), "dydx"),
        (lambda: spherical_to_cartesian(-1.0, 0.1, 0.2), "rho"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# --- errata: one test per entry of course/errata/ch01_coordinates.md --------------------------------


def test_errata_zdot_survives_only_de_z_dt_vanishes():
    """1.1: along a helix z changes, so v_z = zdot != 0; what vanishes is d(e_z)/dt."""
    r0, w, c = 1.5, 2.0, 0.4
    def pos(tt):
        return np.array([r0 * math.cos(w * tt), r0 * math.sin(w * tt), c * tt])
    h, t0 = 1e-5, 0.7
    v_fd = (pos(t0 + h) - pos(t0 - h)) / (2 * h)
    v_cyl = cylindrical_velocity(r0, 0.0, w, c)
    np.testing.assert_allclose(cylindrical_unit_vectors(w * t0).T @ v_cyl, v_fd, rtol=1e-8)
    assert v_cyl[2] == pytest.approx(c) and c != 0.0
    de_z = (cylindrical_unit_vectors(w * (t0 + h))[2] - cylindrical_unit_vectors(w * (t0 - h))[2]) / (2 * h)
    np.testing.assert_array_equal(de_z, 0.0)


def test_errata_cylindrical_is_not_spherical():
    """1.1: off the plane z = 0 the two systems' radial directions and components differ; polar coordinates
    are cylindrical ones at fixed z."""
    # Uniform circular motion at height z0: a circle about the z axis.
    r0, z0, w = 1.0, 0.8, 1.3
    a_cyl = cylindrical_acceleration(r0, 0.0, 0.0, w, 0.0, 0.0)
    rho, phi = math.hypot(r0, z0), math.atan2(r0, z0)
    a_sph = spherical_acceleration(rho, 0.0, 0.0, phi, 0.0, 0.0, w, 0.0)
    theta = 0.3
    A_cyl = cylindrical_unit_vectors(theta).T @ a_cyl
    A_sph = spherical_unit_vectors(phi, theta).T @ a_sph
    np.testing.assert_allclose(A_cyl, A_sph, atol=1e-14)  # the same physical acceleration ...
    assert abs(a_sph[1]) > 0.1 and a_cyl[1] == 0.0  # ... but not the same components
    assert rho != pytest.approx(r0)
    # In the plane z = 0 (phi = pi/2) spherical and cylindrical components do coincide (polar).
    a_eq = spherical_acceleration(r0, 0.0, 0.0, math.pi / 2, 0.0, 0.0, w, 0.0)
    np.testing.assert_allclose(a_eq[[0, 2]], a_cyl[:2], atol=1e-14)


def _matlab_sph2cart(az, el, r):
    """MATLAB's documented sph2cart: elevation measured from the xy-plane."""
    return np.array([r * np.cos(el) * np.cos(az), r * np.cos(el) * np.sin(az), r * np.sin(el)])


def test_errata_sph2cart_takes_elevation_not_polar_angle():
    """5.1: sph2cart(theta, phi, rho) with the polar angle phi misplaces the point; use pi/2 - phi."""
    rho, phi, theta = 1.7, 0.4, 1.1
    right = spherical_to_cartesian(rho, phi, theta)
    np.testing.assert_allclose(_matlab_sph2cart(theta, math.pi / 2 - phi, rho), right, atol=1e-14)
    wrong = _matlab_sph2cart(theta, phi, rho)
    assert np.linalg.norm(wrong - right) > 0.5


# --- every catalogued misconception is told apart from the right answer ------------------------------


def _inputs(function, rng):
    if function == "cylindrical_acceleration":
        return (rng.uniform(0.2, 2),) + tuple(rng.uniform(0.3, 2, 5) * rng.choice([-1, 1], 5))
    if function == "spherical_acceleration":
        rho, phi = rng.uniform(0.2, 2), rng.uniform(0.2, 1.3)
        rest = rng.uniform(0.3, 2, 6) * rng.choice([-1, 1], 6)
        return (rho, rest[0], rest[1], phi, rest[2], rest[3], rest[4], rest[5])
    if function == "radius_of_curvature":
        return (rng.uniform(0.3, 2), -rng.uniform(0.3, 2))
    if function == "intrinsic_acceleration":
        return (rng.uniform(0.5, 3), rng.uniform(-2, 2), rng.uniform(2, 5))
    raise AssertionError(function)


def test_misconceptions_are_wrong():
    found = [m for m in vars(catalogue).values() if isinstance(m, Misconception) and m.function != "bowl_rhs"]
    assert {m.function for m in found} == {"cylindrical_acceleration", "spherical_acceleration",
                                           "radius_of_curvature", "intrinsic_acceleration"}
    rng = np.random.default_rng(7)
    for m in found:
        args = _inputs(m.function, rng)
        right = np.atleast_1d(getattr(ref, m.function)(*args))
        wrong = np.atleast_1d(np.asarray(m(*args), dtype=float))
        assert np.max(np.abs(wrong - right)) > 1e-3 * (1 + np.max(np.abs(right))), m.name
