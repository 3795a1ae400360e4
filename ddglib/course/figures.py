"""Pictures for the grading feedback: where on the mesh a student's result is wrong.

When a check of a per-vertex or per-face quantity fails, :mod:`ddglib.course.grading` calls
:func:`show_error_figure`, which displays a PNG in the running notebook (so it is saved in the
test cell's outputs and appears in the feedback next to the message): the mesh coloured by the
error ``|got - expected|`` (rows of an ``(n, k)`` result reduced by their norm), or, for a
parametrization, the triangles it flips. Drawing is best effort: without pyvista, without an
OpenGL context or outside a notebook no image is shown, and the verdict is the same.

:func:`compare_on_mesh` and :func:`compare_maps` draw a student's own result next to the
expected one (and their difference) for the "see your result" cells of the exercises.
"""

from __future__ import annotations

import io
import os

import numpy as np

from ..validation import DDGInputError, as_mesh

__all__ = [
    "error_values",
    "error_image",
    "flipped_faces_image",
    "show_error_figure",
    "compare_on_mesh",
    "compare_maps",
]

_WINDOW = (560, 420)


def error_values(V, F, got, expected) -> tuple[np.ndarray, str]:
    """Per-vertex or per-face error norm ``|got - expected|`` and its association.

    Parameters
    ----------
    V : (n, 3) float64 array
    F : (m, 3) int64 array
    got, expected : (n,), (n, k), (m,) or (m, k) arrays
        The student's result and the reference, one row per vertex or per face.

    Returns
    -------
    err : (n,) or (m,) float64 array
        Absolute error of each row (Euclidean norm over the row for ``(., k)`` arrays).
    association : {"point", "cell"}
        ``"point"`` when there is one row per vertex (preferred when ``n == m``).

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> err, where = error_values(V, [[0, 1, 2]], [[3.0, 4.0]] * 3, [[0.0, 0.0]] * 3)
    >>> err.tolist(), where
    ([5.0, 5.0, 5.0], 'point')
    """
    V, F = as_mesh(V, F)
    g = np.asarray(got, dtype=np.float64)
    e = np.asarray(expected, dtype=np.float64)
    if g.shape != e.shape or g.ndim not in (1, 2) or g.shape[0] not in (V.shape[0], F.shape[0]):
        raise DDGInputError(
            f"got and expected should have the same shape with one row per vertex "
            f"({V.shape[0]}) or per face ({F.shape[0]}); got shapes {g.shape} and {e.shape}"
        )
    d = np.abs(g - e) if g.ndim == 1 else np.linalg.norm(g - e, axis=1)
    d = np.where(np.isfinite(d), d, 0.0)
    return d, "point" if g.shape[0] == V.shape[0] else "cell"


def _png(img: np.ndarray) -> bytes:
    import matplotlib.image

    buf = io.BytesIO()
    matplotlib.image.imsave(buf, np.ascontiguousarray(img), format="png")
    return buf.getvalue()


def error_image(V, F, got, expected, *, title: str) -> bytes:
    """Render, off screen, the mesh coloured by the error of ``got`` against ``expected``.

    Parameters
    ----------
    V : (n, 3) float64 array
    F : (m, 3) int64 array
    got, expected : arrays with one row per vertex or per face (see :func:`error_values`)
    title : str
        Text at the top of the image (plain ASCII: VTK's font has no maths symbols).

    Returns
    -------
    bytes
        A PNG image.

    Notes
    -----
    Uses :func:`ddglib.viz.show_mesh` with a sequential colour map from 0 to the largest error,
    and the headless settings of :func:`ddglib.viz.setup_notebook` (EGL window, off screen).
    Raises ImportError without pyvista, and whatever VTK raises without an OpenGL context.
    """
    from .. import viz

    err, association = error_values(V, F, got, expected)
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    top = float(err.max(initial=0.0))
    pl = viz.show_mesh(
        V,
        F,
        scalars=err,
        association=association,
        clim=(0.0, top if top > 0 else 1.0),
        cmap="magma_r",
        title=title,
        scalar_bar_title="error",
        show=False,
        off_screen=True,
        window_size=_WINDOW,
    )
    try:
        pl.set_background("white")
        pl.camera_position = "iso"
        img = viz.screenshot(pl)
    finally:
        pl.close()
    return _png(img)


