"""Environment for every test run, loaded as a pytest plugin (``-p notebook_env`` in
pyproject.toml).

The lecture notebooks' kernels inherit it, however pytest is started.

Notebooks executed by the test command render pyvista views as static PNGs off screen, through
EGL so that VTK prints no X-server warning into the outputs, and matplotlib draws with Agg.
"""

import os

import pytest

for key, value in {
    "PYVISTA_OFF_SCREEN": "true",
    "PYVISTA_JUPYTER_BACKEND": "static",
    "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow",
    "MPLBACKEND": "Agg",
}.items():
    os.environ.setdefault(key, value)

_START_DIR = os.getcwd()


def pytest_runtest_teardown(item, nextitem):
    """A test that leaves the process in another folder breaks every later one that starts a
    kernel (its working folder may be a deleted temporary one): put it back and say which."""
    try:
        here = os.getcwd()
    except FileNotFoundError:
        here = None
    if here != _START_DIR:
        os.chdir(_START_DIR)
        import warnings

        warnings.warn(f"{item.nodeid} left the working folder at {here!r}; restored", stacklevel=1)


_EXIT_STATUS = None


def pytest_sessionfinish(session, exitstatus):
    """Close what native libraries hold while the interpreter is whole (pyvista's render
    windows), and remember the run's outcome for :func:`pytest_unconfigure`."""
    global _EXIT_STATUS
    _EXIT_STATUS = int(exitstatus)
    import sys

    if "pyvista" in sys.modules:
        sys.modules["pyvista"].close_all()
    import gc

    gc.collect()


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """End the process with the run's own exit status, skipping the interpreter's teardown.

    The suite loads VTK (with EGL), libigl, Chromium's driver and nbgrader's database in one
    process; their native parts are freed in no defined order at interpreter exit, and a whole
    run once aborted there ("corrupted double-linked list") after every test had passed, which
    reported a green run as a crash. Everything pytest writes is written by now.
    """
    if _EXIT_STATUS is None:
        return
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(_EXIT_STATUS)
