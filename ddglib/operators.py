"""Discrete differential operators on triangle meshes: areas, normals, angles, gradient, Laplacians.

Everything here is built from per-face and per-corner quantities and assembled with
``np.bincount`` or COO -> CSR sparse matrices. A per-corner array has shape (m, 3); its column
``i`` belongs to corner ``F[:, i]``. "The edge opposite corner i" runs from ``F[:, i+1]`` to
``F[:, i+2]`` (indices mod 3), so it is oriented counter-clockwise with the face.

Sign conventions, shared with the rest of ddglib:

* faces listed counter-clockwise seen from outside have outward normals
  ``(V[F1] - V[F0]) x (V[F2] - V[F0])``;
* :func:`cotan_laplacian` is the *integrated*, negative semi-definite operator
  (``(L f)_i ≈ ∫_{cell i} Δf dA``, ``L @ ones = 0``), the same matrix as ``igl.cotmatrix``;
  ``M⁻¹ L`` with :func:`mass_matrix` is the pointwise Laplace-Beltrami operator and
  ``M⁻¹ L V ≈ Δx = -2 H n``.

Sparse matrices are returned as ``scipy.sparse.csr_matrix`` (``@`` is the matrix product).
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .mesh import _topology, edges
from .validation import (
    DDGInputError,
    as_faces,
    as_mesh,
    as_positive_int,
    as_vertex_values,
    check_choice,
)

__all__ = [
    "face_areas",
    "face_normals",
    "corner_angles",
    "cotangent_weights",
    "vertex_normals",
    "gradient",
    "uniform_laplacian",
    "cotan_laplacian",
    "mass_matrix",
    "dirichlet_energy",
    "mean_edge_length",
    "edge_cotan_weights",
    "face_gradient",
    "enclosed_volume",
]

NORMAL_WEIGHTINGS = ("uniform", "area", "angle", "max")
MASS_KINDS = ("barycentric", "voronoi", "mixed")


# ---------------------------------------------------------------------------------------------
# private helpers: they take arrays that a public function has already validated
# ---------------------------------------------------------------------------------------------


# Faces per block: small enough that every temporary of a block stays in cache (and is reused
# by the allocator instead of being mapped afresh, page by page, for each array), large enough
# that the per-block overhead is negligible. 16k faces measured fastest on 1.3M-face meshes.
_BLOCK = 1 << 14
# Faces whose per-corner values are buffered before one np.bincount sums them into vertices: a
# multiple of _BLOCK that bounds the buffer (6 MB per quantity) while the O(n) cost of each
# bincount is paid only m / _CHUNK times.
_CHUNK = 1 << 18


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products of the columns of two (3, k) arrays."""
    out = np.empty_like(a)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products of the columns of two (3, k) arrays."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class _Geometry:
    """Per-face and per-corner quantities of (a block of faces of) a validated mesh.

    Each quantity is computed once, on first use. Arrays are corner-major, shape (3, m): row
    ``i`` belongs to corner ``F[:, i]`` (or to the edge opposite it); a 3-vector per face is
    (3, m) with rows x, y, z, and one per vertex (3, n). Flat contiguous rows keep the numpy
    arithmetic fast (``np.take`` along rows, no ``np.roll`` or small-axis ``einsum``).
    """

    def __init__(self, V: np.ndarray, F: np.ndarray, VT=None, FT=None):
        self.V, self.F = V, F
        self.n, self.m = V.shape[0], F.shape[0]
        self.FT = np.ascontiguousarray(F.T) if FT is None else FT  # (3, m) vertex of each corner
        self.VT = np.ascontiguousarray(V.T) if VT is None else VT  # (3, n) coordinates

    def at_corner(self, X: np.ndarray, i: int) -> np.ndarray:
        """Per-vertex data X, (3, n) or (n,), taken at corner i of every face."""
        return np.take(X, self.FT[i], axis=-1)

    @cached_property
    def edges(self) -> list[np.ndarray]:
        """``edges[i]`` (3, m): the edge opposite corner i, from ``F[:, i+1]`` to ``F[:, i+2]``."""
        P = [self.at_corner(self.VT, i) for i in range(3)]
        return [P[2] - P[1], P[0] - P[2], P[1] - P[0]]

    @cached_property
    def cross(self) -> np.ndarray:
        """(3, m): ``(v1 − v0) × (v2 − v0) = e_1 × e_2``; its length is twice the area."""
        return _cross(self.edges[1], self.edges[2])

    @cached_property
    def dbl(self) -> np.ndarray:
        """(m,) twice the face areas."""
        return np.sqrt(_dot(self.cross, self.cross))

    @cached_property
    def normals(self) -> np.ndarray:
        """(3, m) unit face normals."""
        return self.cross / self.dbl

    @cached_property
    def sqlen(self) -> np.ndarray:
        """(3, m) squared length of the edge opposite each corner."""
        return np.stack([_dot(e, e) for e in self.edges])

    @cached_property
    def dots(self) -> np.ndarray:
        """(3, m) ``a·b`` for the two edges leaving each corner (law of cosines on the lengths)."""
        s = self.sqlen
        return np.stack([0.5 * (s[(i + 1) % 3] + s[(i + 2) % 3] - s[i]) for i in range(3)])

    @cached_property
    def cot(self) -> np.ndarray:
        """(3, m) cotangent of the angle at each corner: ``a·b / |a × b|``, ``|a × b| = 2A``."""
        return self.dots / self.dbl

    @cached_property
    def angles(self) -> np.ndarray:
        """(3, m) corner angles ``atan2(|a × b|, a·b)``, accurate near 0 and π."""
        return np.arctan2(self.dbl, self.dots)

    def corner_areas(self, kind: str) -> np.ndarray:
        """(3, m) share of each face's area given to each corner; columns sum to the area."""
        if kind == "barycentric":
            return np.broadcast_to(self.dbl / 6.0, (3, self.m))
        # Circumcentric share of corner i: (|e_{i,i+1}|² cot θ_{i+2} + |e_{i,i+2}|² cot θ_{i+1})/8
        # where e_{i,i+1} is the edge opposite corner i+2.
        w = self.sqlen * self.cot
        vor = np.stack([0.125 * (w[(i + 1) % 3] + w[(i + 2) % 3]) for i in range(3)])
        if kind == "voronoi":
            return vor
        obtuse = self.cot < 0  # cos θ < 0, the same test as libigl's massmatrix
        any_obtuse = obtuse[0] | obtuse[1] | obtuse[2]
        quarter = 0.125 * self.dbl  # A / 4
        vor[:, any_obtuse] = quarter[any_obtuse]
        vor[obtuse] = np.broadcast_to(2.0 * quarter, (3, self.m))[obtuse]
        return vor

    def normal_terms(self, weighting: str) -> list[np.ndarray]:
        """Per-corner ``α n_T`` (three (3, m) arrays, x, y, z) and the weights ``α`` (3, m)."""
        if weighting == "uniform":
            w = np.ones((3, self.m))
        elif weighting == "area":  # 2A n_T is the cross product itself
            w = np.broadcast_to(self.dbl, (3, self.m))
            return [np.broadcast_to(self.cross[c], (3, self.m)) for c in range(3)] + [w]
        elif weighting == "angle":
            w = self.angles
        else:  # "max": sin θ / (|a| |b|) = 2A / (|a|² |b|²), a and b the edges leaving the corner
            s = self.sqlen
            w = np.stack([self.dbl / (s[(i + 1) % 3] * s[(i + 2) % 3]) for i in range(3)])
        return [w * self.normals[c] for c in range(3)] + [w]

    def vertex_sum(self, corner_values: np.ndarray) -> np.ndarray:
        """Sum (3, m) per-corner values into their vertices: (n,)."""
        return np.bincount(self.FT.ravel(), weights=np.ravel(corner_values), minlength=self.n)

    def cotan_laplacian(self) -> sp.csr_matrix:
        return _cotan_matrix(self.FT, self.n, 0.5 * self.cot)


