"""N students logging in and fetching at once, through a real JupyterHub, against one student alone.

Run as root (``python benchmarks/hub_logins.py [--n 10] [--n 50]``; each ``--n`` is one round, on a
fresh hub).  It makes a throwaway class with ``tests/hub/hub_client.py`` (Unix accounts with the test
mark, the course, the roster, nbgrader's exchange with ``00-simulation`` released, a running hub on
127.0.0.1), then:

1. **alone**: one student logs in on the login page, starts their server, waits until the hub says it
   is ready, and fetches the assignment through nbgrader's Assignments API;
2. **together**: N other students do the same at the same moment (one thread each, released by a
   barrier).

For each it reports the login time, the time from pressing "log in" to a running server, and the fetch
latency (median and p95), and, with every server of the round running, the resident memory (RSS and
PSS, psutil) of one student's server (its processes: ``jupyterhub-singleuser`` as that user), of the
hub and of the proxy, next to the memory the machine has.  CPU is sampled while the round runs (the
machine's busy share, and the hub's own process).  The last lines name the limit that binds first.

Every account it creates is removed at the end, also when a round fails or is interrupted (Ctrl-C,
SIGTERM): the accounts carry the test mark, and ``hub_accounts.remove_test_accounts`` finds them.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import sys
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "hub"))
sys.path.insert(0, str(HERE.parent))

A = "00-simulation"
START_TIMEOUT = 180  # autograder/hub/config.py sets c.Spawner.start_timeout to this


def _p95(values: list[float]) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, int(round(0.95 * (len(values) - 1))))]


def _student_session(st, user: str, password: str) -> dict:
    """Log in, start the server, fetch: the seconds each step took (or the error)."""
    import requests
    from hub_client import login, start_server, token_for

    out = {"user": user}
    t0 = time.monotonic()
    try:
        session, r = login(st, user, password)
        assert r.status_code == 302, f"login: HTTP {r.status_code}"
        out["login"] = time.monotonic() - t0
        token = token_for(st, session, user)
        start_server(st, user, token, timeout=600)
        out["to_server"] = time.monotonic() - t0
        t1 = time.monotonic()
        r = requests.post(f"{st.url}/user/{user}/assignments/fetch", timeout=300,
                          headers={"Authorization": f"token {token}"},
                          data={"course_id": st.course_id, "assignment_id": A})
        assert r.status_code == 200 and r.json()["success"], f"fetch: HTTP {r.status_code} {r.text[:200]}"
        out["fetch"] = time.monotonic() - t1
    except Exception as exc:  # noqa: BLE001 - reported per student; the round goes on
        out["error"] = f"{type(exc).__name__}: {str(exc)[:300]}"
    return out


def _memory(users) -> dict:
    """RSS and PSS (MiB) of each user's processes, summed per user."""
    import pwd

    import psutil

    uids = {pwd.getpwnam(u).pw_uid: u for u in users}
    per = {u: {"rss": 0.0, "pss": 0.0, "procs": 0} for u in users}
    for proc in psutil.process_iter(["uids"]):
        try:
            uid = proc.info["uids"].real if proc.info["uids"] else None
            if uid in uids:
                full = proc.memory_full_info()
                entry = per[uids[uid]]
                entry["rss"] += full.rss / 2**20
                entry["pss"] += getattr(full, "pss", full.rss) / 2**20
                entry["procs"] += 1
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
    return per


def _proc_memory(pred) -> float:
    import psutil

    total = 0.0
    for proc in psutil.process_iter(["cmdline"]):
        try:
            if pred(" ".join(proc.info["cmdline"] or [])):
                total += proc.memory_info().rss / 2**20
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
    return total


