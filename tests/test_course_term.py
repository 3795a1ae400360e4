"""An instructor's whole term, run from docs/course.md on a generated class of eighteen.

The commands are those of docs/course.md's "A term, step by step", taken from the page itself
(each ``<!-- term-step: NAME -->`` code block) and run in its order by a shell, as an instructor
would, in a copy of the course with ``HOME`` in a temporary folder. Between the steps the test
does what people do: students submit through the exchange or an LMS (a Moodle/Canvas download
mixing every layout and kind of name), graders score written answers and leave comments through
nbgrader's API exactly as the formgrader does, a hidden test turns out wrong and is fixed, late
work arrives, a student asks for a regrade.

The class, built from the model solution and the typical mistakes of
``tests/submissions/03_discrete_curves.toml``, has a known score for every student; the test
asserts that the exported final grades equal the hand-computed ones and that no manual score or
comment was lost on the way.
"""

from __future__ import annotations

import copy
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import time
import zipfile
from datetime import datetime
from pathlib import Path

import nbformat
import pytest

from ddglib.course import notebooks as nbs
from ddglib.course.layout import Course

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course(ROOT)
A, NB = "03_discrete_curves", "discrete_curves"
AUTO_MAX, MANUAL_MAX = 16.0, 4.0
EXCHANGE_IN_DOCS = "/srv/nbgrader/exchange"
DUE = datetime(2026, 10, 20, 23, 59)

# the hidden test as first written (wrong: a clockwise curve has turning number -2), and fixed
FIXED_CHECK = 'G.compare("turning_number", twice[::-1], mesh="the same curve, clockwise")'
WRONG_CHECK = (
    'G.check_integer(G.call("turning_number", twice[::-1], mesh="the same curve, clockwise"), 2, '
    'what="turning_number", mesh="the same curve, clockwise")'
)

ROSTER = """student_id,name,email,lms_id,aliases
alice,Alice Martin,alice@uni.example,,
bob,Bob Stone,bob@uni.example,,
carol,Carol Diaz,carol@uni.example,,
dave,Dave Moss,dave@uni.example,,
erin,Erin Kay,erin@uni.example,,
frank,Frank Ode,frank@uni.example,,
grace,Grace Hall,grace@uni.example,,gracie
ivan,Ivan Petrov,ivan.petrov@uni.example,,
judy,Judy Fox,judy@uni.example,,
kim,Kim Park,kim@uni.example,,
jmaria,José María García,jm@uni.example,4711,Pepe
ana,Ana López,ana@uni.example,,
liu,Liu Wei,liu@uni.example,,
chidi,Chidi Okafor,chidi@uni.example,5501,
mai,Mai Nguyen,mai@uni.example,5502,
oscar,Oscar Ruiz,oscar@uni.example,,
paul,Paul Berg,paul@uni.example,,
quinn,Quinn Baker,quinn@uni.example,,
"""

# written answers (written_invariants, written_scaling) and test-cell overrides, as graders enter
MANUAL = {
    "alice": {"written_invariants": 2, "written_scaling": 1.5},
    "bob": {"written_invariants": 2, "written_scaling": 2},
    "erin": {"written_invariants": 1, "written_scaling": 1, "test_discrete_curvature": 1},
    "frank": {"written_invariants": 1, "written_scaling": 1},
    "grace": {"written_invariants": 1, "written_scaling": 0},
    "kim": {"written_invariants": 2, "written_scaling": 1},
    "jmaria": {"written_invariants": 2, "written_scaling": 2},
    "ana": {"written_invariants": 0.5, "written_scaling": 0.5},
    "chidi": {"written_invariants": 2, "written_scaling": 1},
    "mai": {"written_invariants": 1, "written_scaling": 1},
}
COMMENTS = {"alice": ("written_scaling", "Right for kappa^D; say why kappa^A does not change.")}

