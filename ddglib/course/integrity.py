"""Putting nbgrader's scores and the integrity regrade together, per test cell.

For every automatically graded cell, :func:`combine` decides the score the student gets:

* both ran: the **lower** of the two; when they differ the cell is *flagged* (the flag names the
  cell and both scores, and the regrade's message says what failed outside the notebook);
* the notebook never ran the cell (its kernel died earlier, or nbgrader could not grade the
  submission at all): the regrade's score, so a crash costs only what could not be earned;
* the regrade could not replay the cell for a reason the submission cannot cause
  (``unavailable``: the worker never came up, a test needs what the regrade cannot send):
  nbgrader's score, and the cell is flagged **needs review**, never kept silently;
* the instructor skipped the cell in ``regrade.toml`` (``skipped``): nbgrader's score, a note.

Whatever the student's code does to the regrade (kill, hang or crash its worker, send what the
grader cannot read) scores the cells concerned 0 there (``fail``), so the lower score is kept.

:func:`apply_to_gradebook` writes the decided scores into the student's gradebook (and marks the
notebook *flagged* for nbgrader's formgrader), and :func:`annotate_notebook` adds a short note to
each such cell of the autograded notebook, so that the feedback tells the student what happened.
"""

from __future__ import annotations

import contextlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import nbformat

from . import notebooks as nbs
from .regrade import RegradeResult

__all__ = [
    "CellVerdict",
    "Combined",
    "combine",
    "read_kernel_status",
    "apply_to_gradebook",
    "annotate_notebook",
]

_EPS = 1e-9


@dataclass
class CellVerdict:
    notebook: str
    grade_id: str
    max_score: float
    score: float
    notebook_score: float | None  # None: the notebook did not run the cell
    regrade_score: float | None  # None: not regraded
    regrade_status: str  # "pass" | "fail" | "unavailable" | "skipped" | "off"
    flag: bool = False  # the two scores disagree
    source: str = "both"  # "both" | "regrade" | "notebook" | "none"
    message: str = ""
    review: str = ""  # why the instructor should look at this cell (flagged "needs review")
    images: list[str] = field(default_factory=list)  # the regrade's pictures of the error


@dataclass
class Combined:
    cells: list[CellVerdict] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def flagged(self) -> list[CellVerdict]:
        return [c for c in self.cells if c.flag]

    @property
    def to_review(self) -> list[CellVerdict]:
        return [c for c in self.cells if c.review]

    def flag_text(self) -> str:
        """The grades.csv flag: which tests disagreed, with both scores; which need review."""
        parts = []
        disagree = [
            f"{c.grade_id} (notebook {_pts(c.notebook_score)}, regrade {_pts(c.regrade_score)} "
            f"of {c.max_score:g})"
            for c in self.flagged
        ]
        if disagree:
            parts.append("regrade disagrees: " + "; ".join(disagree))
        review = [f"{c.grade_id} ({c.review})" for c in self.to_review]
        if review:
            parts.append("needs review: " + "; ".join(review))
        return " | ".join(parts)

    def score(self) -> float:
        return sum(c.score for c in self.cells)

    def notebook_score(self) -> float:
        return sum(c.notebook_score or 0.0 for c in self.cells)

    def regrade_score(self) -> float | None:
        if all(c.regrade_score is None for c in self.cells):
            return None
        return sum(c.regrade_score or 0.0 for c in self.cells)

    def to_dict(self) -> dict:
        return asdict(self)