def _cotan_matrix(FT: np.ndarray, n: int, half_cot: np.ndarray) -> sp.csr_matrix:
    """Assemble the cotan Laplacian from the (3, m) corner values ``½ cot θ_i``.

    Corner i weighs the edge opposite it, from ``a = F[:, i+1]`` to ``b = F[:, i+2]``. The
    matrix is ``L = W + Wᵀ`` with ``W[a, b] = ½ cot θ_i`` (3m entries, one per corner, summed
    where two faces list the same directed edge) and, on W's diagonal, half of
    ``L_aa = −Σ_b L_ab``, which ``W + Wᵀ`` doubles. Building the half-size W and adding its
    transpose costs about half as much as summing the 6m symmetric entries in one COO -> CSR
    conversion (the conversion is dominated by scattering entries and sorting each row).
    """
    index = np.int32 if n < np.iinfo(np.int32).max else np.int64
    a = FT[[1, 2, 0]].ravel().astype(index)
    b = FT[[2, 0, 1]].ravel().astype(index)
    w = half_cot.ravel()
    half_diag = -0.5 * (np.bincount(a, w, minlength=n) + np.bincount(b, w, minlength=n))
    diag = np.arange(n, dtype=index)
    W = sp.csr_matrix(
        (np.concatenate([w, half_diag]), (np.concatenate([a, diag]), np.concatenate([b, diag]))),
        shape=(n, n),
    )
    L = (W + W.T).tocsr()
    L.sort_indices()
    return L


