"""The regrade's session: the sandboxed worker that runs the student's code, and the calls made
to it.

A :class:`Session` starts the worker (:mod:`ddglib.course._regrade_worker`) in the sandbox with
the emptied ``ddglib`` (:mod:`ddglib.course.regrade_files`), runs the submission's cells in it,
and answers the replay's requests: the student's top-level names and calls of the student's
functions, whose results come back as plain data. A worker that dies, hangs or sends what the
protocol does not allow is restarted (at most ``MAX_RESTARTS`` times), the cell that killed it
skipped from then on; what the student's code raised is rebuilt here as the exception
``ddglib.course.grading`` expects of a student's function.
"""

from __future__ import annotations

import builtins
import contextlib
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from . import _regrade_worker as wire
from . import sandbox as sb
from .kernel import describe_exit
from .regrade_files import WorkerFiles
from .regrade_plan import AssignmentPlan

MAX_RESTARTS = 6
_WORKER_PATH = "/opt/ddg-regrade/worker.py"


class Unavailable(BaseException):
    """This test cell cannot be replayed outside the notebook (a setup problem, not the
    student's): its nbgrader score stands. (A BaseException: ddglib.course.grading's helpers catch
    ``Exception`` from the student's function and would count it as the student's failure.)"""


class _WorkerGone(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# the worker process
# ---------------------------------------------------------------------------------------------


class _Worker:
    """One sandboxed worker process and its two pipes."""

    def __init__(self, files: WorkerFiles, box: Path, *, use_bwrap, limits, exclude, errlog):
        self.sandbox = sb.Sandbox(
            box=box,
            limits=limits,
            exclude=exclude,
            uid=sb.sandbox_uid(),
            use_bwrap=use_bwrap,
            overlays=[
                (str(files.ddglib_copy), str(sb._ddglib_dir())),
                (str(files.worker), _WORKER_PATH),
                *[(stub, real) for stub, real in files.stubs],
            ],
        )
        self.sandbox.prepare()
        to_r, self.to_w = os.pipe()
        self.from_r, from_w = os.pipe()
        if use_bwrap:
            argv = [sys.executable, "-I", _WORKER_PATH, str(to_r), str(from_w)]
        else:  # no overlay without the sandbox: put the emptied copy first on sys.path
            boot = (
                "import runpy, sys; root, script = sys.argv[1:3]; "
                "sys.argv = [script, *sys.argv[3:]]; sys.path.insert(0, root); "
                "runpy.run_path(script, run_name='__main__')"
            )
            argv = [sys.executable, "-I", "-c", boot, files.root, str(files.worker), str(to_r)]
            argv.append(str(from_w))
        self.errlog = errlog
        sink = sb.OutputSink(Path(errlog))
        try:
            self.proc = subprocess.Popen(
                self.sandbox.command(argv),
                pass_fds=(to_r, from_w),
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=sink.write_fd,
                start_new_session=True,
            )
        finally:
            sink.close_writer()
        os.close(to_r)
        os.close(from_w)
        self.use_bwrap = use_bwrap
        self.watch = sb.StrayWatch(self.proc.pid, nested=use_bwrap, sandbox=self.sandbox).start()

    def send(self, meta: dict, value=None, has_value=False) -> None:
        frame = wire.encode_frame(meta, value, has_value=has_value, allow_recipes=True)
        try:
            wire.write_all(self.to_w, frame)
        except OSError:
            raise _WorkerGone() from None

    def receive(self, timeout: float | None) -> dict:
        """The next message, read and decoded strictly.

        Raises ``TimeoutError`` (nothing, or only part of a frame, within ``timeout``),
        :class:`_WorkerGone` (the worker closed its end) or :class:`wire.FrameError` (it sent
        something the protocol does not allow); nothing else.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        payload = wire.read_frame(self.from_r, deadline)
        if payload is None:
            raise _WorkerGone()
        return wire.decode_payload(payload)

    def clean_up_strays(self) -> None:
        if self.proc.poll() is None:
            sb.kill_strays(self.proc.pid, nested=self.use_bwrap)

    def returncode(self) -> int | None:
        try:
            return self.proc.wait(timeout=2)
        except subprocess.TimeoutExpired:
            return None

    def kill(self) -> None:
        self.watch.stop()
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self.proc.pid, signal.SIGKILL)
        with contextlib.suppress(ProcessLookupError):
            self.proc.kill()
        with contextlib.suppress(Exception):
            self.proc.wait(timeout=5)
        for fd in (self.to_w, self.from_r):
            with contextlib.suppress(OSError):
                os.close(fd)
        self.sandbox.release()
        shutil.rmtree(self.sandbox.box, ignore_errors=True)


# ---------------------------------------------------------------------------------------------
# a session: the worker, restarted as needed, and the calls the replay makes
# ---------------------------------------------------------------------------------------------


class Session:
    def __init__(
        self,
        plan: AssignmentPlan,
        files: WorkerFiles,
        cells,
        work: Path,
        *,
        use_bwrap,
        limits,
        exclude,
        deadline,
    ):
        self.plan, self.files, self.cells = plan, files, cells
        self.work, self.use_bwrap, self.limits, self.exclude = work, use_bwrap, limits, exclude
        self.deadline = deadline
        self.worker: _Worker | None = None
        self.bad_cells: dict[str, str] = {}  # label -> what happened
        self.cell_errors: dict[str, str] = {}
        self.restarts = 0
        self.broken: str | None = None
        self.recipes: dict[int, tuple[object, wire.Recipe]] = {}
        self.functions: dict[str, _StudentFunction] = {}
        self.time_limit: float | None = None
        self.n_started = 0

    # -- lifecycle -----------------------------------------------------------------------------

    def _left(self) -> float:
        return max(0.0, self.deadline - time.monotonic())

    def _start(self) -> None:
        self.n_started += 1
        box = self.work / f"worker-{self.n_started}"
        self.worker = _Worker(
            self.files,
            box,
            use_bwrap=self.use_bwrap,
            limits=self.limits,
            exclude=self.exclude,
            errlog=self.work / "worker-stderr.log",
        )
        try:
            hello = self.worker.receive(min(120.0, self._left() + 1))
        except (TimeoutError, _WorkerGone, wire.FrameError):
            rc = self.worker.returncode()
            self.worker.kill()
            self.worker = None
            tail = _tail(self.work / "worker-stderr.log")
            why = describe_exit(rc, self.use_bwrap, "it")
            self._not_started(f"the regrade worker did not start ({why}){tail}")
            return
        if hello.get("op") != "hello":
            self.worker.kill()
            self.worker = None
            self._not_started(f"the regrade worker did not start: {hello.get('error', hello)}")
            return
        for label, src in self.cells:
            if label in self.bad_cells:
                continue
            limit = min(self.plan.cell_time_limit, self._left())
            try:
                self.worker.send({"op": "exec", "source": src})
                reply = self.worker.receive(limit + 2)
            except TimeoutError:
                self.bad_cells[label] = f"did not finish within {limit:g} s"
                self._restart_after_failure()
                return
            except (_WorkerGone, wire.FrameError):
                rc = self.worker.returncode()
                self.bad_cells[label] = describe_exit(rc, self.use_bwrap, "the worker")
                self._restart_after_failure()
                return
            if reply.get("error"):
                self.cell_errors.setdefault(label, str(reply["error"]))
            self.worker.clean_up_strays()

    def _not_started(self, why: str) -> None:
        """No worker came up. Before any of the student's code ran, that is the kit's own
        failure (the sandbox, the installation); after, the student's code may be the cause."""
        if self.n_started <= 1:
            raise Unavailable(why)
        self.broken = f"the process running your code could not be started again ({why})"

    def _restart_after_failure(self) -> None:
        if self.worker is not None:
            self.worker.kill()
            self.worker = None
        self.restarts += 1
        if self.restarts > MAX_RESTARTS:
            self.broken = "the process running your code failed too many times"
            return
        if self._left() <= 0:
            self.broken = "the time for regrading this submission ran out"
            return
        self._start()

    def ensure(self) -> None:
        if self.broken:
            raise Broken(self.broken)
        if self.worker is None:
            self._start()
        if self.broken:
            raise Broken(self.broken)

    def restart_after_interrupt(self) -> None:
        """A cell was stopped while the worker may still be busy: start afresh."""
        if self.worker is not None:
            self._restart_after_failure()

    def close(self) -> None:
        if self.worker is not None:
            with contextlib.suppress(Exception):
                self.worker.send({"op": "bye"})
            self.worker.kill()
            self.worker = None

    # -- requests ------------------------------------------------------------------------------

    def transport(self, x, depth=0):
        """Replace objects built by ddglib calls with their recipes; refuse other objects."""
        if depth > 20:
            raise Unavailable("an argument nested too deeply to send")
        if id(x) in self.recipes and self.recipes[id(x)][0] is x:
            return self.recipes[id(x)][1]
        recipe = getattr(x, "__dict__", {}).get("_ddg_recipe")
        if isinstance(recipe, wire.Recipe):
            return recipe
        if isinstance(x, tuple) and not hasattr(type(x), "_fields"):
            return tuple(self.transport(i, depth + 1) for i in x)
        if isinstance(x, list):
            return [self.transport(i, depth + 1) for i in x]
        if isinstance(x, dict):
            return {k: self.transport(v, depth + 1) for k, v in x.items()}
        return x

    def time_limit_now(self) -> float:
        from ddglib.course import grading

        if self.time_limit is not None:
            return float(self.time_limit)
        if self.plan.call_time_limit is not None:
            return float(self.plan.call_time_limit)
        return float(grading.DEFAULT_TIME_LIMIT)

    def call(self, name: str, args, kwargs):
        """Call the student's ``name`` in the worker: its result, or what it raised.

        Raises what ``ddglib.course.grading`` expects of a student's function, so that its helpers
        word the verdict as in the notebook: the student's own exception (by name, with the
        line of the student's code), ``grading._TimeLimit`` past the time limit,
        ``grading._ReferenceCalled`` when the code used a blocked reference, and
        :class:`ProcessDied` when the worker died.
        """
        from ddglib.course import grading

        value = [list(self.transport(tuple(args))), self.transport(dict(kwargs))]
        _check_sendable(value)
        try:
            self.ensure()
        except Broken as err:
            raise ProcessDied(f"not run: {err}") from None
        limit = self.time_limit_now()
        assert self.worker is not None
        try:
            self.worker.send({"op": "call", "name": name}, value, has_value=True)
            reply = self.worker.receive(min(limit, self._left()) + 2)
        except TimeoutError:
            self._restart_after_failure()
            raise grading._TimeLimit() from None
        except _WorkerGone:
            rc = self.worker.returncode()
            self._restart_after_failure()
            how = describe_exit(rc, self.use_bwrap, "the process running this code")
            raise ProcessDied(how) from None
        except wire.FrameError as err:
            self._restart_after_failure()
            raise ProcessDied(f"it sent back something the grader cannot read ({err})") from None
        self.worker.clean_up_strays()
        op = reply.get("op") if isinstance(reply, dict) else None
        try:
            if op == "result":
                return _opaque_rejected(reply.get("value"))
            if op == "raised":
                exc = _student_exception(reply)
            else:
                exc = None
        except Exception as err:  # nothing the worker sends may break the grading process
            self._restart_after_failure()
            raise ProcessDied(f"it sent back something the grader cannot use ({err})") from None
        if exc is not None:
            raise exc
        self._restart_after_failure()
        raise ProcessDied("the process running this code gave an answer the grader cannot use")

    def get(self, name: str):
        """The student's top-level ``name``: ("missing" | "callable" | "value", value, module)."""
        try:
            self.ensure()
            assert self.worker is not None
            self.worker.send({"op": "get", "name": name})
            reply = self.worker.receive(min(30.0, self._left()) + 2)
            value = _opaque_rejected(reply.get("value"))
            kind, module = str(reply.get("kind")), reply.get("module")
        except Unavailable:
            raise
        except Exception:  # died, hung, or sent what the grader cannot read: not defined
            if self.worker is not None:
                self._restart_after_failure()
            return "missing", None, None
        return kind, value, module if isinstance(module, str) else None

    def resolve(self, name: str, ns: dict) -> None:
        """Put the student's ``name`` into the replay's namespace ``ns`` (if the student has it)."""
        if name in ns and not isinstance(ns[name], _StudentFunction):
            return
        if name in self.functions:
            ns[name] = self.functions[name]
            return
        kind, value, module = self.get(name)
        if kind == "callable":
            self.functions[name] = _StudentFunction(self, name, module)
            ns[name] = self.functions[name]
        elif kind == "value":
            ns[name] = value


class Broken(Exception):
    pass


class ProcessDied(Exception):
    """The worker running the student's code died (or hung) while a call ran."""


def _tail(path: Path, n: int = 600) -> str:
    try:
        text = path.read_text(encoding="utf-8", errors="replace").strip()
    except OSError:
        return ""
    return f": {text[-n:]}" if text else ""


class _Opaque:
    """Base of the stand-ins for objects the worker could not send."""

    __slots__ = ()


def _opaque(type_name: str):
    """A behaviourless stand-in for an object the worker could not send (named like it)."""
    module, _, name = type_name.rpartition(".")
    name = name if name.isidentifier() else "object"
    cls = type(name, (_Opaque,), {"__module__": module or "builtins", "__slots__": ()})
    return cls()


def _holds_opaque(x, depth=0) -> bool:
    if isinstance(x, _Opaque):
        return True
    if depth < 30 and isinstance(x, (list, tuple)):
        return any(_holds_opaque(i, depth + 1) for i in x)
    if depth < 30 and isinstance(x, dict):
        return any(_holds_opaque(i, depth + 1) for i in x.values())
    return False


class UnreadableArgument(ValueError):
    """An argument of a call is an object the student's code returned that is not plain data."""


def _opaque_rejected(x, depth=0):
    if isinstance(x, wire.Rejected):
        return _opaque(x.type_name)
    if depth < 30 and isinstance(x, list):
        return [_opaque_rejected(i, depth + 1) for i in x]
    if depth < 30 and isinstance(x, tuple) and any(isinstance(i, wire.Rejected) for i in x):
        items = [_opaque_rejected(i, depth + 1) for i in x]
        return type(x)(*items) if hasattr(type(x), "_fields") else tuple(items)
    return x


def _check_sendable(value) -> None:
    """Raise Unavailable when an argument is not plain data (the worker could not rebuild it)."""
    if _holds_opaque(value):
        raise UnreadableArgument(
            "an argument is an object your code returned earlier that is not plain data "
            "(numbers, arrays, tuples, lists), so it cannot be passed on"
        )
    enc = wire._Encoder(allow_recipes=True)
    tree = enc.enc(value)

    def walk(node):
        if isinstance(node, dict):
            if node.get("t") == "rejected":
                raise Unavailable(
                    f"an argument of type {node.get('type')} cannot be sent to the worker"
                )
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(tree)


def _student_exception(reply: dict) -> BaseException:
    """The exception the student's function raised in the worker, rebuilt here by name."""
    from ddglib.course import grading
    from ddglib.validation import DDGInputError

    ename = str(reply.get("ename", "Exception"))[:100]
    if reply.get("blocked") or ename == "ReferenceBlocked":
        return grading._ReferenceCalled(str(reply.get("blocked") or "the ddglib reference"))
    message = str(reply.get("evalue", ""))[:4000] + str(reply.get("where", ""))[:500]
    if ename == "NotDefined":
        return NameError(f"name {reply.get('evalue')!r} is not defined")
    if ename == "DDGInputError":
        return DDGInputError(message)
    builtin = getattr(builtins, ename, None)
    if isinstance(builtin, type) and issubclass(builtin, Exception):
        with contextlib.suppress(Exception):
            return builtin(message)
    base = ValueError if reply.get("is_value_error") else Exception
    name = ename if ename.isidentifier() else "Error"
    return type(name, (base,), {"__module__": "builtins"})(message)


class _StudentFunction:
    """Stands in the replay's namespace for a function the student defines in the worker."""

    def __init__(self, session: Session, name: str, module: str | None = None):
        self.session, self.name = session, name
        self.__name__ = self.__qualname__ = name
        # ddglib.course.grading.student() refuses the library's own functions by their module
        self.__module__ = module if isinstance(module, str) else "__main__"

    def __call__(self, *args, **kwargs):
        return self.session.call(self.name, args, kwargs)
