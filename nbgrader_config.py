"""nbgrader configuration of the course kit (the repository root is the nbgrader course root).

``solutions/<assignment>/<notebook>.ipynb`` are the instructor's masters (nbgrader's *source*
folder, with ``### BEGIN SOLUTION`` and ``### BEGIN HIDDEN TESTS`` regions) and
``exercises/<assignment>/`` their generated student versions (nbgrader's *release* folder). Use the
``ddg-course`` command rather than raw nbgrader: it grades each student in an isolated temporary
course, keeps hidden tests out of the feedback and never writes student data into the repository.
Student data (gradebook, submissions, feedback) lives in the ``--out`` folder of
``ddg-course grade``.
"""

from nbconvert.preprocessors import CSSHTMLHeaderPreprocessor
from nbgrader.preprocessors import (
    CheckCellMetadata,
    ClearOutput,
    DeduplicateIds,
    GetGrades,
    OverwriteKernelspec,
)

from ddglib.course.preprocessors import HideHiddenTests, QuietOverwriteCells

c = get_config()  # noqa: F821 (provided by traitlets when nbgrader loads this file)

c.CourseDirectory.course_id = "ddg"
c.CourseDirectory.source_directory = "solutions"
c.CourseDirectory.release_directory = "exercises"
c.CourseDirectory.ignore = [
    ".ipynb_checkpoints",
    "*.pyc",
    "__pycache__",
    "feedback",
    "*.py",
    ".DS_Store",
    "regrade.toml",  # the integrity regrade's settings (ddglib/course/regrade_plan.py)
]

# A cell that runs longer than this is interrupted (a loop that never ends); the rest of the
# notebook still runs. nbgrader releases differ in which class they read, so set both.
c.Execute.timeout = 30
c.ExecutePreprocessor.timeout = 30
c.Execute.startup_timeout = 60
c.Execute.interrupt_on_timeout = True

# Output a student's code may leave in the autograded notebook and the feedback.
c.LimitOutput.max_lines = 200
c.LimitOutput.max_traceback = 40

c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"

# Hidden tests: no false "checksum has changed" warnings while autograding, and none of their
# code in the feedback handed to students (see ddglib/course/preprocessors.py).
c.Autograde.sanitize_preprocessors = [
    ClearOutput,
    DeduplicateIds,
    OverwriteKernelspec,
    QuietOverwriteCells,
    CheckCellMetadata,
]
c.GenerateFeedback.preprocessors = [GetGrades, CSSHTMLHeaderPreprocessor, HideHiddenTests]
