"""Drawing helpers for the lectures: 3D views with pyvista, plots with matplotlib.

This module is not star-imported by :mod:`ddglib`; notebooks import it as ``from ddglib import
viz``. pyvista and matplotlib are imported inside the functions, so ``import ddglib`` stays light
and the library works without them.

Conventions
-----------
- Meshes are ``(V, F)`` as everywhere in ddglib; curves are polylines ``P`` of shape (n, 2) or
  (n, 3).
- Scalars given to :func:`show_mesh` are per vertex when their length is ``n = len(V)`` and per face
  when it is ``m = len(F)``; when ``n == m`` they are taken per vertex unless
  ``association="cell"`` is passed.
- Functions that draw in 3D return the :class:`pyvista.Plotter`; with ``show=True`` (the default)
  they also show it. In a notebook end such a line with ``;`` so the plotter's repr is not printed.
- :func:`screenshot` turns a plotter into an (h, w, 3) uint8 image, which is what tests look at.
"""

from __future__ import annotations

import importlib.util
import itertools
import os
import sys

import numpy as np

from .validation import (
    DDGInputError,
    as_faces,
    as_mesh,
    as_points,
    as_positive_int,
    as_vertices,
    check_choice,
)

__all__ = [
    "setup_notebook",
    "to_pyvista",
    "parametric_mesh",
    "show_mesh",
    "show_surface",
    "show_meshes",
    "show_curve_3d",
    "plot_curve",
    "fitted_order",
    "convergence_plot",
    "checkerboard_texture_plot",
    "plot_uv",
    "screenshot",
]

_WINDOW_SIZE = (700, 500)
_DIVERGING = "RdBu_r"
_SEQUENTIAL = "viridis"
_TITLE_SIZE = 9
_BAR_TITLE_GAP = 8  # pixels between a colour bar's title and the bar


# --------------------------------------------------------------------------------------------
# notebook set-up
# --------------------------------------------------------------------------------------------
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
    theme.window_size = list(_WINDOW_SIZE)
    theme.cmap = _SEQUENTIAL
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
            "image.cmap": _SEQUENTIAL,
            "figure.constrained_layout.use": True,
        }
    )
    return backend


# --------------------------------------------------------------------------------------------
# 3D: meshes
# --------------------------------------------------------------------------------------------
def to_pyvista(V, F):
    """Return the triangle mesh ``(V, F)`` as a :class:`pyvista.PolyData`.

    Parameters
    ----------
    V : (n, 3) float64 array
        Vertex positions.
    F : (m, 3) int64 array
        Triangles, 0-based.

    Returns
    -------
    pyvista.PolyData
        With ``n`` points and ``m`` triangular cells, in the same order as ``V`` and ``F``.

    Examples
    --------
    >>> mesh = to_pyvista([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> mesh.n_points, mesh.n_cells
    (3, 1)
    """
    V, F = as_mesh(V, F)
    import pyvista as pv

    return pv.PolyData.from_regular_faces(V, F)


def _scalars_association(scalars, n: int, m: int, association: str | None, name: str = "scalars"):
    """Return ``(values, "point" | "cell")`` for scalars given per vertex or per face."""
    a = np.asarray(scalars)
    if a.dtype == object or a.ndim != 1:
        raise DDGInputError(
            f"{name} should be a 1D array with one value per vertex (n,) = ({n},) or per face "
            f"(m,) = ({m},); got shape {a.shape}"
        )
    if a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    if association is None:
        if a.shape[0] == n:
            association = "point"
        elif a.shape[0] == m:
            association = "cell"
        else:
            raise DDGInputError(
                f"{name} should have one value per vertex (n,) = ({n},) or per face (m,) = ({m},); "
                f"got shape {a.shape}"
            )
    else:
        check_choice(association, "association", ("point", "cell"))
        want = n if association == "point" else m
        if a.shape[0] != want:
            what = "vertex" if association == "point" else "face"
            raise DDGInputError(
                f"{name} with association={association!r} should have one value per {what}, "
                f"shape ({want},); got shape {a.shape}"
            )
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has {int((~np.isfinite(a)).sum())} NaN or inf entries")
    return a, association


def _color_limits(values: np.ndarray, clim, symmetric: bool):
    if clim is not None:
        clim = np.asarray(clim, dtype=np.float64)
        if clim.shape != (2,) or not np.isfinite(clim).all() or not clim[0] < clim[1]:
            raise DDGInputError(f"clim should be (low, high) with low < high, got {clim}")
        return (float(clim[0]), float(clim[1]))
    if symmetric:
        a = float(np.max(np.abs(values))) if values.size else 0.0
        a = a if a > 0 else 1.0
        return (-a, a)
    lo, hi = float(values.min()), float(values.max())
    if hi - lo <= 1e-9 * max(1.0, abs(hi)):  # a constant: centre it in a readable range
        pad = 0.5 * abs(hi) if hi != 0 else 1.0
        lo, hi = lo - pad, hi + pad
    return (lo, hi)


