"""Wrong answers to the exercises of 00-simulation that feedback can name: the simple pendulum
(``course/pendulum.py``); the double pendulum (``course/double_pendulum.py``).

Each is a slip of the derivation the notebook asks for (free-body diagrams of both bobs, or Lagrange's
equations), written with d = theta1 - theta2 as in the reference.
"""

from __future__ import annotations

import math

from scipy.special import ellipk

from . import misconception

# --- the simple pendulum (course/pendulum.py) ---------------------------------------------------------------


@misconception(
    "pendulum_rhs",
    "cos(theta) used where sin(theta) belongs in the angular acceleration",
)
def rhs_cos_for_sin(t, z, p):
    return [z[1], -p["g"] / p["l"] * math.cos(z[0])]


@misconception(
    "pendulum_rhs",
    "the sign of gravity is flipped: thetaddot = +(g/l) sin(theta) pushes the bob away from the bottom",
)
def rhs_gravity_sign(t, z, p):
    return [z[1], p["g"] / p["l"] * math.sin(z[0])]


@misconception(
    "pendulum_rhs",
    "g*l used instead of g/l",
)
def rhs_g_times_l(t, z, p):
    return [z[1], -p["g"] * p["l"] * math.sin(z[0])]


@misconception(
    "pendulum_rhs",
    "small-angle model: -(g/l)*theta instead of -(g/l)*sin(theta), wrong at large swings",
)
def rhs_small_angle(t, z, p):
    return [z[1], -p["g"] / p["l"] * z[0]]


@misconception(
    "pendulum_rhs",
    "the derivatives are returned in the wrong order: [thetaddot, thetadot] instead of [thetadot, thetaddot]",
)
def rhs_swapped(t, z, p):
    return [-p["g"] / p["l"] * math.sin(z[0]), z[1]]


@misconception(
    "pendulum_tension",
    "the centripetal term m*l*thetadot**2 is missing",
)
def tension_no_centripetal(z, p):
    return p["m"] * p["g"] * math.cos(z[0])


@misconception(
    "pendulum_tension",
    "the centripetal term is subtracted: m g cos(theta) - m l thetadot**2",
)
def tension_centripetal_sign(z, p):
    return p["m"] * p["g"] * math.cos(z[0]) - p["m"] * p["l"] * z[1] ** 2


@misconception(
    "pendulum_tension",
    "sin(theta) used for the radial component of gravity instead of cos(theta)",
)
def tension_sin_for_cos(z, p):
    return p["m"] * p["g"] * math.sin(z[0]) + p["m"] * p["l"] * z[1] ** 2


@misconception(
    "pendulum_tension",
    "m*l*thetadot (not squared) used for the centripetal term",
)
def tension_thetadot_not_squared(z, p):
    return p["m"] * p["g"] * math.cos(z[0]) + p["m"] * p["l"] * z[1]


@misconception(
    "pendulum_period",
    "the small-angle period 2*pi*sqrt(l/g) used at every amplitude",
)
def period_small_angle(theta0, p):
    return 2.0 * math.pi * math.sqrt(p["l"] / p["g"])


@misconception(
    "pendulum_period",
    "the time to the first stop (thetadot = 0 again) is half a period, not a whole one",
)
def period_half(theta0, p):
    return 2.0 * math.sqrt(p["l"] / p["g"]) * float(ellipk(math.sin(theta0 / 2.0) ** 2))


@misconception(
    "pendulum_period",
    "the time to the first pass through the bottom (theta = 0) is a quarter period, not a whole one",
)
def period_quarter(theta0, p):
    return math.sqrt(p["l"] / p["g"]) * float(ellipk(math.sin(theta0 / 2.0) ** 2))


@misconception(
    "pendulum_period",
    "g and l swapped: the time scale is sqrt(l/g), not sqrt(g/l)",
)
def period_g_over_l(theta0, p):
    return 4.0 * math.sqrt(p["g"] / p["l"]) * float(ellipk(math.sin(theta0 / 2.0) ** 2))


@misconception(
    "pendulum_period",
    "the event fired at the release itself: thetadot starts at zero, so an event on thetadot that does not "
    "ask for upward crossings (direction = +1) stops the run at t = 0",
)
def period_event_at_release(theta0, p):
    from dyncourse.simulate import Event, simulate

    def at_rest(t, z, q):
        return z[1]

    res = simulate(lambda t, z, q: [z[1], -q["g"] / q["l"] * math.sin(z[0])], (0.0, 100.0), [theta0, 0.0], p,
                   events=Event(at_rest, terminal=True, direction=0.0), rtol=1e-10, atol=1e-12)
    times = res.t_events["at_rest"]
    return 2.0 * float(times[0]) if times.size else 2.0 * float(res.t[-1])


# --- the double pendulum (course/double_pendulum.py) --------------------------------------------------------


def _alpha1(z, p, *, coupling_sign=1.0, denominator=None):
    th1, th2, w1, w2 = z
    m1, m2, l1, l2, g = p["m1"], p["m2"], p["l1"], p["l2"], p["g"]
    d = th1 - th2
    s, c = coupling_sign * math.sin(d), math.cos(d)
    den = l1 * (m1 + m2 * s**2) if denominator is None else denominator
    return (-(m1 + m2) * g * math.sin(th1) + m2 * g * math.sin(th2) * c
            - m2 * s * (l1 * w1**2 * c + l2 * w2**2)) / den


