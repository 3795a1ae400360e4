"""nbgrader's converters and gradebook, for the rest of ``ddglib.course``.

A *course folder* here is a small nbgrader course on disk::

    <course>/nbgrader_config.py      the kit's config with root / folder names overridden
    <course>/source/<assignment>/    copy of solutions/<assignment>
    <course>/release/<assignment>/   generated student version
    <course>/gradebook.db
    <course>/submitted/<student>/<assignment>/<notebook>.ipynb
    <course>/autograded/..., <course>/feedback/...

:func:`make_course` builds one; :func:`generate`, :func:`autograde` and :func:`feedback` run
nbgrader's converters on it in this process; :func:`run_isolated` runs autograde and feedback in a
child Python process with a wall-clock limit (student code runs there, in nbgrader's kernel);
:func:`read_scores` reads the gradebook; :func:`merge_submission` copies one student's automatic
grades into another gradebook by names (assignment, notebook, cell), not by database ids, keeping
what graders entered there; :func:`set_deadlines` writes due dates, extensions and late penalties.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

__all__ = [
    "CONFIG_NAME",
    "load_config_values",
    "write_course_config",
    "make_course",
    "generate",
    "autograde",
    "feedback",
    "run_isolated",
    "IsolatedRun",
    "CellScore",
    "read_scores",
    "merge_submission",
    "KeptGrade",
    "set_deadlines",
    "validate_notebook",
    "ValidationProblem",
]

CONFIG_NAME = "nbgrader_config.py"
LOGGER_NAME = "ddglib.course"
log = logging.getLogger(LOGGER_NAME)


# ---------------------------------------------------------------------------------------------
# configuration
# ---------------------------------------------------------------------------------------------


def _scripts_on_path() -> None:
    """nbgrader runs the ``alembic`` command when it creates a gradebook: find it beside Python.

    A console script run from a virtual environment that is not activated has the environment's
    ``bin`` folder off ``PATH``.
    """
    bindir = str(Path(sys.executable).parent)
    parts = os.environ.get("PATH", "").split(os.pathsep)
    if bindir not in parts:
        os.environ["PATH"] = os.pathsep.join([bindir, *[p for p in parts if p]])


def _load_config(path: Path):
    from traitlets.config.loader import PyFileConfigLoader

    loader = PyFileConfigLoader(path.name, path=str(path.parent))
    return loader.load_config()


def load_config_values(config_file: Path) -> dict:
    """The settings of a course's nbgrader_config.py that ddg-course needs (folders, timeout)."""
    cfg = _load_config(Path(config_file))
    cd = cfg.CourseDirectory if "CourseDirectory" in cfg else {}
    timeout = None
    for section in ("Execute", "ExecutePreprocessor"):
        if section in cfg and "timeout" in cfg[section]:
            timeout = cfg[section]["timeout"]
            break
    return {
        "source_directory": cd.get("source_directory", "source"),
        "release_directory": cd.get("release_directory", "release"),
        "course_id": cd.get("course_id", ""),
        "timeout": timeout,
    }


def write_course_config(course_dir: Path, base_config: Path, *, timeout: int | None = None) -> Path:
    """Write ``course_dir/nbgrader_config.py``: the kit's config, then overrides for this folder.

    The overrides point nbgrader at ``course_dir`` with the standard folder names; ``timeout``
    (seconds per cell) replaces the kit's cell timeout when given.
    """
    course_dir = Path(course_dir).resolve()
    lines = [
        Path(base_config).read_text(encoding="utf-8").rstrip(),
        "",
        "# ---- overrides for this grading folder (written by ddg-course) ----",
        f"c.CourseDirectory.root = {str(course_dir)!r}",
        'c.CourseDirectory.source_directory = "source"',
        'c.CourseDirectory.release_directory = "release"',
        'c.CourseDirectory.submitted_directory = "submitted"',
        'c.CourseDirectory.autograded_directory = "autograded"',
        'c.CourseDirectory.feedback_directory = "feedback"',
        f"c.CourseDirectory.db_url = {('sqlite:///' + str(course_dir / 'gradebook.db'))!r}",
    ]
    if timeout is not None:
        lines += [
            f"c.Execute.timeout = {int(timeout)}",
            f"c.ExecutePreprocessor.timeout = {int(timeout)}",
        ]
    path = course_dir / CONFIG_NAME
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def make_course(
    course_dir: Path,
    base_config: Path,
    assignment: str,
    source: Path,
    release: Path | None = None,
    gradebook: Path | None = None,
    timeout: int | None = None,
) -> Path:
    """Create a course folder holding ``source`` (optionally ``release`` and a gradebook copy)."""
    course_dir = Path(course_dir)
    course_dir.mkdir(parents=True, exist_ok=True)
    write_course_config(course_dir, base_config, timeout=timeout)
    _copytree(Path(source), course_dir / "source" / assignment)
    if release is not None:
        _copytree(Path(release), course_dir / "release" / assignment)
    if gradebook is not None:
        shutil.copy2(gradebook, course_dir / "gradebook.db")
    return course_dir


