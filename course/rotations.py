"""Frame rotations and Euler-angle matrices (chapter 02-rotations; the guide's sections 2.1 and 2.2).

Convention used throughout the course: a *frame rotation* matrix ``C`` turns the components of a fixed
vector in the old frame into its components in the new frame, ``v_new = C @ v_old``.  The rows of ``C``
are the new unit vectors written in old components.  Turning the frame by ``+a`` about an axis turns the
vector, as seen from the frame, by ``-a``: a frame rotation is the transpose of the "active" matrix that
turns vectors, which is what ``scipy.spatial.transform.Rotation.as_matrix`` returns.

::

      y  y'                   rot3(a): new axes x', y' turned by +a about z
      |  /                         x' = cos(a) x + sin(a) y
      | /    x'                    y' = -sin(a) x + cos(a) y
      |/ a .                        z' = z
      +-------- x

Euler angles chain three such turns about axes of the frame being turned (body-fixed, "intrinsic"):

* 3-1-3 ``(phi, theta, psi)``: precession about z, nutation about the new x, spin about the newest z;
  ``R313 = rot3(psi) @ rot1(theta) @ rot3(phi)`` takes inertial components to body components.
* 3-2-1 ``(psi, theta, phi)``: yaw about z, pitch about the new y, roll about the newest x;
  ``R321 = rot1(phi) @ rot2(theta) @ rot3(psi)``.

The inverse of every one of these matrices is its transpose (they are orthogonal with determinant +1).
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse.validation import require_finite

__all__ = ["R313", "R321", "rot1", "rot2", "rot3"]


def _cs(name: str, angle) -> tuple[float, float]:
    a = require_finite(name, angle)
    return math.cos(a), math.sin(a)


def rot1(angle):
    """Frame rotation by ``angle`` about axis 1 (x).

    Parameters
    ----------
    angle : float
        Rotation angle [rad], positive by the right-hand rule about x.

    Returns
    -------
    ndarray, shape (3, 3)
        ``[[1, 0, 0], [0, c, s], [0, -s, c]]``: new components = matrix @ old components.
    """
    c, s = _cs("angle", angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def rot2(angle):
    """Frame rotation by ``angle`` about axis 2 (y).

    Parameters
    ----------
    angle : float
        Rotation angle [rad], positive by the right-hand rule about y.

    Returns
    -------
    ndarray, shape (3, 3)
        ``[[c, 0, -s], [0, 1, 0], [s, 0, c]]``.  The sines sit the other way round from ``rot1`` and
        ``rot3`` because the cyclic order is z -> x: turning about y carries z towards x.
    """
    c, s = _cs("angle", angle)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def rot3(angle):
    """Frame rotation by ``angle`` about axis 3 (z).

    Parameters
    ----------
    angle : float
        Rotation angle [rad], positive by the right-hand rule about z.

    Returns
    -------
    ndarray, shape (3, 3)
        ``[[c, s, 0], [-s, c, 0], [0, 0, 1]]``.
    """
    c, s = _cs("angle", angle)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def R313(phi, theta, psi):
    """3-1-3 Euler-angle matrix, inertial components to body components.

    Parameters
    ----------
    phi, theta, psi : float
        Precession (about the inertial z), nutation (about the once-turned x) and spin (about the body
        z) angles [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        ``rot3(psi) @ rot1(theta) @ rot3(phi)``; its rows are the body axes in inertial components.
    """
    return rot3(psi) @ rot1(theta) @ rot3(phi)


def R321(psi, theta, phi):
    """3-2-1 (yaw, pitch, roll) Euler-angle matrix, inertial components to body components.

    Parameters
    ----------
    psi, theta, phi : float
        Yaw (about the inertial z), pitch (about the once-turned y) and roll (about the body x) [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        ``rot1(phi) @ rot2(theta) @ rot3(psi)``.
    """
    return rot1(phi) @ rot2(theta) @ rot3(psi)
