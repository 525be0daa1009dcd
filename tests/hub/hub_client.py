"""A throwaway class on a real hub, and a client of it: shared by the hub tests and ``benchmarks/hub_logins.py``.

:func:`throwaway_class` makes the accounts (with :data:`hub_accounts.MARK`), the course, the roster and
the exchange, starts JupyterHub, and on leaving stops it and removes every account it made, also when
what ran inside failed.  The other functions are what a person's browser does: log in on the login
page, get a token, start the server and wait until it is ready.
"""

from __future__ import annotations

import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from hub_accounts import MARK, PREFIX, ROOT, STUDENT_PYTHON, exists, let_in, remove_test_accounts, shut_out

__all__ = ["free_ports", "login", "roster_csv", "start_server", "stop_group", "stop_proxy", "throwaway_class",
           "token_for"]


def free_ports(n: int) -> list[int]:
    socks = [socket.socket() for _ in range(n)]
    for s in socks:
        s.bind(("127.0.0.1", 0))
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def roster_csv(names: dict[str, str], keys) -> str:
    """A roster of ``keys``: login ``names[k]``, name ``MARK k``, email ``k@example.edu``."""
    return "student_id,name,email\n" + "".join(f"{names[k]},{MARK} {k},{k}@example.edu\n" for k in keys)


@contextmanager
def throwaway_class(students, assignment: str = "00-simulation", *, tag: str | None = None):
    """A running hub with the instructor ``prof``, the ``grader`` and ``students`` (keys), all throwaway.

    Yields a dict: ``settings``, ``names`` (key -> login), ``passwords``, ``base`` (the temporary folder),
    ``first_roster`` (what applying the roster did, before the hub ran) and ``restart`` (restarts the hub).
    """
    import pwd

    import requests

    from autograder.hub.accounts import ensure_user
    from autograder.hub.commands import apply_roster, prepare_class
    from autograder.hub.exchange import release_to_exchange
    from autograder.hub.roster import read_roster
    from autograder.hub.settings import HubSettings

    remove_test_accounts()  # an earlier run killed before its cleanup
    accounts_before = len(pwd.getpwall())
    tag = tag or PREFIX + secrets.token_hex(2)
    names = {k: f"{tag}{k}" for k in ("prof", "grader", *students)}
    base = Path(tempfile.mkdtemp(prefix="dyncourse-hub-"))
    os.chmod(base, 0o755)  # the grader account and the students reach the exchange and state below
    hubs: list[subprocess.Popen] = []
    try:
        course = base / "course"
        shutil.copytree(ROOT / "assignments" / "source" / assignment, course / "source" / assignment)
        shutil.copy(ROOT / "assignments" / "nbgrader_config.py", course / "nbgrader_config.py")
        os.chmod(course, 0o700)  # the instructor's: no student reads the sources
        port, hub_port, api_port, fg_port = free_ports(4)
        settings = HubSettings(state=base / "state", course=course, exchange=base / "exchange",
                               instructors=[names["prof"]], grader=names["grader"], port=port, hub_port=hub_port,
                               proxy_api_port=api_port, formgrader_port=fg_port,
                               instructor_python=sys.executable, student_python=str(STUDENT_PYTHON),
                               staff_group=f"{tag}staff")
        # accounts carry the mark before anything else can fail, so that cleanup finds them
        for key in names:
            ensure_user(names[key], comment=MARK)
        let_in(names.values())
        shut_out([names[k] for k in students])  # the answer key: the instructors' alone
        config = prepare_class(settings)
        first = apply_roster(settings, read_roster(roster_csv(names, students)))
        passwords = {k: secrets.token_urlsafe(12) for k in names}
        subprocess.run(["chpasswd"], input="".join(f"{names[k]}:{pw}\n" for k, pw in passwords.items()),
                       text=True, check=True)
        release_to_exchange(assignment, course, settings.exchange, settings.course_id)
        log = open(base / "hub.log", "ab")  # noqa: SIM115 - the hub writes it until the end

        def start():
            hubs.append(subprocess.Popen([str(Path(sys.executable).parent / "jupyterhub"), "-f", str(config)],
                                         cwd=settings.hub_dir, stdout=log, stderr=subprocess.STDOUT,
                                         start_new_session=True))
            deadline = time.monotonic() + 120
            while True:
                try:
                    if requests.get(f"{settings.url}/hub/api", timeout=5).status_code == 200:
                        return
                except requests.ConnectionError:
                    pass
                assert hubs[-1].poll() is None, (base / "hub.log").read_text()[-3000:]
                assert time.monotonic() < deadline, "the hub did not answer in 120 s"
                time.sleep(0.5)

        def restart():
            hubs[-1].terminate()  # the hub alone: it stops its proxy and services, not the users' servers
            hubs[-1].wait(timeout=60)
            start()

        start()
        yield {"settings": settings, "names": names, "passwords": passwords, "base": base, "first_roster": first,
               "restart": restart}
    finally:
        for hub in hubs:
            stop_group(hub)
        stop_proxy(base / "state" / "hub" / "proxy.pid")
        remove_test_accounts()
        assert not [n for n in names.values() if exists(n)]
        assert len(pwd.getpwall()) == accounts_before
        if os.environ.get("DYNCOURSE_KEEP_HUB_TEST"):
            print(f"kept {base}")
        else:
            shutil.rmtree(base, ignore_errors=True)


