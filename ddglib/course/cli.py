"""``ddg-course``: the instructor's command, a thin layer over nbgrader.

    ddg-course release [ASSIGNMENT ...]                 regenerate exercises/ from solutions/
    ddg-course grade ASSIGNMENT SUBMISSIONS --out OUT   grade a class (folder or zip)
    ddg-course check [ASSIGNMENT ...]                   the proofs (run by the test command)
    ddg-course validate NOTEBOOK ...                    run a notebook's tests; exit 1 if any fails

Exit status: 0 when the command did its job (a class with failing students included), 1 when
``check`` or ``validate`` found a failure, 2 for the instructor's mistakes (unknown assignment,
missing folder).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .layout import Course, CourseError

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="ddg-course", description="Course kit commands (over nbgrader)."
    )
    p.add_argument(
        "--course",
        metavar="PATH",
        help="the course folder (default: the one holding "
        "nbgrader_config.py at or above the working directory)",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    r = sub.add_parser("release", help="regenerate exercises/ from solutions/")
    r.add_argument("assignments", nargs="*", metavar="ASSIGNMENT", help="default: every assignment")

    g = sub.add_parser("grade", help="autograde a class and write grades.csv and feedback")
    g.add_argument("assignment", metavar="ASSIGNMENT")
    g.add_argument(
        "submissions",
        metavar="SUBMISSIONS",
        help="folder with one subfolder per student (<student_id>/<notebook>.ipynb), or its zip",
    )
    g.add_argument(
        "--out",
        required=True,
        metavar="OUT",
        help="output folder (created; student data lives here)",
    )
    g.add_argument(
        "--timeout",
        type=int,
        metavar="SECONDS",
        help="cell timeout while grading (default: nbgrader_config.py, 30 s)",
    )
    g.add_argument(
        "--student-timeout",
        type=float,
        metavar="SECONDS",
        help="wall-clock limit for one student (default: from the cell timeout and cell count)",
    )
    g.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="N",
        help="students graded at once (default: one per CPU core)",
    )
    g.add_argument(
        "--keep-work", action="store_true", help="keep each student's temporary course folder"
    )
    g.add_argument(
        "--force",
        action="store_true",
        help="grade every student again, even those already graded with the same files",
    )
    g.add_argument(
        "--no-sandbox",
        action="store_true",
        help="run student code without bubblewrap (resource limits still apply)",
    )
    g.add_argument(
        "--no-regrade",
        action="store_true",
        help="skip the integrity regrade (nbgrader's in-notebook scores only; gameable)",
    )
    g.add_argument(
        "--memory-limit",
        type=int,
        default=None,
        metavar="MB",
        help="memory limit of each process running student code (default 2048)",
    )
    g.add_argument(
        "--no-progress", action="store_true", help="print one line per student instead of a bar"
    )

    c = sub.add_parser(
        "check", help="prove that release, grading and feedback work (used by the tests)"
    )
    c.add_argument("assignments", nargs="*", metavar="ASSIGNMENT", help="default: every assignment")
    c.add_argument(
        "--jobs", type=int, default=2, metavar="N", help="assignments checked at once (default 2)"
    )
    c.add_argument("--keep-work", action="store_true", help="keep the temporary course folders")

    v = sub.add_parser("validate", help="run a notebook's tests like nbgrader's Validate button")
    v.add_argument("notebooks", nargs="+", metavar="NOTEBOOK")
    v.add_argument("--timeout", type=int, metavar="SECONDS", help="cell timeout")
    return p


def _release(course: Course, args) -> int:
    from .release import release

    release(course, args.assignments or None)
    return EXIT_OK


def _grade(course: Course, args) -> int:
    from .grade import grade_class
    from .sandbox import Limits

    limits = Limits()
    if args.memory_limit is not None:
        limits = Limits(**{**limits.to_dict(), "memory_bytes": int(args.memory_limit) * 1024**2})
    results = grade_class(
        course,
        args.assignment,
        Path(args.submissions),
        Path(args.out),
        cell_timeout=args.timeout,
        student_time_limit=args.student_timeout,
        workers=None if args.jobs is None else max(1, args.jobs),
        keep_work=args.keep_work,
        progress=False if args.no_progress else None,
        sandbox=False if args.no_sandbox else None,
        regrade=not args.no_regrade,
        limits=limits,
        force=args.force,
    )
    width = max([len(r.student_id) for r in results] + [7])
    print(f"\n{'student':<{width}}  {'score':>13}  status")
    for r in results:
        print(
            f"{r.student_id:<{width}}  {r.score:>6g} / {r.max_score:<4g}  {r.status}"
            + (f"  ({r.message})" if r.message else "")
            + (f"  FLAGGED: {r.flag}" if r.flag else "")
            + ("  [kept from the last run]" if r.reused else "")
        )
    counts = {}
    for r in results:
        counts[r.status] = counts.get(r.status, 0) + 1
    summary = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
    flagged = sum(1 for r in results if r.flag)
    if flagged:
        summary += f"; {flagged} flagged by the integrity regrade (see the flag column)"
    print(
        f"\n{len(results)} submissions: {summary}. Grades: {Path(args.out) / 'grades.csv'}; "
        f"feedback for the students: {Path(args.out) / 'feedback'}/<student_id>/"
    )
    if any(r.needs_manual_grading for r in results):
        print(
            "Written answers await manual grading: open the output folder in JupyterLab and use "
            "nbgrader's Formgrader, then run `ddg-course grade` again or `nbgrader export` there."
        )
    return EXIT_OK


def _check(course: Course, args) -> int:
    from .check import run_checks

    results = run_checks(
        course, args.assignments or None, workers=max(1, args.jobs), keep_work=args.keep_work
    )
    failed = [r for r in results if not r.ok]
    passed = len(results) - len(failed)
    print()
    if failed:
        print("FAILED:")
        for r in failed:
            print(str(r))
    print(f"{passed} passed, {len(failed)} failed")
    return EXIT_FAILED if failed else EXIT_OK


def _validate(course, args) -> int:
    import textwrap

    from .nbgrader_glue import validate_notebook

    bad = 0
    for nb in args.notebooks:
        path = Path(nb)
        if not path.is_file():
            raise CourseError(f"notebook {path} does not exist")
        print(f"{path}: running every cell ...", flush=True)
        try:
            problems = validate_notebook(path, timeout=args.timeout)
        except RuntimeError as err:
            print(f"{path}: {err}")
            bad += 1
            continue
        if not problems:
            print(f"{path}: every test passes and every written answer has an answer")
            continue
        bad += 1
        tests = sum(p.kind == "test failed" for p in problems)
        answers = sum(p.kind == "no answer yet" for p in problems)
        summary = [f"{tests} test cell(s) fail"] if tests else []
        summary += [f"{answers} written answer(s) not answered yet"] if answers else []
        print(f"{path}: not ready to hand in: {', '.join(summary) or 'see below'}")
        for p in problems:
            detail = [] if p.points is None else [f"{p.points:g} point{'s' * (p.points != 1)}"]
            detail += ["graded by hand"] if p.kind == "no answer yet" else []
            print(f"  {p.kind}: {p.cell}" + (f" ({', '.join(detail)})" if detail else ""))
            for line in p.message.split("\n") if p.message else []:
                for chunk in textwrap.wrap(line, width=96) or [""]:
                    print(f"      {chunk}")
    return EXIT_FAILED if bad else EXIT_OK


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        course = Course.locate(args.course) if args.command != "validate" else None
        handler = {"release": _release, "grade": _grade, "check": _check, "validate": _validate}[
            args.command
        ]
        return handler(course, args)
    except CourseError as err:
        print(f"ddg-course {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"ddg-course {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
