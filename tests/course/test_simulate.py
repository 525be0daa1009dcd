"""Tests of dyncourse.simulate against closed-form motions, and of the guide's ode45 claims (sections 3, 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dyncourse.simulate import Event, SimulationResult, simulate

G = 9.81
BASEBALL_Z0 = [0.0, 1.0, 45 * math.cos(math.radians(35)), 45 * math.sin(math.radians(35))]  # the guide's X0


def free_fall(t, z, p):
    """Constant gravity: z = [y, v]."""
    return [z[1], -p["g"]]


def oscillator(t, z, p):
    """x'' = -x: with x(0) = 1, v(0) = 0 the motion is x = cos t."""
    return [z[1], -z[0]]


def projectile(t, z, p):
    """Drag-free projectile: z = [x, y, vx, vy]."""
    return [z[2], z[3], 0.0, -p["g"]]


# --- events --------------------------------------------------------------------------------------------


def test_terminal_event_stops_at_the_analytic_impact_time():
    y0, v0 = 10.0, 3.0
    t_hit = (v0 + math.sqrt(v0**2 + 2 * G * y0)) / G  # root of y0 + v0 t - g t^2 / 2

    def ground(t, z, p):
        return z[0]

    res = simulate(free_fall, (0, 100), [y0, v0], {"g": G}, events=Event(ground, terminal=True, direction=-1),
                   rtol=1e-10, atol=1e-12, state_names=("y", "v"))
    assert res.terminated_by == "ground"
    assert res.success
    assert res.t_events["ground"] == pytest.approx([t_hit], rel=1e-10)
    assert res.t[-1] == pytest.approx(t_hit, rel=1e-10)
    assert res.z_events["ground"][0] == pytest.approx([0.0, v0 - G * t_hit], abs=1e-8)


@pytest.mark.parametrize(
    ("direction", "expected"),
    [
        (-1, [math.pi / 2, 5 * math.pi / 2]),  # cos t falls through zero
        (+1, [3 * math.pi / 2]),  # rises through zero
        (0, [math.pi / 2, 3 * math.pi / 2, 5 * math.pi / 2]),
    ],
)
def test_event_direction_selects_crossings(direction, expected):
    def x_zero(t, z, p):
        return z[0]

    res = simulate(oscillator, (0, 10), [1.0, 0.0], events=Event(x_zero, direction=direction),
                   rtol=1e-10, atol=1e-12)
    assert res.terminated_by is None
    assert res.t[-1] == pytest.approx(10.0)
    np.testing.assert_allclose(res.t_events["x_zero"], expected, rtol=1e-9)
    # the velocity at each crossing is -sin(t_event) = -1 or +1
    np.testing.assert_allclose(res.z_events["x_zero"][:, 1], -np.sin(expected), atol=1e-8)


def test_scipy_style_event_function_and_parameters_reach_the_event():
    # A plain function with terminal/direction attributes, reading its level from p.
    def reaches_level(t, z, p):
        return z[0] - p["level"]

    reaches_level.terminal = True
    reaches_level.direction = -1
    p = {"g": G, "level": 2.0}
    res = simulate(free_fall, (0, 10), [7.0, 0.0], p, events=reaches_level, rtol=1e-10, atol=1e-12)
    assert res.terminated_by == "reaches_level"
    assert res.t[-1] == pytest.approx(math.sqrt(2 * 5.0 / G), rel=1e-9)


def test_several_events_keep_separate_records():
    # Two lambdas share the name "<lambda>"; each still gets its own entry.
    events = [Event(lambda t, z, p: z[0] - 0.5), Event(lambda t, z, p: z[0] + 0.5)]
    res = simulate(oscillator, (0, 4), [1.0, 0.0], events=events, rtol=1e-10, atol=1e-12)
    assert set(res.t_events) == {"event0", "event1"}
    np.testing.assert_allclose(res.t_events["event0"], [math.acos(0.5)], rtol=1e-8)
    np.testing.assert_allclose(res.t_events["event1"], [math.acos(-0.5)], rtol=1e-8)


def test_event_named_explicitly():
    res = simulate(oscillator, (0, 2), [1.0, 0.0], events=Event(lambda t, z, p: z[0], name="crossing"))
    assert list(res.t_events) == ["crossing"]


# --- tolerances, output, names ------------------------------------------------------------------------


def test_tighter_rtol_gives_smaller_error_at_more_cost():
    def decay(t, z, p):
        return [-z[0]]

    t = np.linspace(0, 10, 201)
    errors, costs = [], []
    for rtol in (1e-3, 1e-6, 1e-9):
        res = simulate(decay, (0, 10), [1.0], rtol=rtol, atol=1e-14, t_eval=t)
        errors.append(np.max(np.abs(res.z[:, 0] / np.exp(-t) - 1.0)))
        costs.append(res.nfev)
        assert errors[-1] < 100 * rtol  # the global error tracks the requested relative tolerance
    assert errors[0] > 100 * errors[1] > 1e4 * errors[2]
    assert costs[0] < costs[1] < costs[2]


def test_named_states_and_columns():
    res = simulate(free_fall, (0, 1), [0.0, 2.0], {"g": G}, state_names=("y", "v"), t_eval=[0, 0.5, 1.0])
    assert isinstance(res, SimulationResult)
    assert res.state_names == ("y", "v")
    assert res.z.shape == (3, 2)
    np.testing.assert_array_equal(res["y"], res.z[:, 0])
    np.testing.assert_allclose(res["v"], 2.0 - G * res.t, atol=1e-9)
    np.testing.assert_array_equal(res.final, res.z[-1])
    with pytest.raises(KeyError, match="no state named 'x'"):
        res["x"]
    assert simulate(free_fall, (0, 1), [0.0, 0.0], {"g": G}).state_names == ("z0", "z1")


def test_t_eval_sets_the_output_times():
    t = np.linspace(0, 3, 7)
    res = simulate(oscillator, (0, 3), [1.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(res.t, t)
    np.testing.assert_allclose(res.z[:, 0], np.cos(t), atol=1e-9)


def test_dense_output_interpolates_between_steps():
    res = simulate(oscillator, (0, 10), [1.0, 0.0], dense_output=True, rtol=1e-10, atol=1e-12)
    assert res.sol is not None
    t = np.linspace(0, 10, 333)  # mostly between the solver's own steps
    z = res.sol(t)
    np.testing.assert_allclose(z[0], np.cos(t), atol=1e-8)
    np.testing.assert_allclose(z[1], -np.sin(t), atol=1e-8)
    assert simulate(oscillator, (0, 1), [1.0, 0.0]).sol is None


def test_jacobian_and_parameters_reach_an_implicit_solver():
    calls = []

    def stiff(t, z, p):
        return [-p["k"] * (z[0] - math.cos(t))]

    def jac(t, z, p):
        calls.append(p["k"])
        return [[-p["k"]]]

    k = 1e4
    res = simulate(stiff, (0, 1), [1.0], {"k": k}, method="Radau", jac=jac, rtol=1e-8, atol=1e-10)
    assert res.success and calls and set(calls) == {k}
    # Past the initial layer x follows cos t with a lag of order 1/k.
    t1 = res.t[-1]
    assert res.final[0] == pytest.approx((k**2 * math.cos(t1) + k * math.sin(t1)) / (k**2 + 1), abs=1e-7)


# --- bad input ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"z0": [[1.0, 0.0]]}, "z0 must be a non-empty 1-D"),
        ({"z0": []}, "z0 must be a non-empty 1-D"),
        ({"z0": [1.0, float("nan")]}, "z0 must be finite"),
        ({"t_span": (0, 1, 2)}, "t_span must be"),
        ({"state_names": ("x",)}, "state_names has 1 names"),
        ({"events": [42]}, "an event must be callable"),
    ],
)
def test_bad_input_raises_value_error(kwargs, message):
    args = {"rhs": oscillator, "t_span": (0, 1), "z0": [1.0, 0.0]}
    args.update(kwargs)
    rhs, t_span, z0 = args.pop("rhs"), args.pop("t_span"), args.pop("z0")
    with pytest.raises(ValueError, match=message):
        simulate(rhs, t_span, z0, **args)


# --- the guide's claims about ode45 (course/errata/ch00_simulation.md) ----------------------------------


def test_solver_integrates_the_derivatives_you_supply():
    # We hand the solver the derivatives [v, a]; it hands back the states [y, v], not accelerations.
    y0, v0 = 1.0, 4.0
    t = np.linspace(0, 2, 21)
    res = simulate(free_fall, (0, 2), [y0, v0], {"g": G}, t_eval=t, rtol=1e-10, atol=1e-12)
    assert res.z.shape == (t.size, 2)
    np.testing.assert_allclose(res.z[:, 0], y0 + v0 * t - G * t**2 / 2, atol=1e-9)
    np.testing.assert_allclose(res.z[:, 1], v0 - G * t, atol=1e-9)
    # The acceleration is not in the output: it is recomputed from the states when wanted.
    accel = np.array([free_fall(ti, zi, {"g": G})[1] for ti, zi in zip(res.t, res.z, strict=True)])
    np.testing.assert_allclose(accel, -G)


def test_rhs_is_called_with_the_current_time_and_state_not_the_initial_conditions():
    seen = []

    def recording(t, z, p):
        seen.append((t, np.array(z)))
        return oscillator(t, z, p)

    z0 = np.array([1.0, 0.0])
    simulate(recording, (0, 10), z0, rtol=1e-6)
    times = np.array([t for t, _ in seen])
    assert seen[0][0] == 0.0 and np.array_equal(seen[0][1], z0)  # the solver starts where we told it
    assert np.unique(times).size > 50  # ... then asks about many other times inside the span
    assert np.all((times >= 0) & (times <= 10))
    at_z0 = sum(np.array_equal(z, z0) for _, z in seen)
    assert at_z0 <= 3  # almost never with the initial state again
    # and each state it passes in is (close to) the true state at that time
    for t, z in seen[::10]:
        assert z == pytest.approx([math.cos(t), -math.sin(t)], abs=1e-2)


def test_tspan_is_the_interval_not_a_step():
    res = simulate(projectile, (0, 40), BASEBALL_Z0, {"g": G})
    assert res.t[0] == 0.0 and res.t[-1] == 40.0
    steps = np.diff(res.t)
    assert res.t.size > 2 and steps.max() < 40.0  # it did not take one step of 40 s
    # The guide's pendulum code passes tspan = 0:0.01:10: those are output times; the solver still chooses
    # its own (fewer, uneven) steps, so it evaluates the right-hand side fewer times than there are outputs.
    t_out = np.linspace(0, 10, 1001)
    pend = simulate(lambda t, z, p: [z[1], -G * math.sin(z[0])], (0, 10), [math.pi / 2, 0.0], t_eval=t_out,
                    rtol=1e-4)
    np.testing.assert_array_equal(pend.t, t_out)
    assert pend.nfev < t_out.size
    free_steps = np.diff(simulate(lambda t, z, p: [z[1], -G * math.sin(z[0])], (0, 10), [math.pi / 2, 0.0],
                                  rtol=1e-4).t)
    assert free_steps.max() > 3 * free_steps.min() and free_steps.max() > 0.05


def test_rtol_sets_accuracy_and_output_times_set_smoothness():
    t_out = np.linspace(0, 20, 2001)
    loose = simulate(oscillator, (0, 20), [1.0, 0.0], rtol=1e-3, t_eval=t_out)
    tight = simulate(oscillator, (0, 20), [1.0, 0.0], rtol=1e-9, atol=1e-12, t_eval=t_out)
    # Both curves have 2001 points: equally "smooth" on a plot ...
    assert loose.t.size == tight.t.size == t_out.size
    # ... but only the tight one is accurate.
    err_loose = np.max(np.abs(loose["z0"] - np.cos(t_out)))
    err_tight = np.max(np.abs(tight["z0"] - np.cos(t_out)))
    assert err_loose > 1e-3 > 1e-7 > err_tight
    # Without t_eval a loose run reports only its few steps: that is the "chunky" plot.
    assert simulate(oscillator, (0, 20), [1.0, 0.0], rtol=1e-3).t.size < 60


def test_reltol_10e_6_means_1e_5():
    assert 10e-6 == 1e-5 != 1e-6

    def pend(t, z, p):
        return [z[1], -G * math.sin(z[0])]

    runs = {r: simulate(pend, (0, 10), [math.pi / 2, 0.0], rtol=r) for r in (10e-6, 1e-5, 1e-6)}
    np.testing.assert_array_equal(runs[10e-6].t, runs[1e-5].t)  # the same run
    assert runs[1e-6].nfev > runs[1e-5].nfev  # 1e-6 really is tighter


def test_event_that_starts_at_zero_fires_at_once_unless_a_direction_is_given():
    # The guide's baseball starts at y = 1 m; an event "y - 1" with direction 0 is zero at t = 0.
    z0, vy0 = BASEBALL_Z0, BASEBALL_Z0[3]

    def below_1m(t, z, p):
        return z[1] - 1.0

    any_way = simulate(projectile, (0, 40), z0, {"g": G}, events=Event(below_1m, terminal=True, direction=0))
    assert any_way.terminated_by == "below_1m" and any_way.t[-1] == 0.0
    falling = simulate(projectile, (0, 40), z0, {"g": G}, events=Event(below_1m, terminal=True, direction=-1),
                       rtol=1e-10, atol=1e-12)
    assert falling.t[-1] == pytest.approx(2 * vy0 / G, rel=1e-9)  # back down at y = 1 m


def test_section3_matrix_example_is_singular():
    # The guide's "terrible example" of writing equations as a matrix: [[2,3,4],[6,7,8],[10,11,12]] @ [x,y,z]
    # = [5,9,13] l.  Its rows are in arithmetic progression, so the matrix has rank 2 ...
    A = np.array([[2.0, 3.0, 4.0], [6.0, 7.0, 8.0], [10.0, 11.0, 12.0]])
    assert np.linalg.matrix_rank(A) == 2
    null = np.array([1.0, -2.0, 1.0])
    np.testing.assert_array_equal(A @ null, 0.0)
    # ... and any solution plus a multiple of [1, -2, 1] is another one: the unknowns are not determined.
    b = np.array([5.0, 9.0, 13.0])
    x = np.linalg.lstsq(A, b, rcond=None)[0]
    np.testing.assert_allclose(A @ x, b, atol=1e-12)
    np.testing.assert_allclose(A @ (x + 3.0 * null), b, atol=1e-12)
    # Its second equation as printed, 6x + 7x + 8y = 9l, is the row [13, 8, 0], not [6, 7, 8].
    printed = np.array([[2.0, 3.0, 4.0], [13.0, 8.0, 0.0], [10.0, 11.0, 12.0]])
    assert np.linalg.matrix_rank(printed) == 3
    # A real mass matrix is symmetric positive definite, hence always solvable: a two-link pendulum's, say.
    m1, m2, l1, l2, d = 1.0, 0.5, 1.0, 0.7, 2.0  # masses, lengths, angle between the links
    M = np.array([[(m1 + m2) * l1**2, m2 * l1 * l2 * math.cos(d)], [m2 * l1 * l2 * math.cos(d), m2 * l2**2]])
    assert np.all(np.linalg.eigvalsh(M) > 0)
