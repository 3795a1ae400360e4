"""``ddg-course grade`` on a class of ten: correct, wrong, raising, looping and broken submissions.

The ten submissions of exercise 3 are built from the model solution (as a student would hand it
in), from the typical mistakes of ``tests/submissions/03_discrete_curves.toml``, and by hand; they
are zipped and graded by the command line, two students at a time, with a short cell timeout so
that the submission that loops forever is cut quickly.
"""

from __future__ import annotations

import copy
import csv
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from ddglib.course import notebooks as nbs
from ddglib.course.layout import Course

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course(ROOT)
ASSIGNMENT = "03_discrete_curves"
NOTEBOOK = "discrete_curves"
AUTO_MAX, MANUAL_MAX = 16.0, 4.0


def _command() -> list[str]:
    exe = shutil.which("ddg-course")
    return [exe] if exe else [sys.executable, "-m", "ddglib.course.cli"]


def _run(*args, cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*_command(), *args], cwd=cwd, capture_output=True, text=True, timeout=900
    )


def _set_cell(nb, grade_id: str, source: str):
    for cell in nb.cells:
        if nbs.nbgrader_meta(cell).get("grade_id") == grade_id:
            cell.source = source
            return nb
    raise KeyError(grade_id)


def _build_class(folder: Path) -> None:
    """Ten student folders, in the layouts students actually hand in."""
    release = nbs.read(COURSE.release / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    solution = nbs.read(COURSE.source / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    filled = nbs.filled_submission(release, solution)
    mistakes = {m.name: m for m in nbs.load_mistakes(COURSE.mistakes_dir / f"{ASSIGNMENT}.toml")}

    def put(sid, nb, name=f"{NOTEBOOK}.ipynb", sub=""):
        nbs.write(nb, folder / sid / sub / name)

    put("alice", filled)
    put("bob", filled, sub=ASSIGNMENT)  # nbgrader's own layout: <student>/<assignment>/<notebook>
    put("carol", filled, name=f"{NOTEBOOK} (1).ipynb")  # renamed by a browser download
    put("dave", nbs.apply_mistake(filled, mistakes["kappa-B-where-A-asked"]))
    put("erin", nbs.apply_mistake(filled, mistakes["unsigned-turning-angle"]))
    put("frank", nbs.apply_mistake(filled, mistakes["flow-moves-outward"]))
    raising = _set_cell(
        copy.deepcopy(filled),
        "discrete_curvature",
        'def discrete_curvature(P, kind, closed=True):\n    """unfinished"""\n'
        "    scale = 1 / 0\n    return scale",
    )
    put("grace", raising)
    looping = copy.deepcopy(filled)
    src = [
        c.source
        for c in looping.cells
        if nbs.nbgrader_meta(c).get("grade_id") == "curve_shortening_flow"
    ][0]
    _set_cell(looping, "curve_shortening_flow", "while True:  # never ends\n    pass\n\n" + src)
    put("heidi", looping)
    put("ivan", release)  # handed in unchanged
    (folder / "judy").mkdir()
    (folder / "judy" / f"{NOTEBOOK}.ipynb").write_text('{"cells": [ this is not json')


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    base = tmp_path_factory.mktemp("class")
    subs = base / "submissions"
    _build_class(subs)
    zpath = base / "submissions.zip"
    with zipfile.ZipFile(zpath, "w") as zf:
        for p in sorted(subs.rglob("*")):
            zf.write(p, Path("submissions") / p.relative_to(subs))  # with an enclosing folder
    out = base / "out"
    proc = _run(
        "grade",
        ASSIGNMENT,
        str(zpath),
        "--out",
        str(out),
        "--timeout",
        "25",
        "--jobs",
        "2",
        "--no-progress",
    )
    rows = {}
    if (out / "grades.csv").exists():
        with (out / "grades.csv").open(newline="") as fh:
            rows = {r["student_id"]: r for r in csv.DictReader(fh)}
    return proc, out, rows


def test_grade_exits_zero_and_writes_every_student(graded):
    proc, out, rows = graded
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert sorted(rows) == [
        "alice",
        "bob",
        "carol",
        "dave",
        "erin",
        "frank",
        "grace",
        "heidi",
        "ivan",
        "judy",
    ]
    header = next(csv.reader((out / "grades.csv").open()))
    for col in ("student_id", "assignment", "score", "max_score", "status"):
        assert col in header
    for r in rows.values():
        assert r["assignment"] == ASSIGNMENT
        assert float(r["max_score"]) == AUTO_MAX + MANUAL_MAX


def test_correct_submissions_get_full_automatic_points(graded):
    _, _, rows = graded
    for sid in ("alice", "bob", "carol"):
        assert rows[sid]["status"] == "graded", rows[sid]
        assert float(rows[sid]["auto_score"]) == AUTO_MAX, rows[sid]
        assert rows[sid]["needs_manual_grading"] == "yes"
    assert "renamed" in rows["carol"]["message"]


def test_wrong_raising_and_looping_submissions_score_in_between(graded):
    _, _, rows = graded
    for sid in ("dave", "erin", "frank", "grace", "heidi"):
        assert rows[sid]["status"] == "graded", rows[sid]
        assert 0 < float(rows[sid]["auto_score"]) < AUTO_MAX, rows[sid]
    assert float(rows["dave"]["auto_score"]) == AUTO_MAX - 2  # only test_discrete_curvature lost
    assert float(rows["heidi"]["auto_score"]) == AUTO_MAX - 6  # the two flow tests lost


def test_unchanged_and_broken_submissions(graded):
    _, _, rows = graded
    assert rows["ivan"]["status"] == "graded" and float(rows["ivan"]["score"]) == 0
    assert rows["judy"]["status"] == "invalid" and float(rows["judy"]["score"]) == 0
    assert "could not be read as a notebook" in rows["judy"]["message"]


def test_feedback_for_every_student_without_hidden_tests(graded):
    _, out, rows = graded
    hidden = nbs.secret_lines(nbs.read(COURSE.source / ASSIGNMENT / f"{NOTEBOOK}.ipynb"))[
        "hidden test"
    ]
    for sid in rows:
        page = out / "feedback" / sid / ASSIGNMENT / f"{NOTEBOOK}.html"
        assert page.is_file(), f"no feedback for {sid}"
        text = nbs.visible_text(page)
        leaked = [s for s in hidden if s in text]
        assert not leaked, f"{sid}'s feedback shows hidden test code: {leaked[:2]}"
        assert "BEGIN HIDDEN TESTS" not in text
    grace = nbs.visible_text(out / "feedback" / "grace" / ASSIGNMENT / f"{NOTEBOOK}.html")
    assert "discrete_curvature on the unit square raised ZeroDivisionError" in grace
    heidi = nbs.visible_text(out / "feedback" / "heidi" / ASSIGNMENT / f"{NOTEBOOK}.html")
    assert "did not finish within" in heidi  # the regrade's own message, not the kernel's
    frank = nbs.visible_text(out / "feedback" / "frank" / ASSIGNMENT / f"{NOTEBOOK}.html")
    assert "the length should decrease at every step" in frank


def test_class_gradebook_and_per_test_scores(graded):
    from ddglib.course.nbgrader_glue import read_scores

    _, out, rows = graded
    scores = read_scores(out / "gradebook.db", ASSIGNMENT)
    assert sorted(scores) == sorted(s for s, r in rows.items() if r["status"] == "graded")
    dave = {c.grade_id: c.score for c in scores["dave"]}
    assert dave["test_discrete_curvature"] == 0 and dave["test_turning_angles"] == 3
    with (out / "tests.csv").open(newline="") as fh:
        tests = list(csv.DictReader(fh))
    assert {t["student_id"] for t in tests} == set(scores)
    assert (out / "autograded" / "alice" / ASSIGNMENT / f"{NOTEBOOK}.ipynb").is_file()


def test_instructor_mistakes_exit_non_zero(tmp_path, capsys):
    from ddglib.course.cli import main

    def run(*args):
        code = main(list(args))
        return code, capsys.readouterr().err

    code, err = run("grade", "no_such_assignment", str(tmp_path), "--out", str(tmp_path / "out"))
    assert code == 2 and "unknown assignment" in err
    code, err = run("grade", ASSIGNMENT, str(tmp_path / "missing"), "--out", str(tmp_path / "out"))
    assert code == 2 and "does not exist" in err
    (tmp_path / "empty").mkdir()
    code, err = run("grade", ASSIGNMENT, str(tmp_path / "empty"), "--out", str(tmp_path / "out"))
    assert code == 2 and "no student folders" in err
    code, err = run("check", "no_such_assignment")
    assert code == 2 and "unknown assignment" in err
