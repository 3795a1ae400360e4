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
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .mesh import _boundary_vertex_mask
from .operators import _blocks, _CornerSums, _cross, _dot, _Geometry, _unit_normals, _vertex_sums
from .validation import DDGInputError, as_mesh, check_choice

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


# ---------------------------------------------------------------------------------------------
# private helpers (validated input)
# ---------------------------------------------------------------------------------------------


def _lv_terms(g: _Geometry) -> list[np.ndarray]:
    """Per-corner parts (x, y, z rows, each (3, m)) of ``L V``, the cotan Laplacian of V.

    Corner k weighs the edge ``e_k = x_b − x_a`` opposite it, ``(a, b) = (F[:, k+1], F[:, k+2])``:
    ``(L V)_a`` gains ``d_k = ½ cot θ_k e_k`` and ``(L V)_b`` loses it. Collected per corner,
    corner i gets ``d_{i+2} − d_{i+1}``; the vertex sums equal ``cotan_laplacian(V, F) @ V``.
    """
    d = [0.5 * g.cot[k] * g.edges[k] for k in range(3)]
    corner = [d[(i + 2) % 3] - d[(i + 1) % 3] for i in range(3)]
    return [np.stack([corner[i][c] for i in range(3)]) for c in range(3)]


_TERMS = {  # name: (number of rows, per-corner arrays of one block)
    "angle": (1, lambda g: [g.angles]),
    "area": (1, lambda g: [g.corner_areas("mixed")]),
    "LV": (3, _lv_terms),
    "normal": (4, lambda g: g.normal_terms("angle")),
}


def _sums(V: np.ndarray, F: np.ndarray, *names: str) -> dict[str, np.ndarray]:
    """One pass over the faces: the requested per-vertex sums of :data:`_TERMS`."""
    k = sum(_TERMS[name][0] for name in names)
    S = _vertex_sums(V, F, lambda g: [t for name in names for t in _TERMS[name][1](g)], k)
    out, row = {}, 0
    for name in names:
        k = _TERMS[name][0]
        out[name] = S[row] if k == 1 else S[row : row + k]
        row += k
    return out


def _angle_defect(V: np.ndarray, F: np.ndarray, angle_sum: np.ndarray) -> np.ndarray:
    full = np.where(_boundary_vertex_mask(F, V.shape[0]), np.pi, 2.0 * np.pi)
    return np.where(angle_sum > 0, full - angle_sum, 0.0)  # angle_sum is 0 only where unused


def _require_cells(area: np.ndarray) -> np.ndarray:
    """Return the mixed cell areas (n,); raise if a vertex has none (no face uses it)."""
    empty = area <= 0
    if empty.any():
        i = int(np.flatnonzero(empty)[0])
        raise DDGInputError(
            f"{int(empty.sum())} vertex/vertices of V belong to no face (first is vertex {i}): "
            "their cell has zero area, so a pointwise curvature is undefined there; drop them "
            "with ddglib.remove_unreferenced(V, F)"
        )
    return area


def _signed_mean_curvature(s: dict[str, np.ndarray]) -> np.ndarray:
    Hn = -0.5 * s["LV"] / _require_cells(s["area"])
    N = _unit_normals(s["normal"][:3], s["normal"][3])
    sign = np.where(_dot(Hn, N) < 0, -1.0, 1.0)
    return sign * np.sqrt(_dot(Hn, Hn))


