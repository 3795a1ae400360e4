"""Checks for the exercise notebooks: plain-English verdicts on a student's function.

Every test cell of the exercises uses these helpers, so that a failing test says what was
expected, what was received, on which mesh, how large the largest error is and where, and, for a
shape or dtype mistake, says so instead of reporting a numerical mismatch.

A test cell typically reads::

    from ddglib.course import grading as G
    got = G.call("turning_angles", P, closed=True, mesh="the unit square")
    G.check_array(got, np.full(4, np.pi / 2), what="turning_angles", mesh="the unit square")
    G.compare("turning_angles", P_hidden, mesh="an ellipse with 37 points")   # against ddglib

:func:`call` looks the student's function up by name in the notebook, calls it on copies of the
arguments with a time limit, and, while it runs, replaces by traps the ddglib function of the same
name and every function the exercise declares off limits with :func:`off_limits` (its first code
cell does), with their libigl equivalents: a submission that calls a library function it is meant
to reimplement fails with a message that says so. The integrity regrade reads the same
declaration from the source notebook (:func:`declared_off_limits`) and blocks the same functions,
so the visible tests, ``ddg-course validate`` and grading refuse the same calls with the same
message. :func:`compare` computes the reference with ddglib and compares, choosing the right
check for the type of the result.

When values are wrong, the message also names what the mistake most likely is, when a simple
explanation fits exactly (:mod:`ddglib.course.diagnoses`): a constant factor (named when it is
a recognizable constant such as ``2/π²``), a flipped sign, a constant offset, the right values in
another order, swapped columns or outputs, the transpose, a mirror image or rotation of a map.

Every failure raises :class:`GradingError`, an ``AssertionError`` whose message is the whole
verdict; nbgrader records the failed cell and shows the message in the feedback.

>>> check_array(np.array([1.0, 2.0]), np.array([1.0, 2.5]), what="f", mesh="two points")
Traceback (most recent call last):
...
ddglib.course.grading.GradingError: f on two points: wrong values. Largest error 0.5 at entry 1
(expected 2.5, got 2). 1 of 2 entries are outside the tolerance
|got - expected| <= 1e-10 + 1e-07 * |expected|.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import importlib
import importlib.util
import inspect
import itertools
import os
import signal
import sys
import threading
import traceback

import numpy as np
import scipy.sparse as sp

from .diagnoses import diagnose, factor_hint, name_constant

__all__ = [
    "GradingError",
    "student",
    "call",
    "compare",
    "expect",
    "check_array",
    "check_sparse",
    "check_scalar",
    "check_integer",
    "check_true",
    "check_loops",
    "check_fields",
    "inherited_sign",
    "off_limits",
    "declared_off_limits",
    "forbid",
    "rigid_motion",
    "jitter",
    "DEFAULT_TIME_LIMIT",
]

#: Seconds one call of a student's function may take before it is stopped (a loop that never
#: ends). The notebook's cell timeout (nbgrader's ``Execute.timeout``) is the backstop above it.
DEFAULT_TIME_LIMIT = float(os.environ.get("DDG_GRADING_TIME_LIMIT", "10"))

# ddglib functions whose result libigl also computes: calling these is not writing them either.
_EQUIVALENTS = {
    "face_areas": ("igl.doublearea",),
    "face_normals": ("igl.per_face_normals",),
    "vertex_normals": ("igl.per_vertex_normals",),
    "corner_angles": ("igl.internal_angles",),
    "cotan_laplacian": ("igl.cotmatrix",),
    "mass_matrix": ("igl.massmatrix",),
    "gradient": ("igl.grad",),
    "angle_defect": ("igl.gaussian_curvature",),
    "gaussian_curvature": ("igl.gaussian_curvature",),
    "principal_curvatures": ("igl.principal_curvature",),
    "boundary_loops": ("igl.boundary_loop", "igl.boundary_loop_all"),
    "harmonic_map": ("igl.harmonic",),
    "lscm": ("igl.lscm",),
    "point_mesh_distance": ("igl.point_mesh_squared_distance", "igl.signed_distance"),
    "hausdorff_distance": ("igl.hausdorff",),
}

# Functions whose result is a list of cycles, compared with check_loops.
_CYCLE_RESULTS = {"boundary_loops"}

# Extra names a test cell asked to forbid for the rest of the notebook (see :func:`forbid`).
_FORBIDDEN: set[str] = set()
# The functions the exercise declared off limits (see :func:`off_limits`), as dotted names.
_OFF_LIMITS: tuple[str, ...] = ()
# Functions that ran out of time once: later calls fail at once instead of waiting again.
_HUNG: dict[int, str] = {}


class GradingError(AssertionError):
    """A test found a mistake; the message says what was expected, what was received and where."""


class _ReferenceCalled(BaseException):
    """Raised by a trapped library function (a BaseException: ``except Exception`` misses it)."""


class _TimeLimit(BaseException):
    """Raised inside the student's code when its time is up."""


# ---------------------------------------------------------------------------------------------
# formatting
# ---------------------------------------------------------------------------------------------


def _fmt(x) -> str:
    """Short, stable text for a number or a small array."""
    a = np.asarray(x)
    if a.dtype.kind == "b" or a.dtype.kind in "iu":
        return np.array2string(a, separator=", ") if a.ndim else str(a.item())
    if a.dtype.kind in "fc":
        if a.ndim == 0:
            return f"{a.item():.6g}"
        return np.array2string(
            a, precision=6, separator=", ", suppress_small=False, max_line_width=120
        )
    return repr(x)


def _where(idx: tuple[int, ...], item: str | None, shape: tuple[int, ...]) -> str:
    if len(idx) == 0:
        return ""
    if len(idx) == 1:
        return f"{item or 'entry'} {idx[0]}"
    if len(idx) == 2:
        return f"{item or 'row'} {idx[0]}, column {idx[1]}"
    return f"index {idx}"


def _prefix(what: str, mesh: str | None) -> str:
    return f"{what} on {mesh}: " if mesh else f"{what}: "


def _type_name(x) -> str:
    t = type(x)
    mod = t.__module__
    if mod in ("builtins", None):
        return t.__name__
    return f"{mod.split('.')[0]}.{t.__name__}"


# ---------------------------------------------------------------------------------------------
# the student's function: lookup, traps, time limit
# ---------------------------------------------------------------------------------------------


def _caller_globals(depth: int) -> dict:
    frame = inspect.currentframe()
    for _ in range(depth + 1):
        frame = frame.f_back
    return frame.f_globals


def _is_library_function(fn) -> bool:
    mod = getattr(fn, "__module__", None) or ""
    return mod == "ddglib" or mod.startswith("ddglib.") or mod == "igl" or mod.startswith("igl.")


