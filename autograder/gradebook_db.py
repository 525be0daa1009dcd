"""The gradebook's database URL: SQLite in the course root by default, or a server (PostgreSQL) for many graders.

nbgrader takes any SQLAlchemy URL (``CourseDirectory.db_url``).  A server database has no file a
sandbox could reach, a password that must stay out of logs and shared files, and several processes
that may open it for the first time at once; this module holds what dyncourse needs for each.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path

__all__ = ["DB_URL_VAR", "display_url", "gradebook_paths", "is_sqlite", "schema_lock"]

DB_URL_VAR = "DYNCOURSE_DB_URL"
"""The environment variable read as the gradebook URL where no ``--db`` is given (keeps the URL, and any
password in it, off the command line, which every user of the machine can read in ``ps``)."""

# nbgrader creates the gradebook's tables the first time it opens a database; two graders opening a new
# PostgreSQL database at once would both create them.  This advisory-lock key serialises that step.
_SCHEMA_LOCK_KEY = 0x64796E63  # "dync"
# Where libpq looks for a server's Unix socket when the URL names no host (Debian's libpq, and the default).
_SOCKET_DIRS = ("/var/run/postgresql", "/run/postgresql")


def _url(db_url: str):
    from sqlalchemy.engine import make_url

    return make_url(db_url)


def is_sqlite(db_url: str) -> bool:
    """Whether ``db_url`` is an SQLite database (a file, or memory)."""
    try:
        return _url(db_url).get_backend_name() == "sqlite"
    except Exception:  # noqa: BLE001 - an unparseable URL is nobody's file
        return False


def display_url(db_url: str) -> str:
    """``db_url`` as it may be printed or logged: the password, if any, replaced by ``***``."""
    try:
        return _url(db_url).render_as_string(hide_password=True)
    except Exception:  # noqa: BLE001 - never echo what could not be parsed: it may hold a password
        return "<a gradebook URL that SQLAlchemy cannot parse>"


def gradebook_paths(db_url: str | None) -> list[str]:
    """Folders through which a graded program could reach the gradebook ``db_url`` (to hide them from it).

    An SQLite gradebook's folder; a server's Unix-socket folders (``host=/dir`` in the URL, ``$PGHOST``,
    or libpq's default when no host is named), which would let a program running as the grader's user
    log in by peer authentication.  A server reached over TCP needs nothing here: the sandbox has no
    network.
    """
    if not db_url:
        return []
    try:
        url = _url(db_url)
    except Exception:  # noqa: BLE001
        return []
    if url.get_backend_name() == "sqlite":
        if not url.database or url.database == ":memory:" or url.database.startswith("file:"):
            return []
        return [str(Path(url.database).resolve().parent)]
    hosts = url.query.get("host", ())
    hosts = [hosts] if isinstance(hosts, str) else list(hosts)
    if url.host:
        hosts.append(url.host)
    if not hosts:
        hosts = [os.environ.get("PGHOST") or "", *_SOCKET_DIRS]
    return sorted({str(Path(h).resolve()) for h in hosts if h.startswith("/") and Path(h).is_dir()})


@contextmanager
def schema_lock(db_url: str):
    """Hold PostgreSQL's advisory lock for creating the gradebook's tables (nothing for other databases).

    nbgrader's ``Gradebook`` creates its tables and its ``alembic_version`` row when it finds none; two
    processes doing so at once fail on each other's tables.  With the lock held around opening, the
    second finds the tables made.
    """
    try:
        backend = _url(db_url).get_backend_name()
    except Exception:  # noqa: BLE001 - let nbgrader report the URL
        backend = ""
    if backend != "postgresql":
        yield
        return
    from sqlalchemy import create_engine, text
    from sqlalchemy.pool import NullPool

    engine = create_engine(db_url, poolclass=NullPool)
    try:
        with engine.connect() as conn:
            conn.execute(text("SELECT pg_advisory_lock(:key)"), {"key": _SCHEMA_LOCK_KEY})
            try:
                yield
            finally:
                conn.execute(text("SELECT pg_advisory_unlock(:key)"), {"key": _SCHEMA_LOCK_KEY})
    finally:
        engine.dispose()
