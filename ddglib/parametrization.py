r"""Flattening a disk-shaped mesh into the plane: Tutte, harmonic and least-squares conformal maps.

A parametrization assigns each vertex a point ``UV[i]`` of the plane, mapping every triangle
linearly. Smoothly, a map with first fundamental form :math:`I` is an *isometry* if :math:`I`
is the identity (lengths kept; only developable surfaces, :math:`K = 0`, have one), *conformal*
if :math:`I = \lambda\,\mathrm{Id}` (angles kept: Mercator's projection) and *equiareal* if
:math:`\det I = 1` (areas kept: Lambert's projection). On a triangle the Jacobian :math:`J` of
the map has singular values :math:`\sigma_1 \ge \sigma_2`, and the three ideals read
:math:`\sigma_1 = \sigma_2 = 1`, :math:`\sigma_1 = \sigma_2`, :math:`\sigma_1\sigma_2 = 1`
(:func:`map_distortion` measures how far a map is from each).

The three maps here all solve one sparse linear system:

* :func:`tutte_embedding` -- boundary on a circle, every interior vertex the average of its
  neighbours (positive *convex-combination* weights): on a triangulated disk it never folds
  (Tutte 1963 for 3-connected graphs, Floater 2003 for every triangulated disk).
* :func:`harmonic_map` -- the same with cotangent weights, the minimiser of the Dirichlet
  energy; closer to conformal, but a negative cotan weight can make it fold
  (:func:`harmonic_fold_example`).
* :func:`lscm` -- free boundary, minimises the conformal energy (Dirichlet energy minus signed
  area); exact on planar meshes.

Every function here needs a *topological disk*: one connected, consistently oriented manifold
mesh with exactly one boundary loop and genus 0, and no vertex that no face uses; otherwise a
:class:`~ddglib.validation.DDGInputError` says which of these fails.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .operators import cotan_laplacian, dirichlet_energy, uniform_laplacian
from .validation import (
    DDGInputError,
    as_bool,
    as_mesh,
    as_vertex_uv,
    as_vertices,
    check_choice,
    disk_boundary,
    require_used_vertices,
)

__all__ = [
    "tutte_embedding",
    "harmonic_map",
    "lscm",
    "dirichlet_energy",
    "conformal_energy",
    "map_distortion",
    "MapDistortion",
    "harmonic_fold_example",
]

BOUNDARY_SPACINGS = ("uniform", "arc_length")


# ---------------------------------------------------------------------------------------------
# shared steps
# ---------------------------------------------------------------------------------------------


def _disk(V, F) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Validated disk ``(V, F)`` with non-degenerate faces, and its boundary loop.

    The loop runs with the surface on its left (the faces' direction), so mapping it
    counter-clockwise onto a circle gives positively oriented triangles.
    """
    V, F = as_mesh(V, F, nondegenerate=True)
    loop = disk_boundary(V, F)
    require_used_vertices(V, F, "they have no place in a parametrization")
    return V, F, loop


def _circle(V, loop, spacing) -> np.ndarray:
    """Points on the unit circle for the boundary loop, counter-clockwise from (1, 0)."""
    b = loop.size
    if spacing == "uniform":
        t = np.arange(b) / b
    else:
        length = np.linalg.norm(V[np.roll(loop, -1)] - V[loop], axis=1)
        t = np.concatenate([[0.0], np.cumsum(length)[:-1]]) / length.sum()
    angle = 2 * np.pi * t
    return np.column_stack([np.cos(angle), np.sin(angle)])


def _factorize(A, what: str):
    """Sparse LU of a symmetric (or Hermitian) definite matrix, symmetric ordering and pivots.

    Every system here is a Laplacian or the (complex Hermitian) conformal form restricted to
    the free vertices: symmetric, and definite once the boundary or the pins are fixed (the
    Dirichlet and conformal energies vanish only on the constants and the similarities). Such
    a matrix needs no row pivoting, so SuperLU is told to keep the diagonal pivots
    (``SymmetricMode``) and to order by minimum degree on the graph of ``A`` (``A + Aᵀ``)
    instead of its default column ordering for ``AᵀA``. On a 100k-vertex disk that halves the
    fill and the factorization time.
    """
    try:
        return spla.splu(
            sp.csc_matrix(A),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options={"SymmetricMode": True},
        )
    except RuntimeError as err:  # "Factor is exactly singular"
        raise DDGInputError(f"the linear system of the {what} is singular ({err})") from None


