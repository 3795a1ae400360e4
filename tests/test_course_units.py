"""The pieces of ddglib.course that need no grading run: submissions, notebooks, feedback, CLI.

(The proofs and a whole class are graded in test_course_check.py and test_course_grade.py.)
"""

from __future__ import annotations

import copy
from pathlib import Path

import nbformat
import pytest

from ddglib.course import notebooks as nbs
from ddglib.course.layout import Course, CourseError
from ddglib.course.preprocessors import HideHiddenTests, strip_hidden_tests

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course(ROOT)
A = "03_discrete_curves"
NB = "discrete_curves"


# ---------------------------------------------------------------------------------------------
# the course (finding submissions: test_course_intake.py)
# ---------------------------------------------------------------------------------------------


def test_course_layout():
    assert COURSE.source.name == "solutions" and COURSE.release.name == "exercises"
    assert A in COURSE.assignments()
    assert COURSE.notebook_names(A) == [NB]
    with pytest.raises(CourseError, match="unknown assignment 'nope'; the course has: "):
        COURSE.require("nope")
    assert COURSE.settings["timeout"] == 30


def test_course_settings_read_without_running_the_config(tmp_path):
    """The literal reading of nbgrader_config.py agrees with traitlets', and steps aside for a
    config it cannot read without running it."""
    from ddglib.course.layout import _literal_settings
    from ddglib.course.nbgrader_glue import load_config_values, write_course_config

    assert _literal_settings(COURSE.config_file) == load_config_values(COURSE.config_file)
    write_course_config(tmp_path, COURSE.config_file, timeout=12)
    out_config = tmp_path / "nbgrader_config.py"
    assert _literal_settings(out_config) == load_config_values(out_config)
    assert _literal_settings(out_config)["timeout"] == 12
    computed = tmp_path / "computed.py"
    computed.write_text("c = get_config()\nc.Execute.timeout = 10 * 3\n")
    assert _literal_settings(computed) is None
    nested = tmp_path / "nested.py"
    nested.write_text("c = get_config()\nif True:\n    c.CourseDirectory.source_directory = 'x'\n")
    assert _literal_settings(nested) is None


# ---------------------------------------------------------------------------------------------
# notebooks: secrets, filled submissions, mistakes, lint
# ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def solution():
    return nbs.read(COURSE.source / A / f"{NB}.ipynb")


@pytest.fixture(scope="module")
def release():
    return nbs.read(COURSE.release / A / f"{NB}.ipynb")


def test_filled_submission_has_solutions_but_no_hidden_tests(solution, release):
    filled = nbs.filled_submission(release, solution)
    text = "\n".join(c.source for c in filled.cells)
    assert "BEGIN SOLUTION" not in text and "BEGIN HIDDEN TESTS" not in text
    assert "np.arctan2(cross, dot)" in text  # the model solution's code
    secrets = nbs.secret_lines(solution)
    assert not any(s in text for s in secrets["hidden test"])


def test_apply_mistake_and_its_errors(solution, release):
    filled = nbs.filled_submission(release, solution)
    m = nbs.Mistake(
        "x",
        "",
        ["test_turning_angles"],
        patches=[{"cell": "turning_angles", "old": "np.arctan2(cross, dot)", "new": "0 * dot"}],
    )
    wrong = nbs.apply_mistake(filled, m)
    src = [
        c.source for c in wrong.cells if nbs.nbgrader_meta(c).get("grade_id") == "turning_angles"
    ][0]
    assert "0 * dot" in src and "np.arctan2(cross, dot)" not in src
    bad = nbs.Mistake(
        "y", "", [], patches=[{"cell": "turning_angles", "old": "no such text", "new": ""}]
    )
    with pytest.raises(nbs.MistakeError, match="occurs 0 times"):
        nbs.apply_mistake(filled, bad)
    with pytest.raises(nbs.MistakeError, match="no cell with grade_id 'nope'"):
        nbs.apply_mistake(filled, nbs.Mistake("z", "", [], replace={"nope": "x"}))


