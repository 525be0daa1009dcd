"""Writing the public check data of a released assignment (see :mod:`dyncourse.check_data`).

For each exercise of the assignment: its spec, the points its released check cell carries (the
instructor's), the public cases (drawn from :data:`PUBLIC_SEED`, never the grader's private seed),
the reference's outputs on them and each catalogued mistake's outputs on the same cases.  Only
outputs leave the instructor side; no implementation does.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import nbformat

from dyncourse.check_data import FILENAME, FORMAT, digest_of
from dyncourse.exercise import case_json, spec_json

from . import registry
from .check_cells import CHECK_PREFIX
from .checks import mistake_outputs, reference_outputs
from .submission import released_layout

__all__ = ["PUBLIC_SEED", "registry_digest", "released_points", "write_check_data"]

PUBLIC_SEED = 2340
"""Seed of the public cases: the same for every student and every release, and never used for grading."""


def registry_digest() -> str:
    """A digest of every exercise's spec in the course (what the check data was built against)."""
    specs = [spec_json(ex) for ex in registry.all_exercises().values()]
    return hashlib.sha256(json.dumps(specs, sort_keys=True).encode()).hexdigest()[:16]


def released_points(folder: Path, notebooks: list | None = None) -> dict[str, float]:
    """The points of each check cell (``test_<function>``) in the released notebooks of ``folder``.

    ``notebooks`` (already read) saves reading them again; a check cell without points is left out,
    so that its exercise keeps the registry's default.
    """
    if notebooks is None:
        notebooks = [nbformat.read(p, as_version=4) for p in sorted(Path(folder).glob("*.ipynb"))]
    points = {}
    for nb in notebooks:
        for gid, cell in released_layout(nb).items():
            if not cell.manual and gid.startswith(CHECK_PREFIX) and cell.points:
                points[gid.removeprefix(CHECK_PREFIX)] = cell.points
    return points


def build_check_data(assignment: str, points: dict[str, float]) -> dict:
    """The check data of ``assignment`` (a JSON-able dict with its digest)."""
    exercises = {}
    for ex in registry.by_assignment(assignment):
        cases = ex.make_cases(PUBLIC_SEED)
        exercises[ex.id] = {
            "spec": spec_json(ex),
            "points": float(points.get(ex.id, ex.points)),
            "cases": [{**case_json(c), "group": c.group, "label": c.label} for c in cases],
            "reference": reference_outputs(ex, cases),
            "mistakes": mistake_outputs(ex, cases),
        }
    content = {"format": FORMAT, "assignment": assignment, "registry": registry_digest(), "exercises": exercises}
    body = {**content, "release": digest_of(content)[:16],
            "released": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    return {**body, "digest": digest_of(body)}


def write_check_data(folder: Path, assignment: str) -> Path:
    """Write :data:`~dyncourse.check_data.FILENAME` into a release folder and stamp its notebooks.

    Each released notebook gets ``metadata.dyncourse.release``, the release id of the data, so that a
    notebook and check data of different releases are told apart in the student's kernel.

    Returns
    -------
    Path
        The file written.
    """
    folder = Path(folder)
    paths = sorted(folder.glob("*.ipynb"))
    notebooks = [nbformat.read(p, as_version=4) for p in paths]
    data = build_check_data(assignment, released_points(folder, notebooks))
    path = folder / FILENAME
    tmp = path.with_name(f".{FILENAME}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, allow_nan=True, separators=(",", ":")), encoding="utf-8")
    os.replace(tmp, path)
    for nb_path, nb in zip(paths, notebooks, strict=True):
        nb.metadata.setdefault("dyncourse", {})["release"] = data["release"]
        nbformat.write(nb, nb_path)
    return path
