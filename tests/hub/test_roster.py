"""The roster's reading and its plan (who is added, kept, dropped): pure functions, no root needed."""

import json

import pytest

from autograder.errors import CourseError
from autograder.hub.roster import RosterEntry, plan_roster, read_roster, write_roster_state


def test_read_roster_columns_and_names():
    entries = read_roster("\ufeffstudent_id,name,email\nada,Ada King Lovelace,ada@example.edu\n\nben,Ben,\n")
    assert [e.student_id for e in entries] == ["ada", "ben"]
    assert entries[0].first_last == ("Ada King", "Lovelace")
    assert entries[1].first_last == ("Ben", "")
    assert entries[0].email == "ada@example.edu"


@pytest.mark.parametrize("text, words", [
    ("id,name\nada,Ada\n", "no student_id column"),
    ("student_id\nAda\n", "cannot be a Unix login"),
    ("student_id\nada;rm\n", "cannot be a Unix login"),
    ("student_id\nada\nada\n", "listed twice"),
])
def test_read_roster_refuses(text, words):
    with pytest.raises(CourseError, match=words):
        read_roster(text)


def test_plan_adds_keeps_drops():
    entries = [RosterEntry("ada"), RosterEntry("cy"), RosterEntry("dee")]
    plan = plan_roster(entries, {"ada", "ben"})
    assert plan.add == ["cy", "dee"]
    assert plan.keep == ["ada"]
    assert plan.drop == ["ben"]
    assert plan.conflicts == []


def test_plan_again_changes_nothing():
    entries = [RosterEntry("ada"), RosterEntry("ben")]
    plan = plan_roster(entries, {"ada", "ben"})
    assert (plan.add, plan.drop, plan.keep) == ([], [], ["ada", "ben"])


def test_plan_refuses_instructors_as_students():
    plan = plan_roster([RosterEntry("prof"), RosterEntry("ada")], set(), reserved={"prof", "grader-x"})
    assert plan.conflicts == ["prof"]
    assert plan.add == ["ada"]


def test_roster_state_lists_the_class(tmp_path):
    entries = [RosterEntry("ada", "Ada L"), RosterEntry("cy")]
    plan = plan_roster(entries, {"ben"})
    write_roster_state(tmp_path / "roster.json", entries, plan)
    data = json.loads((tmp_path / "roster.json").read_text())
    assert data["students"] == ["ada", "cy"]
    assert data["entries"]["ada"]["name"] == "Ada L"
