"""The rotating-frame explorer's model: absolute acceleration split into its parts, for two scenes.

* **Rotating table** (the guide's 6.3): a table turns about its centre at ``Omega`` (with angular
  acceleration ``alpha``); a mass runs round a concentric track of radius ``r`` at speed ``v``
  relative to the table (changing at ``vdot``), currently at angle ``beta`` on the track.
* **Bead on a spinning hoop**: a hoop of radius ``R`` driven at constant ``Omega`` about its vertical
  diameter; the bead at angle ``theta`` from the bottom, moving at ``thetadot`` along the hoop, its
  ``thetaddot`` from the course's :func:`~course.hoop.hoop_rhs`.

In both, the frame's origin is fixed, so the absolute acceleration is the sum of four parts::

    a = a_rel + 2 omega x v_rel + omega x (omega x r) + alpha x r
        relative   Coriolis        centripetal          Euler

which the model computes one by one and checks against the course's
:func:`~course.rotating_frames.absolute_acceleration`.  Vectors are in inertial components at the
instant shown, with the rotating frame's axes momentarily along the inertial ones: for the table,
x and y in its plane and z up; for the hoop, x horizontal in the hoop's plane, y normal to it, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from course.hoop import hoop_equilibria, hoop_jacobi, hoop_rhs
from course.rotating_frames import absolute_acceleration, absolute_velocity, rotating_table_reaction
from dyncourse.validation import require_finite, require_nonnegative, require_positive

__all__ = [
    "PART_NAMES",
    "AccelerationParts",
    "HoopSnapshot",
    "TableSnapshot",
    "critical_speed",
    "equilibrium_curve",
    "hoop_snapshot",
    "table_snapshot",
]

PART_NAMES = ("relative", "Coriolis", "centripetal", "Euler")
"""The parts of the absolute acceleration, in the order the explorer lists them."""


@dataclass(frozen=True)
class AccelerationParts:
    """The four parts of the absolute acceleration (m/s^2, inertial components) and their sum.

    Attributes
    ----------
    relative, coriolis, centripetal, euler : ndarray, shape (3,)
        ``a_rel``, ``2 omega x v_rel``, ``omega x (omega x r)`` and ``alpha x r``.
    total : ndarray, shape (3,)
        The absolute acceleration from :func:`course.rotating_frames.absolute_acceleration`.
    """

    relative: np.ndarray
    coriolis: np.ndarray
    centripetal: np.ndarray
    euler: np.ndarray
    total: np.ndarray

    def items(self) -> list[tuple[str, np.ndarray]]:
        """``(name, vector)`` for each part in :data:`PART_NAMES` order."""
        vectors = (self.relative, self.coriolis, self.centripetal, self.euler)
        return list(zip(PART_NAMES, vectors, strict=True))


def _parts(omega, alpha, r, v_rel, a_rel) -> AccelerationParts:
    omega, alpha, r, v_rel, a_rel = (np.asarray(x, dtype=float) for x in (omega, alpha, r, v_rel, a_rel))
    return AccelerationParts(
        relative=a_rel,
        coriolis=2.0 * np.cross(omega, v_rel),
        centripetal=np.cross(omega, np.cross(omega, r)),
        euler=np.cross(alpha, r),
        total=np.asarray(absolute_acceleration(np.zeros(3), omega, alpha, r, v_rel, a_rel), dtype=float),
    )


@dataclass(frozen=True)
class TableSnapshot:
    """The mass on the rotating table at one instant.

    Attributes
    ----------
    Omega, alpha, r, v, vdot, beta, m : float
        Inputs (rad/s, rad/s^2, m, m/s, m/s^2, rad, kg).
    position : ndarray, shape (3,)
        Position of the mass from the table's centre (m).
    e_r, e_theta : ndarray, shape (3,)
        Outward radial and counter-clockwise tangential unit vectors at the mass.
    velocity_rel, velocity : ndarray, shape (3,)
        Velocity relative to the table and absolute velocity (m/s).
    parts : AccelerationParts
        The absolute acceleration and its parts.
    components : dict
        Part name (and ``"total"``) -> ``(radial, tangential)`` components (m/s^2).
    reaction : ndarray, shape (3,)
        ``m a`` as ``[radial, tangential, vertical]`` (N): the horizontal force the track must supply.
    message : str
        A note on special cases, or ``""``.
    """

    Omega: float
    alpha: float
    r: float
    v: float
    vdot: float
    beta: float
    m: float
    position: np.ndarray
    e_r: np.ndarray
    e_theta: np.ndarray
    velocity_rel: np.ndarray
    velocity: np.ndarray
    parts: AccelerationParts
    components: dict[str, tuple[float, float]]
    reaction: np.ndarray
    message: str

    @property
    def course_reaction(self) -> np.ndarray | None:
        """The course's ``rotating_table_reaction`` where it applies (alpha = vdot = 0), else ``None``."""
        if self.alpha != 0.0 or self.vdot != 0.0:
            return None
        return np.asarray(rotating_table_reaction(self.m, self.r, self.Omega, self.v), dtype=float)


