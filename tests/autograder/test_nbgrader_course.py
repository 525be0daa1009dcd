"""nbgrader glue: the gradebook schema's revision, read in-process, is the one nbgrader's ``alembic`` gives."""

import sqlite3
import subprocess
import sys
from pathlib import Path

from autograder.nbgrader_course import alembic_head, ensure_alembic, open_gradebook


def test_the_schema_head_is_what_alembic_heads_prints(tmp_path):
    from nbgrader.dbutil import _temp_alembic_ini

    with _temp_alembic_ini(f"sqlite:///{tmp_path / 'x.db'}") as ini:  # nbgrader's own way of asking
        printed = subprocess.run([str(Path(sys.executable).parent / "alembic"), "-c", ini, "heads"],
                                 capture_output=True, text=True, check=True).stdout
    assert printed.split()[0] == alembic_head()


def test_a_new_gradebook_records_that_revision(tmp_path):
    ensure_alembic()
    with open_gradebook(f"sqlite:///{tmp_path / 'gradebook.db'}"):
        pass
    with sqlite3.connect(tmp_path / "gradebook.db") as db:
        assert db.execute("SELECT version_num FROM alembic_version").fetchall() == [(alembic_head(),)]