def _tangent_frames(N: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangent vectors (p, q), (3, k) each, with (p, q, N) right-handed, for unit normals N.

    The branch-free construction of Duff et al., "Building an orthonormal basis, revisited"
    (JCGT 6(1), 2017): a smooth function of N except across the plane n_z = 0, cheap enough to
    recompute wherever a frame is needed instead of storing it.
    """
    nx, ny, nz = N
    sg = np.where(nz < 0, -1.0, 1.0)
    a = -1.0 / (sg + nz)
    b = nx * ny * a
    p = (1.0 + sg * nx * nx * a, sg * b, -sg * nx)
    q = (b, sg + ny * ny * a, -ny)
    return np.stack(p), np.stack(q)


def _from_tangent_form(a, b, c, p, q, taubin: bool = False) -> PrincipalCurvatures:
    """Eigen-decompose the symmetric 2×2 forms [[a, b], [b, c]] given in the frames (p, q).

    Closed form: eigenvalues ``mean ∓ rad``, and ``(cos φ, sin φ)`` with ``φ = ½ atan2(2b, a − c)``
    is the eigenvector of the larger one (exact, and much faster than ``np.linalg.eigh`` on a
    stack of 2×2 matrices). With ``taubin``, Taubin's eigenvalues (3κ1 + κ2)/8 and (κ1 + 3κ2)/8
    are mapped back to κ1, κ2.
    """
    mean = 0.5 * (a + c)
    rad = np.hypot(0.5 * (a - c), b)
    lo, hi = mean - rad, mean + rad
    if taubin:
        lo, hi = 3.0 * lo - hi, 3.0 * hi - lo
    phi = 0.5 * np.arctan2(2.0 * b, a - c)
    cs, sn = np.cos(phi), np.sin(phi)
    d2 = cs * p + sn * q
    d1 = sn * p - cs * q  # (d1, d2, n) right-handed
    return PrincipalCurvatures(lo, hi, np.ascontiguousarray(d1.T), np.ascontiguousarray(d2.T))


def _principal_formula(V: np.ndarray, F: np.ndarray) -> PrincipalCurvatures:
    s = _sums(V, F, "angle", "area", "LV", "normal")
    H = _signed_mean_curvature(s)
    K = _angle_defect(V, F, s["angle"]) / s["area"]
    disc = np.sqrt(np.maximum(H * H - K, 0.0))
    return PrincipalCurvatures(H - disc, H + disc, None, None)


def _first_pass(V: np.ndarray, F: np.ndarray, extra: str):
    """Vertex frames for the two tensor estimators, from one pass over the faces.

    Returns the unit vertex normals N (3, n) with Max's weights (their tangent frames are
    ``_tangent_frames(N)``), the per-vertex totals of ``extra``: the mixed cell areas
    (``"mixed"``) or the areas of the faces around the vertex (``"area"``), and the (3, m)
    per-corner values of ``extra``.
    """

    def terms(g):
        w = g.corner_areas("mixed") if extra == "mixed" else np.broadcast_to(0.5 * g.dbl, (3, g.m))
        return g.normal_terms("max") + [w]

    acc = _CornerSums(F, V.shape[0], 5)
    for g in _blocks(V, F):
        for j, values in enumerate(terms(g)):
            acc.add(g, j, values)
    S = acc.sums()
    _require_cells(S[4])  # refuse vertices no face uses
    return _unit_normals(S[:3], S[3]), S[4], acc.values[4]


def _principal_taubin(V: np.ndarray, F: np.ndarray) -> PrincipalCurvatures:
    N, face_area_sum, _ = _first_pass(V, F, "area")
    T = _CornerSums(F, V.shape[0], 3)  # tensor components (pp, pq, qq) per corner
    for g in _blocks(V, F, nondegenerate=False):  # checked in the first pass
        area = 0.5 * g.dbl
        for i in range(3):
            nv = g.at_corner(N, i)
            pv, qv = _tangent_frames(nv)  # the frame of the vertex, recomputed at the corner
            acc = np.zeros((3, g.m))
            for d in (g.edges[(i + 2) % 3], -g.edges[(i + 1) % 3]):  # u − v, both neighbours
                # The tensor lives in the tangent plane (t ⊥ n_v): work in the frame (p, q).
                dp, dq, dn = _dot(d, pv), _dot(d, qv), _dot(d, nv)
                tt = dp * dp + dq * dq
                # face area × κ_vu / |t|², κ_vu = 2 n·(v − u) / |v − u|² (positive on a sphere
                # with outward n); dividing by |t|² normalises the tangent direction (dp, dq)
                den = (tt + dn * dn) * tt
                wk = np.divide(-2.0 * area * dn, den, out=np.zeros_like(tt), where=tt > 0)
                acc[0] += wk * dp * dp
                acc[1] += wk * dp * dq
                acc[2] += wk * dq * dq
            for k in range(3):
                T.values[k][i, g.start : g.start + g.m] = acc[k]
    # Each ordered pair (v, u) in a face contributes with that face's area, so an edge vu is
    # weighted by the total area of its faces (Taubin's weights), normalised to sum to 1.
    T = T.sums() / (2.0 * face_area_sum)
    return _from_tangent_form(T[0], T[1], T[2], *_tangent_frames(N), taubin=True)


def _principal_rusinkiewicz(V: np.ndarray, F: np.ndarray) -> PrincipalCurvatures:
    N, weight_sum, corner_w = _first_pass(V, F, "mixed")
    T = _CornerSums(F, V.shape[0], 3)  # second fundamental form (pp, pq, qq) per corner
    for g in _blocks(V, F, nondegenerate=False):  # checked in the first pass
        nf, E = g.normals, g.edges
        Nc = [g.at_corner(N, i) for i in range(3)]  # vertex normals at the three corners
        # Per-face orthonormal frame: eu along e_2 (from corner 0 to corner 1), ev = n_f × eu.
        len2 = np.sqrt(g.sqlen[2])
        eu = E[2] / len2
        ev = _cross(nf, eu)
        # Edge coordinates (a_k, b_k) = (e_k·eu, e_k·ev) and the normal differences along the
        # edges, Δn_k = n_{k+2} − n_{k+1}, in the same frame: (du_k, dv_k). The edges and the
        # differences each sum to zero around the face, which saves a third of the products.
        a1, b1 = _dot(E[1], eu), _dot(E[1], ev)
        a2 = len2
        a0, b0 = -(a1 + a2), -b1
        dn1 = Nc[0] - Nc[2]
        dn2 = Nc[1] - Nc[0]
        du1, dv1 = _dot(dn1, eu), _dot(dn1, ev)
        du2, dv2 = _dot(dn2, eu), _dot(dn2, ev)
        du0, dv0 = -(du1 + du2), -(dv1 + dv2)
        # Least squares for II = [[e, f], [f, g]] with II (a_k, b_k) = (pu_k, pv_k), k = 0, 1, 2:
        # normal equations [[saa, sab, 0], [sab, saa + sbb, sab], [0, sab, sbb]] x = r, solved
        # with the adjugate; det = (saa + sbb)(saa sbb − sab²) > 0 for a non-degenerate face.
        saa = a0 * a0 + a1 * a1 + a2 * a2
        sab = a0 * b0 + a1 * b1
        sbb = b0 * b0 + b1 * b1
        r0 = a0 * du0 + a1 * du1 + a2 * du2
        r1 = b0 * du0 + b1 * du1 + a0 * dv0 + a1 * dv1 + a2 * dv2
        r2 = b0 * dv0 + b1 * dv1
        s = saa + sbb
        det = s * (saa * sbb - sab * sab)
        fe = ((s * sbb - sab * sab) * r0 - sab * sbb * r1 + sab * sab * r2) / det
        ff = (-sab * sbb * r0 + saa * sbb * r1 - saa * sab * r2) / det
        fg = (sab * sab * r0 - saa * sab * r1 + (saa * s - sab * sab) * r2) / det

        # At each corner, rotate the face frame onto the vertex's tangent plane by the smallest
        # rotation taking n_f to n_v: eu ↦ eu' = eu − (eu·n_v) / (1 + n_f·n_v) (n_f + n_v), and
        # ev ↦ ev' = n_v × eu'. In the vertex frame (p, q), eu' = (u1, u2) and ev' = (−u2, u1),
        # so the form [[e, f], [f, g]] becomes R [[e, f], [f, g]] Rᵀ with R = [[u1, −u2],
        # [u2, u1]]. The corners' mixed (Voronoi) areas weigh the average over the faces.
        w = corner_w[:, g.start : g.start + g.m]
        for i in range(3):
            nv = Nc[i]
            p, q = _tangent_frames(nv)  # the frame of the vertex, recomputed at the corner
            k = _dot(nv, eu) / np.maximum(1.0 + _dot(nf, nv), 1e-12)  # n_f = −n_v only if folded
            u1 = _dot(p, eu) - k * _dot(p, nf)
            u2 = _dot(q, eu) - k * _dot(q, nf)
            u11, u12, u22 = u1 * u1, u1 * u2, u2 * u2
            wi = w[i]
            T.values[0][i, g.start : g.start + g.m] = wi * (fe * u11 - 2.0 * ff * u12 + fg * u22)
            T.values[1][i, g.start : g.start + g.m] = wi * ((fe - fg) * u12 + ff * (u11 - u22))
            T.values[2][i, g.start : g.start + g.m] = wi * (fe * u22 + 2.0 * ff * u12 + fg * u11)
    T = T.sums() / weight_sum
    return _from_tangent_form(T[0], T[1], T[2], *_tangent_frames(N))


# ---------------------------------------------------------------------------------------------
# public API
# ---------------------------------------------------------------------------------------------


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
    for triangulated 2-manifolds", VisMath 2002.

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
    return _angle_defect(V, F, _sums(V, F, "angle")["angle"])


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
    for triangulated 2-manifolds", VisMath 2002.

    Examples
    --------
    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> np.round(gaussian_curvature(V, F), 6)   # π / (area of one face)
    array([0.906900, 0.906900, 0.906900, 0.906900])
    """
    V, F = as_mesh(V, F)
    s = _sums(V, F, "angle", "area")
    return _angle_defect(V, F, s["angle"]) / _require_cells(s["area"])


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
    for triangulated 2-manifolds", VisMath 2002.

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
    s = _sums(V, F, "LV", "area")
    return np.ascontiguousarray((-0.5 * s["LV"] / _require_cells(s["area"])).T)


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
    for triangulated 2-manifolds", VisMath 2002.

    Examples
    --------
    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])
    >>> bool(np.all(mean_curvature(V, F) > 0)), bool(np.all(mean_curvature(V, F[:, ::-1]) < 0))
    (True, True)
    """
    V, F = as_mesh(V, F)
    return _signed_mean_curvature(_sums(V, F, "LV", "area", "normal"))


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
        return _principal_formula(V, F)
    if method == "taubin":
        return _principal_taubin(V, F)
    return _principal_rusinkiewicz(V, F)
