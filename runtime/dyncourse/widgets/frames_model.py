"""The frame explorer's model: a particle on a path, its velocity and acceleration in three bases.

A path is a curve ``r(u)`` in space with closed-form derivatives.  The particle sits at the point
a distance ``s`` along it, moving at speed ``sdot`` and speeding up at ``sddot``; from those the
Cartesian velocity and acceleration follow by the chain rule.  The model then expresses them in the
cylindrical (e_r, e_theta, e_z), spherical (e_rho, e_phi, e_theta; phi the polar angle from +z) and
intrinsic (e_t, e_n, e_b) bases.

Every component is a projection: the Cartesian acceleration, known exactly from the path, dotted with
each unit vector (``a_i = a . e_i``).  The chapter's exercises ask for the same components from the
coordinate rates (``rddot - r thetadot^2`` and the like); this module never uses those component
formulas, so it holds no answer to them, and the tests check that both routes agree.  The radius of
curvature likewise comes from the space curve itself, ``|r' x r''| / |r'|^3``, not from a plane-path
formula in ``y(x)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from dyncourse.validation import require_finite

__all__ = ["BASES", "PATHS", "FrameSnapshot", "Path", "frame_snapshot"]


@dataclass(frozen=True)
class Path:
    """A space curve with its first two derivatives, and a table for arc length.

    Attributes
    ----------
    name : str
        Key in :data:`PATHS`.
    description : str
        One line for the explorer.
    curve : callable
        ``curve(u) -> (r, dr/du, d2r/du2)``, each an array of shape (3,) in metres.
    u_range : (float, float)
        Parameter interval drawn by the explorer.
    """

    name: str
    description: str
    curve: Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]
    u_range: tuple[float, float]

    def points(self, n: int = 400) -> np.ndarray:
        """``n`` points along the path, shape (n, 3)."""
        return np.array([self.curve(u)[0] for u in np.linspace(*self.u_range, n)])

    @cached_property
    def _arc_table(self) -> tuple[np.ndarray, np.ndarray]:
        u = np.linspace(*self.u_range, 2001)
        speed = np.array([np.linalg.norm(self.curve(ui)[1]) for ui in u])
        s = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(u))])
        return u, s

    @property
    def length(self) -> float:
        """Arc length of the drawn path (m)."""
        return float(self._arc_table[1][-1])

    def u_at(self, s: float) -> float:
        """The curve parameter at arc length ``s`` from the start, clipped to the path."""
        u, table = self._arc_table
        return float(np.interp(s, table, u))


def _circle(u, R=1.0):
    c, s = np.cos(u), np.sin(u)
    return np.array([R * c, R * s, 0.0]), np.array([-R * s, R * c, 0.0]), np.array([-R * c, -R * s, 0.0])


def _spiral(u, a=0.3, b=0.12):
    # Archimedean spiral rho = a + b u in the x-y plane; a > 0 keeps it off the origin, where the
    # polar unit vectors are undefined.
    c, s = np.cos(u), np.sin(u)
    rho = a + b * u
    return (np.array([rho * c, rho * s, 0.0]),
            np.array([b * c - rho * s, b * s + rho * c, 0.0]),
            np.array([-2 * b * s - rho * c, 2 * b * c - rho * s, 0.0]))


def _helix(u, R=1.0, pitch=0.15):
    c, s = np.cos(u), np.sin(u)
    return (np.array([R * c, R * s, pitch * u]), np.array([-R * s, R * c, pitch]),
            np.array([-R * c, -R * s, 0.0]))


def _parabola(u, offset=0.5, top=1.0):
    # z = top - x^2/2 in the vertical plane y = offset: a projectile-like arc that never passes
    # through the z-axis (where the cylindrical and spherical bases are undefined).
    return np.array([u, offset, top - 0.5 * u * u]), np.array([1.0, 0.0, -u]), np.array([0.0, 0.0, -1.0])


PATHS: dict[str, Path] = {
    "circle": Path("circle", "circle of radius 1 m in the x-y plane", _circle, (0.0, 2 * np.pi)),
    "spiral": Path("spiral", "Archimedean spiral r = 0.3 m + (0.12 m) theta in the x-y plane",
                   _spiral, (0.0, 4 * np.pi)),
    "helix": Path("helix", "helix of radius 1 m rising 0.15 m per radian", _helix, (0.0, 4 * np.pi)),
    "parabola": Path("parabola", "parabola z = 1 m - x^2/(2 m) in the plane y = 0.5 m",
                     _parabola, (-2.0, 2.0)),
}
"""The paths the explorer offers, by name."""

BASES = {
    "cylindrical": ("e_r", "e_theta", "e_z"),
    "spherical": ("e_rho", "e_phi", "e_theta"),
    "intrinsic": ("e_t", "e_n", "e_b"),
}
"""Each basis and the names of its unit vectors, in the order of the components."""


@dataclass(frozen=True)
class FrameSnapshot:
    """The particle at one point of its path, resolved in every basis.

    Attributes
    ----------
    path : str
        Name of the path.
    s, sdot, sddot : float
        Arc length (m), speed (m/s) and rate of change of speed (m/s^2).
    position, velocity, acceleration : ndarray, shape (3,)
        Cartesian (inertial) components (m, m/s, m/s^2).
    unit_vectors : dict
        Basis name -> array (3, 3) whose rows are that basis's unit vectors in Cartesian components.
    velocity_components, acceleration_components : dict
        Basis name -> array (3,) of components along those unit vectors.
    coordinates : dict
        The cylindrical and spherical coordinates of the particle and their first and second time
        derivatives, by name (``r``, ``theta``, ``z``, ``rdot``, ... ``phiddot``).
    radius_of_curvature : float
        Of the path at this point (m).
    message : str
        A note when some quantity needs explaining (e.g. the particle is at rest), else ``""``.
    """

    path: str
    s: float
    sdot: float
    sddot: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    unit_vectors: dict[str, np.ndarray]
    velocity_components: dict[str, np.ndarray]
    acceleration_components: dict[str, np.ndarray]
    coordinates: dict[str, float]
    radius_of_curvature: float
    message: str


def _unit(v):
    return v / np.linalg.norm(v)


def frame_snapshot(path: str = "helix", s: float = 0.0, sdot: float = 1.0,
                   sddot: float = 0.0) -> FrameSnapshot:
    """Resolve the particle's motion at arc length ``s`` along ``path`` in the three bases.

    Parameters
    ----------
    path : str
        One of :data:`PATHS`.
    s : float
        Distance along the path from its start (m); clipped to the drawn length.
    sdot : float
        Speed along the path (m/s); negative means moving back towards the start.
    sddot : float
        Rate of change of ``sdot`` (m/s^2).

    Returns
    -------
    FrameSnapshot
    """
    if path not in PATHS:
        raise ValueError(f"path must be one of {sorted(PATHS)}, got {path!r}")
    s, sdot, sddot = (require_finite(n, v) for n, v in (("s", s), ("sdot", sdot), ("sddot", sddot)))
    curve = PATHS[path]
    s = float(np.clip(s, 0.0, curve.length))
    u = curve.u_at(s)
    r, r1, r2 = curve.curve(u)

    # Chain rule from the curve parameter u to time: sdot = |r'| udot.
    n1 = np.linalg.norm(r1)
    udot = sdot / n1
    uddot = (sddot - np.dot(r1, r2) / n1 * udot**2) / n1
    v = r1 * udot
    a = r2 * udot**2 + r1 * uddot
    x, y, z = r
    vx, vy, vz = v
    ax, ay, az = a

    # Cylindrical coordinates and their rates (derived by differentiating r = sqrt(x^2+y^2),
    # theta = atan2(y, x)).
    rc = np.hypot(x, y)
    theta = np.arctan2(y, x)
    rdot = (x * vx + y * vy) / rc
    thetadot = (x * vy - y * vx) / rc**2
    rddot = (vx**2 + vy**2 + x * ax + y * ay) / rc - rdot**2 / rc
    thetaddot = (x * ay - y * ax) / rc**2 - 2.0 * rdot * thetadot / rc

    # Spherical: rho = |r|, phi = atan2(rc, z) from +z, same azimuth theta.
    rho = np.linalg.norm(r)
    phi = np.arctan2(rc, z)
    rhodot = np.dot(r, v) / rho
    rhoddot = (np.dot(v, v) + np.dot(r, a)) / rho - rhodot**2 / rho
    phidot = (z * rdot - rc * vz) / rho**2
    phiddot = (z * rddot - rc * az) / rho**2 - 2.0 * rhodot * phidot / rho

    # Intrinsic basis from the geometry of the curve, so it exists even when the particle is at rest.
    e_t = _unit(r1)
    bend = r2 - np.dot(r2, e_t) * e_t
    kappa = np.linalg.norm(np.cross(r1, r2)) / n1**3
    e_n = _unit(bend)
    e_b = np.cross(e_t, e_n)
    radius = 1.0 / kappa

    ct, st, cp, sp = np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi)
    unit_vectors = {
        "cylindrical": np.array([[ct, st, 0.0], [-st, ct, 0.0], [0.0, 0.0, 1.0]]),
        "spherical": np.array([[sp * ct, sp * st, cp], [cp * ct, cp * st, -sp], [-st, ct, 0.0]]),
        "intrinsic": np.array([e_t, e_n, e_b]),
    }
    # Components along each unit vector are projections of the Cartesian vectors (rows are the unit vectors).
    velocity_components = {name: e @ v for name, e in unit_vectors.items()}
    velocity_components["intrinsic"] = np.array([sdot, 0.0, 0.0])  # v = sdot e_t exactly, by construction
    acceleration_components = {name: e @ a for name, e in unit_vectors.items()}
    coordinates = {
        "r": rc, "theta": theta, "z": z, "rdot": rdot, "thetadot": thetadot, "zdot": vz,
        "rddot": rddot, "thetaddot": thetaddot, "zddot": az,
        "rho": rho, "phi": phi, "rhodot": rhodot, "phidot": phidot, "rhoddot": rhoddot, "phiddot": phiddot,
    }
    message = ""
    if sdot == 0.0:
        message = ("The particle is momentarily at rest: the velocity is zero and only the rate of change of "
                   "speed accelerates it; e_t still points along the path.")
    return FrameSnapshot(
        path=path, s=s, sdot=sdot, sddot=sddot, position=r, velocity=v, acceleration=a,
        unit_vectors=unit_vectors, velocity_components=velocity_components,
        acceleration_components=acceleration_components, coordinates=coordinates,
        radius_of_curvature=radius, message=message,
    )
