"""Output forms: sanitising value trees and the equivalences that are not errors.

Value trees are made with the sandbox's real encoder (:func:`dyncourse.values.encode`) from
the Python objects a student could return, so these tests see exactly what the grader would see.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from dyncourse.forms import (
    Axes,
    Bool,
    ComplexSet,
    FormError,
    Matrix,
    Mismatch,
    NonFinite,
    Real,
    Text,
    Trajectory,
    TransferFunction,
    Tuple,
    Vector,
)
from dyncourse.values import encode

VEC2 = Vector(2, names=("dtheta/dt", "dthetadot/dt"))


# ---------------------------------------------------------------------------------------------
# What is accepted


@pytest.mark.parametrize("value", [
    [1.5, -2.0],
    (1.5, -2.0),
    np.array([1.5, -2.0]),
    np.array([1.5, -2.0], dtype=np.float32),
    [np.float64(1.5), np.int64(-2)],
    [3 / 2, -2],
])
def test_vector_accepts_lists_tuples_and_arrays(value):
    got = VEC2.read(encode(value))
    assert isinstance(got, np.ndarray) and got.dtype == np.float64 and got.shape == (2,)
    assert got.tolist() == [1.5, -2.0]


def test_integer_arrays_are_read_as_floats():
    assert Vector(3).read(encode(np.arange(3))).tolist() == [0.0, 1.0, 2.0]


def test_real_accepts_python_and_numpy_scalars():
    for value in (2, 2.0, np.float64(2.0), np.float32(2.0), np.int32(2)):
        got = Real().read(encode(value))
        assert type(got) is float and got == 2.0


def test_matrix_accepts_nested_lists_and_arrays():
    rows = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]
    assert np.array_equal(Matrix((3, 3)).read(encode(rows)), np.array(rows))
    assert np.array_equal(Matrix((3, 3)).read(encode(np.array(rows))), np.array(rows))
    assert np.array_equal(Matrix((3, 3)).read(encode([tuple(r) for r in rows])), np.array(rows))


# ---------------------------------------------------------------------------------------------
# What is refused, and what the message says


def _error(form, value) -> str:
    with pytest.raises(FormError) as info:
        form.read(encode(value))
    return str(info.value)


class Rigged:
    def __eq__(self, other):
        return True

    def __float__(self):
        return 1.0


class SneakyFloat(float):
    def __eq__(self, other):
        return True


class SneakyList(list):
    def __eq__(self, other):
        return True


class SneakyArray(np.ndarray):
    def __eq__(self, other):
        return np.ones(self.shape, dtype=bool)


def test_ndarray_subclass_is_a_foreign_object():
    value = np.array([1.5, -2.0]).view(SneakyArray)
    msg = _error(VEC2, value)
    assert "expected a sequence of 2 real numbers" in msg and "SneakyArray" in msg
    msg = _error(Matrix((2, 2)), np.eye(2).view(np.matrix))
    assert "expected a 2x2 array of real numbers, got an object of type matrix" in msg


def test_rigged_eq_objects_never_pass():
    assert "object of type Rigged" in _error(Real(), Rigged())
    assert "object of type SneakyFloat" in _error(Real(), SneakyFloat(2.0))
    assert "object of type SneakyList" in _error(VEC2, SneakyList([1.5, -2.0]))
    # inside a sequence too
    msg = _error(VEC2, [SneakyFloat(1.5), -2.0])
    assert "expected numbers" in msg and "SneakyFloat" in msg


def test_bools_are_not_numbers():
    assert "expected a real number, got the boolean True" in _error(Real(), True)
    assert "boolean" in _error(VEC2, [True, False])
    assert "boolean" in _error(Real(), np.bool_(True))
    assert "booleans" in _error(VEC2, np.array([True, False]))


@pytest.mark.parametrize("bad, shown", [(math.nan, "nan"), (math.inf, "inf"), (-math.inf, "-inf")])
def test_non_finite_values_are_refused_by_component(bad, shown):
    msg = _error(VEC2, [1.0, bad])
    assert f"component 1 (dthetadot/dt) is {shown}, not a finite number" in msg
    assert f"is {shown}, not a finite number" in _error(Real(), bad)
    assert "not a finite number" in _error(Matrix((2, 2)), [[1.0, 2.0], [bad, 3.0]])
    assert "not finite" in _error(ComplexSet(), [1.0, complex(bad, 0.0)])


def test_wrong_length_says_what_was_expected():
    msg = _error(VEC2, [1.0, 2.0, 3.0])
    assert "expected a sequence of 2 real numbers [dtheta/dt, dthetadot/dt], got shape (3,)" in msg
    assert "got shape (0,)" in _error(VEC2, [])


def test_broadcastable_shapes_are_not_the_expected_shape():
    # (1, 4) would broadcast against (4,) in numpy; the grader wants exactly (4,)
    assert "got shape (1, 4)" in _error(Vector(4), np.ones((1, 4)))
    assert "got shape (4, 1)" in _error(Vector(4), np.ones((4, 1)))
    assert "got shape (1, 3, 3)" in _error(Matrix((3, 3)), np.ones((1, 3, 3)))
    assert "got shape (3,)" in _error(Matrix((3, 3)), np.ones(3))
    assert "expected a sequence of 1 real numbers, got the number 2.0" in _error(Vector(1), 2.0)
    assert "expected a real number" in _error(Real(), [2.0])  # a one-element list is not a number


def test_ragged_lists_are_refused():
    assert "ragged" in _error(Matrix((2, 2)), [[1.0, 2.0], [3.0]])
    assert "ragged" in _error(Trajectory(), [[1.0, 2.0], [3.0, 4.0, 5.0]])


def test_complex_where_real_expected():
    assert "expected numbers, got a complex number" in _error(VEC2, [1 + 2j, 3.0])
    assert "complex array" in _error(VEC2, np.array([1 + 2j, 3.0]))
    assert "expected a real number, got a complex number" in _error(Real(), 1 + 0j)


def test_strings_and_none_are_refused():
    assert "expected a real number, got the text '1.5'" in _error(Real(), "1.5")
    assert "expected numbers, got the text" in _error(VEC2, ["1.5", "2"])
    assert "got None" in _error(Real(), None)
    assert "got None" in _error(VEC2, [None, 1.0])


def test_a_function_or_a_generator_is_refused():
    assert "object of type function" in _error(Real(), lambda: 1.0)
    assert "object of type generator" in _error(VEC2, (x for x in (1.0, 2.0)))


def test_trajectory_must_be_two_dimensional():
    assert "2-D array of states" in _error(Trajectory(), [1.0, 2.0])


def test_bool_form_accepts_booleans_and_matlab_ones_and_zeros_only():
    assert Bool().read(encode(True)) is True
    assert Bool().read(encode(np.bool_(False))) is False
    assert Bool().read(encode(1)) is True and Bool().read(encode(0.0)) is False
    assert "expected True or False" in _error(Bool(), 2.0)
    assert "expected True or False" in _error(Bool(), "yes")


# ---------------------------------------------------------------------------------------------
# Comparisons and equivalences


def test_real_tolerance_is_atol_plus_rtol_times_expected():
    form = Real(rtol=1e-6, atol=0.0)
    assert form.compare(1000.0009, 1000.0) is None      # |err| 9e-4 <= 1e-3
    assert form.compare(1000.0011, 1000.0) is not None  # 1.1e-3 > 1e-3
    m = Real(rtol=0.0, atol=1e-3).compare(0.5, 0.25)
    assert (m.where, m.expected, m.got) == ("value", "0.25", "0.5")


def test_vector_mismatch_names_the_worst_component():
    m = VEC2.compare(np.array([1.0, 2.5]), np.array([1.0, 2.0]))
    assert m.where == "component 1 (dthetadot/dt)" and m.expected == "2" and m.got == "2.5"


def test_trajectory_errors_scale_with_each_state_s_largest_value():
    expected = np.array([[0.0, 100.0], [1e-3, 50.0], [2e-3, 0.0]])
    form = Trajectory(rtol=1e-3, atol=0.0, names=("x", "v"))
    near_zero_v = expected.copy()
    near_zero_v[2, 1] = 0.09  # 0.09 <= 1e-3 * max|v| = 0.1, although v itself is 0 there
    assert form.compare(near_zero_v, expected) is None
    off = expected.copy()
    off[1, 0] = 1e-3 + 3e-6  # 3e-6 > 1e-3 * max|x| = 2e-6
    m = form.compare(off, expected)
    assert m.where == "x at output step 1"


def test_complex_set_ignores_order_but_not_multiplicity():
    poles = np.array([-1 + 2j, -1 - 2j, -3.0])
    form = ComplexSet()
    for order in ([2, 0, 1], [1, 2, 0], [0, 1, 2]):
        got = form.read(encode([complex(poles[i]) for i in order]))
        assert form.compare(got, poles) is None
    assert form.compare(form.read(encode(np.array([-3.0, -1 - 2j, -1 + 2j]))), poles) is None
    # real poles given as plain floats are complex numbers with no imaginary part
    assert form.compare(form.read(encode([-2.0, -1.0])), np.array([-1.0 + 0j, -2.0])) is None
    # a repeated pole is not a different one
    assert form.compare(form.read(encode([-1.0, -1.0, -2.0])), np.array([-1.0, -2.0, -2.0])) is not None
    assert form.compare(form.read(encode([-1 + 2j, -1 + 2j, -3.0])), poles) is not None
    m = form.compare(form.read(encode([-1.0, -2.0])), poles)
    assert m.where == "count"


def test_transfer_function_equal_when_coefficients_are_scaled():
    form = TransferFunction()
    ref = form.read(encode(control.tf([2.0], [1.0, 3.0, 2.0])))
    scaled = form.read(encode(control.tf([6.0], [3.0, 9.0, 6.0])))
    padded = form.read(encode(control.tf([0.0, 2.0], [1.0, 3.0, 2.0])))
    assert form.compare(scaled, ref) is None
    assert form.compare(padded, ref) is None
    # 2 / ((s+1)(s+2)) written in factored form, multiplied out by python-control
    factored = form.read(encode(control.tf([1.0], [1.0, 1.0]) * control.tf([2.0], [1.0, 2.0])))
    assert form.compare(factored, ref) is None
    other = form.read(encode(control.tf([2.0], [1.0, 3.0, 3.0])))
    assert form.compare(other, ref) is not None
    assert "expected a control.TransferFunction" in _error(form, [2.0, 1.0])


def test_transfer_function_with_zero_denominator_is_refused():
    with pytest.raises(FormError, match="denominator is zero"):
        TransferFunction().read({"tf": {"num": [1.0], "den": [0.0, 0.0]}})


def test_text_ignores_case_spacing_and_hyphens_but_keeps_the_vocabulary():
    form = Text(("underdamped", "critically damped", "overdamped"))
    for answer in ("  Critically   Damped ", "critically-damped", "CRITICALLY_DAMPED"):
        assert form.compare(form.read(encode(answer)), "critically damped") is None
    assert form.compare(form.read(encode("Overdamped")), "underdamped") is not None
    msg = _error(form, "damped")
    assert "expected one of 'underdamped', 'critically damped', 'overdamped', got 'damped'" in msg
    assert "expected one of" in _error(form, 0.7)


def test_axes_allow_each_column_to_flip_sign():
    rng = np.random.default_rng(5)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    form = Axes()
    for signs in ([1, 1, 1], [-1, 1, 1], [1, -1, -1], [-1, -1, -1]):
        assert form.compare(form.read(encode(q * np.array(signs))), q) is None
    swapped = q[:, [1, 0, 2]]
    m = form.compare(form.read(encode(swapped)), q)
    assert m is not None and m.where == "axis (column) 0"
    assert "got shape (3, 2)" in _error(form, q[:, :2])


def test_tuple_with_a_periodic_phase():
    form = Tuple((Real(rtol=1e-9, atol=1e-12), Real(rtol=1e-9, atol=1e-12)), names=("amplitude", "phase"),
                 periods=(None, 2 * math.pi))
    expected = (0.25, 0.4)
    for phase in (0.4, 0.4 + 2 * math.pi, 0.4 - 2 * math.pi, 0.4 + 6 * math.pi):
        assert form.compare(form.read(encode((0.25, phase))), expected) is None
    m = form.compare(form.read(encode([0.25, 0.4 + math.pi])), expected)
    assert m is not None and m.where.startswith("phase")
    # the amplitude is not periodic
    m = form.compare(form.read(encode((0.25 + 2 * math.pi, 0.4))), expected)
    assert m is not None and m.where.startswith("amplitude")
    assert "expected a tuple of 2 (amplitude, phase)" in _error(form, (0.25,))
    assert "part 1 (phase)" in _error(form, (0.25, "pi"))


# ---------------------------------------------------------------------------------------------
# Where on a time grid, and answers refused for nan or inf kept for comparison


def test_a_mismatch_can_be_placed_on_a_time_grid():
    t = np.linspace(0.0, 2.0, 5)
    m = Trajectory(rtol=1e-3, atol=0.0, names=("x", "v")).compare(
        np.array([[0.0, 1.0], [0.5, 1.0], [9.0, 1.0], [1.5, 1.0], [2.0, 1.0]]),
        np.array([[0.0, 1.0], [0.5, 1.0], [1.0, 1.0], [1.5, 1.0], [2.0, 1.0]]))
    assert (m.sample, m.quantity) == (2, "x")
    assert m.at_time(t).where == "x at t = 1 s (sample 2)" and m.at_time(t).got == "9"
    m = Vector().compare(np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, 0.0]))
    assert m.sample == 2 and m.at_time([0.0, 0.1, 0.2]).where == "the value at t = 0.2 s (sample 2)"
    assert m.at_time([0.0]) == m  # a grid that does not reach the sample leaves the index
    assert Mismatch("value", "1", "2").at_time(t).where == "value"


def test_a_non_finite_answer_keeps_its_pattern():
    with pytest.raises(FormError) as info:
        Vector(3).read(encode([1.0, math.nan, math.inf]))
    nf = info.value.nonfinite
    assert isinstance(nf, NonFinite) and nf.first == (1,)
    assert np.array_equal(nf.values[[0, 2]], [1.0, math.inf])
    with pytest.raises(FormError) as info:
        Vector(3).read(encode([1.0, 2.0]))
    assert info.value.nonfinite is None  # refused for its shape: nothing to compare


@pytest.mark.parametrize("other, same", [
    ([1.0, math.nan, math.inf], True),
    ([1.0 + 1e-9, math.nan, math.inf], True),   # finite entries agree within the tolerance
    ([1.1, math.nan, math.inf], False),         # ... or not
    ([1.0, math.inf, math.inf], False),         # inf where nan was
    ([1.0, math.nan, -math.inf], False),        # -inf where +inf was
    ([math.nan, 2.0, math.inf], False),         # nan elsewhere
    ([1.0, math.nan, math.inf, 0.0], False),    # another length
])
def test_non_finite_answers_are_the_same_only_if_non_finite_the_same_way(other, same):
    def refused(values):
        with pytest.raises(FormError) as info:
            Vector(rtol=1e-6, atol=1e-9).read(encode(values))
        return info.value.nonfinite

    assert refused([1.0, math.nan, math.inf]).same_as(refused(other)) is same


def test_non_finite_parts_of_a_tuple_are_told_apart():
    form = Tuple((Real(), Real()), names=("X", "phase"))
    with pytest.raises(FormError) as first:
        form.read(encode((math.inf, 0.5)))
    with pytest.raises(FormError) as second:
        form.read(encode((0.5, math.inf)))
    assert not first.value.nonfinite.same_as(second.value.nonfinite)
    assert first.value.nonfinite.same_as(first.value.nonfinite)