def student(name: str, namespace: dict | None = None):
    """Return the student's function ``name`` from the notebook, or fail saying what is wrong.

    Fails when no such name is defined (the defining cell was not run or the function was renamed),
    when it is not a function, or when it *is* the library's function (``from ddglib import name``
    or ``name = ddglib.name``) rather than one the student wrote.
    """
    ns = namespace if namespace is not None else _caller_globals(1)
    if name not in ns:
        raise GradingError(
            f"no function named {name!r} is defined in the notebook. Run the cell where you "
            "define it "
            f"(keep the name {name!r} and its arguments as given), then run this test again."
        )
    fn = ns[name]
    if not callable(fn):
        raise GradingError(
            f"{name} should be a function, but the notebook defines it as a {_type_name(fn)}."
        )
    if _is_library_function(fn):
        raise GradingError(
            f"{name} in the notebook is the library's own function "
            f"({fn.__module__}.{getattr(fn, '__name__', name)}), "
            f"not one you wrote. Define {name} yourself with `def {name}(...)`."
        )
    return fn


def forbid(*names: str) -> None:
    """Also trap these library functions (``"ddglib.x"``, ``"igl.y"``) in every later call."""
    _FORBIDDEN.update(names)


def _dotted(name: str) -> str:
    return name if "." in name else f"ddglib.{name}"


def _expand(names) -> list[str]:
    """Dotted names (``"genus"`` is ``"ddglib.genus"``), with the libigl functions that compute
    the same thing as a ddglib one (:data:`_EQUIVALENTS`)."""
    out = set()
    for name in names:
        dotted = _dotted(str(name))
        out.add(dotted)
        if dotted.startswith("ddglib."):
            out.update(_EQUIVALENTS.get(dotted.rpartition(".")[2], ()))
    return sorted(out)


def off_limits(*names: str, quiet: bool = False) -> None:
    """Declare the library functions that no code of this exercise may call, and say so.

    Each exercise's first code cell calls it with every function the exercise asks students to
    write, and with the private ddglib helpers that compute the same things:
    ``G.off_limits("euler_characteristic", "genus", "ddglib.curves._vertex_tangents")``. A bare
    name is a ddglib function; libigl functions that compute the same join it. From then on every
    :func:`call` and :func:`compare` traps all of them while the student's function runs, not
    only the function under test, exactly as the integrity regrade does (it reads this call from
    the source notebook): a ``genus`` that calls ``ddglib.boundary_loops`` fails its test in the
    notebook, in ``ddg-course validate`` and at grading alike, with the same message.

    Prints the list (``quiet=True`` does not). Calling it again replaces the declaration.
    """
    global _OFF_LIMITS
    for name in names:
        if not isinstance(name, str) or not name.replace(".", "").replace("_", "").isalnum():
            raise ValueError(f"off_limits takes function names as strings, got {name!r}")
    _OFF_LIMITS = tuple(_expand(names))
    if not quiet:
        import textwrap

        public = [d for d in _OFF_LIMITS if d.startswith("ddglib.") and "._" not in d]
        private = [d for d in _OFF_LIMITS if d.startswith("ddglib.") and "._" in d]
        other = [d for d in _OFF_LIMITS if not d.startswith("ddglib.")]
        text = "Off limits in this exercise, in all of your code: " + ", ".join(public)
        if private:
            text += ", the private helpers " + ", ".join(private)
        if other:
            text += ", and libigl's " + ", ".join(other)
        text += (
            ". A test whose function calls one of them, directly or through another function,"
            " fails, here and when your work is graded. Other library functions are allowed."
        )
        print(textwrap.fill(text, width=96))


def declared_off_limits(source: str) -> list[str]:
    """The dotted names a cell's ``off_limits(...)`` and ``forbid(...)`` calls declare.

    For the integrity regrade, which blocks the same functions in its worker as
    :func:`off_limits` traps in the notebook (libigl equivalents included). A cell that does not
    parse declares nothing.
    """
    import ast

    from .pysource import parse_python

    try:
        tree = parse_python(
            "\n".join("" if ln.lstrip().startswith(("%", "!")) else ln for ln in source.split("\n"))
        )
    except SyntaxError:
        return []
    names = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        called = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
        if called in ("off_limits", "forbid"):
            names += [
                a.value
                for a in node.args
                if isinstance(a, ast.Constant) and isinstance(a.value, str)
            ]
    return _expand(names)


def _resolve(dotted: str):
    """The object a dotted name such as ``"igl.cotmatrix"`` refers to, or None."""
    mod_name, _, attr = dotted.rpartition(".")
    module = sys.modules.get(mod_name)
    if module is None:
        if importlib.util.find_spec(mod_name.split(".")[0]) is None:
            return None
        try:
            module = importlib.import_module(mod_name)
        except Exception:  # an optional package that fails to import cannot be called either
            return None
    return getattr(module, attr, None)


def _trap_template(*args, **kwargs):
    # Runs with the trapped function's globals; finds this module through sys.modules.
    import sys

    sys.modules["ddglib.course.grading"]._trap_fired(sys._getframe().f_code.co_qualname)


_FIRED: list[str] = []


def _trap_fired(dotted: str):
    _FIRED.append(dotted)
    raise _ReferenceCalled(dotted)


_NO_TRAPS = threading.local()


@contextlib.contextmanager
def _without_traps():
    """Call the student's functions without trapping the library, in this thread.

    For the integrity regrade's trusted process: the student's functions run in a separate
    worker that has no reference functions at all, so there is nothing to trap here, and
    swapping code objects (process-wide) would trap the reference computations of regrades
    running in other threads.
    """
    before = getattr(_NO_TRAPS, "on", False)
    _NO_TRAPS.on = True
    try:
        yield
    finally:
        _NO_TRAPS.on = before


@contextlib.contextmanager
def _traps(name: str, student_globals: dict):
    """Make the library functions the student must not call raise while the block runs.

    A Python function gets its code object swapped (so every reference to it, however the
    student holds it, runs the trap); a compiled function (libigl) is replaced in every module
    dictionary of its package and in the notebook's names.
    """
    if getattr(_NO_TRAPS, "on", False):
        yield
        return
    targets = {f"ddglib.{name}", *(_EQUIVALENTS.get(name, ())), *_FORBIDDEN, *_OFF_LIMITS}
    swapped: list[tuple[object, object]] = []
    patched: list[tuple[dict, str, object]] = []
    try:
        for dotted in sorted(targets):
            fn = _resolve(dotted)
            if fn is None or not callable(fn):
                continue
            code = getattr(fn, "__code__", None)
            if code is not None and not code.co_freevars:
                fn.__code__ = _trap_template.__code__.replace(
                    co_name=dotted.rpartition(".")[2], co_qualname=dotted
                )
                swapped.append((fn, code))
                continue

            def trap(*args, _dotted=dotted, **kwargs):
                _trap_fired(_dotted)

            package = dotted.split(".")[0]
            for key, module in list(sys.modules.items()):
                if module is None or not (key == package or key.startswith(package + ".")):
                    continue
                d = getattr(module, "__dict__", {})
                for k, v in list(d.items()):
                    if v is fn:
                        patched.append((d, k, v))
                        d[k] = trap
            for k, v in list(student_globals.items()):
                if v is fn:
                    patched.append((student_globals, k, v))
                    student_globals[k] = trap
        yield
    finally:
        for fn, code in reversed(swapped):
            fn.__code__ = code
        for d, k, v in reversed(patched):
            d[k] = v


