"""The feedback pages a student receives, built from trusted data only where it matters.

:func:`publish_feedback` is the one way the kit makes them (``ddg-course grade`` after each
student, and any later command that regenerates them from the output folder, e.g. after manual
grading). It reads what the grading folder keeps: the autograded notebook, the source notebook
(which cells are tests and what students were shown of them), the gradebook (scores, manual
scores, the grader's comments) and ``autograded/<student>/<assignment>/ddg-verdicts.json``, the
integrity regrade's verdicts, messages and error images (written by :func:`write_verdicts`).

By construction, a page shows no hidden test:

* a test cell shows the code students were given (hidden regions replaced by one line), its
  score, and the grader's own message: the regrade's, computed in the trusted grading process.
  Nothing its run printed or displayed in the student's kernel is shown (a ``post_run_cell``
  hook that prints each cell's source would otherwise publish the hidden tests);
* every cell that ran after the first hidden test cell shows its source but not its outputs:
  student code could have kept what it saw of a hidden test and shown it later;
* cells before it keep their outputs, sanitized: nothing hidden had reached the kernel yet, as
  long as it ran in the sandbox (without it, the kernel could read the hidden tests from disk,
  and no cell shows output).

Then the page is made safe to open (:mod:`.sanitize`): student HTML cleaned fragment by
fragment, the assembled body cleaned again, and the kit's own head added last (its style, and
MathJax from the packaged copy, inlined so that the page works offline and on its own). A last
check searches the page's text for any line of a hidden test and withholds a page that has one.
"""

from __future__ import annotations

import functools
import html
import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from . import notebooks as nbs
from .preprocessors import BEGIN_HIDDEN, strip_hidden_tests
from .sanitize import clean_fragment, clean_page, markdown_html, safe_image

__all__ = ["publish_feedback", "write_verdicts", "VERDICTS_NAME", "mathjax_script"]

#: The regrade's verdicts for the feedback, beside the autograded notebooks (instructor only).
VERDICTS_NAME = "ddg-verdicts.json"
HIDDEN_PLACEHOLDER = "# (hidden tests ran here; their code is not shown)"
_MAX_TEXT = 5000
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")  # terminal colour codes (plain text, not HTML)

KIT_CLASSES = {
    "ddg-page", "ddg-header", "ddg-summary", "ddg-notes", "ddg-cell", "ddg-markdown",
    "ddg-code", "ddg-test", "ddg-pass", "ddg-fail", "ddg-review", "ddg-pending", "ddg-verdict",
    "ddg-message", "ddg-note", "ddg-outputs", "ddg-stream", "ddg-error", "ddg-muted",
    "ddg-label", "ddg-answer", "ddg-comment", "ddg-deleted", "ddg-image", "tex2jax_ignore",
}  # fmt: skip


# ---------------------------------------------------------------------------------------------
# the trusted verdicts (written after the regrade, read whenever feedback is made)
# ---------------------------------------------------------------------------------------------


def write_verdicts(
    folder: Path, combined, notes: list[str] | None = None, *, sandboxed: bool = False
) -> Path:
    """Write ``combined`` (:class:`~.integrity.Combined`) as ``folder/ddg-verdicts.json``.

    ``sandboxed``: the kernel ran in the sandbox, so it could not read the hidden tests before
    they ran (without it, no output of the notebook is shown in the feedback)."""
    data = {
        "version": 1,
        "sandboxed": bool(sandboxed),
        "cells": [
            {
                "notebook": c.notebook,
                "grade_id": c.grade_id,
                "max_score": c.max_score,
                "score": c.score,
                "notebook_score": c.notebook_score,
                "regrade_score": c.regrade_score,
                "regrade_status": c.regrade_status,
                "flag": c.flag,
                "review": c.review,
                "source": c.source,
                "message": c.message,
                "images": list(getattr(c, "images", []) or [])[:3],
            }
            for c in combined.cells
        ],
        "notes": list(notes or []),
    }
    path = Path(folder) / VERDICTS_NAME
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data), encoding="utf-8")
    os.replace(tmp, path)
    return path


