"""Damping explorer: roots, labels and motion against python-control, the course reference and an ODE
solution; refusals instead of exceptions; the view's wiring and the shared throttle."""

import ast
import asyncio
import math
import pathlib
import threading

import control
import numpy as np
import pytest

from course.laplace import mck_transfer_function
from course.vibration import (
    damping_ratio,
    damping_type,
    free_response,
    mck_rhs,
    natural_frequency,
    steady_state_amplitude_phase,
    transmissibility,
)
from dyncourse.simulate import simulate
from dyncourse.widgets._controls import Throttle
from dyncourse.widgets.damping_model import CASE_ZETAS, DampingModel, damping_cases, damping_response

CASES = [  # (m, c, k): underdamped, critically damped (c = 2 sqrt(k m) exactly), overdamped, undamped
    (1.0, 0.4, 4.0),
    (1.0, 4.0, 4.0),
    (2.0, 10.0, 3.0),
    (0.5, 0.0, 8.0),
]


@pytest.mark.parametrize("m,c,k", CASES)
def test_roots_match_control_and_the_quadratic_formula(m, c, k):
    r = damping_response(m, c, k)
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    assert (r.omega_n, r.zeta) == (pytest.approx(wn), pytest.approx(zeta))
    root = np.sqrt(complex(zeta**2 - 1))
    expected = sorted([-zeta * wn + wn * root, -zeta * wn - wn * root], key=lambda s: (s.real, s.imag))
    got = sorted(r.roots, key=lambda s: (s.real, s.imag))
    np.testing.assert_allclose(got, expected, atol=1e-7 * wn)  # a double root splits by ~sqrt(eps)
    np.testing.assert_allclose(np.sort_complex(r.roots), np.sort_complex(mck_transfer_function(m, c, k).poles()))


@pytest.mark.parametrize("c", [0.0, 0.2, 1.999, 2.0, 2.001, 7.5])
def test_label_is_the_course_classification(c):
    m, k = 1.0, 1.0  # critical damping at c = 2
    assert damping_response(m, c, k).label == damping_type(m, c, k)
    assert damping_response(m, 2.0, k).label == "critically damped"


