"""Taking a class in, without grading anyone: layouts, the roster, deadlines, locks, tables.

Every entry of a submissions folder must end as a student's submission or an unmatched line
with its reason; the roster maps any name to an id; deadlines, extensions and late policies give
the exact penalty; one command at a time writes an output folder. (The whole term, graded, is in
test_course_term.py.)
"""

from __future__ import annotations

import json
import threading
import time
import zipfile
from datetime import datetime, timedelta
from pathlib import Path

import pytest

from ddglib.course import notebooks as nbs
from ddglib.course.deadlines import LatePolicy, TermSettings, lateness, parse_extension, parse_time
from ddglib.course.layout import STUDENT_ID, Course, CourseError, id_problem
from ddglib.course.manual import answer_digests, changed_grades, solution_ids
from ddglib.course.roster import Roster, normalize_name
from ddglib.course.state import OutputLock, atomic_write_text
from ddglib.course.submissions import discover, unpack

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course(ROOT)
A, NB = "03_discrete_curves", "discrete_curves"
OTHER, OTHER_NB = "04_discrete_surfaces", "discrete_surfaces"
KNOWN = COURSE.grade_ids()


@pytest.fixture(scope="module")
def books():
    """The notebooks students hand in, as JSON text: exercise 3 solved, and exercise 4's."""
    rel = nbs.read(COURSE.release / A / f"{NB}.ipynb")
    filled = nbs.filled_submission(rel, nbs.read(COURSE.source / A / f"{NB}.ipynb"))
    other = nbs.read(COURSE.release / OTHER / f"{OTHER_NB}.ipynb")
    import nbformat

    return {"ex3": nbformat.writes(filled), "ex4": nbformat.writes(other)}


def _put(path: Path, text: str = "{}") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def _zip(path: Path, entries: dict, times: dict[str, tuple] | None = None) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w") as zf:
        for name, data in entries.items():
            when = (times or {}).get(name, (2026, 10, 1, 12, 0, 0))
            zf.writestr(zipfile.ZipInfo(name, date_time=when), data)
    return path


ROSTER_CSV = """student_id,name,email,lms_id,aliases
alice,Alice Martin,alice@uni.example,,
jmaria,José María García,jm@uni.example,,Pepe
ana,Ana López,ana@uni.example,,
liu,Liu Wei,liu@uni.example,,
chidi,Chidi Okafor,chidi@uni.example,5501,
mai,Mai Nguyen,mai@uni.example,5502,
quinn,Quinn Baker,quinn@uni.example,,
"""


@pytest.fixture
def roster(tmp_path):
    return Roster.load(_put(tmp_path / "roster.csv", ROSTER_CSV))


# ---------------------------------------------------------------------------------------------
# ids and the roster
# ---------------------------------------------------------------------------------------------


def test_ids_are_whole_strings_without_control_characters():
    assert STUDENT_ID.match("alice") and id_problem("alice") == ""
    assert STUDENT_ID.match("alice\n") is None  # `$` would have matched before the newline
    assert "control character" in id_problem("alice\n")
    assert "control character" in id_problem("al\x00ice")
    assert "not a usable student id" in id_problem("José")
    assert "not a usable student id" in id_problem("a b")


def test_roster_matches_every_kind_of_name(roster):
    assert normalize_name("José María  García") == "josemariagarcia"
    m = roster.match
    assert m("alice") == ("alice", "")  # the id
    assert m("alice@uni.example")[0] == "alice"  # the e-mail
    assert m("José María García")[0] == "jmaria"  # the name, in any script
    assert m("jose-maria-garcia")[0] == "jmaria"  # without accents, in a folder name
    assert m("garciajosemaria")[0] == "jmaria"  # Canvas's last-first
    assert m("Pepe")[0] == "jmaria"  # an alias
    assert m("Ana Lopez")[0] == "ana"  # Moodle without the accent
    assert m("nobody", lms_id="5502")[0] == "mai"  # Canvas's user id
    sid, why = m("Zoe Smith")
    assert sid is None and "matches no student of the roster" in why


