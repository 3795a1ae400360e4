"""The regrade worker: runs a student's code in a sandbox and answers calls with plain data.

This file has two roles. Run as a program (``python worker.py RFD WFD``, inside the sandbox,
started by :mod:`ddglib.course.regrade_session`) it is the *untrusted* side: it executes the
student's cells in an IPython shell and calls the student's functions on the inputs it receives.
Imported, it provides the message format both sides share: a frame is an 8-byte length and an
``.npz`` archive (``numpy.savez``) holding the arrays and one JSON document that describes the
value. The trusted side reads frames with :func:`decode_frame`, which loads the archive with
``allow_pickle=False`` and accepts only numbers, strings, ``None``, numpy arrays of numbers or
booleans, scipy.sparse matrices given as arrays, and tuples and lists of those: no object the
student made ever reaches the grading process, only data.

Only numpy is imported at module level (the worker imports IPython and scipy when it runs).
"""

from __future__ import annotations

import io
import json
import os
import struct
import sys

import numpy as np

MAX_FRAME_BYTES = 256 * 1024**2
MAX_META_BYTES = 16 * 1024**2
MAX_ITEMS = 100_000
MAX_DEPTH = 24
MAX_STR = 100_000
_NUMERIC_KINDS = "biufc"
_SPARSE_FORMATS = ("csr", "csc", "coo", "bsr", "dia", "dok", "lil")


class FrameError(ValueError):
    """A frame that is not what the protocol allows (too big, not numbers, malformed)."""


class Rejected:
    """Stands for a value the worker could not send as plain data (its type's name only)."""

    def __init__(self, type_name: str):
        self.type_name = str(type_name)[:200]

    def __repr__(self) -> str:
        return f"Rejected({self.type_name})"


class Recipe:
    """Trusted -> worker only: an object to rebuild there as ``ddglib.<fn>(*args, **kwargs)``."""

    def __init__(self, fn: str, args: tuple, kwargs: dict):
        self.fn, self.args, self.kwargs = fn, args, kwargs


# ---------------------------------------------------------------------------------------------
# encoding (either side)
# ---------------------------------------------------------------------------------------------


def _type_name(x) -> str:
    t = type(x)
    mod = getattr(t, "__module__", "") or ""
    return t.__name__ if mod == "builtins" else f"{mod}.{t.__name__}"


class _Encoder:
    def __init__(self, allow_recipes: bool):
        self.arrays: dict[str, np.ndarray] = {}
        self.allow_recipes = allow_recipes
        self.count = 0

    def _array(self, a: np.ndarray) -> str:
        key = f"a{len(self.arrays)}"
        self.arrays[key] = a
        return key

    def enc(self, x, depth: int = 0):
        self.count += 1
        if depth > MAX_DEPTH or self.count > MAX_ITEMS:
            return {"t": "rejected", "type": "a structure too deep or too large"}
        if x is None:
            return {"t": "none"}
        if isinstance(x, (bool, np.bool_)) and type(x) in (bool, np.bool_):
            if type(x) is bool:
                return {"t": "bool", "v": bool(x)}
            return {"t": "scalar", "k": self._array(np.asarray(x))}
        if type(x) is int:
            return {"t": "int", "v": str(int(x))}
        if type(x) is float:
            return {"t": "float", "v": float.hex(float(x))}
        if type(x) is complex:
            return {"t": "complex", "re": float.hex(x.real), "im": float.hex(x.imag)}
        if type(x) is str:
            return {"t": "str", "v": x[:MAX_STR]}
        if isinstance(x, np.generic):
            a = np.asarray(x)
            if a.dtype.kind not in _NUMERIC_KINDS:
                return {"t": "rejected", "type": _type_name(x)}
            return {"t": "scalar", "k": self._array(np.array(a))}
        if isinstance(x, np.ndarray):
            a = np.array(x, copy=True, subok=False)
            if a.dtype.kind not in _NUMERIC_KINDS or a.dtype.hasobject:
                return {"t": "rejected", "type": f"numpy array of {a.dtype}"}
            return {"t": "array", "k": self._array(a)}
        sparse = _sparse_parts(x)
        if sparse is not None:
            fmt, shape, data, row, col = sparse
            return {
                "t": "sparse",
                "fmt": fmt,
                "shape": [int(shape[0]), int(shape[1])],
                "data": self._array(data),
                "row": self._array(row),
                "col": self._array(col),
            }
        if isinstance(x, Recipe) and self.allow_recipes:
            return {
                "t": "recipe",
                "fn": x.fn,
                "args": [self.enc(a, depth + 1) for a in x.args],
                "kwargs": [[str(k), self.enc(v, depth + 1)] for k, v in x.kwargs.items()],
            }
        if _is_dataclass_instance(x):
            import dataclasses

            names = [f.name for f in dataclasses.fields(x)]
            return {
                "t": "dataclass",
                "name": str(type(x).__name__),
                "items": [[n, self.enc(getattr(x, n, None), depth + 1)] for n in names],
            }
        if isinstance(x, tuple):
            out = {"t": "tuple", "items": [self.enc(i, depth + 1) for i in x[:MAX_ITEMS]]}
            fields = getattr(type(x), "_fields", None)
            if isinstance(fields, tuple) and all(isinstance(f, str) for f in fields):
                out["fields"] = [str(f) for f in fields]
                out["name"] = str(type(x).__name__)
            return out
        if isinstance(x, list):
            return {"t": "list", "items": [self.enc(i, depth + 1) for i in x[:MAX_ITEMS]]}
        if isinstance(x, dict) and self.allow_recipes:
            return {"t": "dict", "items": [[str(k), self.enc(v, depth + 1)] for k, v in x.items()]}
        return {"t": "rejected", "type": _type_name(x)}


