"""The regrade's replay: the instructor's test cells run again in the trusted process.

A test cell runs in a namespace of its own (:func:`replay_namespace`): the instructor's imports,
``ddglib.course.grading`` routed to the worker (``G.call``, ``G.compare``, ``G.expect`` and
``G.student`` find the student's functions as stand-ins that call the worker), and ``ddglib``
recording how the objects it builds were made, so that the worker can build them too. The
checks run here, under a :class:`Watchdog` that stops a cell running too long on the student's
results; the error pictures the checks draw are kept (:func:`collect_figures`).
"""

from __future__ import annotations

import builtins
import contextlib
import time
import types

from . import _regrade_worker as wire
from .regrade_plan import NotebookPlan, TestCell, free_names
from .regrade_session import Session, Unavailable


class ReferenceFailed(Exception):
    """The instructor's reference raised on a test's inputs: the cell scores 0 in the regrade
    (its inputs may be the student's results) and the submission is flagged for review."""


class CellTimeLimit(BaseException):
    """Raised asynchronously in the replay's thread when a test cell runs past its limit."""


# G.compare's own keywords (not passed to the functions it compares)
_COMPARE_KEYWORDS = {
    "mesh", "rtol", "atol", "sign", "item", "time_limit", "fields", "geometry", "uv_faces"
}  # fmt: skip


class Watchdog:
    """Stops a test cell whose replay runs too long, in the trusted process.

    The checks of a test cell run here, on the student's results: a result built to make them
    slow (a trajectory of ten million steps that the test loops over) must not hang the
    regrade. Past the cell's deadline the replay's thread gets :class:`CellTimeLimit` raised
    in it (``PyThreadState_SetAsyncExc``), at the next Python instruction it runs.
    """

    def __init__(self):
        import threading

        self.target = threading.get_ident()
        self.deadline: float | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="ddg-regrade-watch")
        self._thread.start()

    def _run(self) -> None:
        import ctypes

        while not self._stop.wait(0.2):
            with self._lock:  # never fires once disarm() has returned
                if self.deadline is not None and time.monotonic() > self.deadline:
                    self.deadline = None
                    ctypes.pythonapi.PyThreadState_SetAsyncExc(
                        ctypes.c_ulong(self.target), ctypes.py_object(CellTimeLimit)
                    )

    def arm(self, seconds: float) -> None:
        with self._lock:
            self.deadline = time.monotonic() + seconds

    def disarm(self) -> None:
        with self._lock:
            self.deadline = None

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)


# ---------------------------------------------------------------------------------------------
# the replay's namespace: ddglib.course.grading's helpers, the student's functions in the worker
# ---------------------------------------------------------------------------------------------

# Defined in the replay's namespace, so that ddglib.course.grading, which looks the student's
# function up in its caller's globals, finds the stand-ins there.
_WRAPPERS = """
def call(name, *args, time_limit=None, **kwargs):
    __regrade__.prepare(name, globals(), time_limit)
    return __grading__.call(name, *args, time_limit=time_limit, **kwargs)


def compare(name, *args, time_limit=None, **kwargs):
    __regrade__.prepare(name, globals(), time_limit)
    try:
        return __grading__.compare(name, *args, time_limit=time_limit, **kwargs)
    except __grading__.GradingError:
        raise
    except Exception as err:
        __regrade__.reference_failed(name, args, kwargs, err)
        raise


def expect(name, *args, time_limit=None, **kwargs):
    __regrade__.prepare(name, globals(), time_limit)
    return __grading__.expect(name, *args, time_limit=time_limit, **kwargs)


def student(name, namespace=None):
    __regrade__.prepare(name, globals(), None)
    return __grading__.student(name, namespace if namespace is not None else globals())
"""


class _Hooks:
    def __init__(self, session: Session):
        self.session = session

    def prepare(self, name, ns, time_limit):
        self.session.time_limit = time_limit
        self.session.resolve(str(name), ns)

    def reference_failed(self, name, args, kwargs, err):
        """``G.compare`` raised outside the student's function: if the reference itself raises
        on these inputs, say so (the inputs may still come from the student's own results)."""
        import copy

        import ddglib

        rest = {k: v for k, v in kwargs.items() if k not in _COMPARE_KEYWORDS}
        try:
            getattr(ddglib, name)(*copy.deepcopy(args), **copy.deepcopy(rest))
        except Exception as ref_err:
            raise ReferenceFailed(
                f"the reference ddglib.{name} raised {type(ref_err).__name__}: "
                f"{one_line(ref_err, 300)} on this test's inputs"
            ) from None


def _grading_proxy(session: Session, ns: dict):
    from ddglib.course import grading

    mod = types.ModuleType("ddglib.course.grading")
    mod.__dict__.update({k: v for k, v in vars(grading).items() if not k.startswith("__")})
    ns["__regrade__"], ns["__grading__"] = _Hooks(session), grading
    exec(compile(_WRAPPERS, "<regrade>", "exec"), ns)
    for name in ("call", "compare", "expect", "student"):
        setattr(mod, name, ns.pop(name))
    return mod


