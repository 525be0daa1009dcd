"""The program that runs inside the sealed sandbox: student code in, plain data out.

It is copied into the sandbox's throw-away working directory and run as ``python -I -S child.py`` (the
rest of ``autograder`` is hidden from it).  It must therefore import nothing of this project and only
the standard library before the student's code runs.

Protocol: the job (JSON) arrives on stdin; reports go out as JSON lines on the file descriptor named in the job::

    {"ev": "ready"}
    {"ev": "cell_start", "i": 2, "j": 0, "line": 1}   (one per top-level statement of the cell)
    {"ev": "cell_end", "i": 2, "error": null}
    {"ev": "call_start", "ex": "pendulum_rhs"}
    {"ev": "result", "ex": "pendulum_rhs", "outputs": [<value tree>, ...]}
    {"ev": "done"}

Nothing here decides a score: a student who forges these lines can only claim outputs, which the
grader compares with its own reference values.  Values are encoded as *value trees* (see
:func:`encode`) so that foreign objects never leave the sandbox: an object that pretends to be a
number arrives at the grader as ``{"x": "<type name>"}``.
"""

from __future__ import annotations

import json
import os
import sys

# Types accepted as numbers.  Exact type checks (not isinstance) so that subclasses with rigged
# __eq__/__float__ are reported as foreign objects instead of being trusted.
_INT_TYPES = (int,)
_FLOAT_TYPES = (float,)


def encode(value, _depth=0):
    """Encode ``value`` as a JSON-able value tree of plain numbers, strings and lists.

    ``{"f": x}`` real scalar, ``{"c": [re, im]}`` complex scalar, ``{"s": text}`` string,
    ``{"b": bool}``, ``[...]`` list or tuple, ``{"a": nested, "dtype": "f"|"c", "shape": [...]}``
    ndarray, ``{"tf": {"num": [...], "den": [...]}}`` SISO transfer function, ``{"none": 1}``,
    ``{"x": type name}`` anything else.
    """
    if _depth > 6:
        return {"x": "nested too deeply"}
    t = type(value)
    if t is bool:
        return {"b": value}
    if t in _INT_TYPES or t in _FLOAT_TYPES:
        return {"f": float(value)}
    if t is complex:
        return {"c": [value.real, value.imag]}
    if t is str:
        return {"s": value[:10000]}
    if value is None:
        return {"none": 1}
    if t in (list, tuple):
        if len(value) > 200000:
            return {"x": f"{t.__name__} of {len(value)} items (too long)"}
        return [encode(v, _depth + 1) for v in value]
    np = sys.modules.get("numpy")
    if np is not None:
        if t is np.ndarray:
            kind = value.dtype.kind
            if value.size > 2_000_000:
                return {"x": f"ndarray of {value.size} elements (too large)"}
            if kind in "biuf":
                if kind == "b":
                    return {"x": "ndarray of booleans"}
                arr = value.astype(np.float64)
                return {"a": arr.tolist(), "dtype": "f", "shape": list(arr.shape)}
            if kind == "c":
                arr = value.astype(np.complex128)
                return {"a": [[z.real, z.imag] for z in arr.ravel().tolist()], "dtype": "c",
                        "shape": list(arr.shape)}
            return {"x": f"ndarray of dtype {value.dtype}"}
        if t in (np.float64, np.float32, np.float16, np.int64, np.int32, np.int16, np.int8,
                 np.uint64, np.uint32, np.uint16, np.uint8):
            return {"f": float(value)}
        if t in (np.complex128, np.complex64):
            return {"c": [float(value.real), float(value.imag)]}
        if t is np.bool_:
            return {"b": bool(value)}
    control = sys.modules.get("control")
    if control is not None and t is getattr(control, "TransferFunction", None):
        try:
            if value.ninputs != 1 or value.noutputs != 1:
                return {"x": "TransferFunction that is not single-input single-output"}
            num = [float(c) for c in np.atleast_1d(np.asarray(value.num[0][0], dtype=float))]
            den = [float(c) for c in np.atleast_1d(np.asarray(value.den[0][0], dtype=float))]
            return {"tf": {"num": num, "den": den}}
        except Exception as exc:  # a broken object is the student's answer, reported as such
            return {"x": f"TransferFunction that could not be read ({type(exc).__name__})"}
    return {"x": t.__name__}


def decode_arg(spec):
    """Build a fresh argument from its JSON form: ``{"array": [...]}`` -> ndarray (``"carray"`` complex),
    ``{"complex": [re, im]}`` -> complex, others as is."""
    if isinstance(spec, dict) and "array" in spec:
        import numpy

        return numpy.array(spec["array"], dtype=float)
    if isinstance(spec, dict) and "carray" in spec:
        import numpy

        pairs = numpy.array(spec["carray"], dtype=float).reshape(-1, 2)
        return (pairs[:, 0] + 1j * pairs[:, 1]).reshape(spec["shape"])
    if isinstance(spec, dict) and "complex" in spec:
        re, im = spec["complex"]
        return complex(float(re), float(im))
    if isinstance(spec, dict) and "dict" in spec:
        return {k: decode_arg(v) for k, v in spec["dict"].items()}
    if isinstance(spec, dict) and "tuple" in spec:
        return tuple(decode_arg(v) for v in spec["tuple"])
    if isinstance(spec, list):
        return [decode_arg(v) for v in spec]
    return spec