def _new_plotter(plotter, off_screen, shape=(1, 1), window_size=None):
    import pyvista as pv

    if plotter is not None:
        return plotter
    kwargs = {"shape": shape}
    if off_screen is not None:
        kwargs["off_screen"] = bool(off_screen)
    if window_size is not None:
        kwargs["window_size"] = list(window_size)
    return pv.Plotter(**kwargs)


def _scalar_bar_args(label: str) -> dict:
    return {
        "title": label,
        "vertical": True,
        "position_x": 0.84,
        "position_y": 0.15,
        "width": 0.07,
        "height": 0.7,
        "fmt": "%.3g",
    }


def _space_bar_title(pl, label: str) -> None:
    """Lift a vertical colour bar's title off its top label (else "K" over "1" reads "K1")."""
    if label in pl.scalar_bars:
        pl.scalar_bars[label].SetVerticalTitleSeparation(_BAR_TITLE_GAP)


def _bbox_diagonal(V: np.ndarray) -> float:
    d = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    return d if d > 0 else 1.0


def _add_vectors(pl, origins: np.ndarray, vectors, name: str, scale, color, diag: float):
    vec = as_vertices(vectors, name, dim=3)
    if vec.shape[0] != origins.shape[0]:
        raise DDGInputError(
            f"{name} should have one row per vertex, shape ({origins.shape[0]}, 3); "
            f"got shape {vec.shape}"
        )
    if scale is None:
        longest = float(np.linalg.norm(vec, axis=1).max())
        scale = 0.1 * diag / longest if longest > 0 else 1.0
    pl.add_arrows(origins, vec, mag=float(scale), color=color)


def show_mesh(
    V,
    F,
    scalars=None,
    *,
    cmap=None,
    clim=None,
    symmetric: bool = False,
    edges: bool = False,
    title: str | None = None,
    scalar_bar_title: str | None = None,
    plotter=None,
    show: bool = True,
    vectors=None,
    vector_scale: float | None = None,
    vector_color="black",
    association: str | None = None,
    color="lightsteelblue",
    opacity: float = 1.0,
    smooth_shading: bool = False,
    off_screen: bool | None = None,
    window_size=None,
    camera_position=None,
    **add_mesh_kwargs,
):
    """Draw a triangle mesh, optionally coloured by a quantity and with arrows at its vertices.

    Parameters
    ----------
    V : (n, 3) float64 array
        Vertex positions.
    F : (m, 3) int64 array
        Triangles, 0-based.
    scalars : (n,) or (m,) array, optional
        The quantity to colour by: per vertex when its length is ``n`` (interpolated across faces),
        per face when it is ``m`` (constant on each face). When ``n == m`` it is per vertex unless
        ``association="cell"``.
    cmap : str, optional
        Matplotlib colormap name; default ``"viridis"``, or ``"RdBu_r"`` when ``symmetric``.
    clim : (low, high), optional
        Colour range; default the range of ``scalars``.
    symmetric : bool
        Use a diverging colormap centred at 0, with limits ``±max|scalars|`` (for signed
        quantities: mean curvature, Gaussian curvature, errors).
    edges : bool
        Draw the triangle edges.
    title : str, optional
        Text at the top of the view.
    scalar_bar_title : str, optional
        Label of the colour bar; default ``title`` or ``"value"``.
    plotter : pyvista.Plotter, optional
        Draw into this plotter (in its active subplot) instead of a new one.
    show : bool
        Show the plotter before returning it.
    vectors : (n, 3) array, optional
        One arrow per vertex (normals, mean curvature normals, gradients).
    vector_scale : float, optional
        Arrow length per unit of ``vectors``; by default the longest arrow is a tenth of the
        bounding-box diagonal.
    vector_color : color
        Colour of the arrows.
    association : {"point", "cell"}, optional
        Force per-vertex or per-face scalars.
    color : color
        Surface colour when no scalars are given.
    opacity : float
        Surface opacity.
    smooth_shading : bool
        Interpolate normals across faces.
    off_screen : bool, optional
        Passed to :class:`pyvista.Plotter` when a new one is made (default: pyvista's, which
        follows ``PYVISTA_OFF_SCREEN``).
    window_size : (width, height), optional
        Window size of a new plotter (default from the theme, 700 x 500).
    camera_position : str or list, optional
        e.g. ``"xy"``, ``"iso"`` or a pyvista camera position.
    **add_mesh_kwargs
        Passed on to :meth:`pyvista.Plotter.add_mesh`.

    Returns
    -------
    pyvista.Plotter
        The plotter (already shown when ``show=True``; an image of it is then in
        ``plotter.last_image``).

    Raises
    ------
    DDGInputError
        On a bad mesh, scalars of the wrong length (the message names the two accepted lengths),
        NaN scalars, or vectors of the wrong shape.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> pl = show_mesh(V, F, scalars=[0, 1, 2, 3], show=False, off_screen=True)  # doctest: +SKIP
    >>> pl.mesh.active_scalars_info.association.name  # doctest: +SKIP
    'POINT'
    """
    V, F = as_mesh(V, F)
    n, m = V.shape[0], F.shape[0]
    values = None
    if scalars is not None:
        values, association = _scalars_association(scalars, n, m, association)
    elif association is not None:
        check_choice(association, "association", ("point", "cell"))
    import pyvista as pv  # noqa: F401  (fails early with a clear ImportError)

    mesh = to_pyvista(V, F)
    pl = _new_plotter(plotter, off_screen, window_size=window_size)
    kwargs = dict(show_edges=edges, opacity=opacity, smooth_shading=smooth_shading)
    kwargs.update(add_mesh_kwargs)
    if values is not None:
        label = scalar_bar_title or title or "value"
        if association == "point":
            mesh.point_data[label] = values
        else:
            mesh.cell_data[label] = values
        mesh.set_active_scalars(label, preference=association)
        kwargs.setdefault("scalar_bar_args", _scalar_bar_args(label))
        pl.add_mesh(
            mesh,
            scalars=label,
            preference=association,
            cmap=cmap or (_DIVERGING if symmetric else _SEQUENTIAL),
            clim=_color_limits(values, clim, symmetric),
            **kwargs,
        )
        _space_bar_title(pl, kwargs["scalar_bar_args"].get("title", label))
    else:
        pl.add_mesh(mesh, color=color, **kwargs)
    if vectors is not None:
        _add_vectors(pl, V, vectors, "vectors", vector_scale, vector_color, _bbox_diagonal(V))
    if title:
        pl.add_text(title, position="upper_edge", font_size=_TITLE_SIZE)
    if camera_position is not None:
        pl.camera_position = camera_position
    if show:
        pl.show()
    return pl


