"""Discrete differential operators on triangle meshes: areas, normals, angles, gradient, Laplacians.

Everything here is built from per-face and per-corner quantities. A per-corner array has shape
(m, 3); its column ``i`` belongs to corner ``F[:, i]``. "The edge opposite corner i" runs from
``F[:, i+1]`` to ``F[:, i+2]`` (indices mod 3), so it is oriented counter-clockwise with the
face. Vertex quantities are sums over the corners at each vertex (:func:`vertex_sums`);
matrices are assembled from one entry per corner (COO -> CSR, duplicates summed).

Sign conventions, shared with the rest of ddglib:

* faces listed counter-clockwise seen from outside have outward normals
  ``(V[F1] - V[F0]) x (V[F2] - V[F0])``;
* :func:`cotan_laplacian` is the *integrated*, negative semi-definite operator
  (``(L f)_i ≈ ∫_{cell i} Δf dA``, ``L @ ones = 0``), the same matrix as ``igl.cotmatrix``;
  ``M⁻¹ L`` with :func:`mass_matrix` is the pointwise Laplace-Beltrami operator and
  ``M⁻¹ L V ≈ Δx = -2 H n``.

Sparse matrices are returned as ``scipy.sparse.csr_matrix`` (``@`` is the matrix product).

On meshes of more than 16k faces, :func:`face_areas`, :func:`face_normals`,
:func:`corner_angles`, :func:`cotangent_weights`, :func:`squared_edge_lengths`,
:func:`corner_areas` and :func:`vertex_normals` evaluate the same formula block by block
(``ddglib._fused``), which is several times faster and lighter on memory at a million faces.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import _fused
from ._halfedges import half_edges
from .mesh import edges
from .validation import (
    DDGInputError,
    as_bool,
    as_corner_values,
    as_faces,
    as_mesh,
    as_positive_int,
    as_vertex_values,
    check_choice,
    require_nondegenerate,
)

__all__ = [
    "face_areas",
    "face_normals",
    "corner_angles",
    "cotangent_weights",
    "squared_edge_lengths",
    "vertex_sums",
    "corner_areas",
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


def _corner_edges(V: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(m, 3, 3) twice: ``a[f, i]`` and ``b[f, i]`` run from corner i of face f to corners
    i + 1 and i + 2 (the two edges leaving the corner)."""
    x = V[F]  # x[f, i]: the position of corner i of face f
    return x[:, [1, 2, 0]] - x, x[:, [2, 0, 1]] - x


def _norm(x: np.ndarray) -> np.ndarray:
    return np.linalg.norm(x, axis=-1)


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
    if F.shape[0] > _fused.BLOCK:  # a large mesh: the same formula, block by block
        return _fused.face_areas(V, F)
    x0, x1, x2 = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return 0.5 * _norm(np.cross(x1 - x0, x2 - x0))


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
    if F.shape[0] > _fused.BLOCK:
        return _fused.face_normals(V, F)
    require_nondegenerate(V, F)
    x0, x1, x2 = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    c = np.cross(x1 - x0, x2 - x0)
    return c / _norm(c)[:, None]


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
    if F.shape[0] > _fused.BLOCK:
        return _fused.corner_angles(V, F)
    require_nondegenerate(V, F)
    a, b = _corner_edges(V, F)
    return np.arctan2(_norm(np.cross(a, b)), np.sum(a * b, axis=2))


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
    if F.shape[0] > _fused.BLOCK:
        return _fused.cotangents(V, F)
    require_nondegenerate(V, F)
    a, b = _corner_edges(V, F)
    return np.sum(a * b, axis=2) / _norm(np.cross(a, b))


def squared_edge_lengths(V, F) -> np.ndarray:
    """Squared length of the edge opposite each corner: the intrinsic data of a mesh.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles.

    Returns
    -------
    l2 : (m, 3) float64
        ``l2[f, i]`` is :math:`\\ell_i^2 = \\lVert x_{i+2} - x_{i+1} \\rVert^2`, the squared
        length of the edge opposite corner ``F[f, i]``. Units of length².

    Notes
    -----
    The edge lengths determine everything intrinsic about a face: its angles by the law of
    cosines, :math:`\\cos\\theta_i = (\\ell_{i+1}^2 + \\ell_{i+2}^2 - \\ell_i^2) /
    (2\\ell_{i+1}\\ell_{i+2})`, its area, and so the cotan Laplacian, the mass matrices and the
    angle defect, which do not change under any motion of the mesh that keeps them.

    Examples
    --------
    >>> squared_edge_lengths([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    array([[2., 1., 1.]])
    """
    V, F = as_mesh(V, F)
    if F.shape[0] > _fused.BLOCK:
        return _fused.squared_edge_lengths(V, F)
    e = V[F[:, [2, 0, 1]]] - V[F[:, [1, 2, 0]]]  # the edge opposite corner i
    return np.sum(e * e, axis=2)


