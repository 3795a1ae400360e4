r"""Triangle shape quality: angles, aspect and radius ratios, edge-length ratios, obtuse triangles.

Numerical methods on meshes care about triangle *shape*. Small angles make cotangent weights
huge (stiff, ill-conditioned systems); large angles make them negative: the cotan weight of an
edge, :math:`\tfrac12(\cot\alpha + \cot\beta)`, is negative exactly when the two angles opposite
the edge sum to more than π (a non-Delaunay edge), which can break the maximum principle of the
cotan Laplacian and fold harmonic parametrizations (see :func:`ddglib.harmonic_map`). An obtuse
triangle also puts its circumcentre outside itself, which is why the mixed Voronoi cell of
Meyer et al. treats obtuse triangles apart (:func:`ddglib.mass_matrix`). Remeshing for
"triangle shape" aims at angles near 60°.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .operators import corner_angles, face_areas, squared_edge_lengths
from .validation import as_mesh

__all__ = ["TriangleQuality", "triangle_quality"]


@dataclass(frozen=True)
class TriangleQuality:
    r"""Per-face shape measures of a triangle mesh (see :func:`triangle_quality`).

    Attributes
    ----------
    angles : (m, 3) float64
        Angle in radians at corner ``F[:, i]``; rows sum to π.
    min_angle, max_angle : (m,) float64
        Smallest and largest angle of each face, radians.
    aspect_ratio : (m,) float64
        :math:`R / (2r)` (circumradius over twice the inradius): 1 for the equilateral triangle,
        larger otherwise, unbounded for slivers.
    radius_ratio : (m,) float64
        :math:`2r / R \in (0, 1]`, the reciprocal: 1 for the equilateral triangle, near 0 for
        slivers.
    edge_ratio : (m,) float64
        Longest over shortest edge of each face, >= 1.
    obtuse : (m,) bool
        Faces with an angle larger than π/2 (by more than 1e-12 rad, so right triangles of a grid
        are not obtuse).
    area : (m,) float64
        Face areas.
    edge_length_max_over_min : float
        Longest edge of the mesh over its shortest.
    """

    angles: np.ndarray
    min_angle: np.ndarray
    max_angle: np.ndarray
    aspect_ratio: np.ndarray
    radius_ratio: np.ndarray
    edge_ratio: np.ndarray
    obtuse: np.ndarray
    area: np.ndarray
    edge_length_max_over_min: float

    def summary(self) -> dict:
        """Mesh-wide numbers, with the names and units of the shared meshes' manifest.

        Keys: ``min_angle_deg``, ``max_angle_deg`` (over all faces, degrees), ``frac_obtuse_F``
        (fraction of obtuse faces), ``frac_F_minangle<10deg``, ``edge_len_max/min``, and
        ``aspect_ratio_max``, ``aspect_ratio_mean``, ``radius_ratio_min``, ``n_faces``.
        """
        return {
            "n_faces": int(self.min_angle.size),
            "min_angle_deg": float(np.degrees(self.min_angle.min())),
            "max_angle_deg": float(np.degrees(self.max_angle.max())),
            "frac_obtuse_F": float(self.obtuse.mean()),
            "frac_F_minangle<10deg": float(np.mean(self.min_angle < np.radians(10.0))),
            "edge_len_max/min": float(self.edge_length_max_over_min),
            "aspect_ratio_max": float(self.aspect_ratio.max()),
            "aspect_ratio_mean": float(self.aspect_ratio.mean()),
            "radius_ratio_min": float(self.radius_ratio.min()),
        }


def triangle_quality(V, F) -> TriangleQuality:
    r"""Shape measures of every triangle: angles, aspect ratio, radius ratio, edge ratio, obtuse.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are refused (their angles and radii are undefined).

    Returns
    -------
    TriangleQuality
        Per-face arrays and ``summary()`` (see :class:`TriangleQuality`).

    Notes
    -----
    With edge lengths :math:`a, b, c`, area :math:`A` and semi-perimeter :math:`s`, the
    circumradius is :math:`R = abc / (4A)` and the inradius :math:`r = A / s`, so

    .. math:: \frac{R}{2r} = \frac{abc\,s}{8A^2} = \frac{abc}{(b + c - a)(c + a - b)(a + b - c)},

    which is 1 exactly for the equilateral triangle (Euler's inequality :math:`R \ge 2r`). All
    measures are dimensionless and invariant under rigid motions and scaling. A face is obtuse
    when its largest angle exceeds π/2; the cotan weight of an edge is negative exactly when
    the angles opposite it (one in each adjacent face) sum to more than π, which needs at least
    one obtuse angle, so a mesh without obtuse triangles has no negative cotan weights.

    References
    ----------
    J. R. Shewchuk, "What is a good linear finite element? Interpolation, conditioning,
    anisotropy, and quality measures", 2002. M. Botsch, L. Kobbelt, M. Pauly, P. Alliez and
    B. Lévy, *Polygon Mesh Processing*, A K Peters 2010, chapter 6 (remeshing).

    Examples
    --------
    An equilateral triangle and a right isosceles one:

    >>> V = [[0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0], [0, 1, 0]]
    >>> q = triangle_quality(V, [[0, 1, 2], [0, 1, 3]])
    >>> np.round(q.aspect_ratio, 6), np.round(np.degrees(q.max_angle), 6), q.obtuse
    (array([1.      , 1.207107]), array([60., 90.]), array([False, False]))
    """
    V, F = as_mesh(V, F, nondegenerate=True)
    angles = corner_angles(V, F)
    area = face_areas(V, F)
    lengths = np.sqrt(squared_edge_lengths(V, F))  # of the edge opposite each corner
    a, b, c = lengths.T
    s = 0.5 * (a + b + c)
    circumradius = a * b * c / (4.0 * area)
    inradius = area / s
    aspect = circumradius / (2.0 * inradius)
    max_angle = angles.max(axis=1)
    return TriangleQuality(
        angles=angles,
        min_angle=angles.min(axis=1),
        max_angle=max_angle,
        aspect_ratio=aspect,
        radius_ratio=1.0 / aspect,
        edge_ratio=lengths.max(axis=1) / lengths.min(axis=1),
        obtuse=max_angle > np.pi / 2 + 1e-12,
        area=area,
        edge_length_max_over_min=float(lengths.max() / lengths.min()),
    )