# hand-computed, after the fixed test: automatic points (16 minus the typical mistake's cells,
# see tests/submissions/03_discrete_curves.toml), manual points, late penalty (10% of 20 points
# per started day), status
EXPECTED = {
    "alice": (16, 3.5, 0, "graded"),
    "bob": (16, 4, 0, "graded"),
    "carol": (16, 0, 4, "graded"),  # 33.2 h late: 2 days
    "dave": (14, 0, 0, "graded"),  # kappa-B-where-A-asked; 30 h late with a 48 h extension
    "erin": (14, 2, 0, "graded"),  # circumcircle-edge-length (13) + 1 given by hand
    "frank": (8, 2, 0, "graded"),  # unsigned-turning-angle
    "grace": (12, 1, 0, "graded"),  # discrete_curvature raises
    "ivan": (0, 0, 0, "graded"),  # the release handed in unchanged
    "judy": (0, 0, 0, "invalid"),  # not a notebook
    "kim": (16, 4, 0, "graded"),  # regraded on request; her changed answer graded again
    "jmaria": (16, 4, 0, "graded"),
    "ana": (12, 1, 0, "graded"),  # flow-in-place
    "liu": (14, 0, 0, "graded"),  # turning-number-float; not graded by hand yet
    "chidi": (16, 3, 0, "graded"),
    "mai": (16, 2, 2, "graded"),  # Canvas marks it late: 10 h, 1 day
    "oscar": (0, 0, 0, "invalid"),  # exercise 4's notebook
    "paul": (0, 0, 0, "invalid"),  # a zip entry both a file and a folder
    "quinn": (0, 0, 0, "missing"),  # nothing handed in
}
LOSES_TURNING_NUMBER = {"frank", "liu", "ivan", "judy", "oscar", "paul", "quinn"}


def doc_steps() -> dict[str, list[str]]:
    """``{step: [command, ...]}`` from the term-step code blocks of docs/course.md."""
    text = (ROOT / "docs" / "course.md").read_text(encoding="utf-8")
    steps = {}
    for m in re.finditer(r"<!-- term-step: ([\w-]+) -->\n```bash\n(.*?)```", text, re.S):
        steps[m.group(1)] = [ln.strip() for ln in m.group(2).splitlines() if ln.strip()]
    return steps


def _cells(nb) -> dict:
    return {nbs.nbgrader_meta(c).get("grade_id"): c for c in nbs.graded_cells(nb)}


def _read(path: Path) -> list[dict]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


class Term:
    """The term's folders, and a shell that runs the documented commands."""

    def __init__(self, base: Path):
        self.base = base
        self.home = base / "home"
        self.course = base / "course"
        self.exchange = base / "exchange"
        self.tmp = base / "tmp"
        self.out = self.home / "grading" / "ddg-2026"
        self.inbound = self.exchange / "ddg" / "inbound"
        for d in (self.home / "Downloads", self.tmp, self.exchange):
            d.mkdir(parents=True)
        os.chmod(self.exchange, 0o777)
        self.steps = doc_steps()
        self.log: list[tuple[str, str, float, int]] = []
        bindir = str(Path(sys.executable).parent)
        self.env = {
            **os.environ,
            "HOME": str(self.home),
            "TMPDIR": str(self.tmp),
            "TZ": "UTC",
            "PYTHONUNBUFFERED": "1",
            "PATH": os.pathsep.join([bindir, os.environ.get("PATH", "")]),
        }

    def run(self, step: str, index: int | None = None) -> list[subprocess.CompletedProcess]:
        commands = self.steps[step] if index is None else [self.steps[step][index]]
        done = []
        for cmd in commands:
            cmd = cmd.replace(EXCHANGE_IN_DOCS, str(self.exchange))
            t0 = time.monotonic()
            proc = subprocess.run(
                ["bash", "-c", cmd],
                cwd=self.course,
                env=self.env,
                capture_output=True,
                text=True,
                timeout=1200,
            )
            self.log.append((step, cmd, time.monotonic() - t0, proc.returncode))
            assert proc.returncode == 0, f"{cmd}\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}"
            done.append(proc)
        return done

    def grades(self) -> dict[str, dict]:
        return {r["student_id"]: r for r in _read(self.out / "grades.csv") if r["assignment"] == A}

    def tests(self) -> list[dict]:
        return _read(self.out / "tests.csv")

    def state(self) -> dict:
        return json.loads((self.out / "logs" / f"state-{A}.json").read_text())["students"]


def _class_books():
    rel = nbs.read(COURSE.release / A / f"{NB}.ipynb")
    filled = nbs.filled_submission(rel, nbs.read(COURSE.source / A / f"{NB}.ipynb"))
    mistakes = {m.name: m for m in nbs.load_mistakes(COURSE.mistakes_dir / f"{A}.toml")}

    def mistake(name):
        return nbformat.writes(nbs.apply_mistake(filled, mistakes[name]))

    raising = copy.deepcopy(filled)
    _cells(raising)["discrete_curvature"].source = (
        'def discrete_curvature(P, kind, closed=True):\n    """unfinished"""\n'
        "    scale = 1 / 0\n    return scale"
    )
    kim_again = copy.deepcopy(filled)
    _cells(kim_again)["written_scaling"].source += "\n\nAnd kappa^D scales like 1/s."
    other = nbs.read(COURSE.release / "04_discrete_surfaces" / "discrete_surfaces.ipynb")
    return {
        "correct": nbformat.writes(filled),
        "release": nbformat.writes(rel),
        "raising": nbformat.writes(raising),
        "kim-again": nbformat.writes(kim_again),
        "ex4": nbformat.writes(other),
        **{n: mistake(n) for n in mistakes},
    }


