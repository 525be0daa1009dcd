"""A projectile in a vertical plane with gravity and quadratic air drag (the guide's baseball, 4.1, 6, 7.1).

Newton's second law for the ball, with ``c = rho Cd A / 2``::

    m dv/dt = -m g j - c |v| v          (the drag force opposes the velocity)

so the *acceleration* is ``-g j - (c / m) |v| v``: the drag force has to be divided by the mass.  ``A`` is the
ball's frontal cross-section ``pi d^2 / 4`` (4.2e-3 m^2 for a baseball of diameter 73 mm), not its
surface area.  Drag removes energy at the rate ``dE/dt = F_drag . v = -c |v|^3``, so the mechanical energy
:func:`projectile_energy` is not an invariant; it is kept for the power-balance check.

Falling for long enough, the ball approaches the terminal speed ``v_t = sqrt(m g / c)``, where drag and
weight balance.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse import systems
from dyncourse.simulate import simulate
from dyncourse.validation import as_state, require_finite, require_nonnegative, require_params

__all__ = [
    "LAUNCH",
    "PROJECTILE",
    "drag_constant",
    "hits_ground",
    "projectile_energy",
    "projectile_launch_state",
    "projectile_range",
    "projectile_rhs",
    "terminal_speed",
]

STATE_NAMES = ("x", "y", "vx", "vy")
PARAM_NAMES = ("m", "g", "rho", "Cd", "A")

SKETCH = r"""
        y
        |            . - o - .             o  ball: mass m, frontal area A
        |        .'     |      '.          drag     -(rho Cd A / 2) |v| v
        |     .'        v m g     '.       gravity  -m g j
        |   /  v0 = 45 m/s           \
     y0 o  ) 35 deg                    \
        |                               \
   -----+--------------------------------x----- ground y = 0
        0                              range   (event: y = 0 while falling)
