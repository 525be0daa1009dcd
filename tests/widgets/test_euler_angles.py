"""The Euler-angle explorer's model against scipy's Rotation, and its gimbal-lock warnings."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dyncourse.widgets.euler_angles_model import euler_frames

# Frame rotation matrices (inertial -> body components) are the transposes of scipy's active
# matrices; body-fixed ("intrinsic") sequences are scipy's upper-case axis strings.
SCIPY_AXES = {"3-1-3": "ZXZ", "3-2-1": "ZYX"}


@pytest.mark.parametrize("sequence", list(SCIPY_AXES))
def test_body_and_intermediate_frames_match_scipy(sequence):
    rng = np.random.default_rng(7)
    for _ in range(20):
        angles = rng.uniform(-math.pi, math.pi, 3)
        frames = euler_frames(sequence, angles)
        axes = SCIPY_AXES[sequence]
        expected = Rotation.from_euler(axes, angles).as_matrix().T
        np.testing.assert_allclose(frames.matrix, expected, atol=1e-12)
        np.testing.assert_allclose(frames.frames[3], expected, atol=1e-12)
        for k in (1, 2):
            partial = Rotation.from_euler(axes[:k], angles[:k]).as_matrix().T
            np.testing.assert_allclose(frames.frames[k], partial, atol=1e-12)
        np.testing.assert_allclose(frames.frames[0], np.eye(3))


@pytest.mark.parametrize("sequence", list(SCIPY_AXES))
def test_each_turn_is_about_an_axis_of_the_previous_frame(sequence):
    axes = [int(a) for a in sequence.split("-")]
    frames = euler_frames(sequence, [0.4, -1.1, 2.3]).frames
    for k, axis in enumerate(axes):
        np.testing.assert_allclose(frames[k + 1][axis - 1], frames[k][axis - 1], atol=1e-12)
    for f in frames:
        np.testing.assert_allclose(f @ f.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(f) == pytest.approx(1.0)


def test_hand_checked_matrix():
    # 3-1-3 with only theta = 90 deg: body 2-axis = inertial 3-axis, body 3-axis = inertial -2-axis.
    m = euler_frames("3-1-3", [0.0, math.pi / 2, 0.0]).matrix
    np.testing.assert_allclose(m, [[1, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-15)


@pytest.mark.parametrize(("sequence", "theta", "locked", "near"), [
    ("3-1-3", 0.0, True, True), ("3-1-3", math.pi, True, True), ("3-1-3", -math.pi, True, True),
    ("3-1-3", math.radians(3), False, True), ("3-1-3", math.radians(40), False, False),
    ("3-2-1", math.pi / 2, True, True), ("3-2-1", -math.pi / 2, True, True),
    ("3-2-1", math.radians(87), False, True), ("3-2-1", 0.0, False, False),
])
def test_gimbal_lock_flags_and_messages(sequence, theta, locked, near):
    frames = euler_frames(sequence, [0.3, theta, 0.5])
    assert frames.locked is locked and frames.near_lock is near
    if locked:
        assert frames.message.startswith("Gimbal lock")
    elif near:
        assert frames.message.startswith("Near gimbal lock")
    else:
        assert frames.message == ""


@pytest.mark.parametrize(("sequence", "theta", "sign"), [
    ("3-1-3", 0.0, +1), ("3-1-3", math.pi, -1), ("3-2-1", math.pi / 2, -1), ("3-2-1", -math.pi / 2, +1),
])
def test_at_lock_only_the_combination_named_in_the_message_matters(sequence, theta, sign):
    # The message says only first + sign * third matters: shift first by d and third by -sign * d.
    frames = euler_frames(sequence, [0.3, theta, 0.5])
    assert ("+" if sign > 0 else "-") in frames.message.split("only ")[1].split(" matters")[0]
    d = 0.9
    moved = euler_frames(sequence, [0.3 + d, theta, 0.5 - sign * d]).matrix
    np.testing.assert_allclose(frames.matrix, moved, atol=1e-12)
    # Away from lock the same change of angles does change the attitude.
    c = euler_frames(sequence, [0.3, theta + 0.4, 0.5]).matrix
    e = euler_frames(sequence, [0.3 + d, theta + 0.4, 0.5 - sign * d]).matrix
    assert np.max(np.abs(c - e)) > 0.1


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="sequence"):
        euler_frames("1-2-3", [0, 0, 0])
    with pytest.raises(ValueError, match="three"):
        euler_frames("3-1-3", [0, 0])
    with pytest.raises(ValueError, match="theta"):
        euler_frames("3-1-3", [0, math.inf, 0])


def test_view_relabels_and_warns():
    from dyncourse.widgets import euler_angle_explorer

    w = euler_angle_explorer(sequence="3-1-3", angles_deg=(30, 0, 20))
    assert "precession" in w.sliders[0].description
    assert w.message.text.startswith("Gimbal lock")
    lines = list(w.ax.lines)
    w.sequence.value = "3-2-1"
    assert "yaw" in w.sliders[0].description and "roll" in w.sliders[2].description
    assert w.message.text == ""
    for slider in w.sliders:
        slider.value = slider.max
    w.intermediate.value = False
    w.update()
    np.testing.assert_allclose(w.frames.matrix, euler_frames("3-2-1", [math.pi] * 3).matrix)
    assert "b1" in w.matrix.value and list(w.ax.lines) == lines