class _ReplayCourse(types.ModuleType):
    """``ddglib.course`` for the replay: the real package, with the replay's ``grading``."""

    def __init__(self, grading_mod):
        super().__init__("ddglib.course")
        import ddglib.course

        self._real, self._grading = ddglib.course, grading_mod

    def __getattr__(self, name):
        return self._grading if name == "grading" else getattr(self._real, name)


class _RecordingDdglib(types.ModuleType):
    """``ddglib`` for the replay: the real package, but objects its functions build remember
    how they were built (so the worker can build them too)."""

    def __init__(self, session: Session, course_mod: _ReplayCourse):
        super().__init__("ddglib")
        import ddglib

        self._real, self._session, self._course = ddglib, session, course_mod

    def __getattr__(self, name):
        if name == "course":
            return self._course
        obj = getattr(self._real, name)
        if isinstance(obj, types.FunctionType) and not name.startswith("_"):
            session = self._session

            def recorded(*args, **kwargs):
                out = obj(*args, **kwargs)
                if not _plain(out):
                    with contextlib.suppress(Unavailable):
                        recipe = wire.Recipe(
                            name, session.transport(args), session.transport(kwargs)
                        )
                        session.recipes[id(out)] = (out, recipe)
                        with contextlib.suppress(AttributeError, TypeError):
                            # deep copies (ddglib.course.grading copies arguments) keep it; frozen
                            # dataclasses too
                            object.__setattr__(out, "_ddg_recipe", recipe)
                return out

            recorded.__name__ = name
            recorded.__doc__ = obj.__doc__
            return recorded
        return obj


def _plain(x, depth=0) -> bool:
    import numpy as np

    if x is None or isinstance(x, (bool, int, float, complex, str, np.ndarray, np.generic)):
        return True
    if depth < 10 and isinstance(x, (tuple, list)):
        return all(_plain(i, depth + 1) for i in x)
    return False


def replay_namespace(session: Session, plan_nb: NotebookPlan) -> dict:
    from ddglib.course import grading

    grading._HUNG.clear()  # keyed by object ids: stale across submissions
    grading._FORBIDDEN.clear()
    real_import = builtins.__import__
    b = dict(vars(builtins))
    ns = {"__builtins__": b, "__name__": "__regrade__"}
    grading_mod = _grading_proxy(session, ns)
    course_mod = _ReplayCourse(grading_mod)
    ddg = _RecordingDdglib(session, course_mod)

    def hooked(name, globals=None, locals=None, fromlist=(), level=0):
        mod = real_import(name, globals, locals, fromlist, level)
        if level == 0 and (name == "ddglib" or name.startswith("ddglib.")):
            if name == "ddglib.course.grading" and fromlist:
                return grading_mod
            if name == "ddglib.course" and fromlist:
                return course_mod
            if name == "ddglib" or not fromlist:
                return ddg
        return mod

    b["__import__"] = hooked
    exec(compile(plan_nb.setup, "<instructor imports>", "exec"), ns)
    for fn in plan_nb.graded_functions:
        session.resolve(fn, ns)
    return ns


def one_line(text: str, limit: int = 600) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


_FIGURES = __import__("threading").local()


@contextlib.contextmanager
def collect_figures(into: list[str]):
    """Keep the error pictures that ``ddglib.course.grading`` draws while a test cell replays here.

    In the notebook they are displayed by the student's kernel (so the feedback cannot trust
    them); here they are drawn by the grading process from the student's results, as data.
    """
    from ddglib.course import figures as grading_figures

    if not getattr(grading_figures._display_png, "_ddg_collecting", False):
        original = grading_figures._display_png

        def display_png(png: bytes) -> bool:
            sink = getattr(_FIGURES, "sink", None)
            if sink is None:
                return original(png)
            if len(sink) < 3 and len(png) < 2_000_000:
                import base64

                sink.append(base64.b64encode(png).decode("ascii"))
            return True

        display_png._ddg_collecting = True
        grading_figures._display_png = display_png
    _FIGURES.sink = into
    try:
        yield into
    finally:
        _FIGURES.sink = None


def run_test(session: Session, plan_nb: NotebookPlan, t: TestCell, ns: dict, grading) -> None:
    code = compile(t.source, f"<test cell {t.grade_id}>", "exec")
    missing_instructor = []
    for name in sorted(free_names(t.source) - set(ns)):
        session.resolve(name, ns)
        if name not in ns and name in plan_nb.instructor_names:
            missing_instructor.append(name)
    if missing_instructor:
        raise Unavailable(
            f"the test uses {', '.join(missing_instructor)} from an instructor cell "
            "that the regrade does not run"
        )
    with grading._without_traps():  # the worker blocks the references itself
        exec(code, ns)