@contextlib.contextmanager
def _time_limit(seconds: float | None):
    if (
        not seconds
        or threading.current_thread() is not threading.main_thread()
        or not hasattr(signal, "setitimer")
    ):
        yield
        return

    def on_alarm(signum, frame):
        raise _TimeLimit()

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _student_frame(tb) -> traceback.FrameSummary | None:
    """The innermost frame of the traceback that belongs to the notebook's own code."""
    here = os.path.dirname(os.path.abspath(__file__))
    best = None
    for fs in traceback.extract_tb(tb):
        fname = (
            os.path.abspath(fs.filename)
            if fs.filename and not fs.filename.startswith("<")
            else fs.filename
        )
        if fname.startswith(here) or "site-packages" in fname or "dist-packages" in fname:
            continue
        if fname.startswith(os.path.dirname(os.__file__)):
            continue
        best = fs
    return best


def call(name: str, *args, mesh: str | None = None, time_limit: float | None = None, **kwargs):
    """Call the student's function ``name`` on copies of the arguments and return its result.

    While it runs, ``ddglib.<name>`` (and libigl functions computing the same thing) are traps, and
    a time limit (:data:`DEFAULT_TIME_LIMIT` seconds) stops a loop that never ends. Any exception
    becomes a :class:`GradingError` that names the function, the mesh, the exception and the line
    of the student's code that raised it. ``mesh`` and ``time_limit`` are this helper's own
    keywords; every other argument goes to the student's function.
    """
    return _call(_caller_globals(1), name, args, kwargs, mesh, time_limit)


def _call(ns: dict, name: str, args, kwargs, mesh, time_limit):
    fn = student(name, ns)
    where = f" on {mesh}" if mesh else ""
    limit = DEFAULT_TIME_LIMIT if time_limit is None else time_limit
    key = id(getattr(fn, "__code__", fn))
    if key in _HUNG:
        raise GradingError(
            f"{name}{where}: not run, because {name} did not finish within {_HUNG[key]} earlier "
            "in this "
            f"notebook (a loop that never ends?)."
        )
    args_c = copy.deepcopy(args)
    kwargs_c = copy.deepcopy(kwargs)
    _FIRED.clear()
    try:
        with _traps(name, ns), _time_limit(limit):
            result = fn(*args_c, **kwargs_c)
    except _ReferenceCalled as err:
        raise GradingError(_reference_message(name, str(err), where)) from None
    except _TimeLimit:
        _HUNG[key] = f"{limit:g} s"
        raise GradingError(
            f"{name}{where} did not finish within {limit:g} s (a loop that never ends, or far too "
            "slow?)."
        ) from None
    except NotImplementedError:
        raise GradingError(
            f"{name} is not implemented yet: it raises NotImplementedError. Replace the "
            f"`raise NotImplementedError()` line with your code."
        ) from None
    except Exception as err:  # the student's code failed: say what and where
        fs = _student_frame(err.__traceback__)
        line = ""
        if fs is not None:
            code = (fs.line or "").strip()
            line = f" (line {fs.lineno} of {fs.name}" + (f": `{code}`)" if code else ")")
        raise GradingError(f"{name}{where} raised {type(err).__name__}: {err}{line}") from None
    if _FIRED:  # a trap fired but the student's code caught the exception
        fired = _FIRED[0]
        _FIRED.clear()
        raise GradingError(_reference_message(name, fired, where))
    return result


def _reference_message(name: str, dotted: str, where: str) -> str:
    """Why a call of a blocked library function fails a test (the notebook and the regrade)."""
    own = dotted == f"ddglib.{name}" or dotted in _EQUIVALENTS.get(name, ())
    if own:
        return (
            f"{name}{where} calls {dotted} (directly or through another library function), which "
            "computes the very thing this exercise asks you to write. Compute it yourself from "
            "the formula; the library is there to compare with, not to call here."
        )
    short = dotted.rpartition(".")[2]
    written = next((k for k, v in _EQUIVALENTS.items() if dotted in v), short)
    if short.startswith("_"):
        what = "a private helper of ddglib that computes part of what this exercise asks for"
        instead = "compute it yourself"
    else:
        what = f"it computes {written}, which this exercise asks you to write"
        instead = f"call your own {written} instead, or compute it yourself"
    return (
        f"{name}{where} calls {dotted} (directly or through another library function), which is "
        f"off limits in this exercise: {what}. Every function of the exercise is checked this "
        f"way, here and when your work is graded; {instead}."
    )


# ---------------------------------------------------------------------------------------------
# checks
# ---------------------------------------------------------------------------------------------


def _fail(what, mesh, text):
    raise GradingError(_prefix(what, mesh) + text)


def _as_result_array(received, what, mesh, expected: np.ndarray) -> np.ndarray:
    if received is None:
        _fail(what, mesh, "your function returned None. Did you forget the `return` statement?")
    if sp.issparse(received):
        _fail(
            what,
            mesh,
            f"expected a dense numpy array of shape {expected.shape}, got a sparse "
            f"{_type_name(received)}; use .toarray() or build a numpy array.",
        )
    if isinstance(received, tuple) and not isinstance(expected, tuple):
        _fail(
            what,
            mesh,
            f"expected one numpy array of shape {expected.shape}, got a tuple of "
            f"{len(received)} values.",
        )
    if not isinstance(received, (np.ndarray, np.generic)):
        if isinstance(received, (list, tuple)):
            _fail(
                what,
                mesh,
                f"expected a numpy array of shape {expected.shape}, got a Python "
                f"{type(received).__name__}; wrap it with np.array(...) or build it with numpy.",
            )
        _fail(
            what,
            mesh,
            f"expected a numpy array of shape {expected.shape}, got {_type_name(received)}.",
        )
    return np.asarray(received)


def _check_dtype(got: np.ndarray, expected: np.ndarray, what, mesh):
    ek, gk = expected.dtype.kind, got.dtype.kind
    if ek == "f":
        if gk != "f":
            hint = (
                " (integer arithmetic, or an array created with an integer dtype?)"
                if gk in "iu"
                else ""
            )
            _fail(
                what,
                mesh,
                f"dtype mistake: expected floating-point values ({expected.dtype}), got "
                f"{got.dtype}{hint}.",
            )
        if got.dtype.itemsize < expected.dtype.itemsize:
            _fail(
                what,
                mesh,
                f"dtype mistake: expected {expected.dtype}, got {got.dtype} (precision is lost).",
            )
    elif ek in "iu":
        if gk not in "iu":
            _fail(
                what, mesh, f"dtype mistake: expected integers ({expected.dtype}), got {got.dtype}."
            )
    elif ek == "b":
        if gk != "b":
            _fail(what, mesh, f"dtype mistake: expected booleans, got {got.dtype}.")


