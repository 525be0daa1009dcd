"""Pole-zero plotter: the model against python-control, scipy, the course reference and hand results;
the view (no browser) for its wiring: drags, click-to-add and clicks to remove reach the model and the
marks' arrays follow."""

import math

import control
import numpy as np
import pytest
import scipy.signal

from course.laplace import damping_from_pole, impulse_response, pole_stability, poles_and_zeros
from dyncourse.widgets.pole_zero_model import (
    MAX_ORDER,
    PoleZeroModel,
    nice_steps,
    poly_latex,
    response_horizon,
    s_plane_guides,
)


def sorted_roots(r):
    return np.array(sorted(np.asarray(r, dtype=complex), key=lambda s: (round(s.real, 9), round(s.imag, 9))))


def test_default_is_the_guides_example_with_its_poles_and_zero():
    m = PoleZeroModel()
    r = m.response()
    # By hand: s^2 + 4 s + 5 = (s + 2)^2 + 1 -> -2 +/- i; 2 s + 1 = 0 -> -1/2.
    np.testing.assert_allclose(sorted_roots(r.poles), [-2 - 1j, -2 + 1j], atol=1e-12)
    np.testing.assert_allclose(r.zeros, [-0.5], atol=1e-12)
    np.testing.assert_allclose(r.num, [2.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(r.den, [1.0, 4.0, 5.0], atol=1e-12)
    sys = control.tf([2, 1], [1, 4, 5])
    np.testing.assert_allclose(sorted_roots(r.poles), sorted_roots(sys.poles()), atol=1e-12)
    ref_p, ref_z = poles_and_zeros([2, 1], [1, 4, 5])
    np.testing.assert_allclose(sorted_roots(r.poles), sorted_roots(ref_p), atol=1e-12)
    np.testing.assert_allclose(r.zeros, ref_z, atol=1e-12)
    assert r.stability == "stable"
    assert r.latex == r"G(s) = \dfrac{2 s + 1}{s^{2} + 4 s + 5}"


def test_impulse_response_is_the_guides_inverse_transform():
    r = PoleZeroModel().response()
    # (2s + 1)/((s + 2)^2 + 1) = 2 (s + 2)/((s + 2)^2 + 1) - 3/((s + 2)^2 + 1)
    f = 2 * np.exp(-2 * r.t) * np.cos(r.t) - 3 * np.exp(-2 * r.t) * np.sin(r.t)
    np.testing.assert_allclose(r.impulse, f, atol=1e-9)
    np.testing.assert_allclose(r.impulse, impulse_response([2, 1], [1, 4, 5], r.t), atol=1e-9)


def test_step_response_and_magnitude_against_scipy_and_polynomials():
    m = PoleZeroModel([1.0, 3.0], [1.0, 2.0, 10.0])
    r = m.response()
    _, y = scipy.signal.step(scipy.signal.lti([1.0, 3.0], [1.0, 2.0, 10.0]), T=r.t)
    np.testing.assert_allclose(r.step, y, atol=1e-6)
    s = 1j * r.omega
    np.testing.assert_allclose(r.magnitude, np.abs(np.polyval([1, 3], s) / np.polyval([1, 2, 10], s)), rtol=1e-10)
    # Final value G(0) = 3/10; after five time constants (1/sigma = 1 s) the transient is down to ~e^-5.
    assert r.step[-1] == pytest.approx(0.3, abs=0.01)


def test_dragging_either_member_of_a_pair_moves_both():
    m = PoleZeroModel()
    xs, ys = m.points("pole")
    lower = int(np.argmin(ys))  # the conjugate member, below the real axis
    assert m.move_point("pole", lower, -1 - 3j) == ""
    poles = sorted_roots(m.response().poles)
    np.testing.assert_allclose(poles, [-1 - 3j, -1 + 3j], atol=1e-12)
    np.testing.assert_allclose(m.den, [1.0, 2.0, 10.0], atol=1e-12)  # (s + 1)^2 + 9
    upper = int(np.argmax(m.points("pole")[1]))
    m.move_point("pole", upper, 0.5 + 2j)
    np.testing.assert_allclose(sorted_roots(m.response().poles), [0.5 - 2j, 0.5 + 2j], atol=1e-12)
    assert m.response().stability == "unstable"


def test_real_roots_stay_on_the_real_axis_and_pairs_may_meet_there():
    m = PoleZeroModel([1.0], [1.0, 3.0])  # 1/(s + 3)
    assert m.move("pole", 0, -4 + 2j) == ""
    np.testing.assert_allclose(m.response().poles, [-4.0])
    m.add_pole(-1 + 1j)
    pair = next(i for i, e in enumerate(m.poles) if e.pair)
    m.move("pole", pair, -2 + 0j)  # the pair lands on the axis: a double pole at -2
    np.testing.assert_allclose(m.den, np.poly([-4, -2, -2]), atol=1e-12)
    assert m.n_poles == 3


def test_adding_poles_and_zeros_keeps_the_system_proper():
    m = PoleZeroModel()  # 2 poles, 1 zero
    before = (m.num.copy(), m.den.copy())
    msg = m.add_zero(1 + 1j)  # a pair would make 3 zeros for 2 poles
    assert msg.startswith("refused") and "improper" in msg
    np.testing.assert_array_equal(m.num, before[0])
    np.testing.assert_array_equal(m.den, before[1])
    assert m.add_zero(1.0) == ""  # a real zero: 2 zeros, 2 poles (biproper) is allowed
    r = m.response()
    assert r.feedthrough == pytest.approx(2.0)  # G -> K = 2 as s -> oo
    assert any("delta" in n for n in r.notes)
    # The samples are those of the strictly proper part G - D.
    np.testing.assert_allclose(r.impulse, impulse_response(r.num, r.den, r.t), atol=1e-9)
    assert m.add_zero(-3.0).startswith("refused")
    assert m.n_zeros == 2
    assert m.add_pole(-5.0) == "" and m.add_zero(-3.0) == ""
    assert (m.n_poles, m.n_zeros) == (3, 3)


def test_removing_refuses_to_leave_more_zeros_than_poles_or_no_pole():
    m = PoleZeroModel([1.0, 1.0], [1.0, 2.0])  # (s + 1)/(s + 2)
    msg = m.remove("pole", 0)
    assert msg.startswith("refused") and m.n_poles == 1
    assert m.remove("zero", 0) == ""
    assert m.remove("pole", 0).startswith("refused: the last pole")
    m.add_pole(-1 + 2j)
    assert m.remove_point("pole", 2) == ""  # the conjugate member removes the whole pair
    assert m.n_poles == 1


def test_click_to_add_snaps_near_the_axis_to_a_real_root():
    m = PoleZeroModel()
    m.add_pole(-1 + 0.02j, snap=0.05)
    assert m.poles[-1].pair is False and m.n_poles == 3
    m.add_pole(-1 + 0.2j, snap=0.05)
    assert m.poles[-1].pair is True and m.n_poles == 5


def test_order_is_capped():
    m = PoleZeroModel([1.0], [1.0, 1.0])
    for k in range(MAX_ORDER - 1):
        assert m.add_pole(-(k + 2.0)) == ""
    assert m.add_pole(-20.0).startswith("refused") and m.n_poles == MAX_ORDER


@pytest.mark.parametrize("call", [
    lambda m: m.add_pole(float("nan")),
    lambda m: m.add_zero(complex(1, float("inf"))),
    lambda m: m.add_pole("not a number"),
    lambda m: m.move("pole", 7, -1.0),
    lambda m: m.move("pole", 0, float("inf")),
    lambda m: m.move("spring", 0, -1.0),
    lambda m: m.remove("zero", -1),
    lambda m: m.remove_point("pole", 99),
    lambda m: m.move_point("zero", 5, 0.0),
    lambda m: m.set_transfer_function([1, 2, 3], [1, 1]),
    lambda m: m.set_transfer_function([0, 0], [1, 1]),
    lambda m: m.set_transfer_function([1], [float("nan"), 1]),
])
def test_bad_edits_give_a_message_and_change_nothing(call):
    m = PoleZeroModel()
    num, den = m.num.copy(), m.den.copy()
    msg = call(m)
    assert msg.startswith("refused") and m.message == msg
    np.testing.assert_array_equal(m.num, num)
    np.testing.assert_array_equal(m.den, den)


def test_constructor_refuses_an_improper_system():
    with pytest.raises(ValueError, match="improper"):
        PoleZeroModel([1, 0, 0], [1, 1])


@pytest.mark.parametrize("den,label", [
    ([1, 0, 4], "marginally stable"),        # +/- 2i
    ([1, 0, 8, 0, 16], "unstable"),          # (s^2 + 4)^2: repeated on the axis
    ([1, -1], "unstable"),
    ([1, 3, 2], "stable"),
])
def test_stability_label_follows_the_course_rule(den, label):
    r = PoleZeroModel([1.0], den).response()
    assert r.stability == label == pole_stability(np.roots(den))


@pytest.mark.parametrize("num,den", [
    ([1.0], [1, 0]),                          # a pole at the origin: simple, on the axis
    ([1.0], [1, 0, 0]),                       # a double pole at the origin
    ([1.0], [1, 1e-8, 4]),                    # -5e-9 +/- 2i: on the axis within the tolerance
    ([1.0], [1, 1e-3, 4]),                    # clearly inside the left half-plane
    ([1.0], np.poly([-1 + 2j, -1 - 2j, -1 + 2j, -1 - 2j]).real),  # repeated, but off the axis
    ([1.0], np.poly([2j, -2j, -1, 0.5]).real),                     # on the axis and in the right half-plane
    ([1.0], np.poly([3j, -3j, 1j, -1j, -2]).real),                 # two simple pairs on the axis
    ([2.0, 1.0], [1, 4, 5]),
    ([3.0], [1.0]),                           # no poles at all
])
def test_stability_label_is_the_courses_for_edge_cases(num, den):
    r = PoleZeroModel(num, den).response()
    assert r.stability == pole_stability(r.poles)


@pytest.mark.parametrize("num,den", [
    ([2.0, 1.0], [1, 4, 5]),
    ([1.0], np.poly([-1 + 2j, -1 - 2j, -3, -0.5, 2 + 1j, 2 - 1j]).real),
    ([1.0, 3.0], [1, 0, 4]),
    ([1.0], [1, 3, 0]),                       # poles 0 (left out of the list) and -3
])
def test_pole_damping_is_the_courses_and_control_damp(num, den):
    m = PoleZeroModel(num, den)
    r = m.response()
    nonzero = [e for e in m.poles if abs(e.value) > 0]
    assert [p for p, _, _ in r.pole_damping] == [e.value for e in nonzero]
    for s, zeta, wn in r.pole_damping:
        ref_zeta, ref_wn = damping_from_pole(s)
        assert (zeta, wn) == (pytest.approx(ref_zeta, rel=1e-13, abs=1e-15), pytest.approx(ref_wn, rel=1e-13))
        assert wn == pytest.approx(abs(s), rel=1e-13) and zeta == pytest.approx(-s.real / abs(s), abs=1e-13)
    # What python-control says of the transfer function itself (poles from the polynomial).  Its damp()
    # inverts the state matrix, singular with a pole at the origin, so that case is left to the checks above.
    if np.any(np.abs(np.roots(den)) < 1e-12):
        return
    wn_tf, zeta_tf, p_tf = control.tf(num, den).damp()
    for s, zeta, wn in r.pole_damping:
        j = int(np.argmin(np.abs(p_tf - s)))
        assert (zeta, wn) == (pytest.approx(zeta_tf[j], abs=1e-9), pytest.approx(wn_tf[j], rel=1e-9))


def test_guides_example_readouts_by_hand():
    # -2 +/- i: omega_n = sqrt(5), zeta = 2 / sqrt(5).
    (s, zeta, wn), = PoleZeroModel().response().pole_damping
    assert s == pytest.approx(-2 + 1j, abs=1e-14)
    assert wn == pytest.approx(math.sqrt(5), rel=1e-14) and zeta == pytest.approx(2 / math.sqrt(5), rel=1e-14)


def test_response_horizon_by_hand():
    assert response_horizon([-2 + 1j, -2 - 1j]) == pytest.approx(2.5)   # 5 time constants of 1/2 s
    assert response_horizon([2j, -2j]) == pytest.approx(5 * math.pi)    # five periods of pi s
    assert response_horizon([0.5, -1]) == pytest.approx(5.0)            # cut at e^3 growth: min(5, 12)
    assert response_horizon([3.0]) == pytest.approx(2.0)                 # 6 e-foldings of a growing pole
    assert response_horizon([0.0]) == pytest.approx(10.0)                # a pure integrator


def test_guides_lie_on_constant_damping_and_constant_frequency():
    g = s_plane_guides(5.0)
    for (x, y), z in zip(zip(g["zeta_x"][::2], g["zeta_y"][::2], strict=True), g["zetas"], strict=True):
        end = complex(x[1], y[1])
        assert -end.real / abs(end) == pytest.approx(z)
    for x, y, w in zip(g["omega_x"], g["omega_y"], g["omegas"], strict=True):
        np.testing.assert_allclose(np.hypot(x, y), w)
        assert np.all(x <= 1e-12)  # left half-plane only
    np.testing.assert_allclose(nice_steps(5.0, 4), [1, 2, 3, 4, 5])


@pytest.mark.parametrize("coeffs,tex", [
    ([1, 4, 5], "s^{2} + 4 s + 5"),
    ([2, 1], "2 s + 1"),
    ([1, 0, -1], "s^{2} - 1"),
    ([-1, 0.5], "-s + 0.5"),
    ([0, 0, 3], "3"),
])
def test_poly_latex_by_hand(coeffs, tex):
    assert poly_latex(coeffs) == tex


# --- the view, without a browser -----------------------------------------------------------------------

def test_view_drag_updates_marks_and_lines_in_place():
    from dyncourse.widgets import pole_zero_plotter

    w = pole_zero_plotter(throttle=0.0)  # every drag event straight through
    line, pair = w.response_line, w.marks[("pole", "pair")]
    lower = int(np.argmin(pair.y))
    # What bqplot sends while a point is dragged, then at the end of the drag.
    w._on_drag("pole", "pair", pair, {"event": "drag", "index": lower, "point": {"x": -1.0, "y": -3.0}})
    w._on_drag_end("pole", "pair", pair, {"event": "drag_end", "index": lower, "point": {"x": -1.0, "y": -3.0}})
    assert w.response_line is line  # same mark, new data
    assert sorted(zip(pair.x, pair.y, strict=True)) == [(-1.0, -3.0), (-1.0, 3.0)]
    r = w.model.response()
    np.testing.assert_array_equal(line.y, r.impulse)
    assert "-1 ± 3i" in w.readout.value and "s^{2} + 2 s + 10" in w.formula.value


def test_view_click_to_add_and_click_to_remove():
    from dyncourse.widgets import pole_zero_plotter

    w = pole_zero_plotter()
    w.mode.value = "add pole"
    pair = w.marks[("pole", "pair")]
    assert pair.interactions == {"click": "add"} and not pair.enable_move
    # bqplot's "add" interaction appends the clicked point to the mark's arrays; the kernel applies the
    # update with notifications held until both arrays are set, as here.
    with pair.hold_trait_notifications():
        pair.x, pair.y = np.append(pair.x, -1.0), np.append(pair.y, 2.0)
    assert w.model.n_poles == 4 and len(pair.x) == 4
    w.mode.value = "add zero"
    zeros = w.marks[("zero", "pair")]
    with zeros.hold_trait_notifications():
        zeros.x, zeros.y = np.append(zeros.x, 1.0), np.append(zeros.y, 1.0)
    assert w.model.n_zeros == 3
    w.mode.value = "remove"
    w._on_click("zero", "real", w.marks[("zero", "real")], {"data": {"index": 0}})
    assert w.model.n_zeros == 2
    w._on_click("pole", "pair", pair, {"data": {"index": 0}})
    assert w.model.n_poles == 2
    w._on_click("pole", "pair", pair, {"data": {"index": 0}})  # would leave 2 zeros, no pole
    assert w.model.n_poles == 2 and "refused" in w.message.value


def test_view_typed_coefficients_and_bad_input():
    from dyncourse.widgets import pole_zero_plotter

    w = pole_zero_plotter()
    assert w.set_transfer_function("1", "1, 0, 4") == ""
    assert w.model.response().stability == "marginally stable"
    assert w.set_transfer_function("1, a", "1, 2").startswith("refused")
    assert w.set_transfer_function("1, 2, 3", "1, 2").startswith("refused")
    np.testing.assert_allclose(w.model.den, [1, 0, 4])
