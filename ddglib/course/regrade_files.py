"""The regrade worker's files: the worker program and a ``ddglib`` with the assignment's
functions emptied.

:func:`prepare_worker_files` writes them once per grading run: a copy of ``ddglib`` (without its
``course`` side) in which every blocked function's body raises ``ReferenceBlocked``, stand-ins for
other packages with blocked functions (libigl), and the worker program
(:mod:`ddglib.course._regrade_worker`). The sandbox lays them over the real ones
(:mod:`ddglib.course.regrade_session`).
"""

from __future__ import annotations

import ast
import compileall
import importlib.util
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from . import _regrade_worker as wire
from . import sandbox as sb
from .pysource import parse_python
from .regrade_plan import AssignmentPlan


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
        tree = parse_python(path.read_text(encoding="utf-8"))
        done = set()
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name in names:
                call = parse_python(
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