def test_roster_refuses_what_it_cannot_use(tmp_path):
    with pytest.raises(CourseError, match="no student_id column"):
        Roster.load(_put(tmp_path / "a.csv", "name,email\nA,a@x\n"))
    with pytest.raises(CourseError, match=r"line 2: 'José' is not a usable student id"):
        Roster.load(_put(tmp_path / "b.csv", "student_id,name\nJosé,José\n"))
    with pytest.raises(CourseError, match="line 3: student id 'a' repeats line 2"):
        Roster.load(_put(tmp_path / "c.csv", "student_id\na\na\n"))
    twins = Roster.load(_put(tmp_path / "d.csv", "student_id,name\nkim1,Kim Lee\nkim2,Kim Lee\n"))
    sid, why = twins.match("Kim Lee")
    assert sid is None and "fits several students of the roster (kim1, kim2)" in why


# ---------------------------------------------------------------------------------------------
# every entry accounted for
# ---------------------------------------------------------------------------------------------


def _accounted(disc) -> set[str]:
    return {e for f in disc.found for e in f.entries} | {u.entry for u in disc.unmatched}


def test_every_layout_without_a_roster(tmp_path, books):
    subs = tmp_path / "subs"
    _put(subs / "alice" / f"{NB}.ipynb", books["ex3"])
    _put(subs / "bob" / A / f"{NB}.ipynb", books["ex3"])  # nbgrader's submitted/ layout
    _put(subs / "bob" / A / "timestamp.txt", "2026-10-20 22:00:00.000000 UTC")
    _put(subs / "carol" / f"{NB} (1).ipynb", books["ex3"])  # renamed by a browser
    _put(subs / "kim" / "Downloads" / "hw4" / f"{NB}.ipynb", books["ex3"])  # nested
    _put(subs / "dave" / "notes.txt", "no notebook here")
    _put(subs / "oscar" / f"{OTHER_NB}.ipynb", books["ex4"])  # another assignment's notebook
    _put(subs / "olga" / f"{NB}.ipynb", books["ex4"])  # ... even under this one's name
    _put(subs / "pia" / OTHER / f"{OTHER_NB}.ipynb", books["ex4"])  # only the other's folder
    _zip(subs / "ivan.zip", {f"ivan/{NB}.ipynb": books["ex3"]})  # a zip beside the folders
    _put(subs / "bad name!" / f"{NB}.ipynb", books["ex3"])
    _put(subs / "eve\n" / f"{NB}.ipynb", books["ex3"])  # a name ending in a newline
    _put(subs / "stray.ipynb", books["ex3"])
    _put(subs / "README.txt", "hello")
    _put(subs / ".DS_Store", "")
    disc = discover(subs, A, [NB], tmp_path / "work", known=KNOWN)
    by = {f.student_id: f for f in disc.found}
    why = {u.entry: u.reason for u in disc.unmatched}
    assert _accounted(disc) == {p.name + ("/" if p.is_dir() else "") for p in subs.iterdir()}, (
        "an entry was neither a submission nor reported"
    )
    assert sorted(by) == ["alice", "bob", "carol", "dave", "ivan", "kim", "olga", "oscar", "pia"]
    assert by["bob"].files[NB].parent.name == A
    assert by["bob"].timestamp == datetime(2026, 10, 20, 22, 0)
    assert by["bob"].timestamp_source == "nbgrader timestamp.txt"
    assert "graded discrete_curves (1).ipynb as discrete_curves.ipynb" in by["carol"].notes[0]
    assert by["kim"].files[NB].parts[-3:] == ("Downloads", "hw4", f"{NB}.ipynb")
    assert by["ivan"].files[NB].name == f"{NB}.ipynb" and by["ivan"].entries == ["ivan.zip"]
    assert by["dave"].files == {} and "no discrete_curves.ipynb" in by["dave"].notes[0]
    for sid in ("oscar", "olga"):
        assert by[sid].files == {}
        assert f"is the notebook of {OTHER}, not of {A}" in by[sid].problem
    assert by["pia"].files == {} and f"only other assignments' folders: {OTHER}" in (
        "; ".join(by["pia"].notes)
    )
    assert why["bad name!/"] == (
        "'bad name!' is not a usable student id (1 to 100 letters, digits and . _ @ + -, starting "
        "with a letter or digit); map it to a student with --roster"
    )
    assert why["eve\n/"] == (
        "the folder 'eve\\n': the name contains a control character (not a usable name)"
    )
    assert "a notebook lying directly in the submissions folder" in why["stray.ipynb"]
    assert why["README.txt"] == "not a folder, a zip or a notebook"
    assert "system or hidden file" in why[".DS_Store"]
    text = " ".join(n for f in disc.found for n in f.notes + [f.problem]) + " ".join(why.values())
    assert str(tmp_path / "work") not in text, "a temporary path in what people read"