def flipped_faces_image(UV, F, flipped, *, title: str | None = None) -> bytes:
    """Draw a parametrization with its flipped triangles filled in red (matplotlib, Agg).

    Parameters
    ----------
    UV : (n, 2) float64 array
    F : (m, 3) int64 array
    flipped : (m,) bool array
        Faces to fill.
    title : str, optional

    Returns
    -------
    bytes
        A PNG image.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .. import viz

    fig = Figure(figsize=(5.0, 4.2), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    viz.plot_uv(UV, F, ax=ax, flipped=np.asarray(flipped, dtype=bool), title=title)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def _display_png(png: bytes) -> bool:
    from IPython import get_ipython
    from IPython.display import Image, display

    if get_ipython() is None:  # a plain Python process: nowhere to show it
        return False
    display(Image(data=png))
    return True


def _figures(V, F, got, expected, title, uv_faces):
    """The PNG images for a failed check (each drawn on its own; one failing skips only it)."""
    images = []
    try:
        images.append(error_image(V, F, got, expected, title=title))
    except Exception:  # no pyvista, no OpenGL, a shape that is not one row per vertex/face
        pass
    if uv_faces is not None:
        try:
            from ..viz.plots import signed_uv_areas

            UV = np.asarray(got, dtype=np.float64)
            Fu = np.asarray(uv_faces, dtype=np.int64)
            area = signed_uv_areas(UV, Fu)
            flipped = (1.0 if area.sum() >= 0 else -1.0) * area <= 0
            images.append(
                flipped_faces_image(
                    UV, Fu, flipped, title=f"{title}: {int(flipped.sum())} flipped face(s)"
                )
            )
        except Exception:
            pass
    return images


def show_error_figure(V, F, got, expected, *, title: str, uv_faces=None) -> bool:
    """Show the error pictures of a failed check in the running notebook; never raise.

    Parameters
    ----------
    V, F
        The mesh the result belongs to.
    got, expected
        The student's result and the reference, one row per vertex or per face.
    title : str
        Text at the top of the picture.
    uv_faces : (m, 3) int64 array, optional
        When given, ``got`` is an (n, 2) parametrization of the faces ``uv_faces``: a second
        picture shows it with the triangles it flips (signed area of the sign opposite to the
        majority, or zero) filled.

    Returns
    -------
    bool
        Whether a picture was shown. Any failure (no pyvista, no OpenGL, no IPython, odd shapes)
        gives False and no picture: it never changes the verdict.
    """
    shown = False
    try:
        for png in _figures(V, F, got, expected, title, uv_faces):
            shown = _display_png(png) or shown
    except Exception:  # drawing is best effort; the message alone is the verdict
        return shown
    return shown


def _student_array(got, expected, name: str) -> np.ndarray | None:
    """The student's result as a float array of the expected shape, or None (said why)."""
    try:
        g = np.asarray(got, dtype=np.float64)
    except (TypeError, ValueError):
        print(
            f"{name}: your result is a {type(got).__name__}, not an array of numbers: "
            "nothing to draw"
        )
        return None
    if g.shape != np.shape(expected):
        print(
            f"{name}: your result has shape {g.shape}, the expected one {np.shape(expected)}: "
            "nothing to draw (the test above says more)"
        )
        return None
    return g


