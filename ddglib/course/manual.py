"""Manual grades across regrades: which ones still apply to the work being graded again.

A grader's work on a cell (a manual score, extra credit, a comment) was given for the answer as
it was then. When a student is graded again (a fixed test, a regrade request, a new hand-in),
:func:`changed_grades` compares a digest of every answer cell, as graded before and as handed in
now, by content:

* the answer cell of a written answer (or a manually graded code answer) is unchanged: its score
  and comment are kept as they are;
* it changed: the old score and comment are kept, and the cell is marked as needing manual
  grading again (``grades.csv`` flags it ``answer changed, grade again``) until a grader looks;
* a manual score on a test cell (an override in the formgrader) depends on every answer cell of
  its notebook.

Nothing a grader entered is ever dropped, and the gradebook is backed up before every run that
changes grades already in it (:func:`~ddglib.course.gradebook.backup`).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

__all__ = ["answer_digests", "changed_grades", "solution_ids"]


def _source(cell: dict) -> str:
    src = cell.get("source", "")
    return src if isinstance(src, str) else "".join(src)


def _canonical(text: str) -> str:
    """Line endings and trailing spaces do not make an answer different."""
    return "\n".join(line.rstrip() for line in text.replace("\r\n", "\n").split("\n")).strip()


def _meta(cell: dict) -> dict:
    meta = cell.get("metadata", {}) if isinstance(cell, dict) else {}
    return (meta.get("nbgrader") or {}) if isinstance(meta, dict) else {}


def solution_ids(source_notebooks: list[Path]) -> dict[str, set[str]]:
    """notebook name -> grade ids of its answer (solution) cells, from the source notebooks."""
    out = {}
    for path in source_notebooks:
        nb = json.loads(Path(path).read_text(encoding="utf-8"))
        out[Path(path).stem] = {
            _meta(c)["grade_id"]
            for c in nb.get("cells", [])
            if _meta(c).get("solution") and _meta(c).get("grade_id")
        }
    return out


def answer_digests(notebooks: dict[str, Path], answers: dict[str, set[str]]) -> dict[str, str]:
    """``"<notebook>/<grade_id>"`` -> digest of each answer cell of the submitted notebooks."""
    out = {}
    for name, path in notebooks.items():
        try:
            nb = json.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, ValueError, UnicodeDecodeError):
            continue
        wanted = answers.get(name, set())
        for cell in nb.get("cells", []) if isinstance(nb, dict) else []:
            gid = _meta(cell).get("grade_id")
            if gid in wanted:
                digest = hashlib.sha256(_canonical(_source(cell)).encode()).hexdigest()
                out[f"{name}/{gid}"] = digest[:24]
    return out


def changed_grades(
    old: dict[str, str] | None,
    new: dict[str, str],
    graded: list[tuple[str, str]],
    answers: dict[str, set[str]],
) -> set[tuple[str, str]]:
    """The graded cells ``(notebook, grade_id)`` whose answer differs between ``old`` and ``new``.

    ``old`` None (nothing known about the earlier answers) counts every cell as changed, so that
    a kept score is always looked at again rather than trusted blindly.
    """
    out = set()
    for nb, gid in graded:
        if gid in answers.get(nb, set()):
            keys = [f"{nb}/{gid}"]
        else:  # a test cell: its score depends on every answer of the notebook
            keys = [f"{nb}/{a}" for a in sorted(answers.get(nb, set()))]
        if old is None or any(old.get(k) != new.get(k) for k in keys):
            out.add((nb, gid))
    return out
