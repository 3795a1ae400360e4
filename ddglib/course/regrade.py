"""The integrity regrade: every test cell checked again, outside the student's process.

nbgrader runs the tests in the student's kernel, where the student's code can change what the
tests see (``builtins.abs``, ``numpy``, ``ddglib.course.grading`` itself) or call the reference it was
meant to reimplement. The regrade runs each submission a second time, split in two:

* a **worker** (:mod:`ddglib.course._regrade_worker`), a fresh Python process in the sandbox,
  executes the student's code: the solution cells, the cells the student added or changed, and
  the import lines of the instructor's other cells (never the test cells). Its ``ddglib`` is a
  copy in which the functions the assignment asks students to write have no body (calling one
  raises), and libigl is absent when one of its functions computes the same thing;
* the **trusted** grading process replays the instructor's test cells, taken from the source
  notebook (hidden tests included), with ``ddglib.course.grading`` routed to the worker: every
  ``G.call(...)`` / ``G.compare(...)`` sends the inputs to the worker, which calls the student's
  function and sends back plain data only (numbers, strings, numpy arrays, sparse matrices as
  arrays, tuples and lists of those; anything else is rejected); ``G.compare`` computes the
  reference with the real ddglib here, and every check runs here, on data no student code can
  touch.

A test cell scores its points when its replay raises nothing. The hidden inputs, tolerances and
points are the instructor's test cells themselves, so the regrade needs no second copy of them;
what a notebook cannot say goes in an optional ``regrade.toml`` next to the solution notebook
(see :func:`load_plan`). Objects that tests build with ddglib (a parametric surface, a mesh) reach
the worker as a *recipe* (the ddglib call that made them) and are rebuilt there.

A worker that dies or hangs costs only the call (or cell) it was running: it is restarted, the
cell that killed it is skipped from then on, and the replay goes on.
"""

from __future__ import annotations

import ast
import builtins
import compileall
import contextlib
import importlib
import os
import shutil
import signal
import subprocess
import sys
import time
import tomllib
import types
from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import _regrade_worker as wire
from . import notebooks as nbs
from . import sandbox as sb
from .kernel import describe_exit
from .preprocessors import strip_hidden_tests

__all__ = [
    "SPEC_NAME",
    "TestCell",
    "NotebookPlan",
    "AssignmentPlan",
    "load_plan",
    "WorkerFiles",
    "prepare_worker_files",
    "student_cells",
    "RegradeCell",
    "RegradeResult",
    "regrade",
    "Unavailable",
]

#: Optional per-assignment settings, next to the solution notebook (not released).
SPEC_NAME = "regrade.toml"
MAX_RESTARTS = 6
_WORKER_PATH = "/opt/ddg-regrade/worker.py"


class Unavailable(BaseException):
    """This test cell cannot be replayed outside the notebook (a setup problem, not the
    student's): its nbgrader score stands. (A BaseException: ddglib.course.grading's helpers catch
    ``Exception`` from the student's function and would count it as the student's failure.)"""


