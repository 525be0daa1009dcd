"""Wrong answers to principal moments and Euler's equations (chapter 05-euler-equations)."""

from __future__ import annotations

import numpy as np

from ..misconception import misconception


@misconception("principal_moments", "moments sorted in descending order (they must ascend, with the axes "
               "in the same order)")
def principal_moments_descending(I):
    moments, axes = np.linalg.eigh(np.asarray(I, dtype=float))
    axes = axes[:, ::-1].copy()
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return moments[::-1], axes


@misconception("principal_moments", "the principal axes returned as rows: each axis is a column, "
               "axes[:, k] belongs to moments[k]")
def principal_moments_axes_as_rows(I):
    moments, axes = np.linalg.eigh(np.asarray(I, dtype=float))
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return moments, axes.T


@misconception("euler_rhs", "the cyclic order is broken: I1 w1' = (I3 - I2) w2 w3 and likewise, the sign "
               "of every gyroscopic term flipped")
def euler_rhs_sign_flipped(t, w, p):
    w1, w2, w3 = w
    I1, I2, I3 = p["I1"], p["I2"], p["I3"]
    return [(I3 - I2) * w2 * w3 / I1, (I1 - I3) * w3 * w1 / I2, (I2 - I1) * w1 * w2 / I3]


@misconception("euler_rhs", "not divided by the moment of inertia: w1' = (I2 - I3) w2 w3 gives I1 w1', "
               "not w1'")
def euler_rhs_not_divided(t, w, p):
    w1, w2, w3 = w
    I1, I2, I3 = p["I1"], p["I2"], p["I3"]
    return [(I2 - I3) * w2 * w3, (I3 - I1) * w3 * w1, (I1 - I2) * w1 * w2]
