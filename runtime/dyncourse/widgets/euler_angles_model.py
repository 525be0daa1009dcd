"""The Euler-angle explorer's model: the frames of a 3-1-3 or 3-2-1 sequence and the gimbal-lock test.

A sequence turns the inertial frame three times, each time about an axis of the frame as it stands
after the previous turns.  The model returns all four frames (inertial, after the first turn, after
the second, body) as matrices whose rows are the unit vectors in inertial components, so the view
only has to draw rows.

The matrices come from :class:`scipy.spatial.transform.Rotation`, not from single-axis matrices written
out by hand (those, and their products, are the chapter's exercises).  A body-fixed ("intrinsic")
sequence is scipy's upper-case axis string (3-1-3 is ``"ZXZ"``, 3-2-1 is ``"ZYX"``), and scipy's
matrices are *active*: they turn vectors.  The course's frame rotation, which takes inertial components
to body components, is the transpose, whose rows are the body axes in inertial components.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from dyncourse.validation import require_finite

__all__ = ["NEAR_LOCK", "SEQUENCES", "EulerFrames", "euler_frames"]

SEQUENCES = {
    "3-1-3": {"axes": (3, 1, 3), "names": ("phi", "theta", "psi"),
              "roles": ("precession", "nutation", "spin"), "scipy": "ZXZ"},
    "3-2-1": {"axes": (3, 2, 1), "names": ("psi", "theta", "phi"),
              "roles": ("yaw", "pitch", "roll"), "scipy": "ZYX"},
}
"""Each sequence's turning axes, angle names (in the order they are applied), their usual roles and
scipy's axis string for the same body-fixed sequence."""

NEAR_LOCK = math.sin(math.radians(5.0))
"""Below this ``|sin(theta)|`` (3-1-3) or ``|cos(theta)|`` (3-2-1) the explorer warns of nearby gimbal lock:
the Euler-angle rates there are more than about eleven times the body rates that cause them."""

EXACT_LOCK = 1e-9
"""``|sin(theta)|`` or ``|cos(theta)|`` below this counts as locked (slider steps land on 0 and 90 deg)."""


@dataclass(frozen=True)
class EulerFrames:
    """The frames of one Euler-angle sequence at given angles.

    Attributes
    ----------
    sequence : str
        ``"3-1-3"`` or ``"3-2-1"``.
    angles : tuple of float
        The three angles in the order they are applied (rad).
    frames : tuple of ndarray
        Four (3, 3) matrices: inertial, after turn 1, after turn 2, body.  Row ``i`` is unit vector
        ``i+1`` of that frame in inertial components.
    matrix : ndarray, shape (3, 3)
        Inertial components to body components (the body frame's matrix).
    lock_measure : float
        ``|sin(theta)|`` for 3-1-3, ``|cos(theta)|`` for 3-2-1: zero at gimbal lock.
    locked, near_lock : bool
        At gimbal lock (to rounding), or within about 5 degrees of it.
    message : str
        The gimbal-lock warning, or ``""``.
    """

    sequence: str
    angles: tuple[float, float, float]
    frames: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    matrix: np.ndarray
    lock_measure: float
    locked: bool
    near_lock: bool
    message: str

    @property
    def names(self) -> tuple[str, str, str]:
        """The angle names in the order applied."""
        return SEQUENCES[self.sequence]["names"]


def euler_frames(sequence: str, angles) -> EulerFrames:
    """Build the four frames of ``sequence`` turned through ``angles`` (rad, in the order applied).

    Parameters
    ----------
    sequence : {"3-1-3", "3-2-1"}
        3-1-3 takes ``(phi, theta, psi)``; 3-2-1 takes ``(psi, theta, phi)`` (yaw, pitch, roll).
    angles : sequence of 3 floats
        The angles in radians.

    Returns
    -------
    EulerFrames
    """
    if sequence not in SEQUENCES:
        raise ValueError(f"sequence must be one of {sorted(SEQUENCES)}, got {sequence!r}")
    if len(angles) != 3:
        raise ValueError(f"angles must hold three angles, got {len(angles)}")
    spec = SEQUENCES[sequence]
    a = tuple(require_finite(n, v) for n, v in zip(spec["names"], angles, strict=True))

    # The attitude after k turns is scipy's intrinsic rotation through the first k angles; each frame is
    # its transpose (rows: that frame's axes in inertial components).  One call builds all three.
    axes = spec["scipy"]
    turned = Rotation.from_euler(axes, [a[:1] + (0.0, 0.0), a[:2] + (0.0,), a])
    frames = [np.eye(3), *(m.T for m in turned.as_matrix())]
    matrix = frames[3]

    theta = a[1]
    if sequence == "3-1-3":
        lock = abs(math.sin(theta))
        first, third = "phi", "psi"
        aligned = "the body 3-axis lies along the inertial 3-axis" if math.cos(theta) > 0 else \
            "the body 3-axis points along the inertial -3 axis"
        combined = "phi + psi" if math.cos(theta) > 0 else "phi - psi"
    else:
        lock = abs(math.cos(theta))
        first, third = "psi (yaw)", "phi (roll)"
        aligned = "the roll axis (body 1) lies along the inertial 3-axis, the yaw axis"
        combined = "psi - phi" if math.sin(theta) > 0 else "psi + phi"
    locked = lock < EXACT_LOCK
    near = lock < NEAR_LOCK
    if locked:
        message = (f"Gimbal lock: {aligned}, so {first} and {third} turn about the same line and only "
                   f"{combined} matters; the Euler-angle rates are undefined here.")
    elif near:
        message = (f"Near gimbal lock ({'|sin' if sequence == '3-1-3' else '|cos'}(theta)| = {lock:.3f}): "
                   f"the angle rates are up to {1 / lock:.0f} times the body rates that cause them.")
    else:
        message = ""
    return EulerFrames(sequence=sequence, angles=a, frames=tuple(frames), matrix=matrix,
                       lock_measure=lock, locked=locked, near_lock=near, message=message)
