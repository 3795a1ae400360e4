"""What people open, attacked, in a real browser: no injected script runs.

The ``xss`` submission of ``tests/adversarial/03_discrete_curves.toml`` puts scripts, event
handlers, ``javascript:`` links, hiding CSS and a fake "all tests passed" banner into its
outputs, its written answers, a raw cell and the notebook's metadata. It is graded with
``ddg-course grade``; then Chromium opens

1. the student's feedback page (as a file, the way a student opens it): no injected script
   runs, the failing test's verdict is visible, the math is typeset by the packaged MathJax, and
   long lines wrap;
2. the instructor's formgrader view of the same submission, served by JupyterLab from the output
   folder: no injected script runs there either (that page has the Jupyter API at hand).

Every payload sets ``window.__ddg_xss``; a JavaScript dialog, or the marker, fails the test.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from .labdriver import VIEWPORT, LabServer

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from test_adversarial import ASSIGNMENT, NOTEBOOK, SPEC, build_case  # noqa: E402

from ddglib.course import notebooks as nbs  # noqa: E402

CASE = next(c for c in SPEC["case"] if c["name"] == "xss")


@pytest.fixture(scope="module")
def attacked(tmp_path_factory, browser) -> Path:
    """The output folder of a grading run of the xss submission."""
    base = tmp_path_factory.mktemp("attacked")
    src = nbs.read(ROOT / "solutions" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    rel = nbs.read(ROOT / "exercises" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    nbs.write(
        build_case(CASE, nbs.filled_submission(rel, src), 0),
        base / "subs" / "xss" / f"{NOTEBOOK}.ipynb",
    )
    out = base / "out"
    run = subprocess.run(
        [sys.executable, "-m", "ddglib.course.cli", "--course", str(ROOT), "grade", ASSIGNMENT,
         str(base / "subs"), "--out", str(out), "--no-progress", "--jobs", "1"],
        capture_output=True, text=True, timeout=600, env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )  # fmt: skip
    assert run.returncode == 0, run.stdout + run.stderr
    return out


def _watch(page) -> list[str]:
    """Record every dialog (alert, confirm, prompt) the page opens, and dismiss it."""
    seen: list[str] = []

    def on_dialog(dialog):
        seen.append(f"{dialog.type}: {dialog.message}")
        dialog.dismiss()

    page.on("dialog", on_dialog)
    return seen


def _marker(frame) -> str | None:
    return frame.evaluate("() => window.__ddg_xss === undefined ? null : String(window.__ddg_xss)")


def test_attacked_feedback_page(browser, attacked, shots):
    page_path = attacked / "feedback" / "xss" / ASSIGNMENT / f"{NOTEBOOK}.html"
    context = browser.new_context(viewport=VIEWPORT)
    page = context.new_page()
    dialogs = _watch(page)
    try:
        page.goto(page_path.as_uri())
        page.wait_for_function("() => document.querySelectorAll('mjx-container').length > 0")
        page.wait_for_timeout(1500)  # any late handler (onerror of a broken image) has fired
        page.screenshot(path=str(shots / "feedback_top.png"))
        failing = page.locator(".ddg-fail .ddg-verdict").first
        failing.scroll_into_view_if_needed()
        page.screenshot(path=str(shots / "feedback_failing_test.png"))
        assert _marker(page) is None, f"an injected script ran: {_marker(page)}"
        assert dialogs == []
        assert failing.is_visible() and "failed" in failing.inner_text()
        n_math = page.locator("mjx-container").count()
        assert n_math > 20, f"only {n_math} formulas typeset"
        assert page.locator("mjx-container [data-mml-node='merror']").count() == 0
        # long lines wrap: nothing is wider than the page
        assert page.evaluate(
            "() => document.documentElement.scrollWidth <= document.documentElement.clientWidth"
        )
        for fake in page.locator(".ddg-outputs").get_by_text("All tests passed: 16 of 16").all():
            assert not fake.get_attribute("class") and not fake.get_attribute("style")
    finally:
        context.close()


def test_attacked_submission_in_the_formgrader(browser, attacked, shots, tmp_path):
    server = LabServer(attacked, tmp_path / "jupyter")
    context = browser.new_context(viewport=VIEWPORT)
    page = context.new_page()
    dialogs = _watch(page)
    try:
        server.wait_ready()
        from nbgrader.api import Gradebook

        with Gradebook(f"sqlite:///{attacked / 'gradebook.db'}") as gb:
            submission = gb.find_submission_notebook(NOTEBOOK, ASSIGNMENT, "xss").id
        page.goto(f"{server.url}/formgrader/submissions/{submission}/?token={server.token}")
        page.get_by_text("Both flows keep something").first.wait_for(timeout=60_000)
        page.wait_for_timeout(2000)
        page.screenshot(path=str(shots / "formgrader_submission.png"), full_page=False)
        frames = [page.main_frame, *page.frames]
        ran = [m for m in (_marker(f) for f in frames) if m is not None]
        assert ran == [], f"an injected script ran in the formgrader: {ran}"
        assert dialogs == []
        text = page.locator("body").inner_text()
        assert "Both flows keep something" in text  # the (sanitized) written answer is shown
    finally:
        context.close()
        server.stop()