def _copytree(src: Path, dst: Path) -> None:
    if dst.exists():
        shutil.rmtree(dst)
    shutil.copytree(
        src, dst, ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__", "*.pyc")
    )


# ---------------------------------------------------------------------------------------------
# nbgrader's converters, in this process
# ---------------------------------------------------------------------------------------------


@contextlib.contextmanager
def _nbgrader_logging(logfile: Path | None, level=logging.INFO):
    """Send nbgrader's log (the "traitlets" logger) to ``logfile`` while the block runs."""
    logger = logging.getLogger("traitlets")
    handler = None
    old_level, old_propagate = logger.level, logger.propagate
    if logfile is not None:
        handler = logging.FileHandler(logfile, encoding="utf-8")
        handler.setFormatter(logging.Formatter("[%(levelname)s %(asctime)s] %(message)s"))
        logger.addHandler(handler)
        logger.propagate = False
    logger.setLevel(level)
    try:
        yield logger
    finally:
        if handler is not None:
            logger.removeHandler(handler)
            handler.close()
        logger.setLevel(old_level)
        logger.propagate = old_propagate


def _converter(cls, course_dir: Path, assignment: str, student: str = "*"):
    from nbgrader.coursedir import CourseDirectory

    _scripts_on_path()
    cfg = _load_config(Path(course_dir) / CONFIG_NAME)
    coursedir = CourseDirectory(config=cfg)
    coursedir.assignment_id = assignment
    coursedir.student_id = student
    conv = cls(coursedir=coursedir, config=cfg)
    conv.force = True
    return conv


# nbgrader's converters change the working directory and the "traitlets" logger of the whole
# process: one at a time, should two threads ever call them.
_CONVERTER_LOCK = threading.Lock()


def _run_converter(cls, course_dir, assignment, student="*", logfile=None) -> bool:
    from nbgrader.converters.base import NbGraderException

    with _CONVERTER_LOCK, _nbgrader_logging(logfile):
        conv = _converter(cls, Path(course_dir), assignment, student)
        try:
            conv.start()
        except NbGraderException as err:
            logging.getLogger("traitlets").error("nbgrader stopped with: %s", err)
            return False
    return True


def generate(course_dir: Path, assignment: str, logfile: Path | None = None) -> bool:
    """``nbgrader generate_assignment``: write ``release/<assignment>`` and the gradebook."""
    from nbgrader.converters import GenerateAssignment

    return _run_converter(GenerateAssignment, course_dir, assignment, ".", logfile)


def autograde(
    course_dir: Path, assignment: str, student: str = "*", logfile: Path | None = None
) -> bool:
    """``nbgrader autograde`` for every submission (or one student) of the course folder.

    Returns False when nbgrader reports that some submission failed (for example a kernel that
    died); the others are graded all the same.
    """
    from nbgrader.converters import Autograde

    return _run_converter(Autograde, course_dir, assignment, student, logfile)


def feedback(
    course_dir: Path, assignment: str, student: str = "*", logfile: Path | None = None
) -> bool:
    """``nbgrader generate_feedback`` (with HideHiddenTests, named in the config)."""
    from nbgrader.converters import GenerateFeedback

    return _run_converter(GenerateFeedback, course_dir, assignment, student, logfile)


