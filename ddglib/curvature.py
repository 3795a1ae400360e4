"""Discrete curvatures of triangle meshes: angle defect, Gaussian, mean and principal curvatures.

Conventions (the same in every function):

* *integrated* quantities are sums over a vertex's cell (the angle defect, in radians);
  *pointwise* ones are integrated ones divided by the cell area, the mixed area of Meyer et al.
  (:func:`ddglib.mass_matrix` with ``kind="mixed"``);
* normals are outward for counter-clockwise faces, and curvature is positive where the surface
  bends away from its normal, as on a sphere: there ``H = 1/r``, ``K = 1/r²``,
  ``κ1 = κ2 = 1/r``; principal curvatures come sorted, ``κ1 ≤ κ2``;
* vertices no face uses have a defect of 0; pointwise quantities are undefined there (their
  cell has no area) and raise :class:`DDGInputError`: drop them first with
  :func:`ddglib.remove_unreferenced`;
* the formulas assume a manifold mesh. At boundary vertices the angle defect is the discrete
  geodesic curvature of the boundary; what each other function returns there is written in its
  docstring.

On meshes of more than 16k faces the angle sums of :func:`angle_defect`, the cotan Laplacian
of the positions in :func:`mean_curvature_normal` and the tensors of
:func:`principal_curvatures` are computed block by block by ``ddglib._fused`` (the same
formulas, fused: faster and lighter on memory at a million faces).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _fused
from .mesh import boundary_vertex_mask
from .operators import (
    corner_angles,
    corner_areas,
    cotan_laplacian,
    face_areas,
    face_normals,
    mass_matrix,
    vertex_normals,
    vertex_sums,
)
from .validation import as_mesh, check_choice, require_used_vertices

__all__ = [
    "angle_defect",
    "gaussian_curvature",
    "mean_curvature_normal",
    "mean_curvature",
    "principal_curvatures",
    "PrincipalCurvatures",
]

PRINCIPAL_METHODS = ("formula", "taubin", "rusinkiewicz")


class PrincipalCurvatures(NamedTuple):
    """Principal curvatures ``k1 ≤ k2`` (n,) and unit principal directions ``d1``, ``d2`` (n, 3).

    The directions are ``None`` for methods that do not estimate them.
    """

    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray | None
    d2: np.ndarray | None


_NO_CELL = "their cell has zero area, so a pointwise curvature is undefined there"


def _cell_areas(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """The mixed cell area of every vertex (n,); refuse vertices no face uses (no cell)."""
    require_used_vertices(V, F, _NO_CELL)
    return mass_matrix(V, F, "mixed").diagonal()


def angle_defect(V, F) -> np.ndarray:
    """Integrated Gaussian curvature at each vertex: the angle defect.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected.

    Returns
    -------
    delta : (n,) float64
        In radians (dimensionless, invariant under scaling):

        .. math:: \\delta_i = 2\\pi - \\sum_{T \\ni i} \\theta_i^T \\ \\text{(interior)},\\qquad
                  \\delta_i = \\pi - \\sum_{T \\ni i} \\theta_i^T \\ \\text{(boundary)}.

        The boundary value is the discrete geodesic curvature (turning angle) of the boundary
        curve at that vertex. Vertices no face uses get 0.

    Notes
    -----
    Integrated, not pointwise: :math:`\\delta_i \\approx \\int_{\\text{cell } i} K\\,dA` inside
    and :math:`\\approx \\int k_g\\,ds` (plus the cell's share of :math:`\\int K\\,dA`) on the
    boundary. With these two cases the sum is exactly :math:`2\\pi\\chi` on a manifold mesh
    (discrete Gauss-Bonnet: each face's angles sum to π, and ``2E = 3F + E_boundary``). A vertex
    is on the boundary when one of its edges lies in a single face
    (:func:`ddglib.boundary_vertex_mask`). ``igl.gaussian_curvature`` returns ``2π − Σθ`` at
    every vertex; at boundary vertices the two differ by exactly π.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete differential-geometry operators
    for triangulated 2-manifolds", Visualization and Mathematics III, Springer, 2003.

    Examples
    --------
    A regular tetrahedron (three 60° angles at each vertex) and a single right triangle (all
    three vertices on the boundary):

    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> np.round(angle_defect(V, F) / np.pi, 6)
    array([1., 1., 1., 1.])
    >>> np.round(angle_defect([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]) / np.pi, 6)
    array([0.5 , 0.75, 0.75])
    """
    V, F = as_mesh(V, F)
    n = V.shape[0]
    if F.shape[0] > _fused.BLOCK:  # the same sums, block by block
        angle_sum = _fused.vertex_angle_sums(V, F)
    else:
        angle_sum = vertex_sums(F, corner_angles(V, F), n)  # Σ_T θ_i^T
    full = np.where(boundary_vertex_mask(F, n), np.pi, 2.0 * np.pi)  # π on the boundary
    return np.where(angle_sum > 0, full - angle_sum, 0.0)  # 0 where no face is


def gaussian_curvature(V, F) -> np.ndarray:
    """Pointwise Gaussian curvature: the angle defect divided by the mixed cell area.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected, and every vertex must belong to a face.

    Returns
    -------
    K : (n,) float64
        :math:`K_i = \\delta_i / A_i` with :math:`\\delta_i` from :func:`angle_defect` and
        :math:`A_i` the mixed (Meyer) cell area. Units 1/length²; ``1/r²`` on a sphere of
        radius r. At boundary vertices this is :math:`(\\pi - \\sum\\theta) / A_i`, the boundary's
        geodesic curvature spread over the cell, not the Gaussian curvature of the surface.

    Raises
    ------
    DDGInputError
        Bad input, zero-area faces, or vertices no face uses.

    Notes
    -----
    ``igl.gaussian_curvature`` returns the *integrated* ``2π − Σθ`` at every vertex; at interior
    vertices it equals ``K * A`` here.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete differential-geometry operators
    for triangulated 2-manifolds", Visualization and Mathematics III, Springer, 2003.

    Examples
    --------
    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> np.round(gaussian_curvature(V, F), 6)   # π / (area of one face)
    array([0.906900, 0.906900, 0.906900, 0.906900])
    """
    V, F = as_mesh(V, F)
    return angle_defect(V, F) / _cell_areas(V, F)


def mean_curvature_normal(V, F) -> np.ndarray:
    """Pointwise mean curvature normal ``H n = −½ M⁻¹ L V`` (the cotan formula).

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected, and every vertex must belong to a face.

    Returns
    -------
    Hn : (n, 3) float64
        .. math:: (H n)_i = \\frac{1}{4 A_i} \\sum_{j \\in N(i)}
                  (\\cot\\alpha_{ij} + \\cot\\beta_{ij})(x_i - x_j)

        with :math:`A_i` the mixed cell area. Units 1/length. On a sphere it points outward
        and has length 1/r; it vanishes on a plane. At boundary vertices the formula also
        measures the boundary curve: it gains an in-surface component of order 1/h (h the edge
        length) and is not the mean curvature normal there; it is returned as computed, so mask
        boundary vertices (:func:`ddglib.boundary_vertex_mask`) where that matters.

    Raises
    ------
    DDGInputError
        Bad input, zero-area faces, or vertices no face uses (their cell area is 0).

    Notes
    -----
    ``L`` is :func:`ddglib.cotan_laplacian` (integrated, negative semi-definite) and ``M`` the
    mixed :func:`ddglib.mass_matrix`, so ``M⁻¹ L V ≈ Δx = −2 H n``. The integrated vector
    ``−½ L V`` is ``H n`` times the cell area; the gradient of the total surface area with respect
    to the vertex positions is ``−L V``, twice it.
    Independent of the face orientation: flipping every face leaves it unchanged.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete differential-geometry operators
    for triangulated 2-manifolds", Visualization and Mathematics III, Springer, 2003.

    Examples
    --------
    At each vertex of a regular tetrahedron the vector points away from the centroid:

    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> Hn = mean_curvature_normal(V, F)
    >>> np.allclose(Hn / np.linalg.norm(Hn, axis=1)[:, None], V / np.sqrt(3))
    True
    """
    V, F = as_mesh(V, F)
    if F.shape[0] > _fused.BLOCK:  # the same sums, block by block, without the matrix
        LV = _fused.laplacian_of_positions(V, F)
    else:
        LV = cotan_laplacian(V, F) @ V
    return -0.5 * LV / _cell_areas(V, F)[:, None]


def mean_curvature(V, F) -> np.ndarray:
    """Signed pointwise mean curvature ``H = (κ1 + κ2)/2`` from the cotan formula.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles, consistently oriented; faces of zero area are rejected, and every vertex
        must belong to a face.

    Returns
    -------
    H : (n,) float64
        :math:`H_i = \\pm \\lVert (H n)_i \\rVert`, the length of :func:`mean_curvature_normal`,
        with the sign of its dot product with the angle-weighted vertex normal. Units 1/length;
        ``+1/r`` on a sphere with outward normals, ``−1/r`` when its faces are listed clockwise.
        At boundary vertices this is the same formula, dominated by the boundary term (see
        :func:`mean_curvature_normal`) and not the mean curvature: mask boundary vertices where
        that matters.

    Raises
    ------
    DDGInputError
        Bad input, zero-area faces, or vertices no face uses.

    References
    ----------
    M. Meyer, M. Desbrun, P. Schröder and A. H. Barr, "Discrete differential-geometry operators
    for triangulated 2-manifolds", Visualization and Mathematics III, Springer, 2003.

    Examples
    --------
    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])
    >>> bool(np.all(mean_curvature(V, F) > 0)), bool(np.all(mean_curvature(V, F[:, ::-1]) < 0))
    (True, True)
    """
    V, F = as_mesh(V, F)
    Hn = mean_curvature_normal(V, F)
    inward = np.sum(Hn * vertex_normals(V, F, "angle"), axis=1) < 0
    return np.where(inward, -1.0, 1.0) * np.linalg.norm(Hn, axis=1)


def _tensor_frames(V: np.ndarray, F: np.ndarray):
    """Unit vertex normals with Max's weights (n, 3) and the tangent frames (p, q) of each."""
    require_used_vertices(V, F, _NO_CELL)
    N = vertex_normals(V, F, "max")
    p, q = _fused.tangent_frames(N.T)
    return N, p.T, q.T


