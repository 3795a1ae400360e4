"""The code and the notebooks pass ruff (its settings are pyproject.toml's ``[tool.ruff]``).

``ruff check`` lints the Python files of ddglib, the tests and the benchmarks, and the code cells
of every notebook (ruff reads ``.ipynb`` natively); ``ruff format --check`` holds the Python files
to one layout. A failure shows ruff's own report: the file, the line and the rule.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CODE = ["ddglib", "tests", "benchmarks"]
NOTEBOOKS = ["lectures", "solutions", "exercises"]


def ruff(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "ruff", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )


def report(out: subprocess.CompletedProcess) -> str:
    return "\n" + (out.stdout + out.stderr).strip()


@pytest.mark.parametrize("paths", [CODE, NOTEBOOKS], ids=["code", "notebooks"])
def test_ruff_check(paths):
    out = ruff("check", "--no-cache", "--output-format", "full", *paths)
    assert out.returncode == 0, report(out)


def test_ruff_format():
    out = ruff("format", "--check", "--diff", "--no-cache", "--extend-exclude", "*.ipynb", *CODE)
    assert out.returncode == 0, report(out)