# ---------------------------------------------------------------------------------------------
# autograde + feedback in a child process, with a wall-clock limit
# ---------------------------------------------------------------------------------------------


def _die_with_parent() -> None:
    """In the child: get SIGKILL when the grading process dies (Linux), leaving no orphan."""
    try:
        import ctypes

        ctypes.CDLL(None).prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


@dataclass
class IsolatedRun:
    """What happened in the child process that autograded a course folder (and made feedback)."""

    returncode: int | None
    seconds: float
    timed_out: bool
    log: str
    autograde_ok: bool = False
    feedback_ok: bool = False


def run_isolated(
    course_dir: Path,
    assignment: str,
    *,
    make_feedback: bool = True,
    time_limit: float | None = None,
    python: str | None = None,
) -> IsolatedRun:
    """Autograde every submission of ``course_dir`` (then generate feedback) in a child process.

    The child is its own process group; past ``time_limit`` seconds the whole group (the child
    and the notebook kernels it started) is killed. Its log is ``course_dir/grading.log``.
    A later sandbox wraps exactly this command line.
    """
    course_dir = Path(course_dir).resolve()
    logfile = course_dir / "grading.log"
    status_file = course_dir / "grading-status.json"
    status_file.unlink(missing_ok=True)
    cmd = [
        python or sys.executable,
        "-m",
        "ddglib.course.nbgrader_glue",
        "grade",
        str(course_dir),
        assignment,
        "--log",
        str(logfile),
        "--status",
        str(status_file),
    ]
    if not make_feedback:
        cmd.append("--no-feedback")
    env = dict(os.environ)
    env.setdefault("PYTHONUNBUFFERED", "1")
    start = time.monotonic()
    proc = subprocess.Popen(
        cmd,
        cwd=course_dir,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
        preexec_fn=_die_with_parent if sys.platform.startswith("linux") else None,
    )
    timed_out = False
    try:
        out, _ = proc.communicate(timeout=time_limit)
    except subprocess.TimeoutExpired:
        timed_out = True
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
    finally:
        with contextlib.suppress(ProcessLookupError):  # kernels left behind by the child
            os.killpg(proc.pid, signal.SIGKILL)
    seconds = time.monotonic() - start
    text = out.decode("utf-8", "replace") if out else ""
    if logfile.exists():
        text = logfile.read_text(encoding="utf-8", errors="replace") + text
    run = IsolatedRun(returncode=proc.returncode, seconds=seconds, timed_out=timed_out, log=text)
    if status_file.exists():
        status = json.loads(status_file.read_text())
        run.autograde_ok = bool(status.get("autograde"))
        run.feedback_ok = bool(status.get("feedback"))
    return run


# ---------------------------------------------------------------------------------------------
# gradebook
# ---------------------------------------------------------------------------------------------


@dataclass
class CellScore:
    """One graded cell of one student's notebook."""

    notebook: str
    grade_id: str
    kind: str  # "auto" (a code test cell) | "manual" (a written answer or task)
    score: float
    max_score: float
    needs_manual_grade: bool
    auto_score: float | None = None
    manual_score: float | None = None


@dataclass
class SubmissionScores:
    student_id: str
    cells: list[CellScore] = field(default_factory=list)

    def to_dict(self):
        return asdict(self)


def _db_url(course_dir: Path) -> str:
    return "sqlite:///" + str(Path(course_dir).resolve() / "gradebook.db")


def read_scores(
    db: Path, assignment: str, students: list[str] | None = None
) -> dict[str, list[CellScore]]:
    """Per-cell scores of each student's submission of ``assignment`` in the gradebook ``db``.

    Students without an autograded submission are left out.
    """
    from nbgrader.api import Gradebook, MissingEntry

    out: dict[str, list[CellScore]] = {}
    with Gradebook("sqlite:///" + str(Path(db).resolve())) as gb:
        ids = students if students is not None else [s.id for s in gb.students]
        for sid in ids:
            try:
                sub = gb.find_submission(assignment, sid)
            except MissingEntry:
                continue
            cells = []
            for nb in sub.notebooks:
                for g in nb.grades:
                    kind = "auto" if g.cell_type == "code" else "manual"
                    cells.append(
                        CellScore(
                            notebook=nb.name,
                            grade_id=g.name,
                            kind=kind,
                            score=float(g.score or 0.0),
                            max_score=float(g.max_score),
                            needs_manual_grade=bool(g.needs_manual_grade),
                            auto_score=g.auto_score,
                            manual_score=g.manual_score,
                        )
                    )
            out[sid] = cells
    return out


