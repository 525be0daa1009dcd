"""A class whose gradebook is on PostgreSQL: ``hub start --dry-run`` with ``$DYNCOURSE_DB_URL``, then
``hub roster`` and ``hub release --due``, with throwaway accounts and a real server (root only; no hub)."""

from __future__ import annotations

import json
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
from hub_accounts import MARK, PREFIX, ROOT, STUDENT_PYTHON, let_in, needs_hub, remove_test_accounts

sys.path.insert(0, str(ROOT / "tests" / "autograder"))
from postgres_server import PostgresServer, binaries_missing_reason  # noqa: E402

A = "00-simulation"
pytestmark = [*needs_hub(), pytest.mark.skipif(binaries_missing_reason() is not None,
                                              reason=binaries_missing_reason() or "")]


def _dyncourse(*args, env=None):
    done = subprocess.run([sys.executable, "-m", "autograder.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=600, env={**os.environ, **(env or {})})
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout + done.stderr


def test_the_class_gradebook_on_postgresql(tmp_path):
    from autograder.nbgrader_course import open_gradebook

    remove_test_accounts()
    tag = PREFIX + secrets.token_hex(2)
    base = Path(tempfile.mkdtemp(prefix="dyncourse-hubpg-"))
    os.chmod(base, 0o755)
    try:
        with PostgresServer() as pg:
            url = pg.create_database("hub")
            for who in ("prof", "grader"):
                subprocess.run(["useradd", "--create-home", "--comment", MARK, f"{tag}{who}"], check=True)
            let_in([f"{tag}prof", f"{tag}grader"])
            shutil.copytree(ROOT / "assignments" / "source" / A, base / "course" / "source" / A)
            state = base / "state"
            printed = _dyncourse("hub", "start", "--state", state, "--course", base / "course", "--exchange",
                                 base / "exchange", "--instructor", f"{tag}prof", "--grader", f"{tag}grader",
                                 "--staff-group", f"{tag}staff", "--student-env", STUDENT_PYTHON.parent.parent,
                                 "--dry-run",
                                 env={"DYNCOURSE_DB_URL": url})
            assert json.loads((state / "hub.json").read_text())["db_url"] == url
            config = state / "grades" / "nbgrader_config.py"  # formgrader's and `dyncourse grade`'s
            grader = pwd.getpwnam(f"{tag}grader").pw_uid
            assert url in config.read_text() and os.stat(config).st_uid == grader
            assert stat.S_IMODE(os.stat(config).st_mode) == 0o600
            assert not (state / "grades" / "gradebook.db").exists()
            # the password: printed nowhere, and in no file anyone else may read
            assert pg.password not in printed
            for path in state.rglob("*"):
                if path.is_file() and pg.password.encode() in path.read_bytes():
                    assert stat.S_IMODE(os.stat(path).st_mode) & 0o077 == 0, path

            roster = base / "roster.csv"
            roster.write_text(f"student_id,name,email\n{tag}ada,{MARK} Ada,ada@example.edu\n")
            printed = _dyncourse("hub", "roster", roster, "--state", state)  # the URL comes from hub.json
            printed += _dyncourse("hub", "release", A, "--state", state, "--due", "2026-12-01 17:00:00 UTC")
            assert pg.password not in printed
            with open_gradebook(url) as gb:
                assert [s.id for s in gb.students] == [f"{tag}ada"]
                assert str(gb.find_assignment(A).duedate) == "2026-12-01 17:00:00"
    finally:
        remove_test_accounts()
        shutil.rmtree(base, ignore_errors=True)
