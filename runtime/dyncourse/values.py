"""The wire format of graded values: arguments in, value trees out.

Both places that call a student's function use it -- the sealed sandbox at grading time and the
formative :func:`dyncourse.check` in the student's own kernel -- so a function is called, and its
answer encoded, in exactly the same way in both.  Nothing here judges anything.

It imports only the standard library at import time: the sandbox imports it before student code
runs, and reads numpy (and python-control) from ``sys.modules`` only once the student has imported
them.
"""

from __future__ import annotations

import sys

__all__ = ["call", "case_spec", "decode_arg", "encode"]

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


def call(fn, kind: str, args: list, options: dict):
    if kind == "call":
        return fn(*[decode_arg(a) for a in args])
    if kind == "attributes":
        return [getattr(fn, name, None) for name in args]
    if kind == "trajectory":
        from .simulate import simulate

        t_span, z0, p, t_eval = (decode_arg(a) for a in args)
        res = simulate(_checked_rhs(fn, len(z0)), t_span, z0, p, t_eval=t_eval, rtol=options.get("rtol", 1e-9),
                       atol=options.get("atol", 1e-12), method=options.get("method", "DOP853"))
        if not res.success:
            raise RuntimeError(f"the solver failed with your right-hand side: {res.message}")
        return res.z
    raise ValueError(f"unknown call kind {kind!r}")


def _is_ndarray(value) -> bool:
    np = sys.modules.get("numpy")
    return np is not None and isinstance(value, np.ndarray)


def _is_np(value, abstract: str) -> bool:
    np = sys.modules.get("numpy")
    return np is not None and isinstance(value, getattr(np, abstract))


def case_spec(value):
    """JSON form of an argument: arrays, dicts and tuples tagged so they are rebuilt exactly.

    Complex numbers (poles) travel as ``{"complex": [re, im]}`` and complex arrays as
    ``{"carray": [[re, im], ...], "shape": [...]}``: JSON has no complex type.
    """
    if _is_ndarray(value):
        if value.dtype.kind == "c":
            arr = value.astype(complex)
            return {"carray": [[z.real, z.imag] for z in arr.ravel().tolist()], "shape": list(arr.shape)}
        return {"array": value.astype(float).tolist()}
    if isinstance(value, complex) or _is_np(value, "complexfloating"):
        return {"complex": [float(value.real), float(value.imag)]}
    if isinstance(value, dict):
        return {"dict": {str(k): case_spec(v) for k, v in value.items()}}
    if isinstance(value, tuple):
        return {"tuple": [case_spec(v) for v in value]}
    if isinstance(value, list):
        return [case_spec(v) for v in value]
    if _is_np(value, "floating") or _is_np(value, "integer"):
        return float(value)
    return value
