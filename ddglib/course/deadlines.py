"""Due dates, extensions and the late policy: how late a submission is, and what it costs.

* The **due date** of an assignment is nbgrader's own field (``Assignment.duedate`` in the output
  folder's gradebook): ``ddg-course grade --due`` sets it, and one set in nbgrader's formgrader
  counts just the same.
* **Extensions** are per student and assignment, from a CSV file (``--extensions``): a duration
  (``48h``, ``2d``, ``90min``) added to the due date, or a new due date. They are kept in
  ``OUT/term.json`` and copied into nbgrader's ``Submission.extension``.
* The **late policy** (``--late-policy``), kept per assignment in ``OUT/term.json``: ``none`` (the
  default: lateness is shown, nothing is taken off), or a percentage of the assignment's maximum
  points taken off per started hour or day, optionally capped: ``10%/day``, ``2%/hour, cap 30%``.
  The score never goes below zero.
* The **submission time** comes from nbgrader's ``timestamp.txt`` (exchange and ``submitted/``
  folders), the time in an exchange folder's name, or the time an LMS download's zip records for
  the file; where none is known the submission counts as on time and the row says so.

Times without a zone are read in the machine's local time zone; everything is stored and shown in
UTC, as nbgrader does.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path

from .layout import CourseError

__all__ = [
    "LatePolicy",
    "Lateness",
    "TermSettings",
    "parse_time",
    "format_time",
    "parse_extension",
    "lateness",
]

TERM_FILE = "term.json"
_UNITS = {"hour": 3600.0, "h": 3600.0, "day": 86400.0, "d": 86400.0}


def parse_time(text: str) -> datetime:
    """A date and time as naive UTC (nbgrader's convention); local time when no zone is given.

    Accepts ISO 8601 (``2026-12-17T23:59``, ``2026-12-17 23:59+01:00``, ``...Z``), a zone name
    after a space (``2026-12-17 23:59 Europe/Berlin``) and nbgrader's own
    ``2026-12-17 10:00:00.000000 UTC``.
    """
    raw = str(text).strip()
    if not raw:
        raise CourseError("an empty date")
    zone = None
    head, _, tail = raw.rpartition(" ")
    if head and re.fullmatch(r"[A-Za-z][A-Za-z0-9_/+-]*", tail):
        zone, raw = _zone(tail), head
    if raw.endswith(("Z", "z")):
        raw, zone = raw[:-1], UTC
    try:
        when = datetime.fromisoformat(raw)
    except ValueError:
        raise CourseError(
            f"{text!r} is not a date and time (use e.g. 2026-12-17 23:59 or 2026-12-17T23:59+01:00)"
        ) from None
    if zone is not None:
        if when.tzinfo is not None:
            raise CourseError(f"{text!r} gives two time zones")
        when = when.replace(tzinfo=zone)
    if when.tzinfo is None:
        when = when.astimezone()  # local time
    return when.astimezone(UTC).replace(tzinfo=None)


def _zone(name: str):
    if name.upper() in ("UTC", "GMT"):
        return UTC
    from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

    try:
        return ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError):
        pass
    try:  # abbreviations such as CEST, as nbgrader may write them (dateutil comes with nbgrader)
        import dateutil.tz

        zone = dateutil.tz.gettz(name)
    except ImportError:
        zone = None
    if zone is None:
        raise CourseError(f"unknown time zone {name!r}")
    return zone


def format_time(when: datetime | None) -> str:
    return "" if when is None else when.strftime("%Y-%m-%d %H:%M:%S UTC")


def parse_extension(text: str) -> timedelta | datetime:
    """``48h``, ``2d``, ``90min``, ``1d12h`` -> a duration; anything else -> a new due date."""
    raw = text.strip().lower().replace(" ", "")
    parts = re.findall(r"(\d+(?:\.\d+)?)(d|days?|h|hours?|min|minutes?)", raw)
    if parts and "".join(n + u for n, u in parts) == raw:
        seconds = 0.0
        for number, unit in parts:
            seconds += float(number) * (
                86400 if unit.startswith("d") else 3600 if unit.startswith("h") else 60
            )
        return timedelta(seconds=seconds)
    return parse_time(text)


@dataclass(frozen=True)
class LatePolicy:
    """A percentage of the maximum points per started hour or day late, with an optional cap."""

    percent: float = 0.0
    unit: str = ""  # "hour" | "day" | "" (no penalty)
    cap: float | None = None  # percent

    @classmethod
    def parse(cls, text: str | None) -> LatePolicy:
        raw = (text or "none").strip().lower()
        if raw in ("", "none", "no", "off"):
            return cls()
        m = re.fullmatch(
            r"(\d+(?:\.\d+)?)\s*%\s*(?:/|per)\s*(hour|day|h|d)"
            r"(?:\s*[,;]?\s*(?:cap|max|at most)\s*=?\s*(\d+(?:\.\d+)?)\s*%)?",
            raw,
        )
        if not m:
            raise CourseError(
                f"late policy {text!r} not understood; use none, 10%/day, 2%/hour or "
                "'10%/day, cap 50%'"
            )
        unit = {"h": "hour", "d": "day"}.get(m.group(2), m.group(2))
        cap = float(m.group(3)) if m.group(3) else None
        policy = cls(float(m.group(1)), unit, cap)
        if policy.percent > 100 or (cap is not None and cap > 100):
            raise CourseError(f"late policy {text!r}: a percentage above 100")
        return policy

    def __str__(self) -> str:
        if not self.unit:
            return "none"
        text = f"{self.percent:g}%/{self.unit}"
        return text + (f", cap {self.cap:g}%" if self.cap is not None else "")

    def describe(self) -> str:
        if not self.unit:
            return "no penalty for late work"
        text = f"{self.percent:g}% of the points per started {self.unit} late"
        return text + (f", at most {self.cap:g}%" if self.cap is not None else "")

    def fraction(self, seconds_late: float) -> float:
        """The share of the maximum points taken off for ``seconds_late`` (0 when on time)."""
        if not self.unit or seconds_late <= 0:
            return 0.0
        units = math.ceil(seconds_late / _UNITS[self.unit] - 1e-9)
        share = self.percent * units
        if self.cap is not None:
            share = min(share, self.cap)
        return min(share, 100.0) / 100.0


@dataclass(frozen=True)
class Lateness:
    submitted_at: datetime | None
    due: datetime | None  # extension included
    seconds_late: float
    fraction: float  # of the maximum points

    @property
    def hours_late(self) -> float:
        return max(0.0, self.seconds_late) / 3600.0


def lateness(
    submitted_at: datetime | None,
    due: datetime | None,
    extension: timedelta | datetime | None,
    policy: LatePolicy,
) -> Lateness:
    if due is not None and extension is not None:
        due = extension if isinstance(extension, datetime) else due + extension
    if submitted_at is None or due is None:
        return Lateness(submitted_at, due, 0.0, 0.0)
    late = (submitted_at - due).total_seconds()
    return Lateness(submitted_at, due, late, policy.fraction(late))


class TermSettings:
    """``OUT/term.json``: late policies, extensions, and due dates given before a gradebook existed.

    The gradebook's due date (nbgrader's field) wins over the one kept here.
    """

    def __init__(self, out: Path):
        self.path = Path(out) / TERM_FILE
        data = {}
        if self.path.exists():
            try:
                data = json.loads(self.path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                data = {}
        self.late_policy: dict[str, str] = dict(data.get("late_policy", {}))
        self.due: dict[str, str] = dict(data.get("due", {}))  # used where the gradebook has none
        self.extensions: dict[str, dict[str, str]] = {
            k: dict(v) for k, v in data.get("extensions", {}).items()
        }

    def due_date(self, assignment: str) -> datetime | None:
        text = self.due.get(assignment)
        return datetime.fromisoformat(text) if text else None

    def policy(self, assignment: str) -> LatePolicy:
        return LatePolicy.parse(self.late_policy.get(assignment))

    def extension(self, student: str, assignment: str) -> timedelta | datetime | None:
        per = self.extensions.get(student, {})
        text = per.get(assignment, per.get("*"))
        return parse_extension(text) if text else None

    def save(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(
            json.dumps(
                {"due": self.due, "late_policy": self.late_policy, "extensions": self.extensions},
                indent=1,
                sort_keys=True,
                ensure_ascii=False,
            ),
            encoding="utf-8",
        )
        os.replace(tmp, self.path)

    def load_extensions(self, path: Path, resolve=lambda name: (name, "")) -> list[str]:
        """Add the rows of an extensions CSV (``student_id,assignment,extension``).

        ``resolve`` maps a name to ``(student_id, why_not)`` (the roster's matching). Returns
        notes; raises :class:`CourseError` for a row that cannot be read.
        """
        path = Path(path)
        if not path.is_file():
            raise CourseError(f"extensions file {path} does not exist")
        with path.open(newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.DictReader(fh))
        notes = []
        for line, row in enumerate(rows, start=2):
            row = {(k or "").strip().lower(): (v or "").strip() for k, v in row.items()}
            who, what = row.get("student_id") or row.get("student", ""), row.get("extension", "")
            if not who and not what:
                continue
            if not who or not what:
                raise CourseError(f"extensions {path}, line {line}: needs student_id and extension")
            sid, why = resolve(who)
            if sid is None:
                raise CourseError(f"extensions {path}, line {line}: {why}")
            parse_extension(what)  # refuse what cannot be read now, not at the next run
            self.extensions.setdefault(sid, {})[row.get("assignment") or "*"] = what
            notes.append(
                f"{sid}: extension {what} for {row.get('assignment') or 'every assignment'}"
            )
        return notes
