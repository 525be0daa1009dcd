"""``dyncourse collect``: submissions attributed to their Unix owner, the latest one kept.

The exchange's inbound folder is fabricated in a temporary folder, each submission owned by a
different system account (``daemon``, ``bin``, ``nobody``), which needs root to chown.
"""

import os
import pwd
from datetime import UTC, datetime, timedelta

import pytest

from autograder.hub.collect import collect

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="fabricating submissions owned by other users needs root")
A = "00-simulation"
# The fabricated submissions are dated tomorrow and the day after: a timestamp.txt from before its files
# were written counts as backdated (see test_a_backdated_timestamp_is_dated_by_its_files).
DAY = (datetime.now(UTC) + timedelta(days=1)).strftime("%Y-%m-%d")
NEXT_DAY = (datetime.now(UTC) + timedelta(days=2)).strftime("%Y-%m-%d")


def _uid(name):
    return pwd.getpwnam(name).pw_uid


def _submission(inbound, name, owner, timestamp, text, extra=None):
    folder = inbound / name
    folder.mkdir()
    (folder / f"{A}.ipynb").write_text(text)
    (folder / "timestamp.txt").write_text(timestamp)
    (folder / "submission_secret.txt").write_text("secret-" + owner)
    for rel, content in (extra or {}).items():
        (folder / rel).write_text(content)
    for path in [folder, *folder.iterdir()]:
        os.lchown(path, _uid(owner), _uid(owner))
    return folder


@pytest.fixture
def exchange(tmp_path):
    inbound = tmp_path / "exchange" / "course" / "inbound"
    inbound.mkdir(parents=True)
    return tmp_path / "exchange", inbound


def test_owner_not_name_decides_the_student(exchange, tmp_path):
    root, inbound = exchange
    _submission(inbound, f"daemon+{A}+{DAY} 10:00:00.000000 UTC+r1", "daemon", f"{DAY} 10:00:00.000000 UTC",
                "daemon's own")
    # bin names its submission after daemon, later than daemon's own: it must not replace daemon's
    _submission(inbound, f"daemon+{A}+{DAY} 11:00:00.000000 UTC+r2", "bin", f"{DAY} 11:00:00.000000 UTC",
                "forged by bin")
    report = collect(A, root, "course", tmp_path / "submitted")
    assert (tmp_path / "submitted" / "daemon" / A / f"{A}.ipynb").read_text() == "daemon's own"
    assert (tmp_path / "submitted" / "bin" / A / f"{A}.ipynb").read_text() == "forged by bin"
    assert [(s.claimed, s.owner) for s in report.impersonations] == [("daemon", "bin")]
    assert "belongs to the Unix user bin" in report.summary()


def test_latest_submission_kept_and_recollect_replaces_only_with_later(exchange, tmp_path):
    root, inbound = exchange
    dest = tmp_path / "submitted"
    _submission(inbound, f"bin+{A}+t1+r1", "bin", f"{DAY} 10:00:00.000000 UTC", "first")
    _submission(inbound, f"bin+{A}+t2+r2", "bin", f"{DAY} 12:00:00.000000 UTC", "latest")
    _submission(inbound, f"bin+{A}+t3+r3", "bin", f"{DAY} 11:00:00.000000 UTC", "middle")
    report = collect(A, root, "course", dest)
    assert (dest / "bin" / A / f"{A}.ipynb").read_text() == "latest"
    assert [c.student for c in report.collected] == ["bin"]
    assert (dest / "bin" / A / "submission_secret.txt").read_text() == "secret-bin"

    again = collect(A, root, "course", dest)  # nothing newer: the collected copy stays
    assert again.kept == ["bin"] and again.collected == []
    _submission(inbound, f"bin+{A}+t4+r4", "bin", f"{NEXT_DAY} 09:00:00.000000 UTC", "resubmitted")
    third = collect(A, root, "course", dest)
    assert (dest / "bin" / A / f"{A}.ipynb").read_text() == "resubmitted"
    assert third.collected[0].replaced


def test_links_and_files_of_others_are_not_copied(exchange, tmp_path):
    root, inbound = exchange
    secret = tmp_path / "grader-only.txt"
    secret.write_text("the gradebook password")
    os.chmod(secret, 0o600)
    folder = _submission(inbound, f"nobody+{A}+t+r", "nobody", f"{DAY} 10:00:00.000000 UTC", "mine",
                         extra={"planted.txt": "root's file"})
    os.lchown(folder / "planted.txt", 0, 0)  # a file the submitter does not own (as a hard link would be)
    os.symlink(secret, folder / "link.txt")
    os.lchown(folder / "link.txt", _uid("nobody"), _uid("nobody"))
    collect(A, root, "course", tmp_path / "submitted")
    got = sorted(p.name for p in (tmp_path / "submitted" / "nobody" / A).iterdir())
    assert got == [f"{A}.ipynb", "submission_secret.txt", "timestamp.txt"]


