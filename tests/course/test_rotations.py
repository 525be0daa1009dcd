"""Frame rotations and Euler-angle matrices, checked against scipy's Rotation and by hand."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

from autograder.misconceptions import ch02_rotations as catalogue
from course.rotations import R313, R321, rot1, rot2, rot3

RNG_SEED = 2024


def _angles(rng, n=40):
    return rng.uniform(-math.pi, math.pi, size=(n, 3))


def test_rot3_is_the_frame_rotation_written_out():
    a = 0.3
    c, s = math.cos(a), math.sin(a)
    np.testing.assert_array_equal(rot3(a), [[c, s, 0], [-s, c, 0], [0, 0, 1]])


def test_turning_the_frame_a_quarter_turn_by_hand():
    # After turning the axes +90 deg about z, the new x' points along the old y, so the old x axis lies
    # along -y'; about x, the new y' points along the old z; about y, the new z' points along the old x.
    np.testing.assert_allclose(rot3(math.pi / 2) @ [1, 0, 0], [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(rot1(math.pi / 2) @ [0, 0, 1], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(rot2(math.pi / 2) @ [1, 0, 0], [0, 0, 1], atol=1e-15)


@pytest.mark.parametrize(("fn", "axis"), [(rot1, "x"), (rot2, "y"), (rot3, "z")])
def test_single_axis_rotations_are_scipy_transposed(fn, axis):
    for a in np.linspace(-3.0, 3.0, 13):
        np.testing.assert_allclose(fn(a), Rotation.from_euler(axis, a).as_matrix().T, atol=1e-15)


def test_all_matrices_are_proper_rotations():
    rng = np.random.default_rng(RNG_SEED)
    for phi, theta, psi in _angles(rng):
        for C in (rot1(phi), rot2(theta), rot3(psi), R313(phi, theta, psi), R321(psi, theta, phi)):
            np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-14)
            assert np.linalg.det(C) == pytest.approx(1.0, abs=1e-14)


def test_composition_of_turns_about_one_axis_adds_angles():
    rng = np.random.default_rng(RNG_SEED + 1)
    for a, b, _ in _angles(rng, 10):
        for fn in (rot1, rot2, rot3):
            np.testing.assert_allclose(fn(a) @ fn(b), fn(a + b), atol=1e-14)
            np.testing.assert_allclose(fn(-a), fn(a).T, atol=1e-15)
        # With no nutation the two 3-turns merge into one.
        np.testing.assert_allclose(R313(a, 0.0, b), rot3(a + b), atol=1e-14)


def test_R313_matches_scipy_intrinsic_ZXZ():
    rng = np.random.default_rng(RNG_SEED + 2)
    for phi, theta, psi in _angles(rng):
        truth = Rotation.from_euler("ZXZ", [phi, theta, psi]).as_matrix().T
        np.testing.assert_allclose(R313(phi, theta, psi), truth, atol=1e-14)


def test_R321_matches_scipy_intrinsic_ZYX():
    rng = np.random.default_rng(RNG_SEED + 3)
    for psi, theta, phi in _angles(rng):
        truth = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix().T
        np.testing.assert_allclose(R321(psi, theta, phi), truth, atol=1e-14)


def test_R313_takes_inertial_components_to_body_components():
    # The guide (2.2.1) calls the unprimed frame the body frame; it is the inertial one.  scipy's active
    # matrix has the body axes as columns in inertial components; R313 must send them to e1, e2, e3.
    rng = np.random.default_rng(RNG_SEED + 4)
    for phi, theta, psi in _angles(rng, 10):
        body_axes = Rotation.from_euler("ZXZ", [phi, theta, psi]).as_matrix()
        np.testing.assert_allclose(R313(phi, theta, psi) @ body_axes, np.eye(3), atol=1e-14)
        # A vector fixed in space, e.g. the vertical, seen from the body tilted by theta:
        assert (R313(phi, theta, psi) @ [0, 0, 1])[2] == pytest.approx(math.cos(theta), abs=1e-15)


# --- the guide's printed matrices (2.2.1 and 2.2.2) -----------------------------------------------------
# The extraction kept the function names and the plus signs but lost the angles and the minus signs, so
# each printed entry is recorded as the multiset of its terms' factor names ('s' for sin, 'c' for cos),
# and whether a '+' shows between its terms.

def _term_pattern(expr):
    terms = sp.Add.make_args(sp.expand(expr))
    out = []
    for term in terms:
        names = []
        for factor in sp.Mul.make_args(term):
            if isinstance(factor, sp.sin | sp.cos):
                names.append("s" if isinstance(factor, sp.sin) else "c")
        out.append("".join(sorted(names)))
    return tuple(sorted(out))


def _all_negative(expr):
    return all(term.could_extract_minus_sign() for term in sp.Add.make_args(sp.expand(expr)))


def _symbolic(fn_name):
    a, b, c = sp.symbols("a b c")

    def r1(x):
        return sp.Matrix([[1, 0, 0], [0, sp.cos(x), sp.sin(x)], [0, -sp.sin(x), sp.cos(x)]])

    def r2(x):
        return sp.Matrix([[sp.cos(x), 0, -sp.sin(x)], [0, 1, 0], [sp.sin(x), 0, sp.cos(x)]])

    def r3(x):
        return sp.Matrix([[sp.cos(x), sp.sin(x), 0], [-sp.sin(x), sp.cos(x), 0], [0, 0, 1]])

    return r3(c) * r1(b) * r3(a) if fn_name == "R313" else r1(c) * r2(b) * r3(a)


# Guide 2.2.2, "R321^-1", read row by row from the extracted text.
SEED_R321_INVERSE = [
    [("cc",), ("cs",), ("s",)],
    [("cs", "css"), ("cc", "sss"), ("cs",)],
    [("ccs", "ss"), ("css", "cs"), ("cc",)],
]
# Guide 2.2.1, "R313^-1": the entries in row 1, column 2 and row 2, column 2 show a '+'.
SEED_R313_INVERSE = [
    [("cc", "css"), ("ccs", "cs"), ("ss",)],
    [("ccs", "cs"), ("ccs", "ss"), ("cs",)],
    [("ss",), ("cs",), ("c",)],
]
SEED_R313_PLUS = {(0, 1), (1, 1)}


def test_seed_R321_inverse_is_R321_itself():
    M = _symbolic("R321")
    pattern = [[_term_pattern(M[i, j]) for j in range(3)] for i in range(3)]
    pattern_T = [[_term_pattern(M[j, i]) for j in range(3)] for i in range(3)]
    assert pattern == [[tuple(sorted(e)) for e in row] for row in SEED_R321_INVERSE]
    assert pattern_T != pattern  # the inverse has two-term entries in its first row


def test_seed_R313_inverse_is_R313_with_one_wrong_entry():
    M = _symbolic("R313")
    for i in range(3):
        for j in range(3):
            if (i, j) != (1, 1):
                assert _term_pattern(M[i, j]) == tuple(sorted(SEED_R313_INVERSE[i][j]))
    # A '+' cannot show in an entry whose terms are all negative: R313 fits, its transpose does not.
    assert not any(_all_negative(M[i, j]) for i, j in SEED_R313_PLUS)
    assert any(_all_negative(M.T[i, j]) for i, j in SEED_R313_PLUS)
    # Row 2, column 2 must be -sin sin + cos cos cos; the printed sin-sin + cos-cos-sin fits no entry at all.
    assert _term_pattern(M[1, 1]) == ("ccc", "ss")
    printed = tuple(sorted(SEED_R313_INVERSE[1][1]))
    assert all(_term_pattern(M[i, j]) != printed for i in range(3) for j in range(3))


@pytest.mark.parametrize("fn", [rot1, rot2, rot3])
def test_bad_angle_is_named(fn):
    with pytest.raises(ValueError, match="angle"):
        fn(float("nan"))
    with pytest.raises(ValueError, match="angle"):
        fn("thirty degrees")


def test_R313_rejects_non_finite_angle():
    with pytest.raises(ValueError, match="angle"):
        R313(0.1, math.inf, 0.2)


def test_catalogued_misconceptions_are_wrong():
    rng = np.random.default_rng(RNG_SEED + 5)
    refs = {"rot1": rot1, "rot2": rot2, "rot3": rot3, "R313": R313, "R321": R321}
    found = [v for v in vars(catalogue).values() if hasattr(v, "implementation") and v.function in refs]
    assert {m.function for m in found} == set(refs)
    for m in found:
        args = _angles(rng, 1)[0] if m.function.startswith("R") else (rng.uniform(0.2, 3.0),)
        assert not np.allclose(m(*args), refs[m.function](*args), atol=1e-6), m.name