class _WorkerGone(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# the plan: what to run and what to check, read from the source notebooks
# ---------------------------------------------------------------------------------------------


@dataclass
class TestCell:
    notebook: str
    grade_id: str
    points: float
    source: str  # with the hidden tests
    released: str  # as the students received it


@dataclass
class NotebookPlan:
    name: str
    solution_ids: list[str]
    graded_functions: list[str]
    tests: list[TestCell]
    setup: str  # the import statements of the instructor's ungraded code cells
    instructor_cells: list[str]  # sources of the ungraded code cells, as released
    instructor_names: list[str]  # names those cells assign (other than imports)


@dataclass
class AssignmentPlan:
    assignment: str
    notebooks: dict[str, NotebookPlan]
    blocked: list[str]
    hide: list[str]
    skip: dict[str, str] = field(default_factory=dict)
    call_time_limit: float | None = None
    cell_time_limit: float = 30.0
    spec: dict = field(default_factory=dict)

    @property
    def test_cells(self) -> list[TestCell]:
        return [t for nb in self.notebooks.values() for t in nb.tests]


def _imports_only(source: str) -> str:
    """The top-level import statements of a cell (IPython magics and shell lines dropped)."""
    try:
        tree = ast.parse(_python_only(source))
    except SyntaxError:
        return ""
    keep = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
    return "\n".join(ast.unparse(n) for n in keep)


def _python_only(source: str) -> str:
    return "\n".join("" if ln.lstrip().startswith(("%", "!")) else ln for ln in source.split("\n"))


def _assigned_names(source: str) -> set[str]:
    try:
        tree = ast.parse(_python_only(source))
    except SyntaxError:
        return set()
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out.add(node.id)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(node.name)
    return out


def _defined_functions(source: str) -> list[str]:
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return []
    return [n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]


def _source(cell) -> str:
    s = cell.get("source", "")
    return s if isinstance(s, str) else "".join(s)


def load_plan(
    source_dir: Path,
    assignment: str,
    *,
    cell_time_limit: float = 30.0,
) -> AssignmentPlan:
    """Read the regrade's plan from ``source_dir`` (``solutions/<assignment>``).

    The worker blocks every ddglib function the solution cells define, every function the
    notebook declares off limits (``G.off_limits(...)``, ``G.forbid(...)``: the same declaration
    that traps them in the student's notebook) and the libigl functions that compute the same.
    ``regrade.toml`` (optional) may hold ``block`` (more ``"ddglib.module.name"`` functions the
    worker must not have, e.g. private helpers that compute the same thing), ``skip`` (a table
    ``grade_id = "reason"`` of test cells that cannot be replayed; their nbgrader score stands)
    and ``call_time_limit`` (seconds per call, default ``ddglib.course.grading.DEFAULT_TIME_LIMIT``).
    """
    import ddglib
    from ddglib.course import grading

    source_dir = Path(source_dir)
    spec_path = source_dir / SPEC_NAME
    spec = tomllib.loads(spec_path.read_text(encoding="utf-8")) if spec_path.exists() else {}
    notebooks: dict[str, NotebookPlan] = {}
    blocked: set[str] = set(spec.get("block", []))
    for path in sorted(source_dir.glob("*.ipynb")):
        nb = nbs.read(path)
        sol_ids, funcs, tests, setup, instr, instr_names = [], [], [], [], [], set()
        for cell in nb.cells:
            if cell.cell_type != "code":
                continue
            meta = nbs.nbgrader_meta(cell)
            src = _source(cell)
            if meta.get("solution"):
                sol_ids.append(meta.get("grade_id", ""))
                funcs += [f for f in _defined_functions(src) if f not in funcs]
            elif meta.get("grade"):
                released, _ = strip_hidden_tests(src)
                tests.append(
                    TestCell(
                        path.stem, meta["grade_id"], float(meta.get("points", 0)), src, released
                    )
                )
                blocked |= set(grading.declared_off_limits(src))
            else:
                blocked |= set(grading.declared_off_limits(src))  # the G.off_limits(...) cell
                setup.append(_imports_only(src))
                instr.append(src.strip())
                instr_names |= _assigned_names(src) - _assigned_names(_imports_only(src))
        for f in funcs:
            if callable(getattr(ddglib, f, None)):
                blocked.add(f"ddglib.{f}")
        notebooks[path.stem] = NotebookPlan(
            path.stem,
            sol_ids,
            funcs,
            tests,
            "\n".join(s for s in setup if s),
            instr,
            sorted(instr_names),
        )
    hide = set()
    for dotted in list(blocked):
        if dotted.startswith("ddglib."):
            for eq in grading._EQUIVALENTS.get(dotted.split(".")[-1], ()):
                blocked.add(eq)
    for dotted in blocked:
        if dotted.split(".")[0] != "ddglib":
            hide.add(dotted.split(".")[0])
    return AssignmentPlan(
        assignment=assignment,
        notebooks=notebooks,
        blocked=sorted(blocked),
        hide=sorted(hide),
        skip={str(k): str(v) for k, v in spec.get("skip", {}).items()},
        call_time_limit=spec.get("call_time_limit"),
        cell_time_limit=float(spec.get("cell_time_limit", cell_time_limit)),
        spec=spec,
    )


# ---------------------------------------------------------------------------------------------
# the worker's ddglib: the same package with the assignment's functions emptied
# ---------------------------------------------------------------------------------------------


@dataclass
class WorkerFiles:
    """Prepared once per grading run: the emptied ddglib copy and the worker program."""

    root: str  # holds ddglib/ (the copy), stand-ins for other packages, and worker.py
    blocked: list[str]
    stubs: list[tuple[str, str]]  # (stand-in, the real package's folder) for libigl & co.
    notes: list[str] = field(default_factory=list)

    @property
    def ddglib_copy(self) -> Path:
        return Path(self.root) / "ddglib"

    @property
    def worker(self) -> Path:
        return Path(self.root) / "worker.py"


_BLOCKED_MODULE = '''"""The assignment's blocked functions (written by ddg-course)."""

FIRED = []


class ReferenceBlocked(BaseException):
    """The reference implementation is not available to the code being graded."""


def blocked(name):
    FIRED.append(name)
    return ReferenceBlocked(
        name + " is not available while this assignment is graded: it computes the very thing "
        "the exercise asks you to write"
    )
'''


def _resolve_blocked(dotted: str):
    """(module name, function name) of a ``ddglib...`` dotted name, or None."""
    import ddglib

    parts = dotted.split(".")
    if len(parts) == 2:
        obj = getattr(ddglib, parts[1], None)
        if obj is None or not callable(obj):
            return None
        return getattr(obj, "__module__", None), getattr(obj, "__name__", parts[1])
    mod_name, name = ".".join(parts[:-1]), parts[-1]
    try:
        mod = importlib.import_module(mod_name)
    except ImportError:
        return None
    obj = getattr(mod, name, None)
    if obj is None or not callable(obj):
        return None
    return getattr(obj, "__module__", mod_name), getattr(obj, "__name__", name)


def prepare_worker_files(plan: AssignmentPlan, dest: Path) -> WorkerFiles:
    """Write the worker's ddglib (blocked functions emptied) and the worker program to ``dest``."""
    real = sb._ddglib_dir()
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    copy_dir = dest / "ddglib"
    shutil.copytree(
        real,
        copy_dir,
        ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "course", ".ipynb_checkpoints"),
    )
    notes = []
    by_file: dict[Path, dict[str, str]] = {}
    for dotted in [b for b in plan.blocked if b.startswith("ddglib.")]:
        found = _resolve_blocked(dotted)
        if found is None or not (found[0] or "").startswith("ddglib"):
            notes.append(f"cannot block {dotted}: no such ddglib function")
            continue
        mod_name, fn_name = found
        rel = Path(*mod_name.split(".")[1:])
        target = copy_dir / rel.with_suffix(".py")
        if not target.exists():
            target = copy_dir / rel / "__init__.py"
        by_file.setdefault(target, {})[fn_name] = dotted
    for path, names in by_file.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        done = set()
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name in names:
                call = ast.parse(
                    "raise __import__('ddglib._blocked', fromlist=['blocked'])"
                    f".blocked({names[node.name]!r})"
                ).body
                node.body = call
                done.add(node.name)
        for missing in sorted(set(names) - done):
            notes.append(f"cannot block {names[missing]}: not a top-level function in {path.name}")
        path.write_text(ast.unparse(tree) + "\n", encoding="utf-8")
    (copy_dir / "_blocked.py").write_text(_BLOCKED_MODULE, encoding="utf-8")
    compileall.compile_dir(str(copy_dir), quiet=2, workers=1)
    shutil.copy2(Path(wire.__file__), dest / "worker.py")
    stubs = []
    for pkg in plan.hide:
        spec = importlib.util.find_spec(pkg) if pkg.isidentifier() else None
        if spec is None or not spec.submodule_search_locations:
            continue
        names = sorted(b.split(".", 1)[1] for b in plan.blocked if b.startswith(pkg + "."))
        stub = dest / pkg
        stub.mkdir()
        (stub / "__init__.py").write_text(_STUB_PACKAGE.format(pkg=pkg, names=names))
        for loc in spec.submodule_search_locations:
            stubs.append((str(stub), str(Path(loc).resolve())))
    return WorkerFiles(str(dest), list(plan.blocked), stubs, notes)


