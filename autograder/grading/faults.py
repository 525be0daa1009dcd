"""Faults injected on purpose, for the robustness tests: a worker killed, out of memory, a sandbox that cannot start."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["fault_hook"]


def fault_hook(student: str, memory_bytes: int) -> dict:
    """Fault injection for the robustness tests; returns overrides of the sandbox's limits.

    ``DYNCOURSE_FAULT`` holds ``;``-separated ``<kind>:<student>:<argument>`` (``*`` for every student):
    ``kill`` kills the worker, ``kill-once`` kills it once (the argument is a marker file), ``hog``
    makes the worker ask for more than its ``memory_bytes``, ``noboot`` gives the sandbox
    no time to start (a real boot failure of the sandbox).
    """
    overrides = {}
    for spec in filter(None, os.environ.get("DYNCOURSE_FAULT", "").split(";")):
        kind, who, *rest = spec.split(":", 2)
        if who not in (student, "*"):
            continue
        if kind == "kill-once":
            marker = Path(rest[0])
            if marker.exists():
                continue
            marker.write_text("killed once")
            os._exit(137)
        elif kind == "kill":
            os._exit(137)
        elif kind == "hog":
            # calloc'd and never touched: without a limit this costs address space only, not memory
            hog = bytes(memory_bytes + 256 * 1024**2)
            del hog
        elif kind == "noboot":
            overrides["boot_seconds"] = 1e-3
    return overrides