class _CpuSampler(threading.Thread):
    """The machine's busy share (percent of all cores) and the hub process's, every 0.5 s."""

    def __init__(self, hub_pid: int | None):
        super().__init__(daemon=True)
        import psutil

        self.samples, self.hub, self.stop = [], [], threading.Event()
        self.hub_proc = psutil.Process(hub_pid) if hub_pid else None
        psutil.cpu_percent(None)
        if self.hub_proc:
            self.hub_proc.cpu_percent(None)

    def run(self):
        import psutil

        while not self.stop.wait(0.5):
            self.samples.append(psutil.cpu_percent(None))
            if self.hub_proc:
                try:
                    self.hub.append(self.hub_proc.cpu_percent(None))
                except psutil.NoSuchProcess:
                    pass


def _hub_pid(st) -> int | None:
    import psutil

    for proc in psutil.process_iter(["cmdline"]):
        cmd = " ".join(proc.info["cmdline"] or [])
        if "jupyterhub" in cmd and str(st.hub_dir / "jupyterhub_config.py") in cmd and "singleuser" not in cmd:
            return proc.pid
    return None


def _summary(label: str, results: list[dict]) -> dict:
    ok = [r for r in results if "error" not in r]
    row = {"label": label, "students": len(results), "failed": len(results) - len(ok)}
    for key in ("login", "to_server", "fetch"):
        vals = [r[key] for r in ok if key in r]
        if vals:
            row[key] = {"median": statistics.median(vals), "p95": _p95(vals), "max": max(vals)}
    return row


def _fmt(row: dict) -> str:
    parts = [f"{row['label']:>9} ({row['students']:>2} students, {row['failed']} failed)"]
    for key in ("login", "to_server", "fetch"):
        if key in row:
            v = row[key]
            parts.append(f"{key} {v['median']:6.2f} s median {v['p95']:6.2f} s p95")
    return " | ".join(parts)


