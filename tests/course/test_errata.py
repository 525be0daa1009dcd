"""course/ERRATA.md: current with its fragments, every entry shown by a test that exists."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from autograder.misconceptions import catalogue

ROOT = Path(__file__).resolve().parents[2]


def _builder():
    spec = importlib.util.spec_from_file_location("build_errata", ROOT / "scripts" / "build_errata.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


BUILD = _builder()
TEXT = (ROOT / "course" / "ERRATA.md").read_text(encoding="utf-8")
ENTRIES = re.findall(r"(?ms)^### (\S+:\d+) -- (.*?)(?=^### |^## |\Z)", TEXT)


def test_errata_file_is_assembled_from_the_current_fragments():
    assert TEXT == BUILD.assemble(), "run: python scripts/build_errata.py"


def test_errata_lists_the_known_seed_errors():
    ids = {eid for eid, _ in ENTRIES}
    # The design names these two; they must be among the entries.
    titles = " ".join(body.split("\n", 1)[0].lower() for _, body in ENTRIES)
    assert "cot(theta)" in titles and "divided by the mass" in titles
    assert len(ids) >= 10


@pytest.mark.parametrize(("eid", "body"), ENTRIES, ids=[e for e, _ in ENTRIES])
def test_each_entry_says_what_the_seed_has_what_is_right_and_which_test_shows_it(eid, body):
    assert "- Seed:" in body and "- Right:" in body and "- Shown by:" in body, eid
    refs = re.findall(r"`(tests/[\w/]+\.py)::(\w+)", body)
    assert refs, f"{eid} names no test"
    for path, name in refs:
        source = (ROOT / path).read_text(encoding="utf-8")
        assert re.search(rf"(?m)^\s*def {name}\(", source), f"{eid}: {path}::{name} does not exist"


def test_misconceptions_cite_existing_errata_entries():
    ids = {eid for eid, _ in ENTRIES}
    cited = {m.errata for ms in catalogue().values() for m in ms if m.errata}
    assert cited, "no misconception cites the errata"
    assert cited <= ids, f"misconceptions cite missing entries: {sorted(cited - ids)}"