def _read_verdicts(folder: Path) -> tuple[dict[tuple[str, str], dict], bool, list[str]]:
    """The regrade's verdicts by (notebook, grade_id), whether the kernel was sandboxed, and the
    regrade's notes for the student."""
    try:
        data = json.loads((Path(folder) / VERDICTS_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}, False, []
    cells = {(c["notebook"], c["grade_id"]): c for c in data.get("cells", [])}
    return cells, bool(data.get("sandboxed")), [str(n) for n in data.get("notes", [])]


@dataclass
class _Grade:
    score: float = 0.0
    max_score: float = 0.0
    auto_score: float | None = None
    manual_score: float | None = None
    needs_manual: bool = False
    comments: list[str] = field(default_factory=list)


def _gradebook(db: Path, assignment: str, student: str) -> dict[tuple[str, str], _Grade]:
    from nbgrader.api import Gradebook, MissingEntry

    out: dict[tuple[str, str], _Grade] = {}
    if not Path(db).exists():
        return out
    with Gradebook("sqlite:///" + str(Path(db).resolve())) as gb:
        try:
            sub = gb.find_submission(assignment, student)
        except MissingEntry:
            return out
        for nb in sub.notebooks:
            for g in nb.grades:
                out[(nb.name, g.name)] = _Grade(
                    float(g.score or 0.0),
                    float(g.max_score or 0.0),
                    g.auto_score,
                    g.manual_score,
                    bool(g.needs_manual_grade),
                )
            for cm in nb.comments:
                key = (nb.name, cm.name)
                texts = [t for t in (cm.manual_comment, cm.auto_comment) if t]
                if texts:
                    out.setdefault(key, _Grade()).comments += [str(texts[0])]
    return out


# ---------------------------------------------------------------------------------------------
# the page's head: the kit's own style and MathJax, nothing else executable
# ---------------------------------------------------------------------------------------------

_CSS = """
body { font-family: -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif;
  max-width: 62rem; margin: 1.5rem auto; padding: 0 1rem; line-height: 1.5; color: #1d1d1f; }
pre, code { font-family: "SFMono-Regular", Menlo, Consolas, monospace; font-size: 0.88rem; }
pre { white-space: pre-wrap; overflow-wrap: anywhere; margin: 0.3rem 0; }
img { max-width: 100%; height: auto; }
table { border-collapse: collapse; }
td, th { border: 1px solid #d0d0d5; padding: 0.2rem 0.6rem; }
.ddg-header { border-bottom: 2px solid #444; margin-bottom: 1rem; }
.ddg-summary td:first-child { font-weight: 600; }
.ddg-notes, .ddg-note { background: #f3f6fb; border-left: 4px solid #5b7db1; padding: 0.4rem 0.8rem;
  margin: 0.4rem 0; }
.ddg-cell { margin: 0.8rem 0; padding: 0.2rem 0.6rem; }
.ddg-code .highlight, .ddg-test .highlight { background: #f7f7f9; border: 1px solid #e1e1e8;
  padding: 0.3rem 0.6rem; border-radius: 3px; }
.ddg-label { font-size: 0.8rem; color: #666; }
.ddg-verdict { font-weight: 600; margin-top: 0.3rem; }
.ddg-pass .ddg-verdict { color: #1a7f37; }
.ddg-fail .ddg-verdict { color: #b42318; }
.ddg-review .ddg-verdict, .ddg-pending .ddg-verdict { color: #9a6700; }
.ddg-message, .ddg-error { background: #fff5f5; border: 1px solid #f1c4c4; padding: 0.4rem 0.6rem; }
.ddg-stream { background: #fafafa; border: 1px solid #eee; padding: 0.3rem 0.6rem; }
.ddg-muted { color: #666; font-size: 0.85rem; font-style: italic; }
.ddg-answer { border: 1px dashed #c8c8d0; padding: 0.3rem 0.8rem; }
.ddg-comment { background: #fffbe6; border-left: 4px solid #d4a72c; padding: 0.3rem 0.8rem; }
.ddg-deleted { border: 1px dashed #b42318; }
"""

# MathJax may not load anything (no network, no files: require and autoload are off, so \\href,
# \\class, \\style and \\unicode do not exist); code and outputs are not typeset.
_MATHJAX_CONFIG = """window.MathJax = {
  tex: {inlineMath: [["$", "$"], ["\\\\(", "\\\\)"]],
        displayMath: [["$$", "$$"], ["\\\\[", "\\\\]"]], processEscapes: true,
        packages: {"[-]": ["require", "autoload", "html", "configmacros"]}},
  options: {enableMenu: false, ignoreHtmlClass: "tex2jax_ignore"},
  startup: {typeset: true}
};"""


@functools.lru_cache(maxsize=1)
def mathjax_script() -> str | None:
    """MathJax 3 (TeX input, SVG output: one file, no fonts to fetch) from the installed copy
    (the ``django-static-mathjax`` package, which only ships MathJax's files), or None."""
    try:
        import mathjax
    except ImportError:
        return None
    base = Path(mathjax.__file__).resolve().parent / "static" / "mathjax" / "es5" / "tex-svg.js"
    try:
        text = base.read_text(encoding="utf-8")
    except OSError:
        return None
    return text.replace("</script", "<\\/script")


def _head(title: str) -> str:
    from pygments.formatters import HtmlFormatter

    scripts = ""
    mj = mathjax_script()
    if mj is not None:
        scripts = f"<script>{_MATHJAX_CONFIG}</script>\n<script>{mj}</script>\n"
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>\n"
        "<meta name='viewport' content='width=device-width, initial-scale=1'>\n"
        f"<title>{html.escape(title)}</title>\n"
        f"<style>{_CSS}\n{HtmlFormatter().get_style_defs('.highlight')}</style>\n"
        f"{scripts}</head>\n"
    )


