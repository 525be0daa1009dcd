"""One sealed run of a notebook's code: attempts, skipped statements, and the outcome (:func:`run_sealed`)."""

from __future__ import annotations

import os
import secrets
import shutil
import tempfile
from pathlib import Path

from . import zygote as zygotes
from .cover import seal_spec
from .figures import FIGURE_DPI, MAX_FIGURE_BYTES, MAX_FIGURE_PIXELS, MAX_FIGURES, FigureBox
from .interpreter import interpreter
from .isolation import SANDBOX_UIDS, require_isolation
from .limits import Limits, SandboxOutcome
from .process import SandboxProcess, process_start, stage_runtime, sweep_stale_sandboxes
from .reports import MAX_RESULTS, clean_output

__all__ = ["run_sealed"]


def run_sealed(cells: list[str], calls: list[dict], *, limits: Limits | None = None,
               hidden=(), sealed: bool | None = None, python: str | os.PathLike | None = None) -> SandboxOutcome:
    """Run student ``cells`` in a sealed subprocess and collect the outputs of ``calls``.

    Parameters
    ----------
    cells : list of str
        The student's code cells, in notebook order.
    calls : list of dict
        ``{"exercise": id, "function": name, "cases": [{"kind": ..., "args": [...]}, ...]}``.
    limits : Limits, optional
    hidden : iterable of path-like
        Further folders to hide (the submissions and output folders, the gradebook's folder).
    sealed : bool, optional
        Force namespaces on or off (default: on where available; where none are, the run is refused
        unless ``limits.allow_unsealed``).
    python : path, optional
        The interpreter of a student environment to run the cells with (default
        ``$DYNCOURSE_STUDENT_PYTHON``, else the grader's own); see :func:`interpreter`.

    Returns
    -------
    SandboxOutcome

    Raises
    ------
    SandboxUnavailable
        When no isolation can be had and running unsealed was not allowed (or sealing was forced).
    """
    limits = limits or Limits()
    interp = interpreter(python)
    if sealed is None:
        mode = require_isolation(limits)
    elif sealed:
        mode = require_isolation(Limits())
    else:
        mode = None
    sealed = mode is not None
    outcome = SandboxOutcome(isolation=mode or "none")
    pending = {c["exercise"]: c for c in calls}
    n_cases = {c["exercise"]: len(c["cases"]) for c in calls}
    uid = SANDBOX_UIDS.start + secrets.randbelow(len(SANDBOX_UIDS)) if mode == "namespaces" else None
    spent, results_bytes = 0.0, 0
    skip: set[tuple[int, int | None]] = set()  # statements (cell, index) that hung or crashed
    figures = FigureBox(outcome, len(cells))
    zygote = zygotes.shared(interp, mode)
    sweep_stale_sandboxes()
    parent = Path(tempfile.mkdtemp(prefix="dyncourse-sbx-"))
    (parent / "owner").write_text(f"{os.getpid()} {process_start(os.getpid())}")
    try:
        for _attempt in range(limits.max_reruns + 1):
            if not pending and _attempt > 0:
                break
            budget = limits.total_seconds - spent
            if budget <= 0:
                break
            workdir = parent / f"run{_attempt}"
            workdir.mkdir()
            (workdir / "home").mkdir()  # mount point of the private writable tmpfs
            job = {
                "preload": ["numpy"],
                "cells": cells,
                "skip": sorted(skip, key=lambda ij: (ij[0], -1 if ij[1] is None else ij[1])),
                "calls": list(pending.values()),
                "figures": {"left": MAX_FIGURES, "dpi": FIGURE_DPI, "pixels": MAX_FIGURE_PIXELS,
                            "bytes": MAX_FIGURE_BYTES},
            }
            run = None
            if zygote is not None:
                try:
                    run = SandboxProcess(dict(job, seal=seal_spec(workdir, hidden, limits, sealed, uid, interp,
                                                                  exposed=(zygote.lib,))),
                                         workdir, limits, mode, interp.executable, zygote=zygote)
                except zygotes.ZygoteUnavailable:
                    zygotes.discard(zygote)
                    zygote = None
            if run is None:  # a fresh interpreter of its own, with its own copy of the runtime
                lib = stage_runtime(workdir)
                job.update(path=[str(lib), *interp.site], seal=seal_spec(workdir, hidden, limits, sealed, uid, interp))
                run = SandboxProcess(job, workdir, limits, mode, interp.executable)
            figures.new_attempt()
            finished, stop = False, None
            try:
                for kind, payload in run.events(budget):
                    if kind == "refused":
                        (phase, why) = payload
                        if phase[0] == "call" and phase[1] in pending:
                            pending.pop(phase[1])
                            outcome.failures[phase[1]] = ("error", f"calling the function sent the grader {why}, "
                                                                   "which was refused unread")
                        continue
                    if kind != "msg":
                        stop = (kind, payload)
                        break
                    ev = payload["ev"]
                    if ev == "cell_end" and payload.get("error"):
                        outcome.cell_errors[payload["i"]] = str(payload["error"])[:500]
                    elif ev == "figure" and run.phase[0] == "cell" and run.phase[1] == payload.get("i"):
                        figures.offer(payload)  # for feedback only: no check reads it
                    elif ev == "result" and payload["ex"] in pending and run.phase == ("call", payload["ex"]):
                        ex = payload["ex"]
                        pending.pop(ex)
                        outs = payload.get("outputs")
                        results_bytes += run.line_bytes
                        if results_bytes > MAX_RESULTS:
                            outcome.failures[ex] = ("error", f"the function's outputs were refused unread: the "
                                                             f"notebook's outputs passed {MAX_RESULTS // 1024**2} "
                                                             f"MiB in all")
                        elif payload.get("missing"):
                            outcome.missing.add(ex)
                        elif isinstance(outs, list):
                            outcome.outputs[ex] = [clean_output(o) for o in outs[: n_cases[ex] + 1]]
                        else:
                            outcome.outputs[ex] = []
                    elif ev == "done" and not pending:  # a "done" while exercises are pending is forged
                        finished = True
                        break
            finally:
                run.kill()
                spent += run.student_seconds()
                tail = run.stderr_tail() if stop is not None and stop[1][0] == "boot" else ""
                run.close()
                shutil.rmtree(workdir, ignore_errors=True)
            if finished or not pending:
                break
            kind, phase = stop
            if kind == "budget":
                break
            what = {"timeout": "ran out of time", "eof": "ended the interpreter",
                    "flood": "flooded the report channel"}[kind]
            status = "timeout" if kind == "timeout" else "crashed"
            if phase[0] == "boot":
                outcome.boot_error = f"the sandbox did not start: {tail[-300:] or what}"
                break
            if phase[0] == "cell" and isinstance(phase[1], int):
                i, j, line = phase[1], phase[2], phase[3]
                skip.add((i, j))
                where = f"cell {i}" if j is None else f"the statement at line {line or '?'} of cell {i}"
                outcome.skipped_cells[i] = f"{where} {what} and was skipped"
            elif phase[0] == "call" and phase[1] in pending:
                pending.pop(phase[1])
                outcome.failures[phase[1]] = (status, f"calling the function {what}")
            else:
                # Died between reports (e.g. a background thread or a signal): try once more as is.
                if _attempt >= 1:
                    break
        over_budget = spent >= limits.total_seconds
        for ex in pending:
            if ex in outcome.failures:
                continue
            if outcome.boot_error:
                outcome.failures[ex] = ("error", outcome.boot_error)
            elif over_budget:
                outcome.failures[ex] = ("timeout", f"the notebook's code used up its time budget of "
                                                   f"{limits.total_seconds:g} s before this function was checked")
            else:
                outcome.failures[ex] = ("crashed", "the student's code kept crashing the sandbox")
    finally:
        shutil.rmtree(parent, ignore_errors=True)
    return outcome
