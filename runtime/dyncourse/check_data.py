"""The public check data a released assignment carries, and how the student runtime reads it.

``dyncourse release`` writes :data:`FILENAME` beside each released assignment's notebooks.  For each
exercise it holds the spec (signature, answer form and tolerances, rubric, the released points), the
public cases, the reference's outputs on them and the outputs of each catalogued mistake on the same
cases -- data, never code.  :func:`dyncourse.check` judges from it, so the student's machine needs no
reference implementation.

The file records the release it belongs to and a digest of its content.  A file that was edited, or
that belongs to another release than the notebook being worked on, or to another runtime version,
is refused with a :class:`CheckDataError` that says what to do: a check never gives a verdict from
data it cannot trust.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from .exercise import Case, ExerciseSpec, case_from_json, spec_from_json
from .verdict import read_values

__all__ = ["ENV_VAR", "FILENAME", "FORMAT", "CheckData", "CheckDataError", "PublicExercise", "candidates",
           "digest_of", "load", "load_for"]

FILENAME = "dyncourse-checks.json"
"""Name of the check-data file beside a released assignment's notebooks."""
FORMAT = 1
"""Version of the file's layout this runtime reads."""
ENV_VAR = "DYNCOURSE_CHECK_DATA"
"""A check-data file, or a folder holding one, to use instead of the one beside the notebook."""


class CheckDataError(RuntimeError):
    """The check data is missing, edited, stale or unreadable; the message says what to do."""

    def _render_traceback_(self) -> list[str]:  # one line in a notebook, not a traceback
        return [f"{type(self).__name__}: {self}"]


def digest_of(body: dict) -> str:
    """SHA-256 of the canonical JSON of ``body`` (the file without its ``digest`` entry)."""
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class PublicExercise:
    """One exercise's public check data: spec, cases, right answers and named mistakes' answers."""

    spec: ExerciseSpec
    points: float
    cases: list[Case]
    reference: list[dict]
    mistakes: dict[str, list[dict] | None]

    @cached_property
    def expected(self) -> list:
        """The right answers, read through the exercise's forms."""
        return read_values(self.spec, self.cases, self.reference)

    @cached_property
    def mistake_values(self) -> dict[str, list | None]:
        """Each mistake's answers, read through the exercise's forms."""
        return {name: None if outs is None else read_values(self.spec, self.cases, outs)
                for name, outs in self.mistakes.items()}


@dataclass(frozen=True)
class CheckData:
    """A released assignment's check data (see the module docstring)."""

    path: Path
    assignment: str
    release: str
    registry: str
    exercises: dict[str, dict]

    def exercise(self, function: str) -> PublicExercise:
        """The public data of exercise ``function``."""
        if function not in self.exercises:
            raise CheckDataError(f"the check data of {self.assignment} ({self.path}) has no exercise called "
                                 f"{function!r}; it has {', '.join(sorted(self.exercises))}")
        return _public(self.path, function, self.exercises[function])


_CACHE: dict[tuple, CheckData] = {}
_PUBLIC: dict[tuple, PublicExercise] = {}


def _public(path: Path, function: str, entry: dict) -> PublicExercise:
    key = (str(path), function, id(entry))
    if key not in _PUBLIC:
        _PUBLIC[key] = PublicExercise(spec=spec_from_json(entry["spec"]), points=float(entry["points"]),
                                      cases=[case_from_json(c) for c in entry["cases"]],
                                      reference=entry["reference"], mistakes=entry["mistakes"])
    return _PUBLIC[key]


def candidates(start: Path | None = None) -> list[Path]:
    """The check-data files to look in, best first.

    :data:`ENV_VAR`, when set, names a file, a folder holding one, or a folder of released assignments
    (``release/``, each with its own file).  Otherwise: the first :data:`FILENAME` in the working
    folder or one of its parents -- the kernel of a notebook runs in the notebook's folder.
    """
    override = os.environ.get(ENV_VAR)
    if override:
        path = Path(override)
        if path.is_dir():
            return [path / FILENAME] if (path / FILENAME).is_file() else sorted(path.glob(f"*/{FILENAME}"))
        return [path]
    here = (start or Path.cwd()).resolve()
    for folder in (here, *here.parents):
        if (folder / FILENAME).is_file():
            return [folder / FILENAME]
    return []


def load_for(function: str) -> CheckData:
    """The check data that holds exercise ``function`` (see :func:`candidates` for where it is looked for)."""
    found = candidates()
    if not found:
        where = os.environ.get(ENV_VAR) or Path.cwd()
        raise CheckDataError(f"no {FILENAME} found (looked in {where} and the folders above): open the notebook "
                             "from the folder the assignment was released or fetched into, or ask your instructor "
                             "for the file")
    loaded = [load(path) for path in found]
    for data in loaded:
        if function in data.exercises or len(found) == 1:
            return data
    raise CheckDataError(f"no exercise called {function!r} in the check data of "
                         f"{', '.join(d.assignment for d in loaded)} (in {found[0].parent.parent})")


def _notebook_release() -> tuple[str, str] | None:
    """The release id stamped in the notebook this kernel runs, when the server names it."""
    name = os.environ.get("JPY_SESSION_NAME")
    if not name or not name.endswith(".ipynb"):
        return None
    try:
        with open(name, encoding="utf-8") as fh:
            meta = json.load(fh).get("metadata", {})
    except (OSError, ValueError):
        return None
    release = (meta.get("dyncourse") or {}).get("release") if isinstance(meta, dict) else None
    return (name, release) if isinstance(release, str) else None


def load(path: Path) -> CheckData:
    """Read and verify a check-data file (cached while the file is unchanged).

    Raises
    ------
    CheckDataError
        When the file is missing, unreadable, of another format, edited since it was written, or of
        another release than the notebook this kernel runs.
    """
    path = Path(path)
    try:
        stat = path.stat()
    except OSError as exc:
        raise CheckDataError(f"cannot read the check data {path}: {exc.strerror}") from None
    key = (str(path), stat.st_mtime_ns, stat.st_size)
    if key not in _CACHE:
        _CACHE.clear()
        _CACHE[key] = _read(path)
    data = _CACHE[key]
    stamped = _notebook_release()
    if stamped and stamped[1] != data.release:
        raise CheckDataError(f"this notebook ({Path(stamped[0]).name}) belongs to release {stamped[1]}, but the "
                             f"check data beside it ({path}) to release {data.release}: fetch the assignment "
                             "again, or ask your instructor which one is current")
    return data


def _read(path: Path) -> CheckData:
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise CheckDataError(f"the check data {path} cannot be read ({type(exc).__name__}): fetch the "
                             "assignment again") from None
    if not isinstance(raw, dict) or raw.get("format") != FORMAT:
        got = raw.get("format") if isinstance(raw, dict) else None
        raise CheckDataError(f"the check data {path} has format {got!r}, and this runtime reads format {FORMAT}: "
                             "install the runtime version the course asks for, or fetch the assignment again")
    body = {k: v for k, v in raw.items() if k != "digest"}
    if raw.get("digest") != digest_of(body):
        raise CheckDataError(f"the check data {path} has been changed since it was released, so it cannot be "
                             "trusted: fetch the assignment again (your notebook is not affected)")
    try:
        return CheckData(path=path, assignment=str(raw["assignment"]), release=str(raw["release"]),
                         registry=str(raw["registry"]), exercises=dict(raw["exercises"]))
    except (KeyError, TypeError) as exc:
        raise CheckDataError(f"the check data {path} lacks {exc}: fetch the assignment again") from None
