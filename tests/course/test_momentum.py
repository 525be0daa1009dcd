"""Momentum, impulse and angular momentum against conservation laws, exact integrals and numpy.cross."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from autograder.misconceptions import Misconception
from autograder.misconceptions import ch03_momentum as catalogue
from course.momentum import angular_momentum_z, collision_velocities, impulse, perfectly_inelastic


def test_guide_equal_masses_give_half_the_speed():
    """6.1: equal blocks, the second at rest: v_f = v_a / 2."""
    np.testing.assert_allclose(perfectly_inelastic(2.0, [3.0], 2.0, [0.0]), [1.5])
    np.testing.assert_allclose(perfectly_inelastic(0.7, 4.0, 0.7, 0.0), [2.0])


def test_perfectly_inelastic_conserves_momentum_and_loses_energy():
    rng = np.random.default_rng(4)
    for n in (1, 2, 3):
        for _ in range(20):
            m_a, m_b = rng.uniform(0.1, 10, 2)
            v_a, v_b = rng.normal(size=n) * 5, rng.normal(size=n) * 5
            v = perfectly_inelastic(m_a, v_a, m_b, v_b)
            assert v.shape == (n,)
            np.testing.assert_allclose((m_a + m_b) * v, m_a * v_a + m_b * v_b, rtol=1e-13, atol=1e-13)
            ke_before = 0.5 * m_a * v_a @ v_a + 0.5 * m_b * v_b @ v_b
            ke_lost = 0.5 * m_a * m_b / (m_a + m_b) * (v_a - v_b) @ (v_a - v_b)  # reduced-mass formula
            assert 0.5 * (m_a + m_b) * v @ v == pytest.approx(ke_before - ke_lost, rel=1e-12)


def test_restitution_limits():
    m_a, v_a, m_b, v_b = 1.5, 4.0, 0.5, -2.0
    # e = 0: the perfectly inelastic case.
    va, vb = collision_velocities(m_a, v_a, m_b, v_b, 0.0)
    assert va == pytest.approx(vb) and va == pytest.approx(perfectly_inelastic(m_a, v_a, m_b, v_b)[0])
    # e = 1: elastic, the textbook closed form; kinetic energy kept.
    va, vb = collision_velocities(m_a, v_a, m_b, v_b, 1.0)
    assert va == pytest.approx(((m_a - m_b) * v_a + 2 * m_b * v_b) / (m_a + m_b))
    assert vb == pytest.approx(((m_b - m_a) * v_b + 2 * m_a * v_a) / (m_a + m_b))
    assert m_a * va**2 + m_b * vb**2 == pytest.approx(m_a * v_a**2 + m_b * v_b**2)


def test_impulse_of_a_sine_force_is_exact_in_the_limit():
    """F = (sin t, t^2, 3) over [0, 2]: exact integral (1 - cos 2, 8/3, 6); trapezoid error falls as h^2."""
    exact = np.array([1 - math.cos(2.0), 8.0 / 3.0, 6.0])
    errors = []
    for n in (11, 21, 41, 81):
        t = np.linspace(0.0, 2.0, n)
        F = np.column_stack([np.sin(t), t**2, np.full_like(t, 3.0)])
        got = impulse(t, F)
        assert got.shape == (3,)
        errors.append(np.max(np.abs(got - exact)))
        h = 2.0 / (n - 1)
        assert got[1] - exact[1] == pytest.approx(2.0 * h**2 / 6, rel=1e-9)  # trapezoid error on t^2
        assert got[2] == pytest.approx(6.0, rel=1e-15)
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.02)  # second order
    assert errors[-1] < 2.1e-4


def test_impulse_nonuniform_samples_and_momentum_change():
    """On random, uneven sample times the result must still approach the exact integral (scipy's quad), and
    for a particle pushed by F the impulse equals m (v2 - v1)."""
    rng = np.random.default_rng(8)
    t = np.sort(np.concatenate([[0.0, 3.0], rng.uniform(0, 3, 2000)]))
    F = np.column_stack([np.exp(-t) * np.cos(4 * t), 1 / (1 + t)])
    exact = [quad(lambda s: math.exp(-s) * math.cos(4 * s), 0, 3)[0], math.log(4.0)]
    np.testing.assert_allclose(impulse(t, F), exact, rtol=1e-4)
    # A constant force on a 2 kg mass for 3 s: dv = F t / m.
    I = impulse([0.0, 1.0, 3.0], [[4.0, -2.0], [4.0, -2.0], [4.0, -2.0]])
    np.testing.assert_allclose(I / 2.0, [6.0, -3.0])


def test_angular_momentum_matches_numpy_cross():
    rng = np.random.default_rng(6)
    for _ in range(30):
        r, v, m = rng.normal(size=2), rng.normal(size=2), rng.uniform(0.1, 5)
        truth = np.cross(np.append(r, 0.0), m * np.append(v, 0.0))
        assert angular_momentum_z(r, v, m) == pytest.approx(truth[2], rel=1e-13, abs=1e-14)
        # Planar 3-vectors give the same z-component.
        assert angular_momentum_z(np.append(r, 0.0), np.append(v, 0.0), m) == pytest.approx(truth[2])
    # Counter-clockwise circular motion: H = m r^2 omega > 0.
    assert angular_momentum_z([2.0, 0.0], [0.0, 3.0], 0.5) == pytest.approx(0.5 * 2.0 * 3.0)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: perfectly_inelastic(-1.0, [1.0], 1.0, [0.0]), "m_a"),
        (lambda: perfectly_inelastic(1.0, [1.0], 0.0, [0.0]), "m_b"),
        (lambda: perfectly_inelastic(1.0, [1.0, 2.0], 1.0, [0.0]), "same length"),
        (lambda: perfectly_inelastic(1.0, [[1.0]], 1.0, [[0.0]]), "v_a"),
        (lambda: impulse([0.0, 1.0], np.zeros((3, 2))), "F"),
        (lambda: impulse([0.0, 1.0, 0.5], np.zeros((3, 2))), "increasing"),
        (lambda: impulse([0.0], np.zeros((1, 2))), "t"),
        (lambda: angular_momentum_z([1.0, 2.0, 3.0, 4.0], [0.0, 1.0], 1.0), "r"),
        (lambda: angular_momentum_z([1.0, 2.0], [0.0, 1.0], -2.0), "m"),
        (lambda: collision_velocities(1.0, 1.0, 1.0, 0.0, 1.5), "e"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# --- errata: one test per entry of course/errata/ch03_momentum.md -----------------------------------


def test_errata_inelastic_is_not_always_sticking():
    """6.1: 'inelastic, so the final velocity is the same for both': only the perfectly inelastic (e = 0)
    collision ends with one velocity.  With e = 0.5 kinetic energy is lost, momentum kept, but the
    blocks separate."""
    m, v_a = 1.0, 2.0
    va, vb = collision_velocities(m, v_a, m, 0.0, 0.5)
    assert m * va + m * vb == pytest.approx(m * v_a)
    assert 0.5 * m * (va**2 + vb**2) < 0.5 * m * v_a**2  # inelastic: energy lost
    assert vb - va == pytest.approx(0.5 * v_a) and vb - va > 0.1  # yet the velocities differ
    np.testing.assert_allclose(perfectly_inelastic(m, v_a, m, 0.0), [v_a / 2])


# --- every catalogued misconception is told apart from the right answer ------------------------------


def test_misconceptions_are_wrong():
    functions = {"perfectly_inelastic", "impulse", "angular_momentum_z"}
    found = [m for m in vars(catalogue).values() if isinstance(m, Misconception) and m.function in functions]
    assert {m.function for m in found} == functions
    t = np.array([0.0, 0.3, 0.5, 1.2, 1.3, 2.0])
    F = np.column_stack([np.sin(3 * t) + t**2, np.cos(t)])
    ref_inputs = {
        "perfectly_inelastic": (2.0, [3.0, -1.0], 0.5, [-4.0, 2.0]),
        "impulse": (t, F),
        "angular_momentum_z": ([1.0, 2.0], [-0.5, 1.5], 3.0),
    }
    reference = {"perfectly_inelastic": perfectly_inelastic, "impulse": impulse,
                 "angular_momentum_z": angular_momentum_z}
    for m in found:
        args = ref_inputs[m.function]
        right = np.atleast_1d(reference[m.function](*args))
        wrong = np.atleast_1d(np.asarray(m(*args), dtype=float))
        assert np.max(np.abs(wrong - right)) > 1e-2 * np.max(np.abs(right)), m.name