def vertex_sums(F, corner_values, n) -> np.ndarray:
    """Sum per-corner values into the vertices: the scatter behind every vertex quantity.

    Parameters
    ----------
    F : (m, 3) int64
        Triangles with indices in ``0..n-1``.
    corner_values : (m, 3) float64
        One value per corner, column ``i`` at corner ``F[:, i]`` (an angle, a share of the
        face's area, a weight ...).
    n : int
        Number of vertices (``len(V)``).

    Returns
    -------
    (n,) float64
        :math:`s_v = \\sum_{(f, i)\\,:\\,F_{fi} = v} c_{fi}`, the sum over the corners at vertex
        v; 0 at vertices no face uses.

    Notes
    -----
    One ``np.bincount`` over the 3m corners. The angle defect is ``2π`` minus the vertex sums
    of the corner angles, a lumped mass matrix the vertex sums of the corners' shares of area.

    Examples
    --------
    >>> vertex_sums([[0, 1, 2], [0, 2, 3]], [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], 5)
    array([5., 2., 8., 6., 0.])
    """
    n = as_positive_int(n, "n")
    F = as_faces(F, n, "F")
    values = as_corner_values(corner_values, F.shape[0], "corner_values")
    return np.bincount(F.ravel(), weights=values.ravel(), minlength=n)


def _normal_weights(V: np.ndarray, F: np.ndarray, weighting: str) -> np.ndarray:
    """The weight α_T of face T at each of its corners, (m, 3)."""
    if weighting == "uniform":
        return np.ones(F.shape)
    if weighting == "area":
        return np.repeat(face_areas(V, F)[:, None], 3, axis=1)
    if weighting == "angle":
        return corner_angles(V, F)
    # Max's weight sin θ / (|a| |b|) = 2A / (|a|² |b|²), a and b the edges leaving the corner:
    # the edges opposite the two other corners
    l2 = squared_edge_lengths(V, F)
    return 2.0 * face_areas(V, F)[:, None] / (l2[:, [1, 2, 0]] * l2[:, [2, 0, 1]])