def _is_dataclass_instance(x) -> bool:
    return hasattr(type(x), "__dataclass_fields__") and not isinstance(x, type)


def _sparse_parts(x):
    """(format, shape, data, row, col) of a scipy.sparse matrix or array, else None."""
    mod = getattr(type(x), "__module__", "") or ""
    if not mod.startswith("scipy.sparse"):
        return None
    try:
        fmt = str(x.format)
        coo = x.tocoo()
        data = np.array(coo.data, copy=True)
        row = np.array(coo.row, dtype=np.int64)
        col = np.array(coo.col, dtype=np.int64)
        shape = tuple(int(s) for s in coo.shape)
    except Exception:
        return None
    if len(shape) != 2 or data.dtype.kind not in _NUMERIC_KINDS:
        return None
    return (fmt if fmt in _SPARSE_FORMATS else "coo"), shape, data, row, col


def encode_frame(meta: dict, value=None, *, has_value: bool = False, allow_recipes=False) -> bytes:
    """A frame holding ``meta`` (a JSON-able dict) and, if given, ``value`` as meta["value"]."""
    enc = _Encoder(allow_recipes)
    meta = dict(meta)
    if has_value:
        meta["value"] = enc.enc(value)
    buf = io.BytesIO()
    arrays = dict(enc.arrays)
    arrays["meta"] = np.frombuffer(json.dumps(meta).encode("utf-8"), dtype=np.uint8)
    np.savez(buf, **arrays)
    payload = buf.getvalue()
    return struct.pack(">Q", len(payload)) + payload


# ---------------------------------------------------------------------------------------------
# decoding (strict: the trusted side reads the worker's frames with this)
# ---------------------------------------------------------------------------------------------


