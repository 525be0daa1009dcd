"""The Python that runs graded code: the grader's own, or a student environment's."""

from __future__ import annotations

import functools
import json
import os
import subprocess
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from .isolation import SandboxUnavailable

__all__ = ["STUDENT_PYTHON_VAR", "Interpreter", "interpreter"]


STUDENT_PYTHON_VAR = "DYNCOURSE_STUDENT_PYTHON"
"""Environment variable naming the interpreter of a student environment to run graded code with."""


@dataclass(frozen=True)
class Interpreter:
    """The Python that runs graded code: its executable, environment prefixes and site-packages."""

    executable: str
    prefix: Path
    base_prefix: Path
    site: tuple[str, ...]

    @property
    def is_grader(self) -> bool:
        """Whether this is the grader's own interpreter (its environment also holds the instructor side)."""
        return self.prefix == Path(sys.prefix).resolve()


def interpreter(python: str | os.PathLike | None = None) -> Interpreter:
    """The interpreter graded code runs with: ``python``, else ``$DYNCOURSE_STUDENT_PYTHON``, else this one.

    A student environment (the student runtime installed alone, as on a student's machine or in a
    hub's student image) makes the sandbox hold exactly what the student had: its packages, and
    nothing of the grader's environment, which is covered.
    """
    chosen = python or os.environ.get(STUDENT_PYTHON_VAR)
    if not chosen:
        return Interpreter(sys.executable, Path(sys.prefix).resolve(), Path(sys.base_prefix).resolve(),
                           tuple(_site_paths()))
    return _describe_interpreter(str(chosen))


@functools.cache
def _describe_interpreter(python: str) -> Interpreter:
    probe = ("import json, sys, sysconfig; p = sysconfig.get_paths(); "
             "print(json.dumps([sys.executable, sys.prefix, sys.base_prefix, p['purelib'], p['platlib']]))")
    try:
        done = subprocess.run([python, "-I", "-c", probe], capture_output=True, text=True, timeout=60, check=True)
        executable, prefix, base, purelib, platlib = json.loads(done.stdout)
    except (OSError, subprocess.SubprocessError, ValueError) as exc:
        raise SandboxUnavailable(f"the student interpreter {python} cannot be run: {exc}") from None
    return Interpreter(executable, Path(prefix).resolve(), Path(base).resolve(),
                       tuple(dict.fromkeys(p for p in (purelib, platlib) if p)))


def _site_paths() -> list[str]:
    paths = sysconfig.get_paths()
    return [p for p in dict.fromkeys([paths["purelib"], paths["platlib"]]) if p]