def _unit(S: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """Normalize summed vertex normals S (n, 3) with total weights (n,); 0 where weight is 0.

    Refuses vertices where the weighted face normals (nearly) cancel: no normal is defined there.
    """
    length = _norm(S)
    used = weight > 0
    cancel = used & (length <= 1e-12 * weight)
    if cancel.any():
        i = int(np.flatnonzero(cancel)[0])
        raise DDGInputError(
            f"the face normals around {int(cancel.sum())} vertex/vertices cancel out, so no "
            "vertex normal is defined there (folded or inconsistently oriented faces); first "
            f"is vertex {i}"
        )
    return np.divide(S, length[:, None], out=np.zeros_like(S), where=used[:, None])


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
    n = V.shape[0]
    if F.shape[0] > _fused.BLOCK:  # the same sums, block by block
        S, total = _fused.vertex_normal_sums(V, F, weighting)
    else:
        N = face_normals(V, F)  # n_T
        alpha = _normal_weights(V, F, weighting)  # α_T at each corner of T
        S = np.column_stack([vertex_sums(F, alpha * N[:, [k]], n) for k in range(3)])
        total = vertex_sums(F, alpha, n)
    return _unit(S, total)  # Σ α_T n_T / |Σ α_T n_T|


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
    V, F = as_mesh(V, F, nondegenerate=True)
    n, m = V.shape[0], F.shape[0]
    x = V[F]
    e = x[:, [2, 0, 1]] - x[:, [1, 2, 0]]  # e[f, i]: the edge opposite corner i
    c = np.cross(e[:, 1], e[:, 2])  # 2A n_T
    # ∇λ_i = n_T × e_i / 2A = c × e_i / |c|², as (m, corner i, coordinate k)
    grad = np.cross(c[:, None, :], e) / np.sum(c * c, axis=1)[:, None, None]
    rows = np.repeat(np.arange(3 * m), 3)  # row k m + f: coordinate k of face f, once per corner
    cols = np.tile(F.ravel(), 3)
    G = sp.csr_matrix((grad.transpose(2, 0, 1).ravel(), (rows, cols)), shape=(3 * m, n))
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
    normalized = as_bool(normalized, "normalized")
    E = edges(F)
    rows = np.concatenate([E[:, 0], E[:, 1]])
    cols = np.concatenate([E[:, 1], E[:, 0]])
    A = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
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
    "Discrete differential-geometry operators for triangulated 2-manifolds", Visualization and
    Mathematics III, Springer, 2003.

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
    n = V.shape[0]
    # corner i weighs the edge opposite it, from vertex a = F[:, i+1] to b = F[:, i+2], by
    # ½ cot θ_i: one entry per corner, summed where two faces list the same a -> b
    a, b = F[:, [1, 2, 0]].ravel(), F[:, [2, 0, 1]].ravel()
    W = sp.csr_matrix((0.5 * cotangent_weights(V, F).ravel(), (a, b)), shape=(n, n))
    W = W + W.T  # L_ab = ½ (cot α_ab + cot β_ab), the two angles opposite the edge ab
    return (W - sp.diags(np.asarray(W.sum(axis=1)).ravel())).tocsr()  # L_aa = −Σ_b L_ab


def corner_areas(V, F, kind: str = "mixed") -> np.ndarray:
    """The share of each face's area that goes to each of its corners: the cells of the vertices.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected (except with ``"barycentric"``).
    kind : {"mixed", "barycentric", "voronoi"}
        How each face's area is shared among its three corners, see :func:`mass_matrix`.

    Returns
    -------
    (m, 3) float64
        ``a[f, i]``, the part of face f in the cell of vertex ``F[f, i]``; each row sums to the
        face's area. Units of length².

    Notes
    -----
    At corner i of face ijk: :math:`A_T / 3` (barycentric); the circumcentric (Voronoi) share
    :math:`\\tfrac18(\\lVert e_{ij}\\rVert^2\\cot\\theta_k + \\lVert e_{ik}\\rVert^2\\cot\\theta_j)`
    (voronoi); the Voronoi share in a non-obtuse triangle, and in an obtuse one :math:`A_T/2` at
    the obtuse corner and :math:`A_T/4` at each other corner (mixed, Meyer et al. 2003).

    Examples
    --------
    >>> corner_areas([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    array([[0.25 , 0.125, 0.125]])
    """
    check_choice(kind, "kind", MASS_KINDS)
    V, F = as_mesh(V, F)
    if F.shape[0] > _fused.BLOCK:
        return _fused.corner_areas(V, F, kind)
    A = face_areas(V, F)[:, None]
    if kind == "barycentric":
        return np.repeat(A / 3.0, 3, axis=1)
    cot = cotangent_weights(V, F)
    # corner i: (|e_{i,i+1}|² cot θ_{i+2} + |e_{i,i+2}|² cot θ_{i+1}) / 8, where the edge
    # e_{i,i+1} is the one opposite corner i + 2
    w = squared_edge_lengths(V, F) * cot
    voronoi = (w[:, [1, 2, 0]] + w[:, [2, 0, 1]]) / 8.0
    if kind == "voronoi":
        return voronoi
    obtuse = cot < 0  # in an obtuse triangle: A/2 to the obtuse corner, A/4 to the other two
    return np.where(obtuse.any(axis=1)[:, None], np.where(obtuse, A / 2, A / 4), voronoi)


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
    for triangulated 2-manifolds", Visualization and Mathematics III, Springer, 2003 (Section 3.3
    and Figure 4: the mixed area).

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
    return sp.diags(vertex_sums(F, corner_areas(V, F, kind), V.shape[0]), format="csr")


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
    V, F = as_mesh(V, F)
    u = as_vertex_values(u, V.shape[0], "u")
    energy = -0.5 * np.sum(u * (cotan_laplacian(V, F) @ u), axis=0)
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
    return float(_norm(V[E[:, 0]] - V[E[:, 1]]).mean())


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
    t = half_edges(F)
    k = t.E.shape[0]
    # half-edge i m + f runs from corner i to corner i + 1 of face f, so corner i faces
    # half-edge (i + 1) % 3: the edge opposite each corner, (m, 3)
    opposite = t.he_edge.reshape(3, -1)[[1, 2, 0]].T.ravel()
    w = np.bincount(opposite, weights=0.5 * cotangent_weights(V, F).ravel(), minlength=k)
    angle_sum = np.bincount(opposite, weights=corner_angles(V, F).ravel(), minlength=k)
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
    x0, x1, x2 = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.sum(x0 * np.cross(x1, x2)) / 6.0)
