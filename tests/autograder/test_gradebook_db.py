"""The gradebook's URL: printed without its password, the files a sandbox must not reach, the folder's own URL."""

from __future__ import annotations

import stat

from autograder.gradebook_db import display_url, gradebook_paths, is_sqlite
from autograder.nbgrader_course import configured_db_url, db_url_for, gradebook_url, write_output_config

SECRET = "s3cr3t-Pw"
PG = f"postgresql+psycopg://grader:{SECRET}@db.example.edu:5432/dynamics"


def test_a_printed_url_never_holds_the_password():
    shown = display_url(PG)
    assert SECRET not in shown and shown == "postgresql+psycopg://grader:***@db.example.edu:5432/dynamics"
    assert display_url("sqlite:////srv/grades/gradebook.db") == "sqlite:////srv/grades/gradebook.db"
    assert SECRET not in display_url(f"not a url {SECRET}")


def test_the_folders_a_graded_program_must_not_reach(tmp_path, monkeypatch):
    assert gradebook_paths(f"sqlite:///{tmp_path / 'sub' / 'gb.db'}") == [str(tmp_path / "sub")]
    assert gradebook_paths("sqlite:///:memory:") == []
    monkeypatch.delenv("PGHOST", raising=False)
    assert gradebook_paths(PG) == []  # over TCP: the sandbox has no network
    sock = tmp_path / "sock"
    sock.mkdir()
    assert gradebook_paths(f"postgresql+psycopg://grader@/dynamics?host={sock}") == [str(sock)]
    monkeypatch.setenv("PGHOST", str(sock))
    assert str(sock) in gradebook_paths("postgresql+psycopg:///dynamics")
    assert is_sqlite("sqlite:///x.db") and not is_sqlite(PG)


def test_the_url_grading_recorded_is_the_folders_gradebook(tmp_path, monkeypatch):
    monkeypatch.delenv("DYNCOURSE_DB_URL", raising=False)
    assert gradebook_url(tmp_path) == db_url_for(tmp_path)  # nothing recorded: SQLite in the folder
    write_output_config(tmp_path)
    assert configured_db_url(tmp_path) is None and gradebook_url(tmp_path) == db_url_for(tmp_path)
    config = write_output_config(tmp_path, PG)
    assert stat.S_IMODE(config.stat().st_mode) == 0o600  # the URL's password is the owner's alone
    assert configured_db_url(tmp_path) == PG and gradebook_url(tmp_path) == PG
    assert gradebook_url(tmp_path, "sqlite:///other.db") == "sqlite:///other.db"
    monkeypatch.setenv("DYNCOURSE_DB_URL", "sqlite:///env.db")
    assert gradebook_url(tmp_path) == "sqlite:///env.db"