def _blocks(V: np.ndarray, F: np.ndarray, nondegenerate: bool = True, block: int | None = None):
    """Yield the :class:`_Geometry` of consecutive blocks of faces of a validated mesh.

    Each block's ``start`` attribute is the index of its first face. With ``nondegenerate``,
    faces of (numerically) zero area are refused with the rule and the message of
    ``as_mesh(..., nondegenerate=True)``: the areas are needed anyway, so they are computed here
    once instead of a second time inside ``as_mesh``.
    """
    block = _BLOCK if block is None else max(int(block), 1)
    VT = np.ascontiguousarray(V.T)
    # squared bounding-box diagonal, from the contiguous rows (a column reduction of V is slow)
    scale = float(np.sum((VT.max(axis=1) - VT.min(axis=1)) ** 2))
    limit = 2e-14 * max(scale, np.finfo(float).tiny)
    for start in range(0, F.shape[0], block):
        g = _Geometry(V, F[start : start + block], VT)
        g.start = start
        if nondegenerate and np.any(g.dbl <= limit):
            as_mesh(V, F, nondegenerate=True)  # raises, naming the first zero-area face
            raise DDGInputError("F has faces of zero area")  # not reached while the rules agree
        yield g


def _geometry(V, F, nondegenerate: bool = True) -> _Geometry:
    """Validate ``(V, F)`` and return the :class:`_Geometry` of all its faces."""
    V, F = as_mesh(V, F)
    return next(_blocks(V, F, nondegenerate, block=F.shape[0]))


def _face_values(V, F, values, rows: int | None = None, nondegenerate: bool = True):
    """``values(g)`` of every block of a validated mesh: (m,) or (rows, m) float64.

    ``values(g)`` returns the (m_block,) or (rows, m_block) values of the faces of block ``g``.
    """
    out = np.empty(F.shape[0] if rows is None else (rows, F.shape[0]))
    for g in _blocks(V, F, nondegenerate):
        out[..., g.start : g.start + g.m] = values(g)
    return out


class _CornerSums:
    """Collect per-corner values block by block, then sum them into vertices in one go.

    ``add(g, j, values)`` stores the (3, m_block) values of quantity ``j`` for block ``g``;
    ``sums()`` returns the (k, n) vertex sums (one ``np.bincount`` per quantity) and
    ``add_sums_to(total)`` adds them to an array in place. It covers the
    faces ``start:stop`` (default all); ``values[j][:, f - start]`` belongs to face ``f``.
    """

    def __init__(self, F: np.ndarray, n: int, k: int, start: int = 0, stop: int | None = None):
        self.F, self.n = F[start:stop], n
        self.start = start
        self.stop = start + self.F.shape[0]
        self.values = [np.empty((3, self.F.shape[0])) for _ in range(k)]

    def add(self, g: _Geometry, j: int, values: np.ndarray) -> None:
        self.values[j][:, g.start - self.start : g.start - self.start + g.m] = values

    def sums(self) -> np.ndarray:
        total = np.zeros((len(self.values), self.n))
        self.add_sums_to(total)
        return total

    def add_sums_to(self, total: np.ndarray) -> None:
        """Add the (k, n) vertex sums of the collected values to ``total``, in place."""
        idx = self.F.T.ravel()  # corner-major, like the values
        for j, v in enumerate(self.values):
            total[j] += np.bincount(idx, weights=v.ravel(), minlength=self.n)


def _vertex_sums(V: np.ndarray, F: np.ndarray, corner_values, k: int, nondegenerate: bool = True):
    """(k, n) vertex sums of the k per-corner (3, m) arrays ``corner_values(g)`` returns.

    ``V, F`` must be validated already; the faces are processed block by block, and their
    values summed into the vertices every ``_CHUNK`` faces.
    """
    total = np.zeros((k, V.shape[0]))
    acc = None
    for g in _blocks(V, F, nondegenerate):
        if acc is None or g.start + g.m > acc.stop:
            if acc is not None:
                acc.add_sums_to(total)
            acc = _CornerSums(F, V.shape[0], k, g.start, g.start + max(_CHUNK, g.m))
        for j, values in enumerate(corner_values(g)):
            acc.add(g, j, values)
    acc.add_sums_to(total)
    return total


