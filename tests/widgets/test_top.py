"""Top animator: trajectories against simulate(top_rhs), the integrals of motion and the energy cubic;
nutation kinds against the simulated precession rate; body axes against hand-built rotations; replaying a
student's right-hand side (right, wrong, broken); what the browser is sent.

The widget integrates a quaternion attitude with the body-frame Euler equations and never imports
``course``; the course's 3-1-3 ``top_rhs``, ``top_invariants``, ``nutation_bounds`` and
``steady_precession_rates`` serve here as the independent truth.
"""

import ast
import math
from pathlib import Path

import numpy as np
import pytest

import dyncourse.widgets.top as top_view
import dyncourse.widgets.top_model as top_model
from course.heavy_top import (
    HEAVY_TOP,
    nutation_bounds,
    steady_precession_rates,
    symmetry_axis,
    top_initial_state,
    top_invariants,
    top_rhs,
)
from dyncourse.simulate import simulate
from dyncourse.widgets.top_model import PRESETS, axis_deviation, body_axes, nutation_kind, preset, top_trajectory


def run(name, **kw):
    pr = preset(name)
    return top_trajectory(pr["spin"], pr["precession"], math.radians(pr["tilt"]), duration=pr["duration"], **kw)


def test_trajectory_is_simulate_of_the_reference_top_rhs():
    tr = top_trajectory(40.0, 0.8, math.radians(50.0), duration=3.0, n_frames=181)
    p = HEAVY_TOP.defaults()
    z0 = top_initial_state(0.0, math.radians(50.0), 0.0, 0.8, 0.0, 40.0)
    ref = simulate(top_rhs, (0.0, 3.0), z0, p, t_eval=np.linspace(0, 3, 181), method="LSODA",
                   rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(tr.t, ref.t)
    np.testing.assert_allclose(tr.z, ref.z, rtol=1e-6, atol=1e-6)
    assert tr.message == "" and tr.source == "reference top_rhs"


@pytest.mark.parametrize("name", PRESETS)
def test_runs_keep_the_three_integrals_and_stay_in_the_predicted_band(name):
    tr = run(name)
    assert np.all(tr.drift < 1e-7)
    lo, hi = tr.theta_range
    assert np.min(tr.theta) >= lo - 1e-6 and np.max(tr.theta) <= hi + 1e-6
    # The run reaches both ends of the band (except steady precession, which has no band).
    assert np.min(tr.theta) == pytest.approx(lo, abs=2e-3)
    assert np.max(tr.theta) == pytest.approx(hi, abs=2e-3)


def phidot(tr):
    """Precession rate by finite differences of the simulated phi(t): independent of the model's formula."""
    return np.gradient(tr.phi, tr.t)


def test_cusped_preset_stops_at_the_top_of_each_nod():
    tr = run("cusped")
    assert tr.kind == "cusped"
    rate = phidot(tr)
    assert rate.min() > -0.01 * rate.max() and rate.min() < 0.01 * rate.max()


def test_looping_preset_reverses_its_precession():
    tr = run("looping")
    assert tr.kind == "looping"
    rate = phidot(tr)
    assert rate.min() < -0.2 * rate.max()


def test_monotonic_preset_never_turns_back():
    tr = run("monotonic")
    assert tr.kind == "monotonic"
    rate = phidot(tr)
    assert rate.min() > 0.2 * rate.max()


def test_steady_preset_does_not_nod():
    tr = run("steady precession")
    assert tr.kind == "steady precession"
    assert np.ptp(tr.theta) < 1e-5
    assert np.ptp(phidot(tr)[2:-2]) < 1e-4 * abs(tr.precession)


def test_guides_gyroscope_nods_between_the_documented_angles():
    tr = run("guide's gyroscope")
    lo, hi = (math.degrees(x) for x in tr.theta_range)
    assert (lo, hi) == (pytest.approx(26.29, abs=0.01), pytest.approx(30.0, abs=1e-6))


def test_nutation_kind_uses_the_sign_of_hz_minus_h3_u():
    p = HEAVY_TOP.defaults()
    z_up = top_initial_state(0.0, 0.6, 0.0, 8.0, 0.0, 30.0)  # fast precession: rises, phidot stays > 0
    assert nutation_kind(z_up, p) in ("monotonic", "looping")
    sim = simulate(top_rhs, (0, 2), z_up, p, t_eval=np.linspace(0, 2, 2001), method="DOP853", rtol=1e-10,
                   atol=1e-10)
    rate = np.gradient(sim["z0"], sim.t)
    assert (rate.min() < 0) == (nutation_kind(z_up, p) == "looping")


def test_body_axes_are_the_3_1_3_rotation_built_by_hand():
    rng = np.random.default_rng(3)
    phi, theta, psi = rng.uniform(-3, 3, 20), rng.uniform(0.1, 3.0, 20), rng.uniform(-3, 3, 20)
    b1, b2, b3 = body_axes(phi, theta, psi)

    def rot3(a):
        return np.array([[math.cos(a), math.sin(a), 0], [-math.sin(a), math.cos(a), 0], [0, 0, 1]])

    def rot1(a):
        return np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]])

    for i in range(20):
        R = rot3(psi[i]) @ rot1(theta[i]) @ rot3(phi[i])  # inertial -> body components; rows = body axes
        np.testing.assert_allclose([b1[i], b2[i], b3[i]], R, atol=1e-12)
        np.testing.assert_allclose(b3[i], symmetry_axis(phi[i], theta[i]), atol=1e-12)