def test_every_mistakes_file_applies(solution):
    for toml in sorted(COURSE.mistakes_dir.glob("*.toml")):
        a = toml.stem
        assert a in COURSE.assignments(), f"{toml.name} names no assignment"
        for name in COURSE.notebook_names(a):
            src = nbs.read(COURSE.source / a / f"{name}.ipynb")
            rel = nbs.read(COURSE.release / a / f"{name}.ipynb")
            filled = nbs.filled_submission(rel, src)
            ids = {nbs.nbgrader_meta(c)["grade_id"] for c in nbs.graded_cells(src)}
            for m in nbs.load_mistakes(toml):
                assert m.lose and set(m.lose) <= ids, f"{a}/{m.name}: unknown test cells {m.lose}"
                nbs.apply_mistake(filled, m)


def test_lint_finds_structural_problems(solution):
    assert nbs.lint_solution(solution, "ok") == []
    broken = copy.deepcopy(solution)
    broken.cells[0].source = broken.cells[0].source.replace(
        "**Points: 20 in all**", "**Points: 21 in all**"
    )
    for cell in broken.cells:
        if nbs.nbgrader_meta(cell).get("grade_id") == "turning_number":
            cell.source = cell.source.replace(
                "def turning_number(P, *, rounded=True):", "def turning_number(P, rounded=False):"
            )
    problems = nbs.lint_solution(broken, "b")
    assert any("announces 21 points, but the cells add up to 20" in p for p in problems)
    assert any(
        "turning_number(P, rounded=False) in the notebook differs from ddglib.turning_number" in p
        for p in problems
    )


# ---------------------------------------------------------------------------------------------
# feedback without hidden tests
# ---------------------------------------------------------------------------------------------


def test_strip_hidden_tests():
    src = "a = 1\n### BEGIN HIDDEN TESTS\nsecret()\n### END HIDDEN TESTS\nb = 2"
    assert strip_hidden_tests(src) == ("a = 1\nb = 2", True)
    assert strip_hidden_tests(src, "# hidden")[0] == "a = 1\n# hidden\nb = 2"
    assert strip_hidden_tests("x", "#")[1] is False


def test_feedback_html_shows_hidden_tests_unless_removed(solution, tmp_path):
    """nbconvert's HTML of a graded notebook quotes hidden tests; HideHiddenTests removes them,
    and the outputs of the cells from the first hidden test on (student code could print them)."""
    from nbconvert import HTMLExporter

    nb = copy.deepcopy(solution)
    for cell in nb.cells:  # a failure traceback that quotes the hidden line that raised
        if nbs.nbgrader_meta(cell).get("grade_id") == "test_flow_length":
            cell.outputs = [
                nbformat.v4.new_output(
                    "error",
                    ename="GradingError",
                    evalue="the length went up at step 7 (an output of the hidden test)",
                    traceback=[line for line in cell.source.split("\n") if "check_true" in line],
                )
            ]
    hidden = nbs.secret_lines(solution)["hidden test"]
    plain = tmp_path / "plain.html"
    plain.write_text(HTMLExporter().from_notebook_node(nb)[0])
    assert any(s in nbs.visible_text(plain) for s in hidden)
    exporter = HTMLExporter()
    exporter.register_preprocessor(HideHiddenTests, enabled=True)
    clean = tmp_path / "clean.html"
    clean.write_text(exporter.from_notebook_node(nb)[0])
    text = nbs.visible_text(clean)
    assert not [s for s in hidden if s in text]
    assert "hidden tests ran here" in text and "output not shown" in text
    assert "went up at step 7" not in text  # the kernel's output of a hidden test cell


# ---------------------------------------------------------------------------------------------
# validate: nbgrader validate exits 0 on failing tests; ddg-course validate does not
# ---------------------------------------------------------------------------------------------


def test_validate_reports_failures_with_exit_status(capsys):
    from ddglib.course.cli import main

    assert main(["validate", str(COURSE.release / A / f"{NB}.ipynb")]) == 1
    out = capsys.readouterr().out
    assert "test failed" in out and "not implemented yet" in out
    assert main(["validate", str(COURSE.source / A / f"{NB}.ipynb")]) == 0
    assert "every test passes" in capsys.readouterr().out
    assert main(["validate", "no/such/notebook.ipynb"]) == 2