def _unit_normals(S: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """Normalize summed vertex normals S (3, n) with total weights (n,); 0 where weight is 0."""
    length = np.sqrt(_dot(S, S))
    used = weight > 0
    cancel = used & (length <= 1e-12 * weight)
    if cancel.any():
        i = int(np.flatnonzero(cancel)[0])
        raise DDGInputError(
            f"the face normals around {int(cancel.sum())} vertex/vertices cancel out, so no "
            "vertex normal is defined there (folded or inconsistently oriented faces); first "
            f"is vertex {i}"
        )
    return np.divide(S, length, out=np.zeros_like(S), where=used)


# ---------------------------------------------------------------------------------------------
# public API
# ---------------------------------------------------------------------------------------------


def face_areas(V, F) -> np.ndarray:
    """Area of every triangle.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles, 0-based vertex indices.

    Returns
    -------
    A : (m,) float64
        Face areas, in units of length². A face with collinear vertices has area 0 (it is not
        rejected here; functions that divide by areas are).

    Notes
    -----
    :math:`A_f = \\tfrac12 \\lVert (v_1 - v_0) \\times (v_2 - v_0) \\rVert`.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> face_areas(V, [[0, 1, 2]])
    array([0.5])
    """
    V, F = as_mesh(V, F)
    return _face_values(V, F, lambda g: 0.5 * g.dbl, nondegenerate=False)


def face_normals(V, F) -> np.ndarray:
    """Unit normal of every triangle, outward for counter-clockwise faces.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected (their normal is undefined).

    Returns
    -------
    N : (m, 3) float64
        Unit vectors :math:`n_f = c / \\lVert c \\rVert` with
        :math:`c = (v_1 - v_0) \\times (v_2 - v_0)`. Dimensionless. Reversing the order of a
        face's vertices flips its normal.

    Raises
    ------
    DDGInputError
        Bad shapes or indices, or a face of zero area.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> face_normals(V, [[0, 1, 2]])
    array([[0., 0., 1.]])
    """
    V, F = as_mesh(V, F)
    return np.ascontiguousarray(_face_values(V, F, lambda g: g.normals, rows=3).T)


def corner_angles(V, F) -> np.ndarray:
    """Interior angle of every triangle at each of its three corners.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    theta : (m, 3) float64
        ``theta[f, i]`` is the angle, in radians, at corner ``F[f, i]``. Each row sums to π.

    Notes
    -----
    With :math:`a, b` the two edge vectors leaving the corner,
    :math:`\\theta = \\operatorname{atan2}(\\lVert a \\times b \\rVert, a \\cdot b)`, which stays
    accurate for angles near 0 and π, where :math:`\\arccos` loses digits.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> np.round(np.degrees(corner_angles(V, [[0, 1, 2]])), 6)
    array([[90., 45., 45.]])
    """
    V, F = as_mesh(V, F)
    return np.ascontiguousarray(_face_values(V, F, lambda g: g.angles, rows=3).T)


def cotangent_weights(V, F) -> np.ndarray:
    """Cotangent of the angle at each corner: the weight of the edge opposite that corner.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected (the cotangent of a zero angle is infinite).

    Returns
    -------
    cot : (m, 3) float64
        ``cot[f, i] = cot θ_i``, the angle at corner ``F[f, i]``. It belongs to the edge opposite
        that corner, from ``F[f, i+1]`` to ``F[f, i+2]``. Negative at obtuse angles.

    Notes
    -----
    :math:`\\cot\\theta = \\frac{a \\cdot b}{\\lVert a \\times b \\rVert}` with :math:`a, b` the
    edges leaving the corner; :math:`\\lVert a \\times b\\rVert = 2A_f` is the same at all three
    corners.
    Dimensionless and invariant under scaling.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> np.round(cotangent_weights(V, [[0, 1, 2]]), 6)
    array([[0., 1., 1.]])
    """
    V, F = as_mesh(V, F)
    return np.ascontiguousarray(_face_values(V, F, lambda g: g.cot, rows=3).T)


def vertex_normals(V, F, weighting: str = "angle") -> np.ndarray:
    """Unit vertex normals as weighted averages of the normals of the faces around each vertex.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles, consistently oriented; faces of zero area are rejected.
    weighting : {"angle", "area", "uniform", "max"}
        Weight :math:`\\alpha_T` of face T at the vertex: its corner angle :math:`\\theta_T` there
        (default), its area, 1, or Max's weight
        :math:`\\sin\\theta_T / (\\lVert a \\rVert \\lVert b \\rVert)` with :math:`a, b` the two
        edges of T at the vertex.

    Returns
    -------
    N : (n, 3) float64
        Unit normals. Rows of vertices no face uses are 0 (not NaN).

    Raises
    ------
    DDGInputError
        Bad input, a zero-area face, an unknown ``weighting``, or a vertex whose weighted face
        normals sum to zero (folded or inconsistently oriented faces).

    Notes
    -----
    .. math:: n_i = \\frac{\\sum_{T \\ni i} \\alpha_T n_T}
                         {\\lVert \\sum_{T \\ni i} \\alpha_T n_T \\rVert}

    The angle weights approximate averaging over a small geodesic disk and do not change when a
    face is split; area weights are cheapest (the unnormalized cross products); uniform weights
    ignore the geometry. The first three match ``igl.per_vertex_normals`` with the ANGLE, AREA
    and UNIFORM weighting types. Max's weights (``"max"``) give the exact normal whenever the
    vertex and its neighbours lie on a common sphere, so their error is second order in the
    edge length where the others' is first order on irregular meshes; they are the normals
    behind the curvature estimates of :func:`ddglib.principal_curvatures`, whose finite
    differences of normals need that accuracy.

    References
    ----------
    N. Max, "Weights for computing vertex normals from facet normals", Journal of Graphics
    Tools 4(2), 1999.

    Examples
    --------
    A regular tetrahedron: every vertex normal points away from the centroid.

    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> N = vertex_normals(V, F)
    >>> np.allclose(N, V / np.sqrt(3))
    True
    """
    V, F = as_mesh(V, F)
    check_choice(weighting, "weighting", NORMAL_WEIGHTINGS)
    S = _vertex_sums(V, F, lambda g: g.normal_terms(weighting), 4)
    return np.ascontiguousarray(_unit_normals(S[:3], S[3]).T)


def gradient(V, F) -> sp.csr_matrix:
    """Sparse gradient of piecewise-linear functions: one constant 3-vector per face.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    G : (3m, n) scipy.sparse.csr_matrix
        Rows ``0..m-1`` give the x components of the gradients of all faces, rows ``m..2m-1`` the y
        components, rows ``2m..3m-1`` the z components (the layout of ``igl.grad``). For values
        ``u`` (n,), ``(G @ u).reshape(3, m).T`` is the (m, 3) per-face gradient. Units 1/length
        times the units of ``u``.

    Notes
    -----
    With :math:`u = \\sum_i u_i \\lambda_i` linear on face :math:`T = (v_0, v_1, v_2)`,

    .. math:: \\nabla u|_T = \\sum_{i=0}^{2} u_i \\nabla\\lambda_i,\\qquad
              \\nabla\\lambda_i = \\frac{n_T \\times e_i}{2A_T},

    where :math:`e_i = v_{i+2} - v_{i+1}` is the edge opposite corner i (counter-clockwise):
    :math:`\\nabla\\lambda_i` is perpendicular to that edge, points toward vertex i and has length
    1/height. The gradient lies in the face plane, and :math:`G \\mathbf{1} = 0`. The cotan
    Laplacian is :math:`L = -G^\\top \\operatorname{diag}(A, A, A) G`.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> G = gradient(V, [[0, 1, 2]])
    >>> G.toarray()
    array([[-1.,  1.,  0.],
           [-1.,  0.,  1.],
           [ 0.,  0.,  0.]])
    >>> G @ np.array([0.0, 2.0, 3.0])   # u = 2x + 3y
    array([2., 3., 0.])
    """
    g = _geometry(V, F)
    n, m = g.n, g.m
    N = g.normals
    rows, cols, vals = [], [], []
    for i, e in enumerate(g.edges):  # corner i: ∇λ_i = n × e_i / 2A
        grad = _cross(N, e) / g.dbl
        rows.append(np.arange(3 * m))
        cols.append(np.tile(g.FT[i], 3))
        vals.append(grad.ravel())
    G = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(3 * m, n)
    )
    G.sort_indices()
    return G