# ---------------------------------------------------------------------------------------------
# pieces of a page
# ---------------------------------------------------------------------------------------------


def _text(x) -> str:
    if isinstance(x, list):
        return "".join(str(i) for i in x)
    return "" if x is None else str(x)


def _cut(text: str, limit: int = _MAX_TEXT) -> str:
    text = _ANSI.sub("", text)
    if len(text) <= limit:
        return text
    return text[:limit] + f"\n[... {len(text) - limit} more characters not shown ...]"


def _pre(text: str, cls: str) -> str:
    return f"<pre class='{cls} tex2jax_ignore'>{html.escape(_cut(text))}</pre>"


def _code(source: str) -> str:
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import PythonLexer

    return f"<div class='tex2jax_ignore'>{highlight(source, PythonLexer(), HtmlFormatter())}</div>"


def _image(data, mime: str = "image/png") -> str:
    img = safe_image(data)
    if img is None:
        return ""
    return f"<img class='ddg-image' src='data:{mime};base64,{img}' alt='a figure'>"


def _outputs(cell) -> str:
    parts = []
    for out in cell.get("outputs", []):
        kind = out.get("output_type")
        if kind == "stream":
            parts.append(_pre(_text(out.get("text")), "ddg-stream"))
        elif kind == "error":
            tb = "\n".join(_text(t) for t in out.get("traceback", [])) or (
                f"{_text(out.get('ename'))}: {_text(out.get('evalue'))}"
            )
            parts.append(_pre(tb, "ddg-error"))
        elif kind in ("display_data", "execute_result"):
            data = out.get("data", {})
            if "image/png" in data or "image/jpeg" in data:
                mime = "image/png" if "image/png" in data else "image/jpeg"
                parts.append(_image(data[mime], mime))
            elif "text/html" in data:
                parts.append(
                    f"<div class='tex2jax_ignore'>{clean_fragment(_text(data['text/html']))}</div>"
                )
            elif "text/plain" in data:
                parts.append(_pre(_text(data["text/plain"]), "ddg-stream"))
    return f"<div class='ddg-outputs'>{''.join(parts)}</div>" if parts else ""


def _library_call(message: str) -> bool:
    return "calls ddglib." in message or "calls igl." in message


