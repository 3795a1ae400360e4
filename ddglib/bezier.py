r"""Cubic triangular Bézier patches and the Hausdorff bound given by their control points.

A cubic Bézier triangle replaces a flat mesh triangle by a curved piece of surface. On the
reference triangle :math:`\hat T = \{(u, v) : u \ge 0, v \ge 0, w = 1 - u - v \ge 0\}`

.. math::

    \sigma(u, v) = \sum_{i + j + k = 3} \frac{3!}{i!\,j!\,k!}\, w^i u^j v^k\, b_{ijk},

with ten control points :math:`b_{ijk} \in \mathbb R^3`. The exponent ``i`` belongs to ``w``,
``j`` to ``u`` and ``k`` to ``v``, so the patch passes through its corner control points
:math:`\sigma(0, 0) = b_{300}`, :math:`\sigma(1, 0) = b_{030}`, :math:`\sigma(0, 1) = b_{003}`.

Control points are stored as a (10, 3) array in the order of :func:`bezier_control_index`:
``i`` from 3 down to 0, then ``j`` from ``3 - i`` down to 0::

    row:      0    1    2    3    4    5    6    7    8    9
    (i,j,k): 300  210  201  120  111  102  030  021  012  003
"""

from __future__ import annotations

from math import factorial

import numpy as np

from .validation import (
    DDGInputError,
    as_bool,
    as_directions,
    as_mesh,
    as_positive_int,
    as_uv,
    as_vertices,
    check_choice,
)

__all__ = [
    "bezier_control_index",
    "bezier_bernstein",
    "bezier_triangle",
    "bezier_triangle_derivatives",
    "bezier_triangle_normal",
    "bezier_flat_control_points",
    "bezier_hausdorff_bound",
    "bezier_mesh",
    "pn_triangle_control_points",
]

_DEGREE = 3


def _index(degree: int) -> np.ndarray:
    rows = [
        (i, j, degree - i - j) for i in range(degree, -1, -1) for j in range(degree - i, -1, -1)
    ]
    return np.array(rows, dtype=np.int64)


_INDEX3 = _index(3)
_INDEX2 = _index(2)


def bezier_control_index() -> np.ndarray:
    r"""The multi-indices ``(i, j, k)``, ``i + j + k = 3``, of the ten control points, in order.

    Returns
    -------
    (10, 3) int64
        Row ``r`` is the index of control point ``r``; ``i`` is the power of ``w = 1 - u - v``,
        ``j`` of ``u``, ``k`` of ``v``.

    Examples
    --------
    >>> bezier_control_index()[[0, 4, 6, 9]]
    array([[3, 0, 0],
           [1, 1, 1],
           [0, 3, 0],
           [0, 0, 3]])
    """
    return _INDEX3.copy()


def _w(u, v):
    """The third barycentric coordinate ``w = 1 - u - v``, clamped at 0 against rounding.

    On the edge ``u + v = 1`` the difference ``1 - u - v`` can come out as -1.7e-16; a negative
    ``w`` would make ``w**i`` (odd i) and hence a Bernstein polynomial slightly negative.
    """
    return np.maximum(1.0 - u - v, 0.0)


def _as_control_points(control_points, name="control_points"):
    """One patch: (10, d) control points."""
    B, single = _as_control_stack(control_points, name)
    if not single:
        raise DDGInputError(
            f"{name} should be the control points of one patch, shape (10, 3); got a stack of "
            f"shape {B.shape} (this function takes one patch at a time)"
        )
    return B[0]


def _as_stack(X, name, rows, what, dim=(2, 3)):
    """Validate ``(rows, d)`` or ``(m, rows, d)`` points, d in ``dim``.

    Returns the points as a (m, rows, d) float64 stack and whether a single (rows, d) was given.
    """
    try:
        a = np.asarray(X)
    except (TypeError, ValueError):
        a = None
    if a is not None and a.dtype != object and a.ndim == 3:
        if a.shape[1] != rows or a.shape[0] == 0:
            raise DDGInputError(
                f"{name} should hold {what}: shape ({rows}, 3) or a stack (m, {rows}, 3), "
                f"got shape {a.shape}"
            )
        flat = as_vertices(a.reshape(-1, a.shape[2]), name, dim=dim)
        return flat.reshape(a.shape), False
    one = as_vertices(X, name, dim=dim)
    if one.shape[0] != rows:
        raise DDGInputError(
            f"{name} should hold {what}: shape ({rows}, 3) or a stack (m, {rows}, 3), "
            f"got shape {one.shape}"
        )
    return one[None], True


