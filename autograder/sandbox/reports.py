"""The report channel's lines, bounded in cost before they are parsed, and outputs rebuilt from plain data.

Nothing that comes back from a sandbox is trusted: a line is measured before it is parsed
(:func:`report_cost`), parsed only into a well-formed report (:func:`parse_report`), and every output
is rebuilt from plain numbers and strings (:func:`clean_output`), anything else arriving as "a
malformed value".
"""

from __future__ import annotations

import json
import math
import re

__all__ = ["MAX_CHANNEL", "MAX_DEPTH", "MAX_LINE", "MAX_RESULTS", "clean_output", "clean_tree", "parse_report",
           "report_cost"]


# What one report line may cost the grader to parse.  The largest report of the course's reference answers
# is 86 KB with 4,114 values, 65 objects and 187 lists, nested 6 deep; these bounds are ~100 times that,
# and keep the parser's peak under about 100 MB (an object costs it ~200 bytes, a value ~32).
MAX_LINE = 8 * 1024**2
MAX_VALUES = 1_000_000
MAX_CONTAINERS = 200_000  # lists and objects
MAX_OBJECTS = 100_000
MAX_STRINGS = 100_000
MAX_DEPTH = 32
MAX_RESULTS = 32 * 1024**2  # the results of one run, all exercises together
MAX_CHANNEL = 256 * 1024**2  # the whole report channel of one run
_JSON_TOKENS = re.compile(rb'\\.|["\[\]{}]', re.DOTALL)


def report_cost(line: bytes) -> str | None:
    """Why parsing ``line`` would cost the grader too much, or None when it may be parsed.

    Counted with ``bytes.count`` (an upper bound: a comma or bracket inside a string counts too, which
    only errs on the safe side) and one pass over the brackets and quotes for the depth, so that the
    check costs a fraction of the parse it guards and nothing is built from a line that is refused.
    """
    mib = 1024**2
    if len(line) > MAX_LINE:
        return f"a report of {len(line) / mib:.1f} MiB (at most {MAX_LINE // mib} MiB)"
    objects, lists = line.count(b"{"), line.count(b"[")
    if objects > MAX_OBJECTS:
        return f"a report of over {objects:,} JSON objects (at most {MAX_OBJECTS:,})"
    if objects + lists > MAX_CONTAINERS:
        return f"a report of over {objects + lists:,} lists and objects (at most {MAX_CONTAINERS:,})"
    values = line.count(b",") + objects + lists
    if values > MAX_VALUES:
        return f"a report of over {values:,} values (at most {MAX_VALUES:,})"
    if line.count(b'"') > 2 * MAX_STRINGS:
        return f"a report of over {MAX_STRINGS:,} strings"
    depth, in_string = 0, False
    for match in _JSON_TOKENS.finditer(line):
        token = match.group()
        if in_string:
            in_string = token != b'"'
        elif token == b'"':
            in_string = True
        elif token in (b"[", b"{"):
            depth += 1
            if depth > MAX_DEPTH:
                return f"a report nested over {MAX_DEPTH} levels deep"
        elif token in (b"]", b"}"):
            depth -= 1
    return None


def parse_report(line: bytes, *, cost_checked: bool = False) -> dict | None:
    """A report line as a dict, or None when it is not a well-formed report (never trusted further).

    A line whose parsing would cost too much (:func:`report_cost`) is not parsed at all
    (``cost_checked``: the caller has just checked).
    """
    if not cost_checked and report_cost(line) is not None:
        return None
    try:
        msg = json.loads(line)
    except Exception:  # noqa: BLE001 - bad JSON, bad UTF-8, nesting deep enough for a RecursionError
        return None
    if not isinstance(msg, dict) or not isinstance(msg.get("ev"), str):
        return None
    ev = msg["ev"]
    if ev in ("cell_start", "cell_end") and type(msg.get("i")) is not int:
        return None
    if ev in ("call_start", "result") and not isinstance(msg.get("ex"), str):
        return None
    return msg


_MALFORMED = {"x": "malformed value"}


def _number(v) -> float | None:
    if isinstance(v, bool) or not isinstance(v, int | float):
        return None
    try:
        return float(v)
    except OverflowError:
        return None


def _clean_array(tree: dict) -> dict:
    import numpy as np

    shape, dtype = tree.get("shape"), tree.get("dtype")
    if (dtype not in ("f", "c") or not isinstance(shape, list) or len(shape) > 8
            or not all(type(n) is int and 0 <= n <= 2_000_000 for n in shape)):
        return _MALFORMED
    size = math.prod(shape)
    if size > 2_000_000:
        return _MALFORMED
    data = tree["a"]
    if not (isinstance(data, list) or (shape == [] and dtype == "f" and _number(data) is not None)):
        return _MALFORMED  # the encoder sends nested lists (a bare number for a 0-d array), never text
    try:
        arr = np.array(data)
    except Exception:  # noqa: BLE001 - ragged, too deep, too large
        return _MALFORMED
    if arr.dtype.kind not in "iuf" and arr.size:  # text, objects, integers too large for a float ...
        return _MALFORMED
    arr = arr.astype(np.float64)
    if dtype == "f":
        if arr.shape != tuple(shape):
            return _MALFORMED
        return {"a": arr.tolist(), "dtype": "f", "shape": list(shape)}
    if arr.size != 2 * size or (arr.size and arr.shape != (size, 2)):
        return _MALFORMED
    return {"a": arr.reshape(size, 2).tolist(), "dtype": "c", "shape": list(shape)}


def clean_tree(tree, depth: int = 0):
    """Rebuild a value tree (see :func:`dyncourse.values.encode`) from plain data; anything else is malformed."""
    if depth > 8:
        return {"x": "nested too deeply"}
    if isinstance(tree, list):
        if len(tree) > 200_000:
            return {"x": "sequence too long"}
        return [clean_tree(t, depth + 1) for t in tree]
    if not isinstance(tree, dict):
        return _MALFORMED
    keys = set(tree)
    if keys == {"b"} and isinstance(tree["b"], bool):
        return {"b": tree["b"]}
    if keys == {"f"} and _number(tree["f"]) is not None:
        return {"f": _number(tree["f"])}
    if keys == {"c"} and isinstance(tree["c"], list) and len(tree["c"]) == 2:
        re, im = (_number(v) for v in tree["c"])
        return _MALFORMED if re is None or im is None else {"c": [re, im]}
    if keys == {"s"} and isinstance(tree["s"], str):
        return {"s": tree["s"][:10000]}
    if keys == {"none"}:
        return {"none": 1}
    if keys == {"x"} and isinstance(tree["x"], str):
        return {"x": tree["x"][:200]}
    if keys == {"a", "dtype", "shape"}:
        return _clean_array(tree)
    if keys == {"tf"} and isinstance(tree["tf"], dict) and set(tree["tf"]) == {"num", "den"}:
        parts = {}
        for key in ("num", "den"):
            coeffs = tree["tf"][key]
            if not isinstance(coeffs, list) or len(coeffs) > 100:
                return _MALFORMED
            values = [_number(c) for c in coeffs]
            if any(v is None for v in values):
                return _MALFORMED
            parts[key] = values
        return {"tf": parts}
    return _MALFORMED


def clean_output(out) -> dict:
    if isinstance(out, dict) and "ok" in out:
        return {"ok": clean_tree(out["ok"])}
    if isinstance(out, dict) and "error" in out:
        return {"error": str(out["error"])[:500]}
    return {"error": "a malformed report (not an output)"}
