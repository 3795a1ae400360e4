"""Reading the course's notebooks: graded cells, secret text, filled-in submissions, mistakes.

*Secret text* is what students must never see: the inside of every ``### BEGIN SOLUTION`` region,
every ``### BEGIN HIDDEN TESTS`` region, and the model answer of every written (manually graded)
cell. :func:`secret_lines` lists its lines; a release or a feedback file that contains one of them
leaks.

A *mistake* (see ``tests/submissions/<assignment>.toml``) turns the model solution into a typical
wrong submission by patching solution cells by ``grade_id``; :func:`filled_submission` and
:func:`apply_mistake` build it.
"""

from __future__ import annotations

import ast
import copy
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from .preprocessors import BEGIN_HIDDEN, END_HIDDEN
from .pysource import parse_python

__all__ = [
    "BEGIN_SOLUTION",
    "END_SOLUTION",
    "read",
    "write",
    "visible_text",
    "nbgrader_meta",
    "graded_cells",
    "secret_lines",
    "strip_solution_markers",
    "filled_submission",
    "Mistake",
    "load_mistakes",
    "apply_mistake",
    "lint_solution",
]

BEGIN_SOLUTION = "### BEGIN SOLUTION"
END_SOLUTION = "### END SOLUTION"

# A secret line shorter than this (after stripping) is too common to be evidence of a leak
# (``return L``, ``else:``, ``)``).
MIN_SECRET_CHARS = 16


def visible_text(path: Path) -> str:
    """The text a reader of the file sees: a notebook's strings (sources, outputs, metadata), an
    HTML page without its tags, or the file itself."""
    import html
    import json
    import re

    raw = Path(path).read_text(encoding="utf-8", errors="replace")
    if path.suffix == ".ipynb":
        try:
            data = json.loads(raw)
        except ValueError:
            return raw
        strings: list[str] = []

        def walk(x):
            if isinstance(x, str):
                strings.append(x)
            elif isinstance(x, list):
                if x and all(isinstance(i, str) for i in x):
                    strings.append("".join(x))
                else:
                    for i in x:
                        walk(i)
            elif isinstance(x, dict):
                for v in x.values():
                    walk(v)

        walk(data)
        return "\n".join(strings)
    if path.suffix in (".html", ".htm"):
        no_tags = re.sub(r"<(script|style)\b.*?</\1>", "", raw, flags=re.S | re.I)
        return html.unescape(re.sub(r"<[^>]+>", "", no_tags))
    return raw


def read(path: Path):
    return nbformat.read(str(path), as_version=4)


def write(nb, path: Path) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))


def _source(cell) -> str:
    s = cell.get("source", "")
    return s if isinstance(s, str) else "".join(s)


def nbgrader_meta(cell) -> dict:
    return dict(cell.get("metadata", {}).get("nbgrader", {}) or {})


def graded_cells(nb) -> list:
    """Cells with nbgrader metadata and a grade_id, in notebook order."""
    return [c for c in nb.cells if nbgrader_meta(c).get("grade_id")]


def _regions(source: str, begin: str, end: str) -> list[list[str]]:
    out, cur = [], None
    for line in source.split("\n"):
        if begin in line:
            cur = []
            continue
        if end in line and cur is not None:
            out.append(cur)
            cur = None
            continue
        if cur is not None:
            cur.append(line)
    if cur is not None:
        out.append(cur)
    return out


def _outside_regions(source: str) -> str:
    """A cell source without its solution and hidden-test regions (what the release shows)."""
    out, inside = [], False
    for line in source.split("\n"):
        if BEGIN_SOLUTION in line or BEGIN_HIDDEN in line:
            inside = True
        elif END_SOLUTION in line or END_HIDDEN in line:
            inside = False
        elif not inside:
            out.append(line)
    return "\n".join(out)


def secret_lines(nb, min_chars: int = MIN_SECRET_CHARS) -> dict[str, set[str]]:
    """Lines students must not see, by kind: ``solution``, ``hidden test``, ``model answer``.

    A line that also occurs in a non-secret part of the notebook (shown to students on purpose,
    possibly inside a longer line) is left out, as are lines shorter than ``min_chars``.
    """
    secret: dict[str, set[str]] = {"solution": set(), "hidden test": set(), "model answer": set()}
    public: set[str] = set()
    for cell in nb.cells:
        meta = nbgrader_meta(cell)
        src = _source(cell)
        if meta.get("solution") and cell.cell_type == "markdown" and BEGIN_SOLUTION not in src:
            secret["model answer"].update(src.split("\n"))
            continue
        sol = [ln for r in _regions(src, BEGIN_SOLUTION, END_SOLUTION) for ln in r]
        hid = [ln for r in _regions(src, BEGIN_HIDDEN, END_HIDDEN) for ln in r]
        secret["solution"].update(sol)
        secret["hidden test"].update(hid)
        public.update(_outside_regions(src).split("\n"))
    public_text = "\n".join(ln.strip() for ln in public)
    return {
        kind: {
            s for s in (ln.strip() for ln in lines) if len(s) >= min_chars and s not in public_text
        }
        for kind, lines in secret.items()
    }