_STUB_PACKAGE = '''"""{pkg} is not available while the assignment is regraded (by ddg-course)."""

_BLOCKED = {names!r}


def __getattr__(name):
    if name in _BLOCKED:
        def blocked(*args, **kwargs):
            raise __import__("ddglib._blocked", fromlist=["blocked"]).blocked("{pkg}." + name)

        return blocked
    raise AttributeError(
        f"module {pkg!r} has no attribute {{name!r}} ({pkg} is not available while this "
        "assignment is regraded)"
    )
'''


# ---------------------------------------------------------------------------------------------
# which of the submission's code runs in the worker
# ---------------------------------------------------------------------------------------------


def _norm(s: str) -> str:
    return "\n".join(ln.rstrip() for ln in s.strip().split("\n"))


def student_cells(plan_nb: NotebookPlan, submission) -> list[tuple[str, str]]:
    """``(label, source)`` of the submission's code that the worker runs, in notebook order.

    Solution cells and cells the student added or changed run whole; an instructor cell left as
    released contributes only its import lines; test cells (found by grade_id, by nbgrader
    metadata, or by their released text) never run.
    """
    tests = {t.grade_id for t in plan_nb.tests}
    test_texts = {_norm(t.released) for t in plan_nb.tests}
    instructor = {_norm(s) for s in plan_nb.instructor_cells}
    out = []
    for i, cell in enumerate(submission.cells):
        if cell.cell_type != "code":
            continue
        meta = nbs.nbgrader_meta(cell)
        src = _source(cell)
        gid = meta.get("grade_id")
        if gid in tests or (meta.get("grade") and not meta.get("solution")):
            continue
        if _norm(src) in test_texts:
            continue
        if not meta.get("solution") and _norm(src) in instructor:
            imports = _imports_only(src)
            if imports:
                out.append((f"cell {i} (imports)", imports))
            continue
        label = gid if (meta.get("solution") and gid) else f"cell {i}"
        out.append((label, src))
    return out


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


