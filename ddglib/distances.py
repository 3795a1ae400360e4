r"""Distances between points and triangle meshes, and the Hausdorff distance between two meshes.

The distance from a point ``p`` to a triangle mesh is the distance to the nearest point of the
*surface* (faces, edges and vertices alike), not to the nearest vertex. :func:`point_mesh_distance`
computes it exactly, triangle by triangle, with Ericson's classification of the seven Voronoi
regions of a triangle; a spatial index (k-d trees over triangle centroids) keeps the number of
triangles tested per point small. :func:`hausdorff_distance` measures how far apart two surfaces
are,

.. math::

    d_H(A, B) = \max\Big\{\sup_{a \in A} d(a, B),\ \sup_{b \in B} d(b, A)\Big\},

sampling ``A`` densely and bounding what the samples miss.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .validation import DDGInputError, as_mesh, as_number, as_points, as_positive_int

__all__ = [
    "point_triangle_distance",
    "point_mesh_distance",
    "hausdorff_distance",
    "HausdorffBounds",
]

# Number of (point, triangle) pairs handled at once: bounds the temporary memory to ~100 MB.
_PAIR_CHUNK = 400_000
# Nearest centroids per size group whose triangles give the first upper bound.
_FIRST_K = 4
_EDGES = ((0, 1), (1, 2), (2, 0))
# Nearest centroids per size group taken in the first round of the exact search.
_ROUND_K = 8
# Threads of the k-d tree queries (-1: all cores).
_WORKERS = -1


def _closest_points_on_triangles(P, A, B, C):
    """Closest points of triangles ``ABC`` to points ``P``, all (k, 3), pair by pair (no checks).

    Ericson, *Real-Time Collision Detection* (2005), section 5.1.5: the plane of the triangle is
    cut into seven Voronoi regions (three vertices, three edges, the face) by signs of dot
    products; the closest point is the vertex, the projection on the edge line, or the projection
    on the plane. Regions are tested in Ericson's order (an earlier region wins ties) and the
    answer is written ``A + s (B - A) + t (C - A)``.
    """
    ab = B - A
    ac = C - A
    ap = P - A
    bp = P - B
    cp = P - C
    d1 = np.einsum("ij,ij->i", ab, ap)
    d2 = np.einsum("ij,ij->i", ac, ap)
    d3 = np.einsum("ij,ij->i", ab, bp)
    d4 = np.einsum("ij,ij->i", ac, bp)
    d5 = np.einsum("ij,ij->i", ab, cp)
    d6 = np.einsum("ij,ij->i", ac, cp)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    # Each quotient is finite on the region that selects it (non-degenerate triangles); the
    # others may be 0/0 and are discarded by np.select.
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        s_face = vb / denom
        t_face = vc / denom
        s_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
    regions = [
        (d1 <= 0) & (d2 <= 0),  # vertex A
        (d3 >= 0) & (d4 <= d3),  # vertex B
        (vc <= 0) & (d1 >= 0) & (d3 <= 0),  # edge AB
        (d6 >= 0) & (d5 <= d6),  # vertex C
        (vb <= 0) & (d2 >= 0) & (d6 <= 0),  # edge AC
        (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0),  # edge BC
    ]
    s = np.select(regions, [0.0, 1.0, s_ab, 0.0, 0.0, 1.0 - t_bc], s_face)
    t = np.select(regions, [0.0, 0.0, 0.0, 1.0, t_ac, t_bc], t_face)
    return A + s[:, None] * ab + t[:, None] * ac


def point_triangle_distance(P, T):
    r"""Exact distance from each point to a triangle, and the closest point.

    Parameters
    ----------
    P : (p, 3) float64
        Query points.
    T : (3, 3) or (p, 3, 3) float64
        One triangle (its three corners as rows), or one triangle per point.

    Returns
    -------
    distances : (p,) float64
        Euclidean distance from ``P[i]`` to the (filled) triangle.
    closest : (p, 3) float64
        The nearest point of the triangle.

    Notes
    -----
    The triangle is the set :math:`\{a + s(b-a) + t(c-a) : s, t \ge 0, s + t \le 1\}`; the
    nearest point lies on a vertex, an edge or the face, found by Ericson's region tests. Units are
    those of ``P``. Degenerate (zero-area) triangles are refused.

    References
    ----------
    C. Ericson, *Real-Time Collision Detection*, Morgan Kaufmann 2005, section 5.1.5.

    Examples
    --------
    >>> T = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> d, q = point_triangle_distance([[0.2, 0.2, 2.0], [2.0, 0.0, 0.0]], T)
    >>> np.round(d, 6)
    array([2., 1.])
    >>> np.round(q, 6)
    array([[0.2, 0.2, 0. ],
           [1. , 0. , 0. ]])
    """
    P = as_points(P, "P", dims=(3,), min_points=1)
    try:
        T = np.asarray(T, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise DDGInputError(f"T could not be read as a float array: {err}") from None
    if T.shape == (3, 3):
        T = np.broadcast_to(T, (P.shape[0], 3, 3))
    if T.ndim != 3 or T.shape[1:] != (3, 3) or T.shape[0] != P.shape[0]:
        raise DDGInputError(
            f"T should have shape (3, 3) or ({P.shape[0]}, 3, 3) (one triangle per point), "
            f"got shape {T.shape}"
        )
    if not np.isfinite(T).all():
        raise DDGInputError("T has NaN or inf entries")
    double_area = np.linalg.norm(np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0]), axis=1)
    scale = np.max(np.linalg.norm(T - T[:, :1], axis=2), axis=1) ** 2
    bad = double_area <= 1e-14 * np.maximum(scale, np.finfo(float).tiny)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise DDGInputError(
            f"T has {int(bad.sum())} triangle(s) of zero area; first is number {row}"
        )
    A = np.ascontiguousarray(T[:, 0])
    B = np.ascontiguousarray(T[:, 1])
    C = np.ascontiguousarray(T[:, 2])
    Q = _closest_points_on_triangles(P, A, B, C)
    return np.linalg.norm(P - Q, axis=1), Q


class _TriangleIndex:
    """Triangles grouped by size, one k-d tree over the centroids of each group.

    For a triangle ``t`` with centroid ``c_t`` and radius ``r_t = max_i |v_i - c_t|`` every point
    of ``t`` lies within ``r_t`` of ``c_t``, so ``d(p, t) >= |p - c_t| - r_t``. A triangle can
    therefore be nearest to ``p`` only if ``|p - c_t| <= d_upper(p) + r_t``. Grouping triangles
    whose radii differ by at most a factor 2 keeps that ball tight on meshes whose triangle sizes
    vary a lot (a single tree would need the largest radius for all of them).
    """

    def __init__(self, V, F):
        self.A = V[F[:, 0]]
        self.B = V[F[:, 1]]
        self.C = V[F[:, 2]]
        centroids = (self.A + self.B + self.C) / 3.0
        radius = np.sqrt(
            np.max(
                np.stack([np.sum((X - centroids) ** 2, axis=1) for X in (self.A, self.B, self.C)]),
                axis=0,
            )
        )
        normal = np.cross(self.B - self.A, self.C - self.A)
        self.normal = normal / np.linalg.norm(normal, axis=1)[:, None]
        self.offset = np.einsum("ij,ij->i", self.normal, self.A)
        self.centroids = centroids
        self.radius = radius
        self.tree = cKDTree(centroids)
        rmin = max(float(radius.min()), np.finfo(float).tiny)
        level = np.floor(np.log2(np.maximum(radius, rmin) / rmin)).astype(np.int64)
        self.groups = []
        for lev in np.unique(level):
            ids = np.flatnonzero(level == lev)
            self.groups.append((ids, float(radius[ids].max()), cKDTree(centroids[ids])))

    def query(self, P):
        """Squared distances, nearest triangle and closest points for points ``P`` (p, 3)."""
        p = P.shape[0]
        best_d2 = np.full(p, np.inf)
        best_t = np.zeros(p, dtype=np.int64)
        best_q = np.zeros((p, 3))
        arange = np.arange(p)

        def consider(pi, ti):
            """Exact distances for pairs (pi sorted), keeping the nearest triangle per point."""
            for s in range(0, pi.size, _PAIR_CHUNK):
                cpi, cti = pi[s : s + _PAIR_CHUNK], ti[s : s + _PAIR_CHUNK]
                Pp = P[cpi]
                Q = _closest_points_on_triangles(Pp, self.A[cti], self.B[cti], self.C[cti])
                d2 = np.sum((Pp - Q) ** 2, axis=1)
                # Per point (pairs come grouped by point), the first pair of least distance.
                start = np.flatnonzero(np.r_[True, cpi[1:] != cpi[:-1]])
                seg = np.repeat(np.arange(start.size), np.diff(np.r_[start, cpi.size]))
                seg_min = np.minimum.reduceat(d2, start)
                hit = np.flatnonzero(d2 == seg_min[seg])
                hit = hit[np.r_[True, seg[hit[1:]] != seg[hit[:-1]]]]
                pts = cpi[hit]
                better = d2[hit] < best_d2[pts]
                hit, pts = hit[better], pts[better]
                best_d2[pts] = d2[hit]
                best_t[pts] = cti[hit]
                best_q[pts] = Q[hit]

        # Upper bound: the exact distance to the triangles of the few nearest centroids.
        k = min(_FIRST_K, self.A.shape[0])
        _, j = self.tree.query(P, k=k, workers=_WORKERS)
        consider(np.repeat(arange, k), j.reshape(-1))
        if self.A.shape[0] <= _FIRST_K:
            return best_d2, best_t, best_q
        # Every triangle that may be nearer has its centroid within d_upper + r_group. Group by
        # group, take the nearest centroids in rounds (8, 32, 128, ... of them) for the points
        # whose last centroid of the round is still that close; cheap lower bounds (bounding
        # sphere, plane) discard most candidates before the exact test.
        for ids, rg, tree in self.groups:
            todo, start, k = arange, 0, _ROUND_K
            while todo.size and start < ids.size:
                k = min(k, ids.size)
                upper = np.sqrt(best_d2[todo]) * (1 + 1e-12) + rg
                dist, j = tree.query(
                    P[todo], k=k, distance_upper_bound=float(upper.max()), workers=_WORKERS
                )
                if dist.ndim == 1:  # k == 1
                    dist, j = dist[:, None], j[:, None]
                dist, j = dist[:, start:], j[:, start:]
                rows, cols = np.nonzero(dist <= upper[:, None])
                pi, ti = todo[rows], ids[j[rows, cols]]
                Pp = P[pi]
                lb = np.sqrt(np.sum((Pp - self.centroids[ti]) ** 2, axis=1)) - self.radius[ti]
                lb = np.maximum(
                    lb, np.abs(np.einsum("ij,ij->i", Pp, self.normal[ti]) - self.offset[ti])
                )
                keep = lb <= upper[rows] - rg
                consider(pi[keep], ti[keep])
                more = dist[:, -1] <= np.sqrt(best_d2[todo]) * (1 + 1e-12) + rg
                todo, start, k = todo[more], k, 4 * k
        return best_d2, best_t, best_q


def point_mesh_distance(P, V, F):
    r"""Exact distance from each point to a triangle mesh surface, the nearest face and point.

    Parameters
    ----------
    P : (p, 3) float64
        Query points.
    V : (n, 3) float64
        Mesh vertex positions.
    F : (m, 3) int64
        Triangles (0-based indices into ``V``); every face must have non-zero area.

    Returns
    -------
    distances : (p,) float64
        :math:`d(p, M) = \min_{t \in F} \min_{x \in t} |p - x|`, in the units of ``V``.
    face : (p,) int64
        Index of a nearest face (ties between faces sharing the closest edge or vertex are broken
        arbitrarily).
    closest : (p, 3) float64
        The nearest point of the surface.

    Notes
    -----
    Exact up to rounding: each candidate triangle is handled by Ericson's region classification
    (:func:`point_triangle_distance`), not by sampling. Vertices that no face uses are ignored (the
    distance is to the surface). Candidates come from k-d trees
    (``scipy.spatial.cKDTree``) over triangle centroids, one tree per group of triangles of
    similar size: a first pass takes the nearest centroid of each group and gives an upper bound
    :math:`\bar d(p)`; then every triangle with :math:`|p - c_t| \le \bar d(p) + r_t` is tested,
    where :math:`r_t` bounds the distance from the centroid to the triangle's points. Work is done
    in chunks of point-triangle pairs, so memory stays bounded; for points close to the surface
    (the usual case, e.g. Hausdorff distances) the number of candidates per point is small, and
    ~10⁵ points against ~10⁵ faces take a few seconds. Points far from a curved surface (the centre
    of a sphere) have many candidates and are slow.

    The squared distances agree with ``igl.point_mesh_squared_distance`` to rounding.

    References
    ----------
    C. Ericson, *Real-Time Collision Detection*, Morgan Kaufmann 2005, section 5.1.5.

    Examples
    --------
    A unit right tetrahedron; a point above its slanted face and one below its base:

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> d, face, q = point_mesh_distance([[1, 1, 1], [0.25, 0.25, -2]], V, F)
    >>> np.round(d, 6), face
    (array([1.154701, 2.      ]), array([3, 0]))
    >>> np.round(q, 6)
    array([[0.333333, 0.333333, 0.333333],
           [0.25    , 0.25    , 0.      ]])
    """
    V, F = as_mesh(V, F, nondegenerate=True)
    P = as_points(P, "P", dims=(3,), min_points=1)
    d2, face, closest = _TriangleIndex(V, F).query(P)
    return np.sqrt(d2), face, closest


class HausdorffBounds(tuple):
    """``(lower, upper)`` bounds on a Hausdorff distance, with ``lower <= d_H <= upper``."""

    __slots__ = ()

    def __new__(cls, lower: float, upper: float):
        return super().__new__(cls, (float(lower), float(upper)))

    @property
    def lower(self) -> float:
        """A distance attained by a point of the sampled surface: never above the true value."""
        return self[0]

    @property
    def upper(self) -> float:
        """A certified upper bound (the 1-Lipschitz bound on every unsampled point)."""
        return self[1]

    def __repr__(self) -> str:
        return f"HausdorffBounds(lower={self[0]!r}, upper={self[1]!r})"


def _lattice(k: int) -> np.ndarray:
    """Barycentric coordinates (s, 3) of the lattice ``(i, j, l) / k`` with ``i + j + l = k``,
    corners excluded (they are the mesh vertices)."""
    i, j = np.meshgrid(np.arange(k + 1), np.arange(k + 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    keep = i + j <= k
    i, j = i[keep], j[keep]
    bary = np.stack([k - i - j, i, j], axis=1) / k
    corner = (bary == 1.0).any(axis=1)
    return bary[~corner]


def _one_sided(VA, FA, index_B, samples, tol, max_rounds, max_points):
    """Lower and upper bounds on sup_{a in A} d(a, B) (see hausdorff_distance)."""
    used = np.unique(FA)
    d_vertex = np.zeros(VA.shape[0])
    d_vertex[used] = np.sqrt(index_B.query(VA[used])[0])
    lower = float(d_vertex[used].max())
    corner_max = d_vertex[FA].max(axis=1)
    longest = np.sqrt(
        np.max(
            np.stack([np.sum((VA[FA[:, a]] - VA[FA[:, b]]) ** 2, axis=1) for a, b in _EDGES]),
            axis=0,
        )
    )
    # Covering radius of a triangle (the farthest any of its points is from the nearest corner)
    # is at most its longest edge / sqrt(3) (equality for the equilateral triangle).
    face_upper = corner_max + longest / np.sqrt(3.0)
    active = np.arange(FA.shape[0])
    k = samples
    for round_ in range(max_rounds + 1):
        if k > 1 and active.size:
            bary = _lattice(k)
            per_face = bary.shape[0]
            if round_ > 0 and active.size * per_face > max_points:
                break
            for s in range(0, active.size, max(1, max_points // (4 * per_face))):
                faces = active[s : s + max(1, max_points // (4 * per_face))]
                T = VA[FA[faces]]  # (f, 3, 3)
                pts = np.einsum("sc,fcx->fsx", bary, T).reshape(-1, 3)
                d = np.sqrt(index_B.query(pts)[0]).reshape(faces.size, per_face)
                face_lower = np.maximum(d.max(axis=1), corner_max[faces])
                lower = max(lower, float(face_lower.max()))
                face_upper[faces] = face_lower + longest[faces] / (k * np.sqrt(3.0))
        upper = max(lower, float(face_upper.max()))
        if tol is None or upper - lower <= tol:
            break
        active = np.flatnonzero(face_upper > lower + tol)
        if active.size == 0:
            break
        k *= 2
    return lower, max(lower, float(face_upper.max()))


def hausdorff_distance(
    VA,
    FA,
    VB,
    FB,
    one_sided: bool = False,
    samples: int = 3,
    tol: float | None = None,
    max_rounds: int = 4,
    max_points: int = 4_000_000,
    return_bounds: bool = False,
):
    r"""Hausdorff distance between two triangle-mesh surfaces, by exact distances at dense samples.

    Parameters
    ----------
    VA, FA : (n_A, 3) float64, (m_A, 3) int64
        Surface ``A``.
    VB, FB : (n_B, 3) float64, (m_B, 3) int64
        Surface ``B``.
    one_sided : bool
        If true, return only :math:`h(A \to B) = \sup_{a \in A} d(a, B)`; otherwise the
        symmetric :math:`\max\{h(A \to B), h(B \to A)\}`.
    samples : int >= 1
        Subdivisions per edge of the sampling lattice on each face: the points
        :math:`(i a + j b + l c) / k` with :math:`i + j + l = k`, so
        :math:`(k + 1)(k + 2) / 2` points per face. ``samples=1`` samples the vertices only.
    tol : float or None
        If given, refine (double ``k``) on the faces whose upper bound exceeds the current lower
        bound by more than ``tol``, until ``upper - lower <= tol`` or ``max_rounds`` refinements
        or ``max_points`` sample points per round are reached. ``None``: one round, no refinement.
    max_rounds, max_points : int
        Limits of the refinement (ignored when ``tol`` is None).
    return_bounds : bool
        Return a :class:`HausdorffBounds` ``(lower, upper)`` instead of one float.

    Returns
    -------
    float or HausdorffBounds
        The sampled value (a lower bound), or both bounds. Units are those of ``VA``.

    Notes
    -----
    For every sample point the distance to the other surface is *exact* (point to triangle, with
    :func:`point_mesh_distance`, not point to vertex), so the maximum over the samples is a
    distance actually attained: a **lower bound** on :math:`h(A \to B)` that converges to it as
    ``samples`` grows. Because :math:`x \mapsto d(x, B)` is 1-Lipschitz, every point of a face
    lies within the lattice spacing's covering radius (at most the longest sub-edge
    :math:`\ell_f / (k\sqrt 3)`) of a sample, which gives the certified **upper bound**

    .. math::

        h(A \to B) \le \max_f \Big(\max_{s \in f} d(s, B) + \frac{\ell_f}{k\sqrt 3}\Big),

    returned with ``return_bounds=True``. The maximum is often attained at a vertex (e.g. two
    polyhedral spheres, or a surface and a translated copy), where the lower bound is exact.

    ``igl.hausdorff`` samples the vertices of both meshes and measures exact point-to-surface
    distances: it equals ``hausdorff_distance(..., samples=1)``. It misses maxima inside faces or
    on edges (e.g. across a concavity), which denser samples find.

    Vertices no face uses are ignored; both meshes must have non-degenerate faces.

    References
    ----------
    F. Hausdorff, *Grundzüge der Mengenlehre*, 1914. N. Aspert, D. Santa-Cruz, T. Ebrahimi,
    "MESH: measuring errors between surfaces using the Hausdorff distance", ICME 2002 (sampling).

    Examples
    --------
    A unit square and its copy lifted by 0.5:

    >>> V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    >>> F = np.array([[0, 1, 2], [0, 2, 3]])
    >>> float(hausdorff_distance(V, F, V + [0, 0, 0.5], F))
    0.5
    >>> hausdorff_distance(V, F, V + [0.25, 0, 0], F, one_sided=True, return_bounds=True).lower
    0.25
    """
    VA, FA = as_mesh(VA, FA, nondegenerate=True)
    VB, FB = as_mesh(VB, FB, nondegenerate=True)
    samples = as_positive_int(samples, "samples")
    max_rounds = as_positive_int(max_rounds, "max_rounds", minimum=0)
    max_points = as_positive_int(max_points, "max_points")
    if tol is not None:
        tol = as_number(tol, "tol", positive=True)
    lower, upper = _one_sided(VA, FA, _TriangleIndex(VB, FB), samples, tol, max_rounds, max_points)
    if not one_sided:
        lo2, up2 = _one_sided(VB, FB, _TriangleIndex(VA, FA), samples, tol, max_rounds, max_points)
        lower, upper = max(lower, lo2), max(upper, up2)
    if return_bounds:
        return HausdorffBounds(lower, upper)
    return lower
