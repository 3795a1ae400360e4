"""The regrade's verdicts: how each replayed test cell scores.

:func:`replay_notebook` replays every test cell of one notebook and turns each outcome into a
:class:`RegradeCell`: ``pass`` (its points) when the replay raises nothing; ``fail`` (0) for
every way the student's code can make it fail; ``unavailable`` (flagged for review: nbgrader's
score stands, :mod:`.integrity`) only for what the submission cannot cause; ``skipped`` when
``regrade.toml`` says so. :class:`RegradeResult` holds one submission's cells and notes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from .regrade_plan import AssignmentPlan, NotebookPlan
from .regrade_replay import (
    CellTimeLimit,
    ReferenceFailed,
    Watchdog,
    collect_figures,
    one_line,
    replay_namespace,
    run_test,
)
from .regrade_session import Broken, Session, Unavailable


@dataclass
class RegradeCell:
    notebook: str
    grade_id: str
    points: float
    score: float
    status: str  # "pass" | "fail" | "unavailable" | "skipped"
    message: str = ""
    review: str = ""  # why the instructor should look at this cell ("" when there is no need)
    images: list[str] = field(default_factory=list)  # base64 PNGs of the error, drawn here


@dataclass
class RegradeResult:
    cells: list[RegradeCell] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    available: bool = True
    student_notes: list[str] = field(default_factory=list)  # plain words for the feedback

    def by_id(self) -> dict[tuple[str, str], RegradeCell]:
        return {(c.notebook, c.grade_id): c for c in self.cells}

    @property
    def score(self) -> float:
        return sum(c.score for c in self.cells)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> RegradeResult:
        return cls(
            cells=[RegradeCell(**c) for c in d.get("cells", [])],
            notes=list(d.get("notes", [])),
            seconds=float(d.get("seconds", 0.0)),
            available=bool(d.get("available", True)),
            student_notes=list(d.get("student_notes", [])),
        )


def replay_notebook(
    session: Session, plan: AssignmentPlan, plan_nb: NotebookPlan, out: list[RegradeCell]
) -> None:
    """Replay every test cell of ``plan_nb``; append one :class:`RegradeCell` each to ``out``.

    Every way the student's code can make a replay fail scores the cell 0 (``fail``): its
    function raising, dying, hanging, sending what the grader cannot read, a worker that cannot
    be kept running, checks that fail or run too long on its results. ``unavailable`` is kept
    for what the submission cannot cause (a worker that never came up before any student code
    ran, a test that needs what the regrade cannot send); those cells are flagged for review.
    """
    from ddglib.course import grading

    figures: list[str] = []  # the error pictures of the cell being replayed

    def add(t, score, status, message="", review=""):
        images = [] if status == "pass" else figures[:3]
        out.append(
            RegradeCell(
                plan_nb.name, t.grade_id, t.points, score, status, one_line(message), review,
                images,
            )
        )  # fmt: skip

    try:
        session.ensure()
        ns = replay_namespace(session, plan_nb)
    except Unavailable as err:
        for t in plan_nb.tests:
            add(t, 0.0, "unavailable", str(err), review=one_line(err))
        return
    except Broken as err:
        for t in plan_nb.tests:
            add(t, 0.0, "fail", f"not run: {err}")
        return
    limit = 1.5 * plan.cell_time_limit + 5.0
    watchdog = Watchdog()
    try:
        for t in plan_nb.tests:
            figures.clear()
            if t.grade_id in plan.skip:
                add(t, 0.0, "skipped", f"not regraded: {plan.skip[t.grade_id]}")
                continue
            try:
                try:
                    watchdog.arm(limit)
                    with collect_figures(figures):
                        run_test(session, plan_nb, t, ns, grading)
                finally:
                    watchdog.disarm()
            except CellTimeLimit:
                session.restart_after_interrupt()
                add(t, 0.0, "fail", f"the test did not finish within {limit:g} s on your results")
            except Unavailable as err:
                add(t, 0.0, "unavailable", str(err), review=one_line(err))
            except ReferenceFailed as err:
                add(t, 0.0, "fail", str(err), review=str(err))
            except grading.GradingError as err:
                add(t, 0.0, "fail", str(err))
            except Exception as err:  # an assert, or an error in the test's own code on bad data
                add(t, 0.0, "fail", f"{type(err).__name__}: {err}")
            else:
                add(t, t.points, "pass")
    finally:
        watchdog.stop()