def table_snapshot(Omega: float = 1.0, r: float = 1.0, v: float = 0.5, beta: float = 0.0, *,
                   alpha: float = 0.0, vdot: float = 0.0, m: float = 1.0) -> TableSnapshot:
    """Split the acceleration of the mass on the rotating table into its parts.

    Parameters
    ----------
    Omega : float
        Angular velocity of the table (rad/s, counter-clockwise seen from above positive).
    r : float
        Radius of the track (m, > 0).
    v : float
        Speed of the mass along the track relative to the table (m/s, counter-clockwise positive).
    beta : float
        Angle of the mass on the track, from the inertial x axis at this instant (rad).
    alpha : float
        Angular acceleration of the table (rad/s^2).
    vdot : float
        Rate of change of the relative speed (m/s^2).
    m : float
        Mass (kg, > 0), for the track's reaction.

    Returns
    -------
    TableSnapshot
    """
    named = (("Omega", Omega), ("v", v), ("beta", beta), ("alpha", alpha), ("vdot", vdot))
    Omega, v, beta, alpha, vdot = (require_finite(n, x) for n, x in named)
    r = require_positive("r", r)
    m = require_positive("m", m)
    e_r = np.array([math.cos(beta), math.sin(beta), 0.0])
    e_t = np.array([-math.sin(beta), math.cos(beta), 0.0])
    position = r * e_r
    omega = np.array([0.0, 0.0, Omega])
    v_rel = v * e_t
    # Seen from the table the mass goes round a circle: tangential vdot, and v^2/r toward the centre.
    a_rel = vdot * e_t - (v * v / r) * e_r
    parts = _parts(omega, [0.0, 0.0, alpha], position, v_rel, a_rel)
    velocity = np.asarray(absolute_velocity(np.zeros(3), omega, position, v_rel), dtype=float)
    components = {name: (float(vec @ e_r), float(vec @ e_t)) for name, vec in parts.items()}
    components["total"] = (float(parts.total @ e_r), float(parts.total @ e_t))
    reaction = m * np.array([components["total"][0], components["total"][1], 0.0])
    message = ""
    if abs(Omega * r + v) <= 1e-12 * max(abs(Omega * r), abs(v), 1.0):
        message = ("The mass runs backwards exactly as fast as the table turns: it is at rest in the "
                   "inertial frame, and the Coriolis part cancels the other two.")
    return TableSnapshot(Omega=Omega, alpha=alpha, r=r, v=v, vdot=vdot, beta=beta, m=m, position=position,
                         e_r=e_r, e_theta=e_t, velocity_rel=v_rel, velocity=velocity, parts=parts,
                         components=components, reaction=reaction, message=message)


def critical_speed(g: float, R: float) -> float:
    """Spin rate ``sqrt(g/R)`` (rad/s) above which the bead leaves the bottom of the hoop."""
    return math.sqrt(require_nonnegative("g", g) / require_positive("R", R))


def equilibrium_curve(g: float, R: float, Omega_max: float, n: int = 300) -> tuple[np.ndarray, np.ndarray]:
    """The off-axis equilibrium ``theta_eq = arccos(g / (R Omega^2))`` (rad) for Omega in ``[0, Omega_max]``.

    Returns the spin rates (``n`` evenly spaced, plus extra points just above the critical speed)
    and the angles.

    Below the critical speed there is no such equilibrium and ``theta_eq`` is ``nan`` there (so a
    plotted line simply stops).  The curve starts at 0 at the critical speed and tends to 90 degrees.
    """
    Omega_max = require_positive("Omega_max", Omega_max)
    g_R = require_nonnegative("g", g) / require_positive("R", R)
    # The branch rises like a square root from the critical speed: sample it densely there, and at
    # the critical speed itself, where it starts from zero.
    crit = math.sqrt(g_R)
    near = crit * (1.0 + np.geomspace(1e-6, 1.0, 60))
    Omega = np.union1d(np.linspace(0.0, Omega_max, n), np.append(near[near <= Omega_max], crit))
    Omega = Omega[Omega <= Omega_max]
    with np.errstate(divide="ignore"):
        c = g_R / Omega**2
    theta = np.where(c <= 1.0 + 1e-12, np.arccos(np.clip(c, -1.0, 1.0)), np.nan)  # rounding at crit
    return Omega, theta


