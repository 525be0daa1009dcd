"""The shipped sample submissions: four students per assignment, made from the notebooks themselves.

``assignments/samples/<student>/<assignment>/<notebook>.ipynb`` (nbgrader's layout) holds, for every
assignment:

* ``ada`` -- complete: every solution as the instructor wrote it, written answers filled in;
* ``ben`` -- partly wrong: every other graded function replaced by one of its catalogued
  misconceptions (the first one that needs nothing but ``math`` and ``numpy``);
* ``cy`` -- broken, a different way per assignment: a truncated file, a syntax error, a deleted
  check cell, a function that raises, a function that ends the interpreter;
* ``dee`` -- blank: the released notebook, untouched.

``python -m autograder.samples`` rewrites them; a test checks that the shipped files are up to date.
"""

from __future__ import annotations

import ast
import builtins
import inspect
import json
import re
import shutil
import textwrap
from pathlib import Path

import nbformat

from .misconceptions import catalogue
from .nbgrader_course import COURSE_ROOT, assignment_ids

__all__ = ["BROKEN_KINDS", "build_samples", "write_samples"]

BROKEN_KINDS = ("truncated-file", "syntax-error", "deleted-check-cell", "raises", "ends-interpreter")
_ALLOWED_GLOBALS = set(dir(builtins)) | {"np", "math"}
_SOLUTION = re.compile(r"^[ \t]*### (BEGIN|END) SOLUTION[ \t]*\n?", re.MULTILINE)


def _meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def _solution_text(source: str) -> str:
    return _SOLUTION.sub("", source)


def _free_names(fn: ast.FunctionDef) -> set[str]:
    bound = {a.arg for a in fn.args.args + fn.args.kwonlyargs + fn.args.posonlyargs}
    if fn.args.vararg:
        bound.add(fn.args.vararg.arg)
    if fn.args.kwarg:
        bound.add(fn.args.kwarg.arg)
    loads = set()
    for node in ast.walk(fn):
        if isinstance(node, ast.Name):
            (loads if isinstance(node.ctx, ast.Load) else bound).add(node.id)
        elif isinstance(node, ast.arg):
            bound.add(node.arg)
        elif isinstance(node, ast.FunctionDef | ast.Lambda) and node is not fn:
            if isinstance(node, ast.FunctionDef):
                bound.add(node.name)
        elif isinstance(node, ast.comprehension):
            for t in ast.walk(node.target):
                if isinstance(t, ast.Name):
                    bound.add(t.id)
        elif isinstance(node, ast.Import | ast.ImportFrom):
            bound |= {(a.asname or a.name).split(".")[0] for a in node.names}
    return loads - bound - _ALLOWED_GLOBALS


def misconception_source(function: str) -> tuple[str, str] | None:
    """``(name, source)`` of the first self-contained misconception for ``function``, renamed to it."""
    for m in catalogue().get(function, []):
        try:
            src = textwrap.dedent(inspect.getsource(m.implementation))
        except (OSError, TypeError):
            continue
        tree = ast.parse(src)
        fn = next((n for n in tree.body if isinstance(n, ast.FunctionDef)), None)
        if fn is None or _free_names(fn):
            continue
        fn.decorator_list = []
        fn.name = function
        body = ast.unparse(fn)
        return m.name, f"import math\n\nimport numpy as np\n\n\n# A sample mistake: {m.name}\n{body}\n"
    return None


def _graded_functions(nb) -> list[str]:
    return [_meta(c)["grade_id"][len("solution_"):] for c in nb.cells
            if _meta(c).get("solution") and _meta(c).get("grade_id", "").startswith("solution_")
            and c.cell_type == "code"]


def build_samples(source_nb, released_nb, index: int) -> dict[str, str]:
    """The four students' versions of one notebook, as text (a truncated file is not valid JSON)."""
    def filled(nb_src, wrong: set[str]):
        nb = nbformat.from_dict(json.loads(nbformat.writes(released_nb)))
        src_cells = {_meta(c).get("grade_id"): c for c in nb_src.cells if _meta(c).get("grade_id")}
        for cell in nb.cells:
            gid = _meta(cell).get("grade_id")
            if not gid or not _meta(cell).get("solution"):
                continue
            function = gid[len("solution_"):] if gid.startswith("solution_") else None
            if function in wrong:
                found = misconception_source(function)
                cell.source = found[1] if found else cell.source
            elif gid in src_cells:
                cell.source = _solution_text(src_cells[gid].source)
        return nb

    functions = _graded_functions(source_nb)
    wrong = {f for f in functions[::2] if misconception_source(f)}
    ada = filled(source_nb, set())
    ben = filled(source_nb, wrong)
    cy = filled(source_nb, set())
    kind = BROKEN_KINDS[index % len(BROKEN_KINDS)]
    first = functions[0] if functions else None
    if kind == "deleted-check-cell" and first:
        cy.cells = [c for c in cy.cells if _meta(c).get("grade_id") != f"test_{first}"]
    elif kind in ("syntax-error", "raises", "ends-interpreter") and first:
        for cell in cy.cells:
            if _meta(cell).get("grade_id") == f"solution_{first}":
                head = cell.source.split("\n", 1)[0]  # the def line
                body = {"syntax-error": "    return [1, 2,,]",
                        "raises": "    return 1 / 0",
                        "ends-interpreter": "    import os\n    os._exit(1)"}[kind]
                cell.source = f"{head}\n{body}\n"
    out = {"ada": nbformat.writes(ada) + "\n", "ben": nbformat.writes(ben) + "\n",
           "dee": nbformat.writes(released_nb) + "\n"}
    cy_text = nbformat.writes(cy) + "\n"
    out["cy"] = cy_text[: len(cy_text) // 2] if kind == "truncated-file" else cy_text
    return out


def write_samples(root: Path = COURSE_ROOT, release_root: Path | None = None,
                  dest: Path | None = None) -> list[Path]:
    """Rewrite ``dest`` (default ``root/samples``) from the source and released notebooks.

    Releases first when ``release_root`` (default ``root/release``) lacks an assignment.
    """
    release_root = Path(release_root or Path(root) / "release")
    missing = [a for a in assignment_ids(root) if not (release_root / a).is_dir()]
    if missing:
        from .release import release

        release(missing, root=root)
    samples = Path(dest or Path(root) / "samples")
    if samples.exists():
        shutil.rmtree(samples)
    written = []
    for index, assignment in enumerate(assignment_ids(root)):
        for src_path in sorted((Path(root) / "source" / assignment).glob("*.ipynb")):
            released = nbformat.read(release_root / assignment / src_path.name, as_version=4)
            versions = build_samples(nbformat.read(src_path, as_version=4), released, index)
            for student, text in versions.items():
                dest = samples / student / assignment / src_path.name
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_text(text, encoding="utf-8")
                written.append(dest)
    return written


if __name__ == "__main__":
    for path in write_samples():
        print(path)