def _alpha2(z, p, alpha1, *, coupling_sign=1.0):
    th1, th2, w1, _ = z
    d = th1 - th2
    return (p["l1"] * w1**2 * coupling_sign * math.sin(d) - p["g"] * math.sin(th2)
            - p["l1"] * alpha1 * math.cos(d)) / p["l2"]


@misconception(
    "double_pendulum_rhs",
    "sign error in the coupling: sin(theta2 - theta1) used where sin(theta1 - theta2) belongs, so the "
    "centripetal pulls of each rod on the other bob point the wrong way",
)
def rhs_coupling_sign(t, z, p):
    a1 = _alpha1(z, p, coupling_sign=-1.0)
    return [z[2], z[3], a1, _alpha2(z, p, a1, coupling_sign=-1.0)]


@misconception(
    "double_pendulum_rhs",
    "the single-pendulum equation for each link, -(g/l) sin(theta): the rods' pull on each other is left out",
)
def rhs_two_single_pendulums(t, z, p):
    return [z[2], z[3], -p["g"] / p["l1"] * math.sin(z[0]), -p["g"] / p["l2"] * math.sin(z[1])]


@misconception(
    "double_pendulum_rhs",
    "wrong denominator: l1 (m1 + m2); eliminating the second angular acceleration from the first equation "
    "changes its coefficient by a term that depends on the angle between the rods",
)
def rhs_wrong_denominator(t, z, p):
    a1 = _alpha1(z, p, denominator=p["l1"] * (p["m1"] + p["m2"]))
    return [z[2], z[3], a1, _alpha2(z, p, a1)]


@misconception(
    "double_pendulum_rhs",
    "the second bob's acceleration leaves out the first bob's tangential acceleration (the "
    "l1 alpha1 cos(theta1 - theta2) term): the second rod is treated as hanging from a pivot that only turns",
)
def rhs_second_bob_ignores_first_acceleration(t, z, p):
    th1, th2, w1, _ = z
    a1 = _alpha1(z, p)
    a2 = (p["l1"] * w1**2 * math.sin(th1 - th2) - p["g"] * math.sin(th2)) / p["l2"]
    return [z[2], z[3], a1, a2]


@misconception(
    "double_pendulum_rhs",
    "the derivatives are returned in the order [omega1, alpha1, omega2, alpha2]; the state is "
    "[theta1, theta2, omega1, omega2], so its derivative is [omega1, omega2, alpha1, alpha2]",
)
def rhs_interleaved(t, z, p):
    a1 = _alpha1(z, p)
    return [z[2], a1, z[3], _alpha2(z, p, a1)]


def _kinetic(z, p):
    th1, th2, w1, w2 = z
    l1, l2 = p["l1"], p["l2"]
    v2_sq = (l1 * w1) ** 2 + (l2 * w2) ** 2 + 2 * l1 * l2 * w1 * w2 * math.cos(th1 - th2)
    return 0.5 * p["m1"] * (l1 * w1) ** 2 + 0.5 * p["m2"] * v2_sq


def _potential(z, p):
    th1, th2 = z[0], z[1]
    return -(p["m1"] + p["m2"]) * p["g"] * p["l1"] * math.cos(th1) - p["m2"] * p["g"] * p["l2"] * math.cos(th2)


@misconception(
    "double_pendulum_energy",
    "potential energy of the wrong sign: the bobs hang BELOW the pivot, so their heights above it are negative "
    "(a rod at angle theta from the downward vertical puts its end l cos(theta) below where it hangs from)",
)
def energy_potential_sign(z, p):
    return _kinetic(z, p) - _potential(z, p)


@misconception(
    "double_pendulum_energy",
    "potential energy zero at the lowest position instead of at the pivot's height: every energy is too "
    "large by (m1 + m2) g l1 + m2 g l2",
)
def energy_zero_at_the_bottom(z, p):
    return _kinetic(z, p) + _potential(z, p) + (p["m1"] + p["m2"]) * p["g"] * p["l1"] + p["m2"] * p["g"] * p["l2"]


@misconception(
    "double_pendulum_energy",
    "the second bob's speed taken as l2 omega2 alone: it also moves with the first bob (add the two "
    "velocity vectors, then square)",
)
def energy_second_speed_relative_only(z, p):
    th1, th2, w1, w2 = z
    kinetic = 0.5 * p["m1"] * (p["l1"] * w1) ** 2 + 0.5 * p["m2"] * (p["l2"] * w2) ** 2
    return kinetic + _potential(z, p)


@misconception(
    "double_pendulum_energy",
    "the second bob's height measured from the first bob instead of from the pivot: its potential energy "
    "leaves out -m2 g l1 cos(theta1)",
)
def energy_second_height_from_first_bob(z, p):
    th1, th2 = z[0], z[1]
    potential = -p["m1"] * p["g"] * p["l1"] * math.cos(th1) - p["m2"] * p["g"] * p["l2"] * math.cos(th2)
    return _kinetic(z, p) + potential


@misconception(
    "double_pendulum_energy",
    "the cross term of the second bob's kinetic energy uses cos(theta1 + theta2) instead of the cosine of "
    "the angle between the rods, cos(theta1 - theta2)",
)
def energy_cross_term_sum(z, p):
    th1, th2, w1, w2 = z
    l1, l2 = p["l1"], p["l2"]
    v2_sq = (l1 * w1) ** 2 + (l2 * w2) ** 2 + 2 * l1 * l2 * w1 * w2 * math.cos(th1 + th2)
    return 0.5 * p["m1"] * (l1 * w1) ** 2 + 0.5 * p["m2"] * v2_sq + _potential(z, p)
