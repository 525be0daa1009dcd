"""The rotating-frame explorer's model: absolute acceleration split into its parts, for two scenes.

* **Rotating table** (the guide's 6.3): a table turns about its centre at ``Omega`` (with angular
  acceleration ``alpha``); a mass runs round a concentric track of radius ``r`` at speed ``v``
  relative to the table (changing at ``vdot``), currently at angle ``beta`` on the track.
* **Bead on a spinning hoop**: a hoop of radius ``R`` driven at constant ``Omega`` about its vertical
  diameter; the bead at angle ``theta`` from the bottom, moving at ``thetadot`` along the hoop.

Both scenes are worked out the same way, from the inertial position written as a product::

    r_I(t) = Q(t) p(t)

with ``Q(t)`` the rotation matrix of the turning frame (table or hoop, about the vertical z axis) and
``p(t)`` the point's path as seen in that frame.  With ``W`` and ``A`` the skew matrices of the angular
velocity and acceleration, ``Q' = W Q`` and ``Q'' = (A + W W) Q``, so the product rule gives::

    r_I'' = Q p''  +  2 Q' p'  +  W W Q p  +  A Q p
            relative   Coriolis   centripetal   Euler

term by term.  Vectors are in inertial components at the instant shown, when the frame's axes are along
the inertial ones (``Q = I``): for the table, x and y in its plane and z up; for the hoop, x horizontal in
the hoop's plane, y normal to it, z up.

The bead's angular acceleration is not taken from an equation of motion in theta: the acceleration above
is affine in ``thetaddot``, and since the hoop is frictionless, Newton's law projected on the hoop's
tangent, ``t . (a - g) = 0``, fixes it.  The equilibria come from ``cos(theta) = g / (R Omega^2)`` and the
Jacobi integral from the rotating-frame energy of the same vectors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dyncourse.systems import HOOP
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
        The absolute acceleration ``Q'' p + 2 Q' p' + Q p''`` of the product ``r_I = Q p``.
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


_E_Z = np.array([0.0, 0.0, 1.0])
_K = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # skew matrix of e_z: K x = e_z x x


@dataclass(frozen=True)
class _Spin:
    """A frame turning about z at the instant its axes are along the inertial ones.

    ``Q = Rz(psi)`` with ``psi = 0`` now, ``Q' = W Q`` and ``Q'' = (A + W W) Q``, where ``W = psidot K``
    and ``A = psiddot K`` are the skew matrices of the angular velocity and acceleration.
    """

    Q: np.ndarray
    W: np.ndarray
    A: np.ndarray

    @classmethod
    def about_z(cls, psidot: float, psiddot: float = 0.0) -> _Spin:
        psi = 0.0
        c, s = math.cos(psi), math.sin(psi)
        Q = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return cls(Q=Q, W=psidot * _K, A=psiddot * _K)

    @property
    def Qdot(self) -> np.ndarray:
        return self.W @ self.Q

    def velocity(self, p, dp) -> np.ndarray:
        """``d(Q p)/dt = Q' p + Q p'``."""
        return self.Qdot @ p + self.Q @ dp

    def acceleration(self, p, dp, ddp) -> AccelerationParts:
        """``d^2(Q p)/dt^2`` by the product rule, one term per part."""
        p, dp, ddp = (np.asarray(x, dtype=float) for x in (p, dp, ddp))
        Qddot_centripetal = self.W @ self.W @ self.Q
        Qddot_euler = self.A @ self.Q
        return AccelerationParts(
            relative=self.Q @ ddp,
            coriolis=2.0 * self.Qdot @ dp,
            centripetal=Qddot_centripetal @ p,
            euler=Qddot_euler @ p,
            total=(Qddot_centripetal + Qddot_euler) @ p + 2.0 * self.Qdot @ dp + self.Q @ ddp,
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
        Force of the track on the mass as ``[radial, tangential, vertical]`` (N): ``m a`` less the
        other forces (weight and the table's normal force, which cancel).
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
    message: str

    def _in_track_basis(self, force) -> np.ndarray:
        return np.array([self.e_r, self.e_theta, _E_Z]) @ force

    @property
    def reaction(self) -> np.ndarray:
        """Force of the track on the mass, ``[radial, tangential, vertical]`` (N)."""
        # Newton: m a = track force + weight + the table's normal force; the last two cancel.
        other_forces = np.zeros(3)
        return self._in_track_basis(self.m * self.parts.total - other_forces)

    @property
    def course_reaction(self) -> np.ndarray | None:
        """The guide's 6.3 force, where it applies (alpha = vdot = 0), else ``None``.

        With constant rates the mass turns rigidly about the centre at the inertial rate
        ``Omega + v / r``: its acceleration is ``W_I W_I r`` with ``W_I`` that rotation's skew matrix,
        an independent route to :attr:`reaction`.
        """
        if self.alpha != 0.0 or self.vdot != 0.0:
            return None
        W_inertial = (self.Omega + self.v / self.r) * _K
        return self._in_track_basis(self.m * (W_inertial @ W_inertial @ self.position))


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
    table = _Spin.about_z(Omega, alpha)
    # The path on the table, p(t) = r [cos b(t), sin b(t), 0] with b' = v / r and b'' = vdot / r, and its
    # derivatives now: tangential v; tangential vdot and v^2/r toward the centre.
    position = r * e_r
    v_rel = v * e_t
    a_rel = vdot * e_t - (v * v / r) * e_r
    parts = table.acceleration(position, v_rel, a_rel)
    velocity = table.velocity(position, v_rel)
    components = {name: (float(vec @ e_r), float(vec @ e_t)) for name, vec in parts.items()}
    components["total"] = (float(parts.total @ e_r), float(parts.total @ e_t))
    message = ""
    if abs(Omega * r + v) <= 1e-12 * max(abs(Omega * r), abs(v), 1.0):
        message = ("The mass runs backwards exactly as fast as the table turns: it is at rest in the "
                   "inertial frame, and the Coriolis part cancels the other two.")
    return TableSnapshot(Omega=Omega, alpha=alpha, r=r, v=v, vdot=vdot, beta=beta, m=m, position=position,
                         e_r=e_r, e_theta=e_t, velocity_rel=v_rel, velocity=velocity, parts=parts,
                         components=components, message=message)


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
        Angular acceleration along the hoop (rad/s^2), from Newton's law along the hoop's tangent.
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
        The Jacobi integral per unit mass at this state (J/kg): ``|v_rel|^2/2 - |omega x r|^2/2 - g . r``,
        conserved as the bead moves.
    equilibria : list of (float, bool)
        Angles in [0, pi] and whether each is stable: the bottom (stable while ``Omega^2 <= g/R``),
        the top (unstable) and, once ``Omega^2 > g/R``, ``arccos(g / (R Omega^2))`` (stable).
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


def hoop_snapshot(Omega: float = HOOP.parameter("Omega").default, theta: float = math.radians(60.0),
                  thetadot: float = 0.0, *, R: float = HOOP.parameter("R").default,
                  g: float = HOOP.parameter("g").default) -> HoopSnapshot:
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
    hoop = _Spin.about_z(Omega)
    gravity = np.array([0.0, 0.0, -g])
    s, c = math.sin(theta), math.cos(theta)
    # The bead's path on the hoop, p(t) = R [sin th(t), 0, -cos th(t)], and its derivatives now.
    position = R * np.array([s, 0.0, -c])
    tangent = np.array([c, 0.0, s])
    inward = np.array([-s, 0.0, c])  # from the bead toward the hoop's centre
    v_rel = R * thetadot * tangent
    # p'' = R thetaddot t + R thetadot^2 n: the acceleration is affine in thetaddot.  The hoop is
    # frictionless, so its force a - g has no part along its tangent Q t; that fixes thetaddot.
    known = hoop.acceleration(position, v_rel, R * thetadot**2 * inward).total
    t_inertial = hoop.Q @ tangent
    thetaddot = float(t_inertial @ (gravity - known) / (R * (t_inertial @ t_inertial)))
    a_rel = R * thetaddot * tangent + R * thetadot**2 * inward
    parts = hoop.acceleration(position, v_rel, a_rel)
    velocity = hoop.velocity(position, v_rel)
    hoop_force = parts.total - gravity
    # Energy in the hoop's frame: relative kinetic energy, centrifugal and gravitational potentials.
    transport = hoop.W @ position  # omega x r
    jacobi = float(0.5 * (v_rel @ v_rel) - 0.5 * (transport @ transport) - gravity @ position)
    # Equilibria: sin(theta) = 0 (bottom, top) or cos(theta) = g / (R Omega^2), which needs Omega^2 > g/R.
    g_R, w2 = g / R, Omega * Omega
    spun_out = w2 > g_R
    equilibria = [(0.0, not spun_out), (math.pi, False)]
    if spun_out:
        equilibria.append((math.acos(g_R / w2), True))
    crit = critical_speed(g, R)
    if spun_out:  # |Omega| above the critical speed
        off = math.degrees(math.acos(g / (R * Omega * Omega)))
        message = (f"|Omega| is above the critical speed sqrt(g/R) = {crit:.3g} rad/s: the bottom is "
                   f"unstable and the bead settles at theta = +/-{off:.1f} deg, where "
                   "cos(theta) = g/(R Omega^2).")
    else:
        message = (f"|Omega| is at or below the critical speed sqrt(g/R) = {crit:.3g} rad/s: the only stable "
                   "equilibrium is the bottom of the hoop.")
    return HoopSnapshot(Omega=Omega, R=R, g=g, theta=theta, thetadot=thetadot, thetaddot=thetaddot,
                        position=position, tangent=tangent, velocity_rel=v_rel, velocity=velocity,
                        parts=parts, hoop_force=hoop_force, jacobi=jacobi, equilibria=equilibria,
                        critical=crit, message=message)