def test_lms_downloads_and_the_exchange_with_a_roster(tmp_path, books, roster):
    subs = tmp_path / "subs"
    _put(subs / "alice+03_discrete_curves+2026-10-20 21:00:00.000000 UTC+aaaa" / f"{NB}.ipynb")
    newer = subs / "alice+03_discrete_curves+2026-10-20 22:30:00.000000 UTC+bbbb"
    _put(newer / f"{NB}.ipynb", books["ex3"])
    _put(newer / "timestamp.txt", "2026-10-20 22:30:00.000000 UTC")
    _put(subs / "alice+04_discrete_surfaces+2026-10-20 22:00:00.000000 UTC+cccc" / "x.ipynb")
    _put(subs / "Ana López_101_assignsubmission_file_" / f"{NB}.ipynb", books["ex3"])
    _put(subs / "Liu Wei_102_assignsubmission_file_discrete_curves.ipynb", books["ex3"])
    _put(subs / "Liu Wei_102_assignsubmission_onlinetext_onlinetext.html", "<p>hi</p>")
    _put(subs / "okaforchidi_5501_880101_discrete_curves.ipynb", books["ex3"])
    _put(subs / "nguyenmai_LATE_5502_880102_discrete_curves-1.ipynb", books["ex3"])
    _put(subs / "José María García" / f"{NB}.ipynb", books["ex3"])
    _put(subs / "Zoe Smith" / f"{NB}.ipynb", books["ex3"])
    disc = discover(subs, A, [NB], tmp_path / "work", roster=roster, known=KNOWN)
    by = {f.student_id: f for f in disc.found}
    why = {u.entry: u.reason for u in disc.unmatched}
    assert _accounted(disc) == {p.name + ("/" if p.is_dir() else "") for p in subs.iterdir()}
    assert sorted(by) == ["alice", "ana", "chidi", "jmaria", "liu", "mai"]
    assert by["alice"].entries == [newer.name + "/"]
    assert by["alice"].timestamp == datetime(2026, 10, 20, 22, 30)
    older = "alice+03_discrete_curves+2026-10-20 21:00:00.000000 UTC+aaaa/"
    assert why[older].startswith("an earlier submission of alice")
    assert why["alice+04_discrete_surfaces+2026-10-20 22:00:00.000000 UTC+cccc/"] == (
        "an exchange submission of 04_discrete_surfaces"
    )
    assert (
        "Moodle onlinetext submission of Liu Wei"
        in why["Liu Wei_102_assignsubmission_onlinetext_onlinetext.html"]
    )
    assert "matches no student of the roster" in why["Zoe Smith/"]
    assert "Canvas marks it late" in by["mai"].notes
    assert "graded discrete_curves-1.ipynb as discrete_curves.ipynb" in by["mai"].notes[1]
    assert by["liu"].files[NB].name.startswith("Liu Wei_102_")


def test_lms_names_need_a_roster(tmp_path, books):
    subs = tmp_path / "subs"
    _put(subs / "okaforchidi_5501_880101_discrete_curves.ipynb", books["ex3"])
    disc = discover(subs, A, [NB], tmp_path / "work", known=KNOWN)
    assert disc.found == [] and "give --roster" in disc.unmatched[0].reason


def test_class_zip_with_zips_inside_lms_times_and_a_bad_entry(tmp_path, books, roster):
    inner = _zip(tmp_path / "alice.zip", {f"{NB}.ipynb": books["ex3"]}).read_bytes()
    liu = "export/Liu Wei_102_assignsubmission_file_discrete_curves.ipynb"
    z = _zip(
        tmp_path / "class.zip",
        {
            "export/alice.zip": inner,  # a student's zip inside the class zip
            "export/Alice Martin/discrete_curves.ipynb": books["ex3"],  # and a second entry
            "export/quinn/discrete_curves.ipynb": books["ex3"],
            "export/quinn/discrete_curves.ipynb/oops.txt": "a file and a folder at once",
            liu: books["ex3"],
            "export/__MACOSX/._x": "",
            "../evil.ipynb": "{}",
        },
        times={liu: (2026, 10, 21, 8, 0, 0)},
    )
    disc = discover(z, A, [NB], tmp_path / "work", roster=roster, known=KNOWN)
    by = {f.student_id: f for f in disc.found}
    why = {u.entry: u.reason for u in disc.unmatched}
    assert not (tmp_path / "evil.ipynb").exists()
    assert "both a file and a folder" in by["quinn"].problem  # that student only
    assert by["alice"].files and not by["alice"].problem
    assert by["liu"].timestamp == parse_time("2026-10-21 08:00")
    assert "zip's file time" in by["liu"].timestamp_source
    # two entries name the same student: one is graded, the other reported
    graded = by["alice"].entries[0]
    other = ({"class.zip:export/alice.zip", "class.zip:export/Alice Martin/"} - {graded}).pop()
    assert "another submission of alice" in why[other]
    assert "system or hidden file" in why["class.zip:export/__MACOSX/"]
    assert any("unsafe path" in r for r in why.values())