class _Session:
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
            raise _Broken(self.broken)
        if self.worker is None:
            self._start()
        if self.broken:
            raise _Broken(self.broken)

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

    def _transport(self, x, depth=0):
        """Replace objects built by ddglib calls with their recipes; refuse other objects."""
        if depth > 20:
            raise Unavailable("an argument nested too deeply to send")
        if id(x) in self.recipes and self.recipes[id(x)][0] is x:
            return self.recipes[id(x)][1]
        recipe = getattr(x, "__dict__", {}).get("_ddg_recipe")
        if isinstance(recipe, wire.Recipe):
            return recipe
        if isinstance(x, tuple) and not hasattr(type(x), "_fields"):
            return tuple(self._transport(i, depth + 1) for i in x)
        if isinstance(x, list):
            return [self._transport(i, depth + 1) for i in x]
        if isinstance(x, dict):
            return {k: self._transport(v, depth + 1) for k, v in x.items()}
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

        value = [list(self._transport(tuple(args))), self._transport(dict(kwargs))]
        _check_sendable(value)
        try:
            self.ensure()
        except _Broken as err:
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


class _Broken(Exception):
    pass


class ReferenceFailed(Exception):
    """The instructor's reference raised on a test's inputs: the cell scores 0 in the regrade
    (its inputs may be the student's results) and the submission is flagged for review."""


class _CellTimeLimit(BaseException):
    """Raised asynchronously in the replay's thread when a test cell runs past its limit."""


# G.compare's own keywords (not passed to the functions it compares)
_COMPARE_KEYWORDS = {
    "mesh", "rtol", "atol", "sign", "item", "time_limit", "fields", "geometry", "uv_faces"
}  # fmt: skip