def seed_top_rhs(t, z, p):
    """The guide's gyroscope program (section 7.2): body-frame Euler equations without the cot terms."""
    phi, th, psi, w1, w2, w3 = z
    I1, I3, mgl = p["I1"], p["I3"], p["m"] * p["g"] * p["l"]
    return [w2 / math.sin(th), w1, -w2 / math.tan(th) + w3, (1 - I3 / I1) * w2 * w3 + mgl * math.sin(th) / I1,
            (I3 / I1 - 1) * w3 * w1, 0.0]


def test_replaying_a_correct_student_rhs_matches_the_reference():
    def my_top_rhs(t, z, p):
        return list(top_rhs(t, z, p))

    ref, mine = run("looping"), run("looping", rhs=my_top_rhs)
    assert mine.source == "your my_top_rhs" and mine.message == ""
    assert axis_deviation(mine, ref) < 1e-6


def test_replaying_the_guides_program_shows_hz_is_not_kept():
    ref, seed = run("cusped"), run("cusped", rhs=seed_top_rhs)
    assert seed.drift[0] < 1e-6  # its energy is conserved ...
    assert seed.drift[1] > 1e-2  # ... but the angular momentum about the vertical is not
    assert math.degrees(axis_deviation(seed, ref)) > 5.0


@pytest.mark.parametrize("rhs,words", [
    (lambda t, z, p: 1 / 0, "ZeroDivisionError"),
    (lambda t, z, p: [0.0, 0.0], "shape (2,)"),
    (lambda t, z, p: [float("nan")] * 6, "non-finite"),
    (lambda t, z, p: "six numbers", "ValueError"),
])
def test_a_broken_student_rhs_gives_a_message_not_an_exception(rhs, words):
    tr = top_trajectory(rhs=rhs, duration=1.0)
    assert words in tr.message and tr.t.size >= 1 and np.all(np.isfinite(tr.z))


def test_a_run_through_the_vertical_stops_with_a_message():
    tr = top_trajectory(0.0, 0.0, math.radians(30.0), duration=5.0)  # no spin: it falls through theta = pi
    assert "stopped" in tr.message and tr.t[-1] < 1.0
    assert np.all(np.abs(np.sin(tr.theta)) > 0.5 * math.sin(math.radians(0.5)))


def test_a_start_on_the_vertical_is_refused():
    with pytest.raises(ValueError, match="vertical"):
        top_trajectory(30.0, 0.0, math.radians(0.1))


