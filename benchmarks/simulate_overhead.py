"""How much ``dyncourse.simulate`` costs over a bare ``solve_ivp``, and what the heavy top costs to integrate.

Run as a script (``make bench``).  Prints two tables:

1. the CPU time of ``simulate`` and of ``scipy.integrate.solve_ivp`` on the guide's gyroscope (same
   right-hand side, tolerances and span; best of several repeats) and their ratio, which should stay
   under 1.1;
2. for RK45, DOP853 and LSODA, the loosest ``rtol`` (searched in half decades, ``atol = rtol / 100``) at
   which the energy and the angular momentum about the vertical stay within 1e-8 of their initial values
   over 30 s, and the right-hand-side evaluations that takes.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from course.heavy_top import GYROSCOPE_Z0, HEAVY_TOP, top_invariants, top_rhs  # noqa: E402
from dyncourse.simulate import simulate  # noqa: E402

T_SPAN = (0.0, 30.0)
TARGET = 1e-8
GOAL_RATIO = 1.1


def _seconds(fn) -> float:
    # CPU time of this process: on a shared machine wall time mostly measures the neighbours.
    start = time.process_time()
    fn()
    return time.process_time() - start


def overhead(p, rtol=1e-10, atol=1e-12, repeats=9) -> tuple[float, float]:
    """Best CPU times of ``simulate`` and of bare ``solve_ivp``, runs interleaved so load hits both alike."""

    def bare():
        solve_ivp(top_rhs, T_SPAN, GYROSCOPE_Z0, method="DOP853", rtol=rtol, atol=atol, args=(p,))

    def wrapped():
        simulate(top_rhs, T_SPAN, GYROSCOPE_Z0, p, method="DOP853", rtol=rtol, atol=atol)

    bare()  # warm caches before timing either
    wrapped_times, bare_times = [], []
    for k in range(repeats):  # alternate which goes first, so neither always runs on a warmer cache
        if k % 2:
            bare_times.append(_seconds(bare))
            wrapped_times.append(_seconds(wrapped))
        else:
            wrapped_times.append(_seconds(wrapped))
            bare_times.append(_seconds(bare))
    return min(wrapped_times), min(bare_times)


def drift(res, p) -> float:
    """Largest relative change of the energy and of the vertical angular momentum along the run."""
    inv = np.array([top_invariants(z, p)[:2] for z in res.z])
    return float(np.max(np.abs(inv - inv[0]) / np.abs(inv[0])))


def cheapest_rtol(method: str, p) -> tuple[float, int, float] | None:
    for rtol in 10.0 ** -np.arange(4.0, 13.5, 0.5):
        res = simulate(top_rhs, T_SPAN, GYROSCOPE_Z0, p, method=method, rtol=rtol, atol=rtol / 100)
        if res.success:
            d = drift(res, p)
            if d <= TARGET:
                return float(rtol), res.nfev, d
    return None


def main() -> int:
    p = HEAVY_TOP.defaults()
    t_sim, t_bare = overhead(p)
    ratio = t_sim / t_bare
    print("Heavy top (guide's gyroscope), 0-30 s, DOP853, rtol=1e-10, atol=1e-12, best of 9")
    print(f"  {'simulate':<12}{t_sim * 1e3:9.1f} ms")
    print(f"  {'solve_ivp':<12}{t_bare * 1e3:9.1f} ms")
    print(f"  {'ratio':<12}{ratio:9.3f}   (goal < {GOAL_RATIO})")
    print()
    print(f"Cheapest rtol holding energy and H_vertical to {TARGET:g} (relative) over 30 s, atol = rtol/100")
    print(f"  {'method':<8}{'rtol':>10}{'RHS evals':>12}{'drift':>11}")
    for method in ("RK45", "DOP853", "LSODA"):
        found = cheapest_rtol(method, p)
        if found is None:
            print(f"  {method:<8}{'not reached by rtol = 1e-13':>33}")
        else:
            rtol, nfev, d = found
            print(f"  {method:<8}{rtol:>10.1e}{nfev:>12d}{d:>11.1e}")
    return 0 if ratio < GOAL_RATIO else 1


if __name__ == "__main__":
    raise SystemExit(main())
