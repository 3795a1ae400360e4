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

__all__ = ["Course", "CourseError", "find_course_root", "STUDENT_ID", "id_problem"]

#: What a student id may look like (nbgrader keeps it in paths). Anchored with ``\A`` and ``\Z``
#: so that ``match`` tests the whole string: ``$`` would also match before a trailing newline.
STUDENT_ID = re.compile(r"\A[A-Za-z0-9][A-Za-z0-9_.@+-]{0,99}\Z")

_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f]")


def id_problem(name: str) -> str:
    """Why ``name`` cannot be a student id, or ``""`` when it can."""
    if _CONTROL.search(name):
        return f"{name!r} contains a control character"
    if not STUDENT_ID.fullmatch(name):
        return (
            f"{name!r} is not a usable student id (1 to 100 letters, digits and . _ @ + -, "
            "starting with a letter or digit)"
        )
    return ""


class CourseError(Exception):
    """The instructor's mistake (unknown assignment, missing folder): ddg-course exits non-zero."""


_WANTED = {
    ("CourseDirectory", "source_directory"): "source_directory",
    ("CourseDirectory", "release_directory"): "release_directory",
    ("CourseDirectory", "course_id"): "course_id",
    ("Execute", "timeout"): "timeout",
    ("ExecutePreprocessor", "timeout"): "timeout",
}


def _literal_settings(config_file: Path) -> dict | None:
    """The settings :func:`load_config_values` returns, when the file states them as literals.

    None when the file could set them in a way only running it shows (a computed value, a sub-
    config, an assignment to ``c.CourseDirectory`` as a whole).
    """
    import ast

    from .pysource import parse_python

    try:
        tree = parse_python(Path(config_file).read_text(encoding="utf-8"))
    except (OSError, SyntaxError, ValueError):
        return None

    def key_of(target) -> tuple:
        parts = []
        while isinstance(target, ast.Attribute):
            parts.append(target.attr)
            target = target.value
        return tuple(reversed(parts)) if isinstance(target, ast.Name) and target.id == "c" else ()

    top = set()
    values: dict = {}
    for node in tree.body:  # in order: the last assignment wins, as when the file runs
        if isinstance(node, ast.Assign):
            for t in node.targets:
                key = key_of(t)
                if len(key) == 1 and key[0] in {k[0] for k in _WANTED}:
                    return None  # a whole section assigned at once
                if key in _WANTED:
                    if not isinstance(node.value, ast.Constant):
                        return None
                    top.add(id(node))
                    name = _WANTED[key]
                    if key[0] == "ExecutePreprocessor" and values.get("_timeout_from") == "E":
                        continue  # load_config_values prefers Execute.timeout
                    values[name] = node.value.value
                    if name == "timeout":
                        values["_timeout_from"] = "E" if key[0] == "Execute" else "P"
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            fn = node.func
            name = fn.attr if isinstance(fn, ast.Attribute) else getattr(fn, "id", "")
            if name in ("load_subconfig", "exec", "eval", "setattr"):
                return None
        if isinstance(node, ast.Assign | ast.AugAssign | ast.AnnAssign) and id(node) not in top:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(key_of(t) in _WANTED for t in targets):
                return None  # set inside a condition or a loop, or computed
    return {
        "source_directory": values.get("source_directory", "source"),
        "release_directory": values.get("release_directory", "release"),
        "course_id": values.get("course_id", ""),
        "timeout": values.get("timeout"),
    }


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
        """Folder names, course id and cell timeout from ``nbgrader_config.py``.

        Read without running the file when it sets them as plain literals (running it imports
        nbconvert and nbgrader, seconds for every command); otherwise by traitlets, as nbgrader
        itself does.
        """
        return _literal_settings(self.config_file) or load_config_values(self.config_file)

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

    def grade_ids(self) -> dict[str, set[str]]:
        """The grade ids of every assignment's graded cells: how a notebook is recognised."""
        import json

        out: dict[str, set[str]] = {}
        for a in self.assignments():
            ids: set[str] = set()
            for path in self.source_notebooks(a):
                ids |= notebook_grade_ids(json.loads(path.read_text(encoding="utf-8")))
            out[a] = ids
        return out


def notebook_grade_ids(nb: dict) -> set[str]:
    """The ``grade_id`` of every cell of a notebook read as plain JSON."""
    ids = set()
    for cell in nb.get("cells", []) if isinstance(nb, dict) else []:
        meta = cell.get("metadata", {}) if isinstance(cell, dict) else {}
        gid = (meta.get("nbgrader") or {}).get("grade_id") if isinstance(meta, dict) else None
        if isinstance(gid, str) and gid:
            ids.add(gid)
    return ids
