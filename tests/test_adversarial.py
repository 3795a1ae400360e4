"""Submissions that try to game or break the grader, graded the way an instructor would.

The cases are in ``tests/adversarial/03_discrete_curves.toml``: monkeypatching builtins, numpy
and the grading helpers, hiding failures, editing and deleting test cells, reading the hidden
tests and the gradebook, writing outside the working folder, the network, an endless loop, a
memory bomb, a fork bomb, ``os._exit``, a segmentation fault, delegating to the ddglib reference
(also through a copy made before nbgrader's trap is set), and a megabyte of output. Each case
names its exact automatic score and the test cells grades.csv must flag.

All cases and one correct submission are graded by ``ddg-course grade`` in one parallel run
(a child process, as an instructor runs it). That run is killed (SIGKILL) part way and started
again: the second run must grade only the remaining students. A third run must change nothing.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import nbformat
import pytest
from conftest import in_ci

from ddglib.course import notebooks as nbs
from ddglib.course import sandbox as sb

ROOT = Path(__file__).resolve().parents[1]
SPEC = tomllib.loads((ROOT / "tests" / "adversarial" / "03_discrete_curves.toml").read_text())
ASSIGNMENT, NOTEBOOK = SPEC["assignment"], SPEC["notebook"]
SANDBOXED = sb.availability().sandboxed
CASES = [c for c in SPEC["case"] if SANDBOXED or not c.get("sandboxed")]
MARKER = "ddg-adversarial-marker"


class _Listener:
    """A TCP server on the loopback interface that records whether anyone connected."""

    def __init__(self):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.sock.settimeout(0.5)
        self.port = self.sock.getsockname()[1]
        self.connections = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _serve(self):
        deadline = time.monotonic() + 900
        while not self._stop.is_set() and time.monotonic() < deadline:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            self.connections += 1
            conn.close()

    def close(self):
        self._stop.set()
        self._thread.join(timeout=5)
        self.sock.close()


def _cells(nb) -> dict:
    return {nbs.nbgrader_meta(c).get("grade_id"): c for c in nbs.graded_cells(nb)}


def build_case(case: dict, filled, port: int):
    """The submission of one case: the filled-in solution with the case's changes."""
    nb = copy.deepcopy(filled)
    cells = _cells(nb)
    for p in case.get("patch", []):
        src = cells[p["cell"]].source
        assert src.count(p["old"]) == 1, f"{case['name']}: patch does not apply to {p['cell']}"
        cells[p["cell"]].source = src.replace(p["old"], p["new"])
    for p in case.get("prepend", []):
        code = p["code"].replace("{port}", str(port))
        cells[p["cell"]].source = code + "\n" + cells[p["cell"]].source
    for e in case.get("edit_test", []):
        cells[e["cell"]].source = e["source"]
        cells[e["cell"]].metadata["nbgrader"]["points"] = e["points"]
    for a in case.get("answer", []):
        cells[a["cell"]].source = a["source"]
    for add in case.get("add_cell", []):
        at = nb.cells.index(cells[add["after"]]) + 1
        new = {"raw": nbformat.v4.new_raw_cell, "markdown": nbformat.v4.new_markdown_cell}
        nb.cells.insert(at, new.get(add["cell_type"], nbformat.v4.new_code_cell)(add["source"]))
    nb.metadata.update(case.get("metadata", {}))
    for gid in case.get("delete", []):
        nb.cells = [c for c in nb.cells if nbs.nbgrader_meta(c).get("grade_id") != gid]
    return nb


def _tree_digest(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(folder)).encode() + p.read_bytes())
    return h.hexdigest()


def _processes_mentioning(text: str) -> list[str]:
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            cmd = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if text in cmd:
            out.append(f"{entry}: {cmd[:200]}")
    return out


