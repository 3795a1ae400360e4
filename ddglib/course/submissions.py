"""Finding the students' notebooks in a submissions folder or zip.

Expected layout: one folder per student, named by the student id, holding the assignment's
notebooks, either directly or in a subfolder named after the assignment (nbgrader's own
``submitted`` layout)::

    SUBMISSIONS/alice/discrete_curves.ipynb
    SUBMISSIONS/bob/02_discrete_curves/discrete_curves.ipynb

A zip of such a folder works too (with or without one enclosing folder). A student folder whose
notebook has another name (``discrete_curves (1).ipynb``) is accepted when the assignment has one
notebook and the folder holds exactly one; the rename is noted in the grades.
"""

from __future__ import annotations

import shutil
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from .layout import STUDENT_ID, CourseError

__all__ = ["Found", "unpack", "discover"]

_SKIP = {"__MACOSX", ".ipynb_checkpoints", "__pycache__"}
MAX_UNZIPPED_BYTES = 2 * 1024**3


@dataclass
class Found:
    """One student's folder: the notebooks found for each expected notebook name, and notes."""

    student_id: str
    folder: Path
    files: dict[str, Path] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    valid_id: bool = True


def unpack(zip_path: Path, dest: Path) -> Path:
    """Extract a zip into ``dest`` safely: no absolute paths, no ``..``, no links."""
    try:
        zf = zipfile.ZipFile(zip_path)
    except zipfile.BadZipFile as err:
        raise CourseError(f"{zip_path} is not a readable zip file: {err}") from None
    with zf:
        total = 0
        for info in zf.infolist():
            name = PurePosixPath(info.filename.replace("\\", "/"))
            if name.is_absolute() or ".." in name.parts:
                continue
            if (info.external_attr >> 16) & 0o170000 == 0o120000:  # a symbolic link
                continue
            total += info.file_size
            if total > MAX_UNZIPPED_BYTES:
                raise CourseError(
                    f"{zip_path} unpacks to more than {MAX_UNZIPPED_BYTES // 1024**3} GiB"
                )
            target = dest.joinpath(*name.parts)
            if info.is_dir():
                target.mkdir(parents=True, exist_ok=True)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            with zf.open(info) as src, open(target, "wb") as out:
                shutil.copyfileobj(src, out)
    return dest


def _children(folder: Path) -> list[Path]:
    return sorted(
        p
        for p in folder.iterdir()
        if p.is_dir() and p.name not in _SKIP and not p.name.startswith(".")
    )


def _notebooks(folder: Path) -> list[Path]:
    return sorted(p for p in folder.glob("*.ipynb") if p.is_file() and not p.name.startswith("."))


def _looks_like_student(folder: Path, assignment: str) -> bool:
    return bool(_notebooks(folder)) or (folder / assignment).is_dir()


def _submission_root(root: Path, assignment: str) -> Path:
    """Descend through enclosing folders (a zip of ``submissions/``) down to the student folders."""
    for _ in range(3):
        kids = _children(root)
        if any(_looks_like_student(k, assignment) for k in kids) or len(kids) != 1:
            return root
        if _notebooks(root):
            return root
        root = kids[0]
    return root


def discover(
    path: Path, assignment: str, notebook_names: list[str], workdir: Path
) -> tuple[list[Found], list[str]]:
    """Find each student's notebooks under ``path`` (a folder or a zip).

    Returns the students (sorted by id) and general notes (files that were ignored). Raises
    :class:`CourseError` when ``path`` does not exist or holds no student folder.
    """
    path = Path(path)
    if not path.exists():
        raise CourseError(f"submissions folder {path} does not exist")
    if path.is_file():
        if not zipfile.is_zipfile(path):
            raise CourseError(f"{path} is neither a folder of submissions nor a zip file")
        root = unpack(path, Path(workdir) / "unzipped")
    else:
        root = path
    root = _submission_root(root, assignment)
    notes = []
    loose = _notebooks(root)
    if loose:
        notes.append(
            f"ignored {len(loose)} notebook(s) lying directly in the submissions folder "
            f"(expected one folder per student): {', '.join(p.name for p in loose[:5])}"
        )
    students = []
    for folder in _children(root):
        sid = folder.name
        found = Found(student_id=sid, folder=folder, valid_id=bool(STUDENT_ID.match(sid)))
        inner = folder / assignment if (folder / assignment).is_dir() else folder
        present = {p.stem: p for p in _notebooks(inner)}
        for name in notebook_names:
            if name in present:
                found.files[name] = present[name]
        missing = [n for n in notebook_names if n not in found.files]
        extra = [p for stem, p in present.items() if stem not in notebook_names]
        if len(notebook_names) == 1 and missing and len(extra) == 1:
            found.files[notebook_names[0]] = extra[0]
            found.notes.append(f"graded {extra[0].name} as {notebook_names[0]}.ipynb (renamed)")
            missing = []
        for name in missing:
            found.notes.append(f"no {name}.ipynb in the submission")
        students.append(found)
    if not students:
        raise CourseError(
            f"no student folders in {path}: expected one folder per student, named by the student "
            "id, "
            f"holding {', '.join(n + '.ipynb' for n in notebook_names)}"
        )
    return students, notes