def test_roster_refuses_strangers_and_other_assignments_are_left(exchange, tmp_path):
    root, inbound = exchange
    _submission(inbound, f"daemon+{A}+t+r", "daemon", f"{DAY} 10:00:00.000000 UTC", "x")
    _submission(inbound, "bin+01-coordinates+t+r", "bin", f"{DAY} 10:00:00.000000 UTC", "y")
    report = collect(A, root, "course", tmp_path / "submitted", students={"bin"})
    assert report.collected == []
    assert [why for _, why in report.refused] == ["its owner daemon is not on the roster"]
    assert not (tmp_path / "submitted").exists() or not any((tmp_path / "submitted").iterdir())


def test_submissions_arriving_during_a_collect_are_taken_by_the_next(exchange, tmp_path, monkeypatch):
    """Students submit while collect copies: nothing in the exchange is lost, the next collect takes the late ones."""
    import autograder.hub.collect as collect_module

    root, inbound = exchange
    dest = tmp_path / "submitted"
    _submission(inbound, f"daemon+{A}+t1+r1", "daemon", f"{DAY} 10:00:00.000000 UTC", "daemon first")
    # bin's submit is half done: nbgrader's submit has copied the notebook, not yet timestamp.txt and the secret
    half = inbound / f"bin+{A}+{DAY} 10:30:00.000000 UTC+r2"
    half.mkdir()
    (half / f"{A}.ipynb").write_text("bin, half copied")
    for path in (half, half / f"{A}.ipynb"):
        os.lchown(path, _uid("bin"), _uid("bin"))

    copy, arrived = collect_module._copy, []

    def copy_while_students_submit(sub, target):
        if not arrived:  # the first copy: daemon submits again and nobody for the first time, meanwhile
            arrived.append(_submission(inbound, f"daemon+{A}+t3+r3", "daemon", f"{DAY} 11:00:00.000000 UTC",
                                       "daemon again"))
            arrived.append(_submission(inbound, f"nobody+{A}+t4+r4", "nobody", f"{DAY} 11:05:00.000000 UTC",
                                       "nobody's"))
        copy(sub, target)

    monkeypatch.setattr(collect_module, "_copy", copy_while_students_submit)
    first = collect(A, root, "course", dest)
    assert [c.student for c in first.collected] == ["daemon"]
    assert (dest / "daemon" / A / f"{A}.ipynb").read_text() == "daemon first"
    assert [s.owner for s in first.in_progress] == ["bin"] and "still being written" in first.summary()
    assert not (dest / "bin").exists() and not (dest / "nobody").exists()
    monkeypatch.setattr(collect_module, "_copy", copy)

    # bin's submit finishes; the next collect takes bin's, daemon's later one and nobody's
    (half / "timestamp.txt").write_text(f"{DAY} 10:30:00.000000 UTC")
    (half / "submission_secret.txt").write_text("secret-bin")
    for path in (half / "timestamp.txt", half / "submission_secret.txt"):
        os.lchown(path, _uid("bin"), _uid("bin"))
    second = collect(A, root, "course", dest)
    assert sorted((c.student, c.replaced) for c in second.collected) == [
        ("bin", False), ("daemon", True), ("nobody", False)]
    assert {s: (dest / s / A / f"{A}.ipynb").read_text() for s in ("bin", "daemon", "nobody")} == {
        "bin": "bin, half copied", "daemon": "daemon again", "nobody": "nobody's"}
    assert second.in_progress == []
    # the exchange keeps every submission as it was; collected copies carry nbgrader's timestamp
    assert len(list(inbound.iterdir())) == 4 and all(p.is_dir() for p in arrived)
    assert (dest / "daemon" / A / "timestamp.txt").read_text().startswith(f"{DAY} 11:00:00")
    assert collect(A, root, "course", dest).kept == ["bin", "daemon", "nobody"]
    assert not [p.name for p in (dest / "daemon").iterdir() if p.name != A]  # no temporary folder left


def test_a_backdated_timestamp_is_dated_by_its_files(exchange, tmp_path):
    root, inbound = exchange
    dest = tmp_path / "submitted"
    # written now, claiming last week (before a due date, say): the kernel's change time counts instead
    folder = _submission(inbound, f"bin+{A}+t1+r1", "bin", "2020-01-01 09:00:00.000000 UTC", "late work")
    changed = max(p.stat().st_ctime for p in [folder, *folder.iterdir()])
    report = collect(A, root, "course", dest)
    assert [s.owner for s in report.backdated] == ["bin"]
    assert "says 2020-01-01 09:00:00 UTC, before its files were written" in report.summary()
    collected = datetime.fromisoformat((dest / "bin" / A / "timestamp.txt").read_text().replace(" UTC", "+00:00"))
    assert abs(collected.timestamp() - changed) < 1.0  # what nbgrader's lateness then reads
    # an honest one, within the slack of its files' time, keeps its own timestamp
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S.%f UTC")
    _submission(inbound, f"daemon+{A}+t2+r2", "daemon", now, "on time")
    report = collect(A, root, "course", dest)
    assert [s.owner for s in report.backdated] == ["bin"]
    assert (dest / "daemon" / A / "timestamp.txt").read_text().startswith(now[:19])