def uniform_laplacian(F, n, normalized: bool = False) -> sp.csr_matrix:
    """Graph (umbrella) Laplacian of the mesh's edge graph: ``A − D``, or Taubin's ``D⁻¹A − I``.

    Parameters
    ----------
    F : (m, 3) int64
        Triangles.
    n : int
        Number of vertices (``len(V)``); vertices no face uses get an empty row and column.
    normalized : bool, default False
        ``False``: the symmetric matrix ``A − D`` (A the 0/1 adjacency matrix of the edges, D the
        diagonal of vertex degrees). ``True``: Taubin's random-walk form ``D⁻¹A − I``, whose row i
        averages the neighbours of i and subtracts the value at i; it is not symmetric.

    Returns
    -------
    L : (n, n) scipy.sparse.csr_matrix
        ``L @ ones = 0`` in both forms. ``A − D`` is symmetric negative semi-definite, with
        off-diagonal entries 1 on edges; ``D⁻¹A − I`` has eigenvalues in ``[-2, 0]``. Rows of
        vertices no face uses are zero in both forms (their degree is 0).

    Notes
    -----
    .. math:: (L_{\\text{norm}} f)_i = \\frac{1}{|N(i)|} \\sum_{j \\in N(i)} f_j - f_i

    Purely combinatorial: it ignores edge lengths and angles, so unlike :func:`cotan_laplacian`
    it does not converge to the Laplace-Beltrami operator on irregular meshes. Dimensionless.

    References
    ----------
    G. Taubin, "A signal processing approach to fair surface design", SIGGRAPH 1995.

    Examples
    --------
    >>> uniform_laplacian([[0, 1, 2]], 3).toarray()
    array([[-2.,  1.,  1.],
           [ 1., -2.,  1.],
           [ 1.,  1., -2.]])
    >>> uniform_laplacian([[0, 1, 2]], 3, normalized=True).toarray()
    array([[-1. ,  0.5,  0.5],
           [ 0.5, -1. ,  0.5],
           [ 0.5,  0.5, -1. ]])
    """
    n = as_positive_int(n, "n")
    F = as_faces(F, n, "F")
    if not isinstance(normalized, (bool, np.bool_)):
        raise DDGInputError(f"normalized should be True or False, got {normalized!r}")
    E = edges(F)
    rows = np.concatenate([E[:, 0], E[:, 1]])
    cols = np.concatenate([E[:, 1], E[:, 0]])
    A = sp.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n)).tocsr()
    deg = np.bincount(rows, minlength=n).astype(np.float64)
    if normalized:
        inv = np.divide(1.0, deg, out=np.zeros(n), where=deg > 0)
        L = sp.diags(inv, format="csr") @ A - sp.diags((deg > 0).astype(np.float64), format="csr")
    else:
        L = A - sp.diags(deg, format="csr")
    L = L.tocsr()
    L.sort_indices()
    return L