def _fixed_boundary_map(L, loop, UVb, what) -> np.ndarray:
    """Solve ``L[I, I] UV[I] = -L[I, B] UV[B]`` for the interior vertices ``I``."""
    n = L.shape[0]
    UV = np.zeros((n, 2))
    UV[loop] = UVb
    interior = np.ones(n, dtype=bool)
    interior[loop] = False
    if interior.any():
        L = sp.csr_matrix(L)
        inner = np.flatnonzero(interior)
        rhs = -(L[inner][:, loop] @ UVb)
        UV[inner] = _factorize(L[inner][:, inner], what).solve(np.ascontiguousarray(rhs))
    return UV


# ---------------------------------------------------------------------------------------------
# fixed-boundary maps
# ---------------------------------------------------------------------------------------------


def tutte_embedding(V, F, boundary: str = "uniform") -> np.ndarray:
    r"""Tutte's embedding: boundary on the unit circle, interior vertices at their neighbours' mean.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions (used only to space the boundary by arc length).
    F : (m, 3) int64
        Triangles of a topological disk (see Raises); faces of zero area are refused.
    boundary : {"uniform", "arc_length"}
        Boundary vertices equally spaced on the circle, or spaced like the boundary's edge
        lengths.

    Returns
    -------
    UV : (n, 2) float64
        Boundary vertices on the unit circle, counter-clockwise in the direction of the faces,
        the first vertex of the loop at (1, 0); interior vertices inside the polygon they form.
        Triangles keep the orientation of ``F`` (positive signed area in UV; see Notes).

    Raises
    ------
    DDGInputError
        If the mesh is not a disk: several components, no boundary, several boundary loops,
        not manifold or not consistently oriented, genus > 0; or vertices no face uses.

    Notes
    -----
    A convex-combination map solves, for every interior vertex *i*,

    .. math::

        u_i = \sum_{j \in N(i)} \lambda_{ij} u_j, \qquad \lambda_{ij} > 0,\ \sum_j \lambda_{ij} = 1,

    here with uniform weights :math:`\lambda_{ij} = 1/\deg i`, i.e. ``L[I, I] u_I = -L[I, B] u_B``
    with the graph Laplacian :math:`L = A - D` (:func:`~ddglib.operators.uniform_laplacian`),
    solved by a sparse LU factorization.

    What is guaranteed, and under which conditions. Tutte's theorem: if the edge graph is
    planar and 3-connected, and the fixed cycle bounds a face and is placed on a *strictly*
    convex polygon, the barycentric placement is a straight-line embedding whose faces are all
    convex. A triangulated disk need not be 3-connected (an interior edge joining two boundary
    vertices, a *dividing edge*, splits it), but Floater (2003) proves more for it: a
    convex-combination map of a triangulated disk whose boundary goes, in order, onto a convex
    polygon is one-to-one unless a dividing edge is mapped into the polygon's boundary. Here the
    boundary vertices are distinct points of the unit circle, so every one of them is a corner
    of a strictly convex polygon and no dividing edge can lie on its boundary: every triangle
    keeps its orientation and none degenerates, and the image is that inscribed polygon (not
    the disk). On a polygon that is only convex (three boundary images on a line) the triangles
    of a dividing edge along that line would collapse; in floating point, a mesh with very
    skinny triangles can still give image triangles of nearly zero area. The map ignores the
    geometry, so triangles are distorted wherever the mesh is irregular.

    References
    ----------
    W. T. Tutte, "How to draw a graph", Proc. London Math. Soc. 13, 1963.
    M. S. Floater, "Parametrization and smooth approximation of surface triangulations",
    CAGD 14(3), 1997 (the convex-combination maps); "One-to-one piecewise linear mappings over
    triangulations", Math. Comp. 72, 2003 (their injectivity on every triangulated disk).

    Examples
    --------
    A square fan around a centre vertex: the centre lands at the origin.

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]]
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]
    >>> np.round(tutte_embedding(V, F), 6) + 0.0
    array([[ 0.,  0.],
           [ 1.,  0.],
           [ 0.,  1.],
           [-1.,  0.],
           [ 0., -1.]])
    """
    check_choice(boundary, "boundary", BOUNDARY_SPACINGS)
    V, F, loop = _disk(V, F)
    L = uniform_laplacian(F, V.shape[0])
    return _fixed_boundary_map(L, loop, _circle(V, loop, boundary), "Tutte embedding")


