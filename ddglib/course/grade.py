"""``ddg-course grade``: autograde a class, one student at a time, each in an isolated course.

For every student, :func:`grade_student` (a plain function of a picklable :class:`StudentJob`, so
that a process pool can run it) builds a temporary nbgrader course holding a copy of the
assignment's source and release, that one submission and its own gradebook, and runs autograde
and feedback there in a child process with a wall-clock limit. The main process then merges the
student's results into the output folder, which is itself an nbgrader course::

    OUT/grades.csv                       one row per (student, assignment)
    OUT/tests.csv                        one row per graded cell
    OUT/feedback/<student>/<assignment>/<notebook>.html   for the student (no hidden tests)
    OUT/gradebook.db                     the class's nbgrader gradebook
    OUT/submitted/, OUT/autograded/      instructor only (autograded notebooks hold hidden tests)
    OUT/source/, OUT/release/, OUT/nbgrader_config.py, OUT/logs/

One broken submission never stops the others: its row says what went wrong.
"""

from __future__ import annotations

import csv
import html
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import nbgrader_glue as glue
from . import notebooks as nbs
from .layout import Course, CourseError
from .release import prepare_template
from .submissions import Found, discover

__all__ = [
    "StudentJob",
    "StudentResult",
    "grade_student",
    "grade_class",
    "GRADES_COLUMNS",
    "run_jobs",
]

GRADES_COLUMNS = [
    "student_id",
    "assignment",
    "score",
    "max_score",
    "auto_score",
    "auto_max_score",
    "manual_max_score",
    "needs_manual_grading",
    "status",
    "message",
]
TESTS_COLUMNS = ["student_id", "assignment", "notebook", "grade_id", "kind", "score", "max_score"]

# status values of a row of grades.csv
GRADED = "graded"  # autograded; written answers may still await manual grading
MISSING = "missing"  # no notebook of the assignment in the student's folder
INVALID = "invalid"  # a notebook that is not a readable notebook, or a folder name that is no id
TIMEOUT = "timeout"  # grading took longer than the student's time limit and was stopped
FAILED = "failed"  # nbgrader could not grade the submission (e.g. the kernel died)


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

    def row(self) -> dict:
        d = asdict(self)
        out = {k: d[k] for k in GRADES_COLUMNS}
        for k in ("score", "max_score", "auto_score", "auto_max_score", "manual_max_score"):
            out[k] = f"{float(out[k]):g}"
        out["needs_manual_grading"] = "yes" if self.needs_manual_grading else "no"
        return out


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

    run = glue.run_isolated(course_dir, job.assignment, time_limit=job.time_limit)
    (course_dir / "grading-output.log").write_text(run.log, encoding="utf-8")
    if run.timed_out:
        return done(
            TIMEOUT,
            f"grading took longer than {job.time_limit:g} s and was stopped "
            f"(a cell that never finishes even after the cell timeout?)",
        )
    scores = glue.read_scores(course_dir / "gradebook.db", job.assignment, [job.student_id])
    autograded = course_dir / "autograded" / job.student_id / job.assignment
    if job.student_id not in scores or not autograded.is_dir():
        why = _errors_in_log(run.log) or f"nbgrader exited with status {run.returncode}"
        return done(FAILED, f"nbgrader could not grade the submission: {why}")
    cells = scores[job.student_id]
    res.cells = [asdict(c) for c in cells]
    res.auto_score = sum(c.score for c in cells if c.kind == "auto")
    res.score = sum(c.score for c in cells)
    res.needs_manual_grading = any(c.needs_manual_grade for c in cells)
    fb = course_dir / "feedback" / job.student_id / job.assignment
    if not run.feedback_ok or not fb.is_dir():
        notes.append("feedback could not be generated")
    else:
        for page in fb.glob("*.html"):
            text = nbs.visible_text(page)
            leaked = [s for s in job.secret_hidden if s in text]
            if leaked:
                page.unlink()
                notes.append(f"feedback {page.name} withheld: it showed hidden test code")
    return done(GRADED)


# ---------------------------------------------------------------------------------------------
# the class (main process)
# ---------------------------------------------------------------------------------------------


def run_jobs(
    jobs: list[StudentJob], worker: Callable[[StudentJob], StudentResult], n_workers: int = 1
):
    """Yield ``worker(job)`` for each job as it completes (a process pool if n_workers > 1)."""
    if n_workers <= 1 or len(jobs) <= 1:
        for job in jobs:
            yield worker(job)
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=n_workers) as pool:
        futures = [pool.submit(worker, job) for job in jobs]
        for fut in as_completed(futures):
            yield fut.result()


def _write_csv(path: Path, columns: list[str], rows: Iterable[dict]) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    with tmp.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    os.replace(tmp, path)