def _lms_zip(path: Path, books: dict, kim: str) -> dict[str, str]:
    """The class's LMS download: every layout and kind of name at once. Returns entry -> what."""
    t_on = (2026, 10, 20, 21, 0, 0)
    entries = {
        "alice/discrete_curves.ipynb": (books["correct"], t_on),
        "erin/03_discrete_curves/discrete_curves.ipynb": (
            books["circumcircle-edge-length"],
            t_on,
        ),
        "erin/03_discrete_curves/timestamp.txt": ("2026-10-20 23:30:00.000000 UTC", t_on),
        "gracie/discrete_curves.ipynb": (books["raising"], t_on),  # an alias
        "judy/discrete_curves.ipynb": ('{"cells": [ this is not json', t_on),
        "kim/Downloads/hw4/discrete_curves.ipynb": (books[kim], t_on),  # nested
        "José María García/discrete_curves (1).ipynb": (books["correct"], t_on),
        "Ana Lopez_101_assignsubmission_file_/discrete_curves.ipynb": (
            books["flow-in-place"],
            (2026, 10, 20, 23, 0, 0),
        ),
        "Liu Wei_102_assignsubmission_file_discrete_curves.ipynb": (
            books["turning-number-float"],
            (2026, 10, 20, 20, 0, 0),
        ),
        "Liu Wei_102_assignsubmission_onlinetext_onlinetext.html": ("<p>see file</p>", t_on),
        "okaforchidi_5501_880101_discrete_curves.ipynb": (books["correct"], t_on),
        "nguyenmai_LATE_5502_880102_discrete_curves-1.ipynb": (
            books["correct"],
            (2026, 10, 21, 10, 0, 0),
        ),
        "oscar/discrete_surfaces.ipynb": (books["ex4"], t_on),
        "paul/discrete_curves.ipynb": (books["correct"], t_on),
        "paul/discrete_curves.ipynb/extra.txt": ("one name, a file and a folder", t_on),
        "Zoe Smith/discrete_curves.ipynb": (books["correct"], t_on),
        "notes.txt": ("collected on Tuesday", t_on),
        "__MACOSX/._notes.txt": ("", t_on),
    }
    inner = path.parent / "frank-inner.zip"
    with zipfile.ZipFile(inner, "w") as zf:
        zf.writestr("frank/discrete_curves.ipynb", books["unsigned-turning-angle"])
    inner_ivan = path.parent / "ivan-inner.zip"
    with zipfile.ZipFile(inner_ivan, "w") as zf:
        zf.writestr("discrete_curves.ipynb", books["release"])
    with zipfile.ZipFile(path, "w") as zf:
        for name, (data, when) in entries.items():
            zf.writestr(zipfile.ZipInfo(name, date_time=when), data)
        zf.writestr("frank.zip", inner.read_bytes())  # a student's zip inside the class zip
        zf.writestr("ivan.petrov@uni.example.zip", inner_ivan.read_bytes())  # named by e-mail
    inner.unlink()
    inner_ivan.unlink()
    return {
        "alice/": "alice",
        "erin/": "erin",
        "gracie/": "grace",
        "judy/": "judy",
        "kim/": "kim",
        "José María García/": "jmaria",
        "Ana Lopez_101_assignsubmission_file_/": "ana",
        "Liu Wei_102_assignsubmission_file_discrete_curves.ipynb": "liu",
        "okaforchidi_5501_880101_discrete_curves.ipynb": "chidi",
        "nguyenmai_LATE_5502_880102_discrete_curves-1.ipynb": "mai",
        "oscar/": "oscar",
        "paul/": "paul",
        "frank.zip": "frank",
        "ivan.petrov@uni.example.zip": "ivan",
        "Liu Wei_102_assignsubmission_onlinetext_onlinetext.html": None,
        "Zoe Smith/": None,
        "notes.txt": None,
        "__MACOSX/": None,
    }


def _submit(inbound: Path, student: str, when: str, text: str, assignment: str = A) -> str:
    """What nbgrader's exchange makes of a submission (NOTES: inbound names)."""
    name = f"{student}+{assignment}+{when}+{abs(hash((student, when))) % 10**12:012d}"
    folder = inbound / name
    folder.mkdir(parents=True)
    (folder / f"{NB}.ipynb").write_text(text, encoding="utf-8")
    (folder / "timestamp.txt").write_text(when, encoding="utf-8")
    return name + "/"