@dataclass
class KeptGrade:
    """A grader's score or comment that :func:`merge_submission` kept over a regrade."""

    notebook: str
    grade_id: str
    manual_score: float | None
    extra_credit: float | None
    comment: str | None
    answer_changed: bool


def merge_submission(
    src_db: Path,
    dst_db: Path,
    assignment: str,
    student: str,
    *,
    changed: set[tuple[str, str]] | frozenset = frozenset(),
    timestamp=None,
    extension=None,
    late_penalty: float | None = None,
) -> list[KeptGrade]:
    """Copy ``student``'s automatic grading of ``assignment`` from ``src_db`` into ``dst_db``.

    Rows are matched by names (notebook, cell), so the two gradebooks only need the same
    assignment, not the same database ids. An earlier submission of the student in ``dst_db`` is
    updated in place, in one transaction: the automatic scores and comments are replaced, and
    everything a grader entered (manual scores, extra credit, manual comments) is kept. For the
    cells in ``changed`` (their answer differs from the one graded by hand, see
    :mod:`.manual`) the grader's score is kept but the cell is marked as needing manual grading
    again. ``timestamp`` (naive UTC), ``extension`` (a timedelta) and ``late_penalty`` (points,
    spread over the notebooks by their maximum scores) are nbgrader's own submission fields.
    Returns the grader's entries that were kept.
    """
    from nbgrader.api import Comment, Grade, Gradebook, MissingEntry, SubmittedNotebook

    _scripts_on_path()
    kept: list[KeptGrade] = []
    with (
        Gradebook("sqlite:///" + str(Path(src_db).resolve())) as src,
        Gradebook("sqlite:///" + str(Path(dst_db).resolve())) as dst,
    ):
        s_sub = src.find_submission(assignment, student)
        try:
            dst.find_student(student)
        except MissingEntry:
            s_student = s_sub.student
            dst.add_student(
                student,
                first_name=s_student.first_name,
                last_name=s_student.last_name,
                email=s_student.email,
            )
        try:
            d_sub = dst.find_submission(assignment, student)
        except MissingEntry:
            d_sub = dst.add_submission(assignment, student)
        d_sub.timestamp = timestamp if timestamp is not None else s_sub.timestamp
        if extension is not None:
            d_sub.extension = extension
        d_nbs = {nb.name: nb for nb in d_sub.notebooks}
        for notebook in d_sub.assignment.notebooks:  # cells added to the assignment since
            d_nb = d_nbs.get(notebook.name)
            if d_nb is None:
                d_nb = d_nbs[notebook.name] = SubmittedNotebook(notebook=notebook, assignment=d_sub)
            have_g = {g.cell_id for g in d_nb.grades}
            have_c = {c.cell_id for c in d_nb.comments}
            for cell in [*notebook.grade_cells, *notebook.task_cells]:
                if cell.id not in have_g:
                    Grade(cell_id=cell.id, notebook=d_nb)
            for cell in [*notebook.solution_cells, *notebook.task_cells]:
                if cell.id not in have_c:
                    Comment(cell_id=cell.id, notebook=d_nb)
        dst.db.flush()
        total_max = sum(nb.max_score for nb in d_sub.notebooks) or 1.0
        for s_nb in s_sub.notebooks:
            d_nb = d_nbs.get(s_nb.name)
            if d_nb is None:
                continue
            d_grades = {g.name: g for g in d_nb.grades}
            d_comments = {c.name: c for c in d_nb.comments}
            d_nb.flagged = bool(s_nb.flagged)
            if late_penalty is not None:
                d_nb.late_submission_penalty = float(late_penalty) * d_nb.max_score / total_max
            for g in s_nb.grades:
                d = d_grades.get(g.name)
                if d is None:
                    continue
                d.auto_score = g.auto_score
                graded_by_hand = d.manual_score is not None or d.extra_credit is not None
                comment = d_comments.get(g.name)
                has_comment = comment is not None and bool(comment.manual_comment)
                if not graded_by_hand:
                    d.needs_manual_grade = g.needs_manual_grade
                else:
                    again = (s_nb.name, g.name) in changed
                    d.needs_manual_grade = bool(again)
                    if again:
                        d_nb.flagged = True
                if graded_by_hand or has_comment:
                    kept.append(
                        KeptGrade(
                            s_nb.name,
                            g.name,
                            d.manual_score,
                            d.extra_credit,
                            comment.manual_comment if has_comment else None,
                            (s_nb.name, g.name) in changed,
                        )
                    )
            for cm in s_nb.comments:
                d = d_comments.get(cm.name)
                if d is not None:
                    d.auto_comment = cm.auto_comment
        dst.db.commit()
    return kept


