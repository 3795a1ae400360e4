"""Fast checks of the grading guarantees' building blocks (the adversarial suite grades the
attacks end to end): how regrade failures score, the trusted side's time limit, control-group
detection and its fallback, and the HTML sanitizer."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest

from ddglib.course import (
    cgroups,
    integrity,
    regrade_replay,
    regrade_session,
    regrade_verdicts,
    sanitize,
)
from ddglib.course import regrade as rg

AUTO = {("nb", "a"): 2.0, ("nb", "b"): 3.0, ("nb", "c"): 1.0, ("nb", "d"): 1.0}


def _regrade(*cells):
    return rg.RegradeResult(cells=[rg.RegradeCell("nb", *c) for c in cells])


def test_what_each_regrade_outcome_scores():
    """pass/fail: the lower score, flagged when they differ; unavailable (the kit's failure):
    the notebook's score, flagged for review; skipped by the instructor: the notebook's score."""
    result = _regrade(
        ("a", 2.0, 0.0, "fail", "the process running your code failed too many times"),
        ("b", 3.0, 0.0, "unavailable", "the regrade worker did not start", "worker did not start"),
        ("c", 1.0, 0.0, "skipped", "not regraded: needs a widget"),
    )
    combined = integrity.combine(AUTO, {k: v for k, v in AUTO.items()}, result)
    by = {c.grade_id: c for c in combined.cells}
    assert (by["a"].score, by["a"].flag, by["a"].review) == (0.0, True, "")
    assert (by["b"].score, by["b"].flag) == (3.0, False) and "did not start" in by["b"].review
    assert (by["c"].score, by["c"].flag, by["c"].review) == (1.0, False, "")
    # a regrade that produced nothing for a cell (it crashed) flags it for review, never silently
    assert by["d"].regrade_status == "unavailable" and by["d"].review
    text = combined.flag_text()
    assert "regrade disagrees: a (notebook 2, regrade 0 of 2)" in text
    assert "needs review: b (" in text and "needs review: " in text and "d (" in text


def test_a_reference_failure_scores_zero_and_asks_for_review():
    result = _regrade(("a", 2.0, 0.0, "fail", "the reference raised", "the reference raised"))
    combined = integrity.combine({("nb", "a"): 2.0}, {("nb", "a"): 2.0}, result)
    (cell,) = combined.cells
    assert cell.score == 0.0 and cell.flag and cell.review


def test_the_trusted_side_stops_a_test_that_runs_too_long():
    """A check made slow by the student's results is stopped in the grading process itself."""
    caught = []

    def replay():
        dog = regrade_replay.Watchdog()
        try:
            dog.arm(0.5)
            try:
                while True:  # a Python loop over a huge result
                    sum(range(1000))
            except regrade_replay.CellTimeLimit:
                caught.append(time.monotonic())
            finally:
                dog.disarm()
        finally:
            dog.stop()

    t0 = time.monotonic()
    thread = threading.Thread(target=replay)
    thread.start()
    thread.join(10)
    assert caught and caught[0] - t0 < 5


def test_cgroup_detection_falls_back_with_a_reason(tmp_path):
    """v2 without delegation, v1 without rights, nothing mounted: each says why."""
    assert not cgroups.detect(tmp_path).available
    assert "no cgroup" in cgroups.detect(tmp_path).reason
    (tmp_path / "cgroup.controllers").write_text("cpu memory pids")
    sup = cgroups.detect(tmp_path)
    assert sup.kind == "none" and "cgroup v2" in sup.reason


def test_cgroup_here_when_the_machine_allows(tmp_path):
    sup = cgroups.support()
    if not sup.available:
        pytest.skip(f"no control groups here: {sup.reason}")
    group = cgroups.create(64 * 2**20, 16)
    assert group is not None
    try:
        assert all(Path(d).is_dir() for d in group.dirs)
        assert group.wrap(["true"])[:2] == ["/bin/sh", "-c"]
    finally:
        group.remove()
    assert not any(Path(d).exists() for d in group.dirs)


@pytest.mark.parametrize(
    "attack",
    [
        "<script>alert(1)</script>",
        "<img src=x onerror=alert(1)>",
        '<a href="javascript:alert(1)">x</a>',
        '<a href=" jav&#x09;ascript:alert(1)">x</a>',
        "<svg><script>alert(1)</script></svg>",
        "<math><mtext><table><mglyph><style><img src=x onerror=alert(1)>",
        '<div style="display:none">hidden</div><style>body{display:none}</style>',
        "<iframe srcdoc='<script>alert(1)</script>'></iframe>",
        '<img src="data:image/svg+xml;base64,PHN2ZyBvbmxvYWQ9YWxlcnQoMSk+">',
        "<form action=x><button formaction=javascript:alert(1)>",
        "<!-- an unclosed comment <b>",
    ],
)
def test_the_sanitizer_removes(attack):
    out = sanitize.clean_fragment(attack).lower()
    for bad in ("<script", "onerror", "javascript", "<style", "style=", "<svg", "<iframe",
                "srcdoc", "image/svg", "<form", "formaction", "<!--"):  # fmt: skip
        assert bad not in out, (attack, out)


def test_markdown_that_is_safe_is_left_alone():
    text = "A *formula* $a < b$ and a [link](https://example.org), `code <b>`."
    assert sanitize.markdown_is_safe(text)
    assert not sanitize.markdown_is_safe("[x](javascript:alert(1))")
    assert not sanitize.markdown_is_safe("text <img src=x onerror=alert(1)>")


class _FakeSession:
    def __init__(self, error):
        self.error = error

    def ensure(self):
        raise self.error


def _plan(n=2):
    tests = [rg.TestCell("nb", f"t{i}", 1.0, "pass", "pass") for i in range(n)]
    nb = rg.NotebookPlan("nb", [], [], tests, "", [], [])
    return rg.AssignmentPlan("a", {"nb": nb}, [], []), nb


def test_a_worker_broken_by_the_submission_before_any_test_fails_every_cell():
    plan, nb = _plan()
    out = []
    regrade_verdicts.replay_notebook(
        _FakeSession(regrade_session.Broken("failed too many times")), plan, nb, out
    )
    assert [(c.status, c.score, c.review) for c in out] == [("fail", 0.0, "")] * 2


def test_a_worker_that_never_came_up_marks_cells_for_review():
    plan, nb = _plan()
    out = []
    regrade_verdicts.replay_notebook(
        _FakeSession(rg.Unavailable("the regrade worker did not start")), plan, nb, out
    )
    assert all(c.status == "unavailable" and "did not start" in c.review for c in out)
