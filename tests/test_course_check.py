"""The proofs of ``ddg-course check``, run by the test command (see ddglib/course/check.py).

For every assignment: the solution notebooks are well formed; ``exercises/`` is exactly what
``ddg-course release`` generates; no solution code, hidden test or model answer is in the release;
the solution scores full automatic points; the unchanged release scores zero without the grader
failing; each typical wrong submission of ``tests/submissions/<assignment>.toml`` scores strictly
between zero and full, losing points exactly on the tests aimed at it; and no feedback page
shows hidden test code. All submissions of an assignment are graded in one nbgrader run.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ddglib.course import notebooks as nbs
from ddglib.course.check import _scan_for_secrets, run_checks
from ddglib.course.layout import Course
from ddglib.course.release import release_differences

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course(ROOT)
ASSIGNMENTS = COURSE.assignments()
PROOFS = ["structure", "release", "no-leak", "solution", "release-zero", "mistakes", "feedback"]


@pytest.fixture(scope="module")
def proofs():
    results = run_checks(COURSE, workers=2, log=lambda line: None)
    by_key = {}
    for r in results:
        by_key[(r.assignment, r.name.split(" ")[0])] = r
    return by_key


def test_every_chapter_has_an_assignment():
    assert ASSIGNMENTS, "no assignments in solutions/"
    for a in ASSIGNMENTS:
        assert (COURSE.mistakes_dir / f"{a}.toml").is_file(), f"no wrong submissions for {a}"


@pytest.mark.parametrize("proof", PROOFS)
@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_proof(proofs, assignment, proof):
    if (assignment, "check") in proofs:
        pytest.fail(str(proofs[(assignment, "check")]))
    result = proofs[(assignment, proof)]
    assert result.ok, str(result)


def test_drift_and_leaks_are_detected(tmp_path):
    """The release proofs fail on a tampered release (so their passing above means something)."""
    a = ASSIGNMENTS[0]
    committed = COURSE.release / a
    copy = tmp_path / a
    shutil.copytree(committed, copy)
    assert release_differences(committed, copy) == []
    nb_path = sorted(copy.glob("*.ipynb"))[0]
    nb = nbs.read(nb_path)
    src = nbs.read(COURSE.source_notebooks(a)[0])
    secrets = nbs.secret_lines(src)
    hidden = sorted(secrets["hidden test"])[0]
    nb.cells[-1].source += "\n" + hidden
    nbs.write(nb, nb_path)
    (copy / "stray.txt").write_text("x")
    diffs = release_differences(committed, copy)
    assert any("differs" in d for d in diffs) and any("stray.txt" in d for d in diffs)
    found = _scan_for_secrets(copy, secrets)
    assert any("hidden test" in f for f in found), found


# ---------------------------------------------------------------------------------------------
# validate means what grading means: one declaration of the off-limits functions, both sides
# ---------------------------------------------------------------------------------------------


def test_off_limits_problems_catch_a_declaration_out_of_step(tmp_path):
    from ddglib.course.check import off_limits_problems

    a = "06_gauss_bonnet"
    src = tmp_path / a
    shutil.copytree(COURSE.source / a, src)
    assert off_limits_problems(src, a) == []
    path = next(src.glob("*.ipynb"))
    nb = nbs.read(path)
    setup = next(c for c in nb.cells if "G.off_limits(" in c.source)
    setup.source = setup.source.replace('"genus", ', "").replace(
        '"gauss_bonnet_residual"', '"gauss_bonnet_residual", "no_such_function"'
    )
    setup.metadata["nbgrader"]["locked"] = False
    nbs.write(nb, path)
    problems = " | ".join(off_limits_problems(src, a))
    assert "the regrade blocks ddglib.genus, but the notebook does not declare it" in problems
    assert (
        "ddglib.no_such_function is declared off limits, but ddglib has no such function"
        in problems
    )
    assert "is not locked" in problems
    setup.source = "import numpy as np"
    nbs.write(nb, path)
    assert "no locked cell declares the off-limits functions" in " ".join(
        off_limits_problems(src, a)
    )


def test_validate_refuses_what_the_regrade_refuses_with_the_same_message(tmp_path, capfd):
    """A genus built on ddglib.boundary_loops: validate and the integrity regrade say the same."""
    from ddglib.course import regrade as rg
    from ddglib.course import sandbox as sb
    from ddglib.course.cli import main

    a, name = "06_gauss_bonnet", "gauss_bonnet"
    source = nbs.read(COURSE.source / a / f"{name}.ipynb")
    released = nbs.read(COURSE.release / a / f"{name}.ipynb")
    mistake = next(
        m
        for m in nbs.load_mistakes(COURSE.mistakes_dir / f"{a}.toml")
        if m.name == "genus-uses-library-loops"
    )
    nb = nbs.apply_mistake(nbs.filled_submission(released, source), mistake)
    unanswered = next(
        c for c in nb.cells if nbs.nbgrader_meta(c).get("grade_id") == "written_boundary"
    )
    unanswered.source = next(
        c.source
        for c in released.cells
        if nbs.nbgrader_meta(c).get("grade_id") == "written_boundary"
    )
    path = tmp_path / "student" / f"{name}.ipynb"
    nbs.write(nb, path)

    capfd.readouterr()
    assert main(["validate", str(path)]) == 1
    out, err = capfd.readouterr()
    assert "not ready to hand in: 1 test cell(s) fail, 1 written answer(s) not answered yet" in out
    assert "test failed: test_genus (2 points)" in out
    assert "no answer yet: written_boundary (2 points, graded by hand)" in out
    assert "<span" not in out and "IPKernelApp" not in out + err  # plain text, no kernel noise

    from ddglib.course.nbgrader_glue import validate_notebook

    failed = [p for p in validate_notebook(path) if p.kind == "test failed"]
    assert [p.cell for p in failed] == ["test_genus"]
    plan = rg.load_plan(COURSE.source / a, a)
    files = rg.prepare_worker_files(plan, tmp_path / "files")
    result = rg.regrade(
        plan,
        files,
        {name: path},
        tmp_path / "regrade",
        use_bwrap=sb.availability().sandboxed,
        exclude=[ROOT],
    )
    lost = {c.grade_id: c.message for c in result.cells if c.status != "pass"}
    assert list(lost) == ["test_genus"]
    assert " ".join(failed[0].message.split()) == "GradingError: " + lost["test_genus"]
    assert (
        "calls ddglib.boundary_loops" in lost["test_genus"] and "off limits" in lost["test_genus"]
    )


def _mistakes_that_say():
    import tomllib

    for a in ASSIGNMENTS:
        data = tomllib.loads((COURSE.mistakes_dir / f"{a}.toml").read_text(encoding="utf-8"))
        for m in data.get("mistake", []):
            for cell, words in m.get("says", {}).items():
                yield pytest.param(a, m["name"], cell, words, id=f"{a}-{m['name']}")


@pytest.mark.parametrize("assignment, mistake, cell, words", list(_mistakes_that_say()))
def test_typical_mistakes_are_named(assignment, mistake, cell, words, capsys, monkeypatch):
    """The message a typical wrong submission gets (hidden tests included) names its mistake."""
    from ddglib.course import grading

    monkeypatch.setattr(grading, "_OFF_LIMITS", ())  # the notebook's declaration ends with the test

    path = COURSE.source_notebooks(assignment)[0]
    source = nbs.read(path)
    m = next(
        x
        for x in nbs.load_mistakes(COURSE.mistakes_dir / f"{assignment}.toml")
        if x.name == mistake
    )
    for c in source.cells:
        if c.cell_type == "code" and nbs.nbgrader_meta(c).get("solution"):
            c.source = nbs.strip_solution_markers(c.source)
    nb = nbs.apply_mistake(source, m)
    ns = {"__name__": "__main__"}
    grading._HUNG.clear()
    message = None
    for c in nb.cells:
        meta = nbs.nbgrader_meta(c)
        if (
            c.cell_type != "code"
            or not meta
            or (meta.get("grade") and meta.get("grade_id") != cell)
        ):
            continue  # the setup, the solution cells, and the one test cell under study
        try:
            exec(compile(c.source, f"<{meta['grade_id']}>", "exec"), ns)
        except grading.GradingError as err:
            message = str(err)
    capsys.readouterr()
    assert message is not None, f"{mistake}: {cell} did not fail"
    assert words in message, f"{mistake}: {cell} says {message!r}"


def test_assignments_are_checked_in_processes_of_their_own(monkeypatch):
    """Threads would share CPython's ``ast`` state: two checks parsing notebooks at once made
    ``ast.parse`` fail with "AST constructor recursion depth mismatch". Each assignment is
    checked in a process of its own, and the results come back in the order asked for."""
    import os

    from ddglib.course import check

    def where(course, assignment, workdir):
        return [check.CheckResult(assignment, "pid", True, [str(os.getpid())])]

    monkeypatch.setattr(check, "check_assignment", where)
    names = ASSIGNMENTS[:3]
    results = run_checks(COURSE, names, workers=2, log=lambda line: None)
    assert [r.assignment for r in results] == names
    pids = {r.details[0] for r in results}
    assert str(os.getpid()) not in pids