class _Decoder:
    def __init__(self, arrays: dict[str, np.ndarray], allow_recipes: bool, build_recipe=None):
        self.arrays = arrays
        self.allow_recipes = allow_recipes
        self.build_recipe = build_recipe
        self.count = 0

    def _get(self, key) -> np.ndarray:
        if not isinstance(key, str) or key not in self.arrays:
            raise FrameError("reference to a missing array")
        a = self.arrays[key]
        if not isinstance(a, np.ndarray) or a.dtype.kind not in _NUMERIC_KINDS or a.dtype.hasobject:
            raise FrameError("an array that does not hold numbers")
        return a

    def dec(self, node, depth: int = 0):
        self.count += 1
        if depth > MAX_DEPTH + 1 or self.count > 4 * MAX_ITEMS:
            raise FrameError("a value nested too deep or too large")
        if not isinstance(node, dict) or not isinstance(node.get("t"), str):
            raise FrameError("malformed value")
        t = node["t"]
        if t == "none":
            return None
        if t == "bool":
            return bool(node["v"]) if isinstance(node.get("v"), bool) else _bad("bool")
        if t == "int":
            v = node.get("v")
            if not isinstance(v, str) or not 0 < len(v) <= 4000:
                raise FrameError("malformed int")
            try:
                return int(v, 10)
            except ValueError:
                raise FrameError("malformed int") from None
        if t == "float":
            return _float(node.get("v"))
        if t == "complex":
            return complex(_float(node.get("re")), _float(node.get("im")))
        if t == "str":
            v = node.get("v")
            if not isinstance(v, str) or len(v) > MAX_STR:
                raise FrameError("malformed string")
            return v
        if t == "array":
            return np.array(self._get(node.get("k")), copy=True)
        if t == "scalar":
            a = self._get(node.get("k"))
            if a.ndim != 0:
                raise FrameError("a scalar that is not 0-dimensional")
            return a[()]
        if t in ("tuple", "list"):
            items = node.get("items")
            if not isinstance(items, list) or len(items) > MAX_ITEMS:
                raise FrameError("malformed sequence")
            vals = [self.dec(i, depth + 1) for i in items]
            if t == "list":
                return vals
            fields = node.get("fields")
            if fields is not None:
                return _namedtuple(node.get("name"), fields, vals)
            return tuple(vals)
        if t == "sparse":
            return self._sparse(node)
        if t == "dataclass":
            items = node.get("items")
            if not isinstance(items, list) or len(items) > 1000:
                raise FrameError("malformed dataclass")
            names = [str(k) for k, _ in items]
            values = [self.dec(v, depth + 1) for _, v in items]
            return _dataclass(node.get("name"), names, values)
        if t == "rejected":
            return Rejected(str(node.get("type", "an object")))
        if t == "recipe" and self.allow_recipes:
            args = [self.dec(a, depth + 1) for a in node.get("args", [])]
            kwargs = {str(k): self.dec(v, depth + 1) for k, v in node.get("kwargs", [])}
            try:
                return self.build_recipe(str(node.get("fn")), args, kwargs)
            except Exception as err:
                raise _RecipeFailed(err) from None
        if t == "dict" and self.allow_recipes:
            return {str(k): self.dec(v, depth + 1) for k, v in node.get("items", [])}
        raise FrameError(f"a value of kind {t!r} is not allowed here")

    def _sparse(self, node):
        import scipy.sparse as sp

        fmt = node.get("fmt")
        shape = node.get("shape")
        if fmt not in _SPARSE_FORMATS or not (
            isinstance(shape, list) and len(shape) == 2 and all(type(s) is int for s in shape)
        ):
            raise FrameError("malformed sparse matrix")
        if min(shape) < 0 or shape[0] * shape[1] > 10**13:
            raise FrameError("sparse matrix of an impossible shape")
        data, row, col = (self._get(node.get(k)) for k in ("data", "row", "col"))
        if not (data.ndim == row.ndim == col.ndim == 1 and len(data) == len(row) == len(col)):
            raise FrameError("malformed sparse matrix")
        if row.dtype.kind not in "iu" or col.dtype.kind not in "iu":
            raise FrameError("sparse indices that are not integers")
        if len(row) and (
            row.min() < 0 or col.min() < 0 or row.max() >= shape[0] or col.max() >= shape[1]
        ):
            raise FrameError("sparse indices out of range")
        m = sp.coo_matrix((data, (row, col)), shape=tuple(shape))
        return m.asformat(fmt)


def _bad(what):
    raise FrameError(f"malformed {what}")


def _float(v) -> float:
    if not isinstance(v, str) or len(v) > 64:
        raise FrameError("malformed float")
    try:
        return float.fromhex(v)
    except ValueError:
        raise FrameError("malformed float") from None


def _namedtuple(name, fields, vals):
    import collections
    import keyword

    if not (
        isinstance(fields, list)
        and len(fields) == len(vals)
        and all(
            isinstance(f, str) and f.isidentifier() and not keyword.iskeyword(f) and not f[0] == "_"
            for f in fields
        )
        and len(set(fields)) == len(fields)
    ):
        return tuple(vals)
    ok = isinstance(name, str) and name.isidentifier() and not keyword.iskeyword(name)
    return collections.namedtuple(name if ok else "Result", fields)(*vals)


def _dataclass(name, fields, values):
    """An instance of a dataclass made here, with the same name and fields (no methods)."""
    import dataclasses
    import keyword

    if not all(
        isinstance(f, str) and f.isidentifier() and not keyword.iskeyword(f) and f[0] != "_"
        for f in fields
    ) or len(set(fields)) != len(fields):
        raise FrameError("malformed dataclass")
    ok = isinstance(name, str) and name.isidentifier() and not keyword.iskeyword(name)
    cls = dataclasses.make_dataclass(name if ok else "Result", fields, eq=False, repr=True)
    return cls(*values)


