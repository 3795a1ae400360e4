"""Finding every student's notebooks in a submissions folder or zip, and accounting for the rest.

Every file and folder at the top of ``SUBMISSIONS`` (after enclosing folders are stepped into)
ends either as a student's submission or as an :class:`Unmatched` line with the reason. These
layouts are understood, side by side in one folder if need be:

* one folder per student, named by the student id (or a name the roster knows), holding the
  notebook directly, in a subfolder named after the assignment (nbgrader's ``submitted/``
  layout, with its ``timestamp.txt``), or anywhere deeper (``kim/Downloads/hw4/...``);
* a zip per student (``ivan.zip``), beside the folders or inside a class zip;
* nbgrader's exchange ``inbound/`` folder: ``{student}+{assignment}+{timestamp}+{random}``
  folders with ``timestamp.txt``; the latest one of each student counts;
* Moodle's "Download all submissions": folders ``{Full Name}_{participant}_assignsubmission_file_``
  or flat files ``{Full Name}_{participant}_assignsubmission_file_{name}`` (names need the roster);
* Canvas's "Download Submissions": flat files ``{lastfirst}_{user id}_{file id}_{name}``, with
  ``LATE_`` before the user id for late work and ``-1``, ``-2`` added to resubmitted file names
  (the user id is the roster's ``lms_id``).

A zip (the class's, or a student's) is unpacked safely: no absolute paths, no ``..``, no links, at
most :data:`MAX_UNZIPPED_BYTES` in all; an entry that cannot be unpacked (one name both a file and
a folder) makes its student ``invalid`` and the others go on. A notebook is recognised by its
grade ids: one renamed by a browser (``discrete_curves (1).ipynb``) is graded, and the notebook
of another assignment is reported as such rather than graded.
"""

from __future__ import annotations

import json
import re
import shutil
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path, PurePosixPath

from .layout import CourseError, id_problem, notebook_grade_ids

__all__ = [
    "Found",
    "Unmatched",
    "Discovery",
    "unpack",
    "discover",
    "MAX_UNZIPPED_BYTES",
]

MAX_UNZIPPED_BYTES = 2 * 1024**3
MAX_DEPTH = 8  # folders searched below a student's folder
_SYSTEM = {"__MACOSX", ".DS_Store", "Thumbs.db", "desktop.ini", ".ipynb_checkpoints", "__pycache__"}
_EXCHANGE_PARTS = {"inbound", "outbound", "feedback", "feedback_public"}

# nbgrader's exchange: {student}+{assignment}+{YYYY-MM-DD HH:MM:SS.ffffff UTC}+{random}
_INBOUND = re.compile(
    r"\A(?P<student>.+)\+(?P<assignment>[^+]+)\+(?P<time>\d{4}-\d\d-\d\d \d\d:\d\d:\d\d(?:\.\d+)?"
    r"(?: [A-Za-z_/+-]+)?)\+(?P<random>[^+]+)\Z"
)
# Moodle: {Full Name}_{participant id}_assignsubmission_{plugin}_[{file name}]
_MOODLE = re.compile(
    r"\A(?P<name>.+?)_(?P<pid>\d+)_assignsubmission_(?P<plugin>[a-z]+)_(?P<file>.*)\Z", re.S
)
# Canvas: {lastfirst}_[LATE_]{user id}_{attachment id}_{file name}
_CANVAS = re.compile(
    r"\A(?P<name>[a-z][a-z0-9]*)_(?P<late>LATE_|late_)?(?P<uid>\d+)_(?P<aid>\d+)_(?P<file>.+)\Z"
)
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f]")
_COPY_SUFFIX = re.compile(r"(?:-\d+| \(\d+\)|_\d+)\Z")  # Canvas "-1", browsers " (1)"


@dataclass
class Found:
    """One student's submission: the notebook for each expected name, notes, where it came from."""

    student_id: str
    folder: Path | None = None
    files: dict[str, Path] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    entries: list[str] = field(default_factory=list)  # SUBMISSIONS entries it was made from
    timestamp: datetime | None = None  # naive UTC
    timestamp_source: str = ""
    problem: str = ""  # set: the submission cannot be graded (status invalid), and why


@dataclass
class Unmatched:
    """An entry of SUBMISSIONS that is nobody's graded submission, and why."""

    entry: str
    reason: str