def _grade_by_hand(db: Path, marks: dict[str, dict], comments=None) -> None:
    """Enter scores and comments as nbgrader's formgrader does (its GradeHandler.put)."""
    from nbgrader.api import Gradebook

    with Gradebook("sqlite:///" + str(db)) as gb:
        for sid, cells in marks.items():
            for gid, score in cells.items():
                g = gb.find_grade(gid, NB, A, sid)
                g.manual_score = score
                g.needs_manual_grade = g.manual_score is None and g.auto_score is None
        for sid, (gid, text) in (comments or {}).items():
            gb.find_comment(gid, NB, A, sid).manual_comment = text
        gb.db.commit()


def _manual_entries(term: Term) -> dict[tuple[str, str], tuple[str, str]]:
    return {
        (t["student_id"], t["grade_id"]): (t["manual_score"], t["comment"])
        for t in term.tests()
        if t["manual_score"] or t["comment"]
    }


@pytest.fixture(scope="module")
def term(tmp_path_factory):
    t = Term(tmp_path_factory.mktemp("term"))
    t.course.mkdir()
    for name in ("nbgrader_config.py", "solutions", "exercises"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, t.course / name)
    master = t.course / "solutions" / A / f"{NB}.ipynb"
    fixed = master.read_text(encoding="utf-8")
    wrong = nbs.read(master)
    cell = _cells(wrong)["test_turning_number"]
    assert cell.source.count(FIXED_CHECK) == 1
    cell.source = cell.source.replace(FIXED_CHECK, WRONG_CHECK)
    nbs.write(wrong, master)
    (t.home / "roster.csv").write_text(ROSTER, encoding="utf-8")
    (t.home / "extensions.csv").write_text(
        "student_id,assignment,extension\ndave,03_discrete_curves,48h\n", encoding="utf-8"
    )
    books = _class_books()
    seen: dict = {"books": books}

    # 1. release, to the exchange
    t.run("release")
    seen["outbound"] = sorted(p.name for p in (t.exchange / "ddg" / "outbound" / A).iterdir())
    # 2. students submit through the exchange (bob twice, and once to another assignment)
    day = "2026-10-20 {}:00.000000 UTC"
    exchange_entries = {
        _submit(t.inbound, "bob", day.format("21:00"), books["kappa-B-where-A-asked"]): None,
        _submit(t.inbound, "bob", day.format("22:30"), books["correct"]): "bob",
        _submit(t.inbound, "bob", day.format("22:00"), "{}", "04_discrete_surfaces"): None,
    }
    seen["grade-exchange"] = t.run("grade-exchange")[0]
    seen["unmatched-exchange"] = {
        u["entry"]: u["reason"] for u in _read(t.out / "unmatched.csv") if u["entry"]
    }
    lms = t.home / "Downloads" / "ex3-submissions.zip"
    seen["lms-entries"] = _lms_zip(lms, books, kim="flow-moves-outward")
    seen["exchange-entries"] = exchange_entries
    seen["grade-lms"] = t.run("grade-lms")[0]
    seen["first"] = t.grades()
    seen["unmatched-lms"] = {
        u["entry"]: u["reason"]
        for u in _read(t.out / "unmatched.csv")
        if "Downloads" in u["source"]
    }
    # 3. graders at work in the formgrader
    _grade_by_hand(t.out / "gradebook.db", MANUAL, COMMENTS)
    # 4. feedback with their scores and comments
    seen["feedback"] = t.run("feedback")[0]
    seen["after-manual"] = t.grades()
    seen["manual-entries"] = _manual_entries(t)
    # 5. late work
    _submit(t.inbound, "carol", "2026-10-22 09:10:00.000000 UTC", books["correct"])
    _submit(t.inbound, "dave", "2026-10-22 05:59:00.000000 UTC", books["kappa-B-where-A-asked"])
    seen["late-work"] = t.run("late-work")[0]
    seen["late"] = t.grades()
    # 6. the wrong hidden test is fixed; everyone graded again
    state_before = t.state()
    master.write_text(fixed, encoding="utf-8")
    seen["regrade-fixed-test"] = t.run("regrade-fixed-test")
    seen["fixed"] = t.grades()
    seen["manual-after-fix"] = _manual_entries(t)
    seen["state-before-fix"] = state_before
    # 7. kim's regrade request: the LMS had her old file
    _lms_zip(lms, books, kim="kim-again")
    before_request = t.state()
    seen["request"] = t.run("regrade-request", 0)[0]
    seen["after-request"] = t.grades()
    seen["state-around-request"] = (before_request, t.state())
    seen["tests-after-request"] = t.tests()
    _grade_by_hand(t.out / "gradebook.db", {"kim": {"written_scaling": 2}})
    seen["request-feedback"] = t.run("regrade-request", 1)[0]
    # nothing new: the same command again, and once after grades.csv was overwritten
    grades_bytes = (t.out / "grades.csv").read_bytes()
    t0 = time.monotonic()
    seen["nothing-new"] = t.run("grade-lms")[0]
    seen["nothing-new-seconds"] = time.monotonic() - t0
    seen["nothing-new-same"] = (t.out / "grades.csv").read_bytes() == grades_bytes
    (t.out / "grades.csv").write_text("student_id,score\nalice,0\n")  # as `nbgrader export` would
    # ... and dave hands in once more, a damaged file: his graded work must stand
    seen["damaged"] = _submit(t.inbound, "dave", "2026-10-23 08:00:00.000000 UTC", "{not json")
    seen["damaged-run"] = t.run("late-work")[0]
    seen["rewritten-same"] = (t.out / "grades.csv").read_bytes() == grades_bytes
    seen["unmatched-end"] = {u["entry"]: u["reason"] for u in _read(t.out / "unmatched.csv")}
    # 8. export
    seen["export"] = t.run("export")[0]
    seen["grades-after-export"] = (t.out / "grades.csv").read_bytes() == grades_bytes
    seen["times"] = list(t.log)
    t.seen = seen
    _report(t)
    return t


