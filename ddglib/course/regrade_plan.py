"""The regrade's plan: what to run and what to check, read from the source notebooks.

:func:`load_plan` reads ``solutions/<assignment>`` (the notebooks with their hidden tests, and the
optional ``regrade.toml``): each notebook's solution cells and the functions they define, its test
cells (as written and as released), the import lines of the instructor's other cells, and the
functions the worker must not have. :func:`student_cells` then picks, from one submission, the
code the worker runs. Nothing here runs student code.
"""

from __future__ import annotations

import ast
import builtins
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from . import notebooks as nbs
from .preprocessors import strip_hidden_tests
from .pysource import parse_python

#: Optional per-assignment settings, next to the solution notebook (not released).
SPEC_NAME = "regrade.toml"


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
        tree = parse_python(_python_only(source))
    except SyntaxError:
        return ""
    keep = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
    return "\n".join(ast.unparse(n) for n in keep)


def _python_only(source: str) -> str:
    return "\n".join("" if ln.lstrip().startswith(("%", "!")) else ln for ln in source.split("\n"))


def _assigned_names(source: str) -> set[str]:
    try:
        tree = parse_python(_python_only(source))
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
        tree = parse_python(source)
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
    and ``call_time_limit`` (seconds per call, default
    ``ddglib.course.grading.DEFAULT_TIME_LIMIT``).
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


def free_names(source: str) -> set[str]:
    try:
        tree = parse_python(source)
    except SyntaxError:
        return set()
    loaded = {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)
    }
    return loaded - _assigned_names(source) - set(dir(builtins))