@dataclass(frozen=True)
class HoopSnapshot:
    """The bead on the spinning hoop at one instant.

    Attributes
    ----------
    Omega, R, g, theta, thetadot : float
        Inputs (rad/s, m, m/s^2, rad, rad/s).
    thetaddot : float
        From :func:`course.hoop.hoop_rhs` (rad/s^2).
    position : ndarray, shape (3,)
        Bead from the hoop's centre (m): ``R [sin(theta), 0, -cos(theta)]``.
    tangent : ndarray, shape (3,)
        Unit tangent of the hoop at the bead, in the direction of increasing theta.
    velocity_rel, velocity : ndarray, shape (3,)
        Velocity along the hoop and absolute velocity (m/s).
    parts : AccelerationParts
        The absolute acceleration and its parts (the Euler part is zero: Omega is constant).
    hoop_force : ndarray, shape (3,)
        Force per unit mass the hoop exerts on the bead, ``a - g`` (N/kg); normal to the hoop.
    jacobi : float
        The Jacobi integral per unit mass at this state (J/kg).
    equilibria : list of (float, bool)
        From :func:`course.hoop.hoop_equilibria`: angles in [0, pi] and whether each is stable.
    critical : float
        The critical spin rate ``sqrt(g/R)`` (rad/s).
    message : str
        Which equilibria exist at this spin rate.
    """

    Omega: float
    R: float
    g: float
    theta: float
    thetadot: float
    thetaddot: float
    position: np.ndarray
    tangent: np.ndarray
    velocity_rel: np.ndarray
    velocity: np.ndarray
    parts: AccelerationParts
    hoop_force: np.ndarray
    jacobi: float
    equilibria: list[tuple[float, bool]]
    critical: float
    message: str


def hoop_snapshot(Omega: float = 6.0, theta: float = math.radians(60.0), thetadot: float = 0.0, *,
                  R: float = 0.5, g: float = 9.81) -> HoopSnapshot:
    """Split the bead's absolute acceleration into its parts.

    Parameters
    ----------
    Omega : float
        Spin rate of the hoop (rad/s, constant).
    theta : float
        Bead angle from the bottom of the hoop (rad).
    thetadot : float
        Rate of theta (rad/s).
    R : float
        Hoop radius (m, > 0).
    g : float
        Gravity (m/s^2, >= 0).

    Returns
    -------
    HoopSnapshot
    """
    Omega, theta, thetadot = (require_finite(n, x) for n, x in
                              (("Omega", Omega), ("theta", theta), ("thetadot", thetadot)))
    R = require_positive("R", R)
    g = require_nonnegative("g", g)
    p = {"g": g, "R": R, "Omega": Omega}
    thetaddot = float(hoop_rhs(0.0, [theta, thetadot], p)[1])
    s, c = math.sin(theta), math.cos(theta)
    position = R * np.array([s, 0.0, -c])
    tangent = np.array([c, 0.0, s])
    inward = np.array([-s, 0.0, c])  # from the bead toward the hoop's centre
    omega = np.array([0.0, 0.0, Omega])
    v_rel = R * thetadot * tangent
    a_rel = R * thetaddot * tangent + R * thetadot**2 * inward
    parts = _parts(omega, np.zeros(3), position, v_rel, a_rel)
    velocity = np.asarray(absolute_velocity(np.zeros(3), omega, position, v_rel), dtype=float)
    hoop_force = parts.total - np.array([0.0, 0.0, -g])
    equilibria = hoop_equilibria(p)
    crit = critical_speed(g, R)
    if abs(Omega) > crit:
        off = math.degrees(math.acos(g / (R * Omega * Omega)))
        message = (f"|Omega| is above the critical speed sqrt(g/R) = {crit:.3g} rad/s: the bottom is "
                   f"unstable and the bead settles at theta = +/-{off:.1f} deg, where "
                   "cos(theta) = g/(R Omega^2).")
    else:
        message = (f"|Omega| is at or below the critical speed sqrt(g/R) = {crit:.3g} rad/s: the only stable "
                   "equilibrium is the bottom of the hoop.")
    return HoopSnapshot(Omega=Omega, R=R, g=g, theta=theta, thetadot=thetadot, thetaddot=thetaddot,
                        position=position, tangent=tangent, velocity_rel=v_rel, velocity=velocity,
                        parts=parts,
                        hoop_force=hoop_force, jacobi=float(hoop_jacobi([theta, thetadot], p)),
                        equilibria=equilibria, critical=crit, message=message)
