"""The student runtime as a student's machine installs it: ``.venv-student`` (``make test`` builds it).

That environment holds ``pip install ./runtime[lab]`` and nothing of the instructor side.  These tests
check that what is installed there is the runtime's source and only it, that the answer key cannot be
imported, and that the released notebooks work there: a complete answer passes every check, a blank
one fails them, and a catalogued mistake is named -- all judged from the shipped check data alone.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
STUDENT_PYTHON = ROOT / ".venv-student" / "bin" / "python"
RUNTIME = ROOT / "runtime" / "dyncourse"
SAMPLES = ROOT / "assignments" / "samples"

pytestmark = pytest.mark.skipif(not STUDENT_PYTHON.is_file(),
                                reason="no .venv-student: `make test` (or `make .venv-student/.installed`) builds it")


def _student(code: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run ``code`` in the student environment, from ``cwd`` (not this checkout, which holds the answer key)."""
    env = {k: v for k, v in (env or os.environ).items() if k != "PYTHONPATH"}
    return subprocess.run([str(STUDENT_PYTHON), "-c", code], capture_output=True, text=True, timeout=300,
                          cwd=cwd, env=env)


def _digests(folder: Path) -> dict[str, str]:
    return {str(f.relative_to(folder)): hashlib.sha256(f.read_bytes()).hexdigest()
            for f in sorted(folder.rglob("*")) if f.is_file() and "__pycache__" not in f.parts}


def test_the_installed_runtime_is_the_source_and_not_editable(tmp_path):
    found = _student("import dyncourse, json; print(json.dumps(dyncourse.__path__[0]))", tmp_path)
    assert found.returncode == 0, found.stderr
    installed = Path(json.loads(found.stdout))
    assert "site-packages" in installed.parts, f"{installed} is not an installed copy"
    assert _digests(installed) == _digests(RUNTIME), "the student environment is stale: make .venv-student/.installed"


def test_the_answer_key_cannot_be_imported_there(tmp_path):
    probe = _student("""
import importlib, json, pkgutil, sys
import dyncourse
mods = [m.name for m in pkgutil.walk_packages(dyncourse.__path__, prefix="dyncourse.")]
for m in mods:
    importlib.import_module(m)
missing = []
for name in ("course", "autograder", "course.pendulum"):
    try:
        importlib.import_module(name)
    except ModuleNotFoundError:
        missing.append(name)
from importlib.metadata import distributions
print(json.dumps({"modules": mods, "missing": missing,
                  "loaded": sorted(m for m in sys.modules if m.split(".")[0] in ("course", "autograder")),
                  "dists": sorted(d.metadata["Name"].lower() for d in distributions())}))
""", tmp_path)
    assert probe.returncode == 0, probe.stderr[-2000:]
    seen = json.loads(probe.stdout)
    assert len(seen["modules"]) > 25  # every module of the runtime imported, widgets included
    assert seen["missing"] == ["course", "autograder", "course.pendulum"]
    assert seen["loaded"] == []
    assert "dyncourse" in seen["dists"] and "dyncourse-instructor" not in seen["dists"]


def _run_notebook(nb: Path, tmp_path: Path) -> list[dict]:
    """Execute ``nb`` with the student environment's kernel; the check cells' verdicts, in order."""
    out = tmp_path / nb.name
    script = f"""
import json, nbformat
from nbclient import NotebookClient
nb = nbformat.read({str(nb)!r}, as_version=4)
NotebookClient(nb, timeout=240, kernel_name="python3", allow_errors=True,
               resources={{"metadata": {{"path": {str(tmp_path)!r}}}}}).execute()
nbformat.write(nb, {str(out)!r})
"""
    tmp_path.mkdir(parents=True, exist_ok=True)
    ran = _student(script, tmp_path, env={**os.environ, "MPLBACKEND": "Agg"})
    assert ran.returncode == 0, ran.stderr[-3000:]
    executed = json.loads(out.read_text())
    verdicts = []
    for cell in executed["cells"]:
        meta = cell.get("metadata", {}).get("nbgrader", {})
        if cell["cell_type"] != "code" or not meta.get("grade") or meta.get("solution"):
            continue
        if "check(" not in "".join(cell["source"]):
            continue
        errors = [o for o in cell.get("outputs", []) if o["output_type"] == "error"]
        texts = "".join("".join(o.get("text", "")) + "".join(o.get("data", {}).get("text/plain", ""))
                        for o in cell.get("outputs", []))
        verdicts.append({"id": meta["grade_id"], "error": errors[0]["evalue"] if errors else None,
                         "ename": errors[0]["ename"] if errors else None, "text": texts})
    return verdicts


ASSIGNMENTS = sorted(p.name for p in (ROOT / "assignments" / "source").iterdir() if p.is_dir())


def _sample(student: str, assignment: str) -> Path:
    return SAMPLES / student / assignment / f"{assignment}.ipynb"


@pytest.mark.slow
@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_released_notebook_in_the_student_env(assignment, tmp_path):
    """ada's complete answers pass, dee's blank notebook fails, ben's catalogued mistakes are named."""
    from autograder.registry import by_assignment

    graded = sum(1 for ex in by_assignment(assignment) if ex.arg_names)
    ada = _run_notebook(_sample("ada", assignment), tmp_path / "ada")
    assert len(ada) == graded and all(v["error"] is None for v in ada), ada
    assert all("status='passed'" in v["text"] for v in ada), ada

    dee = _run_notebook(_sample("dee", assignment), tmp_path / "dee")
    assert len(dee) == graded and all(v["ename"] == "CheckFailed" for v in dee), dee
    assert all("not defined as a function yet" in v["error"] or "NotImplementedError" in v["error"]
               for v in dee), dee

    ben = _run_notebook(_sample("ben", assignment), tmp_path / "ben")
    assert len(ben) == graded
    named = [v for v in ben if v["error"] and "known mistake" in v["error"]]
    assert named, ben
