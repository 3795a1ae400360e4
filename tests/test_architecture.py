"""The two rooms of docs/architecture.md: the math (``ddglib`` outside ``ddglib/course``) never
imports the course side, nor anything heavier than numpy and scipy at import time."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "ddglib"
COURSE = PACKAGE / "course"
# what the math may not import anywhere (the course machinery and its packages)
NEVER = ("ddglib.course", "nbgrader", "jupyter_client", "traitlets", "nbformat", "nbclient")
# what it may import inside functions only (drawing, progress bars, symbolic algebra)
NOT_AT_IMPORT = ("pyvista", "matplotlib", "vtk", "tqdm", "sympy", "igl", "skimage")


def math_modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if COURSE not in p.parents)


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported_names(path: Path) -> list[tuple[int, str]]:
    """Absolute names of every import in a module, relative ones resolved."""
    package = module_name(path).split(".")
    if path.name != "__init__.py":
        package = package[:-1]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            mod = ".".join([*base, *([node.module] if node.module else [])])
            out.append((node.lineno, mod))
            out += [(node.lineno, f"{mod}.{a.name}") for a in node.names]
    return out


def test_the_math_never_imports_the_course_side():
    found = [
        f"{p.relative_to(ROOT)}:{line} imports {name}"
        for p in math_modules()
        for line, name in imported_names(p)
        if any(name == n or name.startswith(n + ".") for n in NEVER)
    ]
    assert not found, "\n".join(found)


def test_no_private_names_imported_across_modules():
    """Shared helpers live in named internal modules (``ddglib._fused``, ``ddglib._halfedges``),
    imported as modules; no module reaches into another's private names."""
    found = []
    for p in math_modules():
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[-1] != "":
                for a in node.names:
                    if a.name.startswith("_") and not a.name.startswith("__"):
                        found.append(f"{p.relative_to(ROOT)}:{node.lineno} imports {a.name}")
    assert not found, "\n".join(found)


def test_importing_the_math_loads_numpy_and_scipy_only():
    names = [module_name(p) for p in math_modules()]
    code = (
        "import importlib, json, sys\n"
        f"for name in {names!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    loaded = json.loads(out.stdout)
    heavy = sorted(m for m in loaded if m.split(".")[0] in NOT_AT_IMPORT or m.startswith(NEVER))
    assert not heavy, f"importing the math loaded {heavy}"


def test_the_test_cell_helpers_load_no_course_machinery():
    """The student's kernel imports ddglib.course.grading: it must not pull in nbgrader, Jupyter's
    clients or the instructor's modules (a notebook opened anywhere needs only numpy and scipy)."""
    code = (
        "import json, sys\n"
        "from ddglib.course import diagnoses, figures, grading\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    loaded = json.loads(out.stdout)
    allowed = {f"ddglib.course{m}" for m in ("", ".grading", ".diagnoses", ".figures")}
    heavy = sorted(
        m
        for m in loaded
        if m.split(".")[0] in (*NOT_AT_IMPORT, "nbgrader", "jupyter_client", "traitlets")
        or (m.startswith("ddglib.course") and m not in allowed)
    )
    assert not heavy, f"importing the test-cell helpers loaded {heavy}"


def test_the_course_side_parses_python_through_one_lock():
    """CPython 3.11 shares the ``ast`` module's recursion counter between threads (the regrade
    runs in a thread beside nbgrader): every parse of the course side goes through
    ``pysource.parse_python``."""
    found = []
    for p in sorted(COURSE.rglob("*.py")):
        if p == COURSE / "pysource.py":
            continue
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            f = node.func if isinstance(node, ast.Call) else None
            if isinstance(f, ast.Attribute) and f.attr == "parse" and ast.unparse(f) == "ast.parse":
                found.append(f"{p.relative_to(ROOT)}:{node.lineno} calls ast.parse")
    assert not found, "\n".join(found)