def _as_control_stack(control_points, name="control_points"):
    return _as_stack(
        control_points,
        name,
        10,
        "the 10 control points of a cubic Bézier triangle (order of bezier_control_index())",
    )


def _bernstein(index, w, u, v):
    """Bernstein polynomials (..., len(index)) of the degree of ``index`` at (w, u, v)."""
    n = int(index[0].sum())
    coef = np.array(
        [factorial(n) / (factorial(i) * factorial(j) * factorial(k)) for i, j, k in index]
    )
    W, U, Vv = (x[..., None] for x in (w, u, v))
    return coef * W ** index[:, 0] * U ** index[:, 1] * Vv ** index[:, 2]


def bezier_bernstein(u, v):
    r"""The ten cubic Bernstein polynomials at parameters ``(u, v)``.

    Parameters
    ----------
    u, v : float or array_like
        Parameters in the reference triangle (``u, v >= 0``, ``u + v <= 1``), broadcast together.

    Returns
    -------
    (..., 10) float64
        :math:`B_{ijk}(u, v) = \frac{3!}{i!j!k!} w^i u^j v^k`, in the order of
        :func:`bezier_control_index`. They are non-negative and sum to 1 (a partition of unity),
        which is why the patch lies in the convex hull of its control points. Parameters within
        1e-12 outside the triangle (rounding, e.g. ``w = 1 - u - v = -1.7e-16`` on the edge
        ``u + v = 1``) are clamped onto it, so the values are never negative.

    Examples
    --------
    >>> np.round(bezier_bernstein(1 / 3, 1 / 3), 6)
    array([0.037037, 0.111111, 0.111111, 0.111111, 0.222222, 0.111111,
           0.037037, 0.111111, 0.111111, 0.037037])
    """
    u, v = as_uv(u, v, triangle=True)
    return _bernstein(_INDEX3, _w(u, v), u, v)


def bezier_triangle(control_points, u, v):
    r"""Evaluate a cubic triangular Bézier patch at parameters ``(u, v)``.

    Parameters
    ----------
    control_points : (10, 3) float64
        :math:`b_{ijk}` in the order of :func:`bezier_control_index` ((10, 2) for a planar patch).
    u, v : float or array_like
        Parameters in the reference triangle, broadcast together to a shape ``S``.

    Returns
    -------
    (*S, 3) float64
        :math:`\sigma(u, v) = \sum_{i+j+k=3} \frac{3!}{i!j!k!} w^i u^j v^k b_{ijk}`,
        :math:`w = 1 - u - v`.

    Notes
    -----
    The patch interpolates the corner control points and is tangent there to the control
    polygon's edges; it lies in the convex hull of the ten control points because the Bernstein
    polynomials are non-negative and sum to 1 on :math:`\hat T`. Points outside the reference
    triangle are refused.

    References
    ----------
    G. Farin, *Curves and Surfaces for CAGD*, 5th ed., Morgan Kaufmann 2002 (triangular patches).

    Examples
    --------
    A flat patch (the degree-elevated triangle) reproduces the linear map:

    >>> B = bezier_flat_control_points([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> bezier_triangle(B, [0.0, 0.25, 1.0], [0.0, 0.5, 0.0])
    array([[0.  , 0.  , 0.  ],
           [0.25, 0.5 , 0.  ],
           [1.  , 0.  , 0.  ]])
    """
    B = _as_control_points(control_points)
    u, v = as_uv(u, v, triangle=True)
    return _bernstein(_INDEX3, _w(u, v), u, v) @ B