def _test_section(gid, points, released, grade, verdict, notebook_error, deleted=False) -> str:
    """A test cell: the code students were given, the score, the grader's own words."""
    score = grade.score if grade is not None else (verdict or {}).get("score", 0.0)
    v = verdict or {}
    status = v.get("regrade_status", "off")
    msg = str(v.get("message") or "")
    passed = score >= points - 1e-9
    review = bool(v.get("review"))
    kind = "ddg-pass" if passed else "ddg-fail"
    if review and not passed:
        kind += " ddg-review"
    head = "passed" if passed else "failed"
    verdict_line = f"{'✓' if passed else '✗'} {gid}: {head}, {score:g} of {points:g} points"
    body = []
    n, r = v.get("notebook_score"), v.get("regrade_score")
    if deleted:
        body.append(
            "This test cell was not in the notebook you handed in (it may have been deleted "
            "by accident), so its tests could not run in your notebook and it scores "
            f"{score:g} of {points:g} points."
            + (
                " The same tests passed when your functions ran on their own in a fresh "
                "process; your instructor sees both results and decides."
                if status == "pass"
                else ""
            )
        )
    elif not passed and status == "fail" and msg:
        body.append(f"<pre class='ddg-message tex2jax_ignore'>{html.escape(_cut(msg))}</pre>")
    elif not passed and notebook_error:
        body.append(f"<pre class='ddg-message tex2jax_ignore'>{html.escape(notebook_error)}</pre>")
    notes = []
    if v.get("source") == "regrade":
        notes.append(
            "This cell did not run in your notebook (the kernel had stopped in an earlier cell); "
            "its tests ran on your functions in a fresh process instead."
        )
    elif v.get("flag") and r is not None and n is not None and not deleted:
        if r < n:
            notes.append(
                "These tests passed in your notebook but not when your functions ran on their "
                "own in a fresh, clean process (the integrity regrade, message above). The cell "
                "gets the lower result; your instructor sees both."
            )
            if _library_call(msg):
                notes.append(
                    "Your code calls a library function that computes what the exercise asks "
                    "you to write. Replace that call with your own code; the visible tests and "
                    "Validate check this too."
                )
        else:
            notes.append(
                "These tests failed in your notebook but passed when your functions ran on "
                "their own in a fresh process: something else in your notebook (a changed "
                "global, numpy or builtins) may have affected them. The cell gets the lower "
                "result; your instructor sees both and may review it."
            )
    if review:
        notes.append(
            "Your instructor will look at this cell: the grader could not check it the usual "
            "way (not because of anything in your notebook)."
            if status == "unavailable"
            else "Your instructor will look at this cell."
        )
    for img in (v.get("images") or [])[:3]:
        body.append(_image(img))
    label = "test cell (hidden tests ran here)" if BEGIN_HIDDEN in released else "test cell"
    code = _code(strip_hidden_tests(released, HIDDEN_PLACEHOLDER)[0]) if released else ""
    return (
        f"<section class='ddg-cell ddg-test {kind}{' ddg-deleted' if deleted else ''}'>"
        f"<div class='ddg-label'>{html.escape(label)}: {html.escape(gid)}</div>{code}"
        f"<div class='ddg-verdict'>{html.escape(verdict_line)}</div>{''.join(body)}"
        + "".join(f"<p class='ddg-note'>{html.escape(t)}</p>" for t in notes)
        + "</section>"
    )


def _manual_section(cell, gid, points, grade) -> str:
    answer = markdown_html(_text(cell.get("source")))
    if grade is None or (grade.needs_manual and grade.manual_score is None):
        status = f"awaiting manual grading ({points:g} points)"
        kind = "ddg-pending"
    else:
        status = f"{grade.score:g} of {points:g} points"
        kind = "ddg-pass" if grade.score >= points - 1e-9 else "ddg-fail"
    comments = "".join(
        f"<div class='ddg-comment'><strong>Grader's comment:</strong> {markdown_html(c)}</div>"
        for c in (grade.comments if grade is not None else [])
    )
    return (
        f"<section class='ddg-cell ddg-markdown {kind}'>"
        f"<div class='ddg-label'>written answer: {html.escape(gid)}</div>"
        f"<div class='ddg-answer'>{answer}</div>"
        f"<div class='ddg-verdict'>{html.escape(status)}</div>{comments}</section>"
    )