def _as_grid_n(n) -> tuple[int, int]:
    if isinstance(n, (int, np.integer)) and not isinstance(n, bool):
        n = (n, n)
    try:
        nu, nv = n
    except (TypeError, ValueError):
        raise DDGInputError(f"n should be an int or a pair (n_u, n_v), got {n!r}") from None
    return as_positive_int(nu, "n_u"), as_positive_int(nv, "n_v")


def parametric_mesh(surface, n=(64, 32), domain=None):
    """Sample a parametric surface on a grid and triangulate it, for drawing.

    Parameters
    ----------
    surface : callable (u, v) -> (..., 3)
        E.g. a :class:`ddglib.parametric.ParametricSurface`; it is called once on the whole grid.
    n : int or (int, int)
        Grid cells along u and along v (the grid has ``(n_u + 1) (n_v + 1)`` vertices).
    domain : ((u_min, u_max), (v_min, v_max)), optional
        Default ``surface.domain``. Shrink it a little to stay off singular points (the poles of
        the sphere) when the surface is to be coloured by a curvature.

    Returns
    -------
    V : ((n_u + 1)(n_v + 1), 3) float64
        Grid points, vertex ``i (n_v + 1) + j`` at ``(u_i, v_j)``.
    F : (2 n_u n_v, 3) int64
        Two triangles per grid cell, listed so their normals point along ``x_u × x_v``.
    U, W : ((n_u + 1)(n_v + 1),) float64
        The parameters ``u`` and ``v`` of each vertex, to evaluate quantities at.

    Notes
    -----
    A drawing mesh: a closed surface keeps its seam (the first and last grid lines are distinct
    vertices at the same points), so do not compute topology on it; :mod:`ddglib.shapes` makes
    watertight meshes.

    Examples
    --------
    >>> plane = lambda u, v: np.stack([u, v, 0 * u], axis=-1)
    >>> V, F, U, W = parametric_mesh(plane, n=(2, 1), domain=((0, 2), (0, 1)))
    >>> V.shape, F.shape
    ((6, 3), (4, 3))
    >>> F[0].tolist()
    [0, 2, 3]
    """
    nu, nv = _as_grid_n(n)
    if domain is None:
        domain = getattr(surface, "domain", None)
        if domain is None:
            raise DDGInputError("domain is needed: the surface has no .domain attribute")
    if not callable(surface):
        raise DDGInputError(f"surface should be callable (u, v) -> (..., 3), got {surface!r}")
    d = np.asarray(domain, dtype=np.float64)
    if d.shape != (2, 2) or not np.isfinite(d).all() or not (d[:, 0] < d[:, 1]).all():
        raise DDGInputError(f"domain should be ((u_min, u_max), (v_min, v_max)), got {domain!r}")
    u = np.linspace(d[0, 0], d[0, 1], nu + 1)
    v = np.linspace(d[1, 0], d[1, 1], nv + 1)
    U, W = (a.ravel() for a in np.meshgrid(u, v, indexing="ij"))
    V = as_vertices(np.asarray(surface(U, W), dtype=np.float64).reshape(-1, 3), "surface(u, v)")
    idx = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, e = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, e])]).astype(np.int64)
    return V, F, U, W