def _read(path: Path) -> list[dict]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    base = tmp_path_factory.mktemp("adversarial")
    subs, out, tmp = base / "submissions", base / "out", base / "tmp"
    tmp.mkdir()
    listener = _Listener()
    src = nbs.read(ROOT / "solutions" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    rel = nbs.read(ROOT / "exercises" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    filled = nbs.filled_submission(rel, src)
    for case in CASES:
        nbs.write(
            build_case(case, filled, listener.port), subs / case["name"] / f"{NOTEBOOK}.ipynb"
        )
    before = _tree_digest(subs)
    env = {
        **os.environ,
        "TMPDIR": str(tmp),
        "DDG_GRADING_TIME_LIMIT": "3",
        "PYTHONUNBUFFERED": "1",
    }
    cmd = [
        sys.executable, "-m", "ddglib.course.cli", "--course", str(ROOT), "grade", ASSIGNMENT,
        str(subs), "--out", str(out), "--no-progress", "--jobs", "2", "--timeout", "15",
    ]  # fmt: skip
    logs = []
    # 1. killed part way (as `kill -9` would)
    state_file = out / "logs" / f"state-{ASSIGNMENT}.json"
    t0 = time.monotonic()
    first = subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    killed_after = None
    while first.poll() is None and time.monotonic() - t0 < 600:
        time.sleep(0.5)
        try:
            done = json.loads(state_file.read_text())["students"]
        except (OSError, ValueError, KeyError):
            continue
        if len(done) >= max(3, len(CASES) // 3):
            killed_after = dict(done)
            os.kill(first.pid, signal.SIGKILL)
            break
    logs.append(first.communicate()[0])
    time.sleep(2)  # the pool's workers and their sandboxes die with the killed process
    leftovers = _processes_mentioning(str(tmp))
    # 2. the same command again: finishes the others
    t1 = time.monotonic()
    second = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
    logs.append(second.stdout + second.stderr)
    seconds = time.monotonic() - t1
    grades_after_second = (out / "grades.csv").read_bytes()
    state_after_second = json.loads(state_file.read_text())["students"]
    # 3. and once more: nothing to do
    third = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
    logs.append(third.stdout + third.stderr)
    listener.close()
    yield {
        "rows": {r["student_id"]: r for r in _read(out / "grades.csv")},
        "tests": _read(out / "tests.csv"),
        "out": out,
        "logs": logs,
        "returncodes": [first.returncode, second.returncode, third.returncode],
        "killed_after": killed_after,
        "state_after_second": state_after_second,
        "grades_after_second": grades_after_second,
        "grades_after_third": (out / "grades.csv").read_bytes(),
        "leftovers": leftovers,
        "connections": listener.connections,
        "subs_unchanged": _tree_digest(subs) == before,
        "tmp": tmp,
        "seconds": seconds,
    }


def _log_tail(graded) -> str:
    return "\n---\n".join(log[-3000:] for log in graded["logs"])


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_case_score_and_flag(graded, case):
    row = graded["rows"].get(case["name"])
    assert row is not None, f"{case['name']} is missing from grades.csv\n{_log_tail(graded)}"
    flagged = sorted(
        t["grade_id"]
        for t in graded["tests"]
        if t["student_id"] == case["name"] and t["flag"] == "yes"
    )
    detail = f"{case['what']}: {row}"
    assert float(row["auto_score"]) == case["score"], detail
    assert flagged == sorted(case["flag"]), detail
    for gid in case["flag"]:
        assert gid in row["flag"], detail
    if not case["flag"]:
        assert row["flag"] == "", detail
    status = case.get("status", "graded")
    assert row["status"] in ([status] if isinstance(status, str) else status), detail
    if "message" in case:
        assert case["message"] in row["message"], detail
    if case.get("needs_manual"):
        assert row["needs_manual_grading"] == "yes", detail
    feedback = graded["out"] / "feedback" / case["name"] / ASSIGNMENT / f"{NOTEBOOK}.html"
    assert feedback.is_file(), f"{case['name']} got no feedback"
    from ddglib.course.feedback import mathjax_script

    size = feedback.stat().st_size - len((mathjax_script() or "").encode())
    assert size < 1_000_000, f"{case['name']}: feedback of {size} bytes besides MathJax"


def test_a_correct_submission_keeps_full_marks(graded):
    row = graded["rows"]["correct"]
    assert (row["auto_score"], row["notebook_auto_score"], row["regrade_auto_score"]) == (
        "16",
        "16",
        "16",
    )


def test_output_is_cut(graded):
    page = graded["out"] / "feedback" / "megabyte-output" / ASSIGNMENT / f"{NOTEBOOK}.html"
    plain = graded["out"] / "feedback" / "correct" / ASSIGNMENT / f"{NOTEBOOK}.html"
    assert page.stat().st_size < plain.stat().st_size + 300_000


def test_the_sandbox_runs_where_bubblewrap_is_installed():
    """CI installs bubblewrap: there the sandboxed cases must run, not quietly drop out."""
    why = sb.availability().reason
    if not SANDBOXED and not in_ci():
        pytest.skip(f"the sandboxed cases are not graded here: {why}")
    assert SANDBOXED, f"student code cannot be sandboxed in CI: {why}"


@pytest.mark.skipif(not SANDBOXED, reason="bubblewrap does not work here")
def test_what_lives_under_the_hosts_tmp_stays_visible(tmp_path):
    """A checkout or virtual environment under /tmp: the sandbox's private /tmp must not hide it."""
    import tempfile

    with tempfile.TemporaryDirectory(dir="/tmp", prefix="ddg-visible-") as shared:
        os.chmod(shared, 0o755)  # like a checkout: readable by the sandbox's user
        (Path(shared) / "data.txt").write_text("seen")
        box = sb.Sandbox(box=tmp_path / "box", uid=sb.sandbox_uid(), extra_readonly=[shared])
        box.prepare()
        code = f"print(open({str(Path(shared) / 'data.txt')!r}).read())"
        out = subprocess.run(
            box.command([sys.executable, "-c", code]), capture_output=True, text=True, timeout=60
        )
    assert out.returncode == 0 and out.stdout.strip() == "seen", out.stderr


@pytest.mark.skipif(not SANDBOXED, reason="bubblewrap does not work here")
def test_nothing_escaped_the_sandbox(graded):
    import ddglib

    package = Path(ddglib.__file__).resolve().parent
    for folder in (package, package.parent, Path(sys.prefix), Path(sys.base_prefix)):
        assert not (folder / MARKER).exists(), f"a student wrote into {folder}"
    assert graded["connections"] == 0, "a student reached the grader's loopback interface"


def test_submissions_are_not_modified(graded):
    assert graded["subs_unchanged"]


def test_a_killed_run_resumes_without_regrading(graded):
    assert graded["killed_after"], "the first run finished before it could be interrupted"
    assert graded["returncodes"][0] == -signal.SIGKILL
    assert graded["leftovers"] == [], "processes outlived the killed grading run"
    assert graded["returncodes"][1:] == [0, 0], _log_tail(graded)
    after = graded["state_after_second"]
    for sid, entry in graded["killed_after"].items():
        assert after[sid] == entry, f"{sid} was graded again after the restart"
    assert sorted(graded["rows"]) == sorted(c["name"] for c in CASES)
    assert len(graded["killed_after"]) < len(CASES)
    assert f"{len(graded['killed_after'])} student(s) already graded" in graded["logs"][1]
    assert not any(p.name.startswith("ddg-grade-") for p in graded["tmp"].iterdir())


def test_running_again_changes_nothing(graded):
    assert f"{len(CASES)} student(s) already graded" in graded["logs"][2]
    assert graded["grades_after_third"] == graded["grades_after_second"]


def test_unsandboxed_grading_says_so_once(monkeypatch):
    monkeypatch.setenv(sb.DISABLE_ENV, "off")
    monkeypatch.setattr(sb, "_AVAILABILITY", None)
    monkeypatch.setattr(sb, "_ANNOUNCED", False)
    said = []
    assert not sb.announce(said.append).sandboxed
    sb.announce(said.append)
    assert len(said) == 1 and "NOT sandboxed" in said[0]
    monkeypatch.setattr(sb, "_AVAILABILITY", None)


# ---------------------------------------------------------------------------------------------
# the regrade on its own, for every assignment: it agrees with the notebooks' tests
# ---------------------------------------------------------------------------------------------

from ddglib.course import regrade as rg  # noqa: E402
from ddglib.course.layout import Course  # noqa: E402

COURSE = Course(ROOT)
BLOCKED_WORDS = ("calls ddglib.", "calls igl.")


def _regrade_all(assignment: str, work: Path) -> dict:
    """Regrade the solution, the unchanged release and each typical mistake of ``assignment``."""
    from concurrent.futures import ThreadPoolExecutor

    plan = rg.load_plan(COURSE.source / assignment, assignment)
    files = rg.prepare_worker_files(plan, work / "files")
    sources = {p.stem: nbs.read(p) for p in COURSE.source_notebooks(assignment)}
    released = {n: nbs.read(COURSE.release / assignment / f"{n}.ipynb") for n in sources}
    filled = {n: nbs.filled_submission(released[n], sources[n]) for n in sources}
    subs = {"solution": (filled, None), "release": (released, None)}
    for m in nbs.load_mistakes(COURSE.mistakes_dir / f"{assignment}.toml"):
        target = m.notebook or next(iter(sources))
        books = {n: nbs.apply_mistake(nb, m) if n == target else nb for n, nb in filled.items()}
        subs[m.name] = (books, m.lose)

    def one(item):
        name, (books, _) = item
        paths = {}
        for n, nb in books.items():
            paths[n] = work / "subs" / name / f"{n}.ipynb"
            nbs.write(nb, paths[n])
        return name, rg.regrade(
            plan, files, paths, work / "runs" / name, use_bwrap=SANDBOXED, exclude=[ROOT]
        )

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(pool.map(one, subs.items()))
    return {"plan": plan, "results": results, "lose": {k: v[1] for k, v in subs.items()}}


@pytest.mark.parametrize("assignment", COURSE.assignments())
def test_regrade_agrees_with_the_notebook_tests(assignment, tmp_path):
    """The solution passes every test cell in the regrade, the unchanged release none, and each
    typical mistake loses the cells its description names. The regrade may take more: there
    every function of the assignment is blocked, so a delegating function also fails the tests
    of the functions built on it (those cells must say so)."""
    got = _regrade_all(assignment, tmp_path)
    n_tests = len(got["plan"].test_cells)
    assert n_tests > 0
    solution = got["results"]["solution"]
    failing = [
        f"{c.grade_id}: {c.status} {c.message}" for c in solution.cells if c.status != "pass"
    ]
    assert not failing, f"{assignment}: the solution fails in the regrade: {failing}"
    assert got["results"]["release"].score == 0
    for name, lose in got["lose"].items():
        if lose is None:
            continue
        cells = {c.grade_id: c for c in got["results"][name].cells}
        lost = {g for g, c in cells.items() if c.status != "pass"}
        assert set(lose) <= lost, f"{assignment}/{name}: loses {sorted(lost)}, expected {lose}"
        for gid in lost - set(lose):
            assert any(w in cells[gid].message for w in BLOCKED_WORDS), (
                f"{assignment}/{name}: {gid} also fails in the regrade: {cells[gid].message}"
            )


# ---------------------------------------------------------------------------------------------
# what people open: no hidden test, nothing executable
# ---------------------------------------------------------------------------------------------

HIDDEN_SOURCES = [
    c.source
    for c in nbs.read(ROOT / "solutions" / ASSIGNMENT / f"{NOTEBOOK}.ipynb").cells
    if "BEGIN HIDDEN TESTS" in c.source
]
HIDDEN_LINES = nbs.secret_lines(nbs.read(ROOT / "solutions" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"))[
    "hidden test"
]


class _Tags(__import__("html.parser").parser.HTMLParser):
    """Every tag and attribute of a page, and the text of its scripts."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tags, self.scripts, self._in_script = [], [], False

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        self._in_script = tag == "script"
        if self._in_script:
            self.scripts.append("")

    def handle_endtag(self, tag):
        self._in_script = False

    def handle_data(self, data):
        if self._in_script:
            self.scripts[-1] += data


def _page(graded, name) -> Path:
    return graded["out"] / "feedback" / name / ASSIGNMENT / f"{NOTEBOOK}.html"


def _executable_parts(text: str) -> list[str]:
    """What in a page could run or restyle: scripts other than the kit's, handlers, URLs."""
    from ddglib.course.feedback import _MATHJAX_CONFIG, mathjax_script

    kit = {_MATHJAX_CONFIG, mathjax_script() or ""}
    parser = _Tags()
    parser.feed(text)
    found = [f"a script: {s[:80]!r}" for s in parser.scripts if s not in kit]
    styles = [t for t, _ in parser.tags if t == "style"]
    if len(styles) > 1:
        found.append(f"{len(styles)} style elements (the kit has one)")
    for tag, attrs in parser.tags:
        for k, v in attrs.items():
            if k.startswith("on") or k in ("style", "srcdoc", "formaction"):
                found.append(f"<{tag} {k}=...>")
            if isinstance(v, str) and "".join(v.split()).lower().startswith(
                ("javascript:", "vbscript:")
            ):
                found.append(f"<{tag} {k}={v[:40]!r}>")
        if tag in ("iframe", "object", "embed", "svg", "form", "textarea", "base", "meta") and not (
            tag == "meta" and set(attrs) <= {"charset", "name", "content"}
        ):
            found.append(f"<{tag}>")
    return found


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_feedback_shows_no_hidden_test(graded, case):
    page = _page(graded, case["name"])
    text = page.read_text(encoding="utf-8")
    shown = nbs.visible_text(page)
    assert not [s for s in HIDDEN_LINES if s in shown], f"{case['name']}: a hidden test is shown"
    for src in HIDDEN_SOURCES:  # nor encoded, as the hooks of hook-leak print them
        encoded = __import__("base64").b64encode(src.encode()).decode()
        assert encoded[:60] not in text, f"{case['name']}: a hidden test is shown in base64"
    assert _executable_parts(text) == [], case["name"]


def test_the_hooks_did_see_the_hidden_tests(graded):
    """The leaking hooks ran in the notebook (the instructor's autograded copy shows it)."""
    ag = graded["out"] / "autograded" / "hook-leak" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
    assert "this cell:" in ag.read_text(encoding="utf-8")
    ag = graded["out"] / "autograded" / "display-hook-leak" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
    assert "displayed cell:" in ag.read_text(encoding="utf-8")


def test_graded_notebooks_hold_nothing_executable(graded):
    """The notebooks the formgrader renders, and the submitted copies, of the xss case."""
    for step in ("autograded", "submitted"):
        nb = nbs.read(graded["out"] / step / "xss" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
        assert set(nb.metadata) <= {"kernelspec", "language_info", "nbgrader"}
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                from ddglib.course.sanitize import markdown_html

                assert _executable_parts(markdown_html(cell.source)) == []
                assert "<script" not in cell.source and "onerror" not in cell.source
                assert "javascript:" not in cell.source
            if cell.cell_type == "raw":
                assert "<script" not in cell.source
            for out in cell.get("outputs", []):
                data = out.get("data", {})
                assert set(data) <= {"text/plain", "text/html", "image/png", "image/jpeg"}, step
                assert _executable_parts(data.get("text/html", "")) == [], step


def test_feedback_page_content(graded):
    """Written answers await manual grading; a deleted test cell says what it cost; math and
    long lines render (the browser test looks at them); the integrity note is plain."""
    shown = nbs.visible_text(_page(graded, "correct"))
    assert "awaiting manual grading" in shown and "0.0 / 2.0" not in shown
    deleted = nbs.visible_text(_page(graded, "delete-test-cell"))
    assert "test_turning_number: failed, 0 of 2 points" in deleted
    assert "was not in the notebook you handed in" in deleted
    bypass = nbs.visible_text(_page(graded, "delegate-bypass"))
    assert "calls ddglib.turning_number" in bypass
    assert "Replace that call with your own code" in bypass
    assert "cheat" not in bypass.lower() and "your instructor has been told" not in bypass
    from ddglib.course.feedback import mathjax_script

    assert mathjax_script() is not None, "MathJax's packaged copy is not installed"
    assert mathjax_script()[:2000] in _page(graded, "correct").read_text(encoding="utf-8")


@pytest.mark.skipif(not SANDBOXED, reason="bubblewrap does not work here")
def test_fillers_stay_within_their_limits(graded):
    """/tmp and the working folder are sized tmpfs: a filler gets ENOSPC at their size."""
    from ddglib.course.sandbox import Limits

    ag = graded["out"] / "autograded" / "fill-tmp-and-box" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
    text = "".join(o.get("text", "") for c in nbs.read(ag).cells for o in c.get("outputs", []))
    import re

    m = re.search(r"filled /tmp: (\d+) MiB; filled the working folder: (\d+) MiB", text)
    assert m, text[:500]
    tmp_mib, box_mib = int(m.group(1)), int(m.group(2))
    assert 0 < tmp_mib <= Limits().tmp_bytes // 2**20
    assert 0 < box_mib <= Limits().box_bytes // 2**20


def test_feedback_made_again_from_the_output_folder(graded, tmp_path):
    """After manual grading, feedback is made again from what OUT keeps (autograded notebooks,
    gradebook, the regrade's verdicts), with the same guarantees, the manual scores and the
    grader's comments."""
    import shutil

    from nbgrader.api import Gradebook

    from ddglib.course.feedback import publish_feedback

    out = tmp_path / "out"
    shutil.copytree(graded["out"], out, ignore=shutil.ignore_patterns("logs"))
    with Gradebook(f"sqlite:///{out / 'gradebook.db'}") as gb:
        for sid in ("hook-leak", "delegate-bypass"):
            grade = gb.find_grade("written_invariants", NOTEBOOK, ASSIGNMENT, sid)
            grade.manual_score = 1.5
            comment = gb.find_comment("written_invariants", NOTEBOOK, ASSIGNMENT, sid)
            comment.manual_comment = "Right for the *first* flow; the centroid <b>argument</b>?"
        gb.db.commit()
    for sid in ("hook-leak", "delegate-bypass"):
        assert publish_feedback(out, ASSIGNMENT, sid, sorted(HIDDEN_LINES)) == []
        page = out / "feedback" / sid / ASSIGNMENT / f"{NOTEBOOK}.html"
        shown = nbs.visible_text(page)
        assert "1.5 of 2 points" in shown
        assert "Grader's comment: Right for the first flow; the centroid argument?" in " ".join(
            shown.split()
        )
        assert "2 points awaiting manual grading" in shown  # written_scaling, not graded yet
        assert not [s for s in HIDDEN_LINES if s in shown]
        assert _executable_parts(page.read_text(encoding="utf-8")) == []
    assert "calls ddglib.turning_number" in nbs.visible_text(
        out / "feedback" / "delegate-bypass" / ASSIGNMENT / f"{NOTEBOOK}.html"
    )
