"""``dyncourse hub start --dry-run``, ``hub roster`` (twice), ``hub release`` and ``collect`` as the
instructor types them, with throwaway accounts (root only; no hub is started)."""

from __future__ import annotations

import os
import pwd
import secrets
import shutil
import stat
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from hub_accounts import MARK, PREFIX, ROOT, STUDENT_PYTHON, exists, let_in, needs_hub, remove_test_accounts

from autograder.hub.exchange import EXCHANGE_MODES

A = "00-simulation"
pytestmark = needs_hub()


def _dyncourse(*args):
    done = subprocess.run([sys.executable, "-m", "autograder.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


@pytest.fixture
def place():
    remove_test_accounts()
    before = len(pwd.getpwall())
    tag = PREFIX + secrets.token_hex(2)
    base = Path(tempfile.mkdtemp(prefix="dyncourse-hubcli-"))
    os.chmod(base, 0o755)
    try:
        for who in ("prof", "grader"):  # made here with the mark, so that cleanup finds them
            subprocess.run(["useradd", "--create-home", "--comment", MARK, f"{tag}{who}"], check=True)
        let_in([f"{tag}prof", f"{tag}grader"])
        shutil.copytree(ROOT / "assignments" / "source" / A, base / "course" / "source" / A)
        shutil.copy(ROOT / "assignments" / "nbgrader_config.py", base / "course")
        yield tag, base
    finally:
        remove_test_accounts()
        shutil.rmtree(base, ignore_errors=True)
        assert len(pwd.getpwall()) == before


def _mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


def test_the_commands_in_order(place):
    from autograder.nbgrader_course import db_url_for, open_gradebook

    tag, base = place
    state, exchange = base / "state", base / "exchange"
    printed = _dyncourse("hub", "start", "--state", state, "--course", base / "course", "--exchange", exchange,
                         "--instructor", f"{tag}prof", "--grader", f"{tag}grader", "--staff-group", f"{tag}staff",
                         "--student-env", STUDENT_PYTHON.parent.parent, "--dry-run")
    assert printed.strip().endswith(f"-f {state / 'hub' / 'jupyterhub_config.py'}")
    assert _mode(state / "hub") == 0o700 and _mode(state / "hub.json") == 0o600
    grader = pwd.getpwnam(f"{tag}grader").pw_uid
    for folder in (state / "grades", state / "submitted"):
        assert os.stat(folder).st_uid == grader and _mode(folder) == 0o700
    assert _mode(exchange) == EXCHANGE_MODES[""]
    for name in ("outbound", "inbound", "feedback"):
        assert _mode(exchange / "dyncourse" / name) == EXCHANGE_MODES[name]

    def roster(*keys):
        path = base / f"roster-{'-'.join(keys)}.csv"
        path.write_text("student_id,name,email\n" + "".join(f"{tag}{k},{MARK} {k},{k}@example.edu\n" for k in keys))
        return path

    out = _dyncourse("hub", "roster", roster("ada", "ben"), "--state", state)
    assert "2 added, 0 kept, 0 dropped" in out and "2 Unix accounts created" in out and "not running" in out
    for k in ("ada", "ben"):
        assert _mode(pwd.getpwnam(f"{tag}{k}").pw_dir) == 0o700
    out = _dyncourse("hub", "roster", roster("ben", "cy"), "--state", state)
    assert "1 added, 1 kept, 1 dropped" in out and f"dropped {tag}ada" in out
    assert exists(f"{tag}ada") and Path(pwd.getpwnam(f"{tag}ada").pw_dir).is_dir()  # home and work kept
    with open_gradebook(db_url_for(state / "grades")) as gb:
        assert sorted(s.id for s in gb.students) == [f"{tag}{k}" for k in ("ada", "ben", "cy")]  # grades kept
        assert gb.find_student(f"{tag}cy").email == "cy@example.edu"

    out = _dyncourse("hub", "release", A, "--state", state, "--due", "2026-12-01 17:00:00 Europe/Berlin")
    assert (exchange / "dyncourse" / "outbound" / A / f"{A}.ipynb").is_file()
    assert "due 2026-12-01 16:00:00 UTC" in out
    with open_gradebook(db_url_for(state / "grades")) as gb:
        assert str(gb.find_assignment(A).duedate) == "2026-12-01 16:00:00"
    assert os.stat(state / "grades" / "gradebook.db").st_uid == grader  # formgrader still writes it

    # a submission by cy, named for ben: collect files it as cy's
    sub = exchange / "dyncourse" / "inbound" / f"{tag}ben+{A}+2026-12-01 10:00:00.000000 UTC+xyz"
    sub.mkdir()
    shutil.copy(exchange / "dyncourse" / "outbound" / A / f"{A}.ipynb", sub)
    (sub / "timestamp.txt").write_text("2026-12-01 10:00:00.000000 UTC")
    (sub / "submission_secret.txt").write_text("cy's secret")  # nbgrader's submit writes it last
    cy = pwd.getpwnam(f"{tag}cy")
    for path in [sub, *sub.iterdir()]:
        os.chown(path, cy.pw_uid, cy.pw_gid)
    out = _dyncourse("collect", A, "--state", state)
    assert "1 collected" in out and f"belongs to the Unix user {tag}cy" in out
    collected = state / "submitted" / f"{tag}cy" / A / f"{A}.ipynb"
    assert collected.is_file() and os.stat(collected).st_uid == grader
    assert not (state / "submitted" / f"{tag}ben").exists()