def strip_magics(source: str) -> str:
    """Drop IPython magics and shell escapes, which mean nothing outside a kernel."""
    lines = source.splitlines()
    if lines and lines[0].lstrip().startswith("%%"):
        return ""
    kept = []
    for line in lines:
        stripped = line.lstrip()
        if stripped.startswith(("%", "!")) or stripped.endswith("?") and stripped[:-1].isidentifier():
            kept.append(line[: len(line) - len(stripped)] + "pass")
        else:
            kept.append(line)
    return "\n".join(kept)


def _statements(source: str, filename: str) -> list:
    """The cell's top-level statements, each compiled on its own: ``[(line, code), ...]``.

    Run one by one, so that a statement that hangs or kills the interpreter can be skipped alone
    (a ``def`` before a runaway loop in the same cell still counts).  Compiled as the student wrote
    them: with the cell's own ``__future__`` imports and none of this file's.
    """
    import __future__

    import ast

    tree = ast.parse(source, filename)
    flags, out = 0, []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module == "__future__":
            for alias in node.names:
                feature = getattr(__future__, alias.name, None)
                flags |= getattr(feature, "compiler_flag", 0)
        module = ast.Module(body=[node], type_ignores=[])
        out.append((node.lineno, compile(module, filename, "exec", flags=flags, dont_inherit=True)))
    return out


def _describe(exc: BaseException) -> str:
    text = str(exc)
    if len(text) > 300:
        text = text[:300] + "..."
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


class _Reporter:
    def __init__(self, fd: int):
        self._fd = fd

    def send(self, **message) -> None:
        data = (json.dumps(message, allow_nan=True) + "\n").encode()
        view = memoryview(data)
        while view:
            n = os.write(self._fd, view)
            view = view[n:]


def _seal(job: dict) -> None:
    """Hide what graded code must not see, give it a private writable folder, drop privileges.

    Hiding and mounting happen only when run as root (inside the grader's private namespaces).
    After the user id changes the kernel forgets the death signal ``unshare`` gave us, so it is set
    again: if the grader dies, so does this process and with it the whole PID namespace.
    """
    seal = job.get("seal") or {}
    root = os.geteuid() == 0
    if seal.get("hide") and root:
        hide_paths(seal["hide"], seal.get("stash", "/run"))
    scratch = seal.get("scratch")
    if scratch and scratch.get("mount") and root:
        owner = f",uid={seal['uid']},gid={seal['gid']}" if seal.get("uid") is not None else ""
        _mount("none", scratch["path"], "tmpfs", _MS_NOSUID | _MS_NODEV,
               f"size={int(scratch['size'])},nr_inodes=20000,mode=0700{owner}")
    if seal.get("rlimits"):
        import resource

        for name, value in seal["rlimits"].items():
            lim = getattr(resource, name)
            resource.setrlimit(lim, (value, value))
    if root and seal.get("uid") is not None:
        os.setgroups([])
        os.setgid(seal["gid"])
        os.setuid(seal["uid"])
        _die_with_parent()
    if scratch:
        os.chdir(scratch["path"])


def _die_with_parent() -> None:
    import ctypes
    import signal

    libc = ctypes.CDLL(None, use_errno=True)
    pr_set_pdeathsig = 1
    libc.prctl(pr_set_pdeathsig, int(signal.SIGKILL), 0, 0, 0)


_MS_RDONLY, _MS_NOSUID, _MS_NODEV, _MS_REMOUNT = 1, 2, 4, 32
_MS_BIND, _MS_MOVE, _MS_REC, _MS_PRIVATE = 4096, 8192, 16384, 1 << 18


def _mount(source, target, fstype, flags, data=""):
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    libc.mount.argtypes = [ctypes.c_char_p] * 3 + [ctypes.c_ulong, ctypes.c_char_p]
    enc = lambda s: None if s is None else s.encode()  # noqa: E731
    if libc.mount(enc(source), enc(target), enc(fstype), flags, enc(data)) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"mount {source} -> {target}: {os.strerror(err)}")


def hide_paths(plan, stash_root):
    """Cover each hidden folder with an empty read-only tmpfs, keeping chosen sub-folders visible.

    ``plan`` is a list of ``[hidden, [exposed, ...]]``.  Runs in a private mount namespace (the
    grader starts us under ``unshare --mount``), so the host never sees these mounts.
    """
    _mount(None, "/", None, _MS_REC | _MS_PRIVATE)
    _mount("none", stash_root, "tmpfs", 0, "mode=0700,size=1m")
    for n, (hidden, exposed) in enumerate(plan):
        if not os.path.isdir(hidden):
            continue
        stashed = []
        for k, path in enumerate(exposed):
            if os.path.exists(path):
                slot = os.path.join(stash_root, f"{n}-{k}")
                os.mkdir(slot)
                _mount(path, slot, None, _MS_BIND | _MS_REC)
                stashed.append((slot, path))
        _mount("none", hidden, "tmpfs", 0, "mode=0755,size=1m")
        for slot, path in stashed:
            os.makedirs(path, exist_ok=True)
            _mount(slot, path, None, _MS_MOVE)
        _mount("none", hidden, "tmpfs", _MS_REMOUNT | _MS_RDONLY, "mode=0755,size=1m")