def stop_group(hub: subprocess.Popen) -> None:
    """Stop the hub and whatever is left in its process group, even after the hub died."""
    for sig, wait in ((signal.SIGTERM, 60), (signal.SIGKILL, 10)):
        try:
            os.killpg(hub.pid, sig)  # the hub stops its proxy and services; the servers go with their accounts
        except ProcessLookupError:
            return
        try:
            hub.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline:  # the group outlives its leader while the proxy still runs
            try:
                os.killpg(hub.pid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.2)


def stop_proxy(pid_file: Path) -> None:
    """Stop the proxy a hub that died left running (it runs in a session of its own; the hub records its pid)."""
    import psutil

    try:
        proc = psutil.Process(int(pid_file.read_text().strip()))
    except (OSError, ValueError, psutil.NoSuchProcess):
        return
    if "configurable-http-proxy" in " ".join(proc.cmdline()):
        proc.terminate()
        try:
            proc.wait(10)
        except psutil.TimeoutExpired:
            proc.kill()


def login(settings, user: str, password: str):
    """``(session, response)`` of logging in on the hub's login page (302 on success)."""
    import requests

    s = requests.Session()
    page = s.get(f"{settings.url}/hub/login", timeout=60)
    xsrf = re.search(r'name="_xsrf" value="([^"]+)"', page.text).group(1)
    r = s.post(f"{settings.url}/hub/login", data={"username": user, "password": password, "_xsrf": xsrf},
               allow_redirects=False, timeout=120)
    return s, r


def token_for(settings, session, user: str) -> str:
    """An API token of ``user``, asked for with their login session (as the hub's token page does)."""
    r = session.post(f"{settings.url}/hub/api/users/{user}/tokens", json={"note": "test", "expires_in": 3600},
                     headers={"X-XSRFToken": session.cookies.get("_xsrf", path="/hub/")}, timeout=60)
    assert r.status_code == 201, r.text
    return r.json()["token"]


def start_server(settings, user: str, token: str, timeout: float = 240) -> None:
    """Ask the hub for ``user``'s server and wait until the hub says it is ready."""
    import requests

    h = {"Authorization": f"token {token}"}
    r = requests.post(f"{settings.url}/hub/api/users/{user}/server", headers=h, timeout=120)
    assert r.status_code in (201, 202), r.text
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        info = requests.get(f"{settings.url}/hub/api/users/{user}", headers=h, timeout=60).json()
        if info.get("servers", {}).get("", {}).get("ready"):
            return
        time.sleep(0.5)
    raise AssertionError(f"{user}'s server did not become ready")
