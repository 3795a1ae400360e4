"""What a grading run has finished, so that an interrupted run picks up where it stopped.

``OUT/logs/state-<assignment>.json`` records, for every student whose results are in the output
folder, a fingerprint of everything the result depends on (the student's files, the assignment's
source folder, the course's nbgrader_config.py, the ddglib package and the grading settings),
and the result itself: the automatic scores per cell, the status and message, when the work was
handed in and from which entries, and a digest of every answer cell as it was graded. A later
``ddg-course grade`` with the same inputs skips those students (so running it twice gives the
same result, and a run stopped by Ctrl-C or ``kill`` finishes the remaining students without
regrading or losing the finished ones); a student whose files changed, or every student after the
assignment or the settings changed, is graded again.

``grades.csv`` and ``tests.csv`` are made from these records and the gradebook (manual scores),
never read back: a file overwritten by hand or by another tool is simply written again.

Every file here is replaced atomically (written beside, then renamed), and :class:`OutputLock`
lets one ``ddg-course`` command at a time write into an output folder.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
import time
from pathlib import Path

__all__ = [
    "GradingState",
    "OutputLock",
    "settings_fingerprint",
    "files_fingerprint",
    "atomic_write_text",
    "all_states",
]

VERSION = 2


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``path`` so that a reader sees the old file or the new one, never a part."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with open(tmp, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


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
        self.assignment = assignment
        self.students: dict[str, dict] = {}
        self.unmatched: list[dict] = []
        if self.path.exists():
            try:
                data = json.loads(self.path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                data = {}
            if data.get("version") == VERSION:
                self.students = dict(data.get("students", {}))
                self.unmatched = list(data.get("unmatched", []))
            elif data.get("version") == 1:
                self.students = _from_version_1(Path(out), assignment, data.get("students", {}))

    def is_done(self, student_id: str, fingerprint: str) -> bool:
        entry = self.students.get(student_id)
        return bool(entry) and entry.get("fingerprint") == fingerprint

    def mark(
        self,
        student_id: str,
        fingerprint: str,
        status: str,
        seconds: float,
        result: dict | None = None,
        **more,
    ) -> None:
        """Record a finished student (``result``: the row and cells; ``more``: answers, ...)."""
        self.students[student_id] = {
            "fingerprint": fingerprint,
            "status": status,
            "seconds": round(float(seconds), 2),
            "finished": time.strftime("%Y-%m-%dT%H:%M:%S"),
            "result": result or {},
            **more,
        }
        self.save()

    def forget(self, student_id: str) -> None:
        if self.students.pop(student_id, None) is not None:
            self.save()

    def save(self) -> None:
        data = {
            "version": VERSION,
            "assignment": self.assignment,
            "students": self.students,
            "unmatched": self.unmatched,
        }
        atomic_write_text(self.path, json.dumps(data, indent=1, sort_keys=True, default=str))


def _from_version_1(out: Path, assignment: str, students: dict) -> dict[str, dict]:
    """A state written before results were kept in it: the results come from the tables of
    that time, so that their rows stay until the students are graded again (the fingerprints
    no longer match, so the next run grades them)."""
    import csv

    def rows(name):
        path = out / name
        if not path.exists():
            return []
        with path.open(newline="", encoding="utf-8") as fh:
            return [r for r in csv.DictReader(fh) if r.get("assignment") == assignment]

    def num(v):
        return float(v) if v not in ("", None) else None

    grades = {r["student_id"]: r for r in rows("grades.csv")}
    cells: dict[str, list] = {}
    for t in rows("tests.csv"):
        cells.setdefault(t["student_id"], []).append(
            {
                "notebook": t["notebook"],
                "grade_id": t["grade_id"],
                "kind": t.get("kind", "auto"),
                "score": num(t.get("score")) or 0.0,
                "max_score": num(t.get("max_score")) or 0.0,
                "needs_manual_grade": t.get("kind") == "manual",
                "notebook_score": num(t.get("notebook_score")),
                "regrade_score": num(t.get("regrade_score")),
                "regrade_status": t.get("regrade_status", ""),
                "flag": t.get("flag", ""),
                "regrade_message": t.get("regrade_message", ""),
            }
        )
    out_students = {}
    for sid, entry in students.items():
        r = grades.get(sid)
        if r is None or "status" not in r:
            continue
        out_students[sid] = {
            **entry,
            "fingerprint": "version 1",
            "result": {
                "status": r["status"],
                "message": r.get("message", ""),
                "flag": r.get("flag", ""),
                "auto_max_score": num(r.get("auto_max_score")) or 0.0,
                "manual_max_score": num(r.get("manual_max_score")) or 0.0,
                "notebook_auto_score": num(r.get("notebook_auto_score")),
                "regrade_auto_score": num(r.get("regrade_auto_score")),
                "in_gradebook": sid in cells,
                "cells": cells.get(sid, []),
                "submitted_at": "",
                "timestamp_source": "",
                "entries": [],
            },
        }
    return out_students


def all_states(out: Path) -> dict[str, GradingState]:
    """Every assignment graded into ``out``: assignment -> its state."""
    states = {}
    for path in sorted((Path(out) / "logs").glob("state-*.json")):
        a = path.stem[len("state-") :]
        states[a] = GradingState(out, a)
    return states


class OutputLock:
    """One ``ddg-course`` command at a time in an output folder (``OUT/.ddg-course.lock``).

    The lock is the operating system's (``flock`` on Linux and macOS, ``msvcrt.locking`` on
    Windows), so it is released when the process ends in any way, ``kill -9`` included; the file
    only says who holds it. A second command refuses with that information, or waits
    (``wait=True``).
    """

    NAME = ".ddg-course.lock"

    def __init__(self, out: Path, command: str, *, wait: bool = False, log=print):
        self.path = Path(out) / self.NAME
        self.command = command
        self.wait = wait
        self.log = log
        self._fh = None

    def _try(self, fh) -> bool:
        if sys.platform == "win32":  # pragma: no cover - not exercised on Linux CI
            import msvcrt

            try:
                msvcrt.locking(fh.fileno(), msvcrt.LK_NBLCK, 1)
                return True
            except OSError:
                return False
        import fcntl

        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            return True
        except BlockingIOError:
            return False

    def holder(self) -> str:
        try:
            info = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return "another ddg-course command"
        return (
            f"`ddg-course {info.get('command', '?')}` (process {info.get('pid', '?')}, "
            f"started {info.get('started', '?')})"
        )

    def __enter__(self) -> OutputLock:
        from .layout import CourseError

        self.path.parent.mkdir(parents=True, exist_ok=True)
        fh = open(self.path, "a+", encoding="utf-8")  # noqa: SIM115 (held until __exit__)
        told = False
        while not self._try(fh):
            if not self.wait:
                fh.close()
                raise CourseError(
                    f"{self.path.parent} is in use by {self.holder()}; wait until it has "
                    "finished (or pass --wait to queue behind it)"
                )
            if not told:
                self.log(f"waiting for {self.holder()} to finish with {self.path.parent} ...")
                told = True
            time.sleep(0.5)
        fh.seek(0)
        fh.truncate()
        fh.write(
            json.dumps(
                {
                    "command": self.command,
                    "pid": os.getpid(),
                    "started": time.strftime("%Y-%m-%d %H:%M:%S"),
                }
            )
        )
        fh.flush()
        self._fh = fh
        return self

    def __exit__(self, *exc) -> None:
        if self._fh is not None:
            with contextlib.suppress(OSError):
                self._fh.seek(0)
                self._fh.truncate()
            self._fh.close()  # closing releases the lock
            self._fh = None