def _report(t: Term) -> None:
    """The run's grade table and times, for the record (shown with pytest -s)."""
    lines = ["", "term run: step, seconds, command"]
    for step, cmd, seconds, _ in t.log:
        lines.append(f"  {step:<20} {seconds:6.1f}  {cmd[:110]}")
    lines.append("final grades.csv (03_discrete_curves):")
    for sid, r in sorted(t.grades().items()):
        lines.append(
            f"  {sid:<7} {r['score']:>5} = {r['auto_score']:>3} + {r['manual_score']:>4} - "
            f"{r['late_penalty']:>2}  {r['status']:<8} late {r['hours_late'] or '-':>6} h  "
            f"{r['flag'][:40]}"
        )
    print("\n".join(lines))


# ---------------------------------------------------------------------------------------------
# the documented commands
# ---------------------------------------------------------------------------------------------


def test_the_docs_walk_a_whole_term():
    steps = doc_steps()
    assert list(steps) == [
        "release",
        "grade-exchange",
        "grade-lms",
        "feedback",
        "late-work",
        "regrade-fixed-test",
        "regrade-request",
        "export",
    ]
    for step, commands in steps.items():
        for cmd in commands:
            assert cmd.split()[0] in ("ddg-course", "nbgrader"), f"{step}: {cmd}"


def test_release_reaches_the_exchange(term):
    assert term.seen["outbound"] == [f"{NB}.ipynb"]


# ---------------------------------------------------------------------------------------------
# every entry accounted for, every kind of name
# ---------------------------------------------------------------------------------------------


def test_every_entry_is_a_row_or_an_unmatched_line(term):
    rows = term.seen["first"]
    graded_entries = {e for r in rows.values() for e in r["submission"].split("; ") if e}
    lms = {f"ex3-submissions.zip:{k}": v for k, v in term.seen["lms-entries"].items()}
    for entry, sid in lms.items():
        if sid is None:
            assert entry in term.seen["unmatched-lms"], f"{entry} is not accounted for"
        else:
            assert entry in graded_entries and entry in rows[sid]["submission"], entry
    for entry, sid in term.seen["exchange-entries"].items():
        if sid is None:
            assert entry in term.seen["unmatched-exchange"], entry
        else:
            assert entry in rows[sid]["submission"]
    why = term.seen["unmatched-lms"]
    assert "matches no student of the roster" in why["ex3-submissions.zip:Zoe Smith/"]
    assert why["ex3-submissions.zip:notes.txt"] == "not a folder, a zip or a notebook"
    assert (
        "Moodle onlinetext submission"
        in why["ex3-submissions.zip:Liu Wei_102_assignsubmission_onlinetext_onlinetext.html"]
    )
    ex = term.seen["unmatched-exchange"]
    assert any(r.startswith("an earlier submission of bob") for r in ex.values())
    assert "an exchange submission of 04_discrete_surfaces" in ex.values()
    out = term.seen["grade-lms"].stdout
    assert "entries of the submissions not graded as anyone's work" in out
    assert "Zoe Smith/: the folder 'Zoe Smith' matches no student of the roster" in out


