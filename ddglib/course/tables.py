"""``grades.csv``, ``tests.csv`` and ``unmatched.csv``: what the output folder tells the instructor.

They are made, for every assignment graded into the folder, from the grading state
(``OUT/logs/state-*.json``: the automatic results, statuses, submission times) and the
gradebook (what graders entered: manual scores, extra credit, comments; the due date and
extensions), and rewritten whole after every change, atomically. They are never read back, so
editing them, or a tool that overwrites them, loses nothing: the next ``ddg-course`` command
writes them again.

A row's scores: ``auto_score`` is the test cells' points (a grader's override of a test cell in
the formgrader counts instead of the automatic score), ``manual_score`` the written answers'
points, ``late_penalty`` what the late policy takes off, and
``score = auto_score + manual_score - late_penalty`` (never below zero).
``needs_manual_grading`` is ``yes`` while any answer still waits for a grader.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

from .deadlines import LatePolicy, TermSettings, format_time, lateness
from .gradebook import SubmissionGrades, read_assignment
from .state import GradingState, all_states, atomic_write_text

__all__ = [
    "GRADES_COLUMNS",
    "TESTS_COLUMNS",
    "UNMATCHED_COLUMNS",
    "STATUSES",
    "compose",
    "class_rows",
    "write_tables",
]

# status values of a row of grades.csv
GRADED = "graded"  # autograded; written answers may still await manual grading
MISSING = "missing"  # nothing of the assignment handed in (a roster student, or an empty folder)
INVALID = "invalid"  # not gradable: not a notebook, another assignment's notebook, a bad zip entry
TIMEOUT = "timeout"  # grading took longer than the student's time limit and was stopped
FAILED = "failed"  # nbgrader could not grade the submission (the regrade scored it)
KERNEL_DIED = "kernel-died"  # the kernel died (os._exit, a crash, a limit): later cells regraded
STATUSES = (GRADED, MISSING, INVALID, TIMEOUT, FAILED, KERNEL_DIED)

GRADES_COLUMNS = [
    "student_id",
    "assignment",
    "score",
    "max_score",
    "auto_score",
    "manual_score",
    "late_penalty",
    "auto_max_score",
    "manual_max_score",
    "needs_manual_grading",
    "status",
    "message",
    "submitted_at",
    "due",
    "hours_late",
    "notebook_auto_score",
    "regrade_auto_score",
    "flag",
    "submission",
]
TESTS_COLUMNS = [
    "student_id",
    "assignment",
    "notebook",
    "grade_id",
    "kind",
    "score",
    "max_score",
    "auto_score",
    "manual_score",
    "needs_manual_grade",
    "comment",
    "notebook_score",
    "regrade_score",
    "regrade_status",
    "flag",
    "regrade_message",
]
UNMATCHED_COLUMNS = ["assignment", "entry", "reason", "source"]
ANSWER_CHANGED = "answer changed, grade again"


def _num(x) -> str:
    return "" if x is None or x == "" else f"{round(float(x), 4):g}"


def _parse_time(text) -> datetime | None:
    if not text:
        return None
    try:
        return datetime.fromisoformat(str(text))
    except ValueError:
        return None


@dataclass
class Composed:
    row: dict
    tests: list[dict]
    score: float
    max_score: float


def compose(
    student_id: str,
    assignment: str,
    result: dict,
    sub: SubmissionGrades | None,
    due: datetime | None,
    extension,
    policy: LatePolicy,
) -> Composed:
    """One student's row of grades.csv and rows of tests.csv (see the module docstring)."""
    use_gradebook = sub is not None and bool(result.get("in_gradebook"))
    auto = manual = 0.0
    needs = False
    again = []
    tests = []
    for c in result.get("cells", []):
        g = sub.cells.get((c["notebook"], c["grade_id"])) if use_gradebook else None
        kind = c.get("kind", "auto")
        decided = float(c.get("score") or 0.0)
        if g is None:
            score, auto_part, manual_score = decided, decided, None
            cell_needs, comment = bool(c.get("needs_manual_grade")), ""
        else:
            manual_score = g.manual_score
            auto_part = decided if kind == "auto" else g.auto_score
            base = manual_score if manual_score is not None else (auto_part or 0.0)
            score = float(base) + float(g.extra_credit or 0.0)
            cell_needs, comment = g.needs_manual_grade, g.comment
            if cell_needs and (manual_score is not None or g.extra_credit is not None):
                again.append(f"{c['grade_id']} (kept {score:g} of {float(c['max_score']):g})")
        needs = needs or cell_needs
        if kind == "auto":
            auto += score
        else:
            manual += score
        flag = c.get("flag", "")
        if g is not None and cell_needs and manual_score is not None:
            flag = ANSWER_CHANGED
        tests.append(
            {
                "student_id": student_id,
                "assignment": assignment,
                "notebook": c["notebook"],
                "grade_id": c["grade_id"],
                "kind": kind,
                "score": _num(score),
                "max_score": _num(c["max_score"]),
                "auto_score": _num(auto_part),
                "manual_score": _num(manual_score),
                "needs_manual_grade": "yes" if cell_needs else "no",
                "comment": comment,
                "notebook_score": _num(c.get("notebook_score")),
                "regrade_score": _num(c.get("regrade_score")),
                "regrade_status": c.get("regrade_status", ""),
                "flag": flag,
                "regrade_message": c.get("regrade_message", ""),
            }
        )
    max_score = float(result.get("auto_max_score", 0.0)) + float(
        result.get("manual_max_score", 0.0)
    )
    submitted = _parse_time(result.get("submitted_at"))
    ext = extension if extension is not None else (sub.extension if sub is not None else None)
    late = lateness(submitted, due, ext, policy)
    penalty = min(auto + manual, late.fraction * max_score)
    messages = [result.get("message", "")]
    if due is not None and submitted is None and result.get("status") not in (MISSING, INVALID):
        messages.append("no submission time known: counted as on time")
    flags = [result.get("flag", "")]
    if again:
        flags.append(f"{ANSWER_CHANGED}: " + ", ".join(again))
    score = auto + manual - penalty
    row = {
        "student_id": student_id,
        "assignment": assignment,
        "score": _num(score),
        "max_score": _num(max_score),
        "auto_score": _num(auto),
        "manual_score": _num(manual),
        "late_penalty": _num(penalty),
        "auto_max_score": _num(result.get("auto_max_score", 0.0)),
        "manual_max_score": _num(result.get("manual_max_score", 0.0)),
        "needs_manual_grading": "yes" if needs else "no",
        "status": result.get("status", ""),
        "message": "; ".join(m for m in messages if m),
        "submitted_at": format_time(submitted),
        "due": format_time(late.due),
        "hours_late": _num(round(late.hours_late, 2)) if submitted and late.due else "",
        "notebook_auto_score": _num(result.get("notebook_auto_score")),
        "regrade_auto_score": _num(result.get("regrade_auto_score")),
        "flag": "; ".join(f for f in flags if f),
        "submission": "; ".join(result.get("entries", [])),
    }
    return Composed(row, tests, score, max_score)


