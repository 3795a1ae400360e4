"""``ddg-course check``: the proofs that the course's grading works, run by the test command.

For each assignment:

``structure``
    the solution notebooks are well formed (:func:`ddglib.course.notebooks.lint_solution`), and
    each declares, in a locked cell, every function the integrity regrade blocks
    (``G.off_limits(...)``, :func:`off_limits_problems`), so that the visible tests and
    ``ddg-course validate`` refuse the same calls as grading.
``release``
    ``exercises/<assignment>`` is exactly what ``ddg-course release`` generates (no drift).
``no-leak``
    no line of solution code, hidden test or model answer appears in any file of the release.
``solution``
    the solution notebook, submitted as it is, scores full automatic points.
``release-zero``
    the released notebook, submitted unchanged, scores zero, and the grader does not fail on it.
``mistakes``
    each typical wrong submission of ``tests/submissions/<assignment>.toml`` scores strictly
    between zero and full and loses its points exactly on the test cells the file names.
``feedback``
    the kit's feedback pages (:func:`ddglib.course.feedback.publish_feedback`) show no hidden
    test code, no test cell shows a value (nbgrader would read a number left as a test cell's
    output as partial credit), and where a wrong submission's entry names ``error_image``
    cells, the integrity regrade draws the error on the mesh and its feedback page shows it.

All submissions of one assignment are autograded in one nbgrader run (one student id each) in a
temporary course; assignments run in parallel on ``workers`` processes.
"""

from __future__ import annotations

import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import nbgrader_glue as glue
from . import notebooks as nbs
from .layout import STUDENT_ID, Course
from .release import prepare_template, release_differences

__all__ = ["CheckResult", "check_assignment", "run_checks", "off_limits_problems"]


@dataclass
class CheckResult:
    assignment: str
    name: str
    ok: bool
    details: list[str] = field(default_factory=list)
    seconds: float = 0.0

    def __str__(self) -> str:
        head = f"{'PASS' if self.ok else 'FAIL'}  {self.assignment}: {self.name}"
        return head + "".join(f"\n      - {d}" for d in self.details)


def _missing_error_images(combined, feedback: Path, grade_ids: list[str]) -> list[str]:
    """The cells of ``grade_ids`` that failed without an error image in the feedback page.

    The images are the integrity regrade's (drawn by the grading process from the student's
    results); the feedback never shows pictures the student's kernel made in a test cell."""
    pages = " ".join(p.read_text(encoding="utf-8") for p in feedback.glob("*.html"))
    verdicts = {c.grade_id: c for c in combined.cells}
    problems = []
    for gid in grade_ids:
        v = verdicts.get(gid)
        if v is None or v.regrade_status != "fail":
            problems.append(f"{gid} did not fail in the regrade, so it shows no error image")
        elif not v.images:
            problems.append(f"{gid} failed without an image of the error on the mesh")
        elif not any(png[:200] in pages for png in v.images):
            problems.append(f"the feedback page does not show {gid}'s error image")
    return problems


def off_limits_problems(source_dir: Path, assignment: str) -> list[str]:
    """What keeps the notebook's off-limits functions from being the regrade's, as sentences.

    The notebook side traps what a locked cell declares with ``G.off_limits(...)`` (and test
    cells with ``G.forbid(...)``); the regrade blocks that, plus every ddglib function the
    solution cells define and ``regrade.toml``'s ``block``. The two must be the same set, and
    every declared ddglib name must exist, or an honest student would pass the visible tests and
    fail at grading (or the reverse).
    """
    from ddglib.course import grading

    from .regrade import load_plan

    plan = load_plan(Path(source_dir), assignment)
    problems = []
    declared: set[str] = set()
    for path in sorted(Path(source_dir).glob("*.ipynb")):
        found = False
        for cell in nbs.read(path).cells:
            meta = nbs.nbgrader_meta(cell)
            if cell.cell_type != "code" or meta.get("solution"):
                continue
            names = grading.declared_off_limits(nbs._source(cell))
            declared |= set(names)
            if names and not meta.get("grade") and "off_limits" in nbs._source(cell):
                found = True
                if not meta.get("locked"):
                    problems.append(
                        f"{path.name}: the cell that declares the off-limits functions is not "
                        "locked (nbgrader would not restore it if a student edited it)"
                    )
        if not found:
            problems.append(
                f"{path.name}: no locked cell declares the off-limits functions with "
                "G.off_limits(...)"
            )
    for name in sorted(set(plan.blocked) - declared):
        problems.append(
            f"the regrade blocks {name}, but the notebook does not declare it off limits: the "
            "visible tests would let a call of it through that grading refuses"
        )
    for name in sorted(declared):
        if name.startswith("ddglib.") and grading._resolve(name) is None:
            problems.append(f"{name} is declared off limits, but ddglib has no such function")
    return problems


