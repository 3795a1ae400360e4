"""Plots of measurements: convergence orders on log-log axes, and 2D parametrizations with
their flipped triangles."""

from __future__ import annotations

import itertools

import numpy as np

from ..validation import DDGInputError, as_faces, as_mask, as_positive_values, as_vertices
from ._common import axes

__all__ = [
    "fitted_order",
    "convergence_plot",
    "plot_uv",
]

_FIT = " (a log-log fit needs it)"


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
    h = as_positive_values(h, "h", _FIT)
    e = as_positive_values(err, "err", _FIT)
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
    h = as_positive_values(h, "h", _FIT)
    if not isinstance(errors, dict) or len(errors) == 0:
        raise DDGInputError(
            "errors should be a non-empty dict mapping a label to an array of errors"
        )
    orders = {}
    for label, err in errors.items():
        e = as_positive_values(err, f"errors[{label!r}]", _FIT)
        if e.shape != h.shape:
            raise DDGInputError(
                f"errors[{label!r}] should have one entry per mesh size ({h.shape[0]}), "
                f"got {e.shape[0]}"
            )
        orders[label] = fitted_order(h, e)
    from matplotlib.ticker import NullFormatter

    ax = axes(ax)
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


def signed_uv_areas(UV: np.ndarray, F: np.ndarray) -> np.ndarray:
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
        area = signed_uv_areas(UV, F)
        sign = 1.0 if area.sum() >= 0 else -1.0
        mask = sign * area <= 0
    elif flipped is False:
        mask = np.zeros(m, dtype=bool)
    else:
        mask = as_mask(flipped, m, "flipped", of="face", indices=False)
    import matplotlib.tri as mtri

    ax = axes(ax)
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
