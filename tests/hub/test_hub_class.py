"""A class on a real JupyterHub, end to end, with throwaway Unix accounts.

The instructor releases ``00-simulation`` to nbgrader's exchange; three students (the shipped samples
``ada``: complete, ``ben``: partly wrong, ``cy``: broken, who also submits under ``ada``'s name) log in
through the hub with their PAM passwords, start their servers, fetch through nbgrader's Assignments
API, write their notebook through the contents API and submit.  The instructor collects, grades,
releases feedback; each student fetches their own page.  Isolation is asserted with the errno or HTTP
status each attempt gets.  The hub restarts mid-class and loses nothing.  Then, in Chromium, a student
submits again from nbgrader's Assignments list (collect takes the later one) and the instructor scores a
written answer in the formgrader service (screenshots in ``artifacts/screenshots/hub/``).  Runs as root
only: it creates Unix accounts (removed at the end, on failure too, and at the start if an earlier run
left any).
"""

from __future__ import annotations

import csv
import json
import pwd
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hub_accounts import MARK, ROOT, STUDENT_PYTHON, needs_hub
from hub_client import login, roster_csv, start_server, throwaway_class, token_for
from kernel_leak_probe import PASTED, judge, kernel_code

import course

A = "00-simulation"
pytestmark = needs_hub()


@pytest.fixture(scope="module")
def hub_class():
    """The class: accounts, exchange, roster, a running hub; everything removed afterwards."""
    with throwaway_class(("ada", "ben", "cy", "dee"), A) as cls:
        yield cls


def _kernel_run(url, user, token, code) -> str:
    """Run ``code`` in a new kernel of ``user``'s server (the kernel websocket, as JupyterLab does); its stdout."""
    import asyncio
    import uuid

    import requests
    from tornado.httpclient import HTTPRequest
    from tornado.websocket import websocket_connect

    h = {"Authorization": f"token {token}"}
    base = f"{url}/user/{user}/api/kernels"
    kernel = requests.post(base, headers=h, json={"name": "python3"}, timeout=120).json()["id"]

    async def run():
        ws = await websocket_connect(HTTPRequest(f"{base.replace('http', 'ws', 1)}/{kernel}/channels", headers=h,
                                                 request_timeout=120))
        msg_id = uuid.uuid4().hex
        ws.write_message(json.dumps({"header": {"msg_id": msg_id, "msg_type": "execute_request", "username": user,
                                                "session": uuid.uuid4().hex, "version": "5.3"},
                                     "parent_header": {}, "metadata": {}, "channel": "shell",
                                     "content": {"code": code, "silent": False, "store_history": False,
                                                 "user_expressions": {}, "allow_stdin": False}}))
        out = []
        while True:
            raw = await asyncio.wait_for(ws.read_message(), 120)
            assert raw is not None, "the kernel's websocket closed"
            if isinstance(raw, bytes):  # a message with binary buffers (a figure's comm): not the output read here
                continue
            msg = json.loads(raw)
            if msg.get("parent_header", {}).get("msg_id") != msg_id:
                continue
            if msg["msg_type"] == "stream":
                out.append(msg["content"]["text"])
            elif msg["msg_type"] == "error":
                out.append(f"{msg['content']['ename']}: {msg['content']['evalue']}")
            elif msg["msg_type"] == "status" and msg["content"]["execution_state"] == "idle":
                ws.close()
                return "".join(out)

    try:
        return asyncio.run(run())
    finally:
        requests.delete(f"{base}/{kernel}", headers=h, timeout=60)


