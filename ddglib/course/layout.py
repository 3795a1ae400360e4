"""Where the course's files are: the repository root, its solutions and exercises, the mistakes.

The course root is the folder holding ``nbgrader_config.py``; the names of the source folder
(``solutions``) and the release folder (``exercises``) are read from that file, so nbgrader and
``ddg-course`` always agree.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from .nbgrader_glue import CONFIG_NAME, load_config_values

__all__ = ["Course", "CourseError", "find_course_root", "STUDENT_ID"]

#: What a student id (a submission folder's name) may look like: nbgrader keeps it in paths.
STUDENT_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.@+-]{0,99}$")


class CourseError(Exception):
    """The instructor's mistake (unknown assignment, missing folder): ddg-course exits non-zero."""


def find_course_root(start: Path | None = None) -> Path:
    """The nearest folder at or above ``start`` (default: the working directory) with the config.

    Falls back to the folder above the installed ``ddglib`` package (an editable install of the
    kit's repository).
    """
    here = Path(start or Path.cwd()).resolve()
    for folder in (here, *here.parents):
        if (folder / CONFIG_NAME).is_file() and (folder / "ddglib").is_dir():
            return folder
    for folder in (here, *here.parents):
        if (folder / CONFIG_NAME).is_file():
            return folder
    package_parent = Path(__file__).resolve().parents[2]
    if (package_parent / CONFIG_NAME).is_file():
        return package_parent
    raise CourseError(
        f"no {CONFIG_NAME} found in {here} or above it; run ddg-course inside the course "
        f"repository or pass --course PATH"
    )


@dataclass(frozen=True)
class Course:
    """The course repository: ``nbgrader_config.py``, ``solutions/`` and ``exercises/``."""

    root: Path

    @classmethod
    def locate(cls, path: str | Path | None = None) -> Course:
        root = Path(path).resolve() if path else find_course_root()
        if not (root / CONFIG_NAME).is_file():
            raise CourseError(f"{root} is not a course folder: it has no {CONFIG_NAME}")
        return cls(root)

    @property
    def config_file(self) -> Path:
        return self.root / CONFIG_NAME

    @cached_property
    def settings(self) -> dict:
        return load_config_values(self.config_file)

    @property
    def source(self) -> Path:
        return self.root / self.settings["source_directory"]

    @property
    def release(self) -> Path:
        return self.root / self.settings["release_directory"]

    @property
    def mistakes_dir(self) -> Path:
        """Where the typical wrong submissions of each assignment are described (one TOML each)."""
        return self.root / "tests" / "submissions"

    def assignments(self) -> list[str]:
        if not self.source.is_dir():
            return []
        return sorted(
            p.name for p in self.source.iterdir() if p.is_dir() and any(p.glob("*.ipynb"))
        )

    def require(self, assignment: str) -> str:
        """Return ``assignment`` if it exists in the source folder; otherwise say which ones do."""
        names = self.assignments()
        if assignment not in names:
            hint = ", ".join(names) if names else "none"
            raise CourseError(f"unknown assignment {assignment!r}; the course has: {hint}")
        return assignment

    def source_notebooks(self, assignment: str) -> list[Path]:
        return sorted((self.source / assignment).glob("*.ipynb"))

    def notebook_names(self, assignment: str) -> list[str]:
        return [p.stem for p in self.source_notebooks(assignment)]
