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
