"""The integrity regrade: every test cell checked again, outside the student's process.

nbgrader runs the tests in the student's kernel, where the student's code can change what the
tests see (``builtins.abs``, ``numpy``, ``ddglib.course.grading`` itself) or call the reference it
was meant to reimplement. The regrade runs each submission a second time, split in two:

* a **worker** (:mod:`ddglib.course._regrade_worker`), a fresh Python process in the sandbox,
  executes the student's code: the solution cells, the cells the student added or changed, and
  the import lines of the instructor's other cells (never the test cells). Its ``ddglib`` is a
  copy in which the functions the assignment asks students to write have no body (calling one
  raises), and libigl is absent when one of its functions computes the same thing;
* the **trusted** grading process replays the instructor's test cells, taken from the source
  notebook (hidden tests included), with ``ddglib.course.grading`` routed to the worker: every
  ``G.call(...)`` / ``G.compare(...)`` sends the inputs to the worker, which calls the student's
  function and sends back plain data only (numbers, strings, numpy arrays, sparse matrices as
  arrays, tuples and lists of those; anything else is rejected); ``G.compare`` computes the
  reference with the real ddglib here, and every check runs here, on data no student code can
  touch.

A test cell scores its points when its replay raises nothing. The hidden inputs, tolerances and
points are the instructor's test cells themselves, so the regrade needs no second copy of them;
what a notebook cannot say goes in an optional ``regrade.toml`` next to the solution notebook
(see :func:`load_plan`). Objects that tests build with ddglib (a parametric surface, a mesh) reach
the worker as a *recipe* (the ddglib call that made them) and are rebuilt there.

A worker that dies or hangs costs only the call (or cell) it was running: it is restarted, the
cell that killed it is skipped from then on, and the replay goes on.

The code, one job per module: :mod:`.regrade_plan` (the plan, read from the source notebooks,
and which of a submission's cells the worker runs), :mod:`.regrade_files` (the worker's files:
the emptied ``ddglib`` copy and stand-ins), :mod:`.regrade_session` (the worker process and the
calls made to it), :mod:`.regrade_replay` (the namespace that re-runs the test cells here) and
:mod:`.regrade_verdicts` (how each outcome scores). This module is their public entry.
"""

from __future__ import annotations

import time
from pathlib import Path

from . import notebooks as nbs
from . import sandbox as sb
from .regrade_files import WorkerFiles, prepare_worker_files
from .regrade_plan import (
    SPEC_NAME,
    AssignmentPlan,
    NotebookPlan,
    TestCell,
    load_plan,
    student_cells,
)
from .regrade_replay import one_line
from .regrade_session import Session, Unavailable
from .regrade_verdicts import RegradeCell, RegradeResult, replay_notebook

__all__ = [
    "SPEC_NAME",
    "TestCell",
    "NotebookPlan",
    "AssignmentPlan",
    "load_plan",
    "WorkerFiles",
    "prepare_worker_files",
    "student_cells",
    "RegradeCell",
    "RegradeResult",
    "regrade",
    "Unavailable",
]


def regrade(
    plan: AssignmentPlan,
    files: WorkerFiles,
    notebooks: dict[str, Path],
    work: Path,
    *,
    use_bwrap: bool,
    limits: sb.Limits | None = None,
    exclude: list[Path] | None = None,
    time_limit: float = 600.0,
) -> RegradeResult:
    """Regrade one submission (``notebooks``: notebook name -> the student's file)."""
    start = time.monotonic()
    deadline = start + time_limit
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    limits = limits or sb.Limits()
    result = RegradeResult(notes=list(files.notes))
    for name, plan_nb in plan.notebooks.items():
        path = notebooks.get(name)
        submission = None
        if path is not None:
            try:
                submission = nbs.read(Path(path))
            except Exception as err:
                result.notes.append(f"{name}.ipynb could not be read ({type(err).__name__})")
        if submission is None:
            for t in plan_nb.tests:
                result.cells.append(
                    RegradeCell(name, t.grade_id, t.points, 0.0, "fail", "no notebook to grade")
                )
            continue
        cells = student_cells(plan_nb, submission)
        session = Session(
            plan,
            files,
            cells,
            work / name,
            use_bwrap=use_bwrap,
            limits=limits,
            exclude=list(exclude or []),
            deadline=deadline,
        )
        cells_out: list[RegradeCell] = []
        try:
            replay_notebook(session, plan, plan_nb, cells_out)
        except Exception as err:  # the regrade's own failure, not caused by anything sent to it
            why = f"the regrade failed: {type(err).__name__}: {one_line(err, 300)}"
            done = {c.grade_id for c in cells_out}
            cells_out += [
                RegradeCell(name, t.grade_id, t.points, 0.0, "unavailable", why, review=why)
                for t in plan_nb.tests
                if t.grade_id not in done
            ]
        finally:
            session.close()
        result.cells += cells_out
        for label, what in session.bad_cells.items():
            result.notes.append(f"{name}: cell {label} {what} in the regrade and was skipped")
            result.student_notes.append(
                f"In {name}.ipynb, the cell {label} {what} when your code ran again in a fresh "
                "process (the integrity regrade), so what it defines was missing there."
            )
        if session.broken:
            result.notes.append(f"{name}: {session.broken}")
    result.available = not all(c.status == "unavailable" for c in result.cells) or not result.cells
    result.seconds = time.monotonic() - start
    return result
