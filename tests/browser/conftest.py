"""Fixtures for the browser tests: a scratch copy of the kit, ``jupyter lab``, headless Chromium.

The tests drive the system's Chromium (Debian's ``chromium`` package) through Playwright for
Python; nothing downloads a browser. Without Chromium or Playwright they skip with a message,
except in CI (``CI=true`` in the environment), where a missing browser is a failure.

Fixtures
--------
``kit`` (session)
    A scratch copy of ``lectures/``, ``exercises/``, ``solutions/`` and ``nbgrader_config.py``
    (``ddglib`` itself is the installed, editable package).
``lab`` (session)
    A :class:`~.labdriver.LabServer`: ``jupyter lab`` on 127.0.0.1, a free port, a random token,
    rooted at the scratch copy, with pyvista's backend left to the notebooks (trame). Stopped, with
    its whole process group, at the end of the session.
``browser`` (session)
    Headless Chromium with the flags of :data:`~.labdriver.CHROMIUM_FLAGS`.
``jl`` (per test)
    A :class:`~.labdriver.JupyterLabPage` on a fresh browser context; the test's kernels are shut
    down afterwards.
``shots`` (per test)
    The test's screenshot folder ``<screenshots>/<test name>/``, emptied first, where
    ``<screenshots>`` is ``$DDG_SCREENSHOTS`` or ``screenshots/`` at the repository root.
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest
from conftest import in_ci

from .labdriver import CHROMIUM_FLAGS, VIEWPORT, JupyterLabPage, LabServer

ROOT = Path(__file__).resolve().parents[2]
KIT_PARTS = ["lectures", "exercises", "solutions", "nbgrader_config.py"]
_IGNORE = shutil.ignore_patterns(
    ".ipynb_checkpoints", "__pycache__", "gradebook.db*", "submitted", "autograded", "feedback"
)


def screenshot_root() -> Path:
    return Path(os.environ.get("DDG_SCREENSHOTS") or ROOT / "screenshots")


def unavailable(reason: str):
    """Skip the test, or fail it in CI, where the browser tests must run."""
    if in_ci():
        pytest.fail(f"{reason} (CI=true: the browser tests must run in CI)", pytrace=False)
    pytest.skip(reason)


def find_chromium() -> str | None:
    """The system's Chromium: ``$DDG_CHROMIUM`` if set, else ``chromium`` on the PATH."""
    explicit = os.environ.get("DDG_CHROMIUM")
    if explicit:
        return explicit if Path(explicit).is_file() else None
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="session")
def chromium_path() -> str:
    path = find_chromium()
    if path is None:
        unavailable(
            "browser tests need Chromium: install Debian's `chromium` package "
            "(or set DDG_CHROMIUM to a Chromium executable)"
        )
    return path


@pytest.fixture(scope="session")
def playwright_api():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        unavailable(
            "browser tests need Playwright for Python: `pip install playwright` "
            "(it drives the system Chromium; do not run `playwright install`)"
        )
    with sync_playwright() as api:
        yield api


@pytest.fixture(scope="session")
def browser(playwright_api, chromium_path):
    browser = playwright_api.chromium.launch(
        executable_path=chromium_path, headless=True, args=CHROMIUM_FLAGS
    )
    yield browser
    browser.close()


@pytest.fixture(scope="session")
def kit(tmp_path_factory) -> Path:
    """A scratch copy of the kit's notebooks and nbgrader configuration."""
    dest = tmp_path_factory.mktemp("kit")
    for name in KIT_PARTS:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=_IGNORE)
        elif src.is_file():
            shutil.copy2(src, dest / name)
    return dest


@pytest.fixture(scope="session")
def lab(kit, browser, tmp_path_factory):
    """JupyterLab on the scratch kit; started only once a browser is there to use it."""
    server = LabServer(kit, tmp_path_factory.mktemp("jupyter"))
    try:
        seconds = server.wait_ready()
        print(f"\njupyter lab ready in {seconds:.1f} s at {server.url} (log: {server.log_path})")
        yield server
    finally:
        server.stop()


@pytest.fixture
def shots(request) -> Path:
    """This test's screenshot folder, emptied first."""
    name = re.sub(r"[^A-Za-z0-9_.-]+", "_", request.node.name).strip("_")
    folder = screenshot_root() / name
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    return folder


@pytest.fixture
def jl(browser, lab, shots):
    """A fresh browser page on the JupyterLab server."""
    context = browser.new_context(viewport=VIEWPORT)
    page = JupyterLabPage(context.new_page(), lab, shots)
    try:
        yield page
    finally:
        context.close()
        if lab.proc.poll() is None:
            lab.shutdown_kernels()