def show_surface(surface, values=None, *, n=(96, 48), domain=None, **show_mesh_kwargs):
    """Draw a parametric surface, optionally coloured by a function of the parameters.

    Parameters
    ----------
    surface : callable (u, v) -> (..., 3)
        E.g. a :class:`ddglib.parametric.ParametricSurface`.
    values : callable (u, v) -> (...) or array, optional
        The quantity to colour by, e.g.
        ``lambda u, v: ddg.gaussian_and_mean_curvature(S, u, v)[0]``; or an array of one value per
        grid vertex (see :func:`parametric_mesh`).
    n, domain
        Grid resolution and parameter rectangle, as in :func:`parametric_mesh`.
    **show_mesh_kwargs
        Passed to :func:`show_mesh` (``title``, ``symmetric``, ``cmap``, ``clim``, ``plotter``,
        ``show``, ``scalar_bar_title``, ...).

    Returns
    -------
    pyvista.Plotter
    """
    V, F, U, W = parametric_mesh(surface, n=n, domain=domain)
    scalars = None
    if values is not None:
        scalars = np.asarray(values(U, W) if callable(values) else values)
        if scalars.ndim == 0:  # a constant
            scalars = np.full(U.shape, float(scalars))
        scalars = scalars.reshape(-1)
    show_mesh_kwargs.setdefault("smooth_shading", True)
    return show_mesh(V, F, scalars=scalars, **show_mesh_kwargs)