def _check_shape(got: np.ndarray, expected_shape: tuple, what, mesh, item):
    if got.shape == tuple(expected_shape):
        return
    hint = ""
    if got.ndim == 2 and tuple(got.shape[::-1]) == tuple(expected_shape):
        hint = " It looks transposed."
    elif got.ndim == len(expected_shape) + 1 and got.shape[-1] == 1:
        hint = " It has an extra axis of length 1 (use .ravel() or index [:, 0])."
    elif got.size == int(np.prod(expected_shape)):
        hint = " It has the right number of entries arranged differently."
    per = f" (one per {item})" if item and len(expected_shape) >= 1 else ""
    _fail(
        what,
        mesh,
        f"shape mistake: expected shape {tuple(expected_shape)}{per}, got {got.shape}.{hint}",
    )


def _scale_hint(got: np.ndarray, expected: np.ndarray) -> str:
    """Name a constant factor (a recognizable one by its expression) or a flipped sign."""
    return factor_hint(np.asarray(got, dtype=np.float64), np.asarray(expected, dtype=np.float64))


def _unit_hint(got: np.ndarray, expected: np.ndarray) -> str:
    if expected.ndim != 2 or expected.shape[1] not in (2, 3):
        return ""
    en = np.linalg.norm(expected, axis=1)
    if not np.allclose(en, 1.0, atol=1e-6):
        return ""
    gn = np.linalg.norm(got, axis=1)
    if np.allclose(gn, 1.0, atol=1e-6):
        return ""
    return (
        f" The expected rows are unit vectors; yours have lengths from {gn.min():.4g} to "
        f"{gn.max():.4g} (not normalized?)."
    )


def _point(p) -> str:
    """A point (or a few numbers) on one line: ``(0.0412, -1.5, 2)``."""
    a = np.asarray(p, dtype=np.float64).ravel()
    if a.size == 1:
        return f"{a[0]:.6g}"
    return "(" + ", ".join(f"{x:.4g}" for x in a) + ")" if a.size <= 6 else _fmt(p)


def _location(idx: tuple[int, ...], at, geometry, n_rows: int) -> str:
    """Where entry ``idx`` of a result lives, so that a student can reproduce a hidden input."""
    if at is not None:
        label, values = at if isinstance(at, tuple) and len(at) == 2 else ("input", at)
        values = np.asarray(values)
        lead = values.ndim - 1 if values.ndim > 1 else values.ndim
        inside = all(i < n for i, n in zip(idx, values.shape, strict=False))
        if lead and len(idx) >= lead and inside:
            return f" ({label} {_point(values[idx[:lead]])})"
        return ""
    if geometry is not None and idx:
        V, F = (np.asarray(x) for x in geometry)
        i = idx[0]
        if n_rows == len(V) and i < len(V):
            return f" (the vertex at {_point(V[i])})"
        if n_rows == len(F) and i < len(F) and F.ndim == 2 and F.max(initial=-1) < len(V):
            return f" (the face with corners {', '.join(_point(V[j]) for j in F[i])})"
    return ""


def _nonfinite_mismatch(got: np.ndarray, expected: np.ndarray, what, mesh, item):
    """Fail where got is NaN or infinite and expected is not, or the other way round.

    A NaN never passes where a number is expected; where the expected value itself is NaN or
    infinite, the student's must be the same (NaN, or the infinity of the same sign).
    """
    e = expected.astype(np.complex128 if expected.dtype.kind == "c" else np.float64)
    g_bad, e_bad = ~np.isfinite(got), ~np.isfinite(e)
    if g_bad.any() and not e_bad.any():
        idx = tuple(int(i) for i in np.argwhere(g_bad)[0])
        _fail(
            what,
            mesh,
            f"{int(g_bad.sum())} entries are NaN or infinite; the first is at "
            f"{_where(idx, item, got.shape)} (a division by zero?).",
        )
    same = (np.isnan(got) & np.isnan(e)) | (np.isinf(got) & (got == e))
    wrong = (g_bad | e_bad) & ~same
    if wrong.any():
        idx = tuple(int(i) for i in np.argwhere(wrong)[0])
        _fail(
            what,
            mesh,
            f"{int(wrong.sum())} entries are NaN or infinite where they should not be, or finite "
            f"where they should be NaN or infinite; the first is at "
            f"{_where(idx, item, got.shape)}: expected {_fmt(expected[idx])}, "
            f"got {_fmt(got[idx])}.",
        )
    return same