def set_deadlines(
    db: Path,
    assignment: str,
    *,
    duedate=None,
    penalties: dict[str, float] | None = None,
    extensions: dict | None = None,
    students: dict[str, dict] | None = None,
) -> None:
    """Write nbgrader's due date, late penalties (points), extensions and student names."""
    from nbgrader.api import Gradebook, MissingEntry

    _scripts_on_path()
    with Gradebook("sqlite:///" + str(Path(db).resolve())) as gb:
        a = gb.find_assignment(assignment)
        if duedate is not None:
            a.duedate = duedate
        for sid, info in (students or {}).items():
            try:
                st = gb.find_student(sid)
            except MissingEntry:
                continue
            for k, v in info.items():
                if v and hasattr(st, k):
                    setattr(st, k, v)
        for sub in a.submissions:
            sid = sub.student_id
            if extensions is not None and sid in extensions:
                sub.extension = extensions[sid]
            if penalties is not None and sid in penalties:
                total = sum(nb.max_score for nb in sub.notebooks) or 1.0
                for nb in sub.notebooks:
                    nb.late_submission_penalty = penalties[sid] * nb.max_score / total
        gb.db.commit()


# ---------------------------------------------------------------------------------------------
# validation (nbgrader validate exits 0 even when tests fail: use its Validator)
# ---------------------------------------------------------------------------------------------


@dataclass
class ValidationProblem:
    """One reason a notebook is not ready to hand in, as ``ddg-course validate`` reports it."""

    kind: str  # "test failed" | "no answer yet" | "locked cell edited" | "cell type changed"
    cell: str  # the cell's grade id (or the first line of its source)
    points: float | None
    message: str = ""


_EXCEPTION_LINE = re.compile(r"^[A-Za-z_][\w.]*(Error|Exception|Exit|Interrupt|Warning)\b.*")


def _error_message(raw: str) -> str:
    """The exception and its message from a traceback's text (colour codes and frames dropped)."""
    from nbconvert.filters import strip_ansi

    lines = strip_ansi(raw or "").rstrip().split("\n")
    for i in range(len(lines) - 1, -1, -1):
        if _EXCEPTION_LINE.match(lines[i]):
            return "\n".join(ln.rstrip() for ln in lines[i:]).strip()
    return next((ln.strip() for ln in reversed(lines) if ln.strip()), "")


@contextlib.contextmanager
def _kernel_output_to(path: Path):
    """Send file descriptor 2 (the kernel's inherited stderr: its start-up warnings) to a file."""
    sys.stderr.flush()
    saved = os.dup(2)
    with open(path, "wb") as f:
        os.dup2(f.fileno(), 2)
    try:
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)
        os.close(saved)