def _from_tangent_form(T: np.ndarray, P, Q, taubin: bool = False) -> PrincipalCurvatures:
    """Eigen-decompose the symmetric 2×2 forms ``[[a, b], [b, c]] = T`` (3, n) in the frames
    (P, Q) (n, 3 each).

    Closed form: eigenvalues ``mean ∓ rad``, and ``(cos φ, sin φ)`` with ``φ = ½ atan2(2b, a − c)``
    is the eigenvector of the larger one (exact, and much faster than ``np.linalg.eigh`` on a
    stack of 2×2 matrices). With ``taubin``, Taubin's eigenvalues (3κ1 + κ2)/8 and (κ1 + 3κ2)/8
    are mapped back to κ1, κ2.
    """
    a, b, c = T
    mean = 0.5 * (a + c)
    rad = np.hypot(0.5 * (a - c), b)
    lo, hi = mean - rad, mean + rad
    if taubin:
        lo, hi = 3.0 * lo - hi, 3.0 * hi - lo
    phi = 0.5 * np.arctan2(2.0 * b, a - c)
    cs, sn = np.cos(phi)[:, None], np.sin(phi)[:, None]
    d2 = cs * P + sn * Q
    d1 = sn * P - cs * Q  # (d1, d2, n) right-handed
    return PrincipalCurvatures(lo, hi, d1, d2)