def run_round(n: int) -> dict:
    """One round: a fresh hub, one student alone, then ``n`` together."""
    import psutil
    from hub_client import throwaway_class

    keys = [f"s{i:03d}" for i in range(n + 1)]
    t_setup = time.monotonic()
    with throwaway_class(keys, A) as cls:
        st, names, pw = cls["settings"], cls["names"], cls["passwords"]
        setup = time.monotonic() - t_setup
        hub_pid = _hub_pid(st)
        alone = _student_session(st, names[keys[0]], pw[keys[0]])
        mem_alone = _memory([names[keys[0]]])[names[keys[0]]]

        together: list[dict] = [None] * n  # type: ignore[list-item]
        barrier = threading.Barrier(n)

        def one(i: int):
            barrier.wait()
            together[i] = _student_session(st, names[keys[i + 1]], pw[keys[i + 1]])

        cpu = _CpuSampler(hub_pid)
        cpu.start()
        t0 = time.monotonic()
        threads = [threading.Thread(target=one, args=(i,)) for i in range(n)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        wall = time.monotonic() - t0
        cpu.stop.set()
        cpu.join()
        mem = _memory([names[k] for k in keys[1:]])
        hub_rss = _proc_memory(lambda c: "jupyterhub" in c and "singleuser" not in c and "-f" in c)
        proxy_rss = _proc_memory(lambda c: "configurable-http-proxy" in c)
        vm = psutil.virtual_memory()
        running = sum(1 for m in mem.values() if m["procs"])
        rss = [m["rss"] for m in mem.values() if m["procs"]]
        pss = [m["pss"] for m in mem.values() if m["procs"]]
        return {
            "n": n, "setup_seconds": setup, "wall_seconds": wall, "alone": _summary("alone", [alone]),
            "together": _summary("together", together),
            "errors": sorted({r["error"] for r in together if "error" in r})[:5] + ([alone["error"]] if "error" in alone
                                                                                 else []),
            "server_rss_alone_mib": mem_alone["rss"], "server_pss_alone_mib": mem_alone["pss"],
            "server_rss_mib": {"median": statistics.median(rss), "max": max(rss)} if rss else None,
            "server_pss_mib": {"median": statistics.median(pss), "max": max(pss)} if pss else None,
            "servers_running": running, "hub_rss_mib": hub_rss, "proxy_rss_mib": proxy_rss,
            "mem_total_mib": vm.total / 2**20, "mem_available_mib": vm.available / 2**20,
            "cpu_busy_percent": {"median": statistics.median(cpu.samples) if cpu.samples else 0.0,
                                 "share_above_90": (sum(s > 90 for s in cpu.samples) / len(cpu.samples)
                                                    if cpu.samples else 0.0)},
            "hub_cpu_percent_max": max(cpu.hub) if cpu.hub else None, "cores": os.cpu_count(),
        }


def _report(r: dict) -> None:
    print(f"\n== {r['n']} students at once (class set-up {r['setup_seconds']:.0f} s; round {r['wall_seconds']:.1f} s)")
    print(_fmt(r["alone"]))
    print(_fmt(r["together"]))
    if r["errors"]:
        print("  errors:", *r["errors"], sep="\n    ")
    a, t = r["alone"], r["together"]
    if "to_server" in a and "to_server" in t:
        print(f"  time to a running server: {t['to_server']['median'] / a['to_server']['median']:.1f}x alone (median), "
              f"{t['to_server']['p95'] / a['to_server']['median']:.1f}x (p95)")
    if "fetch" in a and "fetch" in t:
        print(f"  fetch latency: {t['fetch']['median'] / a['fetch']['median']:.1f}x alone (median), "
              f"{t['fetch']['p95'] / a['fetch']['median']:.1f}x (p95)")
    if r["server_rss_mib"]:
        print(f"  memory per student server: RSS {r['server_rss_mib']['median']:.0f} MiB median "
              f"(alone {r['server_rss_alone_mib']:.0f}), PSS {r['server_pss_mib']['median']:.0f} MiB; "
              f"{r['servers_running']} servers running; hub {r['hub_rss_mib']:.0f} MiB, "
              f"proxy {r['proxy_rss_mib']:.0f} MiB")
    print(f"  machine: {r['cores']} cores, CPU busy {r['cpu_busy_percent']['median']:.0f}% median during the round "
          f"({100 * r['cpu_busy_percent']['share_above_90']:.0f}% of samples above 90%); hub process max "
          f"{r['hub_cpu_percent_max'] or 0:.0f}% of one core; memory {r['mem_available_mib']:.0f} of "
          f"{r['mem_total_mib']:.0f} MiB available with every server up")
    pss = (r["server_pss_mib"] or {}).get("median") or 0
    if pss:
        fit = (r["mem_available_mib"] + r["servers_running"] * pss) / pss
        print(f"  memory would hold about {fit:.0f} idle student servers of {pss:.0f} MiB (PSS) each")
    if "to_server" in t:
        # every start shares the cores: the wait grows with how many start at once, up to the spawner's timeout
        print(f"  at this rate {START_TIMEOUT} s (c.Spawner.start_timeout) is reached with about "
              f"{r['n'] * START_TIMEOUT / t['to_server']['p95']:.0f} students starting at once")
    if r["cpu_busy_percent"]["share_above_90"] > 0.5:
        print("  binds first: CPU -- server start-ups (a Python Jupyter server each) queue on the cores; "
              "memory is far from full")
    elif (r["hub_cpu_percent_max"] or 0) > 90:
        print("  binds first: the hub's single process (one core)")
    else:
        print("  binds first: neither CPU nor memory was saturated in this round")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, action="append", help="students at once (repeatable; default 10)")
    ap.add_argument("--json", default=None, metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args(argv)
    if os.geteuid() != 0:
        print("hub_logins: needs root (it creates Unix accounts and runs servers as them)", file=sys.stderr)
        return 2
    from hub_accounts import why_skip

    if why_skip():
        print(f"hub_logins: {why_skip()}", file=sys.stderr)
        return 2

    def on_term(signum, frame):  # the cleanup in throwaway_class runs on the way out
        raise SystemExit(f"stopped by signal {signum}")

    signal.signal(signal.SIGTERM, on_term)
    results = []
    for n in args.n or [10]:
        r = run_round(n)
        _report(r)
        results.append(r)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
