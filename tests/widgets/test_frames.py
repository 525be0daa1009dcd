"""The frame explorer's model: components from the course formulas against plain projections a . e_i."""

from __future__ import annotations

import math

import numpy as np
import pytest

from course.coordinates import radius_of_curvature
from dyncourse.widgets.frames_model import BASES, PATHS, frame_snapshot

CASES = [(name, frac, sdot, sddot) for name in PATHS for frac in (0.1, 0.55, 0.9)
         for sdot, sddot in ((1.5, 0.0), (-2.0, 0.7))]


@pytest.mark.parametrize(("path", "frac", "sdot", "sddot"), CASES)
def test_components_equal_projections_on_the_unit_vectors(path, frac, sdot, sddot):
    snap = frame_snapshot(path, frac * PATHS[path].length, sdot, sddot)
    for basis in BASES:
        e = snap.unit_vectors[basis]
        np.testing.assert_allclose(e @ e.T, np.eye(3), atol=1e-12)        # orthonormal
        assert np.linalg.det(e) == pytest.approx(1.0, abs=1e-12)           # right-handed
        np.testing.assert_allclose(snap.velocity_components[basis], e @ snap.velocity, atol=1e-10)
        np.testing.assert_allclose(snap.acceleration_components[basis], e @ snap.acceleration, atol=1e-9)


@pytest.mark.parametrize("path", list(PATHS))
def test_curve_derivatives_match_finite_differences(path):
    curve = PATHS[path].curve
    h = 1e-5
    for u in np.linspace(*PATHS[path].u_range, 7):
        r, r1, r2 = curve(u)
        rp, rm = curve(u + h)[0], curve(u - h)[0]
        np.testing.assert_allclose(r1, (rp - rm) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(r2, (rp - 2 * r + rm) / h**2, atol=2e-5)


def test_path_lengths_match_closed_forms():
    assert PATHS["circle"].length == pytest.approx(2 * math.pi, rel=1e-6)
    assert PATHS["helix"].length == pytest.approx(4 * math.pi * math.hypot(1.0, 0.15), rel=1e-6)
    # int_{-2}^{2} sqrt(1 + x^2) dx = 2 sqrt(5) + asinh(2)
    assert PATHS["parabola"].length == pytest.approx(2 * math.sqrt(5) + math.asinh(2), rel=1e-6)


def test_speed_and_tangential_acceleration_are_the_path_rates():
    for path in PATHS:
        snap = frame_snapshot(path, 1.3, -1.7, 0.4)
        assert np.linalg.norm(snap.velocity) == pytest.approx(1.7, rel=1e-12)
        e_t = snap.unit_vectors["intrinsic"][0]
        assert snap.acceleration @ e_t == pytest.approx(0.4, abs=1e-12)


def test_hand_checked_accelerations():
    # Circle of radius 1 m at 2 m/s: a = v^2/R = 4 m/s^2 toward the centre, a_theta = sddot.
    snap = frame_snapshot("circle", 1.0, 2.0, 0.5)
    np.testing.assert_allclose(snap.acceleration_components["cylindrical"], [-4.0, 0.5, 0.0], atol=1e-12)
    assert snap.radius_of_curvature == pytest.approx(1.0, rel=1e-12)
    # Helix R = 1 m, pitch c = 0.15 m/rad: curvature R / (R^2 + c^2).
    helix = frame_snapshot("helix", 2.0, 1.0, 0.0)
    assert helix.radius_of_curvature == pytest.approx((1 + 0.15**2) / 1.0, rel=1e-12)
    np.testing.assert_allclose(helix.acceleration_components["intrinsic"], [0.0, 1 / (1 + 0.15**2), 0.0],
                               atol=1e-12)
    # ... and the helix's acceleration is horizontal, toward the axis: cylindrical [-v_h^2/R, 0, 0].
    v_h2 = 1.0 / (1 + 0.15**2)  # horizontal speed squared at unit speed
    np.testing.assert_allclose(helix.acceleration_components["cylindrical"], [-v_h2, 0.0, 0.0], atol=1e-12)


def test_parabola_radius_matches_the_course_plane_formula():
    for s in (0.5, 2.0, 2.9, 5.0):
        snap = frame_snapshot("parabola", s, 1.0, 0.0)
        x = snap.position[0]
        # z(x) = 1 - x^2/2 in its plane: z' = -x, z'' = -1.
        assert snap.radius_of_curvature == pytest.approx(radius_of_curvature(-x, -1.0), rel=1e-12)


def test_spherical_coordinates_describe_the_position():
    snap = frame_snapshot("helix", 7.0, 1.0, 0.0)
    c = snap.coordinates
    x, y, z = snap.position
    assert c["rho"] == pytest.approx(math.sqrt(x * x + y * y + z * z))
    assert math.cos(c["phi"]) == pytest.approx(z / c["rho"])
    assert c["r"] == pytest.approx(c["rho"] * math.sin(c["phi"]))


def test_extremes_give_messages_not_exceptions():
    rest = frame_snapshot("spiral", 0.0, 0.0, 1.0)
    assert "rest" in rest.message
    np.testing.assert_allclose(rest.velocity, 0.0)
    np.testing.assert_allclose(rest.acceleration_components["intrinsic"], [1.0, 0.0, 0.0], atol=1e-12)
    end = frame_snapshot("parabola", 1e6, 3.0, -3.0)  # beyond the end: clipped to the last point
    assert end.s == pytest.approx(PATHS["parabola"].length)
    with pytest.raises(ValueError, match="path"):
        frame_snapshot("ellipse")
    with pytest.raises(ValueError, match="sdot"):
        frame_snapshot("circle", 0.0, math.nan)


def test_view_runs_every_path_and_basis():
    from dyncourse.widgets import frame_explorer

    w = frame_explorer()
    lines = list(w.ax.lines)
    for path in PATHS:
        w.path.value = path
        for basis in BASES:
            w.basis.value = basis
            for slider in (w.position, w.speed, w.speed_rate):
                slider.value = slider.max
            w.update()
            assert "m/s²" in w.readout.value
            assert w.snapshot.path == path
    w.play.value = w.play.max // 2
    assert w.position.value == pytest.approx(w.position.max / 2, abs=0.01)
    assert list(w.ax.lines) == lines  # updated in place, nothing added