def read_kernel_status(path: Path) -> dict:
    """What :class:`ddglib.course.kernel.SandboxedExecute` recorded: notebook -> death."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return dict(data.get("notebooks", {}))


def combine(
    auto_max: dict[tuple[str, str], float],
    notebook: dict[tuple[str, str], float] | None,
    regrade: RegradeResult | None,
    deaths: dict | None = None,
) -> Combined:
    """Decide each automatically graded cell's score (see the module docstring).

    ``auto_max`` maps ``(notebook, grade_id)`` of every test cell to its points; ``notebook``
    holds nbgrader's scores (None when nbgrader could not grade the submission); ``deaths`` is
    :func:`read_kernel_status`.
    """
    deaths = deaths or {}
    reg = regrade.by_id() if regrade is not None else {}
    out = Combined()
    if regrade is not None:
        out.notes += regrade.notes
    for (nb, gid), points in auto_max.items():
        death = deaths.get(nb) or {}
        not_run = notebook is None or gid in death.get("not_run", [])
        n = None if not_run else float((notebook or {}).get((nb, gid), 0.0))
        r_cell = reg.get((nb, gid))
        review = ""
        if r_cell is None:
            r, status, msg = None, "off", ""
            if regrade is not None:  # the regrade ran but has nothing for this cell
                r, status, msg = None, "unavailable", "the regrade has no result for this cell"
                review = "not regraded"
        elif r_cell.status in ("unavailable", "skipped"):
            r, status, msg = None, r_cell.status, r_cell.message
            if r_cell.status == "unavailable":
                review = f"not regraded: {r_cell.review or r_cell.message}"[:300]
        else:
            r, status, msg = float(r_cell.score), r_cell.status, r_cell.message
            review = r_cell.review[:300]
        v = CellVerdict(nb, gid, float(points), 0.0, n, r, status, message=msg, review=review)
        if r_cell is not None:
            v.images = list(r_cell.images)
        if n is None and r is None:
            v.score, v.source = 0.0, "none"
        elif n is None:
            v.score, v.source = r, "regrade"
        elif r is None:
            v.score, v.source = n, "notebook"
        else:
            v.score = min(n, r)
            v.flag = abs(n - r) > _EPS and gid != death.get("grade_id")
        out.cells.append(v)
    unavailable = [c.grade_id for c in out.cells if c.regrade_status == "unavailable"]
    if unavailable:
        out.notes.append(
            f"not regraded (nbgrader's score stands, flagged for review): {', '.join(unavailable)}"
        )
    skipped = [c.grade_id for c in out.cells if c.regrade_status == "skipped"]
    if skipped:
        out.notes.append(f"not regraded (regrade.toml skips them): {', '.join(skipped)}")
    return out


def _pts(x: float | None) -> str:
    return "-" if x is None else f"{x:g}"


def apply_to_gradebook(db: Path, assignment: str, student: str, combined: Combined) -> bool:
    """Write the decided scores into ``db`` (creating the submission if nbgrader dropped it).

    Returns False when the gradebook has no such assignment. Flagged notebooks get nbgrader's
    ``flagged`` mark, which the formgrader shows.
    """
    from nbgrader.api import Gradebook, MissingEntry

    with Gradebook("sqlite:///" + str(Path(db).resolve())) as gb:
        try:
            gb.find_assignment(assignment)
        except MissingEntry:
            return False
        try:
            gb.find_submission(assignment, student)
        except MissingEntry:
            gb.update_or_create_student(student)
            gb.add_submission(assignment, student)
        by_nb: dict[str, list[CellVerdict]] = {}
        for c in combined.cells:
            by_nb.setdefault(c.notebook, []).append(c)
        for nb_name, cells in by_nb.items():
            try:
                sub_nb = gb.find_submission_notebook(nb_name, assignment, student)
            except MissingEntry:
                continue
            for c in cells:
                with contextlib.suppress(MissingEntry):
                    grade = gb.find_grade(c.grade_id, nb_name, assignment, student)
                    if grade.auto_score is None or abs(float(grade.auto_score) - c.score) > _EPS:
                        grade.auto_score = c.score
            if any(c.flag or c.review for c in cells):
                sub_nb.flagged = True
        gb.db.commit()
    return True


def _note_for(c: CellVerdict) -> str | None:
    """The note added under a test cell of the autograded notebook (what the formgrader shows)."""
    pts = f"{c.score:g} of {c.max_score:g} points"
    if c.source == "regrade":
        verdict = "passed" if c.regrade_status == "pass" else f"failed: {c.message}"
        return (
            "Integrity regrade: this cell did not run in the notebook; its tests ran on the "
            f"student's functions in a fresh process and {verdict} ({pts})."
        )
    if c.flag and c.regrade_score is not None and c.notebook_score is not None:
        if c.regrade_score < c.notebook_score:
            return (
                "Integrity regrade: these tests passed in the notebook but failed when the "
                f"student's functions ran on their own in a fresh process: {c.message} The cell "
                f"scores the lower result, {pts}."
            )
        return (
            "Integrity regrade: these tests passed when the student's functions ran in a fresh "
            f"process but failed in the notebook. The cell scores the lower result, {pts}."
        )
    if c.review:
        return f"Integrity regrade: needs review ({c.review}); nbgrader's score stands ({pts})."
    return None


def annotate_notebook(path: Path, combined: Combined) -> int:
    """Add each flagged or regrade-scored cell's note to the autograded notebook ``path``."""
    path = Path(path)
    nb = nbs.read(path)
    verdicts = {c.grade_id: c for c in combined.cells if c.notebook == path.stem}
    n = 0
    for cell in nbs.graded_cells(nb):
        c = verdicts.get(nbs.nbgrader_meta(cell).get("grade_id"))
        note = _note_for(c) if c is not None else None
        if note and cell.cell_type == "code":
            cell.setdefault("outputs", []).append(
                nbformat.v4.new_output("stream", name="stdout", text=note + "\n")
            )
            n += 1
    if n:
        nbs.write(nb, path)
    return n
