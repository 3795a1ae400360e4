"""The kit as students and instructors meet it: JupyterLab in a real (headless) browser.

1. A lecture with 3D views runs top to bottom and every pyvista (trame) view shows a drawn scene,
   judged from the pixels of a screenshot of the view, not from the element being there.
2. An exercise as released fails its visible tests; with the solution typed into its solution
   cells it passes them; nbgrader's Validate button says so both times.
3. The instructor's formgrader opens from JupyterLab's Nbgrader menu and lists the assignments.

Screenshots of every step go to ``screenshots/<test name>/`` (or ``$DDG_SCREENSHOTS``). Other
notebooks can be chosen with ``DDG_BROWSER_LECTURE`` (a path such as
``lectures/02_parametric_surfaces.ipynb``) and ``DDG_BROWSER_EXERCISE`` (an assignment name).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest

from .labdriver import MIN_VIEW_DRAWN_FRACTION, MIN_VIEW_VARIANCE

DEFAULT_LECTURE = "lectures/04_discrete_surfaces.ipynb"
MARKERS = ("### BEGIN SOLUTION", "### END SOLUTION")


# ------------------------------------------------------------------------------------------------
# choosing the notebooks
# ------------------------------------------------------------------------------------------------
def lecture_path(kit: Path) -> str:
    name = os.environ.get("DDG_BROWSER_LECTURE", DEFAULT_LECTURE)
    if not (kit / name).is_file():
        pytest.fail(f"lecture {name} not found in the kit", pytrace=False)
    return name


def exercise_paths(kit: Path) -> tuple[str, str, str]:
    """(assignment, source notebook, released notebook), relative to the kit root."""
    sources = sorted((kit / "solutions").glob("*/*.ipynb"))
    wanted = os.environ.get("DDG_BROWSER_EXERCISE")
    if wanted:
        sources = [p for p in sources if p.parent.name == wanted]
    if not sources:
        pytest.fail(
            f"no source notebook solutions/{wanted or '<assignment>'}/*.ipynb in the kit",
            pytrace=False,
        )
    source = sources[0]
    assignment = source.parent.name
    released = kit / "exercises" / assignment / source.name
    if not released.is_file():
        pytest.fail(
            f"{released.relative_to(kit)} is missing: the released version of "
            f"{source.relative_to(kit)} (nbgrader generate_assignment {assignment})",
            pytrace=False,
        )
    return assignment, str(source.relative_to(kit)), str(released.relative_to(kit))


def _nbgrader(cell: dict) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def solution_edits(kit: Path, source: str, released: str) -> dict[int, str]:
    """Released-notebook cell index -> the instructor's solution for that cell, markers removed."""
    src = json.loads((kit / source).read_text(encoding="utf-8"))
    rel = json.loads((kit / released).read_text(encoding="utf-8"))
    by_id = {_nbgrader(c)["grade_id"]: c for c in src["cells"] if _nbgrader(c).get("grade_id")}
    edits = {}
    for i, cell in enumerate(rel["cells"]):
        md = _nbgrader(cell)
        if not md.get("solution"):
            continue
        text = "".join(by_id[md["grade_id"]]["source"])
        edits[i] = "\n".join(
            line for line in text.splitlines() if line.strip() not in MARKERS
        ).strip("\n")
    return edits


def cell_roles(kit: Path, released: str) -> dict[int, str]:
    """Released-notebook cell index -> "solution" or "test" for the cells nbgrader knows."""
    rel = json.loads((kit / released).read_text(encoding="utf-8"))
    roles = {}
    for i, cell in enumerate(rel["cells"]):
        md = _nbgrader(cell)
        if md.get("solution"):
            roles[i] = "solution"
        elif md.get("grade"):
            roles[i] = "test"
    return roles


def _errors(cells: list[dict]) -> list[dict]:
    return [c for c in cells if c["errors"]]


def _unrun(cells: list[dict]) -> list[int]:
    return [
        c["index"] for c in cells if c["type"] == "code" and not c["prompt"].strip("[]: ").isdigit()
    ]


# Known causes of a traceback in an output, and where to look.
HINTS = {
    "gitlab.kitware.com": (
        "trame-vtklocal tried to download VTK.wasm from gitlab.kitware.com when the trame server "
        "started (it does so whenever it is installed and its files are absent); without network "
        "the failure is printed into whichever cell runs when the task is garbage-collected. "
        "Keep the kit from loading it, e.g. sys.modules['trame.widgets.vtklocal'] = None in "
        "ddglib.viz.setup_notebook (the trame views do not use it)"
    ),
}


def _describe(cells: list[dict]) -> str:
    parts = []
    for c in cells:
        text = c["errors"][-1]
        hints = [hint for key, hint in HINTS.items() if key in text]
        parts.append(
            f"cell {c['index']} {c['prompt']}\n{text}" + "".join(f"\nhint: {h}" for h in hints)
        )
    return "\n".join(parts)


