"""The projectile explorer's model: one launch flown with and without air drag, with its energy account.

Both flights use the course's :func:`~course.projectile.projectile_rhs` and stop at its
:func:`~course.projectile.hits_ground` event; the drag-free one simply has ``Cd = 0``.  The state is
extended by one component, the work done against drag, ``W(t) = int c |v|^3 dt`` with
``c = rho Cd A / 2``, so that the explorer can plot kinetic, potential, total and dissipated energy and
a student can see that the total plus the dissipated energy stays at its launch value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from course.projectile import PROJECTILE, drag_constant, hits_ground, projectile_launch_state, projectile_rhs
from dyncourse.simulate import Event, simulate
from dyncourse.validation import require_finite, require_nonnegative, require_positive

__all__ = ["Flight", "ProjectileScene", "fly", "projectile_scene", "vacuum_range"]


@dataclass(frozen=True)
class Flight:
    """One flight from launch to landing, sampled evenly in time.

    Attributes
    ----------
    drag : bool
        Whether air drag acted.
    t, x, y, vx, vy : ndarray
        Time (s), position (m) and velocity (m/s) samples; the last sample is the landing.
    kinetic, potential, dissipated : ndarray
        ``m |v|^2 / 2``, ``m g y`` and the work done against drag so far (J).
    range : float
        Horizontal distance at landing (m).
    flight_time : float
        Time of flight (s).
    apex : float
        Greatest height (m).
    """

    drag: bool
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    dissipated: np.ndarray
    range: float
    flight_time: float
    apex: float

    @property
    def total(self) -> np.ndarray:
        """Mechanical energy ``kinetic + potential`` (J); it falls by exactly ``dissipated``."""
        return self.kinetic + self.potential


def vacuum_range(v0: float, angle: float, y0: float, g: float) -> float:
    """Closed-form drag-free range from height ``y0``.

    ``v0 cos(a) (v0 sin(a) + sqrt(v0^2 sin^2(a) + 2 g y0)) / g``, the positive root of ``y(t) = 0``
    multiplied by the constant horizontal speed.
    """
    vx, vy = v0 * math.cos(angle), v0 * math.sin(angle)
    return vx * (vy + math.sqrt(vy * vy + 2.0 * g * y0)) / g


def _with_work(t, z, p):
    # The course's right-hand side for [x, y, vx, vy], plus the drag power c |v|^3 for the work W.
    c = p["_c"]
    dz = np.asarray(projectile_rhs(t, z[:4], p), dtype=float)
    return np.append(dz, c * math.hypot(z[2], z[3]) ** 3)


def _landing(t, z, p):
    return hits_ground(t, z[:4], p)


def fly(v0: float, angle: float, y0: float, p: dict, *, drag: bool = True, n: int = 300) -> Flight:
    """Fly one launch to the ground.

    Parameters
    ----------
    v0 : float
        Launch speed (m/s, >= 0).
    angle : float
        Launch angle above the horizontal (rad).
    y0 : float
        Launch height (m, >= 0).
    p : dict
        Parameters of :func:`~course.projectile.projectile_rhs` (``m, g, rho, Cd, A``).
    drag : bool
        With ``False`` the drag coefficient is set to zero.
    n : int
        Number of samples.

    Returns
    -------
    Flight
    """
    q = dict(p)
    if not drag:
        q["Cd"] = 0.0
    q["_c"] = drag_constant(q)
    z0 = np.append(projectile_launch_state(v0, angle, y0), 0.0)
    m, g = q["m"], q["g"]
    vy0 = z0[3]
    # Drag shortens the climb but slows the fall, so the drag-free time of flight is only a first
    # guess at the span; it is doubled until the ball has landed.
    t_free = (vy0 + math.sqrt(vy0 * vy0 + 2.0 * g * z0[1])) / g
    landing = Event(_landing, terminal=True, direction=hits_ground.direction, name="landing")
    span = 2.0 * t_free + 1.0
    res = simulate(_with_work, (0.0, span), z0, q, events=landing, rtol=1e-9, atol=1e-9, dense_output=True)
    while res.terminated_by is None:
        span *= 2.0
        res = simulate(_with_work, (0.0, span), z0, q, events=landing, rtol=1e-9, atol=1e-9,
                       dense_output=True)
    t_land = float(res.t_events["landing"][0])
    t = np.linspace(0.0, t_land, n)
    z = np.asarray(res.sol(t)).T
    z[-1] = res.z_events["landing"][0]
    x, y, vx, vy, work = z.T
    return Flight(
        drag=drag, t=t, x=x, y=y, vx=vx, vy=vy,
        kinetic=0.5 * m * (vx**2 + vy**2), potential=m * g * y, dissipated=work,
        range=float(x[-1]), flight_time=t_land, apex=float(np.max(y)),
    )


@dataclass(frozen=True)
class ProjectileScene:
    """A launch flown twice: with drag (``None`` when drag is switched off) and in vacuum.

    Attributes
    ----------
    v0, angle, y0 : float
        Launch speed (m/s), angle (rad) and height (m).
    params : dict
        The projectile parameters used.
    drag : Flight or None
        The flight with drag, when drag is on and the ball leaves the ground.
    vacuum : Flight or None
        The drag-free flight, ``None`` when the ball never leaves the ground.
    message : str
        Why there is no flight, or ``""``.
    """

    v0: float
    angle: float
    y0: float
    params: dict
    drag: Flight | None
    vacuum: Flight | None
    message: str

    @property
    def shown(self) -> Flight | None:
        """The flight whose energy the explorer plots: with drag when drag is on, else the vacuum one."""
        return self.drag if self.drag is not None else self.vacuum


def projectile_scene(v0: float = 45.0, angle: float = math.radians(35.0), y0: float = 1.0, *,
                     drag: bool = True, n: int = 300, **params) -> ProjectileScene:
    """Fly the launch with drag (if ``drag``) and without.

    Parameters
    ----------
    v0, angle, y0 : float
        Launch speed (m/s), angle above the horizontal (rad, in [-pi/2, pi/2]), height (m).
    drag : bool
        Whether to fly the drag case.
    n : int
        Samples per flight.
    **params
        Overrides of the course's projectile parameters ``m, g, rho, Cd, A`` (the guide's baseball by
        default).

    Returns
    -------
    ProjectileScene
    """
    v0 = require_nonnegative("v0", v0)
    angle = require_finite("angle", angle)
    y0 = require_nonnegative("y0", y0)
    if abs(angle) > math.pi / 2:
        raise ValueError(f"angle must lie in [-pi/2, pi/2] rad above the horizontal, got {angle}")
    unknown = set(params) - set(PROJECTILE.parameter_names)
    if unknown:
        raise ValueError(f"unknown projectile parameter(s) {sorted(unknown)}")
    p = PROJECTILE.defaults() | {k: float(v) for k, v in params.items()}
    require_positive("m", p["m"])
    require_positive("g", p["g"])
    for name in ("rho", "Cd", "A"):
        require_nonnegative(name, p[name])

    if y0 == 0.0 and v0 * math.sin(angle) <= 0.0:
        message = ("Launched from the ground without any upward speed: the ball lands where it starts "
                   "(range 0 m). Raise the angle, the speed or the launch height.")
        return ProjectileScene(v0, angle, y0, p, None, None, message)
    flight_drag = fly(v0, angle, y0, p, drag=True, n=n) if drag else None
    flight_vac = fly(v0, angle, y0, p, drag=False, n=n)
    return ProjectileScene(v0, angle, y0, p, flight_drag, flight_vac, "")