def compare_on_mesh(
    V, F, got, expected, *, title: str, scalar_bar_title: str = "value", show: bool = True
):
    """Draw a per-vertex (or per-face) result on the mesh next to the expected one and the error.

    Three linked views: the student's values and the expected ones on one colour scale (diverging
    and centred at 0 when the expected values change sign), and ``|got - expected|``.

    Parameters
    ----------
    V : (n, 3) float64 array
    F : (m, 3) int64 array
    got, expected : (n,) or (m,) arrays
        The student's result and the reference.
    title : str
        Names the quantity and the mesh; printed above the views.
    scalar_bar_title : str
        The quantity's symbol, in the view titles and on the colour bars (plain ASCII).
    show : bool
        Show the views (in the notebook) before returning.

    Returns
    -------
    pyvista.Plotter or None
        None, with a printed sentence, when ``got`` cannot be drawn (wrong shape, not numbers).
    """
    from .. import viz

    e = np.asarray(expected, dtype=np.float64)
    g = _student_array(got, e, title)
    if g is None:
        return None
    finite = np.concatenate([e[np.isfinite(e)], g[np.isfinite(g)]])
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    signed = e.min(initial=0.0) < 0 < e.max(initial=0.0)
    if signed:
        top = max(abs(low), abs(high))
        low, high = -top, top
    bad = ~np.isfinite(g)
    if bad.any():
        print(f"{title}: {int(bad.sum())} of your values are NaN or infinite (drawn as 0)")
        g = np.where(bad, 0.0, g)
    err = np.abs(g - e)
    worst = float(np.nanmax(err)) if np.isfinite(err).any() else 0.0
    same = worst <= 1e-9 * max(1.0, float(np.abs(e).max(initial=0.0)))  # equal up to rounding
    common = {
        "clim": (low, high if high > low else low + 1.0),
        "cmap": "RdBu_r" if signed else None,
    }
    name = scalar_bar_title
    views = [
        {"scalars": g, "title": f"your {name}", "scalar_bar_title": name, **common},
        {"scalars": e, "title": f"expected {name} (ddglib)", "scalar_bar_title": name, **common},
        {
            "scalars": np.where(np.isfinite(err), err, worst),
            "title": "no difference (up to rounding)"
            if same
            else f"difference, at most {worst:.2g}",
            "scalar_bar_title": "difference",
            "clim": (0.0, 1.0 if same else worst),
            "cmap": "magma_r",
            "scalar_bar_args": {"fmt": "%.2g"},
        },
    ]
    print(title)
    return viz.show_meshes(
        [{"V": V, "F": F, **view} for view in views], show=show, window_size=(1260, 420)
    )


def compare_maps(F, got, expected, *, title: str, show: bool = True):
    """Draw a student's parametrization next to the expected one, flipped triangles filled.

    Parameters
    ----------
    F : (m, 3) int64 array
    got, expected : (n, 2) arrays
        The student's UV coordinates and the reference's.
    title : str
        Names the map and the mesh.
    show : bool
        Show the figure (``plt.show()``) before returning.

    Returns
    -------
    matplotlib.figure.Figure or None
        None, with a printed sentence, when ``got`` cannot be drawn.
    """
    import matplotlib.pyplot as plt

    from .. import viz
    from ..viz.plots import signed_uv_areas

    e = np.asarray(expected, dtype=np.float64)
    g = _student_array(got, e, title)
    if g is None:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.8), constrained_layout=True)
    for ax, uv, who in ((axes[0], g, "yours"), (axes[1], e, "expected (ddglib)")):
        area = signed_uv_areas(uv, np.asarray(F, dtype=np.int64))
        flipped = (1.0 if area.sum() >= 0 else -1.0) * area <= 0
        mirrored = ", mirrored (clockwise)" if area.sum() < 0 else ""
        red = " (red)" if flipped.any() else ""
        viz.plot_uv(
            uv,
            F,
            ax=ax,
            flipped=flipped,
            title=f"{who}: {int(flipped.sum())} flipped{red}{mirrored}",
        )
        if ax.get_legend() is not None:  # the title says it; a legend box would hide the map
            ax.get_legend().remove()
    worst = float(np.nanmax(np.linalg.norm(g - e, axis=1))) if len(e) else 0.0
    fig.suptitle(f"{title} (largest distance between yours and expected: {worst:.2g})")
    if show:
        plt.show()
    return fig
