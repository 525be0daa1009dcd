"""The plotting helpers draw the right data with unit-carrying labels and hand back their artists."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from dyncourse.model import Model, Parameter, State
from dyncourse.plotting import axis_label, phase_portrait, time_series, units_of
from dyncourse.simulate import simulate


def oscillator(t, z, p):
    return [z[1], -z[0]]


OSC = Model(
    name="oscillator",
    rhs=oscillator,
    states=(State("x", "m"), State("v", "m/s")),
    parameters=(Parameter("k", 1.0, "N/m", 0.1, 10.0),),
    sample_state=lambda rng, p: np.zeros(2),
)


@pytest.fixture
def result():
    t = np.linspace(0, 2 * np.pi, 101)
    return simulate(oscillator, (0, 2 * np.pi), [1.0, 0.0], t_eval=t, rtol=1e-9, atol=1e-12,
                    state_names=("x", "v"))


@pytest.fixture
def ax():
    return Figure().subplots()  # no pyplot: independent of the backend


def test_phase_portrait_plots_one_state_against_another(ax, result):
    lines = phase_portrait(ax, result, "x", "v", units=OSC)
    assert len(lines) == 2  # trajectory and start marker
    np.testing.assert_array_equal(lines[0].get_xdata(), result["x"])
    np.testing.assert_array_equal(lines[0].get_ydata(), result["v"])
    assert list(lines[1].get_xdata()) == [1.0] and list(lines[1].get_ydata()) == [0.0]
    assert ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "v [m/s]"
    # a circle of radius 1 for x'' = -x
    np.testing.assert_allclose(np.hypot(result["x"], result["v"]), 1.0, atol=1e-8)


def test_phase_portrait_without_units_or_marker(ax, result):
    lines = phase_portrait(ax, result, "v", "x", mark_start=False, color="k")
    assert len(lines) == 1 and lines[0].get_color() == "k"
    assert ax.get_xlabel() == "v" and ax.get_ylabel() == "x"


def test_time_series_mixed_units_go_into_the_legend(ax, result):
    lines = time_series(ax, result, ["x", "v"], units={"x": "m", "v": "m/s"})
    assert [line.get_label() for line in lines] == ["x [m]", "v [m/s]"]
    np.testing.assert_array_equal(lines[1].get_xdata(), result.t)
    np.testing.assert_array_equal(lines[1].get_ydata(), result["v"])
    assert ax.get_xlabel() == "t [s]"
    assert [text.get_text() for text in ax.get_legend().get_texts()] == ["x [m]", "v [m/s]"]


def test_time_series_shared_unit_goes_on_the_axis(ax, result):
    lines = time_series(ax, result, "x", units=OSC)
    assert len(lines) == 1 and lines[0].get_label() == "x"
    assert ax.get_ylabel() == "x [m]"


def test_labels_and_units_helpers():
    assert axis_label("zeta", "") == "zeta [-]"
    assert axis_label("theta", "rad") == "theta [rad]"
    assert units_of(OSC) == {"x": "m", "v": "m/s"}
    assert units_of(None) == {}
    with pytest.raises(ValueError, match="units must be a Model"):
        units_of(["m"])


def test_unknown_state_names_raise_value_error(ax, result):
    with pytest.raises(ValueError, match="no state named 'theta'"):
        phase_portrait(ax, result, "theta", "v")
    with pytest.raises(ValueError, match="names must list at least one state"):
        time_series(ax, result, [])
    with pytest.raises(ValueError, match="result must be a SimulationResult"):
        time_series(ax, {"x": [1, 2]}, ["x"])