def _regrade_for_feedback(course: Course, assignment: str, course_dir: Path, sid: str, scores):
    """Regrade one autograded submission of the check's course and write its verdicts."""
    from . import integrity
    from . import regrade as rg
    from . import sandbox as sb
    from .feedback import write_verdicts

    plan = rg.load_plan(course.source / assignment, assignment)
    files = rg.prepare_worker_files(plan, course_dir / "regrade-files" / sid)
    submitted = course_dir / "submitted" / sid / assignment
    books = {p.stem: p for p in submitted.glob("*.ipynb")}
    result = rg.regrade(
        plan,
        files,
        books,
        course_dir / "regrade" / sid,
        use_bwrap=sb.availability().sandboxed,
        exclude=[course.root],
    )
    auto_max = {(t.notebook, t.grade_id): t.points for t in plan.test_cells}
    nb_scores = {(c.notebook, c.grade_id): c.score for c in scores if c.kind == "auto"}
    combined = integrity.combine(auto_max, nb_scores, result)
    write_verdicts(course_dir / "autograded" / sid / assignment, combined, sandboxed=False)
    return combined


def _scan_for_secrets(folder: Path, secrets: dict[str, set[str]]) -> list[str]:
    found = []
    markers = ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        text = nbs.visible_text(path)
        for m in markers:
            if m in text:
                found.append(f"{path.name} contains the marker {m!r}")
        for kind, lines in secrets.items():
            hits = sorted(s for s in lines if s in text)
            if hits:
                found.append(
                    f"{path.name} contains {len(hits)} line(s) of {kind}, e.g. {hits[0]!r}"
                )
    return found


def _test_cells_show_values(autograded: Path) -> list[str]:
    out = []
    for path in sorted(autograded.glob("*.ipynb")):
        for cell in nbs.graded_cells(nbs.read(path)):
            meta = nbs.nbgrader_meta(cell)
            if cell.cell_type == "code" and meta.get("grade") and not meta.get("solution"):
                if any(o.get("output_type") == "execute_result" for o in cell.get("outputs", [])):
                    out.append(
                        f"{path.name}: test cell {meta['grade_id']} ends with an expression that "
                        f"shows a value (nbgrader would read a number as partial credit)"
                    )
    return out


