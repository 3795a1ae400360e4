"""``ddg-course feedback``: make the students' feedback pages again, after grading by hand.

The pages come from the autograded notebooks and the gradebook of the output folder, so they
show what graders entered in nbgrader's formgrader (scores of written answers, comments) next to
the automatic results. Each page is made by :func:`~ddglib.course.feedback.publish_feedback`,
the kit's one way of making feedback (hidden tests kept out). The tables are written again
afterwards, so ``grades.csv`` shows the manual scores too.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .layout import Course, CourseError
from .state import GradingState, OutputLock
from .tables import write_tables

__all__ = ["regenerate_feedback"]


def regenerate_feedback(
    course: Course,
    assignment: str,
    out: Path,
    *,
    students: list[str] | None = None,
    wait: bool = False,
    progress: bool | None = None,
    log=print,
) -> dict:
    """Publish the feedback of every graded student (or of ``students``) of ``assignment``.

    Returns ``{"published": [...], "notes": {student: [...]}, "rows": {student: Composed}}``.
    """
    from tqdm.auto import tqdm

    from . import notebooks as nbs
    from .feedback import publish_feedback

    out = Path(out)
    course.require(assignment)
    state_file = out / "logs" / f"state-{assignment}.json"
    if not state_file.exists():
        raise CourseError(f"{assignment} has not been graded into {out} yet")
    with OutputLock(out, f"feedback {assignment}", wait=wait, log=log):
        state = GradingState(out, assignment)
        graded = [
            sid
            for sid, rec in sorted(state.students.items())
            if rec.get("result", {}).get("in_gradebook")
            and (out / "autograded" / sid / assignment).is_dir()
        ]
        if students:
            unknown = sorted(set(students) - set(state.students))
            if unknown:
                raise CourseError(f"--student: {', '.join(unknown)} not graded into {out}")
            graded = [s for s in graded if s in set(students)]
        secrets: set[str] = set()
        sources = [*(out / "source" / assignment).glob("*.ipynb")]
        for p in sources + course.source_notebooks(assignment):
            secrets |= nbs.secret_lines(nbs.read(p))["hidden test"]
        notes = {}
        bar = tqdm(graded, desc=f"feedback {assignment}", unit="student", file=sys.stderr,
                   disable=not (sys.stderr.isatty() if progress is None else progress))  # fmt: skip
        for sid in bar:
            said = publish_feedback(out, assignment, sid, sorted(secrets))
            if said:
                notes[sid] = said
                log(f"{sid}: {'; '.join(said)}")
        rows = write_tables(out).get(assignment, {})
    return {"published": graded, "notes": notes, "rows": rows}
