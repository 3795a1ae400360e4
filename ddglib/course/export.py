"""``ddg-course export``: the course's final grades, for the instructor and for the LMS.

From every assignment graded into an output folder (automatic, manual and late penalties
included, exactly the ``score`` of ``grades.csv``) and the roster, three files:

``final-grades.csv``
    one row per student (the roster's order, then anyone graded who is not on it): id, name,
    e-mail, each assignment's score, the total, the maximum, the percentage, and what is still
    open (answers waiting for a grader, flags, missing work).
``canvas-grades.csv``
    Canvas's gradebook import format (Grades, Import): ``Student, ID, SIS User ID, SIS Login ID,
    Section``, one column per assignment and a ``Points Possible`` row. ``ID`` is the roster's
    ``lms_id`` (Canvas's user id), ``SIS User ID`` its ``sis_user_id`` or else the student id.
    A column that matches no Canvas assignment becomes a new one on import; to fill an existing
    one, name the column as Canvas's export does (``Exercise 3 (12345)``) with ``--lms-name``.
``moodle-grades.csv``
    for Moodle's gradebook import (Grades, Import, CSV file): ``First name, Last name, ID number,
    Email address`` and one column per assignment; map ``Email address`` (or ``ID number``) to
    the user and each column to its grade item.

The output folder's ``grades.csv`` is never written: the exports go to their own folder
(``OUT/export`` by default).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from .layout import CourseError
from .state import OutputLock, all_states, atomic_write_text
from .tables import MISSING, class_rows

__all__ = ["export_grades", "FILES"]

FILES = ("final-grades.csv", "canvas-grades.csv", "moodle-grades.csv")


def _num(x: float) -> str:
    return f"{round(float(x), 2):g}"


def _text(rows: list[list[str]]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue()


def export_grades(
    out: Path,
    dest: Path | None = None,
    *,
    roster=None,
    assignments: list[str] | None = None,
    lms_names: dict[str, str] | None = None,
    wait: bool = False,
) -> dict:
    """Write the three files into ``dest`` (default ``out/export``); return what was written.

    The result has ``files`` (paths), ``table`` (the final rows as dicts) and ``open`` (notes on
    grading that is not finished).
    """
    out = Path(out)
    dest = Path(dest) if dest else out / "export"
    if not all_states(out):
        raise CourseError(f"nothing has been graded into {out} (no logs/state-*.json)")
    with OutputLock(out, "export", wait=wait):
        return _export(out, dest, roster, assignments, lms_names)


def _export(out: Path, dest: Path, roster, assignments, lms_names) -> dict:
    states = all_states(out)
    names = sorted(states) if not assignments else list(assignments)
    unknown = [a for a in names if a not in states]
    if unknown:
        raise CourseError(
            f"{', '.join(unknown)} not graded into {out} (graded: {', '.join(sorted(states))})"
        )
    rows = class_rows(out, {a: states[a] for a in names})
    maxima = {}
    for a in names:
        res = next(iter(states[a].students.values()), {}).get("result", {})
        maxima[a] = float(res.get("auto_max_score", 0)) + float(res.get("manual_max_score", 0))
    ids: list[str] = list(roster.ids()) if roster is not None else []
    for a in names:
        ids += [sid for sid in rows[a] if sid not in ids]
    table, open_items = [], []
    for sid in ids:
        student = roster.get(sid) if roster is not None else None
        line = {
            "student_id": sid,
            "name": student.display_name if student else "",
            "email": student.email if student else "",
        }
        total, todo = 0.0, []
        for a in names:
            c = rows[a].get(sid)
            if c is None:
                line[a] = "0"
                todo.append(f"{a}: nothing handed in")
                continue
            line[a] = _num(c.score)
            total += c.score
            r = c.row
            if r["status"] == MISSING:
                todo.append(f"{a}: nothing handed in")
            elif r["status"] != "graded":
                todo.append(f"{a}: {r['status']}")
            if r["needs_manual_grading"] == "yes":
                todo.append(f"{a}: answers to grade by hand")
            if r["flag"]:
                todo.append(f"{a}: flagged ({r['flag'][:80]})")
            if float(r["late_penalty"] or 0):
                todo.append(f"{a}: late, -{r['late_penalty']}")
        best = sum(maxima.values())
        line["total"] = _num(total)
        line["max_total"] = _num(best)
        line["percent"] = _num(100 * total / best) if best else "0"
        line["notes"] = "; ".join(todo)
        if student is None and roster is not None:
            line["notes"] = "; ".join(["not in the roster", *todo])
        table.append(line)
        for t in todo:
            if "grade by hand" in t or "flagged" in t:
                open_items.append(f"{sid}: {t}")

    dest.mkdir(parents=True, exist_ok=True)
    header = ["student_id", "name", "email", *names, "total", "max_total", "percent", "notes"]
    final = [header] + [[line[h] for h in header] for line in table]
    column = {a: (lms_names or {}).get(a, a) for a in names}

    canvas = [["Student", "ID", "SIS User ID", "SIS Login ID", "Section", *column.values()]]
    canvas.append(["Points Possible", "", "", "", "", *[_num(maxima[a]) for a in names]])
    moodle = [["First name", "Last name", "ID number", "Email address", *column.values()]]
    for line in table:
        student = roster.get(line["student_id"]) if roster is not None else None
        extra = student.extra if student else {}
        first, last = student.split_name() if student else ("", "")
        sortable = f"{last}, {first}" if first else last or line["student_id"]
        canvas.append(
            [
                sortable,
                student.lms_id if student else "",
                extra.get("sis_user_id", line["student_id"]),
                extra.get("sis_login_id", ""),
                extra.get("section", ""),
                *[line[a] for a in names],
            ]
        )
        moodle.append(
            [
                first,
                last,
                extra.get("id_number", line["student_id"]),
                student.email if student else "",
                *[line[a] for a in names],
            ]
        )
    paths = {}
    for name, content in zip(FILES, (final, canvas, moodle), strict=True):
        paths[name] = dest / name
        atomic_write_text(paths[name], _text(content))
    return {"files": paths, "table": table, "open": open_items, "assignments": names}