def _dots(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products along the last axis."""
    return np.sum(a * b, axis=-1)


def _taubin_tensor(V: np.ndarray, F: np.ndarray, N, P, Q) -> np.ndarray:
    """Taubin's tensor ``(pp, pq, qq)`` (3, n) in the vertex frames (P, Q)."""
    n = V.shape[0]
    A = face_areas(V, F)[:, None]
    x, p, q, nv = V[F], P[F], Q[F], N[F]  # at every corner v of every face
    T = np.zeros((3, n))
    for other in ([1, 2, 0], [2, 0, 1]):  # the two other corners u of the face
        d = x[:, other] - x  # u − v
        dp, dq, dn = _dots(d, p), _dots(d, q), _dots(d, nv)
        tt = dp * dp + dq * dq  # |t|², t the projection of u − v on the tangent plane
        # face area × κ_vu / |t|², κ_vu = 2 n·(v − u) / |v − u|²: the tangent direction (dp, dq)
        # divided by |t|² is the unit t
        w = np.divide(-2.0 * A * dn, (tt + dn * dn) * tt, out=np.zeros_like(tt), where=tt > 0)
        T += [vertex_sums(F, w * s * t, n) for s, t in ((dp, dp), (dp, dq), (dq, dq))]
    # each ordered pair (v, u) in a face counts with that face's area: an edge vu is weighted
    # by the area of its faces (Taubin's weights), normalised to sum to 1
    return T / (2.0 * vertex_sums(F, np.repeat(A, 3, axis=1), n))


def _rusinkiewicz_tensor(V: np.ndarray, F: np.ndarray, N, P, Q) -> np.ndarray:
    """Rusinkiewicz's second fundamental form ``(pp, pq, qq)`` (3, n) in the frames (P, Q)."""
    n = V.shape[0]
    nf = face_normals(V, F)
    x, nv = V[F], N[F]
    e = x[:, [2, 0, 1]] - x[:, [1, 2, 0]]  # e_k: the edge opposite corner k
    dn = nv[:, [2, 0, 1]] - nv[:, [1, 2, 0]]  # Δn_k: the change of the normal along e_k
    eu = e[:, 2] / np.linalg.norm(e[:, 2], axis=1)[:, None]  # a frame (eu, ev) of the face
    ev = np.cross(nf, eu)
    a, b = _dots(e, eu[:, None]), _dots(e, ev[:, None])  # the edges in the frame
    du, dv = _dots(dn, eu[:, None]), _dots(dn, ev[:, None])  # and the normal changes
    # least squares for II = [[e, f], [f, g]] with II (a_k, b_k) = (du_k, dv_k), k = 0, 1, 2
    saa, sab, sbb = (np.sum(s * t, axis=1) for s, t in ((a, a), (a, b), (b, b)))
    zero = np.zeros_like(saa)
    normal_eq = np.stack(
        [np.stack(r, -1) for r in ((saa, sab, zero), (sab, saa + sbb, sab), (zero, sab, sbb))],
        axis=1,
    )
    rhs = np.stack([np.sum(a * du, 1), np.sum(b * du + a * dv, 1), np.sum(b * dv, 1)], axis=1)
    II = np.linalg.solve(normal_eq, rhs[..., None])[..., 0]
    fe, ff, fg = II[:, [0]], II[:, [1]], II[:, [2]]
    # at each corner, rotate the face frame onto the vertex's tangent plane by the smallest
    # rotation taking n_f to n_v: eu ↦ eu − (eu·n_v) / (1 + n_f·n_v) (n_f + n_v), whose
    # coordinates (u1, u2) in the vertex frame (p, q) give the rotation R = [[u1, −u2], [u2, u1]]
    # of the form, R II Rᵀ
    k = _dots(nv, eu[:, None]) / np.maximum(1.0 + _dots(nf[:, None], nv), 1e-12)
    eu_v = eu[:, None] - k[..., None] * (nf[:, None] + nv)
    u1, u2 = _dots(P[F], eu_v), _dots(Q[F], eu_v)
    u11, u12, u22 = u1 * u1, u1 * u2, u2 * u2
    form = (
        fe * u11 - 2.0 * ff * u12 + fg * u22,
        (fe - fg) * u12 + ff * (u11 - u22),
        fe * u22 + 2.0 * ff * u12 + fg * u11,
    )
    w = corner_areas(V, F, "mixed")  # averaged over the faces with the corners' mixed areas
    return np.stack([vertex_sums(F, w * t, n) for t in form]) / vertex_sums(F, w, n)


def principal_curvatures(V, F, method: str = "formula") -> PrincipalCurvatures:
    """Principal curvatures ``κ1 ≤ κ2`` at each vertex and, for two methods, their directions.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles, consistently oriented; faces of zero area are rejected, and every vertex
        must belong to a face.
    method : {"formula", "taubin", "rusinkiewicz"}
        ``"formula"``
            :math:`\\kappa_{1,2} = H \\mp \\sqrt{\\max(H^2 - K, 0)}` from :func:`mean_curvature`
            and :func:`gaussian_curvature`; no directions. The clamp hides that the two discrete
            estimates need not satisfy :math:`H^2 \\ge K`.
        ``"taubin"``
            Taubin (1995): at vertex v the tensor
            :math:`M_v = \\sum_{u \\sim v} w_{vu} \\kappa_{vu} t_{vu} t_{vu}^\\top` built from
            the directional curvatures
            :math:`\\kappa_{vu} = 2\\, n_v \\cdot (v - u) / \\lVert v - u \\rVert^2` along the
            edges, :math:`t_{vu}` the unit projection of ``u − v`` onto the tangent plane and
            :math:`w_{vu}` proportional to the area of the faces on the edge. Its tangent
            eigenvalues approximate those of the continuous tensor
            :math:`\\frac{1}{2\\pi}\\int \\kappa_\\theta t_\\theta t_\\theta^\\top d\\theta`,
            :math:`m_1 = \\tfrac38\\kappa_1 + \\tfrac18\\kappa_2` and
            :math:`m_2 = \\tfrac18\\kappa_1 + \\tfrac38\\kappa_2`, so
            :math:`\\kappa_1 = 3m_1 - m_2` and :math:`\\kappa_2 = 3m_2 - m_1`.
        ``"rusinkiewicz"``
            Rusinkiewicz (2004): per face, the second fundamental form
            :math:`\\mathrm{II} = \\begin{pmatrix} e & f \\\\ f & g \\end{pmatrix}` in an
            orthonormal frame :math:`(u, v)` of the face plane is fitted by least squares to
            :math:`\\mathrm{II}\\,(e_k \\cdot u,\\ e_k \\cdot v)^\\top
            = (\\Delta n_k \\cdot u,\\ \\Delta n_k \\cdot v)^\\top` over the three edges
            :math:`e_k`, with :math:`\\Delta n_k` the difference of the vertex normals along
            :math:`e_k` (finite differences of the normal). Each face's form is rotated into the
            tangent frame of each of its vertices and averaged there with the corners' mixed
            (Voronoi) areas as weights; its eigen-decomposition gives the curvatures and
            directions.

    Returns
    -------
    PrincipalCurvatures
        Named tuple ``(k1, k2, d1, d2)``: ``k1 ≤ k2`` (n,) float64, units 1/length, and unit
        tangent directions ``d1``, ``d2`` (n, 3) float64, orthogonal to each other and to the
        vertex normal n, with ``(d1, d2, n)`` right-handed (``None`` for ``"formula"``). Each
        direction is defined up to sign, and is arbitrary where ``k1 == k2`` (an umbilic point,
        e.g. everywhere on a sphere).

    Raises
    ------
    DDGInputError
        Bad input, an unknown ``method``, zero-area faces, vertices no face uses, or a vertex
        whose face normals cancel.

    Notes
    -----
    Sign convention as in :func:`mean_curvature`: positive where the surface bends away from
    its normal, ``κ1 = κ2 = 1/r`` on a sphere with outward normals; ``(k1 + k2) / 2`` agrees
    with :func:`mean_curvature` in the limit. The two tensor methods use vertex normals with
    Max's weights (:func:`ddglib.vertex_normals` with ``weighting="max"``), which are exact
    for vertices on a sphere; angle-weighted normals carry a first-order error on irregular
    meshes that the normal differences of ``"rusinkiewicz"`` would turn into an O(1) curvature
    error.

    What to expect: ``"formula"`` converges where the cotan formula and the angle defect do
    (e.g. on icospheres and regular tori), and inherits their boundary terms at boundary
    vertices. ``"rusinkiewicz"`` is exact on a sphere (up to rounding) and converges at second
    order on smooth, regular meshes; at boundary vertices it averages the one-sided faces and
    stays an estimate of the surface's curvatures. ``"taubin"`` recovers the mean
    :math:`(\\kappa_1 + \\kappa_2)/2` well, but its split into κ1 and κ2 is exact only where
    the edge directions around a vertex are evenly spread (a regular polygon): elsewhere, as on
    icospheres or on the split-quad grid of a torus, it is biased by an amount that does *not*
    shrink under refinement.

    ``igl.principal_curvature`` fits a quadric in a ring neighbourhood instead, returns the
    maximal direction and value first, and uses the same sign convention.

    References
    ----------
    G. Taubin, "Estimating the tensor of curvature of a surface from a polyhedral
    approximation", ICCV 1995. S. Rusinkiewicz, "Estimating curvatures and their derivatives
    on triangle meshes", 3DPVT 2004. N. Max, "Weights for computing vertex normals from facet
    normals", Journal of Graphics Tools 4(2), 1999.

    Examples
    --------
    On a regular octahedron inscribed in the unit sphere every method gives κ1 = κ2 = 1 at
    every vertex (by symmetry):

    >>> V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
    >>> F = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5],
    ...      [0, 3, 5]]
    >>> pc = principal_curvatures(V, F, method="taubin")
    >>> np.round(pc.k1, 6), np.round(pc.k2, 6)
    (array([1., 1., 1., 1., 1., 1.]), array([1., 1., 1., 1., 1., 1.]))
    >>> pc.d1.shape, principal_curvatures(V, F).d1 is None
    ((6, 3), True)
    """
    check_choice(method, "method", PRINCIPAL_METHODS)
    V, F = as_mesh(V, F)
    if method == "formula":
        H, K = mean_curvature(V, F), gaussian_curvature(V, F)
        root = np.sqrt(np.maximum(H * H - K, 0.0))
        return PrincipalCurvatures(H - root, H + root, None, None)
    N, P, Q = _tensor_frames(V, F)
    if F.shape[0] > _fused.BLOCK:  # the same tensors, block by block
        T = _fused.principal_tensor(V, F, N, method)
    elif method == "taubin":
        T = _taubin_tensor(V, F, N, P, Q)
    else:
        T = _rusinkiewicz_tensor(V, F, N, P, Q)
    return _from_tangent_form(T, P, Q, taubin=method == "taubin")