@dataclass
class Discovery:
    found: list[Found]
    unmatched: list[Unmatched]
    notes: list[str]
    root: Path


@dataclass
class _Candidate:
    label: str  # the entry as a person names it, relative to SUBMISSIONS
    key: str  # the name it carries for its student
    kind: str  # folder | zip | exchange | moodle | canvas | notebook
    folders: list[Path] = field(default_factory=list)
    files: dict[Path, str] = field(default_factory=dict)  # loose file -> its original name
    lms_id: str = ""
    alt: list[str] = field(default_factory=list)  # more names it carries (Moodle's participant)
    name: str = ""  # the entry's own file or folder name
    labels: list[str] = field(default_factory=list)
    timestamp: datetime | None = None
    timestamp_source: str = ""
    problem: str = ""
    notes: list[str] = field(default_factory=list)


# ---------------------------------------------------------------------------------------------
# zips
# ---------------------------------------------------------------------------------------------


class _Budget:
    def __init__(self, limit: int = MAX_UNZIPPED_BYTES):
        self.left = limit


def unpack(
    zip_path: Path, dest: Path, budget: _Budget | None = None
) -> tuple[Path, list[tuple[str, str]], dict[str, datetime]]:
    """Extract a zip into ``dest`` safely: no absolute paths, no ``..``, no links.

    Returns ``(dest, bad, times)``: ``bad`` lists the entries that could not be unpacked, with
    why; ``times`` the time the zip records for each file (naive, as the zip stores it). Raises
    :class:`CourseError` for a file that is not a zip or unpacks to too much.
    """
    budget = budget or _Budget()
    try:
        zf = zipfile.ZipFile(zip_path)
    except (zipfile.BadZipFile, OSError) as err:
        raise CourseError(f"{Path(zip_path).name} is not a readable zip file: {err}") from None
    bad: list[tuple[str, str]] = []
    times: dict[str, datetime] = {}
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    with zf:
        for info in zf.infolist():
            name = PurePosixPath(info.filename.replace("\\", "/"))
            if name.is_absolute() or ".." in name.parts or not name.parts:
                bad.append((info.filename, "an unsafe path (absolute, or with ..): not unpacked"))
                continue
            if (info.external_attr >> 16) & 0o170000 == 0o120000:
                bad.append((info.filename, "a symbolic link: not unpacked"))
                continue
            budget.left -= info.file_size
            if budget.left < 0:
                raise CourseError(
                    f"{Path(zip_path).name} unpacks to more than "
                    f"{MAX_UNZIPPED_BYTES // 1024**3} GiB"
                )
            target = dest.joinpath(*name.parts)
            try:
                if info.is_dir():
                    target.mkdir(parents=True, exist_ok=True)
                    continue
                target.parent.mkdir(parents=True, exist_ok=True)
                with zf.open(info) as src, open(target, "xb") as out:
                    shutil.copyfileobj(src, out)
            except (FileExistsError, NotADirectoryError, IsADirectoryError):
                file_above = any(p.is_file() for p in target.parents)
                what = (
                    "it is both a file and a folder in the zip"
                    if file_above or target.is_dir()
                    else "it occurs twice in the zip"
                )
                bad.append((info.filename, f"{info.filename} could not be unpacked: {what}"))
                continue
            except (OSError, zipfile.BadZipFile, EOFError) as err:  # a damaged entry
                bad.append((info.filename, f"{info.filename} could not be unpacked: {err}"))
                continue
            try:
                times[str(name)] = datetime(*info.date_time)
            except ValueError:
                pass
    return dest, bad, times


# ---------------------------------------------------------------------------------------------
# walking SUBMISSIONS
# ---------------------------------------------------------------------------------------------


def _is_system(name: str) -> bool:
    return name in _SYSTEM or name.startswith("._") or name.startswith(".")


def _entries(folder: Path) -> list[Path]:
    return sorted(folder.iterdir(), key=lambda p: p.name)