def bezier_triangle_derivatives(control_points, u, v):
    r"""Partial derivatives :math:`\sigma_u, \sigma_v` of a cubic Bézier triangle.

    Parameters
    ----------
    control_points : (10, 3) float64
        Control points in the order of :func:`bezier_control_index`.
    u, v : float or array_like
        Parameters in the reference triangle, broadcast to a shape ``S``.

    Returns
    -------
    sigma_u, sigma_v : (*S, 3) float64
        Derivatives with respect to ``u`` and ``v`` (``w = 1 - u - v`` varying with them).

    Notes
    -----
    Differentiating the Bernstein form gives quadratic Bézier patches of differences,

    .. math::

        \sigma_u = 3 \sum_{i+j+k=2} B^2_{ijk}\,(b_{i,j+1,k} - b_{i+1,j,k}), \qquad
        \sigma_v = 3 \sum_{i+j+k=2} B^2_{ijk}\,(b_{i,j,k+1} - b_{i+1,j,k}).

    Examples
    --------
    >>> B = bezier_flat_control_points([[0, 0, 0], [2, 0, 0], [0, 1, 0]])
    >>> su, sv = bezier_triangle_derivatives(B, 0.2, 0.3)
    >>> np.round(su, 12), np.round(sv, 12)
    (array([2., 0., 0.]), array([0., 1., 0.]))
    """
    B = _as_control_points(control_points)
    u, v = as_uv(u, v, triangle=True)
    pos = {tuple(t): r for r, t in enumerate(_INDEX3)}
    base = np.array([pos[(i + 1, j, k)] for i, j, k in _INDEX2])
    up = np.array([pos[(i, j + 1, k)] for i, j, k in _INDEX2])
    vp = np.array([pos[(i, j, k + 1)] for i, j, k in _INDEX2])
    B2 = _bernstein(_INDEX2, _w(u, v), u, v)
    return 3.0 * B2 @ (B[up] - B[base]), 3.0 * B2 @ (B[vp] - B[base])


def bezier_triangle_normal(control_points, u, v):
    r"""Unit normal :math:`\sigma_u \times \sigma_v / |\sigma_u \times \sigma_v|` of a 3D patch.

    Parameters
    ----------
    control_points : (10, 3) float64
        Control points in the order of :func:`bezier_control_index`.
    u, v : float or array_like
        Parameters in the reference triangle, broadcast to a shape ``S``.

    Returns
    -------
    (*S, 3) float64
        Unit normals, oriented like the corners ``b300, b030, b003`` taken counter-clockwise.

    Notes
    -----
    Where the patch is singular (:math:`\sigma_u \times \sigma_v = 0`) the normal is undefined
    and a :class:`DDGInputError` names the first such parameter.

    Examples
    --------
    >>> B = bezier_flat_control_points([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> bezier_triangle_normal(B, 0.25, 0.25)
    array([0., 0., 1.])
    """
    B = _as_control_points(control_points)
    if B.shape[1] != 3:
        raise DDGInputError(f"control_points should have shape (10, 3) for a normal, got {B.shape}")
    su, sv = bezier_triangle_derivatives(B, u, v)
    n = np.cross(su, sv)
    length = np.linalg.norm(n, axis=-1)
    scale = float(np.max(np.abs(B - B.mean(axis=0)))) ** 2
    bad = length <= 1e-14 * max(scale, np.finfo(float).tiny)
    if np.any(bad):
        uu, vv = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(v, dtype=float))
        first = np.flatnonzero(np.ravel(bad))[0]
        raise DDGInputError(
            f"the patch is singular (sigma_u x sigma_v = 0) at {int(np.sum(bad))} parameter(s); "
            f"first is (u, v) = ({uu.ravel()[first]}, {vv.ravel()[first]})"
        )
    return n / length[..., None]


