"""The ``dyncourse`` command: help texts, exit statuses, and ``validate`` on the fixture course."""

from __future__ import annotations

import argparse
import fcntl
import subprocess
import sys
from pathlib import Path

import pytest
from fixture_course import ASSIGNMENT, run_cli, write_source_course

COMMANDS = {
    "release": ["ASSIGNMENT", "--course"],
    "validate": ["--verbose", "--course"],
    "grade": ["--submissions", "--out", "--workers", "--db", "--no-feedback", "--wait", "--timeout",
              "--quiet", "--course", "--allow-unsealed"],
    "feedback": ["--out", "--student", "--db", "--timeout", "--workers"],
    "export": ["--out", "--format", "canvas", "--to", "--db", "--allow-ungraded", "--canvas-id"],
    "exercises": ["--json", "--assignment"],
    "lab": ["--instructor", "--port", "--work", "--dry-run", "--course"],
    "demo": ["--out", "--workers", "--db"],
}


def test_console_script_help_lists_every_command():
    exe = Path(sys.executable).with_name("dyncourse")
    proc = subprocess.run([str(exe), "--help"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    for command in COMMANDS:
        assert command in proc.stdout


@pytest.mark.parametrize("command", list(COMMANDS))
def test_each_command_help_mentions_its_options(command):
    rc, stdout, _ = run_cli([command, "--help"])
    assert rc == 0
    assert stdout.startswith(f"usage: dyncourse {command}")
    for option in COMMANDS[command]:
        assert option in stdout, f"{command} --help does not mention {option}"


def test_no_command_is_a_usage_error():
    rc, _, stderr = run_cli([])
    assert rc == 2 and "usage: dyncourse" in stderr


def test_export_refuses_an_unknown_format(tmp_path):
    rc, _, stderr = run_cli(["export", "--out", str(tmp_path), "--format", "xlsx"])
    assert rc == 2 and "invalid choice: 'xlsx'" in stderr


def test_grade_of_an_assignment_with_no_source_fails_cleanly(tmp_path):
    subs = tmp_path / "subs"
    subs.mkdir()
    rc, _, stderr = run_cli(["grade", "99-nothing", "--submissions", str(subs),
                             "--out", str(tmp_path / "out"), "--course", str(tmp_path), "--quiet"])
    assert rc == 2 and "no source for assignment '99-nothing'" in stderr


def test_grade_refuses_an_output_folder_another_grader_holds(tmp_path):
    out = tmp_path / "out"
    lock = out / ".dyncourse" / "grader.lock"
    lock.parent.mkdir(parents=True)
    with open(lock, "a+") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        fh.write("pid 12345")
        fh.flush()
        rc, _, stderr = run_cli(["grade", ASSIGNMENT, "--submissions", str(tmp_path), "--out", str(out),
                                 "--course", str(tmp_path), "--quiet"])
    assert rc == 3 and "another `dyncourse grade`" in stderr and "--wait" in stderr


@pytest.mark.slow
def test_release_writes_the_student_version(tmp_path):
    root = write_source_course(tmp_path / "course_root")
    rc, stdout, stderr = run_cli(["release", ASSIGNMENT, "--course", str(root)])
    assert rc == 0, stderr
    released = root / "release" / ASSIGNMENT / "pendulum.ipynb"
    assert released.is_file() and f"released {ASSIGNMENT}" in stdout
    text = released.read_text()
    assert "raise NotImplementedError(" in text and "BEGIN SOLUTION" not in text
    rc, _, stderr = run_cli(["release", "99-nothing", "--course", str(root)])
    assert rc == 2 and "no source for 99-nothing" in stderr


@pytest.mark.slow
def test_validate_passes_on_the_fixture_course(tmp_path):
    root = write_source_course(tmp_path / "good", complete=True)
    rc, stdout, stderr = run_cli(["validate", ASSIGNMENT, "--course", str(root)])
    assert rc == 0, stdout[-3000:] + stderr[-2000:]
    assert "FAIL" not in stdout
    assert "solution scores full marks         5 ok, 0 failing" in stdout
    assert "released stub scores zero          5 ok, 0 failing" in stdout


@pytest.mark.slow
def test_validate_fails_when_a_solution_is_broken(tmp_path):
    broken = {"pendulum_tension": """
def pendulum_tension(z, p):
    ### BEGIN SOLUTION
    theta, thetadot = z
    return p["m"] * p["g"] * math.cos(theta)
    ### END SOLUTION
"""}
    root = write_source_course(tmp_path / "broken", solutions=broken, complete=True)
    rc, stdout, _ = run_cli(["validate", ASSIGNMENT, "--course", str(root)])
    assert rc == 1
    fails = [line for line in stdout.splitlines() if "[FAIL]" in line]
    assert len(fails) == 1 and "pendulum_tension: solution scores full marks" in fails[0]
    assert "checks failed" in fails[0]


@pytest.mark.slow
def test_validate_fails_when_a_registered_exercise_has_no_check_cell(tmp_path):
    root = write_source_course(tmp_path / "partial")  # the double pendulum's two exercises are left out
    rc, stdout, _ = run_cli(["validate", ASSIGNMENT, "--course", str(root)])
    assert rc == 1
    fails = sorted(line.strip() for line in stdout.splitlines() if "[FAIL]" in line)
    assert len(fails) == 2, fails
    for fn, line in zip(("double_pendulum_energy", "double_pendulum_rhs"), fails, strict=True):
        assert f"{fn}: has a check cell in the notebook" in line


def test_a_users_mistake_is_one_line_and_a_bug_keeps_its_traceback(monkeypatch):
    from autograder import cli
    from autograder.errors import CourseError

    def mistake(args):
        raise CourseError("the course's declaration is wrong here")

    def bug(args):
        raise ValueError("an internal slip")

    parser = cli.build_parser()
    monkeypatch.setattr(cli, "build_parser", lambda: parser)
    monkeypatch.setattr(parser, "parse_args", lambda argv: argparse.Namespace(command="exercises", func=mistake))
    rc, _, err = run_cli(["exercises"])
    assert rc == 2 and err == "dyncourse exercises: the course's declaration is wrong here\n"
    monkeypatch.setattr(parser, "parse_args", lambda argv: argparse.Namespace(command="exercises", func=bug))
    with pytest.raises(ValueError, match="an internal slip"):
        run_cli(["exercises"])
