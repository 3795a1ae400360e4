"""The page a student gets instead of nbgrader's feedback when there is none to make.

A student who handed in nothing, or something that could not be graded (not a notebook, the
notebook of another assignment, a damaged zip), or whose grading was stopped, still finds a page
at ``feedback/<student>/<assignment>/<notebook>.html`` saying what happened, in words, with no
path of the grading machine in it. Everything shown is escaped.
"""

from __future__ import annotations

import html
import re

__all__ = ["problem_page", "scrub_paths"]

_TEXT = {
    "missing": "No notebook of this assignment was received from you.",
    "invalid": "Your submission could not be graded.",
    "timeout": "Grading your notebook took too long and was stopped.",
    "failed": "Your notebook could not be graded.",
}


def scrub_paths(text: str, roots) -> str:
    """``text`` with every path under one of ``roots`` (temporary grading folders) cut to its
    file name, so that no machine path reaches a student or the grade table."""
    for root in sorted({str(r) for r in roots if r}, key=len, reverse=True):
        text = re.sub(re.escape(root.rstrip("/")) + r"/[^\s'\"),;]*", _last_part, text)
        text = text.replace(root, "")
    return text


def _last_part(m: re.Match) -> str:
    return m.group(0).rstrip("/").rsplit("/", 1)[-1]


def problem_page(
    assignment: str,
    notebook: str,
    status: str,
    message: str,
    score: float,
    max_score: float,
    cells: list[dict] | None = None,
) -> str:
    rows = [c for c in cells or [] if c.get("notebook") == notebook and c.get("kind") == "auto"]
    table = ""
    if any(c.get("regrade_score") is not None for c in rows):
        items = "".join(
            f"<li>{html.escape(c['grade_id'])}: {c['score']:g} of {c['max_score']:g}"
            + (f" &mdash; {html.escape(c['regrade_message'])}" if c.get("regrade_message") else "")
            + "</li>\n"
            for c in rows
        )
        table = (
            "<p>Your functions were run again in a fresh process and the tests checked there "
            f"(the integrity regrade):</p>\n<ul>\n{items}</ul>\n"
        )
    text = _TEXT.get(status, "Feedback for this notebook could not be generated.")
    return (
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>"
        f"{html.escape(assignment)}: {html.escape(notebook)}</title></head><body>\n"
        f"<h1>{html.escape(assignment)} &mdash; {html.escape(notebook)}.ipynb</h1>\n"
        f"<p>{html.escape(text)}</p>\n<p>Details: {html.escape(message or 'none')}</p>\n"
        f"{table}<p>Score: {score:g} / {max_score:g}</p>\n</body></html>\n"
    )