def test_unpack_reports_instead_of_raising(tmp_path):
    z = _zip(tmp_path / "b.zip", {"a/x.ipynb": "{}", "a/x.ipynb/y": "", "a/z.ipynb": "{}"})
    dest, bad, _ = unpack(z, tmp_path / "out")
    assert (dest / "a" / "z.ipynb").is_file()
    assert len(bad) == 1 and "both a file and a folder" in bad[0][1]
    _put(tmp_path / "plain.zip", "not a zip")
    with pytest.raises(CourseError, match="not a readable zip file"):
        unpack(tmp_path / "plain.zip", tmp_path / "out2")


def test_discover_instructor_mistakes(tmp_path):
    with pytest.raises(CourseError, match="does not exist"):
        discover(tmp_path / "missing", A, [NB], tmp_path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(CourseError, match="no student folders"):
        discover(tmp_path / "empty", A, [NB], tmp_path)
    _put(tmp_path / "notazip.zip", "plain text")
    with pytest.raises(CourseError, match="neither a folder"):
        discover(tmp_path / "notazip.zip", A, [NB], tmp_path)


# ---------------------------------------------------------------------------------------------
# deadlines
# ---------------------------------------------------------------------------------------------


def test_late_policies():
    assert str(LatePolicy.parse("none")) == "none" and LatePolicy.parse(None).fraction(1e9) == 0
    p = LatePolicy.parse("10%/day, cap 50%")
    assert (p.percent, p.unit, p.cap) == (10.0, "day", 50.0)
    assert p.fraction(0) == 0 and p.fraction(-5) == 0
    assert p.fraction(1) == pytest.approx(0.1)  # a started day counts
    assert p.fraction(86400) == pytest.approx(0.1)
    assert p.fraction(86401) == pytest.approx(0.2)
    assert p.fraction(30 * 86400) == pytest.approx(0.5)  # the cap
    h = LatePolicy.parse("2%/hour")
    assert h.fraction(3.5 * 3600) == pytest.approx(0.08) and h.fraction(1e7) == 1.0
    with pytest.raises(CourseError, match="not understood"):
        LatePolicy.parse("ten percent")


def test_times_and_extensions():
    assert parse_time("2026-10-20 23:59 UTC") == datetime(2026, 10, 20, 23, 59)
    assert parse_time("2026-10-20 10:00:00.000000 UTC") == datetime(2026, 10, 20, 10, 0)
    assert parse_time("2026-10-21T01:00+02:00") == datetime(2026, 10, 20, 23, 0)
    assert parse_time("2026-10-20T23:00Z") == datetime(2026, 10, 20, 23, 0)
    assert parse_time("2026-10-21 00:30 Europe/Berlin") == datetime(2026, 10, 20, 22, 30)
    with pytest.raises(CourseError, match="is not a date and time"):
        parse_time("tomorrow")
    with pytest.raises(CourseError, match="unknown time zone 'Mars/Olympus'"):
        parse_time("2026-10-20 23:59 Mars/Olympus")
    assert parse_extension("48h") == timedelta(hours=48)
    assert parse_extension("1d12h") == timedelta(hours=36)
    assert parse_extension("90min") == timedelta(minutes=90)
    assert parse_extension("2026-10-25 12:00 UTC") == datetime(2026, 10, 25, 12)
    due = datetime(2026, 10, 20, 23, 59)
    policy = LatePolicy.parse("10%/day")
    late = lateness(datetime(2026, 10, 22, 5, 59), due, timedelta(hours=48), policy)
    assert late.seconds_late < 0 and late.fraction == 0  # within the extension
    late = lateness(datetime(2026, 10, 22, 9, 11), due, None, policy)
    assert late.hours_late == pytest.approx(33.2) and late.fraction == pytest.approx(0.2)
    assert lateness(None, due, None, policy).fraction == 0


def test_extensions_file(tmp_path, roster):
    term = TermSettings(tmp_path)
    _put(
        tmp_path / "ext.csv",
        "student_id,assignment,extension\nJosé María García,03_discrete_curves,48h\nmai,,2d\n",
    )
    notes = term.load_extensions(tmp_path / "ext.csv", roster.match)
    assert len(notes) == 2
    term.save()
    again = TermSettings(tmp_path)
    assert again.extension("jmaria", A) == timedelta(hours=48)
    assert again.extension("mai", "anything") == timedelta(days=2)
    _put(tmp_path / "bad.csv", "student_id,extension\nnobody,1d\n")
    with pytest.raises(CourseError, match="line 2: matches no student"):
        term.load_extensions(tmp_path / "bad.csv", roster.match)


# ---------------------------------------------------------------------------------------------
# one writer per output folder, files replaced whole
# ---------------------------------------------------------------------------------------------


def test_a_second_command_refuses_or_waits(tmp_path):
    with OutputLock(tmp_path, "grade 03_discrete_curves"):
        with pytest.raises(CourseError, match=r"in use by `ddg-course grade 03_discrete_curves`"):
            with OutputLock(tmp_path, "feedback 03_discrete_curves"):
                pass
        said, done = [], []

        def second():
            with OutputLock(tmp_path, "export", wait=True, log=said.append):
                done.append(time.monotonic())

        t = threading.Thread(target=second)
        t.start()
        time.sleep(1.0)
        released = time.monotonic()
        assert not done
    t.join(timeout=10)
    assert done and done[0] >= released and "waiting for" in said[0]


def test_atomic_writes_leave_no_partial_file(tmp_path):
    target = tmp_path / "grades.csv"
    atomic_write_text(target, "a,b\n1,2\n")
    atomic_write_text(target, "a,b\n3,4\n")
    assert target.read_text() == "a,b\n3,4\n"
    assert [p.name for p in tmp_path.iterdir()] == ["grades.csv"]


# ---------------------------------------------------------------------------------------------
# which manual grades still apply
# ---------------------------------------------------------------------------------------------


def test_answer_digests_decide_what_a_grader_must_look_at_again(tmp_path, books):
    answers = solution_ids(COURSE.source_notebooks(A))
    assert answers[NB] >= {"written_invariants", "written_scaling", "turning_angles"}
    first = _put(tmp_path / "a" / f"{NB}.ipynb", books["ex3"])
    nb = json.loads(books["ex3"])
    for cell in nb["cells"]:
        if cell["metadata"].get("nbgrader", {}).get("grade_id") == "written_scaling":
            cell["source"] = "A different answer."
        if cell["metadata"].get("nbgrader", {}).get("grade_id") == "written_invariants":
            cell["source"] = "".join(cell["source"]) + "   \n"  # trailing spaces only
    second = _put(tmp_path / "b" / f"{NB}.ipynb", json.dumps(nb))
    old = answer_digests({NB: first}, answers)
    new = answer_digests({NB: second}, answers)
    graded = [(NB, "written_invariants"), (NB, "written_scaling"), (NB, "test_turning_angles")]
    changed = changed_grades(old, new, graded, answers)
    assert changed == {(NB, "written_scaling"), (NB, "test_turning_angles")}
    assert changed_grades(old, old, graded, answers) == set()
    assert changed_grades(None, new, graded, answers) == set(graded)


def test_grade_refuses_an_output_folder_in_use(tmp_path, books, capsys):
    """Two graders on one output folder would lose each other's rows: the second refuses."""
    from ddglib.course.cli import main

    _put(tmp_path / "subs" / "alice" / f"{NB}.ipynb", books["ex3"])
    out = tmp_path / "out"
    with OutputLock(out, "grade 03_discrete_curves"):
        code = main(["grade", A, str(tmp_path / "subs"), "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{out} is in use by `ddg-course grade 03_discrete_curves` (process " in err
    assert "pass --wait to queue behind it" in err
    assert not (out / "grades.csv").exists()


def test_an_output_folder_of_the_earlier_format_keeps_its_rows(tmp_path):
    """A state without results (the first format) takes them from the tables of that time."""
    from ddglib.course.state import GradingState
    from ddglib.course.tables import write_tables

    _put(
        tmp_path / "logs" / f"state-{A}.json",
        json.dumps({"version": 1, "students": {"alice": {"fingerprint": "f", "status": "graded"}}}),
    )
    _put(
        tmp_path / "grades.csv",
        "student_id,assignment,score,max_score,auto_score,auto_max_score,manual_max_score,"
        "needs_manual_grading,status,message,notebook_auto_score,regrade_auto_score,flag\n"
        f"alice,{A},14,20,14,16,4,yes,graded,,14,14,\n",
    )
    _put(
        tmp_path / "tests.csv",
        "student_id,assignment,notebook,grade_id,kind,score,max_score,notebook_score,"
        "regrade_score,regrade_status,flag,regrade_message\n"
        f"alice,{A},{NB},test_turning_angles,auto,3,3,3,3,pass,,\n"
        f"alice,{A},{NB},test_turning_number,auto,0,2,0,0,fail,,wrong\n"
        f"alice,{A},{NB},written_scaling,manual,0,2,,,,,\n",
    )
    state = GradingState(tmp_path, A)
    assert not state.is_done("alice", "f")  # graded again by the next run
    row = write_tables(tmp_path)[A]["alice"].row
    assert (row["auto_score"], row["score"], row["needs_manual_grading"]) == ("3", "3", "yes")
    assert row["status"] == "graded"


def test_links_are_not_followed_and_class_zips_are_not_students(tmp_path, books):
    subs = tmp_path / "subs"
    secret = _put(tmp_path / "elsewhere" / f"{NB}.ipynb", books["ex3"])
    (subs / "mallory").mkdir(parents=True)
    (subs / "mallory" / f"{NB}.ipynb").symlink_to(secret)  # points at a file only graders read
    (subs / "trent").symlink_to(secret.parent, target_is_directory=True)
    _put(subs / "alice" / f"{NB}.ipynb", books["ex3"])
    _zip(
        subs / "export.zip",
        {f"{s}/{NB}.ipynb": books["ex3"] for s in ("bob", "carol", "dave")},
    )
    disc = discover(subs, A, [NB], tmp_path / "work", known=KNOWN)
    by = {f.student_id: f for f in disc.found}
    why = {u.entry: u.reason for u in disc.unmatched}
    assert by["mallory"].files == {}
    assert "a symbolic link, not followed: discrete_curves.ipynb" in by["mallory"].notes
    assert why["trent"] == "a symbolic link: not followed"
    assert why["export.zip"].startswith("a zip of several students' work: grade it on its own")


def test_an_nbgrader_course_folder_and_an_exchange_root(tmp_path, books):
    """Given the course folder (``submitted/`` inside) or the exchange root, the submissions are
    found where nbgrader keeps them."""
    course = tmp_path / "course"
    _put(course / "gradebook.db", "")
    _put(course / "submitted" / "alice" / A / f"{NB}.ipynb", books["ex3"])
    _put(course / "submitted" / "alice" / A / "timestamp.txt", "2026-10-20 20:00:00.000000 UTC")
    _put(course / "submitted" / "alice" / OTHER / f"{OTHER_NB}.ipynb", books["ex4"])
    _put(course / "source" / A / f"{NB}.ipynb", books["ex3"])
    disc = discover(course, A, [NB], tmp_path / "w1", known=KNOWN)
    assert [f.student_id for f in disc.found] == ["alice"] and not disc.unmatched
    assert disc.found[0].entries == ["submitted/alice/"]
    assert disc.found[0].timestamp == datetime(2026, 10, 20, 20, 0)
    exchange = tmp_path / "exchange"
    _put(exchange / "ddg" / "outbound" / A / f"{NB}.ipynb", books["ex3"])
    name = "bob+03_discrete_curves+2026-10-20 21:00:00.000000 UTC+0f0f0f0f0f0f"
    _put(exchange / "ddg" / "inbound" / name / f"{NB}.ipynb", books["ex3"])
    disc = discover(exchange, A, [NB], tmp_path / "w2", known=KNOWN)
    assert [f.student_id for f in disc.found] == ["bob"]
    assert disc.found[0].entries == [f"ddg/inbound/{name}/"]
    assert disc.found[0].timestamp_source == "the exchange folder's name"