"""


def _params(p):
    return require_params(p, PARAM_NAMES, positive=("m",), nonnegative=("g", "rho", "Cd", "A"))


def drag_constant(p):
    """The drag constant ``c = rho Cd A / 2`` in kg/m (drag force = ``-c |v| v``)."""
    q = _params(p)
    return 0.5 * q["rho"] * q["Cd"] * q["A"]


def terminal_speed(p):
    """Terminal speed ``sqrt(m g / c) = sqrt(2 m g / (rho Cd A))`` in m/s (``inf`` without drag)."""
    q = _params(p)
    c = 0.5 * q["rho"] * q["Cd"] * q["A"]
    return math.inf if c == 0.0 else math.sqrt(q["m"] * q["g"] / c)


def projectile_rhs(t, z, p):
    """Right-hand side of the projectile's equations of motion.

    Parameters
    ----------
    t : float
        Time, s (unused).
    z : array_like, shape (4,)
        ``[x, y, vx, vy]`` in m and m/s; y is up.
    p : dict
        ``{"m": mass kg, "g": gravity m/s^2, "rho": air density kg/m^3, "Cd": drag coefficient,
        "A": frontal area m^2}``.

    Returns
    -------
    ndarray, shape (4,)
        ``[vx, vy, ax, ay]`` with ``a = -g j - (rho Cd A / (2 m)) |v| v``.
    """
    z = as_state(z, STATE_NAMES)
    q = _params(p)
    k = 0.5 * q["rho"] * q["Cd"] * q["A"] / q["m"]
    vx, vy = z[2], z[3]
    speed = math.hypot(vx, vy)
    return np.array([vx, vy, -k * speed * vx, -q["g"] - k * speed * vy])


def hits_ground(t, z, p):
    """Event function: the height ``y``, which reaches zero when the ball lands.

    ``terminal = True`` stops the run there; ``direction = -1`` keeps only crossings where y decreases.
    Without the direction a launch from the ground (``y0 = 0``) ends at t = 0, and a ball rising out of
    a pit would stop as it passes ground level on the way up.
    """
    return float(z[1])


hits_ground.terminal = True
hits_ground.direction = -1


def projectile_launch_state(v0, angle, y0=0.0):
    """Initial state ``[0, y0, v0 cos(angle), v0 sin(angle)]`` for a launch at speed v0 (m/s), angle (rad)."""
    v0 = require_nonnegative("v0", v0)
    angle = require_finite("angle", angle)
    y0 = require_finite("y0", y0)
    return np.array([0.0, y0, v0 * math.cos(angle), v0 * math.sin(angle)])


def projectile_energy(z, p):
    """Mechanical energy ``m |v|^2 / 2 + m g y`` in J (zero of potential energy at the ground).

    Gravity acts along -y, so the potential energy *increases* with height: with a gravity vector
    ``g_vec = [0, -g]`` it is ``-m g_vec[1] y``.  Along a trajectory ``dE/dt = -c |v|^3``.
    """
    z = as_state(z, STATE_NAMES)
    q = _params(p)
    return q["m"] * (0.5 * (z[2] ** 2 + z[3] ** 2) + q["g"] * z[1])


def projectile_range(v0, angle, y0, p):
    """Horizontal distance travelled when the ball lands (y = 0), found by simulation.

    The ball is launched from ``(0, y0)``; the run stops at the :func:`hits_ground` event.  Tolerances are
    tight (rtol 1e-10) so the answer is good to about eight digits.

    Parameters
    ----------
    v0 : float
        Launch speed, m/s (>= 0).
    angle : float
        Launch angle above the horizontal, rad, in [-pi/2, pi/2].
    y0 : float
        Launch height above the ground, m (>= 0).
    p : dict
        Parameters of :func:`projectile_rhs`; ``g`` must be positive (or the ball never lands).

    Returns
    -------
    float
        x at impact, m.
    """
    z0 = projectile_launch_state(v0, angle, y0)
    if abs(float(angle)) > math.pi / 2:
        raise ValueError(f"angle must be in [-pi/2, pi/2] (measured above the horizontal), got {angle}")
    if z0[1] < 0.0:
        raise ValueError(f"y0 (launch height) must be >= 0, the ground being y = 0; got {y0}")
    q = _params(p)
    if q["g"] <= 0.0:
        raise ValueError(f"parameter 'g' must be positive for the ball to land, got {q['g']}")
    if z0[1] == 0.0 and z0[3] <= 0.0:
        return 0.0  # launched along or into the ground: it lands where it starts
    # First guess: a little over twice the drag-free flight time; the loop continues the run from where
    # it stopped until the ball lands.
    vy = z0[3]
    span = 2.0 * (vy + math.sqrt(vy * vy + 2.0 * q["g"] * z0[1])) / q["g"] + 1.0
    t0 = 0.0
    for _ in range(30):
        res = simulate(projectile_rhs, (t0, t0 + span), z0, q, events=hits_ground,
                       rtol=1e-10, atol=1e-10, state_names=STATE_NAMES)
        if not res.success:
            raise RuntimeError(f"projectile simulation failed: {res.message}")
        if res.terminated_by is not None:
            return float(res.z_events[res.terminated_by][0][0])
        t0, z0, span = res.t[-1], res.final, 2.0 * span
    raise RuntimeError("the projectile did not land; check the parameters")


def _sample_state(rng, p):
    speed = rng.uniform(1.0, 50.0)
    heading = rng.uniform(-math.pi, math.pi)
    return np.array([rng.uniform(-10.0, 10.0), rng.uniform(0.0, 50.0),
                     speed * math.cos(heading), speed * math.sin(heading)])


PROJECTILE = systems.PROJECTILE.model(
    rhs=projectile_rhs,
    sample_state=_sample_state,
    invariants={},
    sketch=SKETCH,
)
"""No invariant: drag dissipates energy (see :func:`projectile_energy` for the power balance)."""

LAUNCH = {"v0": 45.0, "angle": math.radians(35.0), "y0": 1.0}
"""The guide's baseball launch: 45 m/s at 35 degrees from 1 m above the ground."""
