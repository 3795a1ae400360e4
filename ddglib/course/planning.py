"""One ``ddg-course grade`` run: what it has to do, and what it leaves in the output folder.

:func:`run_grading` is the whole command. It finds the submissions (:mod:`.submissions`) and
matches them to the roster, takes the output folder's lock, decides per student whether the
result already in the output folder stands (same files and settings, :mod:`.state`), grades the
others (:func:`ddglib.course.grade.grade_jobs`, imported only when there is something to grade,
so that a run with nothing new takes a second or two), applies the due date, extensions and late
policy, and writes the tables (:mod:`.tables`).

Nothing is dropped on the way: every entry of SUBMISSIONS becomes a row or a line of the
unmatched report; a student graded earlier keeps that result when this SUBMISSIONS does not
have them, or has only something ungradable (the new entry is reported instead); with
``students`` only those students are graded again (a regrade request), everyone else as before.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from dataclasses import asdict, dataclass, field
from datetime import datetime
from pathlib import Path

from .deadlines import LatePolicy, TermSettings, parse_time
from .layout import Course, CourseError, id_problem
from .manual import solution_ids
from .notices import problem_page, scrub_paths
from .state import (
    GradingState,
    OutputLock,
    atomic_write_text,
    files_fingerprint,
    settings_fingerprint,
)
from .submissions import Discovery, Found, Unmatched, discover
from .tables import INVALID, MISSING, write_tables

__all__ = ["run_grading", "RunResult", "Plan", "source_max_scores", "load_roster"]

ROSTER_FILE = "roster.csv"


@dataclass
class Plan:
    """What this run does, decided before anything is graded."""

    course: Course
    assignment: str
    out: Path
    names: list[str]
    timeout: int
    time_limit: float
    settings_fp: str
    discovery: Discovery
    work_root: Path
    state: GradingState
    answers: dict[str, set[str]]  # notebook -> grade ids of its answer cells
    auto_max: float
    manual_max: float
    to_grade: list[Found] = field(default_factory=list)
    fingerprints: dict[str, str] = field(default_factory=dict)
    kept: list[str] = field(default_factory=list)  # same inputs: the result stands
    not_here: list[str] = field(default_factory=list)  # graded before, absent from SUBMISSIONS
    untouched: list[str] = field(default_factory=list)  # left out by --student
    decided: list[str] = field(default_factory=list)  # decided without grading (missing, ...)


@dataclass
class RunResult:
    out: Path
    assignment: str
    rows: dict  # student_id -> tables.Composed, this assignment
    graded: list[str]  # graded in this run
    plan: Plan
    notes: list[str] = field(default_factory=list)

    @property
    def unmatched(self) -> list[Unmatched]:
        return list(self.plan.discovery.unmatched)


def source_max_scores(course: Course, assignment: str) -> tuple[float, float]:
    """(automatic, manual) points of the assignment, read from its source notebooks."""
    auto = manual = 0.0
    for path in course.source_notebooks(assignment):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for cell in nb.get("cells", []):
            meta = (cell.get("metadata") or {}).get("nbgrader") or {}
            if meta.get("grade") and meta.get("grade_id"):
                if cell.get("cell_type") == "code":
                    auto += float(meta.get("points", 0))
                else:
                    manual += float(meta.get("points", 0))
    return auto, manual


def _code_cells(course: Course, assignment: str) -> int:
    n = 0
    for path in course.source_notebooks(assignment):
        nb = json.loads(path.read_text(encoding="utf-8"))
        n += sum(1 for c in nb.get("cells", []) if c.get("cell_type") == "code")
    return n


def load_roster(roster, out: Path, log=print):
    """The roster given (a path or a Roster), else the one saved in ``out``; None without one."""
    from .roster import Roster

    if isinstance(roster, Roster):
        return roster
    if roster:
        return Roster.load(Path(roster))
    saved = Path(out) / ROSTER_FILE
    if saved.is_file():
        r = Roster.load(saved)
        log(f"roster: {len(r)} students ({saved}, saved by an earlier --roster)")
        return r
    return None


def _direct_result(plan: Plan, found: Found | None, status: str, message: str) -> dict:
    return {
        "status": status,
        "message": message,
        "flag": "",
        "auto_max_score": plan.auto_max,
        "manual_max_score": plan.manual_max,
        "notebook_auto_score": None,
        "regrade_auto_score": None,
        "in_gradebook": False,
        "cells": [],
        "submitted_at": found.timestamp.isoformat(sep=" ") if found and found.timestamp else "",
        "timestamp_source": found.timestamp_source if found else "",
        "entries": list(found.entries) if found else [],
    }


def _write_notice(plan: Plan, sid: str, result: dict) -> None:
    fb = plan.out / "feedback" / sid / plan.assignment
    if fb.exists():
        shutil.rmtree(fb)
    fb.mkdir(parents=True)
    for name in plan.names:
        page = problem_page(
            plan.assignment,
            name,
            result["status"],
            result["message"],
            0.0,
            plan.auto_max + plan.manual_max,
        )
        (fb / f"{name}.html").write_text(page, encoding="utf-8")


def _decide(plan: Plan, roster, requested: set[str] | None, force: bool, log) -> None:
    state = plan.state
    found_ids = set()
    for f in plan.discovery.found:
        sid = f.student_id
        found_ids.add(sid)
        fp = files_fingerprint(plan.settings_fp + f.problem, sid, f.files)
        plan.fingerprints[sid] = fp
        if requested is not None and sid not in requested:
            plan.untouched.append(sid)
            continue
        if not force and requested is None and state.is_done(sid, fp):
            plan.kept.append(sid)
            continue
        if f.problem or not f.files:
            status = INVALID if f.problem else MISSING
            message = scrub_paths(
                "; ".join(m for m in [f.problem, *f.notes] if m) or "nothing to grade",
                [plan.work_root],
            )
            if keeps_earlier(plan, sid, status, message, f.entries):
                plan.kept.append(sid)
                continue
            result = _direct_result(plan, f, status, message)
            state.mark(sid, fp, status, 0.0, result=result, settings=plan.settings_fp)
            _write_notice(plan, sid, result)
            plan.decided.append(sid)
            continue
        plan.to_grade.append(f)
    if roster is None:
        return
    for sid in roster.ids():
        if sid in found_ids:
            continue
        if requested is not None and sid not in requested:
            plan.untouched.append(sid)
            continue
        if sid in state.students:
            plan.not_here.append(sid)
            continue
        fp = files_fingerprint(plan.settings_fp, sid, {})
        result = _direct_result(plan, None, MISSING, "nothing handed in")
        state.mark(sid, fp, MISSING, 0.0, result=result, settings=plan.settings_fp)
        _write_notice(plan, sid, result)
        plan.decided.append(sid)


def _requested(students, roster, plan: Plan) -> set[str] | None:
    if not students:
        return None
    out = set()
    for name in students:
        if roster is not None:
            sid, why = roster.match(name)
            if sid is None:
                raise CourseError(f"--student {name!r} {why}")
        else:
            why = id_problem(name)
            if why:
                raise CourseError(f"--student: {why}")
            sid = name
        out.add(sid)
    here = {f.student_id for f in plan.discovery.found} | set(plan.state.students)
    if roster is not None:
        here |= set(roster.ids())
    unknown = sorted(out - here)
    if unknown:
        raise CourseError(
            f"--student: no submission of {', '.join(unknown)} in the submissions, and no "
            "earlier result in the output folder"
        )
    return out


def _save_roster(roster_arg, out: Path) -> None:
    if roster_arg and not hasattr(roster_arg, "students"):
        atomic_write_text(Path(out) / ROSTER_FILE, Path(roster_arg).read_text(encoding="utf-8-sig"))


def run_grading(
    course: Course,
    assignment: str,
    submissions: Path,
    out: Path,
    *,
    cell_timeout: int | None = None,
    student_time_limit: float | None = None,
    workers: int | None = None,
    keep_work: bool = False,
    progress: bool | None = None,
    log=print,
    sandbox: bool | None = None,
    regrade: bool = True,
    limits=None,
    force: bool = False,
    roster=None,
    students: list[str] | None = None,
    due: str | None = None,
    late_policy: str | None = None,
    extensions: Path | None = None,
    wait: bool = False,
) -> RunResult:
    """Grade ``assignment`` from ``submissions`` into ``out`` (see the module docstring).

    Raises :class:`CourseError` for the instructor's mistakes (unknown assignment, missing
    submissions folder, nothing in it, an unreadable roster, another run holding ``out``).
    """
    from .sandbox import Limits

    course.require(assignment)
    submissions = Path(submissions)
    if not submissions.exists():
        raise CourseError(f"submissions folder {submissions} does not exist")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise CourseError(f"--out {out} exists and is not a folder")
    policy = LatePolicy.parse(late_policy) if late_policy is not None else None
    due_at = parse_time(due) if due else None
    roster_obj = load_roster(roster, out, log)
    timeout = int(
        cell_timeout if cell_timeout is not None else (course.settings.get("timeout") or 30)
    )
    limits = limits or Limits()
    names = course.notebook_names(assignment)
    limit = student_time_limit or float(timeout * (_code_cells(course, assignment) + 2) + 120)
    auto_max, manual_max = source_max_scores(course, assignment)

    _remove_stale_work_dirs()
    work_root = Path(tempfile.mkdtemp(prefix=f"ddg-grade-{assignment}-"))
    (work_root / "owner.pid").write_text(str(os.getpid()))
    try:
        disc = discover(
            submissions, assignment, names, work_root, roster=roster_obj, known=course.grade_ids()
        )
        with OutputLock(out, f"grade {assignment}", wait=wait, log=log):
            _save_roster(roster, out)
            term = TermSettings(out)
            term_changed = False
            if policy is not None:
                term.late_policy[assignment] = str(policy)
                term_changed = True
            if due_at is not None:
                term.due[assignment] = due_at.isoformat(sep=" ")
                term_changed = True
            if extensions:

                def resolve(name):
                    if roster_obj is not None:
                        return roster_obj.match(name)
                    why = id_problem(name)
                    return (None, why) if why else (name, "")

                for n in term.load_extensions(Path(extensions), resolve):
                    log(f"extension: {n}")
                term_changed = True
            if term_changed:
                term.save()
            settings = {
                "timeout": timeout,
                "time_limit": limit,
                "sandbox": {"requested": sandbox, "limits": limits.to_dict()},
                "regrade": bool(regrade),
            }
            plan = Plan(
                course=course,
                assignment=assignment,
                out=out,
                names=names,
                timeout=timeout,
                time_limit=limit,
                settings_fp=settings_fingerprint(
                    course.source / assignment, course.config_file, settings
                ),
                discovery=disc,
                work_root=work_root,
                state=GradingState(out, assignment),
                answers=solution_ids(course.source_notebooks(assignment)),
                auto_max=auto_max,
                manual_max=manual_max,
            )
            requested = _requested(students, roster_obj, plan)
            _decide(plan, roster_obj, requested, force, log)
            source = str(submissions.resolve())
            plan.state.unmatched = [
                u for u in plan.state.unmatched if u.get("source") != source
            ] + [{**asdict(u), "source": source} for u in disc.unmatched]
            plan.state.save()
            if plan.kept:
                log(
                    f"{len(plan.kept)} student(s) already graded with these files and settings: "
                    "kept (use --force to grade them again)"
                )
            if plan.not_here:
                log(
                    f"{len(plan.not_here)} student(s) graded earlier are not in these "
                    f"submissions: their results stand ({_some(plan.not_here)})"
                )
            stale = [
                sid
                for sid in plan.not_here
                if plan.state.students[sid].get("settings") not in (None, plan.settings_fp)
                and plan.state.students[sid].get("status") != MISSING
            ]
            if stale:
                log(
                    f"NOTE: {len(stale)} of them were graded with an earlier version of the "
                    f"assignment or other settings ({_some(stale)}): grade the submissions they "
                    "came from again to update them"
                )
            graded: list[str] = []
            if plan.to_grade:
                from .grade import grade_jobs

                def record(res, found: Found, answers: dict[str, str]) -> None:
                    result = _result_dict(res, found, plan)
                    plan.state.mark(
                        res.student_id,
                        plan.fingerprints[res.student_id],
                        res.status,
                        res.seconds,
                        result=result,
                        answers=answers,
                        settings=plan.settings_fp,
                    )
                    graded.append(res.student_id)
                    write_tables(out)

                grade_jobs(
                    plan,
                    record,
                    workers=workers,
                    keep_work=keep_work,
                    progress=progress,
                    log=log,
                    sandbox=sandbox,
                    regrade=regrade,
                    limits=limits,
                )
            if plan.to_grade:  # ungradable resubmissions may have added lines
                plan.state.unmatched = [
                    u for u in plan.state.unmatched if u.get("source") != source
                ] + [{**asdict(u), "source": source} for u in disc.unmatched]
                plan.state.save()
            changes = bool(plan.to_grade) or term_changed or roster is not None
            rows = _finish(plan, roster_obj, due_at, changes)
    finally:
        if keep_work:
            (work_root / "owner.pid").unlink(missing_ok=True)  # not a stale folder: keep it
            log(f"work folders kept in {work_root}")
        else:
            shutil.rmtree(work_root, ignore_errors=True)
    return RunResult(out, assignment, rows, graded, plan)


def keeps_earlier(plan: Plan, sid: str, status: str, message: str, entries: list[str]) -> bool:
    """Whether an ungradable new hand-in leaves the student's earlier graded result standing.

    It does (and the new entries are reported as unmatched, with why) when the new result is
    ``invalid`` or ``missing`` and an earlier one was graded: a damaged resubmission never
    throws away graded work and what graders entered for it.
    """
    earlier = plan.state.students.get(sid, {}).get("result", {})
    if status not in (MISSING, INVALID) or not earlier:
        return False
    if earlier.get("status") in (MISSING, INVALID, None):
        return False
    why = f"{status}: {message or 'nothing to grade'}; the earlier result of {sid} stands"
    plan.discovery.unmatched += [Unmatched(e, why) for e in entries]
    return True


def _some(ids: list[str], n: int = 8) -> str:
    return ", ".join(ids[:n]) + (", ..." if len(ids) > n else "")


def _result_dict(res, found: Found, plan: Plan) -> dict:
    return {
        "status": res.status,
        "message": scrub_paths(res.message, [plan.work_root]),
        "flag": res.flag,
        "auto_max_score": res.auto_max_score,
        "manual_max_score": res.manual_max_score,
        "notebook_auto_score": res.notebook_auto_score,
        "regrade_auto_score": res.regrade_auto_score,
        "in_gradebook": bool(res.in_gradebook),
        "cells": [
            {k: v for k, v in c.items() if k not in ("auto_score", "manual_score")}
            for c in res.cells
        ],
        "submitted_at": found.timestamp.isoformat(sep=" ") if found.timestamp else "",
        "timestamp_source": found.timestamp_source,
        "entries": list(found.entries),
    }


def _finish(plan: Plan, roster, due_at: datetime | None, changes: bool) -> dict:
    """Write nbgrader's deadline fields where something changed, then the tables."""
    from .tables import class_rows

    db = plan.out / "gradebook.db"
    if changes and db.exists():
        from . import nbgrader_glue as glue
        from .gradebook import read_assignment

        if due_at is not None:
            glue.set_deadlines(db, plan.assignment, duedate=due_at)
        rows = class_rows(plan.out, {plan.assignment: plan.state}).get(plan.assignment, {})
        due, subs = read_assignment(db, plan.assignment)
        term = TermSettings(plan.out)
        due = due or term.due_date(plan.assignment)
        penalties = {sid: float(c.row["late_penalty"] or 0) for sid, c in rows.items()}
        extensions = {}
        for sid in subs:
            ext = term.extension(sid, plan.assignment)
            if isinstance(ext, datetime):  # a new due date: nbgrader keeps the difference
                ext = ext - due if due is not None else None
            if ext is not None:
                extensions[sid] = ext
        people = {}
        if roster is not None:
            for s in roster.students:
                first, last = s.split_name()
                people[s.student_id] = {
                    "first_name": first,
                    "last_name": last,
                    "email": s.email,
                    "lms_user_id": s.lms_id,
                }
        glue.set_deadlines(
            db,
            plan.assignment,
            penalties={k: v for k, v in penalties.items() if k in subs},
            extensions=extensions,
            students=people,
        )
    return write_tables(plan.out).get(plan.assignment, {})


def _remove_stale_work_dirs() -> None:
    """Delete the temporary folders of grading runs that were killed (their owner is gone)."""
    for folder in Path(tempfile.gettempdir()).glob("ddg-grade-*"):
        try:
            pid = int((folder / "owner.pid").read_text())
        except (OSError, ValueError):
            continue
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(folder, ignore_errors=True)
        except PermissionError:
            pass
