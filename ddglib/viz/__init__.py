"""Drawing helpers for the lectures: 3D views with pyvista, plots with matplotlib.

This package is not star-imported by :mod:`ddglib`; notebooks import it as ``from ddglib import
viz``. pyvista and matplotlib are imported inside the functions, so ``import ddglib`` stays light
and the library works without them. Drawing only: the geometry it draws comes from the rest of
ddglib (``viz.parametric_mesh`` is :func:`ddglib.parametric.parametric_mesh`, kept here for the
notebooks that call it so).

================================  ===============================================================
:mod:`~ddglib.viz.notebook`       :func:`setup_notebook`: pyvista's and matplotlib's backends
:mod:`~ddglib.viz.meshes`         3D views of meshes and surfaces: :func:`show_mesh`,
                                  :func:`show_meshes`, :func:`show_surface`,
                                  :func:`checkerboard_texture_plot`, :func:`screenshot`
:mod:`~ddglib.viz.curves`         :func:`plot_curve` (2D), :func:`show_curve_3d`
:mod:`~ddglib.viz.plots`          :func:`convergence_plot`, :func:`fitted_order`, :func:`plot_uv`
================================  ===============================================================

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

from ..parametric import parametric_mesh
from .curves import plot_curve, show_curve_3d
from .meshes import (
    checkerboard_texture_plot,
    screenshot,
    show_mesh,
    show_meshes,
    show_surface,
    to_pyvista,
)
from .notebook import setup_notebook
from .plots import convergence_plot, fitted_order, plot_uv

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