def bezier_flat_control_points(T):
    r"""Control points of the flat triangle ``T`` written as a cubic Bézier patch.

    Parameters
    ----------
    T : (3, 3) float64, or (m, 3, 3) for m triangles at once
        Corners :math:`a_0, a_1, a_2` (at ``w = 1``, ``u = 1``, ``v = 1``), e.g. ``V[F]``.

    Returns
    -------
    (10, 3) float64, or (m, 10, 3) for a stack
        :math:`\hat b_{ijk} = (i\,a_0 + j\,a_1 + k\,a_2) / 3`, in the order of
        :func:`bezier_control_index`.

    Notes
    -----
    Degree elevation of the linear map :math:`\tau(u, v) = w a_0 + u a_1 + v a_2`: with these
    control points :func:`bezier_triangle` returns exactly :math:`\tau(u, v)` (the Bernstein
    polynomials reproduce linear functions). The difference between a patch and the flat one is
    then :math:`\sigma - \tau = \sum B_{ijk} (b_{ijk} - \hat b_{ijk})`.

    Examples
    --------
    >>> bezier_flat_control_points([[0, 0, 0], [3, 0, 0], [0, 3, 0]])[[0, 1, 4, 9]]
    array([[0., 0., 0.],
           [1., 0., 0.],
           [1., 1., 0.],
           [0., 3., 0.]])
    """
    T, single = _as_stack(T, "T", 3, "the 3 corners of a triangle")
    B = (_INDEX3 / 3.0) @ T
    return B[0] if single else B


def bezier_hausdorff_bound(control_points, T=None, kind: str = "displacement"):
    r"""Upper bound on the Hausdorff distance between a Bézier patch and a flat triangle.

    Parameters
    ----------
    control_points : (10, 3) float64, or (m, 10, 3) for m patches at once
        Control points :math:`b_{ijk}` in the order of :func:`bezier_control_index`.
    T : (3, 3) or (m, 3, 3) float64, optional
        The triangle :math:`a_0 a_1 a_2` compared with (corner :math:`a_0` at ``w = 1``, then
        ``u = 1``, ``v = 1``); one triangle for all patches of a stack, or one per patch.
        Default: each patch's corners ``b300, b030, b003``.
    kind : {"displacement", "convex_hull"}
        ``"displacement"``: :math:`\max_{ijk} |b_{ijk} - \hat b_{ijk}|`, the largest distance of a
        control point from its flat position :math:`\hat b_{ijk} = (i a_0 + j a_1 + k a_2)/3`.
        ``"convex_hull"``: the classical convex-hull bound,
        :math:`\max_{l, ijk} |a_l - b_{ijk}|`, the largest distance between a corner of ``T`` and
        a control point.

    Returns
    -------
    float, or (m,) float64 for a stack
        ``d`` with :math:`d_H(T, \sigma(\hat T)) \le d`, in the units of the control points.

    Notes
    -----
    *Displacement bound.* The flat triangle is the patch :math:`\tau` with control points
    :math:`\hat b_{ijk}` (:func:`bezier_flat_control_points`), so for every :math:`(u, v)`

    .. math::

        |\sigma(u, v) - \tau(u, v)| = \Big|\sum B_{ijk}(u, v)(b_{ijk} - \hat b_{ijk})\Big|
        \le \max_{ijk} |b_{ijk} - \hat b_{ijk}|,

    since the :math:`B_{ijk}` are non-negative and sum to 1. Each point of the patch is that close
    to a point of ``T`` and vice versa, which bounds both one-sided distances. It is attained when
    one corner control point is moved normal to ``T``; moving only ``b111`` normal to ``T`` by
    ``h`` gives a Hausdorff distance of :math:`\max B_{111} \cdot h = (2/9)\, h`, and an edge
    point ``b210`` gives :math:`(4/9)\, h`.

    *Convex-hull bound.* The patch lies in the convex hull of its control
    points, and :math:`x \mapsto |x - a_l|` is convex, so every patch point is within
    :math:`\max_{ijk} |b_{ijk} - a_l|` of :math:`a_l \in T`; every point of ``T`` is within
    :math:`\max_l |a_l - b_{300}|` of the patch point :math:`b_{300}`. Because :math:`\hat b_{ijk}`
    is a convex combination of the corners, the displacement bound is never larger.

    References
    ----------
    G. Farin, *Curves and Surfaces for CAGD*, 5th ed., Morgan Kaufmann 2002 (the convex hull
    property of Bézier patches).

    Examples
    --------
    Lift the centre control point of the flat unit triangle by 0.9:

    >>> T = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> B = bezier_flat_control_points(T)
    >>> B[4, 2] = 0.9
    >>> round(bezier_hausdorff_bound(B), 6)
    0.9
    >>> round(bezier_hausdorff_bound(B, kind="convex_hull"), 6)
    1.414214
    >>> np.round(bezier_hausdorff_bound(np.stack([B, 2 * B])), 6)    # a stack of two patches
    array([0.9, 1.8])
    """
    B, single = _as_control_stack(control_points)
    check_choice(kind, "kind", ("displacement", "convex_hull"))
    m, _, d = B.shape
    if T is None:
        T = B[:, [0, 6, 9]]
    else:
        T, one_T = _as_stack(T, "T", 3, "the 3 corners of a triangle", dim=d)
        if not one_T and T.shape[0] != m:
            raise DDGInputError(
                f"T holds {T.shape[0]} triangles for {m} patches; "
                "give one triangle or one per patch"
            )
    if kind == "displacement":
        bound = np.linalg.norm(B - (_INDEX3 / 3.0) @ T, axis=2).max(axis=1)
    else:
        bound = np.linalg.norm(B[:, :, None, :] - T[:, None, :, :], axis=3).max(axis=(1, 2))
    return float(bound[0]) if single else bound