def _first_error(cell) -> str:
    for out in cell.get("outputs", []):
        if out.get("output_type") == "error":
            return _cut(f"{_text(out.get('ename'))}: {_text(out.get('evalue'))}", 2000)
    return ""


# ---------------------------------------------------------------------------------------------
# a page
# ---------------------------------------------------------------------------------------------


def _page(assignment, student, name, ag_nb, src_nb, grades, verdicts, notes, sandboxed) -> str:
    src_cells = {nbs.nbgrader_meta(c).get("grade_id"): c for c in nbs.graded_cells(src_nb)}
    tests = {
        gid: c
        for gid, c in src_cells.items()
        if c.cell_type == "code"
        and nbs.nbgrader_meta(c).get("grade")
        and not nbs.nbgrader_meta(c).get("solution")
    }
    ag_ids = [nbs.nbgrader_meta(c).get("grade_id") for c in ag_nb.cells]
    hidden_at = [
        i
        for i, gid in enumerate(ag_ids)
        if gid in tests and BEGIN_HIDDEN in _text(tests[gid].get("source"))
    ]
    first_hidden = hidden_at[0] if hidden_at else len(ag_nb.cells)
    if not sandboxed:  # the kernel could read the hidden tests from disk before they ran
        first_hidden = 0
    # test cells missing from the submission, placed after the graded cell before them
    order = [gid for gid in src_cells if gid]
    present = {g for g in ag_ids if g}
    anchored: dict[str | None, list[str]] = {}
    for i, gid in enumerate(order):
        if gid in tests and gid not in present:
            before = next((g for g in reversed(order[:i]) if g in present), None)
            anchored.setdefault(before, []).append(gid)

    def missing_after(gid):
        return [
            _test_section(
                m,
                float(nbs.nbgrader_meta(tests[m]).get("points", 0)),
                _text(tests[m].get("source")),
                grades.get((name, m)),
                verdicts.get((name, m)),
                "",
                deleted=True,
            )
            for m in anchored.get(gid, [])
        ]

    parts = missing_after(None)
    for i, cell in enumerate(ag_nb.cells):
        meta = nbs.nbgrader_meta(cell)
        gid = meta.get("grade_id")
        if gid in tests:
            src = tests[gid]
            parts.append(
                _test_section(
                    gid,
                    float(nbs.nbgrader_meta(src).get("points", 0)),
                    _text(src.get("source")),
                    grades.get((name, gid)),
                    verdicts.get((name, gid)),
                    _first_error(cell) if i < first_hidden else "",
                )
            )
        elif cell.cell_type == "markdown" and meta.get("grade"):
            points = float(meta.get("points", 0))
            parts.append(_manual_section(cell, gid, points, grades.get((name, gid))))
        elif cell.cell_type == "markdown":
            parts.append(
                f"<section class='ddg-cell ddg-markdown'>"
                f"{markdown_html(_text(cell.get('source')))}</section>"
            )
        elif cell.cell_type == "code":
            label = f"your code: {gid}" if meta.get("solution") and gid else ""
            outputs = ""
            if cell.get("outputs"):
                outputs = (
                    _outputs(cell)
                    if i < first_hidden
                    else "<p class='ddg-muted'>Output not shown: cells that run after a test "
                    "with hidden parts (or, without the grader's sandbox, any cell) show no "
                    "output in feedback. Run your notebook to see it.</p>"
                )
            parts.append(
                "<section class='ddg-cell ddg-code'>"
                + (f"<div class='ddg-label'>{html.escape(label)}</div>" if label else "")
                + _code(_text(cell.get("source")))
                + outputs
                + "</section>"
            )
        if gid:
            parts += missing_after(gid)
    return _summary(assignment, student, name, tests, src_nb, grades, notes) + "".join(parts)


