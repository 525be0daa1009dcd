"""Sealed execution of student code: a fresh, limited subprocess that only returns data.

The grader never imports, calls or trusts student code.  :func:`run_sealed` starts
``autograder/sandbox/child.py`` in a throw-away working directory with

* private mount, network, PID, IPC and UTS namespaces (``unshare``): as root directly, and for a
  grader without root (the instructor's own user on a hub) inside an unprivileged user namespace
  (``unshare --user --map-root-user``).  The project's source tree (reference answers, source
  notebooks), ``/tmp``, ``/home``, ``/root``, every top-level folder that is not part of the
  system (other checkouts, ``/opt``, ``/srv``, ``/var`` ...), the submissions, the output folder
  (the ledger, grades.csv, the gradebook) and wherever the ``course``, ``autograder`` and
  ``widgets`` packages are installed are covered by empty read-only filesystems; only the virtual
  environment, the Python installation and the sandbox's own folder stay visible, read-only, as is
  the rest of the root filesystem; the host's top-level files and every setuid or setgid program
  are covered by an empty unreadable file; there is no network interface, no other process to see
  or signal, and no System V IPC object that outlives the sandbox or reaches another one;
* the only writable place is a small private ``tmpfs`` (the working and home folder), so graded code
  cannot fill the grader's disk or leave files for another sandbox to find;
* privileges dropped, after sealing: every capability (the bounding set too), to a user id of its
  own as root (from :data:`SANDBOX_UIDS`, group ``nogroup``, so the process limit, signals and
  kernel keyrings are this sandbox's alone), no-new-privileges, and a seccomp filter that denies
  the system calls grading never needs (``ptrace``, ``mount``, ``unshare``, ``setns``, ``keyctl``,
  ``bpf``, ``perf_event_open``, module loading ...: see ``child.DENIED_SYSCALLS``), so
  the covers cannot be lifted;
* where no isolation can be had (no user namespaces, no ``unshare``), no grading unless the
  instructor asks for it explicitly (:class:`SandboxUnavailable`, ``dyncourse grade
  --allow-unsealed``, with a warning that says what is exposed: :func:`unsealed_warning`);
* limits on CPU time, address space, file size, processes and open files, plus wall-clock deadlines
  per cell and per exercise and a time budget for the whole notebook (reruns included), watched
  from here;
* a death signal at every link (grader worker -> ``unshare`` -> the sandbox), so nothing of the
  sandbox survives a grader killed mid-run; and when a run ends, the sandbox's PID namespace is
  killed as a whole, so no background process or forked child is left behind;
* only the student runtime (the ``dyncourse`` package: ``simulate``, ``Event``, the widgets, the
  formative check) importable, from a staged copy: the reference answers (``course``) and the grader
  (``autograder``) do not exist for graded code.

Cells run statement by statement: a top-level statement or an exercise that hangs or kills the
interpreter is skipped and the rest is run again, so a crash costs only the exercise it hit (a
``def`` followed by a runaway loop in the same cell still counts).  A report of ``done`` while
exercises are pending, or a result outside its exercise's calls, is ignored.  Everything that
comes back over the report channel is checked here before the grader reads it: the cost of
parsing a line is bounded before it is parsed (its size, the number of values and objects in it and
its nesting depth, counted without building anything; a line over a bound is refused and, sent
while a function was being called, fails that exercise), lines that are not well-formed reports are
dropped, and each output is rebuilt from plain numbers and strings
(anything else arrives as "a malformed value"), so a forged report can claim outputs -- which are
then compared with the reference like any other -- but cannot crash or mislead the grader.  The
figures a cell draws come back too, for feedback only: each is kept only as a real PNG within bounds
of size and number (:func:`png_problem`, :class:`_FigureBox`), and no check ever reads one.

Runs are forked by a zygote (:mod:`~autograder.sandbox.zygote`): one interpreter per grader that has
imported the course's libraries once, so that a run costs a fork instead of an interpreter start and
its imports.  The zygote never runs student code; each fork makes its own namespaces and seals itself
as above, so nothing one run changes reaches the next.

The package, one idea a module: :mod:`~autograder.sandbox.run` (one run, its attempts and outcome),
:mod:`~autograder.sandbox.process` (one subprocess under deadlines), :mod:`~autograder.sandbox.child`
(the program inside), :mod:`~autograder.sandbox.isolation` (what this machine can seal with),
:mod:`~autograder.sandbox.cover` (what is covered), :mod:`~autograder.sandbox.interpreter` (which Python
runs the code), :mod:`~autograder.sandbox.reports` (the report channel and output rebuilding),
:mod:`~autograder.sandbox.figures` (the student's figures, for feedback),
:mod:`~autograder.sandbox.zygote` (the pre-loaded interpreter runs are forked from) and
:mod:`~autograder.sandbox.limits` (limits and outcome).
"""

from __future__ import annotations

from .interpreter import STUDENT_PYTHON_VAR, Interpreter, interpreter
from .isolation import SANDBOX_UIDS, SandboxUnavailable, isolation_level, unsealed_warning
from .limits import Limits, SandboxOutcome
from .run import run_sealed

__all__ = ["SANDBOX_UIDS", "STUDENT_PYTHON_VAR", "Interpreter", "Limits", "SandboxOutcome", "SandboxUnavailable",
           "interpreter", "isolation_level", "run_sealed", "unsealed_warning"]
