"""Notebooks are committed with outputs stripped, and every lecture is collected by the test
command."""

import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tracked_notebooks() -> list[Path]:
    try:
        out = subprocess.run(
            ["git", "ls-files", "*.ipynb"], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.split()
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: look at the files
        return sorted(
            p for d in ("lectures", "exercises", "solutions") for p in (ROOT / d).rglob("*.ipynb")
        )
    return [ROOT / f for f in out]


NOTEBOOKS = _tracked_notebooks()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[str(p.relative_to(ROOT)) for p in NOTEBOOKS])
def test_notebook_is_stripped(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    dirty = [
        i
        for i, cell in enumerate(nb["cells"])
        if cell["cell_type"] == "code"
        and (cell.get("outputs") or cell.get("execution_count") is not None)
    ]
    assert not dirty, (
        f"{path.relative_to(ROOT)} has outputs or execution counts in cells {dirty}; run nbstripout"
    )


def test_lectures_are_collected_by_pytest():
    """The README's test command executes the lectures: pyproject's testpaths must name the
    folder."""
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert "lectures" in config["testpaths"]
    assert "--nbmake" in config["addopts"]
