"""``simulate``: the course's ODE solver, a thin layer over :func:`scipy.integrate.solve_ivp`.

For students who know MATLAB
----------------------------
=====================================================  ==================================================
MATLAB                                                 dyncourse / scipy
=====================================================  ==================================================
``[T, X] = ode45(@f, [0 40], X0)``                     ``res = simulate(f, (0, 40), z0, p)``; ``res.t``,
                                                       ``res.z`` (rows are times, like ``X``)
``function dX = f(t, X)``                              ``def f(t, z, p): ... return [...]``
``odeset('RelTol', 1e-6)``                             ``simulate(..., rtol=1e-6)`` (``atol`` likewise)
``odeset('Events', @ev)``; ``[value, isterminal,       ``def ev(t, z, p): return z[1]`` with
direction] = ev(t, X)``                                ``ev.terminal = True; ev.direction = -1``, or
                                                       ``Event(ev, terminal=True, direction=-1)``
``[T, X, TE, XE, IE] = ode45(...)``                    ``res.t_events``, ``res.z_events`` (per event name)
``ode113`` (variable-order multistep)                  ``method="LSODA"`` (also multistep, and stiff-aware)
``ode45`` (Dormand-Prince 5(4))                        ``method="RK45"`` (the same pair; the default)
``deval(sol, t)``                                      ``res.sol(t)`` with ``dense_output=True``
=====================================================  ==================================================

MATLAB's default ``RelTol`` is 1e-3 and ``AbsTol`` 1e-6, the same as scipy's; the course passes tighter
values wherever a result is compared or an invariant is checked.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

__all__ = ["Event", "SimulationResult", "simulate"]


@dataclass(frozen=True)
class Event:
    """A MATLAB-style event: the integration notes (and optionally stops at) zeros of ``fn``.

    Parameters
    ----------
    fn : callable
        ``fn(t, z, p) -> float``; an event happens where it crosses zero.
    terminal : bool
        Stop the integration at the first such crossing (MATLAB's ``isterminal = 1``).
    direction : {-1, 0, 1}
        Only crossings where ``fn`` decreases (-1), increases (+1), or both (0).
    name : str, optional
        Key in :attr:`SimulationResult.t_events`; defaults to ``fn.__name__``.
    """

    fn: Callable
    terminal: bool = False
    direction: float = 0.0
    name: str | None = None

    @classmethod
    def wrap(cls, ev) -> Event:
        """Accept an :class:`Event` or a function carrying scipy's ``terminal``/``direction`` attributes."""
        if isinstance(ev, Event):
            return ev
        if not callable(ev):
            raise ValueError(f"an event must be callable, got {type(ev).__name__}")
        return cls(
            fn=ev,
            terminal=bool(getattr(ev, "terminal", False)),
            direction=float(getattr(ev, "direction", 0.0)),
            name=getattr(ev, "__name__", None),
        )

    def for_scipy(self, p) -> Callable:
        """The scipy form of this event: ``f(t, y)`` with ``terminal``/``direction`` attributes."""
        fn = self.fn

        # solve_ivp also hands its ``args`` (here ``(p,)``) to every event, so accept and ignore them.
        def event(t, y, *_args):
            return fn(t, y, p)

        event.terminal = self.terminal
        event.direction = self.direction
        return event


@dataclass
class SimulationResult:
    """What :func:`simulate` returns: times, states by name, events, and solver statistics.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Output times.
    z : ndarray, shape (N, n)
        States, one row per time (like MATLAB's ``X``).
    state_names : tuple of str
        Names of the columns of ``z``.
    t_events, z_events : dict
        Event name -> times (shape (k,)) and states (shape (k, n)) of its zero crossings.
    terminated_by : str or None
        Name of the terminal event that stopped the run, if one did.
    nfev : int
        Right-hand-side evaluations used.
    success : bool
        Whether the solver reached the end of the span or a terminal event.
    message : str
        The solver's own message.
    sol : callable or None
        Dense output ``sol(t) -> (n,)`` or ``(n, len(t))`` when requested.
    """

    t: np.ndarray
    z: np.ndarray
    state_names: tuple[str, ...]
    t_events: dict[str, np.ndarray] = field(default_factory=dict)
    z_events: dict[str, np.ndarray] = field(default_factory=dict)
    terminated_by: str | None = None
    nfev: int = 0
    success: bool = True
    message: str = ""
    sol: Callable | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        """The time series of the state called ``name``."""
        try:
            return self.z[:, self.state_names.index(name)]
        except ValueError:
            raise KeyError(f"no state named {name!r}; states are {self.state_names}") from None

    @property
    def final(self) -> np.ndarray:
        """The last state."""
        return self.z[-1]


def simulate(
    rhs: Callable,
    t_span: Sequence[float],
    z0,
    p: Mapping | None = None,
    *,
    t_eval=None,
    events=(),
    method: str = "RK45",
    rtol: float = 1e-3,
    atol: float | Sequence[float] = 1e-6,
    dense_output: bool = False,
    max_step: float = np.inf,
    state_names: Sequence[str] | None = None,
    jac: Callable | None = None,
) -> SimulationResult:
    """Integrate ``dz/dt = rhs(t, z, p)`` from ``t_span[0]`` to ``t_span[1]``.

    This is ``ode45`` for Python: see the module docstring for the MATLAB correspondence.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, z, p)`` returning ``dz/dt`` (any sequence of floats of the state's length).
    t_span : (float, float)
        Start and end times.
    z0 : array_like, shape (n,)
        Initial state.
    p : dict, optional
        Parameters passed unchanged as the third argument of ``rhs``, every event and ``jac``.
    t_eval : array_like, optional
        Times at which to report the solution (default: the solver's own steps).
    events : callable, Event, or sequence of them
        MATLAB-style event functions ``ev(t, z, p)``; see :class:`Event`.
    method : str
        Any ``solve_ivp`` method: ``"RK45"`` (ode45), ``"DOP853"``, ``"LSODA"`` (ode113-like), ...
    rtol, atol : float
        Relative and absolute tolerances (MATLAB's ``RelTol``, ``AbsTol``).
    dense_output : bool
        Keep a continuous interpolant in :attr:`SimulationResult.sol`.
    max_step : float
        Largest step the solver may take.
    state_names : sequence of str, optional
        Names for the state columns (default ``z0, z1, ...``).
    jac : callable, optional
        ``jac(t, z, p)`` for implicit methods.

    Returns
    -------
    SimulationResult
    """
    z0 = np.asarray(z0, dtype=float)
    if z0.ndim != 1 or z0.size == 0:
        raise ValueError(f"z0 must be a non-empty 1-D state vector, got shape {z0.shape}")
    if not np.all(np.isfinite(z0)):
        raise ValueError(f"z0 must be finite, got {z0}")
    if len(t_span) != 2:
        raise ValueError(f"t_span must be (t_start, t_end), got {t_span!r}")
    names = tuple(state_names) if state_names is not None else tuple(f"z{i}" for i in range(z0.size))
    if len(names) != z0.size:
        raise ValueError(f"state_names has {len(names)} names for a state of length {z0.size}")
    p = {} if p is None else p

    if callable(events) or isinstance(events, Event):
        events = (events,)
    wrapped = [Event.wrap(ev) for ev in events]
    # Name each event as documented (its own name, else its function's); lambdas and repeats get "event<i>"
    # so that no event's crossings overwrite another's in t_events.
    event_names: list[str] = []
    for i, ev in enumerate(wrapped):
        name = ev.name or getattr(ev.fn, "__name__", "")
        if not name or name == "<lambda>" or name in event_names:
            name = f"event{i}"
        event_names.append(name)

    options = {}
    if jac is not None:
        options["jac"] = jac
    sol = solve_ivp(
        rhs,
        (float(t_span[0]), float(t_span[1])),
        z0,
        method=method,
        t_eval=t_eval,
        dense_output=dense_output,
        events=[ev.for_scipy(p) for ev in wrapped] or None,
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        args=(p,),
        **options,
    )

    t_events, z_events, terminated_by = {}, {}, None
    for i, name in enumerate(event_names):
        t_events[name] = sol.t_events[i]
        z_events[name] = sol.y_events[i].reshape(-1, z0.size)
        if sol.status == 1 and wrapped[i].terminal and sol.t_events[i].size:
            terminated_by = terminated_by or name
    return SimulationResult(
        t=sol.t,
        z=sol.y.T,
        state_names=names,
        t_events=t_events,
        z_events=z_events,
        terminated_by=terminated_by,
        nfev=int(sol.nfev),
        success=bool(sol.success),
        message=str(sol.message),
        sol=sol.sol,
    )