def _probe(user, python, paths):
    """As ``user``, try to list or read each path; the errno name each attempt gets, or 'ok'."""
    code = ("import errno, json, os, sys\nout = {}\nfor p in json.loads(sys.argv[1]):\n"
            "    try:\n        os.listdir(p) if os.path.isdir(p) else open(p, 'rb').read(1)\n"
            "        out[p] = 'ok'\n    except OSError as e:\n        out[p] = errno.errorcode[e.errno]\n"
            "print(json.dumps(out))\n")
    done = subprocess.run(["runuser", "-u", user, "--", python, "-c", code, json.dumps([str(p) for p in paths])],
                          capture_output=True, text=True, timeout=60, cwd="/")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_a_class_on_the_hub(hub_class):
    import requests

    from autograder.export import export
    from autograder.grading import grade_assignment
    from autograder.hub.collect import collect
    from autograder.hub.commands import apply_roster
    from autograder.hub.exchange import release_feedback
    from autograder.hub.hub_api import HubAPI
    from autograder.hub.roster import read_roster
    from autograder.nbgrader_course import db_url_for, open_gradebook

    st, names, pw = hub_class["settings"], hub_class["names"], hub_class["passwords"]
    url = st.url
    students = ("ada", "ben", "cy")
    assert hub_class["first_roster"]["hub"].startswith("the hub is not running")

    # the roster again, without dee, while the hub runs: dee leaves the hub and the group, keeps home and grades
    again = apply_roster(st, read_roster(roster_csv(names, students)))
    assert again["hub"] == "the hub is up to date" and again["plan"].drop == [names["dee"]]
    api = HubAPI(f"http://127.0.0.1:{st.hub_port}/hub/api", (st.hub_dir / "roster-token").read_text().strip())
    assert api.group_members("students") == {names[k] for k in students}
    assert Path(pwd.getpwnam(names["dee"]).pw_dir).is_dir()
    with open_gradebook(db_url_for(st.grades)) as gb:
        assert {s.id for s in gb.students} == {names[k] for k in (*students, "dee")}
    _, r = login(st, names["dee"], pw["dee"])
    assert r.status_code == 403  # dropped: no login

    # logins: a wrong password is refused, the right one redirects into the hub
    _, bad = login(st, names["ada"], "not-the-password")
    assert bad.status_code == 403
    sessions, tokens = {}, {}
    for k in (*students, "prof"):
        sessions[k], r = login(st, names[k], pw[k])
        assert r.status_code == 302, (k, r.status_code, r.text[:300])
        tokens[k] = token_for(st, sessions[k], names[k])
    for k in students:
        start_server(st, names[k], tokens[k])

    def server(k, method, path, **kw):
        return requests.request(method, f"{url}/user/{names[k]}{path}", timeout=180,
                                headers={"Authorization": f"token {tokens[k]}"}, **kw)

    samples = ROOT / "assignments" / "samples"
    written = {}
    for k in students:
        listed = server(k, "GET", "/assignments", params={"course_id": st.course_id})
        assert listed.status_code == 200, listed.text[:300]
        r = server(k, "POST", "/assignments/fetch", data={"course_id": st.course_id, "assignment_id": A})
        assert r.status_code == 200 and r.json()["success"], r.text[:500]
        fetched = Path(pwd.getpwnam(names[k]).pw_dir) / A / f"{A}.ipynb"
        assert fetched.stat().st_uid == pwd.getpwnam(names[k]).pw_uid  # written by the student's own server
        # the sample's bytes as they are (cy's is not even JSON), written by the student's server
        text = (samples / k / A / f"{A}.ipynb").read_text(encoding="utf-8")
        r = server(k, "PUT", f"/api/contents/{A}/{A}.ipynb", json={"type": "file", "format": "text",
                                                                  "content": text})
        assert r.status_code == 200, r.text[:300]
        written[k] = (Path(pwd.getpwnam(names[k]).pw_dir) / A / f"{A}.ipynb").read_bytes()
        r = server(k, "POST", "/assignments/submit", data={"course_id": st.course_id, "assignment_id": A})
        assert r.status_code == 200 and r.json()["success"], r.text[:500]

    # the hub restarts mid-class: every server, notebook and submission is still there, logins still work
    submissions = sorted(p.name for p in (st.exchange / st.course_id / "inbound").iterdir())
    hub_class["restart"]()
    assert sorted(p.name for p in (st.exchange / st.course_id / "inbound").iterdir()) == submissions
    for k in students:
        r = server(k, "GET", f"/api/contents/{A}/{A}.ipynb", params={"type": "file", "format": "text"})
        assert r.status_code == 200 and r.json()["content"].encode() == written[k], (k, r.status_code)
    _, r = login(st, names["ben"], pw["ben"])
    assert r.status_code == 302

    # a student's server: no formgrader extension, and the kernel cannot import the instructor side
    assert server("ben", "GET", "/formgrader").status_code == 404
    start_server(st, names["prof"], tokens["prof"])  # the control: an instructor's own server has it
    assert server("prof", "GET", "/formgrader").status_code == 200
    probe = _kernel_run(url, names["ben"], tokens["ben"], "import importlib.util as u, sys\n"
                        "print([m for m in ('autograder', 'course') if u.find_spec(m)], sys.executable)")
    assert probe.startswith("[] "), probe
    assert str(STUDENT_PYTHON.parent.parent) in probe  # the students' environment runs the kernel
    # the leak probe in that kernel: no function of the runtime ben has earns a point on the grader's cases;
    # the control planted beside them, a right pendulum_rhs, earns all of its points
    code, jobs = kernel_code(A, plant=PASTED)
    candidates, runs, findings = judge(_kernel_run(url, names["ben"], tokens["ben"], code), jobs)
    assert candidates > 200 and runs > 300, (candidates, runs)
    assert [f[:2] for f in findings] == [("planted.pasted_pendulum_rhs", "pendulum_rhs")], findings
    assert findings[0][2] == findings[0][3] > 0

    # cy submits once more, naming the submission ada's (nbgrader's submit takes any --student)
    cy_home = pwd.getpwnam(names["cy"]).pw_dir
    env = {"PATH": f"{STUDENT_PYTHON.parent}:/usr/bin:/bin", "HOME": cy_home,
           "JUPYTER_CONFIG_PATH": str(st.jupyter_dir("students"))}
    forged = subprocess.run(["runuser", "-u", names["cy"], "--", "env", *[f"{k}={v}" for k, v in env.items()],
                             "nbgrader", "submit", A, f"--student={names['ada']}"],
                            cwd=cy_home, capture_output=True, text=True, timeout=120)
    assert forged.returncode == 0, forged.stderr[-1000:]

    # isolation, as ben: the errno of each attempt
    inbound = st.exchange / st.course_id / "inbound"
    ada_home = Path(pwd.getpwnam(names["ada"]).pw_dir)
    got = _probe(names["ben"], str(STUDENT_PYTHON), [
        ada_home, ada_home / A / f"{A}.ipynb", inbound, st.exchange / st.course_id / "feedback",
        st.course / "source" / A / f"{A}.ipynb", st.grades / "gradebook.db", st.submitted,
        Path(course.__file__), ROOT / "assignments" / "source" / A / f"{A}.ipynb"])  # the answer key, at the source
    assert set(got.values()) == {"EACCES"}, got
    # formgrader: an instructor gets the page, a student the hub's 403
    r = sessions["ben"].get(f"{url}/services/formgrader/formgrader", timeout=180)
    assert r.status_code == 403, (r.status_code, r.url)
    deadline = time.monotonic() + 180
    while True:
        r = sessions["prof"].get(f"{url}/services/formgrader/formgrader", timeout=180)
        if r.status_code == 200 or time.monotonic() > deadline:
            break
        time.sleep(2)
    assert r.status_code == 200 and "formgrader" in r.text.lower(), (r.status_code, r.url)

    # the instructor: collect (ids from the owners), grade, release feedback
    report = collect(A, st.exchange, st.course_id, st.submitted, students=set(st.students()))
    assert sorted(c.student for c in report.collected) == sorted(names[k] for k in students)
    assert [(s.claimed, s.owner) for s in report.impersonations] == [(names["ada"], names["cy"])]
    assert (st.submitted / names["ada"] / A / f"{A}.ipynb").read_bytes() == written["ada"]
    assert (st.submitted / names["ben"] / A / f"{A}.ipynb").read_bytes() == written["ben"]
    graded = grade_assignment(A, st.submitted, st.grades, source_root=st.course, workers=2)
    totals = graded.totals()
    ada_score, max_score = totals[names["ada"]]
    assert ada_score == max_score > 0
    assert 0 < totals[names["ben"]][0] < max_score
    assert totals[names["cy"]][0] < max_score
    released = release_feedback(A, st.grades, st.submitted, st.exchange, st.course_id)
    assert sorted(released) == sorted(names[k] for k in students)
    for k in students:
        r = server(k, "POST", "/assignments/fetch_feedback", data={"course_id": st.course_id, "assignment_id": A})
        assert r.status_code == 200 and r.json()["success"], r.text[:500]
        pages = list((Path(pwd.getpwnam(names[k]).pw_dir) / A / "feedback").rglob("*.html"))
        assert len(pages) == 1, pages  # their own page only
        assert pages[0].read_bytes() == (st.grades / "feedback" / names[k] / A / f"{A}.html").read_bytes()

    # the gradebook has each submission's time as nbgrader's submit wrote it (what a due date is judged against)
    with open_gradebook(db_url_for(st.grades)) as gb:
        for c in report.collected:
            assert gb.find_submission(A, c.student).timestamp == c.submission.timestamp.replace(tzinfo=None)
    # the Canvas file: the roster's names and emails, the grading run's scores, dee (dropped, no submission) blank
    canvas = export(st.grades, fmt="canvas", to=hub_class["base"] / "canvas.csv", allow_ungraded=True)
    with open(canvas.path, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:5] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"] and rows[0][5] == A
    assert rows[1][0] == "Points Possible" and float(rows[1][5]) >= max_score
    got = {r[2]: (r[0], r[3], r[5]) for r in rows[2:]}
    want = {names[k]: (f"{k}, {MARK}", f"{k}@example.edu", f"{totals[names[k]][0]:g}") for k in students}
    want[names["dee"]] = (f"dee, {MARK}", "dee@example.edu", "")
    assert got == want

    # in the browser, on the same hub (one test: the steps depend on each other, whichever worker runs it)
    sys.path.insert(0, str(ROOT / "tests" / "widgets"))
    from browser import chromium_missing_reason

    if chromium_missing_reason():
        pytest.skip(f"the browser steps: {chromium_missing_reason()} (every step before them passed)")
    _student_submits_again_in_the_browser(hub_class)
    _instructor_grades_a_written_answer_in_formgrader(hub_class)