def _descend(root: Path, assignment: str, label: str) -> tuple[Path, str]:
    """Step into enclosing folders: a zip's one folder, a course's ``submitted/``, an exchange."""
    for _ in range(6):
        kids = [p for p in _entries(root) if not _is_system(p.name)]
        dirs = [p for p in kids if p.is_dir()]
        names = {p.name for p in dirs}
        if (root / "submitted").is_dir() and (
            (root / "gradebook.db").exists() or (root / "nbgrader_config.py").exists()
        ):
            nxt = root / "submitted"  # an nbgrader course folder
        elif "inbound" in names and names <= _EXCHANGE_PARTS and len(kids) == len(dirs):
            nxt = root / "inbound"  # an exchange course folder
        elif len(kids) == 1 and dirs and not _is_student_folder(dirs[0], assignment):
            nxt = dirs[0]
        else:
            return root, label
        label = f"{label}{nxt.name}/"
        root = nxt
    return root, label


def _is_student_folder(folder: Path, assignment: str) -> bool:
    """Whether ``folder`` holds a submission itself (rather than enclosing student folders)."""
    if (folder / assignment).is_dir() or (folder / "timestamp.txt").is_file():
        return True
    for p in folder.iterdir():
        if (
            p.is_file()
            and p.suffix == ".ipynb"
            and not (_MOODLE.match(p.name) or _CANVAS.match(p.name))
        ):
            return True
    return bool(_INBOUND.match(folder.name) or _MOODLE.match(folder.name))


def _looks_like_a_class(folder: Path, assignment: str) -> bool:
    """A zip that holds LMS or exchange entries, or three or more folders with notebooks."""
    root = folder
    for _ in range(3):  # through enclosing folders
        kids = [p for p in root.iterdir() if not _is_system(p.name)]
        if len(kids) == 1 and kids[0].is_dir() and not _is_student_folder(kids[0], assignment):
            root = kids[0]
        else:
            break
    with_books = 0
    for p in root.iterdir():
        if _MOODLE.match(p.name) or _CANVAS.match(p.name) or _INBOUND.match(p.name):
            return True
        if p.is_dir() and not p.is_symlink() and next(p.rglob("*.ipynb"), None) is not None:
            with_books += 1
    return with_books >= 3


def _read_timestamp(folder: Path) -> datetime | None:
    from .deadlines import parse_time

    path = folder / "timestamp.txt"
    if not path.is_file():
        return None
    try:
        return parse_time(path.read_text(encoding="utf-8", errors="replace").strip())
    except CourseError:
        return None


def _classify(
    path: Path,
    label: str,
    assignment: str,
    unzip: Callable[[Path, str], tuple[Path | None, str, list]],
) -> tuple[_Candidate | None, Unmatched | None]:
    """What one top-level entry is: a student's candidate submission, or an unmatched entry."""
    from .deadlines import parse_time

    name = path.name
    if _is_system(name):
        return None, Unmatched(label, "a system or hidden file, not a submission")
    if path.is_symlink():
        return None, Unmatched(label, "a symbolic link: not followed")
    if path.is_dir():
        m = _INBOUND.match(name)
        if m:
            if m["assignment"] != assignment:
                return None, Unmatched(label, f"an exchange submission of {m['assignment']}")
            when = _read_timestamp(path)
            source = "nbgrader timestamp.txt"
            if when is None:
                try:
                    when, source = parse_time(m["time"]), "the exchange folder's name"
                except CourseError:
                    when, source = None, ""
            return (
                _Candidate(
                    label,
                    m["student"],
                    "exchange",
                    folders=[path],
                    timestamp=when,
                    timestamp_source=source,
                ),  # fmt: skip
                None,
            )
        m = _MOODLE.match(name)
        if m:
            if m["plugin"] != "file":
                return None, Unmatched(
                    label, f"Moodle {m['plugin']} submission of {m['name']} (not a notebook)"
                )
            return _Candidate(label, m["name"], "moodle", folders=[path], alt=[m["pid"]]), None
        cand = _Candidate(label, name, "folder", folders=[path])
        for where in (path / assignment, path):
            when = _read_timestamp(where)
            if when is not None:
                cand.timestamp, cand.timestamp_source = when, "nbgrader timestamp.txt"
                break
        return cand, None
    m = _MOODLE.match(name)
    if m:
        if m["plugin"] != "file":
            return None, Unmatched(
                label, f"Moodle {m['plugin']} submission of {m['name']} (not a notebook)"
            )
        return (
            _Candidate(label, m["name"], "moodle", files={path: m["file"]}, alt=[m["pid"]]),
            None,
        )
    m = _CANVAS.match(name)
    if m:
        cand = _Candidate(label, m["name"], "canvas", files={path: m["file"]}, lms_id=m["uid"])
        if m["late"]:
            cand.notes.append("Canvas marks it late")
        return cand, None
    if path.suffix.lower() == ".zip":
        folder, problem, _ = unzip(path, label)
        if folder is not None and _looks_like_a_class(folder, assignment):
            return None, Unmatched(
                label,
                "a zip of several students' work: grade it on its own "
                f"(ddg-course grade {assignment} {path.name} ...)",
            )
        cand = _Candidate(label, path.stem, "zip", folders=[folder] if folder else [])
        cand.problem = problem
        return cand, None
    if path.suffix.lower() == ".ipynb":
        return _Candidate(label, path.stem, "notebook", files={path: path.name}), None
    return None, Unmatched(label, "not a folder, a zip or a notebook")