def check_assignment(course: Course, assignment: str, workdir: Path) -> list[CheckResult]:
    """Run every proof for one assignment in ``workdir``; return one result per proof."""
    results: list[CheckResult] = []
    t0 = time.monotonic()

    def add(name, problems, start):
        results.append(
            CheckResult(assignment, name, not problems, list(problems), time.monotonic() - start)
        )

    # structure ---------------------------------------------------------------------------
    start = time.monotonic()
    sources = {p.stem: nbs.read(p) for p in course.source_notebooks(assignment)}
    problems = []
    for name, nb in sources.items():
        problems += nbs.lint_solution(nb, f"{assignment}/{name}.ipynb")
    problems += [
        f"{assignment}: {p}" for p in off_limits_problems(course.source / assignment, assignment)
    ]
    add("structure", problems, start)

    # release drift and leaks ---------------------------------------------------------------
    start = time.monotonic()
    template = prepare_template(course, assignment, workdir / "template")
    generated = template / "release" / assignment
    add(
        "release (exercises/ is what `ddg-course release` generates)",
        release_differences(generated, course.release / assignment),
        start,
    )
    start = time.monotonic()
    secrets: dict[str, set[str]] = {"solution": set(), "hidden test": set(), "model answer": set()}
    for nb in sources.values():
        for k, v in nbs.secret_lines(nb).items():
            secrets[k] |= v
    leak_dirs = [generated] + (
        [course.release / assignment] if (course.release / assignment).is_dir() else []
    )
    problems = []
    for d in leak_dirs:
        problems += [f"{d.parent.name}/{d.name}: {p}" for p in _scan_for_secrets(d, secrets)]
    add("no-leak (no solution code, hidden test or model answer in the release)", problems, start)

    # submissions -------------------------------------------------------------------------------
    start = time.monotonic()
    mistakes_file = course.mistakes_dir / f"{assignment}.toml"
    mistakes = nbs.load_mistakes(mistakes_file) if mistakes_file.exists() else []
    setup_problems = []
    if not mistakes:
        setup_problems.append(
            f"no wrong submissions described in {mistakes_file.relative_to(course.root)}"
        )
    released = {p.stem: nbs.read(p) for p in sorted(generated.glob("*.ipynb"))}
    subs: dict[str, dict[str, object]] = {
        "solution": dict(sources),
        "release": dict(released),
    }
    for m in mistakes:
        sid = f"mistake-{m.name}"
        if not STUDENT_ID.match(sid) or sid in subs:
            setup_problems.append(
                f"mistake name {m.name!r} is not usable (letters, digits, - _ .; unique)"
            )
            continue
        target = m.notebook or next(iter(sources))
        books = {}
        try:
            for name in sources:
                filled = nbs.filled_submission(released[name], sources[name])
                books[name] = nbs.apply_mistake(filled, m) if name == target else filled
        except (nbs.MistakeError, KeyError) as err:
            setup_problems.append(str(err))
            continue
        subs[sid] = books
    course_dir = template
    for sid, books in subs.items():
        for name, nb in books.items():
            nbs.write(nb, course_dir / "submitted" / sid / assignment / f"{name}.ipynb")
    run = glue.run_isolated(
        course_dir, assignment, time_limit=max(600.0, 120.0 * len(subs)), make_feedback=False
    )
    (workdir / "grading.log").write_text(run.log, encoding="utf-8")
    scores = glue.read_scores(course_dir / "gradebook.db", assignment, list(subs))
    auto_max = {}
    for nb in released.values():
        for c in nbs.graded_cells(nb):
            meta = nbs.nbgrader_meta(c)
            if meta.get("grade") and c.cell_type == "code":
                auto_max[meta["grade_id"]] = float(meta["points"])
    total_auto = sum(auto_max.values())
    grading_failed = []
    if run.timed_out:
        grading_failed.append(f"grading did not finish within the time limit ({run.seconds:.0f} s)")

    def auto_cells(sid):
        return {c.grade_id: c for c in scores.get(sid, []) if c.kind == "auto"}

    def autograded_ok(sid):
        return sid in scores and (course_dir / "autograded" / sid / assignment).is_dir()

    def lost_points(sid):
        return sorted(g for g, c in auto_cells(sid).items() if c.score < c.max_score)

    def describe_failures(sid, limit=3):
        """The error messages of the failed test cells of an autograded submission."""
        out = []
        for path in sorted((course_dir / "autograded" / sid / assignment).glob("*.ipynb")):
            for cell in nbs.graded_cells(nbs.read(path)):
                for o in cell.get("outputs", []):
                    if o.get("output_type") == "error":
                        out.append(
                            f"{nbs.nbgrader_meta(cell)['grade_id']}: {o.get('ename')}: "
                            f"{str(o.get('evalue'))[:300]}"
                        )
        return out[:limit]

    # solution: full marks
    problems = list(grading_failed)
    if not autograded_ok("solution"):
        problems.append(
            "the solution notebook could not be graded: "
            + (glue_error(run.log) or "see grading.log")
        )
    else:
        got = sum(c.score for c in auto_cells("solution").values())
        if abs(got - total_auto) > 1e-9:
            problems.append(
                f"the solution scores {got:g} of {total_auto:g} automatic points; failing: "
                f"{', '.join(lost_points('solution'))}"
            )
            problems += describe_failures("solution")
        problems += _test_cells_show_values(course_dir / "autograded" / "solution" / assignment)
    add("solution (scores full automatic points)", problems, start)

    # release: zero without failing
    start = time.monotonic()
    problems = list(grading_failed)
    if not autograded_ok("release"):
        problems.append(
            "the grader failed on the unchanged release: "
            + (glue_error(run.log) or "see grading.log")
        )
    else:
        got = sum(c.score for c in auto_cells("release").values())
        if got != 0:
            passing = sorted(g for g, c in auto_cells("release").items() if c.score > 0)
            problems.append(
                f"the unchanged release scores {got:g} points (tests that pass without any work: "
                f"{', '.join(passing)})"
            )
    add("release-zero (the unchanged exercise scores 0)", problems, start)

    # mistakes: strictly between, losing exactly the named tests
    start = time.monotonic()
    problems = list(setup_problems) + list(grading_failed)
    for m in mistakes:
        sid = f"mistake-{m.name}"
        if sid not in subs:
            continue
        if not autograded_ok(sid):
            problems.append(f"{m.name}: could not be graded")
            continue
        cells = auto_cells(sid)
        got = sum(c.score for c in cells.values())
        lost = set(lost_points(sid))
        want = set(m.lose)
        unknown = sorted(want - set(auto_max))
        if unknown:
            problems.append(f"{m.name}: names test cells that do not exist: {', '.join(unknown)}")
        if not 0 < got < total_auto:
            problems.append(
                f"{m.name}: scores {got:g} of {total_auto:g}; a wrong submission must score "
                f"strictly between 0 and full"
            )
        if lost != want:
            extra, missed = sorted(lost - want), sorted(want - lost)
            text = f"{m.name}: loses points on {', '.join(sorted(lost)) or 'no test'}"
            if missed:
                text += (
                    f"; expected to lose them on {', '.join(missed)} too "
                    "(the test does not catch the mistake)"
                )
            if extra:
                text += f"; did not expect {', '.join(extra)}"
            problems.append(text)
            problems += [f"{m.name}: {d}" for d in describe_failures(sid)]
    add(
        f"mistakes ({len(mistakes)} wrong submissions lose points on the tests aimed at them)",
        problems,
        start,
    )

    # feedback: no hidden tests, error images from the regrade
    from .feedback import publish_feedback

    start = time.monotonic()
    problems = []
    fb_secrets = {"hidden test": secrets["hidden test"]}
    with_images = {f"mistake-{m.name}": m for m in mistakes if m.error_image}
    for sid in subs:
        if sid == "solution" or not autograded_ok(sid):
            continue  # the solution notebook itself holds the hidden tests; it is no student's
        combined = None
        try:
            if sid in with_images:
                combined = _regrade_for_feedback(
                    course, assignment, course_dir, sid, scores.get(sid, [])
                )
            notes = publish_feedback(course_dir, assignment, sid, sorted(secrets["hidden test"]))
        except Exception as err:  # a proof that cannot run is a failed proof, with the reason
            problems.append(f"{sid}: feedback could not be made ({type(err).__name__}: {err})")
            continue
        problems += [f"{sid}: {n}" for n in notes]
        fb = course_dir / "feedback" / sid / assignment
        if not any(fb.glob("*.html")):
            problems.append(f"no feedback page for {sid}")
            continue
        problems += [f"{sid}: {p}" for p in _scan_for_secrets(fb, fb_secrets)]
        if combined is not None:
            m = with_images[sid]
            problems += [
                f"{m.name}: {p}" for p in _missing_error_images(combined, fb, m.error_image)
            ]
    add("feedback (no hidden test code in what students receive)", problems, start)

    for r in results:
        r.details = r.details[:20]
    results.append(
        CheckResult(
            assignment,
            f"timing: {len(subs)} submissions graded in {run.seconds:.1f} s",
            True,
            [],
            time.monotonic() - t0,
        )
    )
    return results