def _checked_rhs(fn, n: int):
    """``fn`` as the solver sees it: each derivative must be ``n`` finite plain numbers.

    The solver would otherwise take whatever comes back: NaN makes it shrink its step for ever, and
    a self-similar object (``x[i] is x``) sends numpy's shape discovery down a deep recursion.
    Failing at once gives the student a message instead of a timeout.  The solver's state is
    passed as a copy, so a function that writes into ``z`` cannot corrupt the integration.
    """
    import numpy as np

    plain = (int, float, np.float64, np.float32, np.int64, np.int32)

    def rhs(t, z, p):
        out = fn(t, z.copy(), p)
        if type(out) is np.ndarray and out.dtype.kind in "iuf" and out.shape == (n,):
            dz = out.astype(float)
        elif type(out) in (list, tuple) and len(out) == n and all(type(v) in plain for v in out):
            dz = np.array([float(v) for v in out])
        else:
            raise TypeError(f"the right-hand side returned {_describe_value(out)} at t = {t:.6g}; "
                            f"the solver needs a sequence of {n} plain numbers")
        if not np.all(np.isfinite(dz)):
            raise FloatingPointError(f"the right-hand side returned {dz.tolist()} at t = {t:.6g}, "
                                     f"z = {z.tolist()}: not finite")
        return dz

    return rhs


def _describe_value(value) -> str:
    """A short description of a returned value (its type and, for sequences, length or shape)."""
    t = type(value)
    if t in (list, tuple):
        return f"a {t.__name__} of {len(value)} items"
    shape = getattr(value, "shape", None) if t.__name__ == "ndarray" else None
    if shape is not None:
        return f"an array of shape {tuple(shape)} and dtype {value.dtype}"
    return f"an object of type {t.__name__}"


def _call(fn, kind: str, args: list, options: dict):
    if kind == "call":
        return fn(*[decode_arg(a) for a in args])
    if kind == "attributes":
        return [getattr(fn, name, None) for name in args]
    if kind == "trajectory":
        from course.simulate import simulate

        t_span, z0, p, t_eval = (decode_arg(a) for a in args)
        res = simulate(_checked_rhs(fn, len(z0)), t_span, z0, p, t_eval=t_eval, rtol=options.get("rtol", 1e-9),
                       atol=options.get("atol", 1e-12), method=options.get("method", "DOP853"))
        if not res.success:
            raise RuntimeError(f"the solver failed with your right-hand side: {res.message}")
        return res.z
    raise ValueError(f"unknown call kind {kind!r}")


def main() -> None:
    job = json.loads(sys.stdin.read())
    report = _Reporter(int(job["fd"]))
    sys.path[:0] = job["path"]
    os.environ.update(job.get("env", {}))
    for module in job.get("preload", []):
        __import__(module)
    _seal(job)
    # The student's prints go nowhere: scores never depend on output, and floods cost nothing.
    devnull = os.open(os.devnull, os.O_RDWR)
    os.dup2(devnull, 0)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    report.send(ev="ready")

    namespace = {"__name__": "__main__", "__builtins__": __builtins__}
    skip = {(i, j) for i, j in job.get("skip", [])}  # (cell, statement); statement None: the whole cell
    for i, source in enumerate(job["cells"]):
        if (i, None) in skip:
            continue
        error = None
        try:
            statements = _statements(strip_magics(source), f"<cell {i}>")
        except BaseException as exc:  # noqa: BLE001 - a syntax error, or a cell too deep to parse
            report.send(ev="cell_start", i=i, j=None, line=1)
            statements, error = [], _describe(exc)
        for j, (line, code) in enumerate(statements):
            if (i, j) in skip:
                continue
            report.send(ev="cell_start", i=i, j=j, line=line)
            try:
                exec(code, namespace)
            except BaseException as exc:  # noqa: BLE001 - SystemExit and KeyboardInterrupt too
                error = _describe(exc)
                break
        report.send(ev="cell_end", i=i, error=error)

    for call in job["calls"]:
        ex = call["exercise"]
        report.send(ev="call_start", ex=ex)
        fn = namespace.get(call["function"])
        if fn is None or not callable(fn):
            report.send(ev="result", ex=ex, missing=True, outputs=[])
            continue
        outputs = []
        for case in call["cases"]:
            try:
                value = _call(fn, case.get("kind", call.get("kind", "call")), case["args"],
                              case.get("options", {}))
                outputs.append({"ok": encode(value)})
            except BaseException as exc:  # noqa: BLE001
                outputs.append({"error": _describe(exc)})
        report.send(ev="result", ex=ex, outputs=outputs)
    report.send(ev="done")
    os._exit(0)  # skip atexit handlers and thread joins the student may have registered


if __name__ == "__main__":
    main()
