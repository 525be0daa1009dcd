"""``dyncourse hub ...`` and ``dyncourse collect``: a class on one server, in the instructor's terms.

In order: ``hub start`` (the hub, the exchange, the grader account), ``hub roster ROSTER.csv``,
``hub release ASSIGNMENT``, then students fetch and submit, ``collect ASSIGNMENT``, ``grade``,
``hub feedback ASSIGNMENT``.  Everything runs as root on the server.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from ..errors import CourseError
from ..gradebook_db import DB_URL_VAR, is_sqlite
from ..nbgrader_course import open_gradebook, write_output_config
from .settings import DEFAULT_EXCHANGE, DEFAULT_STATE, HubSettings, load_settings

__all__ = ["add_commands", "apply_roster", "prepare_class", "set_due_date"]

DEMO_WARNING = ("DEMO MODE: every user of this hub logs in with the same fixed password {password!r}. "
                "Anyone who knows it is anyone in the class. Never run a class like this.")


def _need_root(what: str) -> None:
    if os.geteuid() != 0:
        raise CourseError(f"{what} needs root: it creates Unix accounts and runs each user's server as that user")


def _answer_keys(settings: HubSettings) -> list[Path]:
    """Files that hold answers: the reference modules (``course``, as installed) and the source notebooks."""
    import course

    keys = sorted(Path(course.__file__).resolve().parent.glob("*.py"))[:3]
    keys += sorted((Path(settings.course) / "source").glob("*/*.ipynb"))[:3]
    return keys


def prepare_class(settings: HubSettings) -> Path:
    """Accounts, exchange, grading folder and hub files of a class; returns the JupyterHub config file."""
    from .accounts import (
        check_runnable,
        ensure_staff,
        ensure_user,
        hand_to,
        open_answer_key_warning,
        readable_by_others,
    )
    from .config import write_hub_files
    from .exchange import prepare_exchange

    _need_root("dyncourse hub start")
    ensure_user(settings.grader, comment=f"nbgrader grader of {settings.course_id}")
    for name in settings.instructors:
        ensure_user(name, comment=f"instructor of {settings.course_id}")
    ensure_staff([settings.grader, *settings.instructors], settings.staff_group)  # who may read the instructor side
    readable = readable_by_others(_answer_keys(settings))
    if readable:
        print(open_answer_key_warning(readable), file=sys.stderr, flush=True)
    check_runnable(settings.instructor_python, settings.grader)  # formgrader and the instructors' servers
    check_runnable(settings.student_python, settings.grader)  # the students' servers
    if settings.db_url and not is_sqlite(settings.db_url):  # formgrader opens a server gradebook with psycopg
        check_runnable(settings.instructor_python, settings.grader, module="psycopg")
    prepare_exchange(settings.exchange, settings.course_id)
    settings.grades.mkdir(parents=True, exist_ok=True)
    write_output_config(settings.grades, settings.db_url or None)  # formgrader's and `dyncourse grade`'s gradebook
    if settings.db_url and not is_sqlite(settings.db_url):
        with open_gradebook(settings.db_url):
            pass  # the server is reachable with this URL, and the gradebook's tables are made
    for folder in (settings.grades, settings.submitted):
        hand_to(folder, settings.grader)
    os.chmod(settings.state, 0o755)
    return write_hub_files(settings)


def apply_roster(settings: HubSettings, entries) -> dict:
    """Apply a roster (see :mod:`autograder.hub.roster`); returns what was done, for printing."""
    from .accounts import ensure_user, hand_to
    from .hub_api import HubAPI, HubDown
    from .roster import plan_roster, write_roster_state

    _need_root("dyncourse hub roster")
    plan = plan_roster(entries, set(settings.students()), reserved={*settings.instructors, settings.grader})
    if plan.conflicts:
        raise CourseError(f"on the roster but an instructor or the grader account: {', '.join(plan.conflicts)}")
    listed = [e for e in entries if e.student_id in {*plan.add, *plan.keep}]
    created = [e.student_id for e in listed if ensure_user(e.student_id, comment=e.name)]
    with open_gradebook(settings.gradebook) as gb:
        for e in listed:
            first, last = e.first_last
            gb.update_or_create_student(e.student_id, first_name=first, last_name=last, email=e.email or None)
    hand_to(settings.grades, settings.grader)
    write_roster_state(settings.roster_file, entries, plan)
    token = (settings.hub_dir / "roster-token").read_text().strip()
    api = HubAPI(f"http://127.0.0.1:{settings.hub_port}/hub/api", token)
    try:
        api.ensure_users([*plan.add, *plan.keep])
        api.add_to_group("students", [*plan.add, *plan.keep])
        api.remove_users("students", plan.drop)
        hub = "the hub is up to date"
    except HubDown:
        hub = "the hub is not running: it reads the roster when it starts"
    return {"plan": plan, "created": created, "hub": hub}


def _settings_from(args) -> HubSettings:
    return load_settings(Path(args.state))


def _cmd_start(args) -> int:
    from ..nbgrader_course import COURSE_ROOT

    try:
        previous = load_settings(Path(args.state))
    except CourseError:
        previous = HubSettings(state=Path(args.state))
    settings = previous
    if args.course:
        settings.course = Path(args.course).resolve()
    elif not (Path(args.state) / "hub.json").is_file():
        settings.course = COURSE_ROOT
    if args.exchange:
        settings.exchange = Path(args.exchange)
    if args.instructor:
        settings.instructors = list(args.instructor)
    if args.grader:
        settings.grader = args.grader
    if args.staff_group:
        settings.staff_group = args.staff_group
    if args.port:
        settings.port = args.port
    settings.ip = args.ip or settings.ip
    settings.demo_password = args.demo_password or ""
    settings.instructor_python = sys.executable
    db_url = args.db or os.environ.get(DB_URL_VAR)
    if db_url is not None:
        settings.db_url = "" if db_url in ("", "sqlite") else db_url
    if args.student_env:
        settings.student_python = str(Path(args.student_env).resolve() / "bin" / "python")
    settings.__post_init__()  # the logins given on the command line are checked like those read from hub.json
    config = prepare_class(settings)
    cmd = [str(Path(sys.executable).parent / "jupyterhub"), "-f", str(config)]
    if args.dry_run:
        print(" ".join(cmd))
        return 0
    if settings.demo_password:
        print(DEMO_WARNING.format(password=settings.demo_password), file=sys.stderr, flush=True)
    print(f"dyncourse hub: {settings.url}  (formgrader: {settings.url}/services/formgrader/, instructors only)",
          flush=True)
    os.chdir(settings.hub_dir)
    os.execv(cmd[0], cmd)
    return 0  # not reached


def _cmd_roster(args) -> int:
    from .roster import read_roster

    settings = _settings_from(args)
    done = apply_roster(settings, read_roster(Path(args.roster).read_text(encoding="utf-8")))
    plan = done["plan"]
    print(f"roster: {len(plan.add)} added, {len(plan.keep)} kept, {len(plan.drop)} dropped "
          f"(their homes, work and grades are kept); {len(done['created'])} Unix accounts created; {done['hub']}")
    for name in plan.drop:
        print(f"  dropped {name}")
    return 0


def set_due_date(settings: HubSettings, assignment: str, due: str) -> str:
    """Put the due date ``due`` of ``assignment`` into the class gradebook, as ``nbgrader db assignment add``.

    nbgrader reads it there: a submission whose ``timestamp.txt`` is later is late by the difference,
    and its ``LateSubmissionPlugin`` (``penalty_method`` in the course's ``nbgrader_config.py``) sets
    the penalty when ``dyncourse grade`` records it.  Returns the due date as stored (UTC).
    """
    from nbgrader.utils import parse_utc

    from .accounts import hand_to

    try:
        when = parse_utc(due)
    except Exception as exc:  # noqa: BLE001 - dateutil raises several kinds
        raise CourseError(f"--due {due!r}: not a date nbgrader reads (e.g. '2026-12-01 17:00:00 UTC')") from exc
    with open_gradebook(settings.gradebook) as gb:
        gb.update_or_create_assignment(assignment, duedate=when)
    hand_to(settings.grades, settings.grader)
    return f"{when:%Y-%m-%d %H:%M:%S} UTC"


def _cmd_release(args) -> int:
    from .exchange import release_to_exchange

    settings = _settings_from(args)
    for assignment in args.assignments:
        folder = release_to_exchange(assignment, settings.course, settings.exchange, settings.course_id)
        print(f"released {assignment} -> {folder}")
        if args.due:
            print(f"  due {set_due_date(settings, assignment, args.due)} (nbgrader's gradebook)")
    return 0


def _cmd_feedback(args) -> int:
    from .accounts import hand_to
    from .exchange import release_feedback

    settings = _settings_from(args)
    students = release_feedback(args.assignment, settings.grades, settings.submitted, settings.exchange,
                                settings.course_id)
    hand_to(settings.grades, settings.grader)
    print(f"feedback on {args.assignment} released to {len(students)} students: {', '.join(students) or 'none'}")
    return 0


def _cmd_collect(args) -> int:
    from .accounts import hand_to
    from .collect import collect

    settings = _settings_from(args)
    roster = set(settings.students()) or None
    dest = Path(args.to) if args.to else settings.submitted
    report = collect(args.assignment, settings.exchange, settings.course_id, dest, students=roster)
    if not args.to:
        hand_to(dest, settings.grader)
    print(report.summary())
    print(f"next: dyncourse grade {args.assignment} --submissions {dest} --out {settings.grades}")
    return 0


def _state_option(p) -> None:
    p.add_argument("--state", default=str(DEFAULT_STATE), metavar="DIR",
                   help=f"the class's state folder (default {DEFAULT_STATE})")


def add_commands(sub) -> None:
    """Add ``hub`` (with its sub-commands) and ``collect`` to the ``dyncourse`` parser's sub-parsers."""
    hub = sub.add_parser("hub", help="a class on one server: JupyterHub, Unix accounts, nbgrader's exchange",
                         description="Run a class on JupyterHub (as root): start, roster, release, feedback.")
    hsub = hub.add_subparsers(dest="hub_command", metavar="HUB_COMMAND")
    hsub.required = True

    p = hsub.add_parser("start", help="write the hub's configuration and start it",
                        description="Create the grader account, the exchange and the grading folder, write the "
                                    "JupyterHub configuration and start JupyterHub (PAM logins).")
    _state_option(p)
    p.add_argument("--course", default=None, metavar="DIR", help="nbgrader course root with source/ (default: "
                   "the last one given, else the project's assignments/)")
    p.add_argument("--exchange", default=None, metavar="DIR", help=f"nbgrader's exchange (default {DEFAULT_EXCHANGE})")
    p.add_argument("--instructor", action="append", default=[], metavar="LOGIN",
                   help="a Unix login of an instructor (repeatable; default: the last ones given)")
    p.add_argument("--grader", default=None, metavar="LOGIN",
                   help="the Unix account formgrader runs as (created if missing; default grader-COURSE_ID)")
    p.add_argument("--staff-group", default=None, metavar="GROUP",
                   help="the Unix group of the instructors and the grader, who alone may read the instructor side "
                        "(created if missing; default dyncourse-staff, the group `make hub` closes it to)")
    p.add_argument("--ip", default=None, help="where the hub listens (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=None)
    p.add_argument("--student-env", default=None, metavar="VENV",
                   help="the students' environment (the student runtime, JupyterLab, nbgrader, JupyterHub)")
    p.add_argument("--db", default=None, metavar="URL",
                   help="the gradebook's SQLAlchemy URL (e.g. postgresql+psycopg://grader:PW@HOST/DB), used by "
                        "formgrader, `dyncourse grade` and the roster; 'sqlite' for SQLite in STATE/grades (the "
                        f"default, and the last one given is kept). ${DB_URL_VAR} keeps a password off the command "
                        "line")
    p.add_argument("--demo-password", default=None, metavar="PASSWORD",
                   help="DEMO ONLY: everyone logs in with this one password instead of their own (PAM)")
    p.add_argument("--dry-run", action="store_true", help="write everything, print the command, start nothing")
    p.set_defaults(func=_cmd_start)

    p = hsub.add_parser("roster", help="apply a roster CSV (student_id,name,email)",
                        description="Create missing Unix accounts, hub users, the students group and gradebook "
                                    "students; students no longer listed leave the hub and the group, keeping "
                                    "their homes, work and grades.")
    p.add_argument("roster", metavar="ROSTER.csv")
    _state_option(p)
    p.set_defaults(func=_cmd_roster)

    p = hsub.add_parser("release", help="release assignments to the exchange (students fetch them)")
    p.add_argument("assignments", nargs="+", metavar="ASSIGNMENT")
    p.add_argument("--due", default=None, metavar="DATE",
                   help="the due date, e.g. '2026-12-01 17:00:00 UTC', in the gradebook; later submissions are late "
                        "and get nbgrader's LateSubmissionPlugin penalty (penalty_method in nbgrader_config.py)")
    _state_option(p)
    p.set_defaults(func=_cmd_release)

    p = hsub.add_parser("feedback", help="release the feedback `dyncourse grade` wrote (students fetch it)")
    p.add_argument("assignment", metavar="ASSIGNMENT")
    _state_option(p)
    p.set_defaults(func=_cmd_feedback)

    p = sub.add_parser("collect", help="collect submissions from the hub's exchange, attributed to their Unix owner",
                       description="Copy the latest submission of each student from nbgrader's exchange into "
                                   "STATE/submitted/<student>/<ASSIGNMENT>/ (what `dyncourse grade` reads). The "
                                   "student id is the Unix owner of the submission, never the name it gives.")
    p.add_argument("assignment", metavar="ASSIGNMENT")
    _state_option(p)
    p.add_argument("--to", default=None, metavar="DIR", help="collect into DIR instead of STATE/submitted")
    p.set_defaults(func=_cmd_collect)
