"""Does the student runtime hold a working answer to any graded exercise?

The probe walks every module of the ``dyncourse`` package, collects each plain function it defines
(module functions, static and class methods), and calls every one whose signature takes an
exercise's arguments on that exercise's sampled cases from a private seed -- the kind of case the
grader uses, not the public ones whose answers the check data ships, and the only kind that can earn
points (the rubric gives nothing without a right sampled case).  Each run is judged by the grader's
own :func:`dyncourse.verdict.judge_outputs` against the reference's values.  A callable that earns
any points is a leak: a student could paste it.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import signal
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass

PRIVATE_SEED = 918_273  # any seed other than the public one (autograder.public_checks.PUBLIC_SEED)
SAMPLED_CASES = 6  # of the private sampled cases, per exercise
# A call that takes longer is stopped (an answer takes milliseconds); it and its later cases count as wrong.
CALL_SECONDS = 0.25


@dataclass(frozen=True)
class Finding:
    """A callable that scored on an exercise."""

    callable: str
    exercise: str
    score: float
    max_score: float


def runtime_modules(package: str = "dyncourse") -> list:
    """Every module of ``package``, imported."""
    root = importlib.import_module(package)
    mods = [root]
    for info in pkgutil.walk_packages(root.__path__, prefix=package + "."):
        mods.append(importlib.import_module(info.name))
    return mods


def _instance(cls):
    """``cls()`` when it can be built without arguments (a model with its defaults), else None."""
    try:
        return _bounded(cls, 20)()
    except BaseException:  # noqa: BLE001 - anything a constructor raises means "no default instance"
        return None


def callables_of(modules: Iterable) -> dict[str, Callable]:
    """The functions each module defines (not those it imports), by qualified name.

    Besides module functions and static and class methods, the methods of a default-built instance of
    every class that builds without arguments (``PendulumModel().some_method``) are included.
    """
    found: dict[str, Callable] = {}
    for mod in modules:
        for name, obj in vars(mod).items():
            if inspect.isfunction(obj) and obj.__module__ == mod.__name__:
                found[f"{mod.__name__}.{name}"] = obj
            elif inspect.isclass(obj) and obj.__module__ == mod.__name__:
                for attr, member in vars(obj).items():
                    if isinstance(member, staticmethod):
                        found[f"{mod.__name__}.{name}.{attr}"] = member.__func__
                    elif isinstance(member, classmethod):
                        found[f"{mod.__name__}.{name}.{attr}"] = getattr(obj, attr)
                if not any(inspect.isfunction(m) and not a.startswith("__") for a, m in vars(obj).items()):
                    continue
                instance = _instance(obj)
                if instance is None:
                    continue
                for attr, member in vars(obj).items():
                    if inspect.isfunction(member) and not attr.startswith("__"):
                        found[f"{mod.__name__}.{name}().{attr}"] = getattr(instance, attr)
    return found


def takes(fn: Callable, n: int) -> bool:
    """Whether ``fn`` accepts ``n`` positional arguments."""
    try:
        inspect.signature(fn).bind(*range(n))
    except (TypeError, ValueError):
        return False
    return True


class _Slow(Exception):
    pass


def _bounded(fn: Callable, seconds: float = CALL_SECONDS) -> Callable:
    """``fn`` stopped after :data:`CALL_SECONDS` per call; once stopped, every later call raises at once.

    A stopped call raises, so it counts as a wrong answer; so do the later ones, which keeps a slow
    function (a widget simulating for seconds) from costing seconds on every case.
    """
    stopped = []

    def alarm(signum, frame):
        stopped.append(True)
        raise _Slow(f"took longer than {seconds} s")

    def wrapper(*args, **kwargs):
        if stopped:
            raise _Slow("stopped earlier")
        old = signal.signal(signal.SIGALRM, alarm)
        signal.setitimer(signal.ITIMER_REAL, seconds)
        try:
            return fn(*args, **kwargs)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
    return wrapper


def probe(candidates: dict[str, Callable], exercises, seed: int = PRIVATE_SEED) -> tuple[list[Finding], int]:
    """Judge every candidate on every exercise whose arguments it takes.

    Returns
    -------
    findings : list of Finding
        The (callable, exercise) pairs that earned points.
    tried : int
        How many pairs were run and judged.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from autograder.checks import reference_values, run_locally
    from dyncourse.verdict import judge_outputs

    findings, tried = [], 0
    for ex in exercises:
        if not ex.arg_names:  # a written answer: nothing to call
            continue
        # Points need a right sampled case (the rubric's gate), so the sampled cases decide; a few suffice.
        cases = [c for c in ex.make_cases(seed) if c.group == "sampled"][:SAMPLED_CASES]
        expected = reference_values(ex, cases)
        for name, fn in candidates.items():
            if not takes(fn, len(ex.arg_names)):
                continue
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                outputs = run_locally(_bounded(fn), cases)
            plt.close("all")
            result = judge_outputs(ex, cases, outputs, expected, {}, figure=False)
            tried += 1
            if result.score > 0:
                findings.append(Finding(name, ex.id, result.score, result.max_score))
    return findings, tried
