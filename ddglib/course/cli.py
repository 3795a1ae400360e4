"""``ddg-course``: the instructor's command, a thin layer over nbgrader.

    ddg-course release [ASSIGNMENT ...]                  regenerate exercises/ from solutions/
    ddg-course grade ASSIGNMENT SUBMISSIONS --out OUT    grade a class (folder, zip, LMS download)
    ddg-course feedback ASSIGNMENT --out OUT             feedback again, after grading by hand
    ddg-course export --out OUT                          final grades, Canvas and Moodle imports
    ddg-course check [ASSIGNMENT ...]                    the proofs (run by the test command)
    ddg-course validate NOTEBOOK ...                     run a notebook's tests; exit 1 if any fails

Exit status: 0 when the command did its job (a class with failing students included), 1 when
``check`` or ``validate`` found a failure, 2 for the instructor's mistakes (unknown assignment,
missing folder, an unreadable roster, an output folder in use by another command).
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
        help="the submissions, a folder or a zip: one folder or zip per student, nbgrader's "
        "exchange inbound/ or submitted/ folder, or a Moodle or Canvas bulk download",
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
    g.add_argument(
        "--roster",
        metavar="CSV",
        help="the class list (student_id, name, email, lms_id, aliases): maps folder and file "
        "names to ids and lists who handed in nothing; kept in OUT for later runs",
    )
    g.add_argument(
        "--student",
        nargs="+",
        metavar="ID",
        help="grade only these students again (a regrade request); everyone else is kept",
    )
    g.add_argument(
        "--due",
        metavar="DATETIME",
        help="the assignment's due date, e.g. '2026-12-17 23:59' (local time) or with a zone "
        "('2026-12-17 22:59 UTC'); stored as nbgrader's due date",
    )
    g.add_argument(
        "--late-policy",
        metavar="POLICY",
        help="none (default), or points off per started hour or day late: '10%%/day', "
        "'2%%/hour, cap 30%%' (of the maximum points); kept in OUT/term.json",
    )
    g.add_argument(
        "--extensions",
        metavar="CSV",
        help="extensions: student_id,assignment,extension (48h, 2d, or a new due date)",
    )
    g.add_argument(
        "--wait",
        action="store_true",
        help="wait for another ddg-course command using OUT to finish instead of refusing",
    )

    f = sub.add_parser(
        "feedback",
        help="make the feedback pages again after manual grading (scores and comments shown)",
    )
    f.add_argument("assignment", metavar="ASSIGNMENT")
    f.add_argument("--out", required=True, metavar="OUT", help="the output folder of `grade`")
    f.add_argument("--student", nargs="+", metavar="ID", help="only these students")
    f.add_argument("--wait", action="store_true", help="wait for another command using OUT")

    e = sub.add_parser(
        "export", help="the final grades of every assignment, and Canvas and Moodle import files"
    )
    e.add_argument("--out", required=True, metavar="OUT", help="the output folder of `grade`")
    e.add_argument(
        "--to",
        metavar="DIR",
        help="where to write the files (default OUT/export)",
    )
    e.add_argument("--roster", metavar="CSV", help="the class list (default: the one saved in OUT)")
    e.add_argument(
        "--assignment", nargs="+", metavar="ASSIGNMENT", help="only these (default: all graded)"
    )
    e.add_argument("--wait", action="store_true", help="wait for another command using OUT")
    e.add_argument(
        "--lms-name",
        nargs="+",
        default=[],
        metavar="ASSIGNMENT=COLUMN",
        help="the LMS's column for an assignment, e.g. '03_discrete_curves=Exercise 3 (12345)'",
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


def _count(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _grade(course: Course, args) -> int:
    from .planning import run_grading
    from .sandbox import Limits

    limits = Limits()
    if args.memory_limit is not None:
        limits = Limits(**{**limits.to_dict(), "memory_bytes": int(args.memory_limit) * 1024**2})
    out = Path(args.out)
    run = run_grading(
        course,
        args.assignment,
        Path(args.submissions),
        out,
        cell_timeout=args.timeout,
        student_time_limit=args.student_timeout,
        workers=None if args.jobs is None else max(1, args.jobs),
        keep_work=args.keep_work,
        progress=False if args.no_progress else None,
        sandbox=False if args.no_sandbox else None,
        regrade=not args.no_regrade,
        limits=limits,
        force=args.force,
        roster=args.roster,
        students=args.student,
        due=args.due,
        late_policy=args.late_policy,
        extensions=args.extensions,
        wait=args.wait,
    )
    _print_grades(run, out, args.assignment)
    return EXIT_OK


def _print_grades(run, out: Path, assignment: str) -> None:
    rows = [c.row for c in run.rows.values()]
    graded_now = set(run.graded) | set(run.plan.decided)
    width = max([len(r["student_id"]) for r in rows] + [7])
    print(f"\n{'student':<{width}}  {'score':>13}  status")
    for r in rows:
        late = ""
        if r["hours_late"] and float(r["hours_late"]) > 0:
            late = f"  late {r['hours_late']} h" + (
                f", -{r['late_penalty']}" if float(r["late_penalty"] or 0) else ""
            )
        print(
            f"{r['student_id']:<{width}}  {float(r['score']):>6g} / {float(r['max_score']):<4g}  "
            f"{r['status']}"
            + (f"  ({r['message']})" if r["message"] else "")
            + late
            + (f"  FLAGGED: {r['flag']}" if r["flag"] else "")
            + ("" if r["student_id"] in graded_now else "  [kept from the last run]")
        )
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["status"] or "unknown"] = counts.get(r["status"] or "unknown", 0) + 1
    summary = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
    flagged = sum(1 for r in rows if r["flag"])
    if flagged:
        summary += f"; {_count(flagged, 'student')} flagged (see the flag column)"
    if run.graded:
        summary += f"; {len(run.graded)} graded in this run"
    unmatched = run.unmatched
    print(
        f"\n{_count(len(rows), 'student')}: {summary or 'none'}. Grades: {out / 'grades.csv'}; "
        f"feedback for the students: {out / 'feedback'}/<student_id>/"
    )
    if unmatched:
        print(
            f"\n{len(unmatched)} {'entry' if len(unmatched) == 1 else 'entries'} of the "
            f"submissions not graded as anyone's work (also in {out / 'unmatched.csv'}):"
        )
        for u in unmatched:
            print(f"  {u.entry}: {u.reason}")
    waiting = [r["student_id"] for r in rows if r["needs_manual_grading"] == "yes"]
    if waiting:
        print(
            f"\nWritten answers of {_count(len(waiting), 'student')} await manual grading: "
            f"open the output folder in JupyterLab (cd {out} && jupyter lab), grade them in "
            "nbgrader's Formgrader (Manual Grading), then make the feedback again with\n"
            f"  ddg-course feedback {assignment} --out {out}"
        )


def _feedback(course: Course, args) -> int:
    from .handback import regenerate_feedback

    out = Path(args.out)
    done = regenerate_feedback(course, args.assignment, out, students=args.student, wait=args.wait)
    waiting = sorted(
        sid for sid, c in done["rows"].items() if c.row["needs_manual_grading"] == "yes"
    )
    print(
        f"feedback made again for {_count(len(done['published']), 'student')} in "
        f"{out / 'feedback'}/<student_id>/{args.assignment}/; grades.csv updated"
    )
    if waiting:
        print(
            f"{_count(len(waiting), 'student')} still with answers to grade by hand: "
            + ", ".join(waiting)
        )
    return EXIT_OK


def _export(course, args) -> int:
    from .export import export_grades
    from .planning import load_roster

    out = Path(args.out)
    names = {}
    for item in args.lms_name:
        a, sep, column = item.partition("=")
        if not sep or not column:
            raise CourseError(f"--lms-name {item!r}: expected ASSIGNMENT=COLUMN")
        names[a] = column
    done = export_grades(
        out,
        Path(args.to) if args.to else None,
        roster=load_roster(args.roster, out),
        assignments=args.assignment,
        lms_names=names,
        wait=args.wait,
    )
    n = len(done["table"])
    print(
        f"final grades of {_count(n, 'student')} over "
        f"{_count(len(done['assignments']), 'assignment')}:"
    )
    for path in done["files"].values():
        print(f"  {path}")
    if done["open"]:
        print(f"not finished ({len(done['open'])}): " + "; ".join(done["open"][:10]))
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
        needs_course = args.command not in ("validate", "export")
        course = Course.locate(args.course) if needs_course else None
        handler = {
            "release": _release,
            "grade": _grade,
            "feedback": _feedback,
            "export": _export,
            "check": _check,
            "validate": _validate,
        }[args.command]
        return handler(course, args)
    except CourseError as err:
        print(f"ddg-course {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"ddg-course {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