def cotan_laplacian(V, F) -> sp.csr_matrix:
    """The cotangent Laplacian: the integrated, symmetric, negative semi-definite stiffness matrix.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    L : (n, n) scipy.sparse.csr_matrix
        Off-diagonal :math:`L_{ij} = \\tfrac12(\\cot\\alpha_{ij} + \\cot\\beta_{ij})` for every edge
        ij, with :math:`\\alpha_{ij}, \\beta_{ij}` the angles opposite the edge (only one of them
        on a boundary edge); diagonal :math:`L_{ii} = -\\sum_{j \\ne i} L_{ij}`, so
        ``L @ ones = 0``. Equal to ``igl.cotmatrix``.

    Notes
    -----
    .. math:: (L u)_i = \\tfrac12 \\sum_{j \\in N(i)}
              (\\cot\\alpha_{ij} + \\cot\\beta_{ij})(u_j - u_i)
              \\approx \\int_{\\text{cell } i} \\Delta u \\, dA

    *Integrated*: divide by the cell areas (:func:`mass_matrix`) for the pointwise
    Laplace-Beltrami operator :math:`M^{-1}L`. Dimensionless (invariant under scaling of V), and
    :math:`-u^\\top L u = \\int \\lVert\\nabla u\\rVert^2 dA \\ge 0` for the piecewise-linear
    interpolant, hence negative semi-definite. At the boundary it encodes natural (zero Neumann)
    conditions. Applied to the positions it is the area gradient (the cotan formula):
    :math:`\\nabla_V \\text{Area} = -L V` exactly, and
    :math:`-\\tfrac12 (L V)_i \\approx H n\\, A_i` is the integrated mean curvature normal of the
    cell of vertex i, so
    :math:`M^{-1} L V \\approx \\Delta x = -2 H n`. Off-diagonal weights are negative across edges
    whose opposite angles sum to more than π (non-Delaunay edges); :func:`edge_cotan_weights`
    lists them per edge.

    References
    ----------
    U. Pinkall and K. Polthier, "Computing discrete minimal surfaces and their conjugates",
    Experimental Mathematics 2(1), 1993. M. Meyer, M. Desbrun, P. Schröder and A. H. Barr,
    "Discrete differential-geometry operators for triangulated 2-manifolds", VisMath 2002.

    Examples
    --------
    One right isosceles triangle: the legs get weight ½ cot 45° = ½, the hypotenuse ½ cot 90° = 0.

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> np.round(cotan_laplacian(V, [[0, 1, 2]]).toarray(), 6)
    array([[-1. ,  0.5,  0.5],
           [ 0.5, -0.5,  0. ],
           [ 0.5,  0. , -0.5]])
    """
    V, F = as_mesh(V, F)
    half_cot = _face_values(V, F, lambda g: 0.5 * g.cot, rows=3)
    return _cotan_matrix(np.ascontiguousarray(F.T), V.shape[0], half_cot)