def _lattice(k: int):
    """Parameters ``(u, v) = (i, j) / k``, ``i + j <= k``, and the k² lattice triangles.

    Vertex order: i (the power of u) slowest. Triangles are counter-clockwise in (u, v): "up"
    ``(i, j), (i+1, j), (i, j+1)`` and "down" ``(i+1, j), (i+1, j+1), (i, j+1)``.
    """
    i, j = np.meshgrid(np.arange(k + 1), np.arange(k + 1), indexing="ij")
    keep = i + j <= k
    idx = np.full((k + 1, k + 1), -1, dtype=np.int64)
    idx[keep] = np.arange(int(keep.sum()))
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[:-1, 1:], idx[1:, 1:]
    s = (i + j)[:-1, :-1]
    up = np.stack([a, b, c], axis=-1)[s <= k - 1]
    down = np.stack([b, d, c], axis=-1)[s <= k - 2]
    return i[keep] / k, j[keep] / k, np.concatenate([up, down])


def bezier_mesh(control_points, k: int, *, return_uv: bool = False):
    r"""Triangle mesh of a cubic Bézier patch (or of a stack of patches) sampled on a lattice.

    Parameters
    ----------
    control_points : (10, 3) float64, or (m, 10, 3) for m patches
        Control points in the order of :func:`bezier_control_index` ((10, 2) for a planar patch).
    k : int >= 1
        Steps along each edge of the reference triangle.
    return_uv : bool, default False
        Also return the parameters of every vertex.

    Returns
    -------
    V : (m p, 3) float64, with :math:`p = (k+1)(k+2)/2` vertices per patch
        :math:`\sigma(i/k, j/k)` for :math:`i + j \le k` (``u = i/k`` slowest), patch after patch.
    F : (m k², 3) int64
        The lattice triangles of every patch, counter-clockwise in (u, v), so oriented like the
        patch's corners ``b300, b030, b003``; patch ``q`` uses vertices ``q p .. (q+1) p - 1``.
    UV : (m p, 2) float64, only with ``return_uv=True``
        The parameters ``(u, v)`` of each vertex, exact multiples of 1/k.

    Notes
    -----
    Every vertex lies exactly on its patch, the corners are the corner control points, and the
    edges of the lattice along a patch edge depend only on that edge's four control points. The
    patches of a stack are not welded: vertices along a shared edge are repeated (once per
    patch), which does not matter for drawing or for :func:`ddglib.hausdorff_distance`.
    The mesh converges to the patch as :math:`O(k^{-2})` in Hausdorff distance.

    Examples
    --------
    >>> B = bezier_flat_control_points([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> V, F, UV = bezier_mesh(B, 2, return_uv=True)
    >>> V.shape, F.tolist()
    ((6, 3), [[0, 3, 1], [1, 4, 2], [3, 5, 4], [3, 4, 1]])
    >>> bool(np.allclose(V[:, :2], UV))           # the flat patch is the identity in (u, v)
    True
    """
    B, single = _as_control_stack(control_points)
    k = as_positive_int(k, "k")
    return_uv = as_bool(return_uv, "return_uv")
    u, v, F = _lattice(k)
    m, p = B.shape[0], u.size
    V = (_bernstein(_INDEX3, _w(u, v), u, v) @ B).reshape(-1, B.shape[2])
    F = (F[None] + p * np.arange(m)[:, None, None]).reshape(-1, 3)
    V, F = np.ascontiguousarray(V), np.ascontiguousarray(F, dtype=np.int64)
    if return_uv:
        return V, F, np.tile(np.column_stack([u, v]), (m, 1))
    return V, F