def check_array(
    received,
    expected,
    *,
    what: str,
    mesh: str | None = None,
    rtol: float = 1e-7,
    atol: float = 1e-10,
    sign: str | None = None,
    item: str | None = None,
    geometry=None,
    uv_faces=None,
    at=None,
):
    """Check a numpy array against the expected one; fail with a plain-English verdict.

    Parameters
    ----------
    received, expected
        The student's result and the expected array (a numpy array).
    what, mesh
        Named in the message: "``what`` on ``mesh``: ...".
    rtol, atol
        An entry passes when ``|got - expected| <= atol + rtol * |expected|``.
    sign
        ``None`` (signs count), ``"global"`` (the whole array may be negated) or ``"rows"``
        (each row may be negated, e.g. directions, which have no sign).
    item
        What one row is ("vertex", "face", "point"), used in messages.
    geometry : (V, F), optional
        The mesh the result lives on. When the values are wrong and there is one row per vertex
        or per face, a picture of the mesh coloured by ``|got - expected|`` is shown in the
        notebook (hence in the feedback) before the error is raised
        (:func:`ddglib.course.figures.show_error_figure`; best effort, never changes the verdict),
        and the message gives the position of the worst vertex or face.
    uv_faces : (m, 3) int array, optional
        For a parametrization (``received`` of shape (n, 2)): also show the map with its flipped
        triangles.
    at : array or (label, array), optional
        The input behind each entry, for the message: row ``i`` of ``at`` (or entry ``i, j`` of
        an ``at`` with one more axis than needed) is named next to the worst entry, e.g.
        ``at=("the point", P)`` gives "at point 17 (the point [0.3, 1.2, -0.5])", so that a
        student can reproduce a failure on a hidden input.

    Order of the checks: type, dtype, shape, finiteness, values. A shape or dtype mistake is
    reported as such, never as a numerical mismatch; a NaN never passes where a number is
    expected. A wrong result that is the expected one with a simple mistake on top is named
    (:func:`ddglib.course.diagnoses.diagnose`).
    """
    expected = np.asarray(expected)
    got = _as_result_array(received, what, mesh, expected)
    _check_dtype(got, expected, what, mesh)
    _check_shape(got, expected.shape, what, mesh, item)
    both_nonfinite = np.zeros(got.shape, dtype=bool)
    if got.dtype.kind in "fc" or expected.dtype.kind in "fc":
        both_nonfinite = _nonfinite_mismatch(got, expected, what, mesh, item)
    if expected.dtype.kind not in "fciu":
        if not np.array_equal(got, expected):
            idx = tuple(int(i) for i in np.argwhere(got != expected)[0])
            _fail(
                what,
                mesh,
                f"wrong value at {_where(idx, item, got.shape)}: expected {_fmt(expected[idx])}, "
                f"got {_fmt(got[idx])}.",
            )
        return
    g = np.where(both_nonfinite, 0.0, got).astype(np.float64)
    e = np.where(both_nonfinite, 0.0, expected).astype(np.float64)
    note = ""
    if sign == "global":
        note = " (compared up to a global sign)"
        if np.abs(g + e).max(initial=0.0) < np.abs(g - e).max(initial=0.0):
            g = -g
    elif sign == "rows":
        if g.ndim == 1:
            g = g[:, None]
            e = e[:, None]
        flip = np.abs(g + e).max(axis=1) < np.abs(g - e).max(axis=1)
        g = np.where(flip[:, None], -g, g)
        note = " (each row compared up to sign)"
        g = g.reshape(got.shape)
        e = e.reshape(expected.shape)
    elif sign is not None:
        raise ValueError(f"sign must be None, 'global' or 'rows'; got {sign!r}")
    err = np.abs(g - e)
    tol = atol + rtol * np.abs(e)
    bad = err > tol
    if not bad.any():
        return
    worst = np.unravel_index(int(np.argmax(np.where(bad, err - tol, -np.inf))), err.shape)
    worst = tuple(int(i) for i in worst)
    try:
        where = _location(worst, at, geometry, got.shape[0])
    except Exception:  # a malformed geometry or at: the verdict stands without the position
        where = ""
    place = _where(worst, item, err.shape) + where
    if got.ndim == 2 and got.shape[1] <= 4:
        row = worst[0]
        detail = f"(expected row {_fmt(expected[row])}, got {_fmt(got[row])})"
    else:
        detail = f"(expected {_fmt(expected[worst])}, got {_fmt(got[worst])})"
    unit = _unit_hint(g, e)  # not normalized: the likeliest mistake, said alone
    hint = (_scale_hint(g, e) if sign is None else "") if unit else ""
    hint = hint + unit if unit else diagnose(g, e, bad, item=item, factor=sign is None)
    if geometry is not None:
        from .figures import show_error_figure

        show_error_figure(*geometry, g, e, title=_prefix(what, mesh)[:-2], uv_faces=uv_faces)
    _fail(
        what,
        mesh,
        f"wrong values{note}. Largest error {float(err[worst]):.3g} at {place} {detail}. "
        f"{int(bad.sum())} of {bad.size} entries are outside the tolerance "
        f"|got - expected| <= {atol:g} + {rtol:g} * |expected|.{hint}",
    )


def check_sparse(
    received,
    expected,
    *,
    what: str,
    mesh: str | None = None,
    rtol: float = 1e-7,
    atol: float = 1e-10,
    allow_dense: bool = False,
):
    """Check a sparse matrix against the expected one (entries compared as a dense difference).

    The tolerance is relative to the largest expected entry:
    ``|got - expected| <= atol + rtol * max|expected|``.
    A dense array is a type mistake unless ``allow_dense``.
    """
    if received is None:
        _fail(what, mesh, "your function returned None. Did you forget the `return` statement?")
    if not sp.issparse(received):
        if isinstance(received, np.ndarray) and allow_dense:
            R = sp.csr_matrix(received)
        elif isinstance(received, np.ndarray):
            _fail(
                what,
                mesh,
                f"expected a scipy.sparse matrix of shape {expected.shape}, got a dense numpy "
                f"array of shape {received.shape}; build it with scipy.sparse.coo_matrix((values, "
                f"(rows, cols)), shape=...).tocsr().",
            )
        else:
            _fail(
                what,
                mesh,
                f"expected a scipy.sparse matrix of shape {expected.shape}, got "
                f"{_type_name(received)}.",
            )
    else:
        R = sp.csr_matrix(received)
    E = sp.csr_matrix(expected)
    if R.dtype.kind not in "fiu" or R.dtype.kind == "b":
        _fail(what, mesh, f"dtype mistake: expected real entries, got {R.dtype}.")
    if R.dtype.kind != "f":
        _fail(
            what,
            mesh,
            f"dtype mistake: expected floating-point entries (float64), got {R.dtype} "
            f"(integer arithmetic?).",
        )
    if R.shape != E.shape:
        hint = " It looks transposed." if R.shape == E.shape[::-1] else ""
        _fail(
            what,
            mesh,
            f"shape mistake: expected a {E.shape[0]} x {E.shape[1]} matrix, got "
            f"{R.shape[0]} x {R.shape[1]}.{hint}",
        )
    if R.nnz and not np.isfinite(R.data).all():
        _fail(what, mesh, "some entries are NaN or infinite (a division by zero?).")
    D = (R - E).tocoo()
    D.sum_duplicates()
    scale = float(np.abs(E.data).max(initial=0.0))
    tol = atol + rtol * scale
    if D.nnz == 0 or np.abs(D.data).max() <= tol:
        return
    k = int(np.argmax(np.abs(D.data)))
    i, j = int(D.row[k]), int(D.col[k])
    nbad = int((np.abs(D.data) > tol).sum())
    e_ij, r_ij = float(E[i, j]), float(R[i, j])
    kind = "diagonal" if i == j else "off-diagonal"
    hint = ""
    Rc, Ec = R.tocoo(), E.tocoo()
    if Rc.nnz and Ec.nnz:
        ed = Ec.toarray() if E.shape[0] * E.shape[1] <= 4_000_000 else None
        if ed is not None:
            rd = R.toarray()
            hint = _scale_hint(rd, ed)
            if (
                not hint
                and rd.shape[0] == rd.shape[1]
                and np.allclose(rd.T, ed, rtol=rtol, atol=tol)
            ):
                hint = " It is the transpose of the expected matrix (rows and columns exchanged)."
    _fail(
        what,
        mesh,
        f"wrong entries. Largest error {abs(r_ij - e_ij):.3g} at row {i}, column {j} ({kind}; "
        "expected "
        f"{e_ij:.6g}, got {r_ij:.6g}). {nbad} entries are outside the tolerance {tol:.3g} "
        f"(= {atol:g} + {rtol:g} * largest expected entry).{hint}",
    )


