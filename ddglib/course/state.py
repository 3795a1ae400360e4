"""What a grading run has finished, so that an interrupted run picks up where it stopped.

``OUT/logs/state-<assignment>.json`` records, for every student whose results are in the output
folder, a fingerprint of everything the result depends on: the student's files, the assignment's
source folder, the course's nbgrader_config.py, the ddglib package (the reference and the test
helpers) and the grading settings. A later ``ddg-course grade`` with the same inputs skips those
students (so running it twice gives the same result, and a run stopped by Ctrl-C or ``kill``
finishes the remaining students without regrading or losing the finished ones); a student
whose files changed, or every student after the assignment or the settings changed, is graded
again. The file is replaced atomically after each student's results are written.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

__all__ = ["GradingState", "settings_fingerprint", "files_fingerprint"]

VERSION = 1


def _hash_tree(h, folder: Path, suffixes: tuple[str, ...] | None = None) -> None:
    for p in sorted(Path(folder).rglob("*")):
        if not p.is_file() or "__pycache__" in p.parts or ".ipynb_checkpoints" in p.parts:
            continue
        if suffixes and p.suffix not in suffixes:
            continue
        h.update(str(p.relative_to(folder)).encode())
        h.update(hashlib.sha256(p.read_bytes()).digest())


def settings_fingerprint(source_dir: Path, config_file: Path, settings: dict) -> str:
    """A digest of the assignment, the course config, ddglib and the grading settings."""
    import ddglib

    h = hashlib.sha256(f"ddg-grade-state {VERSION}".encode())
    _hash_tree(h, Path(source_dir))
    h.update(Path(config_file).read_bytes())
    _hash_tree(h, Path(ddglib.__file__).parent, (".py",))
    h.update(json.dumps(settings, sort_keys=True, default=str).encode())
    return h.hexdigest()


def files_fingerprint(settings_fp: str, student_id: str, files: dict[str, Path]) -> str:
    h = hashlib.sha256(settings_fp.encode())
    h.update(student_id.encode())
    for name in sorted(files):
        h.update(name.encode())
        h.update(hashlib.sha256(Path(files[name]).read_bytes()).digest())
    return h.hexdigest()


class GradingState:
    """The finished students of one assignment in one output folder."""

    def __init__(self, out: Path, assignment: str):
        self.path = Path(out) / "logs" / f"state-{assignment}.json"
        self.students: dict[str, dict] = {}
        if self.path.exists():
            try:
                data = json.loads(self.path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                data = {}
            if data.get("version") == VERSION:
                self.students = dict(data.get("students", {}))

    def is_done(self, student_id: str, fingerprint: str) -> bool:
        entry = self.students.get(student_id)
        return bool(entry) and entry.get("fingerprint") == fingerprint

    def mark(self, student_id: str, fingerprint: str, status: str, seconds: float) -> None:
        self.students[student_id] = {
            "fingerprint": fingerprint,
            "status": status,
            "seconds": round(float(seconds), 2),
            "finished": time.strftime("%Y-%m-%dT%H:%M:%S"),
        }
        self.save()

    def forget(self, student_id: str) -> None:
        if self.students.pop(student_id, None) is not None:
            self.save()

    def save(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(
            json.dumps({"version": VERSION, "students": self.students}, indent=1, sort_keys=True),
            encoding="utf-8",
        )
        os.replace(tmp, self.path)