def harmonic_map(V, F, boundary: str = "arc_length") -> np.ndarray:
    r"""Discrete harmonic map onto the unit disk: cotangent weights, boundary on the circle.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles of a topological disk; faces of zero area are refused.
    boundary : {"arc_length", "uniform"}
        Boundary vertices on the unit circle spaced by the boundary's edge lengths (default), or
        equally.

    Returns
    -------
    UV : (n, 2) float64
        Boundary on the unit circle, counter-clockwise in the direction of the faces, the first
        loop vertex at (1, 0); interior vertices where the Dirichlet energy is least.

    Raises
    ------
    DDGInputError
        If the mesh is not a disk (as for :func:`tutte_embedding`), or if the cotan system is
        singular (possible only with negative weights).

    Notes
    -----
    Minimises the Dirichlet energy :math:`E_D(u) = \tfrac12\int_M \lVert\nabla u\rVert^2 dA =
    -\tfrac12 u^\top L u` of both coordinates with the boundary fixed, i.e. solves the discrete
    Laplace equation :math:`(L u)_i = 0` at interior vertices with the cotan Laplacian
    (:func:`~ddglib.operators.cotan_laplacian`),

    .. math:: \sum_{j \in N(i)} \tfrac12(\cot\alpha_{ij} + \cot\beta_{ij})\,(u_j - u_i) = 0 .

    These are convex-combination weights only where every :math:`\alpha_{ij} + \beta_{ij} < \pi`
    (a Delaunay mesh). Across an edge whose opposite angles sum to more than π the weight is
    negative, Floater's guarantee is lost and triangles can fold (flipped orientation); see
    :func:`harmonic_fold_example`. On a flat mesh whose boundary already lies on the circle
    with the same spacing the map is the identity (cotan weights reproduce linear functions).

    References
    ----------
    U. Pinkall and K. Polthier, "Computing discrete minimal surfaces and their conjugates",
    Experimental Mathematics 2(1), 1993. M. Eck, T. DeRose, T. Duchamp, H. Hoppe, M. Lounsbery
    and W. Stuetzle, "Multiresolution analysis of arbitrary meshes", SIGGRAPH 1995.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]]
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]
    >>> np.round(harmonic_map(V, F)[0], 6) + 0.0
    array([0., 0.])
    """
    check_choice(boundary, "boundary", BOUNDARY_SPACINGS)
    V, F, loop = _disk(V, F)
    UVb = _circle(V, loop, boundary)
    return _fixed_boundary_map(cotan_laplacian(V, F), loop, UVb, "harmonic map")


# ---------------------------------------------------------------------------------------------
# least-squares conformal map
# ---------------------------------------------------------------------------------------------


def _conformal_form(V, F, loop) -> sp.csr_matrix:
    """Hermitian ``H`` (n, n) with ``z^H H z = E_C``, the conformal energy of ``z = u + i v``.

    ``E_D(u) + E_D(v) = -z^H L z / 2``; the signed image area ``A(u, v) = u^T S v`` (shoelace
    formula, ``S[i, j] = 1/2`` on each loop edge i -> j, ``S`` antisymmetric) is
    ``-z^H (i S) z / 2``, so ``H = -L/2 + i S/2``: the 2n real unknowns (u, v) in n complex ones.
    """
    n = V.shape[0]
    L = cotan_laplacian(V, F)
    i, j = loop, np.roll(loop, -1)
    S = sp.coo_matrix((np.full(i.size, 0.5), (i, j)), shape=(n, n)).tocsr()
    return (-0.5 * L + 0.5j * (S - S.T)).tocsr()