def test_the_roster_lists_everyone_with_exact_outcomes(term):
    rows = term.seen["first"]
    assert sorted(rows) == sorted(EXPECTED)
    assert rows["carol"]["status"] == rows["dave"]["status"] == "missing"  # they hand in later
    assert rows["quinn"]["status"] == "missing" and rows["quinn"]["score"] == "0"
    assert rows["quinn"]["message"] == "nothing handed in"
    assert rows["judy"]["status"] == "invalid"
    assert "could not be read as a notebook" in rows["judy"]["message"]
    assert rows["oscar"]["status"] == "invalid"
    assert (
        "is the notebook of 04_discrete_surfaces, not of 03_discrete_curves"
        in (rows["oscar"]["message"])
    )
    assert rows["paul"]["status"] == "invalid"
    assert "both a file and a folder" in rows["paul"]["message"]
    assert "graded discrete_curves (1).ipynb as discrete_curves.ipynb" in rows["jmaria"]["message"]
    assert "graded discrete_curves-1.ipynb as discrete_curves.ipynb" in rows["mai"]["message"]
    for sid in ("oscar", "paul", "quinn"):
        page = term.out / "feedback" / sid / A / f"{NB}.html"
        assert page.is_file(), f"{sid} has no page saying what happened"


def test_first_grading_with_the_wrong_hidden_test(term):
    rows = term.seen["first"]
    for sid, (auto, _, _, status) in EXPECTED.items():
        if sid in ("carol", "dave"):
            continue
        lost = 0 if sid in LOSES_TURNING_NUMBER else 2
        if sid == "erin":
            auto -= 1  # the grader's point comes later
        if sid == "kim":
            auto = 12  # her first file: flow-moves-outward
        assert float(rows[sid]["auto_score"]) == auto - lost, (sid, rows[sid])
        assert rows[sid]["status"] == status, (sid, rows[sid])
        assert rows[sid]["flag"] == "", (sid, rows[sid]["flag"])


def test_no_machine_path_reaches_what_people_read(term):
    tmp = str(term.tmp)
    for name in ("grades.csv", "tests.csv", "unmatched.csv"):
        assert tmp not in (term.out / name).read_text(encoding="utf-8"), name
        assert "ddg-grade-" not in (term.out / name).read_text(encoding="utf-8"), name
    for page in (term.out / "feedback").rglob("*.html"):
        assert "ddg-grade-" not in nbs.visible_text(page), page


# ---------------------------------------------------------------------------------------------
# manual grading kept and counted
# ---------------------------------------------------------------------------------------------


def test_manual_scores_are_counted_and_shown(term):
    rows = term.seen["after-manual"]
    alice = rows["alice"]
    assert (alice["manual_score"], alice["auto_score"], alice["score"]) == ("3.5", "14", "17.5")
    assert alice["needs_manual_grading"] == "no"
    assert rows["liu"]["needs_manual_grading"] == "yes"  # nobody graded liu's answers yet
    assert rows["ivan"]["needs_manual_grading"] == "no"  # nothing written: nothing to grade
    assert rows["erin"]["auto_score"] == "12"  # 11 + the grader's point on a test cell
    page = nbs.visible_text(term.out / "feedback" / "alice" / A / f"{NB}.html")
    assert COMMENTS["alice"][1] in page
    out = term.seen["feedback"].stdout
    assert "feedback made again for 12 students" in out
    assert "still with answers to grade by hand: liu" in out


def test_the_closing_hint_is_the_documented_command(term):
    out = term.seen["grade-lms"].stdout
    hint = f"ddg-course feedback {A} --out {term.out}"
    assert hint in out
    assert term.steps["feedback"] == [f"ddg-course feedback {A} --out ~/grading/ddg-2026"]


def test_a_fixed_test_regrades_everyone_and_loses_no_grader_work(term):
    rows = term.seen["fixed"]
    for sid in ("alice", "bob", "jmaria", "chidi", "mai", "carol"):
        assert rows[sid]["auto_score"] == "16", (sid, rows[sid])
    assert term.seen["manual-after-fix"] == term.seen["manual-entries"]
    for r in rows.values():
        assert "answer changed" not in r["flag"], r  # nobody's answers changed
    backups = sorted((term.out / "backups").glob("gradebook-*.db"))
    assert backups, "no backup of the gradebook before the regrade"
    from ddglib.course.gradebook import read_assignment

    _, saved = read_assignment(backups[-1], A)
    assert saved["alice"].cells[(NB, "written_scaling")].manual_score == 1.5
    assert saved["alice"].cells[(NB, "written_scaling")].comment == COMMENTS["alice"][1]
    log = "".join(p.stdout + p.stderr for p in term.seen["regrade-fixed-test"])
    assert "gradebook backed up to" in log