@pytest.mark.parametrize("m,c,k", CASES)
@pytest.mark.parametrize("F0,omega,x0,v0", [(0.0, 0.0, 0.2, -0.5), (1.5, 1.3, 0.1, 0.3), (2.0, 7.0, -0.3, 0.0)])
def test_motion_matches_a_numerical_solution_of_the_ode(m, c, k, F0, omega, x0, v0):
    r = damping_response(m, c, k, x0, v0, F0, omega)
    p = {"m": m, "c": c, "k": k, "F0": F0, "omega": omega}
    sim = simulate(mck_rhs, (0.0, r.t[-1]), [x0, v0], p, t_eval=r.t, method="DOP853", rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(r.x, sim["z0"], atol=1e-7 * (1 + np.max(np.abs(sim["z0"]))))


def test_undamped_resonance_grows_linearly_and_says_so():
    m, k = 1.0, 4.0
    r = damping_response(m, 0.0, k, 0.0, 0.0, 1.0, 2.0)
    assert math.isinf(r.amplitude) and "grows" in r.message
    sim = simulate(mck_rhs, (0.0, r.t[-1]), [0.0, 0.0], {"m": m, "c": 0.0, "k": k, "F0": 1.0, "omega": 2.0},
                   t_eval=r.t, method="DOP853", rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(r.x, sim["z0"], atol=1e-7 * np.max(np.abs(sim["z0"])))
    # The envelope F0 t / (2 m omega_n) at the last peaks.
    late = r.t > 0.8 * r.t[-1]
    assert np.max(np.abs(r.x[late])) == pytest.approx(r.t[-1] / 4.0, rel=0.05)


def test_resonance_curve_is_the_receptance_and_peaks_where_theory_says():
    m, c, k = 1.0, 0.4, 4.0
    r = damping_response(m, c, k, freq_max=6.0, n_freq=60001)
    np.testing.assert_allclose(r.receptance, 1 / np.hypot(k - m * r.freq**2, c * r.freq), rtol=1e-10)
    zeta, wn = 0.1, 2.0
    assert r.peak_frequency == pytest.approx(wn * math.sqrt(1 - 2 * zeta**2))
    assert r.freq[np.argmax(r.receptance)] == pytest.approx(r.peak_frequency, abs=2e-4)
    assert r.receptance_at_omega == pytest.approx(1 / math.hypot(k - m * 1.5**2, c * 1.5))
    assert damping_response(1.0, 2.0, 4.0).peak_frequency == pytest.approx(math.sqrt(2.0))  # zeta = 0.5
    assert damping_response(1.0, 3.0, 4.0).peak_frequency is None   # zeta = 0.75: monotonic


def test_undamped_curve_is_capped_not_infinite():
    r = damping_response(1.0, 0.0, 4.0, freq_max=4.0, n_freq=401)  # the grid hits omega_n = 2 exactly
    assert np.all(np.isfinite(r.receptance)) and np.max(r.receptance) == pytest.approx(1e3 / 4.0)


def test_four_cases_are_labelled_and_start_from_the_same_state():
    t = np.linspace(0, 5, 501)
    cases = damping_cases(2.0, 8.0, 0.1, -0.4, t)
    assert [c["label"] for c in cases.values()] == list(CASE_ZETAS)
    for name, c in cases.items():
        assert c["c"] == pytest.approx(2 * CASE_ZETAS[name] * 4.0)
        assert c["x"][0] == pytest.approx(0.1)
        assert (c["x"][1] - c["x"][0]) / (t[1] - t[0]) == pytest.approx(-0.4, abs=0.02)


@pytest.mark.parametrize("bad", [{"m": 0.0}, {"k": -1.0}, {"c": -0.1}, {"omega": -2.0}, {"F0": -1.0},
                                 {"x0": float("nan")}, {"m": float("inf")}, {"stiffness": 3.0}])
def test_model_refuses_what_physics_forbids(bad):
    model = DampingModel()
    before = dict(model.params)
    msg = model.update(**bad)
    assert msg.startswith("refused") and model.params == before
    model.response()  # still usable


def test_zeta_omega_n_parametrisation():
    model = DampingModel(m=2.0)
    assert model.set_zeta_omega_n(1.0, 3.0) == ""
    assert model.params["k"] == pytest.approx(18.0) and model.params["c"] == pytest.approx(12.0)
    assert model.response().label == "critically damped"
    assert model.set_zeta_omega_n(0.5, 0.0).startswith("refused")


def test_view_updates_arrays_in_place_and_survives_extreme_sliders():
    from dyncourse.widgets import damping_explorer

    w = damping_explorer(c=0.0, throttle=0.0)  # every slider event straight through
    assert "undamped" in w.label.value
    line = w.x_line
    w.sliders["c"].value = 0.05  # one key press to the right
    assert w.x_line is line and "underdamped" in w.label.value
    np.testing.assert_array_equal(line.y, w.model.response().x)
    assert sorted(w.root_marks.y) == pytest.approx(sorted(w.model.response().roots.imag))
    for s in w.sliders.values():  # every slider to both ends: messages at most, never an exception
        for v in (s.min, s.max):
            s.value = v
            assert w.label.value
    w.overlay.value = True
    assert w.case_lines.visible and np.asarray(w.case_lines.y).shape == (4, w.model.response().t.size)
    w.by.value = "ζ, ωn"
    w.sliders["zeta"].value = 1.0
    assert "critically damped" in w.label.value


@pytest.mark.parametrize("m,c,k", CASES)
def test_transmissibility_curve_is_the_course_formula_and_isolates_above_sqrt2(m, c, k):
    r = damping_response(m, c, k)
    ratio = r.freq / r.omega_n
    finite = np.abs(ratio - 1.0) > 1e-3 if c == 0.0 else np.ones(ratio.size, dtype=bool)
    np.testing.assert_allclose(r.transmissibility[finite], transmissibility(r.zeta, ratio[finite]), rtol=1e-9)
    assert r.isolation_frequency == pytest.approx(math.sqrt(2.0) * math.sqrt(k / m), rel=1e-15)
    assert np.all(r.transmissibility[r.freq > r.isolation_frequency * (1 + 1e-9)] < 1.0)
    assert np.all(r.transmissibility[(r.freq > 0) & (r.freq < r.isolation_frequency * (1 - 1e-9))] > 1.0)
    assert np.all(np.isfinite(r.transmissibility))


def test_view_moves_the_isolation_band_and_the_transmissibility_in_place():
    from dyncourse.widgets import damping_explorer

    w = damping_explorer(throttle=0.0)
    band, line = w.isolation_band, w.transmissibility_line
    assert list(band.x)[0] == pytest.approx(math.sqrt(2) * 2.0)  # omega_n = 2 rad/s
    w.sliders["k"].value = 16.0  # omega_n = 4 rad/s
    assert w.isolation_band is band and w.transmissibility_line is line
    assert list(band.x)[0] == pytest.approx(math.sqrt(2) * 4.0)
    np.testing.assert_array_equal(line.y, w.model.response().transmissibility)
    r = w.model.response()
    assert float(w.transmissibility_mark.y[0]) == pytest.approx(
        transmissibility(r.zeta, r.omega / r.omega_n), rel=1e-3)
    assert "isolation" in w.readout.value


def _in_fresh_thread(fn):
    """Run ``fn`` in a thread of its own, where no event loop is running whatever this one has."""
    out = []
    t = threading.Thread(target=lambda: out.append(fn()))
    t.start()
    t.join(10)
    return out[0]


def test_throttle_passes_the_first_call_and_folds_the_rest_into_the_last():
    def without_loop():
        calls = []
        th = Throttle(calls.append, 10.0)
        th(1)
        th(2)  # no event loop to defer to: straight through
        return calls

    assert _in_fresh_thread(without_loop) == [1, 2]

    async def burst():
        calls = []
        th = Throttle(calls.append, 0.05)
        for i in range(10):
            th(i)
        first = list(calls)
        await asyncio.sleep(0.15)
        return first, calls

    first, calls = _in_fresh_thread(lambda: asyncio.run(burst()))
    assert first == [0] and calls == [0, 9]


# --- python-control formulation against the course reference -------------------------------------------

SWEEP = [  # (m, c, k, F0, omega): light, moderate, critical, heavy damping; slow, resonant, fast forcing
    (1.0, 0.4, 4.0, 1.0, 1.5), (1.0, 0.4, 4.0, 1.0, 2.0), (1.0, 0.4, 4.0, 2.0, 9.0), (0.1, 0.05, 100.0, 1.0, 20.0),
    (1.0, 4.0, 4.0, 1.0, 1.0), (2.0, 10.0, 3.0, 2.0, 7.0), (10.0, 10.0, 0.5, 3.0, 0.1), (0.5, 0.0, 8.0, 1.5, 1.3),
    (0.5, 0.0, 8.0, 1.5, 6.0), (3.0, 0.01, 100.0, 10.0, 20.0), (1.0, 0.4, 4.0, 0.0, 0.0), (1.0, 0.4, 4.0, 1.0, 0.0),
]


@pytest.mark.parametrize("m,c,k,F0,omega", SWEEP)
def test_readouts_match_the_course_reference(m, c, k, F0, omega):
    r = damping_response(m, c, k, 0.1, 0.0, F0, omega)
    assert r.omega_n == pytest.approx(natural_frequency(m, k), rel=1e-13)
    assert r.zeta == pytest.approx(damping_ratio(m, c, k), rel=1e-12, abs=1e-15)
    assert r.label == damping_type(m, c, k)
    amplitude, phase = steady_state_amplitude_phase(m, c, k, F0, omega)
    assert r.amplitude == pytest.approx(amplitude, rel=1e-12, abs=1e-300)
    assert r.phase == pytest.approx(phase, abs=1e-12)
    assert r.receptance_at_omega == pytest.approx(1.0 / math.hypot(k - m * omega**2, c * omega), rel=1e-12)
    np.testing.assert_allclose(np.sort_complex(r.roots), np.sort_complex(mck_transfer_function(m, c, k).poles()),
                               rtol=1e-7, atol=1e-12)


@pytest.mark.parametrize("m,c,k,F0,omega", SWEEP)
@pytest.mark.parametrize("x0,v0", [(0.1, 0.0), (-0.3, 2.0)])
def test_motion_is_the_course_closed_form(m, c, k, F0, omega, x0, v0):
    # The course's formulation: steady state X cos(omega t - phi) plus the free response that makes up
    # the difference in initial conditions.
    r = damping_response(m, c, k, x0, v0, F0, omega)
    X, phi = steady_state_amplitude_phase(m, c, k, F0, omega)
    xp = X * np.cos(omega * r.t - phi)
    x = free_response(r.t, x0 - X * math.cos(phi), v0 - X * omega * math.sin(phi), m, c, k) + xp
    scale = 1.0 + np.max(np.abs(x))
    np.testing.assert_allclose(r.x_particular, xp, atol=1e-12 * scale)
    np.testing.assert_allclose(r.x, x, atol=1e-10 * scale)


def test_long_fine_grid_stays_on_the_closed_form():
    # Fast forcing of a slow, lightly damped system: the longest grid (6000 samples), powers of expm(A dt)
    # applied thousands of times.
    m, c, k, F0, omega = 10.0, 0.1, 0.5, 1.0, 20.0
    r = damping_response(m, c, k, 0.2, -0.1, F0, omega)
    assert r.t.size == 6000
    X, phi = steady_state_amplitude_phase(m, c, k, F0, omega)
    x = free_response(r.t, 0.2 - X * math.cos(phi), -0.1 - X * omega * math.sin(phi), m, c, k)
    x = x + X * np.cos(omega * r.t - phi)
    np.testing.assert_allclose(r.x, x, atol=1e-11 * (1 + np.max(np.abs(x))))


def test_motion_agrees_with_control_initial_response_of_the_forced_system():
    # Independent construction: python-control's own step-by-step initial response of [x, v, u, u'] with
    # the force generator u'' = -omega^2 u, u(0) = F0.
    m, c, k, F0, omega, x0, v0 = 1.5, 0.7, 6.0, 2.0, 3.1, 0.2, -0.4
    r = damping_response(m, c, k, x0, v0, F0, omega)
    A = [[0, 1, 0, 0], [-k / m, -c / m, 1 / m, 0], [0, 0, 0, 1], [0, 0, -omega**2, 0]]
    sys = control.ss(A, np.zeros((4, 1)), [[1, 0, 0, 0]], 0)
    ref = control.initial_response(sys, T=r.t, X0=[x0, v0, F0, 0.0]).outputs
    np.testing.assert_allclose(r.x, ref, atol=1e-12 * (1 + np.max(np.abs(ref))))


def test_undamped_resonance_is_the_analytic_secular_solution():
    m, k, F0 = 2.0, 8.0, 1.5
    wn = 2.0
    r = damping_response(m, 0.0, k, 0.05, 0.3, F0, wn)
    secular = F0 * r.t * np.sin(wn * r.t) / (2 * m * wn)
    scale = 1 + np.max(np.abs(secular))
    np.testing.assert_allclose(r.x_particular, secular, atol=1e-11 * scale)
    np.testing.assert_allclose(r.x, free_response(r.t, 0.05, 0.3, m, 0.0, k) + secular, atol=1e-11 * scale)
    assert math.isinf(r.receptance_at_omega) and r.phase == pytest.approx(math.pi / 2)
    # Unforced at omega_n: nothing to resonate, no exception, just the free oscillation.
    quiet = damping_response(m, 0.0, k, 0.05, 0.3, 0.0, wn)
    assert quiet.amplitude == 0.0 and quiet.message == "" and not np.any(quiet.x_particular)
    np.testing.assert_allclose(quiet.x, free_response(quiet.t, 0.05, 0.3, m, 0.0, k), atol=1e-12)


@pytest.mark.parametrize("rel", [0.0, 5e-10, -5e-10, 2e-9, -2e-9, 1e-6, -1e-6])
def test_label_band_next_to_critical_damping_is_the_courses(rel):
    m, k = 3.0, 7.0
    c = 2.0 * math.sqrt(k * m) * (1.0 + rel)
    assert damping_response(m, c, k).label == damping_type(m, c, k)


@pytest.mark.parametrize("m,k,x0,v0", [(2.0, 8.0, 0.1, -0.4), (0.1, 100.0, -1.0, 5.0), (10.0, 0.5, 0.3, 0.0)])
def test_four_cases_are_the_course_free_responses(m, k, x0, v0):
    r = damping_response(m, 0.4, k, x0, v0)
    for name, case in damping_cases(m, k, x0, v0, r.t).items():
        ref = free_response(r.t, x0, v0, m, case["c"], k)
        np.testing.assert_allclose(case["x"], ref, atol=1e-11 * (1 + np.max(np.abs(ref))), err_msg=name)
        assert case["label"] == damping_type(m, case["c"], k) == name
        np.testing.assert_allclose(np.sort_complex(case["roots"]),
                                   np.sort_complex(mck_transfer_function(m, case["c"], k).poles()), rtol=1e-7)


def test_scattered_times_are_sampled_exactly_too():
    t = np.array([0.0, 0.013, 0.5, 0.51, 2.0, 7.25, 3.0])  # uneven, not sorted
    m, c, k, F0, omega = 1.0, 0.4, 4.0, 1.0, 1.5
    r = damping_response(m, c, k, 0.1, 0.2, F0, omega, t=t)
    X, phi = steady_state_amplitude_phase(m, c, k, F0, omega)
    ref = free_response(t, 0.1 - X * math.cos(phi), 0.2 - X * omega * math.sin(phi), m, c, k)
    np.testing.assert_allclose(r.x, ref + X * np.cos(omega * t - phi), atol=1e-12)
    late = np.linspace(1.0, 3.0, 11)  # even but not from 0: still x(0) = x0
    cases = damping_cases(m, k, 0.1, 0.2, late)
    np.testing.assert_allclose(cases["overdamped"]["x"], free_response(late, 0.1, 0.2, m, cases["overdamped"]["c"], k),
                               atol=1e-12)
    with pytest.raises(ValueError):
        damping_response(m, c, k, t=[-1.0, 0.0])


def test_widget_modules_import_neither_course_nor_autograder():
    root = pathlib.Path(__file__).resolve().parents[2] / "runtime" / "dyncourse" / "widgets"
    for name in ("damping_model.py", "damping.py", "pole_zero_model.py", "pole_zero.py", "s_plane.py"):
        tree = ast.parse((root / name).read_text())
        for node in ast.walk(tree):
            mods = ([a.name for a in node.names] if isinstance(node, ast.Import)
                    else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for mod in mods:
                assert mod.split(".")[0] not in ("course", "autograder"), f"{name} imports {mod}"
