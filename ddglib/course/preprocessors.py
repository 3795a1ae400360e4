"""Preprocessors that fix two nbgrader pitfalls; the course's nbgrader_config.py names them.

* :class:`QuietOverwriteCells` replaces nbgrader's ``OverwriteCells`` during autograding. nbgrader
  stores each test cell *with* its hidden tests, but students receive it *without* them, so every
  cell holding hidden tests logs "checksum has changed" for every student (nbgrader issue #1961).
  This subclass stays quiet when the only difference is the hidden-test region and still warns,
  in plain words, when a student edited a locked cell (which nbgrader then restores).
* :class:`HideHiddenTests` runs last when nbgrader's own ``generate_feedback`` makes feedback
  (``ddg-course`` makes its pages with :mod:`ddglib.course.feedback` instead). nbgrader's feedback
  HTML shows the autograded notebook, hidden tests included (issues #917, #1363); this
  preprocessor removes every hidden-test region from the cell sources, and, as the kit's own
  pages do, every output of a cell with hidden tests and of every cell after the first one
  (student code may print what it saw of a hidden test, then or later), and sanitizes the rest
  (:func:`ddglib.course.sanitize.sanitize_notebook`).
"""

from __future__ import annotations

from nbgrader import utils
from nbgrader.preprocessors import NbGraderPreprocessor, OverwriteCells
from traitlets import Unicode

__all__ = [
    "QuietOverwriteCells",
    "HideHiddenTests",
    "strip_hidden_tests",
    "BEGIN_HIDDEN",
    "END_HIDDEN",
]

BEGIN_HIDDEN = "BEGIN HIDDEN TESTS"
END_HIDDEN = "END HIDDEN TESTS"


def strip_hidden_tests(source: str, placeholder: str | None = None) -> tuple[str, bool]:
    """Remove every ``### BEGIN HIDDEN TESTS`` ... ``### END HIDDEN TESTS`` region of a cell source.

    Returns ``(new_source, removed)``. With ``placeholder``, each removed region becomes that
    line (indented like the marker). An unterminated region is removed to the end of the cell.
    """
    out: list[str] = []
    inside = removed = False
    for line in source.split("\n"):
        if BEGIN_HIDDEN in line:
            inside = removed = True
            if placeholder is not None:
                indent = line[: len(line) - len(line.lstrip())]
                out.append(indent + placeholder)
            continue
        if END_HIDDEN in line:
            inside = False
            continue
        if not inside:
            out.append(line)
    return "\n".join(out), removed


class QuietOverwriteCells(OverwriteCells):
    """``OverwriteCells`` without the false "checksum has changed" warning on hidden-test cells."""

    def preprocess_cell(self, cell, resources, cell_index):
        self._current_source = cell.source if isinstance(cell.source, str) else "".join(cell.source)
        return super().preprocess_cell(cell, resources, cell_index)

    def report_change(self, name, attr, old, new):
        if attr == "checksum":
            source_cell = self.gradebook.find_source_cell(
                name, self.notebook_id, self.assignment_id
            )
            released, had_hidden = strip_hidden_tests(source_cell.source)
            submitted = self._current_source
            if had_hidden and submitted.strip() in (released.strip(), source_cell.source.strip()):
                self.log.debug("Cell %s: hidden tests restored (not a change by the student)", name)
                return
            self.log.warning(
                "Locked cell %s was edited in the submission; the original was restored before "
                "grading",
                name,
            )
            return
        super().report_change(name, attr, old, new)


class HideHiddenTests(NbGraderPreprocessor):
    """Remove hidden tests, and the tracebacks quoting them, from notebooks made into feedback."""

    placeholder = Unicode(
        "# (hidden tests ran here; their code is not shown)",
        help="Line that replaces each hidden-test region in the feedback",
    ).tag(config=True)

    def preprocess(self, nb, resources):
        from .sanitize import sanitize_notebook

        self._seen_hidden = False
        nb = sanitize_notebook(nb)
        return super().preprocess(nb, resources)

    def preprocess_cell(self, cell, resources, cell_index):
        import nbformat

        source = cell.source if isinstance(cell.source, str) else "".join(cell.source)
        new_source, removed = strip_hidden_tests(source, self.placeholder)
        if removed:
            cell.source = new_source
            self._seen_hidden = True
        if cell.cell_type == "code" and self._seen_hidden and cell.get("outputs"):
            cell.outputs = [
                nbformat.v4.new_output(
                    "stream",
                    name="stdout",
                    text="(output not shown: cells with hidden tests, and the cells after them, "
                    "show only their score in feedback)\n",
                )
            ]
        if utils.is_grade(cell) and BEGIN_HIDDEN in (cell.source or ""):
            raise RuntimeError(f"cell {cell_index} still shows hidden tests")
        return cell, resources
