"""Discrete Gauss-Bonnet: the angle defects of a mesh add up to 2π times its Euler characteristic.

For a smooth compact surface M with boundary, :math:`\\int_M K\\,dA + \\int_{\\partial M} k_g\\,ds
= 2\\pi\\chi(M)`. On a triangle mesh the angle defect (:func:`ddglib.angle_defect`) plays both
parts at once: :math:`2\\pi - \\sum\\theta` at interior vertices (Gaussian curvature) and
:math:`\\pi - \\sum\\theta` at boundary vertices (geodesic curvature), and the identity holds
*exactly*, for every triangulation, not only in the limit:

.. math:: \\sum_i \\delta_i = 2\\pi V - \\pi V_\\partial - \\pi F = 2\\pi (V - E + F),

because every face's angles sum to π and, on a manifold mesh, ``2E = 3F + E_∂`` with
``E_∂ = V_∂`` boundary edges and vertices. The Euler characteristic comes from
:func:`ddglib.euler_characteristic`.
"""

from __future__ import annotations

import numpy as np

from .curvature import angle_defect
from .mesh import euler_characteristic

__all__ = ["total_gaussian_curvature", "gauss_bonnet_residual"]


def total_gaussian_curvature(V, F) -> float:
    """Total (integrated) curvature of a mesh: the sum of its angle defects, boundary included.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    total : float
        :math:`\\sum_i \\delta_i` in radians, with :math:`\\delta_i = 2\\pi - \\sum\\theta` at
        interior and :math:`\\pi - \\sum\\theta` at boundary vertices, i.e. the discrete
        :math:`\\int_M K\\,dA + \\int_{\\partial M} k_g\\,ds`. Equal to :math:`2\\pi\\chi` on a
        manifold mesh, up to rounding (about 1e-12 on meshes with 10⁵ faces). Dimensionless.

    Notes
    -----
    Only the boundary term makes the identity hold on surfaces with boundary: summing
    ``2π − Σθ`` everywhere (as ``igl.gaussian_curvature`` does) adds π per boundary vertex.

    Examples
    --------
    A tetrahedron (a sphere, χ = 2) and a single triangle (a disk, χ = 1):

    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> round(total_gaussian_curvature(V, F) / np.pi, 9)
    4.0
    >>> round(total_gaussian_curvature(V, [[0, 1, 2]]) / np.pi, 9)
    2.0
    """
    return float(np.sum(angle_defect(V, F)))


def gauss_bonnet_residual(V, F) -> float:
    """How far a mesh is from the discrete Gauss-Bonnet identity: ``Σ δ − 2πχ``.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    residual : float
        :func:`total_gaussian_curvature` minus :math:`2\\pi\\chi`, χ from
        :func:`ddglib.euler_characteristic` (counting only the vertices faces use). In radians.
        Rounding-level (≈ 1e-12) on every manifold mesh, whatever its shape or quality; a
        residual of a multiple of π points at a non-manifold edge or vertex, where the two
        counts disagree.

    Examples
    --------
    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> abs(gauss_bonnet_residual(V, F)) < 1e-12
    True
    """
    total = total_gaussian_curvature(V, F)
    return total - 2.0 * np.pi * euler_characteristic(V, F)