def _farthest_pair(P: np.ndarray) -> tuple[int, int]:
    """Indices of the two points of ``P`` farthest apart (exact, in row blocks)."""
    best, pair = -1.0, (0, min(1, P.shape[0] - 1))
    step = max(1, 4_000_000 // P.shape[0])
    for s in range(0, P.shape[0], step):
        d2 = np.sum((P[s : s + step, None, :] - P[None, :, :]) ** 2, axis=2)
        k = int(np.argmax(d2))
        a, b = divmod(k, P.shape[0])
        if d2[a, b] > best:
            best, pair = float(d2[a, b]), (s + a, b)
    return pair


def lscm(V, F, pinned=None, pinned_uv=None) -> np.ndarray:
    r"""Least-squares conformal map (free boundary) of a disk, with two (or more) pinned vertices.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles of a topological disk; faces of zero area are refused.
    pinned : sequence of int, optional
        Vertices whose UV is fixed, at least two. Default: the two boundary vertices farthest
        apart in space.
    pinned_uv : (k, 2) float64, optional
        Their UV positions. Default (only for two pins): ``(0, 0)`` and ``(d, 0)`` with ``d``
        their distance in space, so a planar mesh is reproduced up to a rigid motion.

    Returns
    -------
    UV : (n, 2) float64
        Positively oriented (triangles keep the orientation of ``F``).

    Raises
    ------
    DDGInputError
        If the mesh is not a disk (as for :func:`tutte_embedding`), or the pins are not distinct
        vertices with distinct positions.

    Notes
    -----
    A map is conformal where its Jacobian is a similarity, :math:`\sigma_1 = \sigma_2`. Per unit
    area :math:`\tfrac12\lVert J\rVert_F^2 - \det J = \tfrac12(\sigma_1 - \sigma_2)^2 \ge 0`, so
    the *conformal energy*

    .. math:: E_C(u, v) = E_D(u) + E_D(v) - A(u, v)

    is zero exactly for conformal maps, where :math:`E_D = -\tfrac12 u^\top L u` is the
    Dirichlet energy (cotan Laplacian) and :math:`A(u, v) = \tfrac12\sum_{(i\to j) \in \partial M}
    (u_i v_j - u_j v_i)` the signed area of the image, which depends on the boundary alone
    (Desbrun, Meyer and Alliez's "discrete natural conformal parametrization"; Mullen et al.).
    :math:`E_C` is a quadratic form :math:`x^\top Q x` in :math:`x = (u, v)`, twice Lévy et al.'s
    least-squares residual :math:`\sum_T A_T\, \lvert \partial_{\bar z} (u + i v)\rvert^2`
    (per face :math:`\lvert\partial_{\bar z}f\rvert = (\sigma_1 - \sigma_2)/2`). It vanishes on
    translations and scales by :math:`|a|^2` under :math:`z \mapsto a z`, so one pin fixes the
    translation and a second keeps the map from collapsing to a point and fixes rotation and
    scale. In the complex unknown :math:`z = u + i v` the energy is the Hermitian form
    :math:`E_C = z^H H z`, :math:`H = -\tfrac12 L + \tfrac{i}{2} S` with :math:`S` the
    antisymmetric matrix of the boundary edges (:math:`A(u, v) = u^\top S v`); Lévy et al.
    also wrote the map in complex numbers. The free rows of :math:`H z = 0` (the normal
    equations of the least-squares problem) are solved with one sparse LU factorization of an
    n × n complex matrix instead of the equivalent 2n × 2n real one (less than half the time).
    The boundary is free: it takes the shape that is most conformal. Moving the pinned
    *positions* of the same two vertices moves the result by a similarity; pinning *other*
    vertices changes it slightly on a curved mesh (the motivation of Mullen et al.'s spectral
    variant). A planar or developable mesh is mapped to an exactly
    similar copy of itself (:math:`E_C = 0`) whatever the pins.

    ``igl.lscm(V, F, b, bc)`` minimises the same energy; with the same pins it gives the same UV.

    References
    ----------
    B. Lévy, S. Petitjean, N. Ray and J. Maillot, "Least squares conformal maps for automatic
    texture atlas generation", SIGGRAPH 2002. M. Desbrun, M. Meyer and P. Alliez, "Intrinsic
    parameterizations of surface meshes", Eurographics 2002. P. Mullen, Y. Tong, P. Alliez and
    M. Desbrun, "Spectral conformal parameterization", SGP 2008.

    Examples
    --------
    A planar triangle fan is reproduced up to a rigid motion:

    >>> V = np.array([[0, 0, 0], [2, 0, 0], [0, 1, 0], [-2, 0, 0], [0, -1, 0]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]
    >>> UV = lscm(V, F, pinned=[3, 1])
    >>> np.round(UV, 6) + 0.0
    array([[ 2.,  0.],
           [ 4.,  0.],
           [ 2.,  1.],
           [ 0.,  0.],
           [ 2., -1.]])
    """
    V, F, loop = _disk(V, F)
    n = V.shape[0]
    if pinned is None:
        a, b = _farthest_pair(V[loop])
        pinned = np.array([loop[a], loop[b]], dtype=np.int64)
        if pinned_uv is not None:
            raise DDGInputError("pinned_uv was given without pinned: say which vertices it is for")
    else:
        try:
            pinned = np.asarray(pinned)
        except (TypeError, ValueError) as err:
            raise DDGInputError(f"pinned could not be read as vertex indices: {err}") from None
        if pinned.ndim != 1 or pinned.size < 2 or pinned.dtype.kind not in "iu":
            raise DDGInputError(
                f"pinned should be a 1-D sequence of at least 2 integer vertex indices, got "
                f"shape {pinned.shape} and dtype {pinned.dtype}"
            )
        pinned = pinned.astype(np.int64)
        if pinned.min() < 0 or pinned.max() >= n:
            raise DDGInputError(
                f"pinned holds vertex index {int(pinned[(pinned < 0) | (pinned >= n)][0])}, "
                f"outside 0..{n - 1}"
            )
        if np.unique(pinned).size != pinned.size:
            raise DDGInputError(f"pinned repeats a vertex: {pinned.tolist()}")
    if pinned_uv is None:
        if pinned.size != 2:
            raise DDGInputError(f"pinned has {pinned.size} vertices: give their pinned_uv too")
        d = float(np.linalg.norm(V[pinned[1]] - V[pinned[0]]))
        pinned_uv = np.array([[0.0, 0.0], [d, 0.0]])
    else:
        pinned_uv = as_vertices(pinned_uv, "pinned_uv", dim=2)
        if pinned_uv.shape[0] != pinned.size:
            raise DDGInputError(
                f"pinned_uv should have one row per pinned vertex, shape ({pinned.size}, 2), got "
                f"{pinned_uv.shape}"
            )
    if np.unique(pinned_uv, axis=0).shape[0] < 2:
        raise DDGInputError(
            "pinned_uv puts every pinned vertex at the same point: the map would collapse"
        )

    H = _conformal_form(V, F, loop)
    z_pinned = pinned_uv[:, 0] + 1j * pinned_uv[:, 1]
    free = np.ones(n, dtype=bool)
    free[pinned] = False
    free = np.flatnonzero(free)
    z = np.zeros(n, dtype=complex)
    z[pinned] = z_pinned
    if free.size:
        rhs = -(H[free][:, pinned] @ z_pinned)
        z[free] = _factorize(H[free][:, free], "least-squares conformal map").solve(rhs)
    return np.column_stack([z.real, z.imag])


def conformal_energy(V, F, UV) -> float:
    r"""Conformal energy :math:`E_C = E_D(u) + E_D(v) - A(u, v)` of a map of a disk (>= 0).

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions of a topological disk.
    F : (m, 3) int64
        Triangles; faces of zero area are refused.
    UV : (n, 2) float64
        The map.

    Returns
    -------
    float
        :math:`\sum_T A_T\,\tfrac12(\sigma_1 - \sigma_2)^2`, zero exactly for maps that are
        conformal on every triangle, positive otherwise; units of UV², invariant under rigid
        motions and scaling of ``V``. Scaling UV by ``s`` scales it by ``s²``. The signed area
        :math:`A` is taken with the orientation of ``F``, so an orientation-reversing map (a
        mirror image) has :math:`E_C = 2A_D > 0`.

    Notes
    -----
    See :func:`lscm`, which minimises it. :math:`E_D` is
    :func:`~ddglib.operators.dirichlet_energy`.

    Examples
    --------
    A planar triangle is conformal to itself; squashing it vertically is not:

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> F = [[0, 1, 2]]
    >>> round(conformal_energy(V, F, [[0, 0], [1, 0], [0, 1]]), 12)
    0.0
    >>> round(conformal_energy(V, F, [[0, 0], [1, 0], [0, 0.5]]), 12)
    0.0625
    """
    V, F, loop = _disk(V, F)
    UV = as_vertex_uv(UV, V.shape[0])
    z = UV[:, 0] + 1j * UV[:, 1]
    return float(np.vdot(z, _conformal_form(V, F, loop) @ z).real)


# ---------------------------------------------------------------------------------------------
# distortion
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MapDistortion:
    r"""Per-face distortion of a piecewise-linear map ``V -> UV`` (see :func:`map_distortion`).

    Attributes
    ----------
    sigma1, sigma2 : (m,) float64
        Singular values :math:`\sigma_1 \ge \sigma_2 \ge 0` of each face's Jacobian (UV as given,
        not rescaled).
    conformal : (m,) float64
        :math:`\sigma_1/\sigma_2 \ge 1`; 1 where the face is mapped conformally (a similarity);
        ``inf`` on faces mapped to a segment or a point.
    area : (m,) float64
        :math:`s^2\sigma_1\sigma_2`: UV area over surface area after rescaling UV by ``s`` to the
        same total area; 1 where the map keeps (relative) area.
    isometric : (m,) float64
        :math:`\max(s\sigma_1, 1/(s\sigma_2)) \ge 1`: the largest stretch or shrink of a length
        after the same rescaling; 1 only for an isometry; ``inf`` where ``sigma2 == 0``.
    signed_area : (m,) float64
        Signed UV area of each face, positive when counter-clockwise in the UV plane.
    flipped : (m,) bool
        Faces whose UV orientation is opposite to the majority's (folds).
    degenerate : (m,) bool
        Faces whose UV image has (numerically) zero area.
    surface_area : (m,) float64
        Area of each face in space.
    scale : float
        ``s``, :math:`\sqrt{\sum A_{3D} / \sum |A_{UV}|}` (1 if ``normalize=False``).
    """

    sigma1: np.ndarray
    sigma2: np.ndarray
    conformal: np.ndarray
    area: np.ndarray
    isometric: np.ndarray
    signed_area: np.ndarray
    flipped: np.ndarray
    degenerate: np.ndarray
    surface_area: np.ndarray
    scale: float

    def summary(self) -> dict:
        """Mesh-wide numbers: counts of flipped and degenerate faces, and area-weighted means and
        extremes of each distortion (means over the faces with finite values)."""
        w = self.surface_area
        finite = np.isfinite(self.conformal)

        def mean(x):
            if not finite.any():
                return np.inf
            return float(np.sum(w[finite] * x[finite]) / np.sum(w[finite]))

        return {
            "n_faces": int(w.size),
            "n_flipped": int(self.flipped.sum()),
            "frac_flipped": float(self.flipped.mean()),
            "n_degenerate": int(self.degenerate.sum()),
            "conformal_mean": mean(self.conformal),
            "conformal_max": float(self.conformal.max()),
            "area_min": float(self.area.min()),
            "area_max": float(self.area.max()),
            "area_log_mean_abs": mean(np.abs(np.log(np.maximum(self.area, np.finfo(float).tiny)))),
            "isometric_mean": mean(self.isometric),
            "isometric_max": float(self.isometric.max()),
            "scale": float(self.scale),
        }


def map_distortion(V, F, UV, normalize: bool = True) -> MapDistortion:
    r"""Angle, area and length distortion of each triangle of a map to the plane, and its folds.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions (any mesh; it need not be a disk).
    F : (m, 3) int64
        Triangles; faces of zero area in space are refused.
    UV : (n, 2) float64
        Parameter position of every vertex.
    normalize : bool
        Rescale UV so that its total (unsigned) area equals the surface area before measuring
        area and isometric distortion (default). Conformal distortion does not depend on it.

    Returns
    -------
    MapDistortion
        Per-face arrays (see :class:`MapDistortion`) and a ``summary()`` dict.

    Notes
    -----
    Each face is given orthonormal coordinates in its own plane (first axis along
    :math:`p_1 - p_0`, second axis :math:`n \times` first), where its edges form
    :math:`X = [p_1 - p_0,\ p_2 - p_0]` (2×2, :math:`\det X = 2A_{3D} > 0`); with
    :math:`D = [q_1 - q_0,\ q_2 - q_0]` the UV edges, the Jacobian is :math:`J = D X^{-1}` and
    :math:`\det J = A_{UV}/A_{3D}` (signed). The singular values of a 2×2 matrix
    :math:`\begin{pmatrix} a & b \\ c & d \end{pmatrix}` are, in closed form,

    .. math::

        \sigma_{1,2} = \bigl|\, \sqrt{E^2 + H^2} \pm \sqrt{F^2 + G^2}\, \bigr|, \quad
        E = \tfrac{a + d}{2},\ F = \tfrac{a - d}{2},\ G = \tfrac{c + b}{2},\ H = \tfrac{c - b}{2},

    with :math:`\sigma_1\sigma_2 = |\det J|`. A face is conformal when :math:`\sigma_1 =
    \sigma_2`, equiareal when :math:`\sigma_1\sigma_2 = 1`, isometric when both are 1. Because
    UV has an arbitrary scale (a unit disk for :func:`harmonic_map`), area and isometric
    distortion are measured after rescaling UV by :math:`s` so that total areas agree; then
    ``area`` is each face's share of the UV area over its share of the surface area. A face is
    *flipped* when its signed UV area has the sign opposite to that of most faces (the
    orientation of the map as a whole); a face with zero UV area is *degenerate* (neither).

    Examples
    --------
    A right triangle squashed to half its height: conformal distortion 2.

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> d = map_distortion(V, [[0, 1, 2]], [[0, 0], [1, 0], [0, 0.5]], normalize=False)
    >>> float(d.sigma1[0]), float(d.sigma2[0]), float(d.conformal[0]), bool(d.flipped[0])
    (1.0, 0.5, 2.0, False)
    """
    V, F = as_mesh(V, F, nondegenerate=True)
    UV = as_vertex_uv(UV, V.shape[0])
    normalize = as_bool(normalize, "normalize")
    e1 = V[F[:, 1]] - V[F[:, 0]]
    e2 = V[F[:, 2]] - V[F[:, 0]]
    normal = np.cross(e1, e2)
    double_area = np.linalg.norm(normal, axis=1)
    x1 = np.linalg.norm(e1, axis=1)
    axis1 = e1 / x1[:, None]
    axis2 = np.cross(normal / double_area[:, None], axis1)
    x2 = np.einsum("ij,ij->i", e2, axis1)
    y2 = np.einsum("ij,ij->i", e2, axis2)
    d1 = UV[F[:, 1]] - UV[F[:, 0]]
    d2 = UV[F[:, 2]] - UV[F[:, 0]]
    # J = D X^{-1}, X = [[x1, x2], [0, y2]], X^{-1} = [[1/x1, -x2/(x1 y2)], [0, 1/y2]]
    a = d1[:, 0] / x1
    c = d1[:, 1] / x1
    b = (d2[:, 0] - a * x2) / y2
    d = (d2[:, 1] - c * x2) / y2
    E, Fh, G, H = (a + d) / 2, (a - d) / 2, (c + b) / 2, (c - b) / 2
    q, r = np.hypot(E, H), np.hypot(Fh, G)
    sigma1 = q + r
    sigma2 = np.abs(q - r)
    signed_area = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    surface_area = 0.5 * double_area
    degenerate = sigma2 <= 1e-12 * np.maximum(sigma1, np.finfo(float).tiny)
    sign = np.where(degenerate, 0, np.sign(signed_area))
    majority = 1 if np.sum(sign > 0) >= np.sum(sign < 0) else -1
    flipped = sign == -majority
    total_uv = float(np.sum(np.abs(signed_area)))
    if normalize and total_uv > 0:
        scale = float(np.sqrt(surface_area.sum() / total_uv))
    else:
        scale = 1.0
    with np.errstate(divide="ignore"):
        conformal = np.where(degenerate, np.inf, sigma1 / np.where(degenerate, 1.0, sigma2))
        shrink = np.where(degenerate, np.inf, 1.0 / np.where(degenerate, 1.0, scale * sigma2))
    return MapDistortion(
        sigma1=sigma1,
        sigma2=sigma2,
        conformal=conformal,
        area=scale**2 * sigma1 * sigma2,
        isometric=np.maximum(scale * sigma1, shrink),
        signed_area=signed_area,
        flipped=flipped,
        degenerate=degenerate,
        surface_area=surface_area,
        scale=scale,
    )


# ---------------------------------------------------------------------------------------------
# a mesh on which the harmonic map folds
# ---------------------------------------------------------------------------------------------


def harmonic_fold_example() -> tuple[np.ndarray, np.ndarray]:
    r"""A small flat disk on which :func:`harmonic_map` folds and :func:`tutte_embedding` does not.

    Returns
    -------
    V : (6, 3) float64
        One interior vertex (0) and a convex pentagon of boundary vertices (1..5) in the plane
        z = 0.
    F : (5, 3) int64
        The fan of five triangles around vertex 0, counter-clockwise.

    Notes
    -----
    How it is built: the interior vertex sits just below the long boundary edge 1-2, so the
    triangle (0, 1, 2) is an obtuse sliver (its angle at vertex 0 is about 175°) and edges 0-1
    and 0-2 get large positive cotan weights (about 11 and 28). Boundary vertex 2 lies almost on
    the segment from vertex 0 to vertex 3, so the angle at 2 opposite edge 0-3 is about 175° as
    well; with the 36° angle on the other side, the angles opposite edge 0-3 sum to more than π
    and its weight is *negative* (about −5.6). The harmonic
    map puts vertex 0 at the weighted mean of the boundary's images on the circle; the large
    weights pull it to the chord 1-2, and the negative weight pushes it across that chord, out
    of its own one-ring: triangle (0, 1, 2) flips (and the map is no longer one-to-one). Tutte's
    uniform weights put vertex 0 at the plain mean of the five boundary images, inside the
    convex pentagon: nothing flips. The same mechanism (an obtuse sliver next to the boundary
    and a non-Delaunay edge behind it) folds harmonic maps of real scans.

    Examples
    --------
    >>> V, F = harmonic_fold_example()
    >>> int(map_distortion(V, F, harmonic_map(V, F)).flipped.sum())
    1
    >>> int(map_distortion(V, F, tutte_embedding(V, F)).flipped.sum())
    0
    """
    V = np.array(
        [
            [0.0, 0.35, 0.0],
            [1.0, 0.7, 0.0],
            [-1.0, 0.1, 0.0],
            [-3.0, -0.6, 0.0],
            [-0.4, -0.7, 0.0],
            [-0.1, -0.5, 0.0],
        ]
    )
    F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5], [0, 5, 1]], dtype=np.int64)
    return V, F
