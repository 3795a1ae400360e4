"""Environment for every test run, loaded as a pytest plugin (``-p notebook_env`` in
pyproject.toml).

The lecture notebooks' kernels inherit it, however pytest is started.

Notebooks executed by the test command render pyvista views as static PNGs off screen, through
EGL so that VTK prints no X-server warning into the outputs, and matplotlib draws with Agg.
"""

import os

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