def validate_notebook(path: Path, timeout: int | None = None) -> list[ValidationProblem]:
    """Run a notebook as nbgrader's Validate button does; return what is not ready to hand in.

    Every cell is executed (nbgrader's ``Validator``, the same API as the Validate button); the
    result names each failing test cell with its points and the error's message, each written
    answer that still holds the placeholder text, and each locked cell that was edited. An empty
    list means every test passes and every written answer has an answer. The kernel's own
    start-up warnings are kept off the terminal.
    """
    import io
    import tempfile

    import nbformat
    from nbgrader.validator import Validator
    from traitlets.config import Config

    path = Path(path)
    nb = nbformat.read(str(path), as_version=4)
    cfg = Config()
    if timeout is not None:
        cfg.Execute.timeout = int(timeout)
        cfg.ExecutePreprocessor.timeout = int(timeout)
    v = Validator(config=cfg)
    v.stream = io.StringIO()
    with tempfile.TemporaryDirectory(prefix="ddg-validate-") as tmp:
        errlog = Path(tmp) / "kernel-stderr.txt"
        try:
            with _kernel_output_to(errlog), _nbgrader_logging(None, level=logging.ERROR):
                result = v.validate(str(path))
        except Exception as err:
            tail = errlog.read_text(encoding="utf-8", errors="replace").strip()[-2000:]
            raise RuntimeError(
                f"the notebook could not be run: {type(err).__name__}: {err}"
                + (f"\n{tail}" if tail else "")
            ) from None

    def graded(cell):
        meta = cell.get("metadata", {}).get("nbgrader", {})
        return meta if (meta.get("grade") or meta.get("locked")) else None

    cells = [(c, graded(c)) for c in nb.cells if graded(c)]
    question = {}  # grade id of a written answer -> the question above it
    for before, cell in zip(nb.cells, nb.cells[1:], strict=False):
        gid = (graded(cell) or {}).get("grade_id")
        if gid and cell.cell_type == "markdown" and before.cell_type == "markdown":
            text = " ".join(before.source.replace("**", "").split())
            question[gid] = text if len(text) <= 160 else text[:157] + "..."

    def find(source: str, start: int) -> tuple[int, dict | None, str]:
        for i in range(start, len(cells)):
            if cells[i][0].source.strip() == source.strip():
                return i + 1, cells[i][1], cells[i][0].cell_type
        return start, None, "code"

    problems = []
    for item in result.get("type_changed", []):
        problems.append(
            ValidationProblem(
                "cell type changed",
                item.get("source", "").strip().split("\n")[0][:60],
                None,
                f"a {item.get('old_type')} cell should be a {item.get('new_type')} cell",
            )
        )
    for key, kind in (("changed", "locked cell edited"), ("failed", "test failed")):
        pos = 0
        for item in result.get(key, []):
            pos, meta, cell_type = find(item.get("source", ""), pos)
            name = (meta or {}).get("grade_id") or item.get("source", "").strip().split("\n")[0]
            points = (meta or {}).get("points")
            points = float(points) if points is not None else None
            if kind == "test failed" and cell_type == "markdown":
                problems.append(
                    ValidationProblem("no answer yet", name, points, question.get(name, ""))
                )
                continue
            message = "" if kind != "test failed" else _error_message(item.get("raw_error", ""))
            problems.append(ValidationProblem(kind, name, points, message))
    return problems


# ---------------------------------------------------------------------------------------------
# child-process entry point: python -m ddglib.course.nbgrader_glue grade COURSE ASSIGNMENT
# ---------------------------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m ddglib.course.nbgrader_glue")
    sub = parser.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser(
        "grade", help="autograde every submission of a course folder, then make feedback"
    )
    g.add_argument("course")
    g.add_argument("assignment")
    g.add_argument("--log")
    g.add_argument("--status")
    g.add_argument("--no-feedback", action="store_true")
    args = parser.parse_args(argv)
    logfile = Path(args.log) if args.log else None
    status = {"autograde": False, "feedback": False}

    def save():
        if args.status:
            Path(args.status).write_text(json.dumps(status))

    status["autograde"] = autograde(Path(args.course), args.assignment, "*", logfile)
    save()
    if not args.no_feedback:
        status["feedback"] = feedback(Path(args.course), args.assignment, "*", logfile)
        save()
    return 0


if __name__ == "__main__":
    sys.exit(main())