def test_a_regrade_request_touches_only_that_student(term):
    before, after = term.seen["state-around-request"]
    assert set(before) == set(after)
    for sid in before:
        if sid != "kim":
            assert after[sid] == before[sid], f"{sid} changed in kim's regrade"
    kim = term.seen["after-request"]["kim"]
    assert kim["auto_score"] == "16"
    assert kim["flag"] == "answer changed, grade again: written_scaling (kept 1 of 2)"
    assert kim["needs_manual_grading"] == "yes" and kim["manual_score"] == "3"
    cells = {t["grade_id"]: t for t in term.seen["tests-after-request"] if t["student_id"] == "kim"}
    assert cells["written_invariants"]["manual_score"] == "2"  # unchanged answer: kept
    assert cells["written_invariants"]["needs_manual_grade"] == "no"
    assert cells["written_scaling"]["flag"] == "answer changed, grade again"
    final = term.grades()["kim"]
    assert (final["flag"], final["manual_score"], final["needs_manual_grading"]) == ("", "4", "no")
    assert "feedback made again for 1 student in" in term.seen["request-feedback"].stdout


# ---------------------------------------------------------------------------------------------
# deadlines
# ---------------------------------------------------------------------------------------------


def test_late_work_and_extensions(term):
    rows = term.seen["late"]
    carol, dave, mai = rows["carol"], rows["dave"], rows["mai"]
    assert carol["submitted_at"] == "2026-10-22 09:10:00 UTC"
    assert carol["due"] == "2026-10-20 23:59:00 UTC" and carol["hours_late"] == "33.18"
    assert carol["late_penalty"] == "4"
    assert dave["due"] == "2026-10-22 23:59:00 UTC" and dave["late_penalty"] == "0"
    assert mai["submitted_at"] == "2026-10-21 10:00:00 UTC" and mai["late_penalty"] == "2"
    assert "Canvas marks it late" in mai["message"]
    assert rows["erin"]["submitted_at"] == "2026-10-20 23:30:00 UTC"
    assert rows["bob"]["submitted_at"] == "2026-10-20 22:30:00 UTC"
    assert "no submission time known: counted as on time" in rows["alice"]["message"]
    from nbgrader.api import Gradebook

    with Gradebook("sqlite:///" + str(term.out / "gradebook.db")) as gb:
        assert gb.find_assignment(A).duedate == DUE  # nbgrader's own field
        sub = gb.find_submission(A, "carol")
        assert sub.late_submission_penalty == pytest.approx(4)
        assert gb.find_submission(A, "dave").extension.total_seconds() == 48 * 3600
        assert gb.find_student("jmaria").first_name == "José María"
    out = term.seen["late-work"].stdout
    assert re.search(r"carol .*late 33\.18 h, -4", out), out


# ---------------------------------------------------------------------------------------------
# the final grades
# ---------------------------------------------------------------------------------------------


def test_exported_final_grades_equal_the_hand_computed_ones(term):
    table = {r["student_id"]: r for r in _read(term.out / "export" / "final-grades.csv")}
    assert list(table) == [line.split(",")[0] for line in ROSTER.splitlines()[1:]]
    for sid, (auto, manual, late, _status) in EXPECTED.items():
        want = auto + manual - late
        assert float(table[sid][A]) == want, (sid, table[sid])
        assert float(table[sid]["total"]) == want and table[sid]["max_total"] == "20"
    rows = term.grades()
    for sid, (auto, manual, late, status) in EXPECTED.items():
        r = rows[sid]
        got = (float(r["auto_score"]), float(r["manual_score"]), float(r["late_penalty"]))
        assert got == (auto, manual, late), (sid, r)
        assert r["status"] == status
    assert table["jmaria"]["name"] == "José María García"
    assert "answers to grade by hand" in table["liu"]["notes"]
    assert "nothing handed in" in table["quinn"]["notes"]
    assert term.seen["grades-after-export"], "export changed grades.csv"


