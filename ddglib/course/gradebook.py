"""Reading the output folder's gradebook quickly, and backing it up.

nbgrader's ``gradebook.db`` is SQLite. :func:`read_assignment` reads one assignment's
submissions with the standard library's ``sqlite3``, read-only, in milliseconds (nbgrader's own
API takes seconds to import): every graded cell's automatic and manual score, extra credit,
whether it still needs manual grading, the grader's comment, and the submission's time and
extension. Everything that *writes* the gradebook goes through nbgrader's API
(:mod:`.nbgrader_glue`), so the formgrader and ``ddg-course`` always agree.

:func:`backup` copies the gradebook (SQLite's online backup: safe while the formgrader has it
open) into ``OUT/backups/`` before a run changes grades already in it.
"""

from __future__ import annotations

import sqlite3
import time
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from pathlib import Path

__all__ = ["CellGrade", "SubmissionGrades", "read_assignment", "backup", "has_submissions"]

KEEP_BACKUPS = 30
_EPOCH = datetime(1970, 1, 1)


@dataclass
class CellGrade:
    notebook: str
    grade_id: str
    cell_type: str  # "code" (a test cell or a code answer) | "markdown" (a written answer)
    max_score: float
    auto_score: float | None
    manual_score: float | None
    extra_credit: float | None
    needs_manual_grade: bool
    comment: str = ""  # the grader's (manual) comment on this cell

    @property
    def score(self) -> float:
        """nbgrader's rule: the manual score overrides the automatic one; extra credit adds."""
        base = self.manual_score if self.manual_score is not None else (self.auto_score or 0.0)
        return float(base) + float(self.extra_credit or 0.0)


@dataclass
class SubmissionGrades:
    student_id: str
    timestamp: datetime | None
    extension: timedelta | None
    cells: dict[tuple[str, str], CellGrade] = field(default_factory=dict)


def _when(value) -> datetime | None:
    if value in (None, ""):
        return None
    if isinstance(value, datetime):
        return value
    try:
        return datetime.fromisoformat(str(value))
    except ValueError:
        return None


def _connect(db: Path) -> sqlite3.Connection:
    uri = Path(db).resolve().as_uri() + "?mode=ro"
    return sqlite3.connect(uri, uri=True, timeout=30)


def has_submissions(db: Path, assignment: str) -> bool:
    if not Path(db).exists():
        return False
    with _connect(db) as con:
        row = con.execute(
            "SELECT COUNT(*) FROM submitted_assignment sa JOIN assignment a "
            "ON sa.assignment_id = a.id WHERE a.name = ?",
            (assignment,),
        ).fetchone()
    return bool(row and row[0])


def read_assignment(
    db: Path, assignment: str
) -> tuple[datetime | None, dict[str, SubmissionGrades]]:
    """(the assignment's due date, each student's submission) from the gradebook ``db``."""
    if not Path(db).exists():
        return None, {}
    con = _connect(db)
    try:
        row = con.execute("SELECT duedate FROM assignment WHERE name = ?", (assignment,)).fetchone()
        if row is None:
            return None, {}
        due = _when(row[0])
        subs: dict[str, SubmissionGrades] = {}
        for sid, ts, ext in con.execute(
            "SELECT sa.student_id, sa.timestamp, sa.extension FROM submitted_assignment sa "
            "JOIN assignment a ON sa.assignment_id = a.id WHERE a.name = ?",
            (assignment,),
        ):
            extension = _when(ext)
            subs[sid] = SubmissionGrades(
                sid, _when(ts), (extension - _EPOCH) if extension is not None else None
            )
        for sid, nb, gid, ctype, max_score, auto, manual, extra, needs in con.execute(
            "SELECT sa.student_id, n.name, bc.name, gc.cell_type, gc.max_score, g.auto_score, "
            "g.manual_score, g.extra_credit, g.needs_manual_grade FROM grade g "
            "JOIN submitted_notebook sn ON g.notebook_id = sn.id "
            "JOIN submitted_assignment sa ON sn.assignment_id = sa.id "
            "JOIN assignment a ON sa.assignment_id = a.id "
            "JOIN base_cell bc ON g.cell_id = bc.id "
            "JOIN grade_cells gc ON gc.id = bc.id "
            "JOIN notebook n ON sn.notebook_id = n.id WHERE a.name = ?",
            (assignment,),
        ):
            subs[sid].cells[(nb, gid)] = CellGrade(
                nb, gid, ctype, float(max_score), auto, manual, extra, bool(needs)
            )
        for sid, nb, cid, text in con.execute(
            "SELECT sa.student_id, n.name, bc.name, c.manual_comment FROM comment c "
            "JOIN submitted_notebook sn ON c.notebook_id = sn.id "
            "JOIN submitted_assignment sa ON sn.assignment_id = sa.id "
            "JOIN assignment a ON sa.assignment_id = a.id "
            "JOIN base_cell bc ON c.cell_id = bc.id "
            "JOIN notebook n ON sn.notebook_id = n.id WHERE a.name = ?",
            (assignment,),
        ):
            cell = subs[sid].cells.get((nb, cid))
            if cell is not None and text:
                cell.comment = text
        return due, subs
    finally:
        con.close()


def backup(db: Path, folder: Path, label: str) -> Path:
    """Copy the gradebook ``db`` to ``folder/gradebook-<label>-<time>.db``; keep the newest 30."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    target = folder / f"gradebook-{label}-{stamp}.db"
    n = 1
    while target.exists():
        n += 1
        target = folder / f"gradebook-{label}-{stamp}-{n}.db"
    src = sqlite3.connect(Path(db).resolve().as_uri() + "?mode=ro", uri=True, timeout=30)
    dst = sqlite3.connect(target)
    try:
        src.backup(dst)
    finally:
        dst.close()
        src.close()
    old = sorted(folder.glob("gradebook-*.db"), key=lambda p: p.stat().st_mtime)
    for p in old[:-KEEP_BACKUPS]:
        p.unlink(missing_ok=True)
    return target