def test_frames_are_what_the_browser_expects():
    tr = run("looping")
    f = tr.frames()
    assert f.dtype == np.float32 and f.shape == (tr.t.size, 10)
    np.testing.assert_allclose(f[:, 0], tr.t, rtol=1e-6)
    np.testing.assert_allclose(f[:, 1:4], tr.z[:, :3], rtol=1e-6, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(f[:, 7:10], axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(np.sum(f[:, 4:7] * f[:, 7:10], axis=1), 0.0, atol=1e-6)  # b1 is normal to b3


def test_widget_sends_the_run_once_and_replays_a_student_rhs_over_the_reference():
    from dyncourse.widgets import top_animator

    w = top_animator()
    c = w.canvas
    data = np.frombuffer(c.frames, dtype="<f4").reshape(c.n_frames, 10)
    np.testing.assert_allclose(data, w.trajectory.frames())
    assert c.ghost == b"" and "cusped" in c.label
    w.presets.value = "looping"
    assert w.trajectory.kind == "looping" and w.sliders["precession"].value < 0
    assert w.replay(seed_top_rhs) == ""
    ghost = np.frombuffer(c.ghost, dtype="<f4").reshape(-1, 3)
    np.testing.assert_allclose(ghost, w.reference.axis, atol=1e-6)
    assert "does not conserve H_z" in w.readout.value
    w.sliders["tilt"].value = w.sliders["tilt"].min  # extreme values: a run or a message, no exception
    w.sliders["spin"].value = 0.0
    assert w.trajectory.t.size >= 1
    w.set(tilt=200)
    assert w.sliders["tilt"].value == w.sliders["tilt"].max
    assert w.set(wobble=1).startswith("refused")


def test_a_tiny_nutation_near_the_vertical_is_still_called_cusped():
    # Released at 1 deg with a fast spin the top nods by under 0.01 deg; the kind must not read "steady".
    tr = top_trajectory(150.0, 0.0, math.radians(1.0), duration=1.0)
    assert np.ptp(tr.theta) > 1e-4
    assert tr.kind == "cusped"
    rate = phidot(tr)
    assert rate.min() > -0.02 * rate.max()


# --- the widget's own formulation against the course's reference ---------------------------------------------
@pytest.mark.parametrize("module", [top_model, top_view], ids=["top_model", "top"])
def test_the_widget_files_import_nothing_from_course_or_autograder(module):
    tree = ast.parse(Path(module.__file__).read_text())
    imported = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    imported += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert not [m for m in imported if m.split(".")[0] in ("course", "autograder")]


def reference_run(spin, precession, tilt, t):
    """The course's 3-1-3 top_rhs through solve_ivp, tightly, from the widget's kind of start."""
    z0 = top_initial_state(0.0, tilt, 0.0, precession, 0.0, spin)
    return simulate(top_rhs, (0.0, t[-1]), z0, HEAVY_TOP.defaults(), t_eval=t, method="DOP853", rtol=1e-12,
                    atol=1e-12).z


STARTS = [  # (spin, precession, tilt [deg], duration): each kind, both hemispheres, the other Euler branch
    (30.0, 0.0, 30.0, 3.0), (30.0, -0.7, 30.0, 3.0), (30.0, 0.7, 30.0, 3.0), (100.0, 3.0, 30.0, 3.0),
    (20.0, -1.0, 120.0, 3.0), (10.0, 5.0, 170.0, 3.0), (30.0, 0.3, -40.0, 2.0), (20.0, -1.0, 200.0, 2.0),
]


@pytest.mark.parametrize("spin,precession,tilt,duration", STARTS)
def test_axis_path_and_angles_match_solve_ivp_of_the_course_top_rhs(spin, precession, tilt, duration):
    tr = top_trajectory(spin, precession, math.radians(tilt), duration=duration)
    assert tr.message == "" and tr.source == "reference top_rhs"
    ref = reference_run(spin, precession, math.radians(tilt), tr.t)
    axis = np.array([symmetry_axis(phi, theta) for phi, theta in ref[:, :2]])
    assert np.max(np.linalg.norm(tr.axis - axis, axis=1)) < 1e-6
    np.testing.assert_allclose(tr.z, ref, atol=2e-6)  # continuous angles on the start's branch, and w1..w3
    b1, _, b3 = body_axes(*ref[:, :3].T)
    np.testing.assert_allclose(tr.b1, b1, atol=2e-6)
    np.testing.assert_allclose(tr.axis, b3, atol=2e-6)


@pytest.mark.parametrize("spin,precession,tilt,duration", STARTS)
def test_energy_and_both_angular_momenta_are_conserved_as_the_course_computes_them(spin, precession, tilt,
                                                                                     duration):
    tr = top_trajectory(spin, precession, math.radians(tilt), duration=duration)
    p = tr.params
    course_inv = np.array([top_invariants(row, p) for row in tr.z])
    np.testing.assert_allclose(tr.invariants, course_inv, rtol=1e-9, atol=1e-9)  # the widget's integrals agree
    energy_scale = abs(course_inv[0, 0]) + p["m"] * p["g"] * p["l"]
    momentum_scale = abs(course_inv[0, 1]) + abs(course_inv[0, 2])
    change = np.max(np.abs(course_inv - course_inv[0]), axis=0)
    assert change[0] < 1e-7 * energy_scale
    assert change[1] < 1e-7 * momentum_scale and change[2] < 1e-12 * momentum_scale
    z0 = top_initial_state(0.0, math.radians(tilt), 0.0, precession, 0.0, spin)
    np.testing.assert_allclose(course_inv[0], top_invariants(z0, p), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("spin,precession,tilt,duration", STARTS)
def test_predicted_band_and_kind_agree_with_the_course_energy_cubic(spin, precession, tilt, duration):
    z0 = top_initial_state(0.0, math.radians(tilt), 0.0, precession, 0.0, spin)
    p = HEAVY_TOP.defaults()
    bounds = nutation_bounds(z0, p)
    tr = top_trajectory(spin, precession, math.radians(tilt), duration=0.1)
    np.testing.assert_allclose(tr.theta_range, (bounds.theta_min, bounds.theta_max), atol=1e-9)
    assert nutation_kind(z0, p) == tr.kind


def test_a_fast_spin_on_sparse_frames_keeps_its_angles_continuous():
    # 150 rad/s for 8 s on 30 frames: psi turns about 40 rad between frames, far more than one unwrap can see.
    tr = top_trajectory(150.0, 2.0, math.radians(60.0), duration=8.0, n_frames=30)
    ref = reference_run(150.0, 2.0, math.radians(60.0), tr.t)
    np.testing.assert_allclose(tr.z[:, :3], ref[:, :3], atol=1e-5)
    assert np.min(np.diff(tr.psi)) > 30.0


@pytest.mark.parametrize("spin,tilt", [(30.0, 30.0), (100.0, 30.0), (5.0, 80.0), (3.0, 120.0), (1.0, 20.0),
                                       (0.5, 60.0)])
def test_steady_precession_rates_are_the_course_roots(spin, tilt):
    tr = top_trajectory(spin, 0.0, math.radians(tilt), duration=0.05)
    try:
        expected = steady_precession_rates(math.radians(tilt), spin, tr.params, spin_is="psidot")
    except ValueError:
        assert tr.steady_rates is None
    else:
        np.testing.assert_allclose(tr.steady_rates, expected, rtol=1e-12)


def test_a_steady_rate_keeps_the_tilt_in_the_widget_run():
    slow, fast = steady_precession_rates(math.radians(50.0), 40.0, HEAVY_TOP.defaults(), spin_is="psidot")
    for rate in (slow, fast):
        tr = top_trajectory(40.0, rate, math.radians(50.0), duration=1.0)
        assert tr.kind == "steady precession" and np.ptp(tr.theta) < 1e-6


def test_a_pass_near_the_vertical_that_a_solver_step_jumps_over_still_stops_the_run():
    # This start enters the half-degree band briefly at t ~ 0.33 s, within one solver step, and stays
    # nearer the vertical only later: the run must stop at the first entry, as the 3-1-3 reference shows.
    spin, precession, tilt = 8.303, -2.583, math.radians(175.828)
    tr = top_trajectory(spin, precession, tilt, duration=1.23, n_frames=124)  # a frame every 0.01 s
    fine = np.linspace(0.0, 1.23, 123001)
    theta = reference_run(spin, precession, tilt, fine)[:, 1]
    entry = fine[np.argmax(np.abs(np.sin(theta)) < math.sin(math.radians(0.5)))]
    assert 0.3 < entry < 0.4
    assert tr.message.startswith(f"stopped at t = {entry:.3g} s")
    assert tr.t[-1] <= entry < tr.t[-1] + 0.01


def test_a_new_run_shows_its_first_half_second_first_and_that_part_is_the_run_itself():
    from dyncourse.widgets import top_animator
    from dyncourse.widgets.top import PREVIEW_S

    w = top_animator()
    shown = []
    show = w.canvas.show
    w.canvas.show = lambda tr, ghost=None, label="": (shown.append((tr, label)), show(tr, ghost, label))
    w.set(tilt=40.0, duration=4.0)
    assert len(shown) == 2
    (head, head_label), (full, _) = shown
    assert full is w.trajectory and full.t[-1] == pytest.approx(4.0)
    assert head.t[-1] == pytest.approx(PREVIEW_S) and "integrating" in head_label
    # The preview is the start of the same motion: the full run's axis at the preview's times.
    k = np.searchsorted(full.t, head.t[-1]) + 1
    for i in range(3):
        assert np.interp(head.t, full.t[:k], full.axis[:k, i]) == pytest.approx(head.axis[:, i], abs=2e-3)
    assert "integrating" not in w.canvas.label