def mass_matrix(V, F, kind: str = "mixed") -> sp.csr_matrix:
    """Diagonal (lumped) mass matrix: the area of each vertex's cell.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.
    kind : {"mixed", "barycentric", "voronoi"}
        How each face's area is shared among its three corners:

        ``"barycentric"``
            :math:`A_T/3` to each corner (cells bounded by edge midpoints and face centroids).
        ``"voronoi"``
            pure circumcentric (Voronoi) cells,
            :math:`\\tfrac18(\\lVert e_{ij}\\rVert^2\\cot\\theta_k
            + \\lVert e_{ik}\\rVert^2\\cot\\theta_j)` at corner i of face ijk. In an obtuse
            triangle the circumcentre lies outside, and the corners next to the obtuse angle
            can receive a *negative* share; a vertex's total can then be small or even negative
            on bad meshes.
        ``"mixed"`` (default)
            Meyer et al.: the Voronoi share in non-obtuse triangles; in an obtuse triangle
            :math:`A_T/2` to the obtuse corner and :math:`A_T/4` to each other corner. Always
            positive. Equal to ``igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)``.

    Returns
    -------
    M : (n, n) scipy.sparse.csr_matrix
        Diagonal, units of length². In every kind each face's shares sum to its area, so
        ``M.sum()`` is the surface area. Vertices no face uses get 0, so ``M`` is singular
        there (see :func:`ddglib.remove_unreferenced`).

    Notes
    -----
    Lumped masses turn integrated quantities into pointwise ones: ``M⁻¹ L`` is the pointwise
    Laplace-Beltrami operator, defect / cell area the pointwise Gaussian curvature.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete differential-geometry operators
    for triangulated 2-manifolds", VisMath 2002 (Section 3.3 and Figure 4: the mixed area).

    Examples
    --------
    A right triangle: the mixed cell of the right-angle corner is half the area.

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> mass_matrix(V, [[0, 1, 2]]).diagonal()
    array([0.25 , 0.125, 0.125])
    >>> np.round(mass_matrix(V, [[0, 1, 2]], kind="barycentric").diagonal(), 6)
    array([0.166667, 0.166667, 0.166667])
    """
    check_choice(kind, "kind", MASS_KINDS)
    V, F = as_mesh(V, F)
    masses = _vertex_sums(V, F, lambda g: [g.corner_areas(kind)], 1, kind != "barycentric")[0]
    return sp.diags(masses, format="csr")


def dirichlet_energy(V, F, u) -> float | np.ndarray:
    """Dirichlet energy of a piecewise-linear function: ½ ∫ |∇u|² dA.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.
    u : (n,) or (n, k) float64
        Values at the vertices (k functions at once for a 2-D array).

    Returns
    -------
    energy : float, or (k,) float64 for 2-D ``u``
        :math:`E(u) = \\tfrac12 \\sum_T A_T \\lVert \\nabla u|_T \\rVert^2
        = -\\tfrac12 u^\\top L u \\ge 0`.
        Units of ``u``² (invariant under scaling of V: the surface is two-dimensional).

    Notes
    -----
    Harmonic functions (``L u = 0`` at free vertices) minimise it for fixed boundary values; it
    is 0 exactly for constants on a connected mesh.

    Examples
    --------
    ``u = x`` on the unit right triangle has gradient (1, 0, 0) and area ½:

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> float(dirichlet_energy(V, [[0, 1, 2]], [0.0, 1.0, 0.0]))
    0.25
    """
    g = _geometry(V, F)
    u = as_vertex_values(u, g.n, "u")
    Lu = g.cotan_laplacian() @ u
    energy = -0.5 * np.sum(u * Lu, axis=0)
    return float(energy) if u.ndim == 1 else energy


def mean_edge_length(V, F) -> float:
    """Mean length of the (undirected, unique) edges of a mesh: the usual mesh size ``h``.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles (zero-area faces are fine).

    Returns
    -------
    h : float
        :math:`\\frac{1}{|E|} \\sum_{ij \\in E} \\lVert x_i - x_j \\rVert` over the edges of
        :func:`ddglib.edges` (each edge once, however many faces share it). Units of length.

    Notes
    -----
    The abscissa of convergence plots and the scale of perturbations and time steps
    (``τ ∝ h²`` for explicit diffusion). The same as ``igl.avg_edge_length``.

    Examples
    --------
    >>> round(mean_edge_length([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]), 6)
    1.138071
    """
    V, F = as_mesh(V, F)
    E = edges(F)
    return float(np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean())