def _read_arrays(payload: bytes) -> dict[str, np.ndarray]:
    """The arrays of an ``.npz`` payload, read without trusting anything it declares.

    Only stored (uncompressed) members, as ``numpy.savez`` writes them, whose declared sizes fit
    in the payload, each a ``.npy`` array of numbers whose header's shape fits in its member:
    a zip bomb, a header that promises a terabyte, or a pickled object is refused before any
    memory is allocated for it.
    """
    import zipfile

    from numpy.lib import format as npy

    arrays: dict[str, np.ndarray] = {}
    with zipfile.ZipFile(io.BytesIO(payload)) as zf:
        members = zf.infolist()
        if len(members) > MAX_ITEMS:
            raise FrameError("too many arrays")
        if sum(m.file_size for m in members) > len(payload):
            raise FrameError("arrays larger than the frame")
        for m in members:
            if m.compress_type != zipfile.ZIP_STORED or not m.filename.endswith(".npy"):
                raise FrameError("an archive member that is not a stored .npy array")
            key = m.filename[: -len(".npy")]
            if key in arrays or not key.isidentifier():
                raise FrameError("a malformed array name")
            with zf.open(m) as fh:
                version = npy.read_magic(fh)
                if version == (1, 0):
                    shape, fortran, dtype = npy.read_array_header_1_0(fh)
                elif version in ((2, 0), (3, 0)):
                    shape, fortran, dtype = npy.read_array_header_2_0(fh)
                else:
                    raise FrameError("an array of an unknown format version")
                if dtype.hasobject or dtype.kind not in _NUMERIC_KINDS or dtype.fields:
                    raise FrameError("an array that does not hold numbers")
                if len(shape) > 32 or any(type(n) is not int or n < 0 for n in shape):
                    raise FrameError("an array of a malformed shape")
                if int(np.prod(shape, dtype=object)) * dtype.itemsize > m.file_size:
                    raise FrameError("an array larger than its data")
            with zf.open(m) as fh:
                arrays[key] = npy.read_array(fh, allow_pickle=False)
    return arrays


def decode_payload(payload: bytes, *, allow_recipes=False, build_recipe=None) -> dict:
    """The meta dict of a frame's payload, with meta["value"] decoded (if present).

    Whatever the payload holds, the only exception this raises for it is :class:`FrameError`
    (a recipe's own failure, on the worker's side only, is the exception ``build_recipe``
    raised).
    """
    if not isinstance(payload, (bytes, bytearray)) or len(payload) > MAX_FRAME_BYTES:
        raise FrameError("frame too large")
    try:
        arrays = _read_arrays(bytes(payload))
        raw = arrays.pop("meta", None)
        if raw is None or raw.dtype != np.uint8 or raw.ndim != 1 or raw.size > MAX_META_BYTES:
            raise FrameError("frame without a valid description")
        try:
            meta = json.loads(raw.tobytes().decode("utf-8"))
        except (UnicodeDecodeError, ValueError, RecursionError):
            raise FrameError("frame with an unreadable description") from None
        if not isinstance(meta, dict):
            raise FrameError("frame description is not an object")
        if "value" in meta:
            decoder = _Decoder(arrays, allow_recipes, build_recipe)
            meta["value"] = decoder.dec(meta["value"])
        return meta
    except FrameError:
        raise
    except _RecipeFailed as err:
        raise err.error from None
    except Exception as err:  # anything else malformed: one error type for the caller
        raise FrameError(f"unreadable frame ({type(err).__name__})") from None


class _RecipeFailed(Exception):
    def __init__(self, error: BaseException):
        super().__init__(str(error))
        self.error = error


def read_frame(fd: int, deadline: float | None = None) -> bytes | None:
    """Read one frame's payload from a file descriptor (None at end of file).

    With ``deadline`` (a ``time.monotonic()`` value) a frame that has not arrived whole by then
    raises ``TimeoutError``: a writer that sends half a frame and stops cannot hang the reader.
    """
    head = _read_exact(fd, 8, deadline)
    if head is None:
        return None
    if len(head) < 8:
        raise FrameError("truncated frame")
    (n,) = struct.unpack(">Q", head)
    if n > MAX_FRAME_BYTES:
        raise FrameError("frame too large")
    body = _read_exact(fd, n, deadline)
    if body is None or len(body) < n:
        raise FrameError("truncated frame")
    return body


def _read_exact(fd: int, n: int, deadline: float | None = None) -> bytes | None:
    import select
    import time

    chunks, got = [], 0
    while got < n:
        if deadline is not None:
            left = deadline - time.monotonic()
            ready = select.select([fd], [], [], max(0.0, left))[0] if left > 0 else []
            if not ready:
                raise TimeoutError()
        b = os.read(fd, min(n - got, 1 << 20))
        if not b:
            return None if got == 0 else b"".join(chunks)
        chunks.append(b)
        got += len(b)
    return b"".join(chunks)


