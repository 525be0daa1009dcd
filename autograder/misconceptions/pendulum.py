"""Wrong answers to the pendulum exercises (chapter 00-simulation) that feedback can name."""

from __future__ import annotations

import math

from scipy.special import ellipk

from ..misconception import misconception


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