class _Watchdog:
    """Stops a test cell whose replay runs too long, in the trusted process.

    The checks of a test cell run here, on the student's results: a result built to make them
    slow (a trajectory of ten million steps that the test loops over) must not hang the
    regrade. Past the cell's deadline the replay's thread gets :class:`_CellTimeLimit` raised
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
                        ctypes.c_ulong(self.target), ctypes.py_object(_CellTimeLimit)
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

    def __init__(self, session: _Session, name: str, module: str | None = None):
        self.session, self.name = session, name
        self.__name__ = self.__qualname__ = name
        # ddglib.course.grading.student() refuses the library's own functions by their module
        self.__module__ = module if isinstance(module, str) else "__main__"

    def __call__(self, *args, **kwargs):
        return self.session.call(self.name, args, kwargs)


# ---------------------------------------------------------------------------------------------
# the replay's namespace: ddglib.course.grading's own helpers, the student's functions in the worker
# ---------------------------------------------------------------------------------------------

# Defined in the replay's namespace, so that ddglib.course.grading, which looks the student's function
# up in its caller's globals, finds the stand-ins there.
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
    def __init__(self, session: _Session):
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
                f"{_one_line(ref_err, 300)} on this test's inputs"
            ) from None


def _grading_proxy(session: _Session, ns: dict):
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

    def __init__(self, session: _Session, course_mod: _ReplayCourse):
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
                            name, session._transport(args), session._transport(kwargs)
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


def _namespace(session: _Session, plan_nb: NotebookPlan) -> dict:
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


def _free_names(source: str) -> set[str]:
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return set()
    loaded = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)
    }
    return loaded - _assigned_names(source) - set(dir(builtins))


# ---------------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------------


@dataclass
class RegradeCell:
    notebook: str
    grade_id: str
    points: float
    score: float
    status: str  # "pass" | "fail" | "unavailable" | "skipped"
    message: str = ""
    review: str = ""  # why the instructor should look at this cell ("" when there is no need)
    images: list[str] = field(default_factory=list)  # base64 PNGs of the error, drawn here


@dataclass
class RegradeResult:
    cells: list[RegradeCell] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    available: bool = True
    student_notes: list[str] = field(default_factory=list)  # plain words for the feedback

    def by_id(self) -> dict[tuple[str, str], RegradeCell]:
        return {(c.notebook, c.grade_id): c for c in self.cells}

    @property
    def score(self) -> float:
        return sum(c.score for c in self.cells)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> RegradeResult:
        return cls(
            cells=[RegradeCell(**c) for c in d.get("cells", [])],
            notes=list(d.get("notes", [])),
            seconds=float(d.get("seconds", 0.0)),
            available=bool(d.get("available", True)),
            student_notes=list(d.get("student_notes", [])),
        )


def _one_line(text: str, limit: int = 600) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def regrade(
    plan: AssignmentPlan,
    files: WorkerFiles,
    notebooks: dict[str, Path],
    work: Path,
    *,
    use_bwrap: bool,
    limits: sb.Limits | None = None,
    exclude: list[Path] | None = None,
    time_limit: float = 600.0,
) -> RegradeResult:
    """Regrade one submission (``notebooks``: notebook name -> the student's file)."""
    start = time.monotonic()
    deadline = start + time_limit
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    limits = limits or sb.Limits()
    result = RegradeResult(notes=list(files.notes))
    for name, plan_nb in plan.notebooks.items():
        path = notebooks.get(name)
        submission = None
        if path is not None:
            try:
                submission = nbs.read(Path(path))
            except Exception as err:
                result.notes.append(f"{name}.ipynb could not be read ({type(err).__name__})")
        if submission is None:
            for t in plan_nb.tests:
                result.cells.append(
                    RegradeCell(name, t.grade_id, t.points, 0.0, "fail", "no notebook to grade")
                )
            continue
        cells = student_cells(plan_nb, submission)
        session = _Session(
            plan,
            files,
            cells,
            work / name,
            use_bwrap=use_bwrap,
            limits=limits,
            exclude=list(exclude or []),
            deadline=deadline,
        )
        cells_out: list[RegradeCell] = []
        try:
            _replay(session, plan, plan_nb, cells_out)
        except Exception as err:  # the regrade's own failure, not caused by anything sent to it
            why = f"the regrade failed: {type(err).__name__}: {_one_line(err, 300)}"
            done = {c.grade_id for c in cells_out}
            cells_out += [
                RegradeCell(name, t.grade_id, t.points, 0.0, "unavailable", why, review=why)
                for t in plan_nb.tests
                if t.grade_id not in done
            ]
        finally:
            session.close()
        result.cells += cells_out
        for label, what in session.bad_cells.items():
            result.notes.append(f"{name}: cell {label} {what} in the regrade and was skipped")
            result.student_notes.append(
                f"In {name}.ipynb, the cell {label} {what} when your code ran again in a fresh "
                "process (the integrity regrade), so what it defines was missing there."
            )
        if session.broken:
            result.notes.append(f"{name}: {session.broken}")
    result.available = not all(c.status == "unavailable" for c in result.cells) or not result.cells
    result.seconds = time.monotonic() - start
    return result


def _replay(
    session: _Session, plan: AssignmentPlan, plan_nb: NotebookPlan, out: list[RegradeCell]
) -> None:
    """Replay every test cell of ``plan_nb``; append one :class:`RegradeCell` each to ``out``.

    Every way the student's code can make a replay fail scores the cell 0 (``fail``): its
    function raising, dying, hanging, sending what the grader cannot read, a worker that cannot
    be kept running, checks that fail or run too long on its results. ``unavailable`` is kept
    for what the submission cannot cause (a worker that never came up before any student code
    ran, a test that needs what the regrade cannot send); those cells are flagged for review.
    """
    from ddglib.course import grading

    figures: list[str] = []  # the error pictures of the cell being replayed

    def add(t, score, status, message="", review=""):
        images = [] if status == "pass" else figures[:3]
        out.append(
            RegradeCell(
                plan_nb.name, t.grade_id, t.points, score, status, _one_line(message), review,
                images,
            )
        )  # fmt: skip

    try:
        session.ensure()
        ns = _namespace(session, plan_nb)
    except Unavailable as err:
        for t in plan_nb.tests:
            add(t, 0.0, "unavailable", str(err), review=_one_line(err))
        return
    except _Broken as err:
        for t in plan_nb.tests:
            add(t, 0.0, "fail", f"not run: {err}")
        return
    limit = 1.5 * plan.cell_time_limit + 5.0
    watchdog = _Watchdog()
    try:
        for t in plan_nb.tests:
            figures.clear()
            if t.grade_id in plan.skip:
                add(t, 0.0, "skipped", f"not regraded: {plan.skip[t.grade_id]}")
                continue
            try:
                try:
                    watchdog.arm(limit)
                    with _collect_figures(figures):
                        _run_test(session, plan_nb, t, ns, grading)
                finally:
                    watchdog.disarm()
            except _CellTimeLimit:
                session.restart_after_interrupt()
                add(t, 0.0, "fail", f"the test did not finish within {limit:g} s on your results")
            except Unavailable as err:
                add(t, 0.0, "unavailable", str(err), review=_one_line(err))
            except ReferenceFailed as err:
                add(t, 0.0, "fail", str(err), review=str(err))
            except grading.GradingError as err:
                add(t, 0.0, "fail", str(err))
            except Exception as err:  # an assert, or an error in the test's own code on bad data
                add(t, 0.0, "fail", f"{type(err).__name__}: {err}")
            else:
                add(t, t.points, "pass")
    finally:
        watchdog.stop()


_FIGURES = __import__("threading").local()


@contextlib.contextmanager
def _collect_figures(into: list[str]):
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


def _run_test(session: _Session, plan_nb: NotebookPlan, t: TestCell, ns: dict, grading) -> None:
    code = compile(t.source, f"<test cell {t.grade_id}>", "exec")
    missing_instructor = []
    for name in sorted(_free_names(t.source) - set(ns)):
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
