"""One student's submission of one assignment, graded: run sealed, judged, rows and autograded notebooks out.

Runs in a worker process of its own (:mod:`autograder.grading.pool`) and returns plain data; the main
process records it (:mod:`autograder.grading.ledger`).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import nbformat

from .. import registry
from ..checks import CheckResult, calls_for, judge
from ..grader_notes import insert_grader_notes
from ..safe_text import clean_line, printable_name
from ..sandbox import Limits, run_sealed
from ..submission import SubmissionError, inspect, read_notebook, released_layout
from .autograded import autograded_notebook, figure_outputs
from .report import InfrastructureError

__all__ = ["grade_submission", "judge_answer", "result_row"]


def grade_submission(task: dict) -> dict:
    """Grade one student's submission of one assignment; returns plain data for the main process."""
    # Library warnings raised while the reference is evaluated (e.g. python-control's remark on direct
    # feedthrough) say nothing about the student; keep the grader's output to its own messages.
    warnings.simplefilter("ignore")
    exercises = {ex.grade_id: ex for ex in registry.by_assignment(task["assignment"])}
    limits = Limits(**task.get("limits", {}))
    rows, grades, autograded, notes = [], {}, {}, []
    for nb_name, released_path in task["notebooks"].items():
        released = nbformat.read(released_path, as_version=4)
        layout = released_layout(released)
        folder = Path(task["submission"])
        path = folder / f"{nb_name}.ipynb"
        results: dict[str, CheckResult] = {}
        figures: dict[int, list] = {}
        try:
            if folder.resolve() != folder.absolute():
                raise SubmissionError("error", f"the submission folder {folder.name} is (or is inside) a "
                                               "symbolic link; submit the notebook itself")
            submitted = read_notebook(path)
            insp = inspect(submitted, released)
        except SubmissionError as exc:
            submitted, insp = None, None
            for gid, cell in layout.items():
                ex = exercises.get(gid)
                results[gid] = CheckResult(ex.id if ex else gid, 0.0, cell.points, exc.status, exc.message)
        if insp is not None:
            todo = []
            for gid, cell in layout.items():
                ex = exercises.get(gid)
                if cell.manual:
                    continue
                if ex is None:
                    results[gid] = CheckResult(gid, 0.0, cell.points, "error",
                                               f"no registered exercise for check cell {gid}")
                elif gid in insp.tampered:
                    results[gid] = CheckResult.zero(ex, "tampered", insp.tampered[gid], cell.points)
                else:
                    todo.append(ex)
            cases = {ex.id: ex.make_cases(task["seed"]) for ex in todo}
            outcome = run_sealed(insp.code_cells, [calls_for(ex, cases[ex.id]) for ex in todo],
                                 limits=limits, hidden=task.get("hidden", ()))
            if outcome.boot_error:  # nothing of the student's ran: their result is not known
                raise InfrastructureError(outcome.boot_error)
            if outcome.skipped_cells:
                notes.extend(clean_line(f"{nb_name}: {why}") for why in outcome.skipped_cells.values())
            figures = figure_outputs(outcome, insp.code_positions)  # shown in feedback, never scored
            for ex in todo:
                # the released cell's points (the instructor's, from the source notebook) are the maximum
                top = layout[ex.grade_id].points
                if ex.id in outcome.failures:
                    status, message = outcome.failures[ex.id]
                    results[ex.grade_id] = CheckResult.zero(ex, status, message, top)
                elif ex.id in outcome.missing or ex.id not in outcome.outputs:
                    hint = _missing_hint(ex, outcome)
                    results[ex.grade_id] = CheckResult.zero(ex, "missing", hint, top)
                else:
                    results[ex.grade_id] = judge_answer(ex, cases[ex.id], outcome.outputs[ex.id], task["seed"], top)
            # points put back from the release cost nothing; the instructor is told (ledger notes, grades.csv)
            notes.extend(clean_line(f"{nb_name}: {why}") for why in insp.restored.values())
            for gid, cell in layout.items():
                if cell.manual and gid in insp.tampered:
                    results[gid] = CheckResult(gid, 0.0, cell.points, "tampered", insp.tampered[gid])
        for gid, cell in layout.items():
            res = results.get(gid)
            # export matches a manual row by its exact message: its note goes to the ledger only
            restored = f" Note: {insp.restored[gid]}." if insp is not None and gid in insp.restored else ""
            if cell.manual and (res is None or res.status not in ("tampered", "error", "missing")):
                rows.append(result_row(task, nb_name, gid, None, cell.points, "manual", "waits for a person"))
                grades[f"{nb_name}/{gid}"] = [None, True]
                continue
            rows.append(result_row(task, nb_name, res.exercise, res.score, res.max_score, res.status,
                             res.message + restored))
            grades[f"{nb_name}/{gid}"] = [res.score, False]
        graded_nb = autograded_notebook(submitted, released, layout, results, figures)
        # formgrader shows graders the model answer and rubric beside each written answer (not feedback)
        insert_grader_notes(graded_nb, Path(released_path).parents[2] / "source" / task["assignment"]
                            / f"{nb_name}.ipynb")
        autograded[nb_name] = nbformat.writes(graded_nb)
    return {"student": task["student"], "rows": rows, "grades": grades, "autograded": autograded,
            "notes": notes, "digest": task["digest"]}


def judge_answer(ex, cases, outputs, seed, points) -> CheckResult:
    """:func:`judge` out of ``points``, with a grader-side failure on one answer costing that answer, not the run."""
    try:
        return judge(ex, cases, outputs, seed=seed, points=points)
    except Exception as exc:  # noqa: BLE001 - whatever the outputs were, the other exercises go on
        return CheckResult.zero(ex, "error", f"the grader could not read this answer "
                                             f"({type(exc).__name__}: {str(exc)[:160]})", points)


def _missing_hint(ex, outcome) -> str:
    msg = f"{ex.function} is not defined: run-able code defining `def {ex.signature}:` was not found"
    errors = [e for e in outcome.cell_errors.values()]
    if errors:
        msg += f" (a cell raised {errors[0][:120]})"
    elif outcome.skipped_cells:
        msg += f" ({next(iter(outcome.skipped_cells.values()))})"
    return msg


def result_row(task, nb_name, exercise, score, max_score, status, message) -> dict:
    # The id is spelled out (escapes visible) and the message cleaned here, so that the ledger and
    # every table and CSV made from it hold only printable text, whatever a folder or exception held.
    return {
        "student_id": task.get("student_id") or printable_name(task["student"]),
        "assignment": task["assignment"],
        "notebook": nb_name,
        "exercise": clean_line(exercise),
        "score": "" if score is None else f"{score:g}",
        "max_score": f"{max_score:g}",
        "status": status,
        "message": " ".join(clean_line(message).split())[:500],
    }