# ---------------------------------------------------------------------------------------------
# the notebooks of one student
# ---------------------------------------------------------------------------------------------


@dataclass
class _Notebook:
    path: Path
    shown: str  # as the student named it, relative to the entry
    stem: str
    depth: int
    ids: set[str] | None  # grade ids; None: not readable as JSON


def _grade_ids_of(path: Path) -> set[str] | None:
    try:
        return notebook_grade_ids(json.loads(path.read_text(encoding="utf-8")))
    except (OSError, ValueError, UnicodeDecodeError):
        return None


def _notebooks_in(cand: _Candidate, skip_dirs: set[str], links: list[str]) -> list[_Notebook]:
    found = []
    for folder in cand.folders:
        stack = [(folder, 0)]
        while stack:
            here, depth = stack.pop()
            for p in _entries(here):
                if _is_system(p.name):
                    continue
                if p.is_symlink():  # never followed: it could point at anything the grader reads
                    links.append(str(p.relative_to(folder)))
                    continue
                if p.is_dir():
                    if depth < MAX_DEPTH and p.name not in skip_dirs:
                        stack.append((p, depth + 1))
                elif p.suffix == ".ipynb":
                    shown = str(p.relative_to(folder))
                    found.append(_Notebook(p, shown, p.stem, depth, _grade_ids_of(p)))
    for p, original in cand.files.items():
        if original.endswith(".ipynb"):
            found.append(_Notebook(p, original, original[: -len(".ipynb")], 0, _grade_ids_of(p)))
    return found


def _which_assignment(ids: set[str] | None, known: dict[str, set[str]]) -> str | None:
    """The assignment whose graded cells the notebook's grade ids are (most of), if any."""
    if not ids:
        return None
    best = max(known, key=lambda a: len(ids & known[a]), default=None)
    return best if best is not None and ids & known[best] else None


def _assign_notebooks(
    cand: _Candidate,
    found: Found,
    assignment: str,
    names: list[str],
    known: dict[str, set[str]],
) -> None:
    others = {a for a in known if a != assignment}
    links: list[str] = []
    books = _notebooks_in(cand, others, links)
    found.notes += [f"a symbolic link, not followed: {name}" for name in links]
    in_folder = [b for b in books if f"/{assignment}/" in f"/{b.shown}"]
    pool = in_folder or books

    def belongs(b: _Notebook) -> bool:
        return _which_assignment(b.ids, known) in (None, assignment)

    used: set[Path] = set()
    for name in names:
        exact = [b for b in pool if b.stem == name]
        loose = [b for b in pool if _COPY_SUFFIX.sub("", b.stem) == name and b not in exact]
        for group in (exact, loose):
            group = [b for b in group if belongs(b)]
            if not group:
                continue
            group.sort(key=lambda b: (b.depth, -b.path.stat().st_mtime, b.shown))
            pick = group[0]
            found.files[name] = pick.path
            used.add(pick.path)
            plain = {f"{d}{name}.ipynb" for d in ("", f"{assignment}/", f"{cand.key}/")}
            plain.add(f"{cand.key}/{assignment}/{name}.ipynb")
            if pick.shown not in plain:
                found.notes.append(f"graded {pick.shown} as {name}.ipynb")
            if len(group) > 1:
                found.notes.append(
                    f"several copies of {name}.ipynb: graded {pick.shown}, not "
                    + ", ".join(b.shown for b in group[1:4])
                )
            break
    missing = [n for n in names if n not in found.files]
    rest = [b for b in pool if b.path not in used]
    mine = [b for b in rest if belongs(b)]
    foreign = [b for b in books if b.path not in used and not belongs(b)]
    if len(names) == 1 and missing and len(mine) == 1:
        pick = mine[0]
        found.files[names[0]] = pick.path
        found.notes.append(f"graded {pick.shown} as {names[0]}.ipynb (renamed)")
        missing, mine = [], []
    if missing and not found.files and foreign:
        b = foreign[0]
        found.problem = (
            f"{b.shown} is the notebook of {_which_assignment(b.ids, known)}, not of {assignment} "
            f"(its graded cells are that assignment's); no "
            + ", ".join(f"{n}.ipynb" for n in missing)
            + " was handed in"
        )
        return
    for name in missing:
        found.notes.append(f"no {name}.ipynb in the submission")
    if mine:
        found.notes.append("not graded: " + ", ".join(b.shown for b in mine[:5]))
    for b in foreign[:3]:
        found.notes.append(
            f"not graded: {b.shown} (a notebook of {_which_assignment(b.ids, known)})"
        )
    skipped = [d.name for f in cand.folders for d in f.iterdir() if d.is_dir() and d.name in others]
    if not found.files and skipped:
        found.notes.append(f"only other assignments' folders: {', '.join(sorted(skipped))}")