def write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        view = view[n:]


# ---------------------------------------------------------------------------------------------
# the worker program (untrusted side)
# ---------------------------------------------------------------------------------------------


def _student_line(tb) -> str:
    """' (line N of f: `code`)' for the innermost frame of the student's own code."""
    import traceback

    best = None
    for fs in traceback.extract_tb(tb):
        name = fs.filename or ""
        if name.startswith("<") or "ipython-input" in name or "/ipykernel_" in name:
            best = fs
    if best is None:
        return ""
    code = (best.line or "").strip()
    return f" (line {best.lineno} of {best.name}" + (f": `{code}`)" if code else ")")


def _worker(rfd: int, wfd: int) -> int:
    # keep the protocol's descriptors away from the numbers student code might close or reuse
    rfd2, wfd2 = os.dup(rfd), os.dup(wfd)
    os.close(rfd)
    os.close(wfd)
    rfd, wfd = rfd2, wfd2

    def send(meta, value=None, has_value=False):
        write_all(wfd, encode_frame(meta, value, has_value=has_value))

    try:
        from IPython.core.interactiveshell import InteractiveShell
        from traitlets.config import Config

        cfg = Config()
        cfg.HistoryManager.enabled = False
        cfg.InteractiveShell.colors = "nocolor"
        cfg.InteractiveShell.xmode = "Plain"
        shell = InteractiveShell.instance(config=cfg)
    except Exception as err:  # the sandbox lacks something: the trusted side reports it
        send({"op": "fatal", "error": f"{type(err).__name__}: {err}"})
        return 1

    def fired():
        mod = sys.modules.get("ddglib._blocked")
        if mod is None:
            return None
        names = list(getattr(mod, "FIRED", []))
        getattr(mod, "FIRED", []).clear()
        return names[0] if names else None

    def build_recipe(fn, args, kwargs):
        import ddglib

        return getattr(ddglib, fn)(*args, **kwargs)

    send({"op": "hello", "pid": os.getpid()})
    while True:
        payload = read_frame(rfd)
        if payload is None:
            return 0
        try:
            req = decode_payload(payload, allow_recipes=True, build_recipe=build_recipe)
        except BaseException as err:  # a recipe that failed to build, for example
            send({"op": "raised", "ename": type(err).__name__, "evalue": str(err)[:2000]})
            continue
        op = req.get("op")
        if op == "bye":
            return 0
        if op == "exec":
            result = shell.run_cell(str(req.get("source", "")), store_history=False)
            err = result.error_before_exec or result.error_in_exec
            send(
                {
                    "op": "done",
                    "error": None if err is None else f"{type(err).__name__}: {err}"[:2000],
                }
            )
        elif op == "get":
            name = str(req.get("name"))
            if name not in shell.user_ns:
                send({"op": "value", "kind": "missing"})
            elif callable(shell.user_ns[name]) and not isinstance(
                shell.user_ns[name], (np.ndarray, np.generic)
            ):
                module = getattr(shell.user_ns[name], "__module__", None)
                module = module if isinstance(module, str) else None
                send({"op": "value", "kind": "callable", "module": module})
            else:
                send({"op": "value", "kind": "value"}, shell.user_ns[name], has_value=True)
        elif op == "call":
            name = str(req.get("name"))
            value = req.get("value") or [[], {}]
            fired()
            fn = shell.user_ns.get(name)
            if fn is None or not callable(fn):
                send({"op": "raised", "ename": "NotDefined", "evalue": name})
                continue
            try:
                args, kwargs = value
                out = fn(*args, **kwargs)
            except BaseException as err:
                blocked = fired()
                ename = type(err).__name__
                send(
                    {
                        "op": "raised",
                        "ename": ename,
                        "evalue": str(err)[:4000],
                        "where": _student_line(err.__traceback__),
                        "blocked": blocked,
                        "is_value_error": isinstance(err, ValueError),
                    }
                )
                continue
            blocked = fired()
            if blocked:
                send(
                    {"op": "raised", "ename": "ReferenceBlocked", "evalue": "", "blocked": blocked}
                )
                continue
            send({"op": "result"}, out, has_value=True)
        else:
            send({"op": "raised", "ename": "ProtocolError", "evalue": f"unknown op {op!r}"})


if __name__ == "__main__":
    sys.exit(_worker(int(sys.argv[1]), int(sys.argv[2])))