def strip_solution_markers(source: str) -> str:
    """A solution cell as a student would have typed it: the marker lines gone."""
    lines = [ln for ln in source.split("\n") if BEGIN_SOLUTION not in ln and END_SOLUTION not in ln]
    return "\n".join(lines)


def filled_submission(release_nb, solution_nb):
    """The released notebook with every solution cell filled in from the model solution.

    This is what a student who solved everything hands in: hidden tests absent, test cells as
    released, the solution code without the nbgrader markers.
    """
    sol = {nbgrader_meta(c)["grade_id"]: c for c in graded_cells(solution_nb)}
    nb = copy.deepcopy(release_nb)
    for cell in graded_cells(nb):
        meta = nbgrader_meta(cell)
        if meta.get("solution"):
            src = _source(sol[meta["grade_id"]])
            cell.source = strip_solution_markers(src)
    return nb


@dataclass
class Mistake:
    """A typical wrong submission: patches to solution cells, and the tests that must catch it."""

    name: str
    description: str
    lose: list[str]
    notebook: str | None = None
    patches: list[dict] = field(default_factory=list)
    replace: dict[str, str] = field(default_factory=dict)
    # test cells whose failure must show the error on the mesh in the feedback
    error_image: list[str] = field(default_factory=list)


def load_mistakes(path: Path) -> list[Mistake]:
    """Read ``tests/submissions/<assignment>.toml``: a list of ``[[mistake]]`` tables."""
    data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    default_nb = data.get("notebook")
    out = []
    for m in data.get("mistake", []):
        out.append(
            Mistake(
                name=m["name"],
                description=m.get("description", ""),
                lose=list(m.get("lose", [])),
                notebook=m.get("notebook", default_nb),
                patches=list(m.get("patch", [])),
                replace=dict(m.get("replace", {})),
                error_image=list(m.get("error_image", [])),
            )
        )
    return out


class MistakeError(ValueError):
    """A mistake's patch no longer applies to the solution (the solution changed)."""


def apply_mistake(nb, mistake: Mistake):
    """Return a copy of the (filled-in) submission ``nb`` with the mistake's patches applied."""
    nb = copy.deepcopy(nb)
    cells = {nbgrader_meta(c).get("grade_id"): c for c in graded_cells(nb)}
    for cid, new in mistake.replace.items():
        if cid not in cells:
            raise MistakeError(f"mistake {mistake.name}: no cell with grade_id {cid!r}")
        cells[cid].source = new.strip("\n")
    for p in mistake.patches:
        cid, old, new = p["cell"], p["old"], p["new"]
        if cid not in cells:
            raise MistakeError(f"mistake {mistake.name}: no cell with grade_id {cid!r}")
        src = _source(cells[cid])
        count = src.count(old)
        if count != 1:
            raise MistakeError(
                f"mistake {mistake.name}: the text to replace in cell {cid!r} occurs {count} times "
                f"(it must occur exactly once): {old!r}"
            )
        cells[cid].source = src.replace(old, new)
    return nb


# ---------------------------------------------------------------------------------------------
# structure of a solution notebook
# ---------------------------------------------------------------------------------------------


def _function_defs(source: str) -> list[ast.FunctionDef]:
    try:
        tree = parse_python(source)
    except SyntaxError:
        return []
    return [n for n in tree.body if isinstance(n, ast.FunctionDef)]


_NO_DEFAULT = "<no default>"


def _literal(node) -> str:
    try:
        return repr(ast.literal_eval(node))
    except ValueError:
        return ast.unparse(node)


def _signature_text(fn: ast.FunctionDef) -> list[tuple[str, str, str]]:
    """``(name, kind, default)`` of each parameter of a function definition."""
    a = fn.args
    out = []
    pos = a.posonlyargs + a.args
    defaults = [_NO_DEFAULT] * (len(pos) - len(a.defaults)) + [_literal(d) for d in a.defaults]
    for arg, d in zip(pos, defaults, strict=True):
        out.append((arg.arg, "positional", d))
    if a.vararg:
        out.append((a.vararg.arg, "*args", _NO_DEFAULT))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults, strict=True):
        out.append((arg.arg, "keyword-only", _NO_DEFAULT if d is None else _literal(d)))
    if a.kwarg:
        out.append((a.kwarg.arg, "**kwargs", _NO_DEFAULT))
    return out


