"""The projectile explorer's model: one launch flown with and without air drag, with its energy account.

The chapter's exercise asks for the equations of motion in Cartesian components.  This module integrates
the same physics another way, so that it holds no drop-in answer to that exercise: in *path* (intrinsic)
coordinates, the speed ``v`` and the flight-path angle ``gamma`` above the horizontal.  Newton's law along
the path and across it, with ``k = c / m`` and ``c = rho Cd A / 2``, gives

    dv/dt = -g sin(gamma) - k v**2,        v dgamma/dt = -g cos(gamma),

(drag acts only along the path; the normal component of gravity bends it), and the position follows from
``dx/dt = v cos(gamma)``, ``dy/dt = v sin(gamma)``.  The state is extended by one component, the work done
against drag, ``W(t) = int c v**3 dt``, so that the explorer can plot kinetic, potential, total and
dissipated energy and a student can see that the total plus the dissipated energy stays at its launch
value.  The flight stops where the height falls through zero.

The path angle is undefined when the ball is at rest, and the curvature equation is singular there: a ball
launched straight up (or down, or dropped) stays on a vertical line, so it is flown as a one-dimensional
motion along that line, with a signed vertical speed, instead.  The drag-free flight simply has ``Cd = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dyncourse.simulate import Event, simulate
from dyncourse.systems import PROJECTILE
from dyncourse.validation import require_finite, require_nonnegative, require_params, require_positive

__all__ = ["Flight", "ProjectileScene", "fly", "projectile_scene", "vacuum_range"]

RTOL = ATOL = 1e-10
"""Solver tolerances for every flight: ranges good to about eight digits."""

# A launch this close to the vertical (|cos(angle)| below it) is flown on the vertical line: its sideways
# drift, at most 1e-12 v0 times the flight time, is far below anything the explorer shows.
VERTICAL = 1e-12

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


def _along_path(t, s, p):
    # Path coordinates [v, gamma, x, y, W]: tangential and normal components of m a = m g + F_drag.
    v, gamma = s[0], s[1]
    cos_g, sin_g = math.cos(gamma), math.sin(gamma)
    return [-p["g"] * sin_g - p["k"] * v * v, -p["g"] * cos_g / v, v * cos_g, v * sin_g, p["c"] * v**3]


def _along_vertical(t, s, p):
    # On the vertical line, [y, w, W] with w the upward speed: drag -k |w| w opposes the motion.
    w = s[1]
    return [w, -p["g"] - p["k"] * abs(w) * w, p["c"] * abs(w) ** 3]


def _height_on_path(t, s, p):
    return s[3]


def _height_on_vertical(t, s, p):
    return s[0]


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
        Projectile parameters ``m, g, rho, Cd, A`` (see :data:`dyncourse.systems.PROJECTILE`).
    drag : bool
        With ``False`` the drag coefficient is set to zero.
    n : int
        Number of samples.

    Returns
    -------
    Flight
    """
    v0 = require_nonnegative("v0", v0)
    angle = require_finite("angle", angle)
    y0 = require_finite("y0", y0)
    q = require_params(p, PROJECTILE.parameter_names, positive=("m",), nonnegative=("g", "rho", "Cd", "A"))
    if not drag:
        q["Cd"] = 0.0
    m, g = q["m"], q["g"]
    q["c"] = 0.5 * q["rho"] * q["Cd"] * q["A"]
    q["k"] = q["c"] / m

    vy0 = v0 * math.sin(angle)
    vertical = v0 == 0.0 or abs(math.cos(angle)) < VERTICAL
    if vertical:
        # Dropped, or launched straight up or down: w is the upward speed (cos(angle) taken as exactly 0).
        w0 = 0.0 if v0 == 0.0 else math.copysign(v0, vy0)
        rhs, s0, height = _along_vertical, [y0, w0, 0.0], _height_on_vertical
    else:
        rhs, s0, height = _along_path, [v0, angle, 0.0, y0, 0.0], _height_on_path
    # Drag shortens the climb but slows the fall, so the drag-free time of flight is only a first
    # guess at the span; it is doubled until the ball has landed.
    t_free = (vy0 + math.sqrt(vy0 * vy0 + 2.0 * g * y0)) / g
    landing = Event(height, terminal=True, direction=-1.0, name="landing")
    span = 2.0 * t_free + 1.0
    res = simulate(rhs, (0.0, span), s0, q, events=landing, rtol=RTOL, atol=ATOL, dense_output=True)
    while res.terminated_by is None:
        span *= 2.0
        res = simulate(rhs, (0.0, span), s0, q, events=landing, rtol=RTOL, atol=ATOL, dense_output=True)
    t_land = float(res.t_events["landing"][0])
    t = np.linspace(0.0, t_land, n)
    s = np.asarray(res.sol(t))
    s[:, -1] = res.z_events["landing"][0]
    if vertical:
        y, vy, work = s
        x = vx = np.zeros_like(t)
    else:
        v, gamma, x, y, work = s
        vx, vy = v * np.cos(gamma), v * np.sin(gamma)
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

    @property
    def terminal_speed(self) -> float:
        """Speed at which drag balances the weight, ``sqrt(2 m g / (rho Cd A))`` (m/s; ``inf`` without drag).

        Falling straight down, ``dv/dt = g - (c / m) v**2`` with ``c = rho Cd A / 2`` vanishes there.
        """
        q = self.params
        c = 0.5 * q["rho"] * q["Cd"] * q["A"]
        return math.inf if c == 0.0 else math.sqrt(q["m"] * q["g"] / c)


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
        Overrides of the projectile parameters ``m, g, rho, Cd, A`` of
        :data:`dyncourse.systems.PROJECTILE` (the guide's baseball by default).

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