# ---------------------------------------------------------------------------------------------
# discover
# ---------------------------------------------------------------------------------------------


def discover(
    path: Path,
    assignment: str,
    notebook_names: list[str],
    workdir: Path,
    *,
    roster=None,
    known: dict[str, set[str]] | None = None,
    zip_timezone_note: str = "local time",
) -> Discovery:
    """Find each student's notebooks under ``path`` (a folder or a zip); account for the rest.

    ``roster`` (a :class:`~ddglib.course.roster.Roster`) maps names to student ids and decides
    who is a student; without one, an entry's name must be a student id itself. ``known`` maps
    each assignment of the course to its grade ids (to recognise notebooks). Raises
    :class:`CourseError` when ``path`` does not exist or holds nothing at all.
    """
    path = Path(path)
    workdir = Path(workdir)
    known = dict(known or {})
    known.setdefault(assignment, set())
    if not path.exists():
        raise CourseError(f"submissions folder {path} does not exist")
    budget = _Budget()
    bad_entries: list[tuple[str, str]] = []
    zip_times: dict[Path, datetime] = {}
    counter = [0]

    def unzip(zpath: Path, label: str) -> tuple[Path | None, str, list]:
        counter[0] += 1
        dest = workdir / "unzipped" / f"{counter[0]:04d}"
        try:
            dest, bad, times = unpack(zpath, dest, budget)
        except CourseError as err:
            if counter[0] == 1 and zpath == path:
                raise
            return None, str(err), []
        for rel, when in times.items():
            zip_times[dest.joinpath(*PurePosixPath(rel).parts)] = when
        problem = "; ".join(why for _, why in bad[:3])
        return dest, problem, bad

    if path.is_file():
        if not zipfile.is_zipfile(path):
            raise CourseError(f"{path} is neither a folder of submissions nor a zip file")
        top, _, bad_entries = unzip(path, path.name)
        label = f"{path.name}:"
    else:
        top, label = path, ""
    root, label = _descend(top, assignment, label)

    candidates: list[_Candidate] = []
    unmatched: list[Unmatched] = []
    for entry in _entries(root):
        folder = entry.is_dir() and not entry.is_symlink()
        cand, um = _classify(entry, label + entry.name + ("/" if folder else ""), assignment, unzip)
        if um is not None:
            unmatched.append(um)
        if cand is not None:
            cand.labels, cand.name = [cand.label], entry.name
            candidates.append(cand)
    # a bad entry of the class zip belongs to the student whose entry holds it
    root_rel = root.relative_to(top) if path.is_file() else None
    for name, why in bad_entries:
        parts = PurePosixPath(name.replace("\\", "/")).parts
        if root_rel is not None and parts[: len(root_rel.parts)] == root_rel.parts:
            parts = parts[len(root_rel.parts) :]
        owner = next((c for c in candidates if parts and c.name == parts[0]), None)
        if owner is not None:
            owner.problem = owner.problem or why
        else:
            unmatched.append(Unmatched(f"{path.name}:{name}", why))

    # Canvas and Moodle spread one student over several flat files: one candidate each
    merged: dict[tuple, _Candidate] = {}
    singles = []
    for c in candidates:
        if c.kind in ("canvas", "moodle") and c.files:
            k = (c.kind, c.key, c.lms_id, *c.alt)
            if k in merged:
                merged[k].files.update(c.files)
                merged[k].labels.append(c.label)
                merged[k].notes += [n for n in c.notes if n not in merged[k].notes]
                continue
            merged[k] = c
        singles.append(c)
    candidates = singles

    # who is it?
    owners: dict[str, list[_Candidate]] = {}
    for c in candidates:
        sid, why = _student_of(c, roster)
        if sid is None:
            unmatched += [Unmatched(lbl, why) for lbl in c.labels]
            continue
        owners.setdefault(sid, []).append(c)

    found: list[Found] = []
    for sid in sorted(owners):
        group = owners[sid]
        for c in group:
            if c.timestamp is None:
                _zip_time(c, zip_times, zip_timezone_note)
        group.sort(
            key=lambda c: (c.timestamp is not None, c.timestamp or datetime.min, c.label),
            reverse=True,
        )
        chosen, rest = group[0], group[1:]
        for c in rest:
            why = (
                f"an earlier submission of {sid}: {chosen.label} (handed in later) was graded"
                if c.timestamp and chosen.timestamp and c.timestamp < chosen.timestamp
                else f"another submission of {sid}: {chosen.label} was graded"
            )
            unmatched += [Unmatched(lbl, why) for lbl in c.labels]
        f = Found(
            student_id=sid,
            folder=chosen.folders[0] if chosen.folders else None,
            entries=list(chosen.labels),
            timestamp=chosen.timestamp,
            timestamp_source=chosen.timestamp_source,
            notes=list(chosen.notes),
            problem=chosen.problem,
        )
        if not f.problem:
            _assign_notebooks(chosen, f, assignment, notebook_names, known)
        if rest and not f.problem:
            f.notes.append(f"{len(rest)} other submission(s) not graded (see the unmatched report)")
        found.append(f)
    if not found and not unmatched:
        raise CourseError(
            f"no student folders in {path}: expected one folder per student, named by the "
            f"student id, holding {', '.join(n + '.ipynb' for n in notebook_names)} (or an LMS "
            "download, or nbgrader's submitted/ or inbound/ folder)"
        )
    return Discovery(found, unmatched, [], root)


