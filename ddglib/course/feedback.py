"""The feedback pages a student receives, made from the autograded notebook and the gradebook.

:func:`publish_feedback` is the one way the kit makes them (``ddg-course grade`` after each
student): nbgrader's ``generate_feedback`` (hidden test code already removed by
:class:`~ddglib.course.preprocessors.HideHiddenTests`), then a last check that no page shows a
line of a hidden test; a page that does is withheld.
"""

from __future__ import annotations

from pathlib import Path

from . import nbgrader_glue as glue
from . import notebooks as nbs

__all__ = ["publish_feedback"]


def publish_feedback(
    course_dir: Path, assignment: str, student_id: str, secret_hidden: list[str]
) -> list[str]:
    """Make ``course_dir/feedback/<student_id>/<assignment>/*.html``; return notes for the grades.

    ``secret_hidden`` are the lines of the hidden tests (:func:`~.notebooks.secret_lines`).
    """
    course_dir = Path(course_dir)
    notes = []
    fb = course_dir / "feedback" / student_id / assignment
    ok = glue.feedback(course_dir, assignment, student_id, logfile=course_dir / "feedback.log")
    if not ok or not fb.is_dir():
        return ["feedback could not be generated"]
    for page in fb.glob("*.html"):
        text = nbs.visible_text(page)
        if any(s in text for s in secret_hidden):
            page.unlink()
            notes.append(f"feedback {page.name} withheld: it showed hidden test code")
    return notes
