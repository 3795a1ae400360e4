"""The class list: who the students are, and every name a submission may carry for them.

A roster is a CSV file with a header row. Only ``student_id`` is required; the other columns are
optional and matched case-insensitively::

    student_id,name,email,lms_id,aliases
    alice,Alice Martin,alice@uni.example,4711,
    jmaria,José María García,jm@uni.example,4712,Pepe;jmgarcia

``student_id``
    the id used everywhere in the output folder (gradebook, feedback folders, grades.csv): letters,
    digits and ``. _ @ + -``, so it is safe in paths.
``name``
    the full name as the LMS shows it, any script (``José María``, ``Zoë``, ``王小明``).
``first_name``, ``last_name``
    optional; otherwise the name is split at its last space (for the LMS export files).
``email``, ``lms_id``
    the student's e-mail address and LMS user id (Canvas's user id appears in the file names of
    its bulk download).
``aliases``
    other names the student hands in under (a nickname, a former login), separated by ``;``.
``section``, ``sis_user_id``, ``sis_login_id``, ``id_number``
    copied into the Canvas and Moodle import files when present.

:meth:`Roster.match` finds the student a submission belongs to from what its folder or file name
says: the id itself, the LMS id, the e-mail address, an alias or the name. Names are compared
without case, accents, spaces or punctuation, and in every word order, so ``José María García``
matches Moodle's ``José María García``, Canvas's ``garciajosemaria`` and a folder
``jose-maria-garcia``. A name that fits two students matches neither (it is reported).
"""

from __future__ import annotations

import csv
import re
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path

from .layout import CourseError, id_problem

__all__ = ["Student", "Roster", "normalize_name"]

# optional columns copied into the LMS import files
_EXTRA = ("section", "sis_user_id", "sis_login_id", "id_number")


def normalize_name(text: str) -> str:
    """``text`` reduced to lower-case letters and digits, accents removed: how names compare."""
    decomposed = unicodedata.normalize("NFKD", text)
    plain = "".join(ch for ch in decomposed if not unicodedata.combining(ch))
    return "".join(ch for ch in plain.casefold() if ch.isalnum())


def _word_orders(name: str) -> set[str]:
    """The name with its words rotated: Canvas writes ``García, José`` as ``garciajose``."""
    words = [w for w in re.split(r"[\s,_.-]+", name) if w]
    return {normalize_name("".join(words[k:] + words[:k])) for k in range(len(words))} - {""}


@dataclass(frozen=True)
class Student:
    student_id: str
    name: str = ""
    email: str = ""
    lms_id: str = ""
    aliases: tuple[str, ...] = ()
    first_name: str = ""
    last_name: str = ""
    extra: dict = field(default_factory=dict, hash=False, compare=False)

    @property
    def display_name(self) -> str:
        return self.name or " ".join(p for p in (self.first_name, self.last_name) if p)

    def split_name(self) -> tuple[str, str]:
        """(first name, last name), from the columns or the name split at its last space."""
        if self.first_name or self.last_name:
            return self.first_name, self.last_name
        first, _, last = self.name.rpartition(" ")
        return (first, last) if first else ("", last)


class Roster:
    """The students of a course, loaded from a CSV file (see the module docstring)."""

    def __init__(self, students: list[Student], source: str = ""):
        self.students = list(students)
        self.source = source
        self._by_id = {s.student_id: s for s in self.students}
        self._exact: dict[str, set[str]] = {}  # id, lms id, e-mail: compared as given (no case)
        self._names: dict[str, set[str]] = {}  # normalized names and aliases
        for s in self.students:
            for key in (s.student_id, s.lms_id, s.email):
                if key:
                    self._exact.setdefault(key.casefold(), set()).add(s.student_id)
            names = set()
            for text in (s.name, f"{s.first_name} {s.last_name}", *s.aliases):
                if text.strip():
                    names |= _word_orders(text)
            for alias in s.aliases:
                names.add(normalize_name(alias))
            if s.email:
                names.add(normalize_name(s.email.split("@")[0]))
            for n in names - {""}:
                self._names.setdefault(n, set()).add(s.student_id)

    def __len__(self) -> int:
        return len(self.students)

    def __contains__(self, student_id: str) -> bool:
        return student_id in self._by_id

    def get(self, student_id: str) -> Student | None:
        return self._by_id.get(student_id)

    def ids(self) -> list[str]:
        return [s.student_id for s in self.students]

    @classmethod
    def load(cls, path: Path) -> Roster:
        """Read a roster CSV; raises :class:`CourseError` naming the row of any problem."""
        path = Path(path)
        if not path.is_file():
            raise CourseError(f"roster {path} does not exist")
        try:
            text = path.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError as err:
            raise CourseError(f"roster {path} is not UTF-8 text: {err}") from None
        sample = text[:4096]
        try:
            dialect = csv.Sniffer().sniff(sample, delimiters=",;\t")
        except csv.Error:
            dialect = csv.excel
        reader = csv.DictReader(text.splitlines(), dialect=dialect)
        header = {(h or "").strip().lower(): h for h in (reader.fieldnames or [])}
        if "student_id" not in header:
            raise CourseError(
                f"roster {path} has no student_id column (its header: "
                f"{', '.join(reader.fieldnames or []) or 'empty'})"
            )
        students, seen = [], {}
        for line, row in enumerate(reader, start=2):
            value = {k: (row.get(orig) or "").strip() for k, orig in header.items()}
            sid = value.get("student_id", "")
            if not sid and not any(value.values()):
                continue  # a blank line
            why = id_problem(sid)
            if why:
                raise CourseError(f"roster {path}, line {line}: {why}")
            if sid in seen:
                raise CourseError(
                    f"roster {path}, line {line}: student id {sid!r} repeats line {seen[sid]}"
                )
            seen[sid] = line
            aliases = tuple(a.strip() for a in value.get("aliases", "").split(";") if a.strip())
            students.append(
                Student(
                    student_id=sid,
                    name=value.get("name", ""),
                    email=value.get("email", ""),
                    lms_id=value.get("lms_id", ""),
                    aliases=aliases,
                    first_name=value.get("first_name", ""),
                    last_name=value.get("last_name", ""),
                    extra={k: value[k] for k in _EXTRA if value.get(k)},
                )
            )
        if not students:
            raise CourseError(f"roster {path} lists no students")
        return cls(students, source=str(path))

    def match(self, *names: str, lms_id: str = "") -> tuple[str | None, str]:
        """The student id that ``names`` (and an LMS id) point to, and why not when none does.

        The LMS id decides when it is known to the roster; otherwise each name is tried as an
        id, an e-mail address, an alias and a name (see the module docstring).
        """
        if lms_id:
            hits = self._exact.get(lms_id.casefold(), set())
            hits = {h for h in hits if self._by_id[h].lms_id.casefold() == lms_id.casefold()}
            if len(hits) == 1:
                return next(iter(hits)), ""
        ambiguous: set[str] = set()
        for name in names:
            if not name:
                continue
            for hits in (self._exact.get(name.casefold(), set()), self._lookup_name(name)):
                if len(hits) == 1:
                    return next(iter(hits)), ""
                ambiguous |= hits
        if ambiguous:
            return None, (
                f"fits several students of the roster ({', '.join(sorted(ambiguous))}): add an "
                "alias to tell them apart"
            )
        return None, "matches no student of the roster (by id, name, e-mail, LMS id or alias)"

    def _lookup_name(self, name: str) -> set[str]:
        hits: set[str] = set()
        for key in _word_orders(name) | {normalize_name(name)}:
            hits |= self._names.get(key, set())
        return hits