def _student_of(c: _Candidate, roster) -> tuple[str | None, str]:
    what = {
        "folder": "the folder",
        "zip": "the zip",
        "exchange": "the exchange submission of",
        "moodle": "the Moodle submission of",
        "canvas": "the Canvas submission of",
        "notebook": "the notebook",
    }[c.kind]
    who = f"{what} {c.key!r}" + (f" (LMS id {c.lms_id})" if c.lms_id else "")
    if _CONTROL.search(c.key):
        return None, f"{who}: the name contains a control character (not a usable name)"
    if roster is not None:
        names = [c.key, *c.alt]
        if c.kind == "notebook" and "_" in c.key:
            names.append(c.key.split("_")[0])
        sid, why = roster.match(*names, lms_id=c.lms_id)
        return (sid, "") if sid else (None, f"{who} {why}")
    if c.kind in ("moodle", "canvas"):
        return None, (
            f"{who}: LMS downloads name students by name and LMS id; give --roster to map "
            "them to student ids"
        )
    if c.kind == "notebook":
        return None, (
            "a notebook lying directly in the submissions folder: whose is it? Put it in a folder "
            "named by the student id, or give --roster"
        )
    why = id_problem(c.key)
    if why:
        return None, f"{why}; map it to a student with --roster"
    return c.key, ""


def _zip_time(c: _Candidate, zip_times: dict[Path, datetime], zone_note: str) -> None:
    """The time an LMS zip records for the candidate's notebook files (read as local time)."""
    from .deadlines import parse_time

    if c.kind not in ("moodle", "canvas"):
        return
    times = [
        t
        for p, t in zip_times.items()
        if p.suffix == ".ipynb" and (p in c.files or any(p.is_relative_to(f) for f in c.folders))
    ]
    if times:
        latest = max(times)
        c.timestamp = parse_time(latest.isoformat(sep=" "))
        c.timestamp_source = f"the zip's file time ({zone_note})"
