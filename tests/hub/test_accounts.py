"""Who may read what on a hub's server: the answer key must be closed to every account but the staff's."""

import os
import tempfile
from pathlib import Path

import pytest

from autograder.hub.accounts import STAFF_GROUP, open_answer_key_warning, readable_by_others

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="reading as another account (runuser) needs root")


def test_an_answer_key_readable_by_other_accounts_is_named_and_a_closed_one_is_not():
    base = Path(tempfile.mkdtemp(prefix="dyncourse-keys-", dir="/tmp"))  # pytest's tmp_path is closed already
    try:
        os.chmod(base, 0o755)
        course = base / "course"
        course.mkdir()
        key = course / "pendulum.py"
        key.write_text("def pendulum_rhs(t, z, p): ...\n")
        os.chmod(course, 0o755)
        os.chmod(key, 0o644)
        assert readable_by_others([key, course]) == [str(key), str(course)]
        warning = open_answer_key_warning(readable_by_others([key]))
        assert str(key) in warning and STAFF_GROUP in warning and "every student" in warning
        os.chmod(course, 0o750)  # as make hub leaves it: root and the staff group only
        assert readable_by_others([key, course]) == []
        os.chmod(course, 0o755)
        os.chmod(key, 0o600)
        assert readable_by_others([key]) == []
    finally:
        for folder, _, files in os.walk(base, topdown=False):
            for name in files:
                os.unlink(os.path.join(folder, name))
            os.rmdir(folder)
