"""How fast ``ddg-course grade`` grades a class: submissions per minute.

Generates N submissions of one assignment (default 100 of exercise 3): the model solution as a
student would hand it in, and the typical wrong submissions of ``tests/submissions/`` in turn
(about a third of the class), then grades them with the command line exactly as an instructor
would (sandboxed kernels, the integrity regrade, all cores) and prints the figures::

    python benchmarks/grading_throughput.py                 # 100 submissions of exercise 3
    python benchmarks/grading_throughput.py -n 20 --jobs 2 --assignment 02_parametric_surfaces

It checks what it measured: every submission has a row of grades.csv, the correct ones score
full automatic points and none of them is flagged (a typical mistake may be: the regrade is
stricter than the notebook with code that delegates to ddglib). Then it runs the same command
once more, without ``--force``: with nothing new to grade that run only reads the state and the
gradebook and rewrites the tables, and its time is the fixed cost of a command. Nothing is
written into the repository (a temporary folder, or ``--out``).
"""

from __future__ import annotations

import argparse
import csv
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def make_class(assignment: str, n: int, folder: Path) -> dict[str, str]:
    """Write ``n`` student folders into ``folder``; return student id -> what it is."""
    from ddglib.course import notebooks as nbs
    from ddglib.course.layout import Course

    course = Course(ROOT)
    sources = {p.stem: nbs.read(p) for p in course.source_notebooks(assignment)}
    released = {k: nbs.read(course.release / assignment / f"{k}.ipynb") for k in sources}
    filled = {k: nbs.filled_submission(released[k], sources[k]) for k in sources}
    mistakes = nbs.load_mistakes(course.mistakes_dir / f"{assignment}.toml")
    kinds = {}
    for i in range(n):
        sid = f"student{i:03d}"
        books, kind = filled, "correct"
        if mistakes and i % 3 == 2:
            m = mistakes[(i // 3) % len(mistakes)]
            target = m.notebook or next(iter(sources))
            books = {k: nbs.apply_mistake(nb, m) if k == target else nb for k, nb in filled.items()}
            kind = m.name
        for k, nb in books.items():
            nbs.write(nb, folder / sid / f"{k}.ipynb")
        kinds[sid] = kind
    return kinds


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-n", type=int, default=100, help="submissions (default 100)")
    p.add_argument("--assignment", default="03_discrete_curves")
    p.add_argument("--jobs", type=int, default=None, help="default: one per CPU core")
    p.add_argument("--out", help="output folder (default: a temporary one)")
    p.add_argument("--no-regrade", action="store_true", help="nbgrader only (for comparison)")
    args = p.parse_args(argv)

    with tempfile.TemporaryDirectory(prefix="ddg-bench-") as tmp:
        subs = Path(tmp) / "submissions"
        out = Path(args.out) if args.out else Path(tmp) / "out"
        t0 = time.perf_counter()
        kinds = make_class(args.assignment, args.n, subs)
        made = time.perf_counter() - t0
        cmd = [sys.executable, "-m", "ddglib.course.cli", "--course", str(ROOT), "grade"]
        cmd += [args.assignment, str(subs), "--out", str(out), "--no-progress"]
        if args.jobs:
            cmd += ["--jobs", str(args.jobs)]
        if args.no_regrade:
            cmd.append("--no-regrade")
        again = list(cmd)
        cmd.append("--force")
        cpu0 = _children_cpu()
        t1 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        seconds = time.perf_counter() - t1
        cpu = _children_cpu() - cpu0
        if proc.returncode != 0:
            print(proc.stdout[-4000:], proc.stderr[-4000:], sep="\n")
            return 1
        t2 = time.perf_counter()
        second = subprocess.run(again, capture_output=True, text=True)
        nothing_new = time.perf_counter() - t2
        kept = f"{len(kinds)} student(s) already graded" in second.stdout + second.stderr
        with (out / "grades.csv").open(newline="") as fh:
            rows = {r["student_id"]: r for r in csv.DictReader(fh)}
        auto_max = max(float(r["auto_max_score"]) for r in rows.values())
        missing = sorted(set(kinds) - set(rows))
        wrong = [
            s
            for s, k in kinds.items()
            if k == "correct" and s in rows and float(rows[s]["auto_score"]) != auto_max
        ]
        flagged = [s for s, r in rows.items() if r.get("flag")]
        # the regrade is stricter than the notebook with delegating code (docs/trusted-grading.md),
        # so typical mistakes may be flagged; a correct submission never should be
        flagged_correct = [s for s in flagged if kinds.get(s) == "correct"]
        flagged_kinds = sorted({kinds.get(s, "?") for s in flagged})
        sandboxed = "NOT sandboxed" not in proc.stdout + proc.stderr
        per_min = 60.0 * len(rows) / seconds
        print(f"assignment            {args.assignment}")
        print(
            f"submissions           {args.n} ({sum(k == 'correct' for k in kinds.values())} "
            f"correct, the others typical mistakes); generated in {made:.1f} s"
        )
        print(f"cores                 {os.cpu_count()} (jobs: {args.jobs or 'one per core'})")
        print(f"sandboxed             {'yes (bubblewrap)' if sandboxed else 'no'}")
        print(f"integrity regrade     {'off' if args.no_regrade else 'on'}")
        print(f"wall-clock time       {seconds:.1f} s ({seconds / args.n:.2f} s per submission)")
        print(f"CPU time (children)   {cpu:.1f} s (processes reaped by the grader)")
        print(f"throughput            {per_min:.1f} submissions per minute")
        print(f"100 submissions in    {100 * seconds / args.n / 60:.1f} min (target: under 5)")
        print(
            f"nothing new to grade  {nothing_new:.1f} s (the same command again; "
            f"{'every student kept' if kept else 'NOT every student kept'})"
        )
        statuses: dict[str, int] = {}
        for r in rows.values():
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
        print(f"statuses              {statuses}")
        print(f"flagged               {len(flagged)} ({', '.join(flagged_kinds) or 'none'})")
        ok = not missing and not wrong and not flagged_correct and kept and second.returncode == 0
        problems = (
            f"missing {missing[:5]}, not full {wrong[:5]}, "
            f"correct but flagged {flagged_correct[:5]}"
        )
        print(
            "checks                "
            + ("every submission graded, correct ones full and not flagged" if ok else problems)
        )
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
