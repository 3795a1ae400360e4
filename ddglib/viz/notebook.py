"""Setting up a notebook for the lectures: pyvista's backend (interactive trame or static
images) and matplotlib's, chosen once per kernel."""

from __future__ import annotations

import importlib.util
import os
import sys

from ..validation import DDGInputError
from ._common import SEQUENTIAL, WINDOW_SIZE

__all__ = [
    "setup_notebook",
]


def _trame_available() -> bool:
    return all(importlib.util.find_spec(m) is not None for m in ("trame_pyvista", "trame_vtk"))


def _use_inline_backend() -> None:
    """Inside a Jupyter kernel, draw matplotlib figures inline (even where MPLBACKEND=Agg)."""
    try:
        from IPython import get_ipython
    except ImportError:
        return
    shell = get_ipython()
    if shell is None or not hasattr(shell, "kernel"):
        return
    shell.run_line_magic("matplotlib", "inline")


def _fold_trame_toolbar(mode: str) -> None:
    """Open trame views with their toolbar folded into one button (it covered the view titles).

    Registers, for ``mode``, trame-pyvista's own handler with ``collapse_menu=True`` as default.
    trame-pyvista is imported first: its import registers its handlers, which would replace ours.
    """
    try:
        import pyvista as pv
        from trame_pyvista import show_trame
    except ImportError:
        return

    def show_folded(plotter, **kwargs):
        kwargs.setdefault("mode", mode)
        kwargs.setdefault("collapse_menu", True)
        return show_trame(plotter, **kwargs)

    pv.register_jupyter_backend(mode, show_folded, override=True)


def setup_notebook(backend: str | None = None) -> str:
    """Prepare pyvista and matplotlib for a lecture notebook; return the pyvista backend chosen.

    Parameters
    ----------
    backend : str, optional
        pyvista's Jupyter backend (``"static"``, ``"trame"``, ``"client"``, ``"server"``,
        ``"html"``, ``"none"``). By default the environment variable ``PYVISTA_JUPYTER_BACKEND`` is
        used when set (CI sets ``static``), otherwise ``"trame"`` (interactive views in
        JupyterLab) when trame-pyvista is installed, else ``"static"`` (PNG images).

    Returns
    -------
    str
        The backend in force.

    Notes
    -----
    - VTK's default font has no Greek letters, sub- or superscripts or maths symbols: write
      3D titles in plain ASCII ("k1", "tau", "pi"); matplotlib figures handle Unicode.
    - Sets ``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow`` when it is not set, before any render
      window exists, so VTK renders headless through EGL without first trying X (which prints
      "bad X server connection" into the notebook).
    - Inside a Jupyter kernel, selects matplotlib's inline backend (``%matplotlib inline``), so
      figures are shown and saved in the notebook even when ``MPLBACKEND=Agg`` is set for CI.
    - Uses pyvista's ``document`` theme (white background, dark text) with a window of
      700 x 500 pixels, and sets matplotlib's figure size, resolution and font size for inline
      figures.
    - With a trame backend, each view opens with its toolbar folded into one button at the top
      left (click it for the camera and export controls), so the toolbar does not hide the titles.
    - Keeps trame-vtklocal from loading: it would download VTK.wasm at run time, and the views
      here do not need it.
    - Calling it again changes nothing that was not asked for: it is idempotent.

    Examples
    --------
    >>> import os
    >>> os.environ.get("PYVISTA_JUPYTER_BACKEND", "static") == setup_notebook()  # doctest: +SKIP
    True
    """
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    # trame-pyvista loads trame-vtklocal when it can, and that fetches VTK.wasm from the internet
    # each time a view's server starts (offline, it prints a traceback into a cell). The kit's
    # views do not use it, and trame-pyvista skips it on ImportError.
    sys.modules.setdefault("trame.widgets.vtklocal", None)
    if backend is None:
        backend = os.environ.get("PYVISTA_JUPYTER_BACKEND") or (
            "trame" if _trame_available() else "static"
        )
    if not isinstance(backend, str):
        raise DDGInputError(
            f"backend should be a string such as 'static' or 'trame', got {backend!r}"
        )
    backend = backend.lower()

    import pyvista as pv

    theme = pv.themes.DocumentTheme()
    theme.window_size = list(WINDOW_SIZE)
    theme.cmap = SEQUENTIAL
    theme.smooth_shading = False
    theme.font.size = 12
    theme.font.title_size = 14
    theme.font.label_size = 11
    pv.global_theme.load_theme(theme)
    try:
        pv.set_jupyter_backend(backend)
    except (ValueError, ImportError) as err:
        raise DDGInputError(f"backend {backend!r} cannot be used: {err}") from None
    if backend in ("trame", "server", "client"):
        _fold_trame_toolbar(backend)

    import matplotlib as mpl

    _use_inline_backend()
    mpl.rcParams.update(
        {
            "figure.figsize": (6.4, 4.4),
            "figure.dpi": 100,
            "savefig.dpi": 100,
            "font.size": 11,
            "axes.grid": False,
            "image.cmap": SEQUENTIAL,
            "figure.constrained_layout.use": True,
        }
    )
    return backend