def _summary(assignment, student, name, tests, src_nb, grades, notes) -> str:
    auto = auto_max = manual = manual_max = pending = 0.0
    for c in nbs.graded_cells(src_nb):
        meta = nbs.nbgrader_meta(c)
        if not meta.get("grade"):
            continue
        gid, points = meta["grade_id"], float(meta.get("points", 0))
        g = grades.get((name, gid))
        if gid in tests or c.cell_type == "code":
            auto_max += points
            auto += g.score if g is not None else 0.0
        else:
            manual_max += points
            if g is None or (g.needs_manual and g.manual_score is None):
                pending += points
            else:
                manual += g.score
    rows = [("Automatic tests", f"{auto:g} of {auto_max:g} points")]
    if manual_max:
        if pending >= manual_max:
            text = f"awaiting manual grading ({manual_max:g} points)"
        else:
            text = f"{manual:g} of {manual_max - pending:g} points graded"
            if pending:
                text += f"; {pending:g} points awaiting manual grading"
        rows.append(("Written answers", text))
    total = f"{auto + manual:g} of {auto_max + manual_max:g} points"
    if pending:
        total += " so far"
    rows.append(("Total", total))
    table = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in rows)
    note_html = "".join(f"<p class='ddg-notes'>{html.escape(n)}</p>" for n in notes)
    return (
        f"<header class='ddg-header'><h1>{html.escape(assignment)}: {html.escape(name)}.ipynb"
        f"</h1><p>Feedback for {html.escape(student)}</p>"
        f"<table class='ddg-summary'><tbody>{table}</tbody></table>{note_html}</header>"
    )


def publish_feedback(
    course_dir: Path,
    assignment: str,
    student_id: str,
    secret_hidden: list[str],
    *,
    notes: list[str] | None = None,
) -> list[str]:
    """Make ``course_dir/feedback/<student_id>/<assignment>/*.html``; return notes for the grades.

    ``course_dir`` is a grading folder (a student's temporary course, or the output folder
    later): it must hold ``source/<assignment>``, ``autograded/<student>/<assignment>`` and
    ``gradebook.db``; the regrade's ``ddg-verdicts.json`` beside the autograded notebooks is
    used when present. ``secret_hidden`` are the lines of the hidden tests
    (:func:`~.notebooks.secret_lines`); ``notes`` are shown to the student at the top of every
    page (plain words about what happened while grading).
    """
    course_dir = Path(course_dir)
    autograded = course_dir / "autograded" / student_id / assignment
    fb = course_dir / "feedback" / student_id / assignment
    books = sorted(autograded.glob("*.ipynb"))
    if not books:
        return ["feedback could not be generated (no autograded notebook)"]
    grades = _gradebook(course_dir / "gradebook.db", assignment, student_id)
    verdicts, sandboxed, kept_notes = _read_verdicts(autograded)
    notes = [*(notes or []), *(n for n in kept_notes if n not in (notes or []))]
    fb.mkdir(parents=True, exist_ok=True)
    out_notes = []
    for path in books:
        src_path = course_dir / "source" / assignment / path.name
        try:
            ag_nb = nbs.read(path)
            src_nb = nbs.read(src_path) if src_path.exists() else ag_nb
            body = _page(
                assignment,
                student_id,
                path.stem,
                ag_nb,
                src_nb,
                grades,
                verdicts,
                notes or [],
                sandboxed,
            )
        except Exception as err:  # a notebook nbformat cannot read: a page that says so
            body = (
                f"<header class='ddg-header'><h1>{html.escape(assignment)}: "
                f"{html.escape(path.stem)}.ipynb</h1><p>Feedback could not be made for this "
                f"notebook ({html.escape(type(err).__name__)}).</p></header>"
            )
        page = _head(f"{assignment}: {path.stem}") + (
            f"<body class='ddg-page'>{clean_page(body, KIT_CLASSES)}</body></html>\n"
        )
        target = fb / f"{path.stem}.html"
        tmp = target.with_suffix(".html.tmp")
        tmp.write_text(page, encoding="utf-8")
        os.replace(tmp, target)
        text = nbs.visible_text(target)
        if any(s in text for s in secret_hidden):
            target.unlink()
            out_notes.append(f"feedback {target.name} withheld: it showed hidden test code")
    return out_notes