def check_scalar(
    received,
    expected,
    *,
    what: str,
    mesh: str | None = None,
    rtol: float = 1e-7,
    atol: float = 1e-10,
    sign: str | None = None,
):
    """Check one real number (``sign="global"``: its negative passes too)."""
    if received is None:
        _fail(what, mesh, "your function returned None. Did you forget the `return` statement?")
    if isinstance(received, (bool, np.bool_)):
        _fail(what, mesh, f"expected a number, got the boolean {received!r}.")
    if isinstance(received, np.ndarray) and received.ndim > 0:
        if received.size != 1:
            _fail(what, mesh, f"expected a single number, got an array of shape {received.shape}.")
        received = received.reshape(())
    if not isinstance(received, (int, float, np.integer, np.floating, np.ndarray)):
        _fail(what, mesh, f"expected a number, got {_type_name(received)}.")
    if sign not in (None, "global"):
        raise ValueError(f"sign must be None or 'global'; got {sign!r}")
    r = float(received)
    e = float(expected)
    if not np.isfinite(r):
        if r == e or (np.isnan(r) and np.isnan(e)):
            return
        _fail(what, mesh, f"expected {e:.6g}, got {r} (a division by zero?).")
    shown = r
    if sign == "global" and abs(r + e) < abs(r - e):
        r = -r
    if abs(r - e) > atol + rtol * abs(e):
        hint = ""
        ratio = name_constant(r / e) if e != 0 and r != 0 else ""
        offset = name_constant(r - e)
        if e != 0 and abs(r / e + 1) < 1e-6:
            hint = " The sign is flipped."
        elif ratio:
            value = f"{r / e:.6g}" if ratio == f"{r / e:.6g}" else f"{r / e:.6g} = {ratio}"
            hint = f" That is {value} times the expected value."
            if abs(r / e) < 1:
                hint = hint[:-1] + f" (a missing factor {name_constant(e / r).lstrip('-')}?)."
        elif offset and "π" in offset:
            hint = f" That is the expected value {'+' if r > e else '-'} {offset.lstrip('-')}."
        elif e != 0 and r != 0:
            hint = f" That is {r / e:.6g} times the expected value."
        note = " (compared up to sign)" if sign == "global" else ""
        _fail(
            what,
            mesh,
            f"expected {e:.10g}, got {shown:.10g}{note} (error {abs(r - e):.3g}, tolerance "
            f"{atol:g} + {rtol:g} * |expected|).{hint}",
        )


def check_integer(received, expected, *, what: str, mesh: str | None = None):
    """Check a whole number (an int or numpy integer; a float, even 2.0, is a type mistake)."""
    if received is None:
        _fail(what, mesh, "your function returned None. Did you forget the `return` statement?")
    if isinstance(received, np.ndarray) and received.shape == ():
        received = received[()]
    if isinstance(received, (bool, np.bool_)):
        _fail(what, mesh, f"expected an integer, got the boolean {received!r}.")
    if isinstance(received, (float, np.floating)):
        if np.isfinite(received) and float(received).is_integer():
            _fail(
                what,
                mesh,
                f"type mistake: expected an int, got the float {float(received)!r}; "
                f"round it and convert with int(round(x)).",
            )
        _fail(
            what, mesh, f"expected the integer {int(expected)}, got the float {float(received)!r}."
        )
    if not isinstance(received, (int, np.integer)):
        _fail(what, mesh, f"expected an integer, got {_type_name(received)}.")
    if int(received) != int(expected):
        _fail(what, mesh, f"expected {int(expected)}, got {int(received)}.")


def check_true(condition, message: str, *, what: str | None = None, mesh: str | None = None):
    """Fail with ``message`` (prefixed by "what on mesh: ") unless ``condition`` holds."""
    if not bool(condition):
        raise GradingError((_prefix(what, mesh) if what else "") + message)


def _canonical_cycle(loop) -> tuple[int, ...]:
    """A cycle written from its smallest vertex, in the direction whose second vertex is smaller."""
    a = [int(x) for x in loop]
    k = a.index(min(a))
    fwd = a[k:] + a[:k]
    back = [fwd[0]] + fwd[1:][::-1]
    return tuple(min(fwd, back))


def check_loops(received, expected, *, what: str, mesh: str | None = None):
    """Check a list of vertex cycles (boundary loops): any order, any start, either direction.

    ``expected`` is a list of integer arrays. A set of vertices in the wrong order is a wrong
    loop: the walking order matters.
    """
    if received is None:
        _fail(what, mesh, "your function returned None. Did you forget the `return` statement?")
    if isinstance(received, np.ndarray) and received.ndim == 2:
        received = list(received)
    if not isinstance(received, (list, tuple)):
        _fail(
            what,
            mesh,
            f"expected a list of {len(expected)} loop(s) (integer arrays), got "
            f"{_type_name(received)}.",
        )
    if len(received) != len(expected):
        _fail(what, mesh, f"expected {len(expected)} loop(s), got {len(received)}.")
    got = []
    for i, loop in enumerate(received):
        a = np.asarray(loop)
        if a.ndim != 1 or a.dtype.kind not in "iu":
            _fail(
                what,
                mesh,
                f"loop {i} should be a 1-D array of vertex indices, got shape {a.shape} "
                f"and dtype {a.dtype}.",
            )
        if len(a) and a[0] == a[-1] and len(a) > 1:
            _fail(
                what, mesh, f"loop {i} repeats its first vertex at the end; list each vertex once."
            )
        got.append(_canonical_cycle(a) if len(a) else ())
    want = sorted(_canonical_cycle(np.asarray(e)) for e in expected)
    missing = [w for w in want if w not in got]
    if missing:
        w = missing[0]
        same_set = [g for g in got if set(g) == set(w)]
        if same_set:
            _fail(
                what,
                mesh,
                f"a loop has the right {len(w)} vertices in the wrong order (walk along the "
                f"boundary edges): expected the cycle {list(w)[:12]}{'...' * (len(w) > 12)}.",
            )
        sizes_w = sorted(len(x) for x in want)
        sizes_g = sorted(len(x) for x in got)
        _fail(
            what,
            mesh,
            f"wrong loops: expected loops of {sizes_w} vertices, got loops of {sizes_g}; "
            f"for example no loop of yours is the cycle through vertices {list(w)[:8]}...",
        )


