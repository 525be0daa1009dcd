"""The course's free-body and frame diagrams: each draws without error and its geometry is the physics'.

The returned geometry is what the figure shows; it is checked against the definitions the chapters use
(04: the table's c1 from the centre to the mass and the track's push toward the centre; the hoop's bead at
theta from the bottom with e_t the direction of increasing theta and e_in toward the centre; the tip at
r_hub + r_tip from O).
"""

import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from dyncourse.diagrams import (  # noqa: E402
    hoop_free_body_diagram,
    mass_spring_damper_diagram,
    propeller_frames_diagram,
    rotating_table_free_body_diagram,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.mark.parametrize("angle", [0.0, 0.6, 2.5])
def test_table_diagram_puts_the_force_toward_the_centre(angle):
    ax, g = rotating_table_free_body_diagram(angle=angle, track=0.6)
    assert np.linalg.norm(g["mass"]) == pytest.approx(0.6)
    np.testing.assert_allclose(g["c1"], g["mass"] / 0.6, atol=1e-15)
    assert g["c2"] @ g["c1"] == pytest.approx(0.0, abs=1e-15)
    assert g["c1"][0] * g["c2"][1] - g["c1"][1] * g["c2"][0] == pytest.approx(1.0)  # c2 counter-clockwise, as Omega
    np.testing.assert_allclose(g["R"], -g["c1"])
    assert ax.get_title().startswith("Free-body diagram")
    with pytest.raises(ValueError, match="track"):
        rotating_table_free_body_diagram(track=1.2)


@pytest.mark.parametrize("theta", [0.3, 0.8, 1.4])
def test_hoop_diagram_uses_the_chapters_angle_and_unit_vectors(theta):
    _, g = hoop_free_body_diagram(theta=theta)
    # bead at theta from the bottom: R (sin theta, -cos theta) with R = 1
    np.testing.assert_allclose(g["bead"], [math.sin(theta), -math.cos(theta)], atol=1e-15)
    h = 1e-6  # e_t is d(bead)/d(theta)
    np.testing.assert_allclose(g["e_t"], (np.array([math.sin(theta + h), -math.cos(theta + h)])
                                          - np.array([math.sin(theta - h), -math.cos(theta - h)])) / (2 * h),
                               atol=1e-9)
    np.testing.assert_allclose(g["e_in"], g["C"] - g["bead"], atol=1e-15)
    assert g["e_t"] @ g["e_in"] == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(g["weight"], [0.0, -1.0])
    with pytest.raises(ValueError, match="theta"):
        hoop_free_body_diagram(theta=2.0)


def test_propeller_diagram_chains_the_position_vectors():
    ax, g = propeller_frames_diagram()
    np.testing.assert_allclose(g["O"] + g["r_hub"] + g["r_tip"], g["tip"])
    texts = " ".join(t.get_text() for t in ax.texts)
    for name in ("omega_\\mathrm{plane}", "omega_\\mathrm{prop}", "relative to the fuselage", "r_\\mathrm{hub}",
                 "r_\\mathrm{tip}", "O_1", "O_2", "O_3"):
        assert name in texts, name


@pytest.mark.parametrize("base", [False, True])
def test_mass_spring_damper_diagram_names_what_drives_it(base):
    ax, g = mass_spring_damper_diagram(base=base)
    texts = " ".join(t.get_text() for t in ax.texts)
    assert ("y(t)" in texts) is base and ("F(t)" in texts) is (not base)
    left, right = g["mass"]
    assert g["support"] < left < right
