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
import types
from importlib import import_module
from pathlib import Path

import nbformat

from .misconceptions import catalogue
from .nbgrader_course import COURSE_ROOT, assignment_ids

__all__ = ["BROKEN_KINDS", "build_samples", "write_samples"]

BROKEN_KINDS = ("truncated-file", "syntax-error", "deleted-check-cell", "raises", "ends-interpreter")
_RUBRIC = "**Rubric for graders"  # where a written answer's model answer ends and its rubric starts
_SOLUTION = re.compile(r"^[ \t]*### (BEGIN|END) SOLUTION[ \t]*\n?", re.MULTILINE)


def _meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def _solution_text(source: str) -> str:
    """The solution region as a student would have written it: without the markers or the graders' rubric."""
    text = _SOLUTION.sub("", source)
    at = text.find(_RUBRIC)
    return text[:at].rstrip() + "\n" if at > 0 else text


def _free_names(fn: ast.FunctionDef) -> set[str]:
    bound = set()
    loads = set()
    for node in ast.walk(ast.Module(body=fn.body, type_ignores=[])):
        if isinstance(node, ast.Name):
            (loads if isinstance(node.ctx, ast.Load) else bound).add(node.id)
        elif isinstance(node, ast.arg):
            bound.add(node.arg)
        elif isinstance(node, ast.FunctionDef):
            bound.add(node.name)
        elif isinstance(node, ast.Import | ast.ImportFrom):
            bound |= {(a.asname or a.name).split(".")[0] for a in node.names}
    for a in fn.args.args + fn.args.kwonlyargs + fn.args.posonlyargs + [fn.args.vararg, fn.args.kwarg]:
        if a is not None:
            bound.add(a.arg)
    return loads - bound - set(dir(builtins))


_TOOL_ROOTS = ("numpy", "math", "scipy", "control", "cmath")


def _function_source(obj, rename: str | None, seen: dict, imports: set) -> bool:
    """Add the source of ``obj`` (and of the helpers it calls) to ``seen``; False if it needs a reference."""
    from .misconceptions import Misconception

    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(obj)))
    except (OSError, TypeError, SyntaxError):
        return False
    node = next((n for n in tree.body if isinstance(n, ast.FunctionDef)), None)
    if node is None:
        return False
    node.decorator_list = []
    node.name = rename or node.name
    seen[node.name] = None  # reserve the name before visiting helpers (recursion)
    module_globals = getattr(obj, "__globals__", {})
    for name in sorted(_free_names(node)):
        if name in seen:
            continue
        value = module_globals.get(name)
        if isinstance(value, types.ModuleType):
            if value.__name__.split(".")[0] not in _TOOL_ROOTS:
                return False
            imports.add(f"import {value.__name__}" if name == value.__name__ else f"import {value.__name__} as {name}")
        elif isinstance(value, Misconception):
            if not _function_source(value.implementation, name, seen, imports):
                return False
        elif isinstance(value, types.FunctionType) and value.__module__ == getattr(obj, "__module__", None):
            if not _function_source(value, None, seen, imports):
                return False
        elif callable(value) and getattr(value, "__module__", "").split(".")[0] in _TOOL_ROOTS:
            public = next((m for m in ("scipy.special", "scipy.integrate", "numpy") if
                           getattr(import_module(m), getattr(value, "__name__", ""), None) is value), None)
            if public is None:
                return False
            imports.add(f"from {public} import {value.__name__}" + ("" if name == value.__name__ else f" as {name}"))
        elif isinstance(value, int | float | str | tuple) and not isinstance(value, bool):
            seen[name] = f"{name} = {value!r}"
        else:
            return False
    seen[node.name] = ast.unparse(node)
    return True


def misconception_source(function: str) -> tuple[str, str] | None:
    """``(name, source)`` of the first misconception for ``function`` that needs no reference answer.

    The wrong function is renamed to ``function``; the helpers it calls from its catalogue come along,
    and the tools it uses (numpy, math, scipy, control) are imported.
    """
    for m in catalogue().get(function, []):
        seen: dict = {}
        imports: set = {"import math", "import numpy as np"}
        if not _function_source(m.implementation, function, seen, imports):
            continue
        main = seen.pop(function)
        helpers = [code for code in seen.values() if code]
        body = "\n\n\n".join([*helpers, main])
        return m.name, "\n".join(sorted(imports)) + f"\n\n\n# A sample mistake: {m.name}\n{body}\n"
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

    Without ``release_root`` every assignment is released first into ``root/release`` (about 11 s), so
    that samples are never made from a release older than the source; a given ``release_root`` is used
    as it is, releasing only the assignments it lacks.
    """
    from .release import release

    if release_root is None:
        release(assignment_ids(root), root=root)
    release_root = Path(release_root or Path(root) / "release")
    missing = [a for a in assignment_ids(root) if not (release_root / a).is_dir()]
    if missing:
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