def glue_error(log: str) -> str:
    """nbgrader's first error lines, or the end of the child's output when it logged none."""
    lines = [ln.split("]", 1)[-1].strip() for ln in log.splitlines() if "[ERROR" in ln]
    if lines:
        return "; ".join(lines[:3])
    tail = [ln.strip() for ln in log.splitlines() if ln.strip()][-4:]
    return " | ".join(tail)


def _check_in(job: tuple[Course, str, Path]) -> tuple[str, list[CheckResult]]:
    """One assignment's proofs in its own folder; a proof that cannot run is a failed proof."""
    course, assignment, workdir = job
    workdir.mkdir()
    try:
        return assignment, check_assignment(course, assignment, workdir)
    except Exception as err:
        why = [f"{type(err).__name__}: {err}"]
        return assignment, [CheckResult(assignment, "check could not run", False, why)]


def run_checks(
    course: Course,
    assignments: list[str] | None = None,
    *,
    workers: int = 2,
    keep_work: bool = False,
    log=print,
) -> list[CheckResult]:
    """Run :func:`check_assignment` for each assignment, ``workers`` at a time.

    The assignments are checked in separate processes, not threads: CPython 3.11's ``ast``
    module keeps one recursion counter per interpreter, and two threads parsing at once can
    make ``ast.parse`` fail with a spurious "AST constructor recursion depth mismatch".
    """
    from .grade import run_jobs

    names = assignments or course.assignments()
    for a in names:
        course.require(a)
    root = Path(tempfile.mkdtemp(prefix="ddg-check-"))
    try:
        jobs = [(course, a, root / a) for a in names]
        done = {}
        for assignment, res in run_jobs(jobs, _check_in, n_workers=workers):
            for r in res:
                log(str(r))
            done[assignment] = res
        return [r for a in names for r in done[a]]
    finally:
        if keep_work:
            log(f"work folders kept in {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)
