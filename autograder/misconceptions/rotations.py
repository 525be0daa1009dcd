"""Wrong answers to the single-axis and Euler-angle rotation matrices (chapter 02-rotations)."""

from __future__ import annotations

import math

import numpy as np

from ..misconception import misconception


def _r1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _r2(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _r3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


@misconception("rot3", "the active matrix (it turns vectors by +angle) was given: a frame rotation is its "
               "transpose, [[c, s, 0], [-s, c, 0], [0, 0, 1]]")
def rot3_active(angle):
    return _r3(angle).T


@misconception("rot1", "the active matrix (it turns vectors by +angle) was given: a frame rotation is its "
               "transpose, [[1, 0, 0], [0, c, s], [0, -s, c]]")
def rot1_active(angle):
    return _r1(angle).T


@misconception("rot2", "the sines of rot2 copied from rot1/rot3: about y the cyclic order is z -> x, so the "
               "frame rotation is [[c, 0, -s], [0, 1, 0], [s, 0, c]]")
def rot2_pattern_of_rot1(angle):
    return _r2(angle).T


@misconception("R313", "the rotations multiplied in the order they happen, rot3(phi) @ rot1(theta) @ "
               "rot3(psi): the first turn must act first on the components, so it goes on the right")
def R313_reversed(phi, theta, psi):
    return _r3(phi) @ _r1(theta) @ _r3(psi)


@misconception("R313", "the transpose (body to inertial) was given instead of inertial to body")
def R313_transposed(phi, theta, psi):
    return (_r3(psi) @ _r1(theta) @ _r3(phi)).T


@misconception("R321", "the rotations multiplied in the order they happen, rot3(psi) @ rot2(theta) @ "
               "rot1(phi): the yaw acts first on the components, so it goes on the right")
def R321_reversed(psi, theta, phi):
    return _r3(psi) @ _r2(theta) @ _r1(phi)


@misconception("R321", "the transpose was given: the guide prints R321 itself under the label R321^-1, "
               "so transposing its matrix gives body to inertial", errata="rotations:1")
def R321_transposed(psi, theta, phi):
    return (_r1(phi) @ _r2(theta) @ _r3(psi)).T
