"""``ddg-course release``: regenerate the student versions (``exercises/``) from ``solutions/``.

nbgrader's ``generate_assignment`` runs in a temporary course folder (so no gradebook lands in
the repository) and its release folder is copied over ``exercises/<assignment>``. The same
temporary course, with its fresh gradebook, is the *template* every student is graded from.
"""

from __future__ import annotations

import filecmp
import shutil
import tempfile
from pathlib import Path

from . import nbgrader_glue as glue
from .layout import Course, CourseError

__all__ = ["prepare_template", "release", "release_differences"]


def prepare_template(
    course: Course, assignment: str, dest: Path, *, timeout: int | None = None
) -> Path:
    """Make ``dest`` a course folder: the assignment's source, generated release and gradebook."""
    course.require(assignment)
    dest = Path(dest)
    glue.make_course(
        dest, course.config_file, assignment, course.source / assignment, timeout=timeout
    )
    logfile = dest / "generate.log"
    if not glue.generate(dest, assignment, logfile=logfile):
        tail = (
            logfile.read_text(encoding="utf-8", errors="replace")[-3000:]
            if logfile.exists()
            else ""
        )
        raise CourseError(f"nbgrader generate_assignment failed for {assignment}:\n{tail}")
    return dest


def release(course: Course, assignments: list[str] | None = None, log=print) -> list[str]:
    """Regenerate ``exercises/<assignment>`` for the given (default: all) assignments."""
    names = assignments or course.assignments()
    if not names:
        raise CourseError(f"no assignments found in {course.source}")
    for a in names:
        course.require(a)
    done = []
    with tempfile.TemporaryDirectory(prefix="ddg-release-") as tmp:
        for a in names:
            template = prepare_template(course, a, Path(tmp) / a)
            target = course.release / a
            if target.exists():
                shutil.rmtree(target)
            shutil.copytree(template / "release" / a, target)
            log(f"released {a}: {', '.join(p.name for p in sorted(target.iterdir()))}")
            done.append(a)
    return done


def _files(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()}


def release_differences(generated: Path, committed: Path) -> list[str]:
    """How the committed release folder differs from a freshly generated one (empty: no drift)."""
    if not committed.is_dir():
        return [f"{committed.name}/ is missing from the release folder; run `ddg-course release`"]
    gen, com = _files(generated), _files(committed)
    out = [f"{name} is generated but not committed" for name in sorted(gen - com)]
    out += [
        f"{name} is committed but not generated from the solutions" for name in sorted(com - gen)
    ]
    for name in sorted(gen & com):
        if not filecmp.cmp(generated / name, committed / name, shallow=False):
            out.append(f"{name} differs from what `ddg-course release` generates")
    return out