def class_rows(out: Path, states: dict[str, GradingState] | None = None) -> dict[str, dict]:
    """assignment -> {student_id: :class:`Composed`} for every assignment graded into ``out``."""
    out = Path(out)
    states = all_states(out) if states is None else states
    term = TermSettings(out)
    result = {}
    for a, st in sorted(states.items()):
        due, subs = read_assignment(out / "gradebook.db", a)
        due = due or term.due_date(a)
        policy = term.policy(a)
        rows = {}
        for sid in sorted(st.students):
            rec = st.students[sid].get("result")
            if not rec:
                continue
            rows[sid] = compose(sid, a, rec, subs.get(sid), due, term.extension(sid, a), policy)
        result[a] = rows
    return result


def _csv_text(columns: list[str], rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    return buf.getvalue()


def write_tables(out: Path) -> dict[str, dict]:
    """Rewrite ``grades.csv``, ``tests.csv`` and ``unmatched.csv`` of ``out``; return the rows."""
    out = Path(out)
    states = all_states(out)
    rows = class_rows(out, states)
    grades = [c.row for a in sorted(rows) for c in rows[a].values()]
    tests = [t for a in sorted(rows) for c in rows[a].values() for t in c.tests]
    unmatched = [
        {
            "assignment": a,
            "entry": u.get("entry", ""),
            "reason": u.get("reason", ""),
            "source": u.get("source", ""),
        }
        for a, st in sorted(states.items())
        for u in st.unmatched
    ]
    atomic_write_text(out / "grades.csv", _csv_text(GRADES_COLUMNS, grades))
    atomic_write_text(out / "tests.csv", _csv_text(TESTS_COLUMNS, tests))
    atomic_write_text(out / "unmatched.csv", _csv_text(UNMATCHED_COLUMNS, unmatched))
    return rows
