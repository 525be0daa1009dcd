"""A real PostgreSQL server for tests, from Debian's ``postgresql`` package, in a temporary folder.

The server runs as an unprivileged account (PostgreSQL refuses root): the package's ``postgres`` user
when the tests run as root and it exists, else a throwaway system account made for the run and removed
afterwards, or the tests' own user when they do not run as root.  It listens on a free port of
127.0.0.1 only (no Unix socket), with password (SCRAM) logins for one superuser, and is stopped and
its folder removed whatever happens to the tests.
"""

from __future__ import annotations

import glob
import os
import pwd
import secrets
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

__all__ = ["PostgresServer", "binaries_missing_reason", "postgres_bin"]

USER = "dyncourse"  # the database superuser the tests log in as


def postgres_bin() -> Path | None:
    """The ``bin`` folder of the newest PostgreSQL the package installed, or ``None``."""
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/initdb"),
                   key=lambda p: [int(x) if x.isdigit() else 0 for x in Path(p).parent.parent.name.split(".")])
    return Path(found[-1]).parent if found else None


def binaries_missing_reason() -> str | None:
    """Why no server can be started here, or ``None``."""
    bin_dir = postgres_bin()
    if bin_dir is None or not (bin_dir / "pg_ctl").is_file():
        return ("PostgreSQL's server binaries are not installed (/usr/lib/postgresql/*/bin/initdb, pg_ctl): "
                "`bash scripts/ensure-postgres.sh` installs Debian's postgresql package")
    if os.geteuid() == 0 and not _has_user("postgres") and shutil.which("useradd") is None:
        return "running as root without a `postgres` account or useradd to make an unprivileged one"
    return None


def _has_user(name: str) -> bool:
    try:
        pwd.getpwnam(name)
        return True
    except KeyError:
        return False


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PostgresServer:
    """One throwaway server; use as a context manager (``with PostgresServer() as pg: pg.url("db")``)."""

    def __init__(self):
        self.bin = postgres_bin()
        self.password = secrets.token_hex(16)
        self.port = 0
        self.folder: Path | None = None
        self.account: str | None = None  # a system account made for this server, removed by stop()
        self.uid = self.gid = None

    # -- as the server's account -------------------------------------------------------------------
    def _run(self, *args: str, timeout: float = 120) -> subprocess.CompletedProcess:
        env = {"PATH": f"{self.bin}:/usr/bin:/bin", "LC_ALL": "C", "HOME": str(self.folder)}
        done = subprocess.run([str(self.bin / args[0]), *args[1:]], capture_output=True, text=True, env=env,
                              cwd=self.folder, timeout=timeout, user=self.uid, group=self.gid,
                              extra_groups=[] if self.uid is not None else None)
        if done.returncode != 0:
            log = (self.folder / "server.log").read_text(errors="replace")[-2000:] \
                if (self.folder / "server.log").is_file() else ""
            raise RuntimeError(f"{' '.join(args)} failed ({done.returncode}): {done.stderr[-2000:]}\n{log}")
        return done

    def start(self) -> PostgresServer:
        """initdb, configure and start the server; on any failure everything made so far is removed."""
        try:
            self._start()
        except BaseException:
            self.stop()
            raise
        return self

    def _start(self) -> None:
        self.folder = Path(tempfile.mkdtemp(prefix="dyncourse-pg-"))
        if os.geteuid() == 0:
            if _has_user("postgres"):
                name = "postgres"
            else:
                name = f"dyncourse-pg-{secrets.token_hex(3)}"
                subprocess.run(["useradd", "--system", "--no-create-home", "--shell", "/usr/sbin/nologin",
                                "--comment", "throwaway PostgreSQL server of the dyncourse tests", name],
                               check=True, capture_output=True)
                self.account = name
            entry = pwd.getpwnam(name)
            self.uid, self.gid = entry.pw_uid, entry.pw_gid
            os.chown(self.folder, self.uid, self.gid)
        os.chmod(self.folder, 0o700)
        pwfile = self.folder / "pwfile"
        pwfile.write_text(self.password + "\n")
        if self.uid is not None:
            os.chown(pwfile, self.uid, self.gid)
        self._run("initdb", "-D", "data", "-U", USER, "--pwfile", str(pwfile), "--auth", "scram-sha-256",
                  "--encoding", "UTF8", "--locale", "C", "--no-sync")
        pwfile.unlink()
        self.port = _free_port()
        with open(self.folder / "data" / "postgresql.conf", "a") as fh:
            fh.write(f"listen_addresses = '127.0.0.1'\nport = {self.port}\nunix_socket_directories = ''\n"
                     "fsync = off\nsynchronous_commit = off\nfull_page_writes = off\nmax_connections = 60\n"
                     "shared_buffers = 32MB\n")
        self._run("pg_ctl", "-D", "data", "-l", "server.log", "-w", "-t", "60", "start")

    def restart(self) -> None:
        """``pg_ctl restart -m fast``: every open connection is closed, then the server comes back."""
        self._run("pg_ctl", "-D", "data", "-l", "server.log", "-w", "-t", "60", "-m", "fast", "restart")

    def stop(self) -> None:
        """Stop the server (killing it if it will not stop), remove its folder and any account made for it."""
        try:
            if self.folder is not None and (self.folder / "data" / "postmaster.pid").is_file():
                try:
                    self._run("pg_ctl", "-D", "data", "-w", "-t", "30", "-m", "immediate", "stop", timeout=60)
                except (RuntimeError, subprocess.TimeoutExpired):
                    pid_file = self.folder / "data" / "postmaster.pid"
                    if pid_file.is_file():
                        try:
                            os.kill(int(pid_file.read_text().split()[0]), signal.SIGKILL)
                            time.sleep(0.5)
                        except (ValueError, ProcessLookupError):
                            pass
        finally:
            if self.folder is not None:
                shutil.rmtree(self.folder, ignore_errors=True)
                self.folder = None
            if self.account is not None:
                subprocess.run(["userdel", self.account], capture_output=True)
                self.account = None

    def __enter__(self) -> PostgresServer:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    # -- as a client -------------------------------------------------------------------------------
    def url(self, database: str) -> str:
        """The SQLAlchemy URL of ``database`` (password included)."""
        return f"postgresql+psycopg://{USER}:{self.password}@127.0.0.1:{self.port}/{database}"

    def create_database(self, name: str) -> str:
        """A new, empty database; returns its URL."""
        import psycopg

        with psycopg.connect(host="127.0.0.1", port=self.port, user=USER, password=self.password,
                             dbname="postgres", autocommit=True) as conn:
            conn.execute(f'CREATE DATABASE "{name}"')
        return self.url(name)