def _log_in(browser, hub_url: str, name: str, password: str):
    """A new page of ``browser``, logged in on the hub's own login form."""
    page = browser.new_page()
    page.set_default_timeout(120_000)
    page.goto(f"{hub_url}/hub/login")
    page.fill("#username_input", name)
    page.fill("#password_input", password)
    page.click("#login_submit")
    return page


def _student_submits_again_in_the_browser(hub_class):
    """ben logs in on the hub's login page in Chromium, opens nbgrader's Assignments list and submits
    again from it; the next collect replaces his collected copy with that later submission."""
    from browser import SCREENSHOT_DIR, launch_chromium
    from playwright.sync_api import sync_playwright

    from autograder.hub.collect import collect

    st, names, pw = hub_class["settings"], hub_class["names"], hub_class["passwords"]
    ben = pwd.getpwnam(names["ben"])
    inbound = st.exchange / st.course_id / "inbound"

    def bens():
        return {p.name for p in inbound.iterdir() if p.stat().st_uid == ben.pw_uid}

    before = bens()
    assert before, "the class test ran first and ben submitted"
    shots = SCREENSHOT_DIR / "hub"
    shots.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as p:
        browser = launch_chromium(p)
        try:
            page = _log_in(browser, st.url, names["ben"], pw["ben"])
            page.wait_for_url(re.compile(rf"/user/{names['ben']}/lab"))
            page.locator("#jp-main-dock-panel").wait_for()
            page.get_by_text("Nbgrader", exact=True).click()
            page.get_by_text("Assignment List", exact=True).click()
            listing = page.locator("#nbgrader-assignment-list")
            listing.get_by_text(A).first.wait_for()
            page.screenshot(path=str(shots / "student-assignments.png"))
            listing.get_by_role("button", name="Submit").first.click()
            deadline = time.monotonic() + 120
            while len(bens()) == len(before) and time.monotonic() < deadline:
                time.sleep(1)
            page.screenshot(path=str(shots / "student-submitted.png"))
        finally:
            browser.close()
    new = bens() - before
    assert len(new) == 1, "the Submit button made no submission"
    report = collect(A, st.exchange, st.course_id, st.submitted, students=set(st.students()))
    replaced = [c for c in report.collected if c.student == names["ben"]]
    assert replaced and replaced[0].replaced and replaced[0].submission.path.name in new


