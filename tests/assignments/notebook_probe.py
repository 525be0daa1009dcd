"""Run a chapter notebook top to bottom with a probe cell appended, as the chapter tests do."""

from __future__ import annotations

import json
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient


def execute_with_probe(path: Path, probe: str):
    """Execute the notebook at ``path`` plus a last cell ``probe`` that prints one JSON line.

    Returns ``(seconds, executed notebook, the probe's JSON)``; raises ``CellExecutionError`` on the
    first failing cell.
    """
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(probe))
    client = NotebookClient(nb, kernel_name="python3", timeout=120, resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - start
    text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.output_type == "stream")
    return elapsed, nb, json.loads(text.strip().splitlines()[-1])