def test_lms_import_files(term):
    canvas = list(csv.reader((term.out / "export" / "canvas-grades.csv").open(encoding="utf-8")))
    assert canvas[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", A]
    assert canvas[1] == ["Points Possible", "", "", "", "", "20"]
    by = {row[2]: row for row in canvas[2:]}
    assert by["chidi"][:2] == ["Okafor, Chidi", "5501"] and by["chidi"][5] == "19"
    assert by["jmaria"][0] == "García, José María" and by["jmaria"][5] == "20"
    moodle = _read(term.out / "export" / "moodle-grades.csv")
    assert list(moodle[0]) == ["First name", "Last name", "ID number", "Email address", A]
    mai = next(r for r in moodle if r["Email address"] == "mai@uni.example")
    assert (mai["First name"], mai["Last name"], mai[A]) == ("Mai", "Nguyen", "16")
    assert "not finished" in term.seen["export"].stdout


# ---------------------------------------------------------------------------------------------
# the tables, the summary, a run with nothing new
# ---------------------------------------------------------------------------------------------


def test_a_run_with_nothing_new(term):
    out = term.seen["nothing-new"].stdout + term.seen["nothing-new"].stderr
    assert "14 student(s) already graded with these files and settings: kept" in out
    assert "graded in this run" not in out
    assert term.seen["nothing-new-same"]
    assert term.seen["rewritten-same"], "an overwritten grades.csv was not written again"


def test_a_damaged_resubmission_does_not_replace_graded_work(term):
    why = term.seen["unmatched-end"][term.seen["damaged"]]
    assert why.startswith("invalid: ") and why.endswith("the earlier result of dave stands")
    assert "could not be read as a notebook" in why
    assert "dave: invalid" in term.seen["damaged-run"].stdout
    assert term.grades()["dave"]["auto_score"] == "14"


def test_the_summary_line_counts_properly(term):
    for key in ("grade-lms", "late-work", "nothing-new"):
        out = term.seen[key].stdout
        summary = [ln for ln in out.splitlines() if re.match(r"^\d+ students?: ", ln)]
        assert len(summary) == 1, out[-2000:]
        counts = summary[0].split(": ", 1)[1].split(".")[0]
        assert re.fullmatch(r"\d+ [a-z-]+(, \d+ [a-z-]+)*(; .*)?", counts), summary[0]
        assert " , " not in summary[0] and "1 submissions" not in out
    assert "1 student flagged" not in term.seen["grade-lms"].stdout  # nobody is flagged


def test_feedback_has_no_hidden_tests_and_says_what_failed(term):
    hidden = nbs.secret_lines(nbs.read(COURSE.source / A / f"{NB}.ipynb"))["hidden test"]
    for page in (term.out / "feedback").rglob("*.html"):
        text = nbs.visible_text(page)
        leaked = [s for s in hidden if s in text]
        assert not leaked, f"{page} shows hidden test code: {leaked[:2]}"
        assert "BEGIN HIDDEN TESTS" not in text
    grace = nbs.visible_text(term.out / "feedback" / "grace" / A / f"{NB}.html")
    assert "discrete_curvature on the unit square raised ZeroDivisionError" in grace


def test_class_gradebook_and_per_test_scores(term):
    from ddglib.course.nbgrader_glue import read_scores

    scores = read_scores(term.out / "gradebook.db", A)
    graded = {s for s, (_, _, _, st) in EXPECTED.items() if st == "graded"}
    assert graded <= set(scores)
    dave = {c.grade_id: c.score for c in scores["dave"]}
    assert dave["test_discrete_curvature"] == 0 and dave["test_turning_angles"] == 3
    assert (term.out / "autograded" / "alice" / A / f"{NB}.ipynb").is_file()


def test_instructor_mistakes_exit_non_zero(tmp_path, capsys):
    from ddglib.course.cli import main

    def run(*args):
        code = main(list(args))
        return code, capsys.readouterr().err

    code, err = run("grade", "no_such_assignment", str(tmp_path), "--out", str(tmp_path / "out"))
    assert code == 2 and "unknown assignment" in err
    code, err = run("grade", A, str(tmp_path / "missing"), "--out", str(tmp_path / "out"))
    assert code == 2 and "does not exist" in err
    (tmp_path / "empty").mkdir()
    code, err = run("grade", A, str(tmp_path / "empty"), "--out", str(tmp_path / "out"))
    assert code == 2 and "no student folders" in err
    code, err = run("check", "no_such_assignment")
    assert code == 2 and "unknown assignment" in err
    (tmp_path / "bad.csv").write_text("name\nx\n")
    (tmp_path / "one" / "alice").mkdir(parents=True)
    code, err = run("grade", A, str(tmp_path / "one"), "--out", str(tmp_path / "o"), "--roster",
                    str(tmp_path / "bad.csv"))  # fmt: skip
    assert code == 2 and "no student_id column" in err
    code, err = run("export", "--out", str(tmp_path / "nothing"))
    assert code == 2 and "nothing has been graded" in err
