"""3D views of triangle meshes and parametric surfaces with pyvista, coloured by a quantity."""

from __future__ import annotations

import numpy as np

from ..parametric import parametric_mesh
from ..validation import (
    DDGInputError,
    as_mesh,
    as_positive_int,
    as_vertex_uv,
    as_vertices,
    check_choice,
)
from ._common import (
    DIVERGING,
    SEQUENTIAL,
    TITLE_SIZE,
    bbox_diagonal,
    color_limits,
    new_plotter,
    scalar_bar_args,
    scalars_association,
    space_bar_title,
)

__all__ = [
    "to_pyvista",
    "show_mesh",
    "show_surface",
    "show_meshes",
    "screenshot",
    "checkerboard_texture_plot",
]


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
        Passed on to :meth:`pyvista.Plotter.add_mesh`; a ``scalar_bar_args`` dict is merged
        into the kit's colour-bar settings (``{"fmt": "%.2g"}`` changes the number format only).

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
        values, association = scalars_association(scalars, n, m, association)
    elif association is not None:
        check_choice(association, "association", ("point", "cell"))
    import pyvista as pv  # noqa: F401  (fails early with a clear ImportError)

    mesh = to_pyvista(V, F)
    pl = new_plotter(plotter, off_screen, window_size=window_size)
    kwargs = dict(show_edges=edges, opacity=opacity, smooth_shading=smooth_shading)
    kwargs.update(add_mesh_kwargs)
    if values is not None:
        label = scalar_bar_title or title or "value"
        if association == "point":
            mesh.point_data[label] = values
        else:
            mesh.cell_data[label] = values
        mesh.set_active_scalars(label, preference=association)
        kwargs["scalar_bar_args"] = scalar_bar_args(label) | kwargs.get("scalar_bar_args", {})
        pl.add_mesh(
            mesh,
            scalars=label,
            preference=association,
            cmap=cmap or (DIVERGING if symmetric else SEQUENTIAL),
            clim=color_limits(values, clim, symmetric),
            **kwargs,
        )
        space_bar_title(pl, kwargs["scalar_bar_args"].get("title", label))
    else:
        pl.add_mesh(mesh, color=color, **kwargs)
    if vectors is not None:
        _add_vectors(pl, V, vectors, "vectors", vector_scale, vector_color, bbox_diagonal(V))
    if title:
        pl.add_text(title, position="upper_edge", font_size=TITLE_SIZE)
    if camera_position is not None:
        pl.camera_position = camera_position
    if show:
        pl.show()
    return pl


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
    pl = new_plotter(None, off_screen, shape=(rows, cols), window_size=window_size)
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
    UV = as_vertex_uv(UV, V.shape[0])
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
    pl = new_plotter(plotter, off_screen, window_size=window_size)
    pl.add_mesh(mesh, texture=tex, show_edges=edges)
    if title:
        pl.add_text(title, position="upper_edge", font_size=TITLE_SIZE)
    if camera_position is not None:
        pl.camera_position = camera_position
    if show:
        pl.show()
    return pl