def _read_csv(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


class _Output:
    """The output folder: an nbgrader course that collects every student's results."""

    def __init__(self, out: Path, course: Course, assignment: str, template: Path, timeout):
        self.out = Path(out)
        self.assignment = assignment
        self.out.mkdir(parents=True, exist_ok=True)
        (self.out / "logs").mkdir(exist_ok=True)
        glue.write_course_config(self.out, course.config_file, timeout=timeout)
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
        self.grades = [r for r in _read_csv(self.out / "grades.csv")]
        self.tests = [r for r in _read_csv(self.out / "tests.csv")]

    def add(self, res: StudentResult, notebook_names: list[str]) -> None:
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
        if res.status == GRADED:
            glue.merge_submission(work / "gradebook.db", self.out / "gradebook.db", a, sid)
        fb = self.out / "feedback" / sid / a
        if res.status != GRADED or not any(fb.glob("*.html")):
            fb.mkdir(parents=True, exist_ok=True)
            for name in notebook_names:
                page = fb / f"{name}.html"
                if not page.exists():
                    page.write_text(_problem_page(res, name), encoding="utf-8")
        self.grades = [
            r for r in self.grades if not (r["student_id"] == sid and r["assignment"] == a)
        ]
        self.grades.append(res.row())
        self.grades.sort(key=lambda r: (r["assignment"], r["student_id"]))
        self.tests = [
            r for r in self.tests if not (r["student_id"] == sid and r["assignment"] == a)
        ]
        for c in res.cells:
            self.tests.append(
                {
                    "student_id": sid,
                    "assignment": a,
                    "notebook": c["notebook"],
                    "grade_id": c["grade_id"],
                    "kind": c["kind"],
                    "score": f"{c['score']:g}",
                    "max_score": f"{c['max_score']:g}",
                }
            )
        self.tests.sort(key=lambda r: (r["assignment"], r["student_id"], r["notebook"]))
        _write_csv(self.out / "grades.csv", GRADES_COLUMNS, self.grades)
        _write_csv(self.out / "tests.csv", TESTS_COLUMNS, self.tests)


def _problem_page(res: StudentResult, notebook: str) -> str:
    text = {
        MISSING: "No notebook of this assignment was found in your submission.",
        INVALID: "Your submission could not be graded.",
        TIMEOUT: "Grading your notebook took too long and was stopped.",
        FAILED: "Your notebook could not be graded.",
    }.get(res.status, "Feedback for this notebook could not be generated.")
    return (
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>"
        f"{html.escape(res.assignment)}: {html.escape(notebook)}</title></head><body>\n"
        f"<h1>{html.escape(res.assignment)} &mdash; {html.escape(notebook)}.ipynb</h1>\n"
        f"<p>{html.escape(text)}</p>\n<p>Details: {html.escape(res.message or 'none')}</p>\n"
        f"<p>Score: {res.score:g} / {res.max_score:g}</p>\n</body></html>\n"
    )


def _default_time_limit(template: Path, assignment: str, cell_timeout: int) -> float:
    n_cells = sum(
        sum(1 for c in nbs.read(p).cells if c.cell_type == "code")
        for p in (template / "release" / assignment).glob("*.ipynb")
    )
    return float(cell_timeout * (n_cells + 2) + 120)


def grade_class(
    course: Course,
    assignment: str,
    submissions: Path,
    out: Path,
    *,
    cell_timeout: int | None = None,
    student_time_limit: float | None = None,
    workers: int = 1,
    keep_work: bool = False,
    progress: bool | None = None,
    log: Callable[[str], None] = print,
) -> list[StudentResult]:
    """Grade every submission of ``assignment`` in ``submissions`` into ``out`` (see the module).

    Raises :class:`CourseError` for the instructor's mistakes (unknown assignment, missing
    submissions folder, no student folders); a student's problem is a row of grades.csv instead.
    """
    from tqdm.auto import tqdm

    course.require(assignment)
    submissions = Path(submissions)
    if not submissions.exists():
        raise CourseError(f"submissions folder {submissions} does not exist")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise CourseError(f"--out {out} exists and is not a folder")
    timeout = int(
        cell_timeout if cell_timeout is not None else (course.settings.get("timeout") or 30)
    )
    names = course.notebook_names(assignment)
    secrets = set()
    for p in course.source_notebooks(assignment):
        secrets |= nbs.secret_lines(nbs.read(p))["hidden test"]

    work_root = Path(tempfile.mkdtemp(prefix=f"ddg-grade-{assignment}-"))
    try:
        found, notes = discover(submissions, assignment, names, work_root)
        for n in notes:
            log(f"note: {n}")
        template = prepare_template(course, assignment, work_root / "_template", timeout=timeout)
        limit = student_time_limit or _default_time_limit(template, assignment, timeout)
        output = _Output(out, course, assignment, template, timeout)
        jobs, results = [], []
        for f in found:
            if not f.valid_id:
                res = StudentResult(
                    f.student_id,
                    assignment,
                    INVALID,
                    message="the folder name is not a usable student id "
                    "(letters, digits, and . _ @ + - only)",
                )
                res.auto_max_score, res.manual_max_score = _max_scores(template, assignment)
                res.max_score = res.auto_max_score + res.manual_max_score
                output.add(res, names)
                results.append(res)
                continue
            jobs.append(
                _job(f, assignment, course, template, names, work_root, limit, timeout, secrets)
            )
        show = sys.stderr.isatty() if progress is None else progress
        bar = tqdm(
            total=len(jobs),
            desc=f"grading {assignment}",
            unit="student",
            disable=not show,
            file=sys.stderr,
        )
        for res in run_jobs(jobs, grade_student, workers):
            output.add(res, names)
            if not keep_work and res.course_dir:
                shutil.rmtree(res.course_dir, ignore_errors=True)
            results.append(res)
            bar.set_postfix_str(f"{res.student_id}: {res.status}")
            bar.update(1)
            if not show:
                log(
                    f"{res.student_id}: {res.status}, {res.score:g}/{res.max_score:g} "
                    f"({res.seconds:.1f} s){' - ' + res.message if res.message else ''}"
                )
        bar.close()
    finally:
        if keep_work:
            log(f"work folders kept in {work_root}")
        else:
            shutil.rmtree(work_root, ignore_errors=True)
    return sorted(results, key=lambda r: r.student_id)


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
