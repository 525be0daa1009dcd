"""``dyncourse validate``: does each assignment grade the way its author means?

For every assignment, through the real sealed pipeline:

* the instructor version (the source notebook, solutions in place) scores full marks on every
  auto-graded exercise;
* the released version (solutions replaced by stubs) scores zero on every one;

and, for every catalogued misconception, the exercise's checks take points off it (and say which
mistake it is).  Before any of that, the source notebooks' nbgrader metadata must agree with the
registry (:func:`metadata_findings`): every check cell grades a registered exercise of its assignment,
with positive points and nothing but its check call; when it does not, the pipeline is not run.
"""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import nbformat

from . import registry
from .check_cells import CHECK_PREFIX, check_cell_problem
from .checks import judge, run_locally
from .grading import grade_assignment, prepare_course
from .misconceptions import catalogue
from .nbgrader_course import COURSE_ROOT, assignment_ids
from .submission import released_layout

__all__ = ["Finding", "metadata_findings", "validate"]


@dataclass(frozen=True)
class Finding:
    """One line of the validation report."""

    assignment: str
    subject: str
    expectation: str
    ok: bool
    detail: str


def _instructor_copy(source: Path, released: Path, dest: Path) -> None:
    """The source notebook as a student would hand it in with every solution written: its check
    cells as released (nbgrader strips hidden tests from them, and a check cell that differs from the
    release would be put back and reported)."""
    nb = nbformat.read(source, as_version=4)
    layout = released_layout(nbformat.read(released, as_version=4))
    for cell in nb.cells:
        meta = cell.get("metadata", {}).get("nbgrader", {})
        gid = meta.get("grade_id") if isinstance(meta, dict) else None
        if gid in layout and not layout[gid].manual:
            cell.source = layout[gid].source
    nbformat.write(nb, dest)


def _pipeline_findings(assignment: str, root: Path, tmp: Path) -> list[Finding]:
    out = tmp / "out"
    release = prepare_course(assignment, out, source_root=root)
    subs = tmp / "subs"
    for who, folder in (("instructor", Path(root) / "source" / assignment), ("released", release)):
        dest = subs / who / assignment
        dest.mkdir(parents=True)
        for nb in folder.glob("*.ipynb"):
            if who == "instructor" and (release / nb.name).is_file():
                _instructor_copy(nb, release / nb.name, dest / nb.name)
            else:
                shutil.copy(nb, dest / nb.name)
    report = grade_assignment(assignment, subs, out, source_root=root, feedback=False)
    findings = []
    for row in report.rows:
        if row["status"] == "manual":
            continue
        score, top = float(row["score"] or 0), float(row["max_score"])
        if row["student_id"] == "instructor":
            ok = score == top
            findings.append(Finding(assignment, row["exercise"], "solution scores full marks", ok,
                                    f"{score:g}/{top:g} {row['status']}: {row['message'][:160]}"))
        else:
            ok = score == 0
            findings.append(Finding(assignment, row["exercise"], "released stub scores zero", ok,
                                    f"{score:g}/{top:g} {row['status']}"))
    graded = {r["exercise"] for r in report.rows if r["status"] != "manual"}
    for ex in registry.by_assignment(assignment):
        if ex.id not in graded:
            findings.append(Finding(assignment, ex.id, "has a check cell in the notebook", False,
                                    "the exercise is registered but no notebook grades it"))
    return findings


def metadata_findings(assignment: str, root: Path = COURSE_ROOT) -> list[Finding]:
    """Do the source notebooks of ``assignment`` and the registry agree?  One finding per check cell.

    A check cell (an auto-graded nbgrader cell ``test_<function>``) must name a registered exercise of
    ``assignment`` and pass :func:`autograder.release.check_cell_problem` (positive points, only the
    check call).  Registered exercises without a check cell are reported by the grading pipeline.
    """
    known = {ex.grade_id: ex for ex in registry.by_assignment(assignment)}
    findings = []
    for path in sorted((Path(root) / "source" / assignment).glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            meta = cell.get("metadata", {}).get("nbgrader", {})
            if not isinstance(meta, dict) or not meta.get("grade") or meta.get("solution"):
                continue
            gid = str(meta.get("grade_id", ""))
            where = f"{path.name}: {gid}"
            if cell.cell_type != "code" or not gid.startswith(CHECK_PREFIX):
                findings.append(Finding(assignment, where, "check cell matches the registry", False,
                                        "an auto-graded cell must be a code cell named test_<function>"))
            elif gid not in known:
                findings.append(Finding(
                    assignment, where, "check cell matches the registry", False,
                    f"no exercise {gid[len(CHECK_PREFIX):]} is registered for {assignment}: declare it in "
                    "autograder/exercises/, or remove the check cell"))
            else:
                problem = check_cell_problem(cell)
                findings.append(Finding(assignment, where, "check cell matches the registry", problem is None,
                                        problem or f"{meta['points']:g} points"))
    return findings


def _misconception_findings(assignment: str, seed: int = 7) -> list[Finding]:
    findings = []
    known = catalogue()
    for ex in registry.by_assignment(assignment):
        cases = ex.make_cases(seed)
        for m in known.get(ex.function, []):
            result = judge(ex, cases, run_locally(m.implementation, cases), seed=seed, figure=False)
            named = result.misconception == m.name
            ok = result.score < result.max_score
            findings.append(Finding(
                assignment, f"{ex.id}: {m.name}", "misconception loses points", ok,
                f"{result.score:g}/{result.max_score:g}" + (", recognised by name" if named else
                                                            f", reported as: {result.misconception}")))
    return findings


def validate(assignments=None, root: Path = COURSE_ROOT) -> list[Finding]:
    """Validate ``assignments`` (all when none is named) and return every finding."""
    chosen = list(assignments) if assignments else assignment_ids(root)
    findings: list[Finding] = []
    for assignment in chosen:
        metadata = metadata_findings(assignment, root)
        findings += metadata
        if all(f.ok for f in metadata):  # a refused check cell would stop the release the pipeline needs
            with tempfile.TemporaryDirectory(prefix=f"dyncourse-validate-{assignment}-") as tmp:
                findings += _pipeline_findings(assignment, root, Path(tmp))
        findings += _misconception_findings(assignment)
    return findings