def show_meshes(
    meshes,
    shape=None,
    *,
    titles=None,
    link_views: bool = True,
    show: bool = True,
    off_screen: bool | None = None,
    window_size=None,
    **common,
):
    """Draw several meshes side by side in one window with linked cameras.

    Parameters
    ----------
    meshes : list
        Each item is ``(V, F)``, ``(V, F, scalars)`` or a dict of :func:`show_mesh` arguments with
        keys ``"V"``, ``"F"`` and optionally ``"scalars"``, ``"title"``, ``"cmap"``, ...
    shape : (rows, cols), optional
        Subplot grid; default one row, ``(1, len(meshes))``.
    titles : list of str, optional
        One title per mesh (overridden by a ``"title"`` in a dict item).
    link_views : bool
        Share one camera between all views (rotate one, all follow).
    show : bool
        Show the plotter before returning it.
    off_screen : bool, optional
        Passed to :class:`pyvista.Plotter`.
    window_size : (width, height), optional
        Default: 400 pixels wide per column, 400 high per row.
    **common
        :func:`show_mesh` arguments applied to every mesh (e.g. ``edges=True``).

    Returns
    -------
    pyvista.Plotter

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> pl = show_meshes([(V, F), (V, F, [0, 1, 2, 3])],
    ...                  show=False, off_screen=True)  # doctest: +SKIP
    """
    if isinstance(meshes, (str, bytes)) or not hasattr(meshes, "__len__") or len(meshes) == 0:
        raise DDGInputError("meshes should be a non-empty list of (V, F), (V, F, scalars) or dicts")
    items = []
    for i, item in enumerate(meshes):
        if isinstance(item, dict):
            if "V" not in item or "F" not in item:
                raise DDGInputError(f"meshes[{i}] is a dict without the keys 'V' and 'F'")
            items.append(dict(item))
        elif isinstance(item, (tuple, list)) and len(item) in (2, 3):
            d = {"V": item[0], "F": item[1]}
            if len(item) == 3:
                d["scalars"] = item[2]
            items.append(d)
        else:
            raise DDGInputError(
                f"meshes[{i}] should be (V, F), (V, F, scalars) or a dict, "
                f"got {type(item).__name__}"
            )
    k = len(items)
    if shape is None:
        shape = (1, k)
    try:
        rows, cols = (int(shape[0]), int(shape[1]))
    except (TypeError, ValueError, IndexError):
        raise DDGInputError(f"shape should be (rows, cols), got {shape!r}") from None
    if rows < 1 or cols < 1 or rows * cols < k:
        raise DDGInputError(f"shape {shape} has {rows * cols} views for {k} meshes")
    if titles is not None and len(titles) != k:
        raise DDGInputError(f"titles should have one entry per mesh ({k}), got {len(titles)}")
    if window_size is None:
        window_size = (400 * cols, 400 * rows)
    pl = _new_plotter(None, off_screen, shape=(rows, cols), window_size=window_size)
    used_labels: set[str] = set()
    for i, d in enumerate(items):
        pl.subplot(i // cols, i % cols)
        kwargs = dict(common)
        kwargs.update({key: val for key, val in d.items() if key not in ("V", "F")})
        if titles is not None:
            kwargs.setdefault("title", titles[i])
        if kwargs.get("scalars") is not None:
            # pyvista merges scalar bars of the same title into one colour range: keep them apart
            label = kwargs.get("scalar_bar_title") or kwargs.get("title") or "value"
            while label in used_labels:
                label += " "
            used_labels.add(label)
            kwargs["scalar_bar_title"] = label
        show_mesh(d["V"], d["F"], plotter=pl, show=False, **kwargs)
    if link_views and k > 1:
        pl.link_views()
    if show:
        pl.show()
    return pl


def show_curve_3d(
    P,
    values=None,
    *,
    closed: bool = False,
    tube_radius: float | None = None,
    cmap=None,
    clim=None,
    symmetric: bool = False,
    color="black",
    line_width: float = 4.0,
    vectors=None,
    vector_scale: float | None = None,
    every: int = 1,
    title: str | None = None,
    scalar_bar_title: str | None = None,
    plotter=None,
    show: bool = True,
    off_screen: bool | None = None,
    camera_position=None,
):
    """Draw a space curve (a polyline) with pyvista, optionally coloured and with frame arrows.

    Parameters
    ----------
    P : (n, 3) or (n, 2) array
        The polyline's points (planar curves get z = 0).
    values : (n,) array, optional
        Per-point values to colour by (curvature, torsion, ...).
    closed : bool
        Join the last point to the first.
    tube_radius : float, optional
        Draw a tube of this radius instead of a line.
    vectors : (n, 3) array or dict, optional
        Arrows at the points; a dict ``{label: (n, 3) array}`` draws several families (a Frenet
        frame: tangent, normal, binormal) in red, green, blue, orange, purple, in that order.
    vector_scale : float, optional
        Arrow length per unit of the vectors; default a twentieth of the bounding-box diagonal for
        unit vectors.
    every : int
        Draw the arrows at every ``every``-th point only (a frame along a finely sampled curve).
    plotter, show, off_screen, title, cmap, clim, symmetric, scalar_bar_title, camera_position
        As in :func:`show_mesh`.

    Returns
    -------
    pyvista.Plotter
    """
    P = as_points(P, "P")
    if P.shape[1] == 2:
        P = np.column_stack([P, np.zeros(len(P))])
    n = P.shape[0]
    import pyvista as pv

    idx = np.arange(n)
    if closed:
        idx = np.append(idx, 0)
    line = pv.PolyData(P, lines=np.concatenate([[len(idx)], idx]))
    pl = _new_plotter(plotter, off_screen)
    if values is not None:
        vals, _ = _scalars_association(values, n, -1, "point", name="values")
        label = scalar_bar_title or title or "value"
        line.point_data[label] = vals
        geom = line.tube(radius=float(tube_radius)) if tube_radius else line
        pl.add_mesh(
            geom,
            scalars=label,
            cmap=cmap or (_DIVERGING if symmetric else _SEQUENTIAL),
            clim=_color_limits(vals, clim, symmetric),
            line_width=line_width,
            render_lines_as_tubes=tube_radius is None,
            scalar_bar_args=_scalar_bar_args(label),
        )
        _space_bar_title(pl, label)
    else:
        geom = line.tube(radius=float(tube_radius)) if tube_radius else line
        pl.add_mesh(
            geom, color=color, line_width=line_width, render_lines_as_tubes=tube_radius is None
        )
    every = as_positive_int(every, "every")
    if vectors is not None:
        diag = _bbox_diagonal(P)
        palette = ["tab:red", "tab:green", "tab:blue", "tab:orange", "tab:purple"]
        fam = vectors if isinstance(vectors, dict) else {"vectors": vectors}
        for j, (label, vec) in enumerate(fam.items()):
            scale = vector_scale if vector_scale is not None else 0.05 * diag
            vec = as_vertices(
                vec, f"vectors[{label!r}]" if isinstance(vectors, dict) else "vectors", dim=3
            )
            if vec.shape[0] != n:
                raise DDGInputError(
                    f"vectors should have one row per point, shape ({n}, 3); got {vec.shape}"
                )
            pl.add_arrows(
                P[::every],
                vec[::every],
                mag=float(scale),
                color=palette[j % len(palette)],
                label=str(label),
            )
    if title:
        pl.add_text(title, position="upper_edge", font_size=_TITLE_SIZE)
    if camera_position is not None:
        pl.camera_position = camera_position
    if show:
        pl.show()
    return pl


def screenshot(plotter) -> np.ndarray:
    """Return the image of a plotter as an (h, w, 3) uint8 array.

    Works on a plotter that has not been shown (it is rendered off screen; the plotter must have
    been made with ``off_screen=True`` or ``PYVISTA_OFF_SCREEN=true``) and on one already shown and
    closed (its last image).

    Parameters
    ----------
    plotter : pyvista.Plotter

    Returns
    -------
    (h, w, 3) uint8 array
    """
    import pyvista as pv

    if not isinstance(plotter, pv.Plotter):
        raise DDGInputError(f"plotter should be a pyvista.Plotter, got {type(plotter).__name__}")
    if plotter.render_window is None:
        if plotter.last_image is None:
            raise DDGInputError(
                "plotter was closed without keeping an image; call screenshot before show"
            )
        img = plotter.last_image
    else:
        img = plotter.screenshot(return_img=True)
    img = np.asarray(img)
    return np.ascontiguousarray(img[..., :3], dtype=np.uint8)


# --------------------------------------------------------------------------------------------
# matplotlib: curves, convergence, UV maps
# --------------------------------------------------------------------------------------------
def _axes(ax, projection=None):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    if projection is None:
        _, ax = plt.subplots()
    else:
        fig = plt.figure()
        ax = fig.add_subplot(projection=projection)
    return ax


def plot_curve(
    P,
    values=None,
    ax=None,
    closed: bool = True,
    *,
    cmap=None,
    clim=None,
    symmetric: bool = False,
    colorbar: bool = True,
    color="black",
    linewidth: float = 2.0,
    markers: bool = False,
    label: str | None = None,
    colorbar_label: str | None = None,
    equal: bool = True,
):
    """Draw a planar polyline with matplotlib, optionally coloured by per-vertex values.

    Parameters
    ----------
    P : (n, 2) array
        The polyline's points (an (n, 3) array is drawn through its x and y columns).
    values : (n,) array, optional
        One value per vertex (e.g. a discrete curvature). Each vertex colours the two half-edges
        that meet at it, so a vertex quantity is seen where it lives.
    ax : matplotlib Axes, optional
        Draw here; default a new figure.
    closed : bool
        Join the last point to the first.
    cmap, clim, symmetric
        Colormap, colour range, and whether the range is centred at 0 (diverging colormap).
    colorbar : bool
        Add a colour bar when ``values`` is given.
    color, linewidth, markers, label
        Line colour (without values), width, dots at the vertices, legend label.
    colorbar_label : str, optional
        Label of the colour bar.
    equal : bool
        Equal aspect ratio.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> ax = plot_curve(np.column_stack([np.cos(t), np.sin(t)]), values=np.ones(8))
    >>> len(ax.collections)
    1
    """
    P = as_points(P, "P")
    P2 = P[:, :2]
    n = P2.shape[0]
    ax = _axes(ax)
    if values is None:
        Q = np.vstack([P2, P2[:1]]) if closed else P2
        ax.plot(
            Q[:, 0],
            Q[:, 1],
            color=color,
            lw=linewidth,
            label=label,
            marker="o" if markers else None,
            ms=3,
        )
    else:
        from matplotlib.collections import LineCollection

        vals, _ = _scalars_association(values, n, -1, "point", name="values")
        nxt = np.roll(np.arange(n), -1)
        prv = np.roll(np.arange(n), 1)
        mid_next = 0.5 * (P2 + P2[nxt])
        mid_prev = 0.5 * (P2 + P2[prv])
        seg_a = np.stack([mid_prev, P2], axis=1)  # half-edge arriving at vertex i
        seg_b = np.stack([P2, mid_next], axis=1)  # half-edge leaving vertex i
        keep_a = np.ones(n, bool)
        keep_b = np.ones(n, bool)
        if not closed:
            keep_a[0] = False
            keep_b[-1] = False
        segs = np.concatenate([seg_a[keep_a], seg_b[keep_b]])
        cols = np.concatenate([vals[keep_a], vals[keep_b]])
        lo, hi = _color_limits(vals, clim, symmetric)
        lc = LineCollection(
            segs,
            cmap=cmap or (_DIVERGING if symmetric else _SEQUENTIAL),
            linewidths=linewidth,
            label=label,
        )
        lc.set_array(cols)
        lc.set_clim(lo, hi)
        ax.add_collection(lc)
        if markers:
            ax.scatter(
                P2[:, 0], P2[:, 1], c=vals, cmap=lc.get_cmap(), vmin=lo, vmax=hi, s=12, zorder=3
            )
        ax.autoscale_view()
        if colorbar:
            cb = ax.figure.colorbar(lc, ax=ax)
            if colorbar_label:
                cb.set_label(colorbar_label)
    if equal:
        ax.set_aspect("equal", adjustable="datalim")
    return ax


def _positive_1d(x, name: str) -> np.ndarray:
    a = np.asarray(x)
    if a.dtype == object or a.ndim != 1 or a.dtype.kind not in "biuf":
        raise DDGInputError(
            f"{name} should be a 1D array of real numbers, got shape {a.shape} and dtype {a.dtype}"
        )
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has NaN or inf entries")
    if (a <= 0).any():
        bad = int(np.flatnonzero(a <= 0)[0])
        raise DDGInputError(
            f"{name} should be positive (a log-log fit needs it); entry {bad} is {a[bad]}"
        )
    return a


def fitted_order(h, err) -> float:
    """Return the convergence order ``p`` of ``err ≈ C h^p``, fitted by least squares in log space.

    Parameters
    ----------
    h : (k,) array
        Positive mesh sizes (edge lengths, 1/n, ...), k >= 2, not all equal.
    err : (k,) array
        Positive errors.

    Returns
    -------
    float
        The slope ``p`` of the least-squares line ``log err = p log h + log C``.

    Notes
    -----
    .. math:: p = \\frac{\\sum_i (x_i - \\bar x)(y_i - \\bar y)}{\\sum_i (x_i - \\bar x)^2},
              \\quad x_i = \\log h_i,\\; y_i = \\log \\mathrm{err}_i.

    An error that halves when ``h`` halves has order 1; one that quarters, order 2.

    Examples
    --------
    >>> round(fitted_order([0.1, 0.05, 0.025], [3e-2, 7.5e-3, 1.875e-3]), 6)
    2.0
    """
    h = _positive_1d(h, "h")
    e = _positive_1d(err, "err")
    if h.shape != e.shape:
        raise DDGInputError(
            f"h and err should have the same length, got {h.shape[0]} and {e.shape[0]}"
        )
    if h.shape[0] < 2:
        raise DDGInputError(f"a fitted order needs at least 2 samples, got {h.shape[0]}")
    x, y = np.log(h), np.log(e)
    dx = x - x.mean()
    sxx = float(dx @ dx)
    if sxx <= 1e-300:
        raise DDGInputError("h should hold at least two different sizes; all entries are equal")
    return float(dx @ (y - y.mean()) / sxx)


def convergence_plot(
    h,
    errors,
    ax=None,
    xlabel: str = "mesh size h",
    ylabel: str = "error",
    *,
    title: str | None = None,
    markers: str = "o",
    reference_orders=(),
):
    """Log-log plot of errors against mesh size, the fitted order of each written in the legend.

    Parameters
    ----------
    h : (k,) array
        Positive mesh sizes.
    errors : dict of str -> (k,) array
        One positive error sequence per method, e.g. ``{"two_sin": e1, "two_tan": e2}``.
    ax : matplotlib Axes, optional
        Draw here; default a new figure.
    xlabel, ylabel, title : str
        Axis labels and title.
    markers : str
        Matplotlib marker of the data points.
    reference_orders : iterable of float
        Dashed reference slopes ``h^p`` drawn through the first error sequence's first point.

    Returns
    -------
    ax : matplotlib Axes
    orders : dict of str -> float
        The fitted order of each sequence (see :func:`fitted_order`).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> h = np.array([0.1, 0.05, 0.025])
    >>> ax, orders = convergence_plot(h, {"a": h**2, "b": 3 * h})
    >>> {k: round(v, 6) for k, v in orders.items()}
    {'a': 2.0, 'b': 1.0}
    """
    h = _positive_1d(h, "h")
    if not isinstance(errors, dict) or len(errors) == 0:
        raise DDGInputError(
            "errors should be a non-empty dict mapping a label to an array of errors"
        )
    orders = {}
    for label, err in errors.items():
        e = _positive_1d(err, f"errors[{label!r}]")
        if e.shape != h.shape:
            raise DDGInputError(
                f"errors[{label!r}] should have one entry per mesh size ({h.shape[0]}), "
                f"got {e.shape[0]}"
            )
        orders[label] = fitted_order(h, e)
    from matplotlib.ticker import NullFormatter

    ax = _axes(ax)
    order = np.argsort(h)
    first = None
    for label, err in errors.items():
        e = np.asarray(err, dtype=np.float64)
        ax.loglog(h[order], e[order], marker=markers, label=f"{label} (order {orders[label]:.2f})")
        if first is None:
            first = e[order]
    for p, dashes in zip(reference_orders, itertools.cycle(("--", ":", "-."))):  # tell apart
        ref = first[-1] * (h[order] / h[order][-1]) ** float(p)
        ax.loglog(h[order], ref, "k", ls=dashes, lw=0.8, label=f"$h^{{{p:g}}}$")
    if np.ceil(np.log10(h.min())) <= np.floor(np.log10(h.max())):  # a power of ten is labelled
        ax.xaxis.set_minor_formatter(NullFormatter())  # labelled minor ticks would collide
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return ax, orders


def _signed_uv_areas(UV: np.ndarray, F: np.ndarray) -> np.ndarray:
    a, b, c = UV[F[:, 0]], UV[F[:, 1]], UV[F[:, 2]]
    return 0.5 * (
        (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    )


def _uv_and_faces(UV, F):
    UV = as_vertices(UV, "UV", dim=2)
    F = as_faces(F, UV.shape[0], "F")
    return UV, F


def plot_uv(
    UV, F, ax=None, flipped=None, *, color="0.3", flipped_color="tab:red", linewidth=0.5, title=None
):
    """Draw a 2D parametrization (a planar triangulation) with its flipped triangles filled.

    Parameters
    ----------
    UV : (n, 2) float64 array
        Parameter positions of the vertices.
    F : (m, 3) int64 array
        Triangles, 0-based.
    ax : matplotlib Axes, optional
        Draw here; default a new figure.
    flipped : (m,) bool array or False, optional
        Faces to highlight. By default, the faces whose signed area in the plane has the sign
        opposite to the majority (the sign of the total signed area), i.e. the triangles the map
        turns over; zero-area faces count as flipped. ``False`` highlights none.
    color, flipped_color, linewidth, title
        Edge colour, fill of flipped faces, edge width, title.

    Returns
    -------
    matplotlib Axes
        Its legend says how many faces are flipped.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> UV = [[0, 0], [1, 0], [0, 1], [1, 1]]
    >>> ax = plot_uv(UV, [[0, 1, 2], [1, 3, 2]])
    """
    UV, F = _uv_and_faces(UV, F)
    m = F.shape[0]
    if flipped is None:
        area = _signed_uv_areas(UV, F)
        sign = 1.0 if area.sum() >= 0 else -1.0
        mask = sign * area <= 0
    elif flipped is False:
        mask = np.zeros(m, dtype=bool)
    else:
        mask = np.asarray(flipped)
        if mask.shape != (m,) or mask.dtype != bool:
            raise DDGInputError(
                f"flipped should be a boolean mask with one entry per face, shape ({m},); "
                f"got shape {mask.shape} and dtype {mask.dtype}"
            )
    import matplotlib.tri as mtri

    ax = _axes(ax)
    tri = mtri.Triangulation(UV[:, 0], UV[:, 1], F)
    ax.triplot(tri, color=color, lw=linewidth)
    if mask.any():
        from matplotlib.collections import PolyCollection

        polys = PolyCollection(
            UV[F[mask]],
            facecolors=flipped_color,
            edgecolors=flipped_color,
            alpha=0.8,
            label=f"{int(mask.sum())} flipped face(s)",
        )
        ax.add_collection(polys)
        ax.legend(loc="upper right")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return ax


def _checker_image(
    n_checks: int, colors=((0.95, 0.95, 0.95), (0.15, 0.35, 0.75)), pixels: int = 16
):
    ij = np.arange(n_checks * pixels) // pixels
    board = (ij[:, None] + ij[None, :]) % 2
    c = np.asarray(colors, dtype=np.float64)
    return (255 * c[board]).astype(np.uint8)


def checkerboard_texture_plot(
    V,
    F,
    UV,
    *,
    n_checks: int = 10,
    normalize: bool = True,
    edges: bool = False,
    title: str | None = None,
    plotter=None,
    show: bool = True,
    off_screen: bool | None = None,
    window_size=None,
    camera_position=None,
):
    """Draw a surface textured with a checkerboard through its parametrization ``UV``.

    A map with little angle distortion (conformal) keeps the squares square; one with little area
    distortion keeps them the same size; flipped or collapsed triangles show as tangles.

    Parameters
    ----------
    V : (n, 3) float64 array
        Vertex positions.
    F : (m, 3) int64 array
        Triangles, 0-based.
    UV : (n, 2) float64 array
        Parameter positions of the vertices.
    n_checks : int
        Squares along each side of the unit parameter square.
    normalize : bool
        Scale ``UV`` uniformly (same factor in u and v, so angles are kept) to fit the unit square
        first; otherwise the texture repeats with period 1 in u and v.
    edges, title, plotter, show, off_screen, window_size, camera_position
        As in :func:`show_mesh`.

    Returns
    -------
    pyvista.Plotter

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.2]]
    >>> pl = checkerboard_texture_plot(V, [[0, 1, 2], [1, 3, 2]], [[0, 0], [1, 0], [0, 1], [1, 1]],
    ...                                show=False, off_screen=True)  # doctest: +SKIP
    """
    V, F = as_mesh(V, F)
    UV = as_vertices(UV, "UV", dim=2)
    if UV.shape[0] != V.shape[0]:
        raise DDGInputError(
            f"UV should have one row per vertex, shape ({V.shape[0]}, 2); got shape {UV.shape}"
        )
    n_checks = as_positive_int(n_checks, "n_checks")
    import pyvista as pv

    T = UV.copy()
    if normalize:
        lo = T.min(axis=0)
        span = float((T.max(axis=0) - lo).max())
        T = (T - lo) / (span if span > 0 else 1.0)
    mesh = to_pyvista(V, F)
    mesh.active_texture_coordinates = T
    tex = pv.Texture(_checker_image(n_checks))
    tex.interpolate = False
    tex.repeat = True
    pl = _new_plotter(plotter, off_screen, window_size=window_size)
    pl.add_mesh(mesh, texture=tex, show_edges=edges)
    if title:
        pl.add_text(title, position="upper_edge", font_size=_TITLE_SIZE)
    if camera_position is not None:
        pl.camera_position = camera_position
    if show:
        pl.show()
    return pl
