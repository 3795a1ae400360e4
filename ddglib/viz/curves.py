"""Curves in the plane (matplotlib) and in space (pyvista), coloured by a quantity, with
their tangents or normals as arrows."""

from __future__ import annotations

import numpy as np

from ..validation import DDGInputError, as_points, as_positive_int, as_vertices
from ._common import (
    DIVERGING,
    SEQUENTIAL,
    TITLE_SIZE,
    axes,
    bbox_diagonal,
    color_limits,
    new_plotter,
    scalar_bar_args,
    scalars_association,
    space_bar_title,
)

__all__ = [
    "show_curve_3d",
    "plot_curve",
]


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
    pl = new_plotter(plotter, off_screen)
    if values is not None:
        vals, _ = scalars_association(values, n, -1, "point", name="values")
        label = scalar_bar_title or title or "value"
        line.point_data[label] = vals
        geom = line.tube(radius=float(tube_radius)) if tube_radius else line
        pl.add_mesh(
            geom,
            scalars=label,
            cmap=cmap or (DIVERGING if symmetric else SEQUENTIAL),
            clim=color_limits(vals, clim, symmetric),
            line_width=line_width,
            render_lines_as_tubes=tube_radius is None,
            scalar_bar_args=scalar_bar_args(label),
        )
        space_bar_title(pl, label)
    else:
        geom = line.tube(radius=float(tube_radius)) if tube_radius else line
        pl.add_mesh(
            geom, color=color, line_width=line_width, render_lines_as_tubes=tube_radius is None
        )
    every = as_positive_int(every, "every")
    if vectors is not None:
        diag = bbox_diagonal(P)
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
        pl.add_text(title, position="upper_edge", font_size=TITLE_SIZE)
    if camera_position is not None:
        pl.camera_position = camera_position
    if show:
        pl.show()
    return pl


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
    ax = axes(ax)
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

        vals, _ = scalars_association(values, n, -1, "point", name="values")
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
        lo, hi = color_limits(vals, clim, symmetric)
        lc = LineCollection(
            segs,
            cmap=cmap or (DIVERGING if symmetric else SEQUENTIAL),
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
