"""The ``dyncourse`` command: the instructor's side of the course.

Run ``dyncourse --help`` for the list of commands and ``dyncourse COMMAND --help`` for each.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

__all__ = ["main"]


_DB_HELP = ("the gradebook's SQLAlchemy URL, e.g. postgresql+psycopg://grader@HOST/DB for one several graders share "
            "(password in ~/.pgpass or $PGPASSWORD, not here: `ps` shows the command line); default: "
            "$DYNCOURSE_DB_URL, else the one OUT was graded into, else SQLite in OUT (OUT/gradebook.db)")


def _course_root(args) -> Path:
    from .nbgrader_course import COURSE_ROOT

    return Path(args.course).resolve() if getattr(args, "course", None) else COURSE_ROOT


def _add_course_option(p) -> None:
    p.add_argument("--course", default=None, metavar="DIR",
                   help="nbgrader course root holding source/<assignment>/ (default: $DYNCOURSE_COURSE, else the "
                        "project's assignments/)")


def _cmd_release(args) -> int:
    from .release import release

    for folder in release(args.assignments, root=_course_root(args)):
        print(f"released {folder.name} -> {folder}")
    return 0


def _cmd_validate(args) -> int:
    from .validate import validate

    findings = validate(args.assignments, root=_course_root(args))
    bad = [f for f in findings if not f.ok]
    current = None
    for f in findings:
        if f.assignment != current:
            current = f.assignment
            print(f"\n{current}")
        if args.verbose or not f.ok:
            print(f"  [{'ok' if f.ok else 'FAIL'}] {f.subject}: {f.expectation} ({f.detail})")
    by = {}
    for f in findings:
        by.setdefault((f.assignment, f.expectation), [0, 0])[0 if f.ok else 1] += 1
    print("\nsummary")
    for (assignment, expectation), (ok, fail) in sorted(by.items()):
        print(f"  {assignment:24s} {expectation:34s} {ok} ok, {fail} failing")
    print(f"\n{len(findings) - len(bad)} of {len(findings)} expectations hold")
    return 1 if bad else 0


def _progress(done, total, student, text):
    print(f"[{done}/{total}] {student}: {text}", file=sys.stderr, flush=True)


def _cmd_grade(args) -> int:
    from .grading import GraderBusy, grade_assignment
    from .grading.dask_pool import ClusterUnavailable
    from .sandbox import SandboxUnavailable, isolation_level, unsealed_warning
    from .table import grade_table

    limits = {}
    if args.timeout:
        limits = {"total_seconds": args.timeout}
    if args.allow_unsealed and isolation_level() == "none":
        print(unsealed_warning(), file=sys.stderr, flush=True)
    if args.student_python:
        from .sandbox import STUDENT_PYTHON_VAR, interpreter

        python = str(Path(args.student_python).absolute())
        try:
            interpreter(python)
        except SandboxUnavailable as exc:
            print(f"dyncourse grade: {exc}", file=sys.stderr)
            return 4
        # The workers inherit it: every sandbox runs the student's cells with that interpreter.
        os.environ[STUDENT_PYTHON_VAR] = python
    try:
        report = grade_assignment(args.assignment, Path(args.submissions), Path(args.out), workers=args.workers,
                                  source_root=_course_root(args), db_url=args.db, feedback=not args.no_feedback,
                                  wait=args.wait, limits=limits, progress=None if args.quiet else _progress,
                                  allow_unsealed=args.allow_unsealed, scheduler=args.scheduler)
    except GraderBusy as exc:
        print(f"dyncourse grade: {exc}", file=sys.stderr)
        return 3
    except SandboxUnavailable as exc:
        print(f"dyncourse grade: {exc}", file=sys.stderr)
        return 4
    except ClusterUnavailable as exc:
        print(f"dyncourse grade: {exc}", file=sys.stderr)
        return 5
    print(grade_table(report.rows))
    print("\n" + report.summary())
    return 1 if report.not_graded else 0  # some submissions are still to be graded: not a finished run


def _cmd_feedback(args) -> int:
    from .grading.feedback import FEEDBACK_SECONDS, write_feedback
    from .nbgrader_course import gradebook_url
    from .safe_text import clean_line, printable_name

    out = Path(args.out).resolve()
    students = [args.student] if args.student else None
    if students is None:
        folder = out / "autograded"
        students = sorted(p.name for p in folder.iterdir() if (p / args.assignment).is_dir()) if folder.is_dir() else []
    results = write_feedback(out, args.assignment, students, gradebook_url(out, args.db),
                             args.workers or os.cpu_count() or 1, seconds_per_notebook=args.timeout or FEEDBACK_SECONDS)
    for student, ok, error in results:
        print(f"{printable_name(student)}: "
              + ("feedback written" if ok else f"FAILED, no feedback written: {clean_line(error.strip()[-300:])}"))
    return 1 if any(not ok for _, ok, _ in results) else 0


def _cmd_export(args) -> int:
    from .export import UngradedAnswers, export, summary

    canvas_ids = {}
    for spec in args.canvas_id:
        name, sep, cid = spec.partition("=")
        if not sep or not name or not cid.strip().isdigit():
            print(f"dyncourse export: --canvas-id wants ASSIGNMENT=ID (ID Canvas's number), not {spec!r}",
                  file=sys.stderr)
            return 2
        canvas_ids[name] = cid.strip()
    try:
        result = export(Path(args.out), fmt=args.format, to=Path(args.to) if args.to else None, db_url=args.db,
                        allow_ungraded=args.allow_ungraded, canvas_ids=canvas_ids)
    except UngradedAnswers as exc:
        print(exc.result.refresh_note)
        print(f"dyncourse export: refused: {exc}. Grade them (dyncourse lab --instructor --course {args.out}), "
              "or pass --allow-ungraded to export them as 0 of their points.", file=sys.stderr)
        return 1
    print(result.refresh_note)
    if result.pending:
        print(f"warning: {summary(result.pending)}; they count as 0 of their points in {result.path}",
              file=sys.stderr)
    else:
        print(summary(result.pending))
    print(f"wrote {result.path}")
    return 0


def _cmd_exercises(args) -> int:
    from .registry import all_exercises

    exercises = [ex for ex in all_exercises().values() if not args.assignment or ex.assignment == args.assignment]
    if args.json:
        print(json.dumps([ex.summary() for ex in exercises], indent=1))
        return 0
    current = None
    for ex in exercises:
        if ex.assignment != current:
            current = ex.assignment
            print(f"\n{current}")
        print(f"  {ex.signature:70s} {ex.points:g} pts  {ex.description}")
    return 0


def _cmd_lab(args) -> int:
    from .lab import lab_command

    cmd = lab_command(instructor=args.instructor, port=args.port, work=Path(args.work) if args.work else None,
                      dry_run=args.dry_run, root=_course_root(args),
                      student_env=Path(args.student_env) if args.student_env else None)
    if args.dry_run:
        print(" ".join(cmd))
    return 0


def _cmd_demo(args) -> int:
    from .demo import run_demo

    return run_demo(Path(args.out), workers=args.workers, db_url=args.db)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``dyncourse`` (one sub-command per instructor task)."""
    parser = argparse.ArgumentParser(
        prog="dyncourse",
        description="Engineering dynamics courseware: release, validate and grade the nbgrader assignments.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser("release", help="generate the student versions (nbgrader generate_assignment)",
                       description="Release assignments into assignments/release/<assignment>/ "
                                   "(all when none is named).")
    p.add_argument("assignments", nargs="*", metavar="ASSIGNMENT")
    _add_course_option(p)
    p.set_defaults(func=_cmd_release)

    p = sub.add_parser("validate", help="check that solutions, stubs and misconceptions grade as intended",
                       description="For each assignment: the solution scores full marks, the released stub scores "
                                   "zero, every catalogued misconception loses points.")
    p.add_argument("assignments", nargs="*", metavar="ASSIGNMENT")
    p.add_argument("-v", "--verbose", action="store_true", help="list every expectation, not only failures")
    _add_course_option(p)
    p.set_defaults(func=_cmd_validate)

    p = sub.add_parser("grade", help="grade a folder of submissions, sealed and in parallel",
                       description="Grade SUBMISSIONS/<student_id>/<ASSIGNMENT>/*.ipynb into OUT (an nbgrader course "
                                   "root): OUT/grades.csv, OUT/gradebook.db, OUT/autograded/, OUT/feedback/.")
    p.add_argument("assignment", metavar="ASSIGNMENT")
    p.add_argument("--submissions", required=True, metavar="DIR")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--workers", type=int, default=None, metavar="N", help="parallel workers (default: one per core)")
    p.add_argument("--db", default=None, metavar="URL", help=_DB_HELP)
    p.add_argument("--no-feedback", action="store_true", help="skip the feedback HTML")
    p.add_argument("--wait", action="store_true", help="wait for another grader on OUT instead of refusing")
    p.add_argument("--timeout", type=float, default=None, metavar="S", help="wall-clock limit per notebook run")
    p.add_argument("--student-python", default=None, metavar="PYTHON",
                   help="run the students' code with this interpreter, of an environment holding the student "
                        "runtime alone (e.g. .venv-student/bin/python): the sandbox then holds exactly what a "
                        "student's machine has (default: $DYNCOURSE_STUDENT_PYTHON, else the grader's own)")
    p.add_argument("--allow-unsealed", action="store_true",
                   help="where no sandbox isolation is available (no root and no user namespaces), grade anyway "
                        "with resource limits only; student code can then read the reference answers and "
                        "change any grade (a warning says what is exposed). Default: refuse, exit status 4")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="grade on the Dask cluster of this scheduler (tcp://HOST:8786, or a scheduler file) instead "
                        "of local workers; its workers need the instructor's environment, sandbox isolation and "
                        "these folders at the same paths (see deploy/dask.md). Exit status 5 if it cannot grade")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    _add_course_option(p)
    p.set_defaults(func=_cmd_grade)

    p = sub.add_parser("feedback", help="(re)write feedback HTML from the gradebook",
                       description="Run nbgrader generate_feedback (hidden tests cleared) for graded students.")
    p.add_argument("assignment", metavar="ASSIGNMENT")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--student", default=None)
    p.add_argument("--db", default=None, metavar="URL", help=_DB_HELP)
    p.add_argument("--workers", type=int, default=None, metavar="N", help="parallel workers (default: one per core)")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="seconds one notebook's feedback may take before it is stopped (default: 120)")
    p.set_defaults(func=_cmd_feedback)

    p = sub.add_parser("export", help="export grades (CSV, or a Canvas gradebook import)",
                       description="Export the gradebook of OUT, manual grades included, and bring the rows of "
                       "OUT/grades.csv that were graded or overridden in formgrader up to date with it. Refuses "
                       "(exit status 1) while written answers wait for a person, unless --allow-ungraded. Canvas "
                       "names and ids come from the roster (nbgrader db student import).")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--format", choices=("csv", "canvas"), default="csv")
    p.add_argument("--to", default=None, metavar="FILE")
    p.add_argument("--db", default=None, metavar="URL", help=_DB_HELP)
    p.add_argument("--allow-ungraded", action="store_true",
                   help="export although written answers wait for a person (they count as 0)")
    p.add_argument("--canvas-id", action="append", default=[], metavar="ASSIGNMENT=ID",
                   help="Canvas's id of an assignment, for its column header 'ASSIGNMENT (ID)' (repeatable)")
    p.set_defaults(func=_cmd_export)

    p = sub.add_parser("exercises", help="list the graded functions (the exercise registry)",
                       description="Every graded exercise: signature, points, answer form, rubric, misconceptions.")
    p.add_argument("--json", action="store_true")
    p.add_argument("--assignment", default=None)
    p.set_defaults(func=_cmd_exercises)

    p = sub.add_parser("lab", help="open the course in JupyterLab (student view; --instructor for authoring)",
                       description="Start JupyterLab on 127.0.0.1 and print its URL.")
    p.add_argument("--instructor", action="store_true", help="source notebooks, create-assignment and formgrader")
    p.add_argument("--port", type=int, default=8888)
    p.add_argument("--work", default=None, metavar="DIR", help="the student's working folder (default: work/)")
    p.add_argument("--dry-run", action="store_true", help="prepare the folders and print the command only")
    p.add_argument("--student-env", default=None, metavar="VENV",
                   help="run the student view from this environment (the student runtime alone, as a student's "
                        "machine has it; `make lab` passes .venv-student)")
    p.add_argument("--course", default=None, metavar="DIR",
                   help="the nbgrader course root to open (default: assignments/); with --instructor, a grading "
                        "output folder of `dyncourse grade` opens formgrader on its submissions and gradebook")
    p.set_defaults(func=_cmd_lab)

    p = sub.add_parser("demo", help="release, grade the shipped samples, print the grade table",
                       description="The whole cycle on assignments/samples/.")
    p.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "demo-output"), metavar="DIR")
    p.add_argument("--workers", type=int, default=None, metavar="N")
    p.add_argument("--db", default=None, metavar="URL", help=_DB_HELP)
    p.set_defaults(func=_cmd_demo)

    from .hub.commands import add_commands  # `hub` (start, roster, release, feedback) and `collect`

    add_commands(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``dyncourse`` console script."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    args = build_parser().parse_args(argv)
    from .errors import DyncourseError

    try:
        return int(args.func(args) or 0)
    except DyncourseError as exc:  # a problem the user can fix; anything else is a bug and keeps its traceback
        print(f"dyncourse {args.command}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