def compare(
    name: str,
    *args,
    mesh: str | None = None,
    rtol: float = 1e-7,
    atol: float = 1e-10,
    sign=None,
    item: str | None = None,
    time_limit: float | None = None,
    fields: tuple[str, ...] | None = None,
    geometry=None,
    uv_faces=None,
    at=None,
    **kwargs,
):
    """Run ``ddglib.<name>`` and the student's ``name`` on the same input and compare the results.

    The check follows the reference's type: sparse matrix, array, integer, float, a dataclass or
    a (named) tuple compared field by field (``fields`` names the entries of a plain tuple, e.g.
    ``("E", "F", "G")``). ``sign`` may be a dict from field name to sign mode (e.g.
    ``{"d1": "rows"}``). ``geometry=(V, F)`` and ``uv_faces`` are passed to :func:`check_array`
    (a picture of the error on the mesh when an array result is wrong), ``at`` too (the input
    behind each entry, named next to the worst one). ``mesh``, ``rtol``, ``atol``, ``sign``,
    ``item``, ``time_limit``, ``fields``, ``geometry``, ``uv_faces`` and ``at`` are this helper's
    own keywords; the others go to both functions.

    Returns None, so that a test cell ending with it shows no value (nbgrader reads a number
    shown by a test cell as partial credit); use :func:`call` for the student's result.
    """
    import ddglib

    reference = getattr(ddglib, name)
    expected = reference(*copy.deepcopy(args), **copy.deepcopy(kwargs))
    got = _call(_caller_globals(1), name, args, kwargs, mesh, time_limit)
    _check_result(
        name,
        got,
        expected,
        what=name,
        mesh=mesh,
        rtol=rtol,
        atol=atol,
        sign=sign,
        item=item,
        fields=fields,
        geometry=geometry,
        uv_faces=uv_faces,
        at=at,
    )


def expect(
    name: str,
    *args,
    equals,
    mesh: str | None = None,
    what: str | None = None,
    rtol: float = 1e-7,
    atol: float = 1e-10,
    sign=None,
    item: str | None = None,
    time_limit: float | None = None,
    fields: tuple[str, ...] | None = None,
    geometry=None,
    uv_faces=None,
    at=None,
    **kwargs,
):
    """Call the student's ``name`` and check its result against ``equals``, in one line.

    ``G.expect("genus", V, F, equals=1, mesh="a torus")`` is
    ``G.check_integer(G.call("genus", V, F, mesh="a torus"), 1, what="genus", mesh="a torus")``:
    the mesh is named once, and the check follows the type of ``equals`` as in :func:`compare`
    (sparse matrix, array, integer, float, bool, a dataclass or tuple field by field, a list
    item by item). ``what`` names the result in the verdict (default ``name``). ``equals``,
    ``mesh``, ``what``, ``rtol``, ``atol``, ``sign``, ``item``, ``time_limit``, ``fields``,
    ``geometry``, ``uv_faces`` and ``at`` are this helper's own keywords; the others go to the
    student's function.

    Returns None, like :func:`compare` (a number shown by a test cell would be partial credit).
    """
    got = _call(_caller_globals(1), name, args, kwargs, mesh, time_limit)
    _check_result(
        name,
        got,
        equals,
        what=what or name,
        mesh=mesh,
        rtol=rtol,
        atol=atol,
        sign=sign,
        item=item,
        fields=fields,
        geometry=geometry,
        uv_faces=uv_faces,
        at=at,
    )


def _check_result(name: str, got, expected, *, what: str, mesh, **options) -> None:
    """What :func:`compare` and :func:`expect` check: boundary loops as cycles (any start, either
    direction), everything else by the type of the expected value."""
    if name in _CYCLE_RESULTS and isinstance(expected, list):
        check_loops(got, expected, what=what, mesh=mesh)
    else:
        _compare_value(got, expected, what=what, mesh=mesh, **options)


def _compare_value(
    got,
    expected,
    *,
    what,
    mesh,
    rtol,
    atol,
    sign,
    item,
    fields=None,
    geometry=None,
    uv_faces=None,
    at=None,
):
    if sp.issparse(expected):
        check_sparse(got, expected, what=what, mesh=mesh, rtol=rtol, atol=atol)
    elif dataclasses.is_dataclass(expected) and not isinstance(expected, type):
        names = [f.name for f in dataclasses.fields(expected)]
        missing = [n for n in names if not hasattr(got, n)]
        if missing:
            _fail(
                what,
                mesh,
                f"expected a {type(expected).__name__} with fields {', '.join(names)}; got "
                f"{_type_name(got)}, which has no {', '.join(missing)}.",
            )
        _compare_fields(
            [getattr(got, n) for n in names],
            [getattr(expected, n) for n in names],
            names,
            what=what,
            mesh=mesh,
            rtol=rtol,
            atol=atol,
            sign=sign,
            item=item,
            geometry=geometry,
            at=at,
        )
    elif isinstance(expected, tuple):
        fields = (
            getattr(expected, "_fields", None) or fields or [str(i) for i in range(len(expected))]
        )
        if not isinstance(got, tuple) or len(got) != len(expected):
            _fail(
                what,
                mesh,
                f"expected a tuple of {len(expected)} values ({', '.join(fields)}), got "
                f"{_type_name(got)}"
                + (f" of length {len(got)}" if isinstance(got, tuple) else "")
                + ".",
            )
        _compare_fields(
            list(got),
            list(expected),
            list(fields),
            what=what,
            mesh=mesh,
            rtol=rtol,
            atol=atol,
            sign=sign,
            item=item,
            geometry=geometry,
            at=at,
        )
    elif isinstance(expected, (bool, np.bool_)):
        if not isinstance(got, (bool, np.bool_)) or bool(got) != bool(expected):
            _fail(what, mesh, f"expected {bool(expected)}, got {got!r}.")
    elif isinstance(expected, (int, np.integer)):
        check_integer(got, expected, what=what, mesh=mesh)
    elif isinstance(expected, (float, np.floating)) or (
        isinstance(expected, np.ndarray) and expected.ndim == 0
    ):
        scalar_sign = sign if isinstance(sign, str) else None
        check_scalar(got, expected, what=what, mesh=mesh, rtol=rtol, atol=atol, sign=scalar_sign)
    elif isinstance(expected, list):
        if not isinstance(got, (list, tuple)) or len(got) != len(expected):
            n = len(got) if isinstance(got, (list, tuple)) else None
            _fail(
                what,
                mesh,
                f"expected a list of {len(expected)} arrays, got {_type_name(got)}"
                + (f" of length {n}" if n is not None else "")
                + ".",
            )
        for i, (g, e) in enumerate(zip(got, expected, strict=True)):
            _compare_value(
                g,
                e,
                what=f"{what} [item {i}]",
                mesh=mesh,
                rtol=rtol,
                atol=atol,
                sign=sign,
                item=item,
            )
    else:
        check_array(
            got,
            expected,
            what=what,
            mesh=mesh,
            rtol=rtol,
            atol=atol,
            sign=sign if not isinstance(sign, dict) else None,
            item=item,
            geometry=geometry,
            uv_faces=uv_faces,
            at=at,
        )


