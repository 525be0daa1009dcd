"""Cylindrical, spherical and path (intrinsic) coordinates: unit vectors, velocity and acceleration.

Conventions (chapter 01, the guide's sections 1.1-1.3)::

        z                      cylindrical (r, theta, z)       spherical (rho, phi, theta)
        |     . P              r      distance from the z axis   rho    distance from the origin
        |phi /:                theta  azimuth from +x            phi    polar angle from +z
        |   / :                z      height                     theta  azimuth from +x (as cylindrical)
        |  /rho                e_r, e_theta, e_z                 e_rho, e_phi, e_theta
        | /   : z
        |/    :
        O-----:-------- y      Both triads are right-handed: e_r x e_theta = e_z and
       / \\ theta :              e_rho x e_phi = e_theta.
      /   \\......
     x      r

Polar coordinates are the cylindrical ones restricted to a plane z = const.  Spherical coordinates are a
different system: ``rho`` is measured from the origin, ``r`` from the axis (``r = rho sin(phi)``).

Every component list is in the order of the triad named in the function's docstring.  Angles in radians.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse.validation import require_finite, require_nonnegative

__all__ = [
    "cylindrical_acceleration",
    "cylindrical_unit_vectors",
    "cylindrical_velocity",
    "intrinsic_acceleration",
    "radius_of_curvature",
    "spherical_acceleration",
    "spherical_to_cartesian",
    "spherical_unit_vectors",
    "spherical_velocity",
]


def cylindrical_unit_vectors(theta):
    """The cylindrical triad at azimuth ``theta`` in Cartesian components.

    Parameters
    ----------
    theta : float
        Azimuth from +x, rad.

    Returns
    -------
    ndarray, shape (3, 3)
        Rows ``e_r``, ``e_theta``, ``e_z``.
    """
    th = require_finite("theta", theta)
    c, s = math.cos(th), math.sin(th)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def spherical_unit_vectors(phi, theta):
    """The spherical triad at polar angle ``phi`` and azimuth ``theta`` in Cartesian components.

    Parameters
    ----------
    phi : float
        Polar angle from +z, rad.
    theta : float
        Azimuth from +x, rad.

    Returns
    -------
    ndarray, shape (3, 3)
        Rows ``e_rho``, ``e_phi``, ``e_theta``.
    """
    ph = require_finite("phi", phi)
    th = require_finite("theta", theta)
    sp, cp, st, ct = math.sin(ph), math.cos(ph), math.sin(th), math.cos(th)
    return np.array([[sp * ct, sp * st, cp], [cp * ct, cp * st, -sp], [-st, ct, 0.0]])


def spherical_to_cartesian(rho, phi, theta):
    """Cartesian position of the point (rho, phi, theta), with ``phi`` the polar angle from +z.

    MATLAB's ``sph2cart(az, el, r)`` measures the elevation ``el`` from the xy-plane instead, so
    ``sph2cart(theta, pi/2 - phi, rho)`` gives the same point; passing the polar angle as the
    elevation does not.

    Parameters
    ----------
    rho : float or array_like
        Distance from the origin, m (>= 0).
    phi, theta : float or array_like
        Polar angle from +z and azimuth from +x, rad.

    Returns
    -------
    ndarray, shape (3,) or (3, N)
        ``[x, y, z]``.
    """
    rho, phi, theta = (np.asarray(a, dtype=float) for a in (rho, phi, theta))
    if np.any(rho < 0) or not np.all(np.isfinite(rho)):
        raise ValueError(f"rho must be finite and non-negative, got {rho}")
    if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(theta))):
        raise ValueError("phi and theta must be finite")
    return np.array([rho * np.sin(phi) * np.cos(theta), rho * np.sin(phi) * np.sin(theta), rho * np.cos(phi)])


def cylindrical_velocity(r, rdot, thetadot, zdot):
    """Velocity components ``[v_r, v_theta, v_z] = [rdot, r thetadot, zdot]``.

    ``zdot`` stays: it is the unit vector ``e_z`` whose derivative vanishes (it never turns), not the
    vertical rate.

    Parameters
    ----------
    r : float
        Distance from the z axis, m (>= 0).
    rdot, thetadot, zdot : float
        Rates of r (m/s), theta (rad/s) and z (m/s).

    Returns
    -------
    ndarray, shape (3,)
    """
    r = require_nonnegative("r", r)
    rdot, thetadot, zdot = (require_finite(n, v) for n, v in
                            (("rdot", rdot), ("thetadot", thetadot), ("zdot", zdot)))
    return np.array([rdot, r * thetadot, zdot])


def cylindrical_acceleration(r, rdot, rddot, thetadot, thetaddot, zddot):
    """Acceleration in cylindrical components ``[a_r, a_theta, a_z]``.

    ``a_r = rddot - r thetadot^2`` (the centripetal part points toward the axis),
    ``a_theta = r thetaddot + 2 rdot thetadot`` (the second term is the Coriolis part),
    ``a_z = zddot``.

    Parameters
    ----------
    r : float
        Distance from the z axis, m (>= 0).
    rdot, rddot : float
        First and second time derivatives of r, m/s and m/s^2.
    thetadot, thetaddot : float
        First and second time derivatives of the azimuth, rad/s and rad/s^2.
    zddot : float
        Second time derivative of the height, m/s^2.

    Returns
    -------
    ndarray, shape (3,)
    """
    r = require_nonnegative("r", r)
    rdot, rddot, thetadot, thetaddot, zddot = (
        require_finite(n, v) for n, v in (("rdot", rdot), ("rddot", rddot), ("thetadot", thetadot),
                                          ("thetaddot", thetaddot), ("zddot", zddot)))
    return np.array([rddot - r * thetadot**2, r * thetaddot + 2.0 * rdot * thetadot, zddot])


def spherical_velocity(rho, rhodot, phi, phidot, thetadot):
    """Velocity components ``[v_rho, v_phi, v_theta] = [rhodot, rho phidot, rho thetadot sin(phi)]``.

    Parameters
    ----------
    rho : float
        Distance from the origin, m (>= 0).
    rhodot : float
        Rate of rho, m/s.
    phi : float
        Polar angle from +z, rad.
    phidot, thetadot : float
        Rates of the polar angle and the azimuth, rad/s.

    Returns
    -------
    ndarray, shape (3,)
    """
    rho = require_nonnegative("rho", rho)
    rhodot, phi, phidot, thetadot = (
        require_finite(n, v) for n, v in (("rhodot", rhodot), ("phi", phi), ("phidot", phidot),
                                          ("thetadot", thetadot)))
    return np.array([rhodot, rho * phidot, rho * thetadot * math.sin(phi)])


def spherical_acceleration(rho, rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot):
    """Acceleration in spherical components ``[a_rho, a_phi, a_theta]`` (phi polar from +z).

    ::

        a_rho   = rhoddot - rho phidot^2 - rho thetadot^2 sin^2(phi)
        a_phi   = rho phiddot + 2 rhodot phidot - rho thetadot^2 sin(phi) cos(phi)
        a_theta = rho thetaddot sin(phi) + 2 rhodot thetadot sin(phi) + 2 rho phidot thetadot cos(phi)

    Parameters
    ----------
    rho : float
        Distance from the origin, m (>= 0).
    rhodot, rhoddot : float
        First and second derivatives of rho.
    phi : float
        Polar angle from +z, rad.
    phidot, phiddot : float
        First and second derivatives of phi.
    thetadot, thetaddot : float
        First and second derivatives of the azimuth theta.

    Returns
    -------
    ndarray, shape (3,)
    """
    rho = require_nonnegative("rho", rho)
    rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot = (
        require_finite(n, v) for n, v in (("rhodot", rhodot), ("rhoddot", rhoddot), ("phi", phi),
                                          ("phidot", phidot), ("phiddot", phiddot),
                                          ("thetadot", thetadot), ("thetaddot", thetaddot)))
    s, c = math.sin(phi), math.cos(phi)
    return np.array([
        rhoddot - rho * phidot**2 - rho * thetadot**2 * s**2,
        rho * phiddot + 2.0 * rhodot * phidot - rho * thetadot**2 * s * c,
        rho * thetaddot * s + 2.0 * rhodot * thetadot * s + 2.0 * rho * phidot * thetadot * c,
    ])


def radius_of_curvature(dydx, d2ydx2):
    """Radius of curvature of a plane path ``y(x)``: ``(1 + y'^2)^(3/2) / |y''|``.

    The radius is returned positive whichever way the path bends: the sign of ``y''`` only says on
    which side the centre lies, and that side is where ``e_n`` points.  A straight stretch
    (``y'' = 0``) has an infinite radius, returned as ``inf``.

    Parameters
    ----------
    dydx, d2ydx2 : float or array_like
        ``y'(x)`` and ``y''(x)`` at the point(s).

    Returns
    -------
    float or ndarray
        Radius in the units of x and y.
    """
    yp = np.asarray(dydx, dtype=float)
    ypp = np.asarray(d2ydx2, dtype=float)
    for name, v in (("dydx", yp), ("d2ydx2", ypp)):
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{name} must be finite, got {v}")
    with np.errstate(divide="ignore"):
        out = (1.0 + yp**2) ** 1.5 / np.abs(ypp)
    return float(out) if out.ndim == 0 else out


def intrinsic_acceleration(sdot, sddot, rho):
    """Acceleration in path components ``[a_t, a_n] = [sddot, sdot^2 / rho]``.

    ``a_t`` is along the tangent ``e_t`` (the direction of motion for ``sdot > 0``); ``a_n`` is along the
    principal normal ``e_n``, which points to the centre of curvature, so ``a_n >= 0`` always.

    Parameters
    ----------
    sdot : float
        Speed along the path, m/s.
    sddot : float
        Rate of change of the speed, m/s^2.
    rho : float
        Radius of curvature, m (> 0; ``inf`` on a straight stretch, where ``a_n = 0``).

    Returns
    -------
    ndarray, shape (2,)
    """
    sdot = require_finite("sdot", sdot)
    sddot = require_finite("sddot", sddot)
    try:
        rho = float(rho)
    except (TypeError, ValueError):
        raise ValueError(f"rho must be a real number, got {rho!r}") from None
    if math.isnan(rho) or rho <= 0.0:
        raise ValueError(f"rho (radius of curvature) must be positive or inf, got {rho}")
    return np.array([sddot, sdot**2 / rho])
