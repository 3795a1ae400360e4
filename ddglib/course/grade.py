"""``ddg-course grade``: autograde a class in parallel, each student in an isolated course.

For every student, :func:`grade_student` (a plain function of a picklable :class:`StudentJob`, so
that a process pool can run it) builds a temporary nbgrader course holding a copy of the
assignment's source and release, that one submission and its own gradebook, and runs autograde
there in a child process with a wall-clock limit, the notebook's kernel in the sandbox
(:mod:`.sandbox`, :mod:`.kernel`). At the same time the integrity regrade (:mod:`.regrade`) runs
the student's code again in a sandboxed worker and checks every test cell outside the student's
process; :mod:`.integrity` keeps the lower score of each cell and flags disagreements, and
feedback is generated after that. The main process merges each student's results into the output
folder, which is itself an nbgrader course, as they arrive (``--jobs`` students at a time),
keeping what graders entered in its gradebook (:func:`.nbgrader_glue.merge_submission`). The run
around it (finding the submissions, the roster, who is graded again, deadlines) is
:mod:`.planning`; the tables are made by :mod:`.tables`::

    OUT/grades.csv                       one row per (student, assignment)
    OUT/tests.csv                        one row per graded cell
    OUT/unmatched.csv                    entries of SUBMISSIONS that are nobody's graded work
    OUT/feedback/<student>/<assignment>/<notebook>.html   for the student (no hidden tests)
    OUT/gradebook.db                     the class's nbgrader gradebook
    OUT/submitted/, OUT/autograded/      instructor only (autograded notebooks hold hidden tests)
    OUT/source/, OUT/release/, OUT/nbgrader_config.py, OUT/logs/, OUT/backups/

One broken submission never stops the others: its row says what went wrong, and a kernel that
dies costs only the cells it could not run (the regrade scores those). ``OUT/logs/state-*.json``
(:mod:`.state`) lets a second run skip the students already graded with the same inputs.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import integrity
from . import nbgrader_glue as glue
from . import notebooks as nbs
from . import regrade as rg
from . import sandbox as sb
from .feedback import publish_feedback, write_verdicts
from .kernel import KERNEL_STATUS_FILE, course_config_lines
from .layout import Course, CourseError
from .manual import changed_grades
from .notices import problem_page
from .release import prepare_template
from .sanitize import sanitize_notebook
from .submissions import Found
from .tables import (  # noqa: F401 (the status values, also used by grade_student)
    FAILED,
    GRADED,
    GRADES_COLUMNS,
    INVALID,
    KERNEL_DIED,
    MISSING,
    TESTS_COLUMNS,
    TIMEOUT,
)

__all__ = [
    "StudentJob",
    "StudentResult",
    "grade_student",
    "grade_class",
    "grade_jobs",
    "GRADES_COLUMNS",
    "TESTS_COLUMNS",
    "run_jobs",
]


@dataclass
class StudentJob:
    """Everything :func:`grade_student` needs; plain data, so it can cross a process boundary."""

    student_id: str
    assignment: str
    base_config: str
    template: str
    files: dict[str, str]
    notebook_names: list[str]
    work_dir: str
    time_limit: float
    cell_timeout: int | None = None
    notes: list[str] = field(default_factory=list)
    secret_hidden: list[str] = field(default_factory=list)
    sandbox: dict | None = None  # {"use_bwrap": bool, "limits": {...}, "exclude": [...]}
    regrade: dict | None = None  # {"plan": AssignmentPlan, "files": WorkerFiles}
    box_root: str = ""


@dataclass
class StudentResult:
    student_id: str
    assignment: str
    status: str
    score: float = 0.0
    max_score: float = 0.0
    auto_score: float = 0.0
    auto_max_score: float = 0.0
    manual_max_score: float = 0.0
    needs_manual_grading: bool = False
    message: str = ""
    seconds: float = 0.0
    cells: list[dict] = field(default_factory=list)
    course_dir: str = ""
    notebook_auto_score: float | None = None
    regrade_auto_score: float | None = None
    flag: str = ""
    in_gradebook: bool = False  # the student's temporary gradebook holds the submission
    reused: bool = False  # kept from an earlier run with the same inputs
    manual_score: float = 0.0  # the graders' points (written answers), from the gradebook
    late_penalty: float = 0.0
    submitted_at: str = ""
    due: str = ""
    hours_late: float | None = None
    submission: str = ""  # the entries of SUBMISSIONS it was made from

    def row(self) -> dict:
        """This result as a row of grades.csv (the run's tables are made by :mod:`.tables`)."""
        d = asdict(self)
        out = {k: d.get(k, "") for k in GRADES_COLUMNS}
        for k in ("score", "max_score", "auto_score", "auto_max_score", "manual_max_score"):
            out[k] = f"{float(out[k]):g}"
        for k in ("manual_score", "late_penalty"):
            out[k] = f"{float(out[k]):g}"
        for k in ("notebook_auto_score", "regrade_auto_score", "hours_late"):
            out[k] = "" if out[k] is None else f"{float(out[k]):g}"
        out["needs_manual_grading"] = "yes" if self.needs_manual_grading else "no"
        return out

    @classmethod
    def from_row(cls, row: dict, reused: bool = True) -> StudentResult:
        def num(k):
            v = row.get(k, "")
            return float(v) if v not in ("", None) else None

        return cls(
            student_id=row["student_id"],
            assignment=row["assignment"],
            status=row.get("status", ""),
            score=num("score") or 0.0,
            max_score=num("max_score") or 0.0,
            auto_score=num("auto_score") or 0.0,
            auto_max_score=num("auto_max_score") or 0.0,
            manual_max_score=num("manual_max_score") or 0.0,
            needs_manual_grading=row.get("needs_manual_grading") == "yes",
            message=row.get("message", ""),
            notebook_auto_score=num("notebook_auto_score"),
            regrade_auto_score=num("regrade_auto_score"),
            flag=row.get("flag", ""),
            reused=reused,
            manual_score=num("manual_score") or 0.0,
            late_penalty=num("late_penalty") or 0.0,
            submitted_at=row.get("submitted_at", ""),
            due=row.get("due", ""),
            hours_late=num("hours_late"),
            submission=row.get("submission", ""),
        )


# ---------------------------------------------------------------------------------------------
# one student (runs in a worker)
# ---------------------------------------------------------------------------------------------


def _max_scores(template: Path, assignment: str) -> tuple[float, float]:
    """(automatic, manual) points of the assignment, from the template's release notebooks."""
    auto = manual = 0.0
    for path in sorted((template / "release" / assignment).glob("*.ipynb")):
        for cell in nbs.graded_cells(nbs.read(path)):
            meta = nbs.nbgrader_meta(cell)
            if meta.get("grade"):
                if cell.cell_type == "code":
                    auto += float(meta.get("points", 0))
                else:
                    manual += float(meta.get("points", 0))
    return auto, manual


def _errors_in_log(log: str, limit: int = 3) -> str:
    lines = [ln for ln in log.splitlines() if "[ERROR" in ln and "traceback" not in ln.lower()]
    keep = [ln.split("]", 1)[-1].strip() for ln in lines[:limit]]
    return "; ".join(keep)


def grade_student(job: StudentJob) -> StudentResult:
    """Grade one submission in its own temporary nbgrader course (see the module docstring)."""
    start = time.monotonic()
    template = Path(job.template)
    auto_max, manual_max = _max_scores(template, job.assignment)
    res = StudentResult(
        job.student_id,
        job.assignment,
        GRADED,
        max_score=auto_max + manual_max,
        auto_max_score=auto_max,
        manual_max_score=manual_max,
    )
    notes = list(job.notes)

    def done(status: str, message: str = "") -> StudentResult:
        res.status = status
        res.message = "; ".join([m for m in [message, *notes] if m])
        res.seconds = time.monotonic() - start
        return res

    course_dir = Path(job.work_dir) / job.student_id
    if course_dir.exists():
        shutil.rmtree(course_dir)
    res.course_dir = str(course_dir)
    glue.make_course(
        course_dir,
        Path(job.base_config),
        job.assignment,
        template / "source" / job.assignment,
        template / "release" / job.assignment,
        template / "gradebook.db",
        timeout=job.cell_timeout,
    )
    dest = course_dir / "submitted" / job.student_id / job.assignment
    dest.mkdir(parents=True)
    readable = 0
    for name in job.notebook_names:
        src = job.files.get(name)
        if src is None:
            continue
        try:
            nb = nbs.read(Path(src))
        except Exception as err:  # not JSON, not a notebook, wrong nbformat: say so, grade nothing
            notes.append(
                f"{name}.ipynb could not be read as a notebook ({type(err).__name__}: "
                f"{str(err).splitlines()[0][:200] if str(err) else ''})"
            )
            continue
        nbs.write(nb, dest / f"{name}.ipynb")
        readable += 1
    if readable == 0:
        status = INVALID if job.files else MISSING
        return done(status, "nothing to grade")

    status_file = course_dir / KERNEL_STATUS_FILE
    if job.sandbox is not None:
        box = Path(job.box_root) / hashlib.sha256(job.student_id.encode()).hexdigest()[:10]
        shutil.rmtree(box, ignore_errors=True)
        box.mkdir(parents=True)
        lines = course_config_lines(
            box,
            status_file,
            limits=sb.Limits.from_dict(job.sandbox.get("limits")),
            use_bwrap=bool(job.sandbox.get("use_bwrap")),
            exclude=[Path(p) for p in job.sandbox.get("exclude", [])],
        )
        with (course_dir / glue.CONFIG_NAME).open("a", encoding="utf-8") as fh:
            fh.write("\n".join(lines) + "\n")
    regrading = _Regrade(job, dest, course_dir) if job.regrade is not None else None
    in_process = job.sandbox is not None  # the kernel is the sandboxed part: see _autograde_here
    if in_process:
        run = _autograde_here(course_dir, job.assignment, job.time_limit)
    else:
        run = glue.run_isolated(
            course_dir, job.assignment, time_limit=job.time_limit, make_feedback=False
        )
    (course_dir / "grading-output.log").write_text(run.log, encoding="utf-8")
    regraded = regrading.result(job.time_limit + 120) if regrading is not None else None
    _sanitize_notebooks(course_dir, template, job)  # before anything is copied out
    scores = glue.read_scores(course_dir / "gradebook.db", job.assignment, [job.student_id])
    autograded = course_dir / "autograded" / job.student_id / job.assignment
    graded = (in_process or not run.timed_out) and job.student_id in scores and autograded.is_dir()
    cells = scores.get(job.student_id, []) if graded else []
    nb_auto = {(c.notebook, c.grade_id): c.score for c in cells if c.kind == "auto"}
    deaths = integrity.read_kernel_status(status_file) if graded else {}
    combined = integrity.combine(
        _auto_cells(template, job.assignment), nb_auto if graded else None, regraded, deaths
    )
    notes += combined.notes
    res.flag = combined.flag_text()
    res.notebook_auto_score = combined.notebook_score() if graded else None
    res.regrade_auto_score = combined.regrade_score()
    regrade_ran = regraded is not None and combined.regrade_score() is not None
    if graded or regrade_ran:
        res.in_gradebook = integrity.apply_to_gradebook(
            course_dir / "gradebook.db", job.assignment, job.student_id, combined
        )
    res.cells = _cell_rows(combined, cells, template, job.assignment, graded)
    res.auto_score = combined.score()
    res.score = res.auto_score + sum(c["score"] for c in res.cells if c["kind"] == "manual")
    res.needs_manual_grading = any(c["needs_manual_grade"] for c in res.cells)
    by_regrade = " (the regrade scored what it could)" if regrade_ran else ""
    if run.timed_out and not graded:
        return done(
            TIMEOUT,
            f"grading took longer than {job.time_limit:g} s and was stopped "
            f"(a cell that never finishes even after the cell timeout?){by_regrade}",
        )
    if not graded:
        why = _errors_in_log(run.log) or f"nbgrader exited with status {run.returncode}"
        return done(FAILED, f"nbgrader could not grade the submission: {why}{by_regrade}")
    for path in sorted(autograded.glob("*.ipynb")):
        integrity.annotate_notebook(path, combined)
    write_verdicts(
        autograded,
        combined,
        regraded.student_notes if regraded is not None else [],
        sandboxed=bool((job.sandbox or {}).get("use_bwrap")),
    )
    parts = []
    for nb_name, d in deaths.items():
        where = d.get("grade_id") or f"cell {d.get('cell_index')}"
        later = [c for c in combined.cells if c.notebook == nb_name and c.source == "regrade"]
        parts.append(
            f"{d.get('description', 'the kernel died')} in {where} of {nb_name}.ipynb"
            + (f"; the regrade scored the {len(later)} test cells after it" if later else "")
        )
    student_notes = [f"Your notebook's kernel stopped while grading: {p}." for p in parts] + (
        [f"Grading was stopped after {job.time_limit:g} s."] if run.timed_out else []
    )
    notes += publish_feedback(
        course_dir, job.assignment, job.student_id, job.secret_hidden, notes=student_notes
    )
    if run.timed_out or any(d.get("stopped") for d in deaths.values()):
        return done(TIMEOUT, "; ".join(parts) or f"grading took longer than {job.time_limit:g} s")
    if deaths:
        return done(KERNEL_DIED, "; ".join(parts))
    return done(GRADED)


def _sanitize_notebooks(course_dir: Path, template: Path, job: StudentJob) -> None:
    """Make the student's notebooks under the grading folder safe to render (the formgrader
    shows the autograded ones inside the instructor's Jupyter): see :mod:`.sanitize`."""
    trusted = set()
    for path in (template / "source" / job.assignment).glob("*.ipynb"):
        for cell in nbs.read(path).cells:
            if cell.cell_type == "markdown" and not nbs.nbgrader_meta(cell).get("solution"):
                src = cell.source if isinstance(cell.source, str) else "".join(cell.source)
                trusted.add(src)
    for step in ("autograded", "submitted"):
        for path in sorted((course_dir / step / job.student_id / job.assignment).glob("*.ipynb")):
            try:
                nbs.write(sanitize_notebook(nbs.read(path), trusted), path)
            except Exception:  # unreadable as a notebook: nothing a renderer could show
                path.unlink()


def _autograde_here(course_dir: Path, assignment: str, time_limit: float) -> glue.IsolatedRun:
    """nbgrader autograde in this process, its sandboxed kernels killed past ``time_limit``.

    Student code runs only in the sandboxed kernel, so nbgrader itself needs no process of its
    own (starting one costs seconds of imports per student); a kernel that outlives the limit
    is killed and the cells it had not run are left to the regrade.
    """
    from .kernel import stop_all_kernels

    logfile = Path(course_dir) / "grading.log"
    fired = threading.Event()

    def stop():
        fired.set()
        stop_all_kernels(f"stopped: grading took longer than {time_limit:g} s")

    timer = threading.Timer(time_limit, stop)
    timer.daemon = True
    start = time.monotonic()
    timer.start()
    try:
        ok = glue.autograde(Path(course_dir), assignment, "*", logfile)
    except Exception as err:  # nbgrader's own failure: the submission is scored by the regrade
        ok = False
        with open(logfile, "a", encoding="utf-8") as fh:
            fh.write(f"[ERROR] autograde failed: {type(err).__name__}: {err}\n")
    finally:
        timer.cancel()
    text = logfile.read_text(encoding="utf-8", errors="replace") if logfile.exists() else ""
    return glue.IsolatedRun(
        returncode=0 if ok else 1,
        seconds=time.monotonic() - start,
        timed_out=fired.is_set(),
        log=text,
        autograde_ok=ok,
    )


class _Regrade:
    """The integrity regrade of one submission, run in a thread while nbgrader autogrades."""

    def __init__(self, job: StudentJob, submitted: Path, course_dir: Path):
        self._out: list = []
        self._plan = job.regrade["plan"]
        self._thread = threading.Thread(
            target=self._run, args=(job, submitted, course_dir), daemon=True
        )
        self._thread.start()

    def _run(self, job, submitted, course_dir):
        plan, files = job.regrade["plan"], job.regrade["files"]
        sandbox = job.sandbox or {}
        books = {
            name: submitted / f"{name}.ipynb"
            for name in job.notebook_names
            if (submitted / f"{name}.ipynb").exists()
        }
        try:
            self._out.append(
                rg.regrade(
                    plan,
                    files,
                    books,
                    Path(course_dir) / "regrade",
                    use_bwrap=bool(sandbox.get("use_bwrap")),
                    limits=sb.Limits.from_dict(sandbox.get("limits")),
                    exclude=[Path(p) for p in sandbox.get("exclude", [])],
                    time_limit=job.time_limit,
                )
            )
        except Exception as err:  # the regrade's own failure: nbgrader's scores stand
            self._out.append(
                rg.RegradeResult(notes=[f"the regrade failed: {type(err).__name__}: {err}"])
            )

    def result(self, timeout: float | None = None) -> rg.RegradeResult | None:
        """The regrade's result; one still running ``timeout`` seconds from now (its own limits
        failed to stop it) scores every cell 0, flagged for review."""
        self._thread.join(timeout)
        if self._thread.is_alive():  # stuck on what the submission sent it: its cells fail
            why = "the regrade of your code did not finish within its time limit"
            return rg.RegradeResult(
                cells=[
                    rg.RegradeCell(t.notebook, t.grade_id, t.points, 0.0, "fail", why, review=why)
                    for t in self._plan.test_cells
                ],
                notes=[why],
            )
        return self._out[0] if self._out else None


def _auto_cells(template: Path, assignment: str) -> dict[tuple[str, str], float]:
    """(notebook, grade_id) -> points of every automatically graded cell of the release."""
    out = {}
    for path in sorted((template / "release" / assignment).glob("*.ipynb")):
        for cell in nbs.graded_cells(nbs.read(path)):
            meta = nbs.nbgrader_meta(cell)
            if meta.get("grade") and cell.cell_type == "code":
                out[(path.stem, meta["grade_id"])] = float(meta.get("points", 0))
    return out


def _cell_rows(combined, cells, template: Path, assignment: str, graded: bool) -> list[dict]:
    """One dict per graded cell for tests.csv: decided scores and where they came from."""
    rows = []
    for v in combined.cells:
        rows.append(
            {
                "notebook": v.notebook,
                "grade_id": v.grade_id,
                "kind": "auto",
                "score": v.score,
                "max_score": v.max_score,
                "needs_manual_grade": False,
                "notebook_score": v.notebook_score,
                "regrade_score": v.regrade_score,
                "regrade_status": v.regrade_status,
                "flag": "yes" if v.flag else ("review" if v.review else ""),
                "regrade_message": v.message if v.regrade_status != "pass" else "",
            }
        )
    manual = [asdict(c) for c in cells if c.kind == "manual"]
    if not graded:
        for path in sorted((template / "release" / assignment).glob("*.ipynb")):
            for cell in nbs.graded_cells(nbs.read(path)):
                meta = nbs.nbgrader_meta(cell)
                if meta.get("grade") and cell.cell_type != "code":
                    manual.append(
                        {
                            "notebook": path.stem,
                            "grade_id": meta["grade_id"],
                            "kind": "manual",
                            "score": 0.0,
                            "max_score": float(meta.get("points", 0)),
                            "needs_manual_grade": True,
                        }
                    )
    return rows + manual


# ---------------------------------------------------------------------------------------------
# the class (main process)
# ---------------------------------------------------------------------------------------------


def _die_with_parent() -> None:
    """Linux: this process gets SIGKILL when its parent dies (no orphaned graders)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _pool_worker_init() -> None:
    _die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is handled by the main process
    warnings.filterwarnings("ignore", message=".*not in session.*")  # nbgrader's SQLAlchemy use


def run_jobs(
    jobs: list[StudentJob], worker: Callable[[StudentJob], StudentResult], n_workers: int = 1
):
    """Yield ``worker(job)`` for each job as it completes (a process pool if n_workers > 1).

    Interrupting the caller (Ctrl-C) stops the pool's workers, and with them the nbgrader
    processes and sandboxes they started.
    """
    if n_workers <= 1 or len(jobs) <= 1:
        for job in jobs:
            yield worker(job)
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    pool = ProcessPoolExecutor(max_workers=n_workers, initializer=_pool_worker_init)
    try:
        futures = [pool.submit(worker, job) for job in jobs]
        for fut in as_completed(futures):
            yield fut.result()
    except BaseException:
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


class _Output:
    """The output folder: an nbgrader course that collects every student's results."""

    def __init__(
        self, out: Path, course: Course, assignment: str, template: Path, timeout, stamp: str = ""
    ):
        self.out = Path(out)
        self.assignment = assignment
        self.out.mkdir(parents=True, exist_ok=True)
        (self.out / "logs").mkdir(exist_ok=True)
        glue.write_course_config(self.out, course.config_file, timeout=timeout)
        # the assignment in the folder's gradebook is up to date when it was generated from the
        # same source and settings (``stamp``): nbgrader's generate_assignment is then skipped
        done = self.out / "logs" / f"generated-{assignment}"
        db = self.out / "gradebook.db"
        if stamp and db.exists() and done.is_file() and done.read_text() == stamp:
            return
        for step in ("source", "release"):
            target = self.out / step / assignment
            if target.exists():
                shutil.rmtree(target)
            shutil.copytree(template / step / assignment, target)
        db = self.out / "gradebook.db"
        if not db.exists():
            shutil.copy2(template / "gradebook.db", db)
        elif not glue.generate(self.out, assignment, logfile=self.out / "logs" / "generate.log"):
            raise CourseError(
                f"could not update the assignment {assignment} in {db} (see "
                f"{self.out / 'logs' / 'generate.log'})"
            )
        if stamp:
            done.write_text(stamp)

    def answers_before(self, sid: str, answers: dict[str, set[str]]) -> dict[str, str] | None:
        """Digests of the answers last graded into the folder (before they are replaced)."""
        from .manual import answer_digests

        folder = self.out / "submitted" / sid / self.assignment
        books = {p.stem: p for p in folder.glob("*.ipynb")} if folder.is_dir() else {}
        return answer_digests(books, answers) if books else None

    def add(
        self,
        res: StudentResult,
        notebook_names: list[str],
        *,
        changed: set[tuple[str, str]] | frozenset = frozenset(),
        timestamp=None,
    ) -> list:
        """Copy one student's results in; returns the graders' entries kept in the gradebook."""
        sid, a = res.student_id, self.assignment
        work = Path(res.course_dir) if res.course_dir else None
        for step in ("submitted", "autograded", "feedback"):
            target = self.out / step / sid / a
            if target.exists():
                shutil.rmtree(target)
            if work is not None and (work / step / sid / a).is_dir():
                shutil.copytree(work / step / sid / a, target)
        if work is not None:
            for name in ("grading-output.log",):
                if (work / name).exists():
                    shutil.copy2(work / name, self.out / "logs" / f"{sid}.{a}.log")
        kept = []
        if res.in_gradebook and work is not None:
            with warnings.catch_warnings():  # nbgrader's own SQLAlchemy usage warns on merge
                warnings.filterwarnings("ignore", message=".*not in session.*")
                kept = glue.merge_submission(
                    work / "gradebook.db",
                    self.out / "gradebook.db",
                    a,
                    sid,
                    changed=changed,
                    timestamp=timestamp,
                )
        fb = self.out / "feedback" / sid / a
        if res.status != GRADED or not any(fb.glob("*.html")):
            fb.mkdir(parents=True, exist_ok=True)
            for name in notebook_names:
                page = fb / f"{name}.html"
                if not page.exists():
                    page.write_text(_problem_page(res, name), encoding="utf-8")
        return kept


def _problem_page(res: StudentResult, notebook: str) -> str:
    return problem_page(
        res.assignment, notebook, res.status, res.message, res.score, res.max_score, res.cells
    )


def grade_jobs(
    plan,
    record: Callable,
    *,
    workers: int | None = None,
    keep_work: bool = False,
    progress: bool | None = None,
    log: Callable[[str], None] = print,
    sandbox: bool | None = None,
    regrade: bool = True,
    limits: sb.Limits | None = None,
) -> None:
    """Grade the students of ``plan.to_grade`` (a :class:`~ddglib.course.planning.Plan`).

    Each result is merged into the output folder as it arrives, keeping what graders entered
    there (:func:`~ddglib.course.nbgrader_glue.merge_submission`), and handed to
    ``record(result, found, answer_digests)``. The gradebook is backed up first when it already
    holds submissions of the assignment.
    """
    from tqdm.auto import tqdm

    from .gradebook import backup, has_submissions
    from .manual import answer_digests
    from .notices import scrub_paths
    from .planning import keeps_earlier

    course, assignment, out = plan.course, plan.assignment, plan.out
    work_root, timeout, names = plan.work_root, plan.timeout, plan.names
    workers = max(1, workers if workers is not None else (os.cpu_count() or 1))
    secrets = set()
    for p in course.source_notebooks(assignment):
        secrets |= nbs.secret_lines(nbs.read(p))["hidden test"]
    limits = limits or sb.Limits()
    available = sb.announce(log)
    use_bwrap = available.sandboxed if sandbox is None else bool(sandbox and available.sandboxed)
    if sandbox and not available.sandboxed:
        raise CourseError(f"--sandbox was asked for, but {available.describe()}")
    if available.sandboxed and not use_bwrap:
        log("WARNING: student code is NOT sandboxed (turned off for this run).")
    sandbox_settings = {
        "use_bwrap": use_bwrap,
        "limits": limits.to_dict(),
        "exclude": sorted({str(course.root.resolve()), str(Path(out).resolve())}),
    }
    stamp = _stamp(plan.settings_fp)
    template = _template(plan, stamp)
    regrade_settings = None
    if regrade:
        rplan = rg.load_plan(course.source / assignment, assignment, cell_time_limit=timeout)
        files = rg.prepare_worker_files(rplan, work_root / "_regrade")
        for n in files.notes:
            log(f"note: regrade: {n}")
        regrade_settings = {"plan": rplan, "files": files}
    db = Path(out) / "gradebook.db"
    if has_submissions(db, assignment):
        copy = backup(db, Path(out) / "backups", assignment)
        log(f"gradebook backed up to {copy} before grading again")
    output = _Output(out, course, assignment, template, timeout, stamp)
    found_by_id = {f.student_id: f for f in plan.to_grade}
    jobs = []
    for f in plan.to_grade:
        job = _job(f, assignment, course, template, names, work_root, plan.time_limit, timeout,
                   secrets)  # fmt: skip
        job.sandbox = sandbox_settings
        job.regrade = regrade_settings
        job.box_root = str(work_root / "boxes")
        jobs.append(job)
    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(
        total=len(jobs),
        desc=f"grading {assignment}",
        unit="student",
        disable=not show,
        file=sys.stderr,
    )
    n_done = 0
    try:
        for res in run_jobs(jobs, grade_student, workers):
            f = found_by_id[res.student_id]
            res.message = scrub_paths(res.message, [work_root])
            if not res.in_gradebook and keeps_earlier(
                plan, res.student_id, res.status, res.message, f.entries
            ):
                log(f"{res.student_id}: {res.status} ({res.message}); the earlier result stands")
                n_done += 1
                bar.update(1)
                continue
            now = answer_digests(f.files, plan.answers)
            record_before = plan.state.students.get(res.student_id, {})
            before = record_before.get("answers")
            if before is None:
                before = output.answers_before(res.student_id, plan.answers)
            graded_cells = [(c["notebook"], c["grade_id"]) for c in res.cells]
            changed = changed_grades(before, now, graded_cells, plan.answers)
            kept = output.add(res, names, changed=changed, timestamp=f.timestamp)
            again = [k for k in kept if k.answer_changed]
            if again:
                log(
                    f"{res.student_id}: answer changed since it was graded by hand, kept and "
                    "flagged to grade again: " + ", ".join(k.grade_id for k in again)
                )
            record(res, f, now)
            n_done += 1
            if not keep_work and res.course_dir:
                shutil.rmtree(res.course_dir, ignore_errors=True)
            bar.set_postfix_str(f"{res.student_id}: {res.status}")
            bar.update(1)
            if not show:
                log(
                    f"{res.student_id}: {res.status}, {res.score:g}/{res.max_score:g} "
                    f"({res.seconds:.1f} s){' - ' + res.message if res.message else ''}"
                    + (f" [{res.flag}]" if res.flag else "")
                )
    except KeyboardInterrupt:
        bar.close()
        log(
            f"\ninterrupted: {n_done} of {len(jobs)} students graded and saved in {out}; run "
            "the same command again to grade the others"
        )
        raise
    bar.close()


def _stamp(settings_fp: str) -> str:
    import nbgrader

    return f"{settings_fp} nbgrader {nbgrader.__version__}"


def _template(plan, stamp: str) -> Path:
    """The assignment's template course (source, generated release, a fresh gradebook).

    Kept in ``OUT/logs/template-<assignment>`` with the source and settings it was made from,
    so that a later run with the same ones does not generate it again (seconds per run).
    """
    cache = Path(plan.out) / "logs" / f"template-{plan.assignment}"
    marker = cache / "made-from"
    ok = (cache / "gradebook.db").is_file() and (cache / "release" / plan.assignment).is_dir()
    if ok and marker.is_file() and marker.read_text() == stamp:
        return cache
    fresh = prepare_template(
        plan.course, plan.assignment, plan.work_root / "_template", timeout=plan.timeout
    )
    new = cache.with_name(f"{cache.name}.new{os.getpid()}")
    shutil.rmtree(new, ignore_errors=True)
    shutil.copytree(fresh, new)
    (new / "made-from").write_text(stamp)
    shutil.rmtree(cache, ignore_errors=True)
    os.replace(new, cache)
    return fresh


def grade_class(
    course: Course,
    assignment: str,
    submissions: Path,
    out: Path,
    **options,
) -> list[StudentResult]:
    """Grade every submission of ``assignment`` in ``submissions`` into ``out``.

    The options are those of :func:`ddglib.course.planning.run_grading` (``workers``,
    ``sandbox``, ``regrade``, ``limits``, ``force``, ``roster``, ``students``, ``due``,
    ``late_policy``, ``extensions``, ...). Returns one result per student of the assignment in
    ``out`` (``reused`` for those not graded in this run), with the graders' scores included.

    Raises :class:`CourseError` for the instructor's mistakes (unknown assignment, missing
    submissions folder, no student folders); a student's problem is a row of grades.csv instead.
    """
    from .planning import run_grading

    run = run_grading(course, assignment, submissions, out, **options)
    graded = set(run.graded)
    return [
        StudentResult.from_row(c.row, reused=sid not in graded)
        for sid, c in sorted(run.rows.items())
    ]


def _job(
    f: Found, assignment, course, template, names, work_root, limit, timeout, secrets
) -> StudentJob:
    return StudentJob(
        student_id=f.student_id,
        assignment=assignment,
        base_config=str(course.config_file),
        template=str(template),
        files={k: str(v) for k, v in f.files.items()},
        notebook_names=names,
        work_dir=str(work_root / "students"),
        time_limit=limit,
        cell_timeout=timeout,
        notes=list(f.notes),
        secret_hidden=sorted(secrets),
    )