def _library_signature(name: str):
    """``(name, kind, default)`` of each parameter of ``ddglib.<name>``, or None."""
    import inspect

    import ddglib

    fn = getattr(ddglib, name, None)
    if fn is None or not callable(fn):
        return None
    out = []
    for p in inspect.signature(fn).parameters.values():
        kind = {
            p.POSITIONAL_ONLY: "positional",
            p.POSITIONAL_OR_KEYWORD: "positional",
            p.VAR_POSITIONAL: "*args",
            p.KEYWORD_ONLY: "keyword-only",
            p.VAR_KEYWORD: "**kwargs",
        }[p.kind]
        out.append((p.name, kind, _NO_DEFAULT if p.default is p.empty else repr(p.default)))
    return out


def _describe_signature(sig) -> str:
    parts = []
    star = False
    for name, kind, default in sig:
        if kind == "keyword-only" and not star:
            parts.append("*")
            star = True
        if kind == "*args":
            parts.append("*" + name)
            star = True
            continue
        if kind == "**kwargs":
            parts.append("**" + name)
            continue
        parts.append(name if default == _NO_DEFAULT else f"{name}={default}")
    return "(" + ", ".join(parts) + ")"


def lint_solution(nb, name: str) -> list[str]:
    """Problems with a solution notebook's structure, as sentences (empty when it is fine).

    Checks: unique grade ids; test cells locked, with points, using ``ddglib.course.grading``; every
    solution region closed; every function a solution cell defines exists in ddglib with the same
    parameters; outputs stripped; the total announced in the first cell ("**Points: N in all**")
    equals the sum of the cells' points; at least one written answer.
    """
    problems = []
    ids = [nbgrader_meta(c)["grade_id"] for c in graded_cells(nb)]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        problems.append(f"{name}: grade_id used more than once: {', '.join(dup)}")
    total = 0.0
    n_written = 0
    n_tests = 0
    for cell in nb.cells:
        meta = nbgrader_meta(cell)
        src = _source(cell)
        if cell.cell_type == "code" and (
            cell.get("outputs") or cell.get("execution_count") is not None
        ):
            problems.append(f"{name}: a code cell has outputs or an execution count (strip it)")
        if src.count(BEGIN_SOLUTION) != src.count(END_SOLUTION):
            problems.append(
                f"{name}: cell {meta.get('grade_id', '?')} has an unclosed solution region"
            )
        if src.count(BEGIN_HIDDEN) != src.count(END_HIDDEN):
            problems.append(
                f"{name}: cell {meta.get('grade_id', '?')} has an unclosed hidden-test region"
            )
        if not meta:
            if BEGIN_SOLUTION in src or BEGIN_HIDDEN in src:
                problems.append(
                    f"{name}: a cell without nbgrader metadata holds solution or hidden-test "
                    "markers"
                )
            continue
        gid = meta.get("grade_id", "?")
        if meta.get("grade"):
            total += float(meta.get("points", 0))
            if float(meta.get("points", 0)) <= 0:
                problems.append(f"{name}: graded cell {gid} has no points")
        if meta.get("grade") and not meta.get("solution") and cell.cell_type == "code":
            n_tests += 1
            if not meta.get("locked"):
                problems.append(f"{name}: test cell {gid} is not locked")
            if "grading" not in src:
                problems.append(f"{name}: test cell {gid} does not use ddglib.course.grading")
        if meta.get("grade") and meta.get("solution") and cell.cell_type == "markdown":
            n_written += 1
        if meta.get("solution") and cell.cell_type == "code":
            if BEGIN_SOLUTION not in src:
                problems.append(f"{name}: solution cell {gid} has no '{BEGIN_SOLUTION}' region")
            for fn in (f for f in _function_defs(src) if not f.name.startswith("_")):
                lib = _library_signature(fn.name)
                if lib is None:
                    problems.append(
                        f"{name}: solution cell {gid} defines {fn.name}, which ddglib does not have"
                    )
                elif lib != _signature_text(fn):
                    problems.append(
                        f"{name}: {fn.name}{_describe_signature(_signature_text(fn))} in the "
                        "notebook "
                        f"differs from ddglib.{fn.name}{_describe_signature(lib)}"
                    )
    if n_tests == 0:
        problems.append(f"{name}: no autograded test cells")
    if n_written == 0:
        problems.append(f"{name}: no manually graded written answer")
    first = _source(nb.cells[0]) if nb.cells else ""
    import re

    m = re.search(r"\*\*Points:\s*(\d+(?:\.\d+)?) in all\*\*", first)
    if not m:
        problems.append(
            f"{name}: the first cell should announce the total as '**Points: N in all**'"
        )
    elif abs(float(m.group(1)) - total) > 1e-9:
        problems.append(
            f"{name}: the first cell announces {m.group(1)} points, but the cells add up to "
            f"{total:g}"
        )
    return problems