def edge_cotan_weights(V, F) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cotan weight of every edge and the sum of the angles opposite it.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    E : (k, 2) int64
        The edges of :func:`ddglib.edges` (sorted, ``E[:, 0] < E[:, 1]``).
    w : (k,) float64
        :math:`w_{ij} = \\tfrac12(\\cot\\alpha_{ij} + \\cot\\beta_{ij})`, the off-diagonal entry
        ``L[i, j]`` of :func:`cotan_laplacian`; one term on a boundary edge. Dimensionless.
    opposite_angle_sum : (k,) float64
        :math:`\\alpha_{ij} + \\beta_{ij}` in radians (just :math:`\\alpha_{ij}` on a boundary
        edge).

    Notes
    -----
    On an interior edge :math:`\\cot\\alpha + \\cot\\beta = \\sin(\\alpha+\\beta) /
    (\\sin\\alpha\\sin\\beta)`, so :math:`w_{ij} < 0` exactly when
    :math:`\\alpha_{ij} + \\beta_{ij} > \\pi` (the edge is not locally Delaunay), and
    :math:`w_{ij} = 0` when the sum is π; on a boundary edge :math:`w_{ij} < 0` when
    :math:`\\alpha_{ij} > \\pi/2`. Negative weights are what can make a harmonic map fold.
    Each corner adds to the edge opposite it, so an edge in three or more faces (non-manifold)
    gets all their terms.

    References
    ----------
    U. Pinkall and K. Polthier, "Computing discrete minimal surfaces and their conjugates",
    Experimental Mathematics 2(1), 1993. A. I. Bobenko and B. A. Springborn, "A discrete
    Laplace-Beltrami operator for simplicial surfaces", Discrete Comput. Geom. 38, 2007.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> E, w, angle_sum = edge_cotan_weights(V, [[0, 1, 2]])
    >>> E.tolist(), np.round(w, 6), np.round(np.degrees(angle_sum), 6)
    ([[0, 1], [0, 2], [1, 2]], array([0.5, 0.5, 0. ]), array([45., 45., 90.]))
    """
    V, F = as_mesh(V, F)
    values = _face_values(V, F, lambda g: np.concatenate([0.5 * g.cot, g.angles]), rows=6)
    t = _topology(F)
    m, k = F.shape[0], t.E.shape[0]
    # half-edge i*m + f runs from corner i to corner i+1, so corner i faces half-edge (i+1) % 3
    opposite = t.he_edge.reshape(3, m)[[1, 2, 0]].ravel()
    w = np.bincount(opposite, weights=values[:3].ravel(), minlength=k)
    angle_sum = np.bincount(opposite, weights=values[3:].ravel(), minlength=k)
    return t.E, w, angle_sum


def face_gradient(V, F, u) -> np.ndarray:
    """Gradient of a piecewise-linear function on every face, as an (m, 3) array of vectors.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.
    u : (n,) or (n, k) float64
        Values at the vertices (k functions at once for a 2-D array).

    Returns
    -------
    (m, 3) float64, or (m, 3, k) for 2-D ``u``
        Row f is the constant gradient of the linear interpolant of ``u`` on face f, a vector in
        the plane of the face; units of ``u`` per length.

    Notes
    -----
    ``(gradient(V, F) @ u).reshape(3, m).T``: :math:`\\nabla u|_T = \\sum_i u_i
    \\nabla\\lambda_i` with :math:`\\nabla\\lambda_i = n_T \\times e_i / (2A_T)`, see
    :func:`gradient`. Exact for functions linear on the face, first-order accurate otherwise.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> face_gradient(V, [[0, 1, 2]], [0.0, 2.0, 3.0])     # u = 2x + 3y
    array([[2., 3., 0.]])
    """
    V, F = as_mesh(V, F)
    u = as_vertex_values(u, V.shape[0], "u")
    g = gradient(V, F) @ u  # (3m,) or (3m, k), rows x of all faces, then y, then z
    return np.ascontiguousarray(np.swapaxes(g.reshape((3, F.shape[0]) + u.shape[1:]), 0, 1))


def enclosed_volume(V, F) -> float:
    """Signed volume enclosed by a closed triangle mesh (divergence theorem).

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles of a *closed* surface (every edge in two faces), consistently oriented.

    Returns
    -------
    float
        :math:`\\mathrm{Vol} = \\tfrac16 \\sum_{T} x_0 \\cdot (x_1 \\times x_2)`, units of
        length³. Positive for outward (counter-clockwise seen from outside) faces, negative for
        inward ones.

    Notes
    -----
    Each face and the origin span a tetrahedron of signed volume
    :math:`\\tfrac16 x_0 \\cdot (x_1 \\times x_2)`; on a closed surface the tetrahedra outside
    the solid cancel (the divergence theorem for the field x/3) and the sum is the enclosed
    volume, whatever the origin. Several closed components add their signed volumes; handles
    are fine. The mesh is not checked for being closed: on a surface with boundary the sum is
    the signed volume of the cone from the origin over the surface, which changes when the
    mesh is translated, so it is not a property of the surface.

    Examples
    --------
    The tetrahedron of the vertex_normals example, faces outward:

    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> round(enclosed_volume(V, F), 6), round(enclosed_volume(V + 5.0, F), 6)
    (2.666667, 2.666667)
    """
    V, F = as_mesh(V, F)

    def cones(g):
        X = [g.at_corner(g.VT, i) for i in range(3)]
        return _dot(X[0], _cross(X[1], X[2]))

    return float(_face_values(V, F, cones, nondegenerate=False).sum() / 6.0)