def _instructor_grades_a_written_answer_in_formgrader(hub_class):
    """The instructor logs in in Chromium, opens ada's submission in the formgrader service and scores a
    written answer; the gradebook holds the score, as `dyncourse export` then counts it."""
    from browser import SCREENSHOT_DIR, launch_chromium
    from playwright.sync_api import sync_playwright

    from autograder.hub.accounts import hand_to
    from autograder.nbgrader_course import db_url_for, open_gradebook

    st, names, pw = hub_class["settings"], hub_class["names"], hub_class["passwords"]
    hand_to(st.grades, st.grader)  # as `dyncourse hub feedback` leaves it after a grading run as root
    db = db_url_for(st.grades)
    with open_gradebook(db) as gb:
        nb = gb.find_submission_notebook(A, A, names["ada"])
        written = sorted(g.name for g in nb.grades if g.needs_manual_grade)
        nb_id, points = nb.id, {g.name: g.max_score for g in nb.grades}
    assert written, "ada's submission has written answers waiting for a person"
    answer = written[0]
    shots = SCREENSHOT_DIR / "hub"
    shots.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as p:
        browser = launch_chromium(p)
        try:
            page = _log_in(browser, st.url, names["prof"], pw["prof"])
            page.wait_for_url(re.compile(r"/hub/|/user/"))
            page.goto(f"{st.url}/services/formgrader/formgrader/submissions/{nb_id}/")
            score = page.locator(f"input.score#{answer}")
            score.wait_for()
            score.fill(f"{points[answer]:g}")
            score.press("Tab")  # formgrader saves on change
            deadline = time.monotonic() + 60
            got = None
            while time.monotonic() < deadline:
                with open_gradebook(db) as gb:
                    got = gb.find_grade(answer, A, A, names["ada"]).manual_score
                if got is not None:
                    break
                time.sleep(1)
            page.screenshot(path=str(shots / "instructor-formgrader.png"))
        finally:
            browser.close()
    assert got == points[answer]