# control points on the edges: row, the corner it is next to (exponent 2), the corner it faces
_EDGE_ROWS = [
    (r, int(np.flatnonzero(e == 2)[0]), int(np.flatnonzero(e == 1)[0]))
    for r, e in enumerate(_INDEX3)
    if sorted(e.tolist()) == [0, 1, 2]
]


def pn_triangle_control_points(V, F, N):
    r"""Control points of the curved PN triangles of a mesh with vertex normals.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; corner ``F[f, 0]`` is ``b300`` (``w = 1``), ``F[f, 1]`` is ``b030``
        (``u = 1``), ``F[f, 2]`` is ``b003`` (``v = 1``).
    N : (n, 3) float64
        A normal per vertex (normalized here), e.g. :func:`ddglib.vertex_normals`.

    Returns
    -------
    (m, 10, 3) float64
        One cubic patch per face, rows in the order of :func:`bezier_control_index`; use
        :func:`bezier_triangle`, :func:`bezier_mesh` or :func:`bezier_hausdorff_bound` on them.

    Notes
    -----
    Vlachos et al.: the corners stay, :math:`b_{300} = P_0` etc. Each edge control point starts
    at its flat position one third along the edge and is projected onto the tangent plane of
    the nearer corner,

    .. math:: b_{210} = \tfrac13\big(2P_0 + P_1 - w_{01} N_0\big), \qquad
              w_{ij} = (P_j - P_i)\cdot N_i ,

    and likewise for the other five. The centre point moves from the centroid
    :math:`V_0 = (P_0 + P_1 + P_2)/3` to :math:`E + (E - V_0)/2`, with ``E`` the mean of the six
    edge points. Hence each patch interpolates the three vertices, is tangent there to the
    planes normal to ``N``, and two patches sharing an edge share its boundary curve (it
    depends only on the two end points and their normals): the surface is continuous, its
    normal is not (only the normals at the vertices match). A face whose vertex normals all
    equal its face normal stays flat. On a sphere with exact normals the distance to the
    sphere is :math:`O(h^4)`, against :math:`O(h^2)` for the flat triangles.

    References
    ----------
    A. Vlachos, J. Peters, C. Boyd and J. L. Mitchell, "Curved PN triangles", ACM Symposium on
    Interactive 3D Graphics 2001.

    Examples
    --------
    An octant of the unit sphere as one triangle with the exact normals: the centre of the
    patch is much nearer the sphere (radius 1) than the centre of the flat triangle.

    >>> V = np.eye(3)
    >>> B = pn_triangle_control_points(V, [[0, 1, 2]], V)
    >>> B.shape
    (1, 10, 3)
    >>> mid = bezier_triangle(B[0], 1 / 3, 1 / 3)
    >>> round(float(np.linalg.norm(mid)), 4), round(float(np.linalg.norm(V.mean(0))), 4)
    (0.7698, 0.5774)
    """
    V, F = as_mesh(V, F)
    N = as_directions(N, V.shape[0], 3, "N")
    P, Nc = V[F], N[F]  # (m, 3, 3): corners and their normals
    B = (_INDEX3 / 3.0) @ P  # flat positions
    for r, a, b in _EDGE_ROWS:  # the six edge points
        w = np.einsum("mx,mx->m", P[:, b] - P[:, a], Nc[:, a])
        B[:, r] = (2.0 * P[:, a] + P[:, b] - w[:, None] * Nc[:, a]) / 3.0
    E = B[:, [r for r, _, _ in _EDGE_ROWS]].mean(axis=1)
    B[:, 4] = E + 0.5 * (E - P.mean(axis=1))
    return B