# ------------------------------------------------------------------------------------------------
# 1. a lecture's 3D views
# ------------------------------------------------------------------------------------------------
def test_lecture_3d_views_are_drawn(jl, kit, shots):
    path = lecture_path(kit)
    t0 = time.monotonic()
    jl.open(path)
    jl.shot("lecture_opened")
    seconds = jl.run_all()
    jl.shot("lecture_ran_to_the_end")

    cells = jl.cells()
    assert not _errors(cells), f"{path} raised in the browser:\n{_describe(_errors(cells))}"
    assert not _unrun(cells), f"{path}: cells {_unrun(cells)} did not run"

    n_views = jl.views().count()
    n_images = sum(c["images"] for c in cells)
    assert n_views > 0, (
        f"{path} showed no interactive (trame) 3D view, {n_images} static images: "
        "with PYVISTA_JUPYTER_BACKEND unset, students should get trame views"
    )
    results = [jl.check_view(i, f"lecture_3d_view_{i + 1}") for i in range(n_views)]
    jl.views().first.scroll_into_view_if_needed()
    jl.shot("lecture_first_3d_view_in_the_notebook")
    report = "\n".join(
        f"view {i + 1}: variance {r['variance']:.0f}, drawn {r['drawn_fraction']:.1%}, "
        f"{r['colours']} colours, {'/'.join(r['drawables']) or 'nothing'} shown, "
        f"{r['seconds']} s -> {r['path'].name}"
        for i, r in enumerate(results)
    )
    print(f"\n{path}: ran in {seconds:.1f} s, {n_views} 3D views\n{report}")
    blank = [i + 1 for i, r in enumerate(results) if not r["drawn"]]
    assert not blank, (
        f"{path}: 3D views {blank} look blank (need grey-level variance > {MIN_VIEW_VARIANCE} "
        f"and > {MIN_VIEW_DRAWN_FRACTION:.0%} drawn pixels below the toolbar):\n{report}\n"
        f"screenshots in {shots}"
    )
    print(f"lecture test took {time.monotonic() - t0:.1f} s; screenshots in {shots}")


# ------------------------------------------------------------------------------------------------
# 2. an exercise, before and after its solution, and nbgrader's Validate
# ------------------------------------------------------------------------------------------------
def test_exercise_fails_as_released_and_passes_when_solved(jl, kit, shots):
    assignment, source, released = exercise_paths(kit)
    roles = cell_roles(kit, released)
    edits = solution_edits(kit, source, released)
    assert edits, f"{released} has no solution cells"
    timings = {}

    # as released: the visible tests fail (the solution cells raise NotImplementedError)
    jl.open(released)
    jl.shot("exercise_opened")
    timings["run as released"] = jl.run_all()
    jl.shot("exercise_as_released_ran")
    failed = _errors(jl.cells())
    assert failed, f"{released} as released ran without an error: its visible tests do not test"
    first = failed[0]
    assert roles.get(first["index"]) in {"test", "solution"}, (
        f"{released}: the first error is in cell {first['index']}, neither a test nor a solution "
        f"cell:\n{_describe([first])}"
    )
    assert "NotImplementedError" in first["errors"][-1], _describe([first])
    first_error = first["index"]
    jl.page.locator(".jp-Notebook .jp-Cell").nth(first_error).scroll_into_view_if_needed()
    jl.shot("exercise_as_released_first_failing_test")

    verdict = jl.validate()
    timings["validate as released"] = verdict["seconds"]
    jl.shot("validate_as_released")
    jl.close_dialog()
    assert verdict["kind"] == "failed", f"Validate on the released notebook: {verdict}"

    # the instructor's solution typed into each solution cell
    t = time.monotonic()
    for index, text in edits.items():
        jl.set_cell_source(index, text)
    timings["typing the solutions"] = time.monotonic() - t
    jl.page.locator(".jp-Notebook .jp-Cell").nth(min(edits)).scroll_into_view_if_needed()
    jl.shot("exercise_solution_typed_in")

    timings["restart and run all"] = jl.run_all(restart=True)
    cells = jl.cells()
    jl.page.locator(".jp-Notebook .jp-Cell").nth(first_error).scroll_into_view_if_needed()
    jl.shot("exercise_solved_first_test_passes")
    failed = _errors(cells)
    assert not failed, f"{released} with the solution still fails:\n{_describe(failed)}"
    assert not _unrun(cells), f"{released} with the solution: cells {_unrun(cells)} did not run"
    tests = [i for i, r in roles.items() if r == "test"]
    assert tests, f"{released} has no test cells"

    verdict = jl.validate()
    timings["validate solved"] = verdict["seconds"]
    jl.shot("validate_solved")
    jl.close_dialog()
    assert verdict["kind"] == "success", f"Validate on the solved notebook: {verdict}"
    assert "passes all the tests" in verdict["text"]
    print(
        f"\n{released}: {len(edits)} solution cells, {len(tests)} test cells; "
        + ", ".join(f"{k} {v:.1f} s" for k, v in timings.items())
        + f"; screenshots in {shots}"
    )


# ------------------------------------------------------------------------------------------------
# 3. the instructor's formgrader
# ------------------------------------------------------------------------------------------------
def test_formgrader_lists_the_assignments(jl, kit, shots):
    assignments = sorted({p.parent.name for p in (kit / "solutions").glob("*/*.ipynb")})
    assert assignments, "no assignment in solutions/"
    jl.open_lab()
    jl.menu("Nbgrader", "nbgrader:open-formgrader")
    panel = jl.page.locator("iframe[src*='formgrader']")
    panel.wait_for()
    frame = jl.page.frame_locator("iframe[src*='formgrader']")
    frame.get_by_text("Manage Assignments").first.wait_for()
    names = frame.locator("table td.name")
    for name in assignments:
        names.get_by_text(name, exact=True).first.wait_for(timeout=30_000)
    jl.shot("formgrader_manage_assignments")
    listed = [t.strip() for t in names.all_inner_texts()]
    print(f"\nformgrader lists {listed} (solutions/ has {assignments}); screenshots in {shots}")
    assert set(assignments) <= set(listed)