def _close(a, b, rtol, atol) -> bool:
    """Whether two results agree as plain numbers (for naming swapped outputs)."""
    try:
        x = np.asarray(a, dtype=np.float64)
        y = np.asarray(b, dtype=np.float64)
    except (TypeError, ValueError):
        return False
    return (
        x.shape == y.shape
        and bool(np.isfinite(x).all() and np.isfinite(y).all())
        and bool(np.all(np.abs(x - y) <= atol + rtol * np.abs(y)))
    )


def _swapped(got: list, expected: list, names: list[str], rtol, atol) -> tuple[str, str] | None:
    """Two outputs that are each other's expected value (k1 and k2 exchanged, say)."""
    for i, j in itertools.combinations(range(len(names)), 2):
        if expected[i] is None or expected[j] is None or _close(got[i], expected[i], rtol, atol):
            continue
        if _close(got[i], expected[j], rtol, atol) and _close(got[j], expected[i], rtol, atol):
            return names[i], names[j]
    return None


def _compare_fields(
    got, expected, names, *, what, mesh, rtol, atol, sign, item, at=None, geometry=None
):
    """Compare several outputs; report every wrong one in one message, and name a swap."""
    pair = _swapped(got, expected, names, rtol, atol)
    if pair is not None:
        a, b = pair
        _fail(
            what,
            mesh,
            f"your {a} and {b} are swapped: your {a} is the expected {b}, and your {b} the "
            f"expected {a}" + (" (k1 is the smaller one)." if {a, b} == {"k1", "k2"} else "."),
        )
    failures = []
    for name, g, e in zip(names, got, expected, strict=True):
        s = sign.get(name) if isinstance(sign, dict) else sign
        try:
            if e is None:
                if g is not None:
                    _fail(f"{what} ({name})", mesh, f"expected None, got {_type_name(g)}.")
                continue
            if isinstance(e, np.ndarray) and e.ndim >= 1 and e.dtype.kind in "fiub":
                check_array(
                    g,
                    e,
                    what=f"{what} ({name})",
                    mesh=mesh,
                    rtol=rtol,
                    atol=atol,
                    sign=s if not isinstance(s, dict) else None,
                    item=item,
                    at=at,
                    geometry=geometry,
                )
                continue
            _compare_value(
                g, e, what=f"{what} ({name})", mesh=mesh, rtol=rtol, atol=atol, sign=s, item=item
            )
        except GradingError as err:
            failures.append(str(err))
    if len(failures) == 1:
        raise GradingError(failures[0])
    if failures:
        raise GradingError(
            _prefix(what, mesh)
            + f"{len(failures)} of {len(names)} outputs are wrong:\n"
            + "\n".join(f"  - {f}" for f in failures)
        )


def check_fields(
    received,
    expected: dict,
    *,
    what: str,
    mesh: str | None = None,
    rtol: float = 1e-7,
    atol: float = 1e-10,
    sign=None,
    item: str | None = None,
    at=None,
    fields: tuple[str, ...] | None = None,
    geometry=None,
):
    """Check several outputs of one result at once, and report every wrong one.

    ``received`` is a dataclass, a named tuple, or a plain tuple whose entries ``fields`` names
    (``fields=("distances", "closest")``); ``expected`` maps each output to check to its expected
    value (outputs not named are not checked). Two outputs that are each other's expected value
    are named as swapped. The other keywords are those of :func:`check_array` (``geometry``
    draws the error of a wrong per-vertex or per-face output on the mesh).
    """
    keys = list(expected)
    if fields is not None:
        if not isinstance(received, tuple) or len(received) != len(fields):
            _fail(
                what,
                mesh,
                f"expected a tuple of {len(fields)} values ({', '.join(fields)}), got "
                f"{_type_name(received)}"
                + (f" of length {len(received)}" if isinstance(received, tuple) else "")
                + ".",
            )
        received = dict(zip(fields, received, strict=True))
    got = []
    for k in keys:
        if isinstance(received, dict):
            ok = k in received
            value = received.get(k)
        elif isinstance(k, int):
            ok = isinstance(received, tuple) and k < len(received)
            value = received[k] if ok else None
        else:
            ok = hasattr(received, k)
            value = getattr(received, k, None)
        if not ok:
            _fail(what, mesh, f"the result has no {k!r} ({_type_name(received)}).")
        got.append(value)
    _compare_fields(
        got,
        [expected[k] for k in keys],
        [str(k) for k in keys],
        what=what,
        mesh=mesh,
        rtol=rtol,
        atol=atol,
        sign=sign,
        item=item,
        at=at,
        geometry=geometry,
    )


def inherited_sign(upstream: str, *args, mesh: str | None = None, **kwargs) -> str | None:
    """``"global"`` when the student's ``upstream`` returns exactly minus ddglib's result here.

    For the test of a function built on ``upstream`` (the normal curvature on the second
    fundamental form, say): pass the value as ``sign=`` to the check, so that a sign convention
    that ``upstream``'s own test already charges does not cost this test as well. None when the
    signs agree, or when ``upstream`` fails in any other way (its own test says how).
    """
    import ddglib

    try:
        expected = getattr(ddglib, upstream)(*copy.deepcopy(args), **copy.deepcopy(kwargs))
        got = _call(_caller_globals(1), upstream, args, kwargs, mesh, None)
    except GradingError:
        return None
    if isinstance(expected, tuple) and isinstance(got, tuple) and len(got) == len(expected):
        pairs = list(zip(got, expected, strict=True))
    else:
        pairs = [(got, expected)]
    flipped = all(
        e is not None and _close(-np.asarray(g, dtype=np.float64), e, 1e-9, 1e-12) for g, e in pairs
    ) and not all(_close(g, e, 1e-9, 1e-12) for g, e in pairs)
    return "global" if flipped else None


# ---------------------------------------------------------------------------------------------
# test inputs
# ---------------------------------------------------------------------------------------------


def rigid_motion(X: np.ndarray, seed: int = 0, scale: float = 1.0) -> np.ndarray:
    """Return ``scale * R X + t`` for a random rotation ``R`` and translation ``t`` (2-D or 3-D)."""
    X = np.asarray(X, dtype=np.float64)
    rng = np.random.default_rng(seed)
    d = X.shape[1]
    Q, Rm = np.linalg.qr(rng.normal(size=(d, d)))
    Q = Q * np.sign(np.diag(Rm))
    if np.linalg.det(Q) < 0:
        Q[:, 0] = -Q[:, 0]
    t = rng.normal(size=d)
    return scale * X @ Q.T + t


def jitter(V: np.ndarray, amount: float, seed: int = 0) -> np.ndarray:
    """Move every vertex by a random offset of up to ``amount`` times the bounding-box diagonal.

    ``amount`` is relative to the bounding-box diagonal of ``V``; the result stays a valid mesh for
    small amounts (1e-3 .. 2e-2), and makes regular test meshes irregular.
    """
    from ..shapes import perturb

    V = np.asarray(V, dtype=np.float64)
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    return perturb(V, amount * diag, seed=seed, distribution="box")
