"""Procedural triangle meshes: spheres, tori, cylinders, disks, minimal surfaces, genus-g surfaces.

Every function returns ``(V, F)`` with ``V`` (n, 3) float64 and ``F`` (m, 3) int64, faces listed
counter-clockwise seen from outside, so that ``(V[F1] - V[F0]) x (V[F2] - V[F0])`` points outward
(away from the enclosed solid on closed surfaces, away from the axis on cylinders and catenoids,
towards +z on the flat disk).

Parametric meshes sample a parametrisation ``x(u, v)`` on a grid and split each grid quad into two
triangles; the grid is listed so that ``x_u x x_v`` is the outward normal, which makes the faces
counter-clockwise. Surfaces of higher genus come from marching cubes of an implicit function ``f``
that is negative inside (:func:`implicit_surface`, :func:`genus_surface`).

>>> V, F = icosphere(1)
>>> V.shape, F.shape
((42, 3), (80, 3))
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .mesh import require_manifold
from .validation import (
    DDGInputError,
    as_bool,
    as_directions,
    as_mask,
    as_number,
    as_positive_int,
    as_vertices,
    check_choice,
)

__all__ = [
    "icosphere",
    "uv_sphere",
    "torus",
    "cylinder",
    "disk",
    "helicoid",
    "catenoid",
    "implicit_surface",
    "genus_surface",
    "perturb",
]


def _grid_faces(n_u: int, n_v: int, periodic_u: bool, periodic_v: bool) -> np.ndarray:
    """Triangles of a grid whose vertex ``(i, j)`` has index ``i * n_v + j``.

    Quad ``(i, j), (i+1, j), (i+1, j+1), (i, j+1)`` is counter-clockwise in the ``(u, v)`` plane
    and becomes triangles ``[a, b, c]`` and ``[a, c, d]``. Periodic directions wrap around.
    """
    iu = np.arange(n_u if periodic_u else n_u - 1)
    jv = np.arange(n_v if periodic_v else n_v - 1)
    i, j = np.meshgrid(iu, jv, indexing="ij")
    i, j = i.ravel(), j.ravel()
    i1 = (i + 1) % n_u
    j1 = (j + 1) % n_v
    a = i * n_v + j
    b = i1 * n_v + j
    c = i1 * n_v + j1
    d = i * n_v + j1
    F = np.concatenate([np.stack([a, b, c], axis=1), np.stack([a, c, d], axis=1)])
    return F.astype(np.int64)


# --------------------------------------------------------------------------------------------
# spheres
# --------------------------------------------------------------------------------------------


def _icosahedron() -> tuple[np.ndarray, np.ndarray]:
    t = (1.0 + np.sqrt(5.0)) / 2.0
    # the 12 vertices and 20 faces as tables, several rows per line
    # fmt: off
    V = np.array(
        [
            [-1, t, 0],
            [1, t, 0],
            [-1, -t, 0],
            [1, -t, 0],
            [0, -1, t],
            [0, 1, t],
            [0, -1, -t],
            [0, 1, -t],
            [t, 0, -1],
            [t, 0, 1],
            [-t, 0, -1],
            [-t, 0, 1],
        ],
        dtype=np.float64,
    )
    F = np.array(
        [
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ],
        dtype=np.int64,
    )
    # fmt: on
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    # orient outward: the icosahedron is convex and centred, so normals point along the centroid
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    inward = np.einsum("ij,ij->i", n, V[F].mean(axis=1)) < 0
    F[inward] = F[inward][:, ::-1]
    return V, F


def icosphere(subdivisions: int = 3, radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Sphere made by repeatedly splitting each face of an icosahedron into four.

    Parameters
    ----------
    subdivisions : int >= 0
        Number of 1-to-4 splits. The mesh has ``20 * 4**s`` faces and ``10 * 4**s + 2`` vertices.
    radius : float > 0
        Every vertex lies on the sphere of this radius centred at the origin.

    Returns
    -------
    V : (10 * 4**s + 2, 3) float64
    F : (20 * 4**s, 3) int64, counter-clockwise seen from outside.

    Notes
    -----
    Each split inserts the edge midpoints and projects them onto the sphere,
    :math:`m = r\\,(a + b) / \\lVert a + b \\rVert`. The 12 vertices of the icosahedron keep valence
    5, all others have valence 6; triangles are nearly equilateral (the ratio of largest to smallest
    edge tends to about 1.18). Closed, genus 0, :math:`\\chi = 2`.

    Examples
    --------
    >>> V, F = icosphere(0, radius=2.0)
    >>> V.shape, F.shape
    ((12, 3), (20, 3))
    >>> float(np.round(np.linalg.norm(V, axis=1).max(), 12))
    2.0
    """
    s = as_positive_int(subdivisions, "subdivisions", minimum=0)
    r = as_number(radius, "radius", positive=True)
    if s > 9:
        raise DDGInputError(f"subdivisions should be at most 9 (20 * 4**9 = 5.2M faces), got {s}")
    V, F = _icosahedron()
    for _ in range(s):
        n = V.shape[0]
        half = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
        half.sort(axis=1)
        E, inv = np.unique(half, axis=0, return_inverse=True)
        inv = inv.ravel()
        m = F.shape[0]
        ab, bc, ca = n + inv[:m], n + inv[m : 2 * m], n + inv[2 * m :]
        mid = V[E[:, 0]] + V[E[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        V = np.concatenate([V, mid])
        a, b, c = F[:, 0], F[:, 1], F[:, 2]
        F = np.concatenate(
            [
                np.stack([a, ab, ca], axis=1),
                np.stack([b, bc, ab], axis=1),
                np.stack([c, ca, bc], axis=1),
                np.stack([ab, bc, ca], axis=1),
            ]
        )
    return np.ascontiguousarray(V * r), np.ascontiguousarray(F, dtype=np.int64)


def uv_sphere(
    n_lat: int = 16, n_lon: int = 32, radius: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Latitude-longitude sphere with each pole a single vertex.

    Parameters
    ----------
    n_lat : int >= 2
        Number of latitude bands from pole to pole (``n_lat - 1`` rings of vertices).
    n_lon : int >= 3
        Number of vertices on each ring.
    radius : float > 0

    Returns
    -------
    V : ((n_lat - 1) * n_lon + 2, 3) float64
        Vertex 0 is the north pole ``(0, 0, r)``, the last vertex the south pole ``(0, 0, -r)``;
        ring ``k = 1 .. n_lat-1`` sits at polar angle :math:`\\theta_k = k\\pi / n_lat`.
    F : (2 * n_lon * (n_lat - 1), 3) int64, counter-clockwise seen from outside.

    Notes
    -----
    :math:`x(\\theta, \\varphi) = r(\\sin\\theta\\cos\\varphi, \\sin\\theta\\sin\\varphi,
    \\cos\\theta)`, with :math:`x_\\theta \\times x_\\varphi` outward. Each pole has a fan of
    ``n_lon`` triangles (no degenerate faces); the bands between rings are split quads. Triangles
    grow thin near the poles, unlike :func:`icosphere`.

    Examples
    --------
    >>> V, F = uv_sphere(2, 4)
    >>> V.shape, F.shape
    ((6, 3), (8, 3))
    """
    n_lat = as_positive_int(n_lat, "n_lat", minimum=2)
    n_lon = as_positive_int(n_lon, "n_lon", minimum=3)
    r = as_number(radius, "radius", positive=True)
    theta = np.pi * np.arange(1, n_lat) / n_lat
    phi = 2.0 * np.pi * np.arange(n_lon) / n_lon
    T, P = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1)
    ring = ring.reshape(-1, 3)
    V = np.concatenate([[[0.0, 0.0, 1.0]], ring, [[0.0, 0.0, -1.0]]]) * r
    south = V.shape[0] - 1
    j = np.arange(n_lon)
    j1 = (j + 1) % n_lon
    north_cap = np.stack([np.zeros(n_lon, dtype=np.int64), 1 + j, 1 + j1], axis=1)
    last = 1 + (n_lat - 2) * n_lon
    south_cap = np.stack([last + j, np.full(n_lon, south), last + j1], axis=1)
    bands = 1 + _grid_faces(n_lat - 1, n_lon, periodic_u=False, periodic_v=True)
    F = np.concatenate([north_cap, bands, south_cap]).astype(np.int64)
    return np.ascontiguousarray(V), np.ascontiguousarray(F)


# --------------------------------------------------------------------------------------------
# surfaces of revolution and parametric patches
# --------------------------------------------------------------------------------------------


def torus(
    R: float = 1.0, r: float = 0.4, n_major: int = 48, n_minor: int = 24, *, return_uv: bool = False
) -> tuple[np.ndarray, np.ndarray] | tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ring torus around the z axis, closed, genus 1.

    Parameters
    ----------
    R : float > r
        Distance from the z axis to the centre of the tube.
    r : float, 0 < r < R
        Radius of the tube.
    n_major : int >= 3
        Samples of the angle ``u`` around the z axis.
    n_minor : int >= 3
        Samples of the angle ``v`` around the tube.
    return_uv : bool, default False
        Also return the angles of every vertex.

    Returns
    -------
    V : (n_major * n_minor, 3) float64
        Vertex ``i * n_minor + j`` sits at :math:`u_i = 2\\pi i / n_{major}`,
        :math:`v_j = 2\\pi j / n_{minor}`, i.e. at
        :math:`((R + r\\cos v)\\cos u, (R + r\\cos v)\\sin u, r\\sin v)`.
    F : (2 * n_major * n_minor, 3) int64, counter-clockwise seen from outside.
    UV : (n_major * n_minor, 2) float64, only with ``return_uv=True``
        ``UV[k] = (u, v)`` of vertex k, both in :math:`[0, 2\\pi)`: the parameters at which
        :func:`ddglib.torus_surface` (Lecture 2's parametric torus) evaluates exact curvatures.
        Not a seamless parametrization of the mesh: the faces of the last column and row wrap
        from :math:`2\\pi - \\Delta` back to 0.

    Notes
    -----
    :math:`x_u \\times x_v = r(R + r\\cos v)(\\cos v\\cos u, \\cos v\\sin u, \\sin v)` is the
    outward normal. Gaussian curvature :math:`K = \\cos v / (r(R + r\\cos v))`, mean curvature
    :math:`H = (R + 2r\\cos v) / (2r(R + r\\cos v))`, area :math:`4\\pi^2 R r`.
    :math:`\\chi = 0`.

    Examples
    --------
    >>> V, F = torus(2.0, 0.5, 8, 4)
    >>> V.shape, F.shape
    ((32, 3), (64, 3))
    >>> V[0].tolist()
    [2.5, 0.0, 0.0]
    >>> V, F, UV = torus(2.0, 0.5, 8, 4, return_uv=True)
    >>> np.round(UV[5] / np.pi, 6)                   # vertex 1 * 4 + 1: u = 2π/8, v = 2π/4
    array([0.25, 0.5 ])
    """
    R = as_number(R, "R", positive=True)
    r = as_number(r, "r", positive=True)
    if r >= R:
        raise DDGInputError(f"torus needs 0 < r < R (a ring torus); got R={R}, r={r}")
    n_major = as_positive_int(n_major, "n_major", minimum=3)
    n_minor = as_positive_int(n_minor, "n_minor", minimum=3)
    return_uv = as_bool(return_uv, "return_uv")
    u = 2.0 * np.pi * np.arange(n_major) / n_major
    v = 2.0 * np.pi * np.arange(n_minor) / n_minor
    U, W = np.meshgrid(u, v, indexing="ij")
    rho = R + r * np.cos(W)
    V = np.stack([rho * np.cos(U), rho * np.sin(U), r * np.sin(W)], axis=-1).reshape(-1, 3)
    F = _grid_faces(n_major, n_minor, periodic_u=True, periodic_v=True)
    if return_uv:
        return np.ascontiguousarray(V), F, np.column_stack([U.ravel(), W.ravel()])
    return np.ascontiguousarray(V), F


def cylinder(
    radius: float = 1.0, height: float = 1.0, n_around: int = 32, n_height: int = 8
) -> tuple[np.ndarray, np.ndarray]:
    """Open cylinder around the z axis (no caps): two boundary loops, :math:`\\chi = 0`.

    Parameters
    ----------
    radius : float > 0
    height : float > 0
        The cylinder spans ``-height/2 <= z <= height/2``.
    n_around : int >= 3
        Vertices on each ring.
    n_height : int >= 1
        Bands along the axis (``n_height + 1`` rings).

    Returns
    -------
    V : ((n_height + 1) * n_around, 3) float64
        Vertex ``i * (n_height + 1) + j`` sits at angle :math:`2\\pi i / n_{around}` and height
        :math:`-h/2 + j h / n_{height}`.
    F : (2 * n_around * n_height, 3) int64, counter-clockwise seen from outside (normal away from
        the axis).

    Notes
    -----
    :math:`x(\\theta, z) = (r\\cos\\theta, r\\sin\\theta, z)`; :math:`K = 0`,
    :math:`H = 1 / (2r)`, area :math:`2\\pi r h`. The bottom ring (``z = -h/2``) and the top ring
    are the two boundary loops.

    Examples
    --------
    >>> V, F = cylinder(1.0, 2.0, n_around=4, n_height=1)
    >>> V.shape, F.shape
    ((8, 3), (8, 3))
    >>> float(V[:, 2].min()), float(V[:, 2].max())
    (-1.0, 1.0)
    """
    r = as_number(radius, "radius", positive=True)
    h = as_number(height, "height", positive=True)
    n_around = as_positive_int(n_around, "n_around", minimum=3)
    n_height = as_positive_int(n_height, "n_height", minimum=1)
    theta = 2.0 * np.pi * np.arange(n_around) / n_around
    z = -h / 2 + h * np.arange(n_height + 1) / n_height
    T, Z = np.meshgrid(theta, z, indexing="ij")
    V = np.stack([r * np.cos(T), r * np.sin(T), Z], axis=-1).reshape(-1, 3)
    F = _grid_faces(n_around, n_height + 1, periodic_u=True, periodic_v=False)
    return np.ascontiguousarray(V), F


def disk(
    n_rings: int = 8, n_around: int | None = None, radius: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Flat disk in the plane z = 0 made of concentric rings, one boundary loop.

    Parameters
    ----------
    n_rings : int >= 1
        Rings of vertices around the centre vertex, at radii :math:`k\\,r / n_{rings}`.
    n_around : int >= 3, optional
        Vertices on the outer ring (the boundary). Ring ``k`` has
        ``max(3, round(k * n_around / n_rings))`` vertices. Default ``6 * n_rings``, which gives
        ``6k`` vertices on ring ``k``: a hexagon-like pattern of nearly equilateral triangles.
    radius : float > 0

    Returns
    -------
    V : (n, 3) float64
        Vertex 0 is the centre; the rings follow, each starting at angle 0 and going
        counter-clockwise; the last ``n_around`` vertices are the boundary.
    F : (m, 3) int64, counter-clockwise seen from +z (normals ``(0, 0, 1)``).

    Notes
    -----
    Neighbouring rings are stitched by merging their angle sequences: each step advances on the
    ring whose next vertex comes first, so all triangles are well shaped when neighbouring rings
    have similar spacing. :math:`\\chi = 1` (a disk), area tends to :math:`\\pi r^2`.

    Examples
    --------
    >>> V, F = disk(1, 6)
    >>> V.shape, F.shape
    ((7, 3), (6, 3))
    """
    n_rings = as_positive_int(n_rings, "n_rings", minimum=1)
    if n_around is None:
        n_around = 6 * n_rings
    n_around = as_positive_int(n_around, "n_around", minimum=3)
    r = as_number(radius, "radius", positive=True)
    k = np.arange(1, n_rings + 1)
    counts = np.maximum(3, np.rint(k * n_around / n_rings).astype(np.int64))
    counts[-1] = n_around
    starts = 1 + np.concatenate([[0], np.cumsum(counts)[:-1]])
    # vertices (a loop over rings, not over vertices)
    ring_id = np.repeat(np.arange(n_rings), counts)
    local = np.arange(counts.sum()) - np.repeat(starts - 1, counts)
    ang = 2.0 * np.pi * local / counts[ring_id]
    rad = r * (ring_id + 1) / n_rings
    V = np.zeros((1 + counts.sum(), 3))
    V[1:, 0] = rad * np.cos(ang)
    V[1:, 1] = rad * np.sin(ang)
    # centre fan
    j = np.arange(counts[0])
    faces = [np.stack([np.zeros_like(j), starts[0] + j, starts[0] + (j + 1) % counts[0]], axis=1)]
    for q in range(n_rings - 1):
        a, b = int(counts[q]), int(counts[q + 1])
        sa, sb = int(starts[q]), int(starts[q + 1])
        # events: the next vertex of the inner ring (k/a) or of the outer ring (k/b), k = 1..count
        t = np.concatenate([np.arange(1, a + 1) / a, np.arange(1, b + 1) / b])
        inner = np.concatenate([np.ones(a, dtype=bool), np.zeros(b, dtype=bool)])
        order = np.lexsort((~inner, t))
        inner = inner[order]
        i_after = np.cumsum(inner)
        o_after = np.cumsum(~inner)
        i_before = i_after - inner
        o_before = o_after - ~inner
        tri_inner = np.stack([sa + i_before % a, sb + o_before % b, sa + i_after % a], axis=1)
        tri_outer = np.stack([sa + i_before % a, sb + o_before % b, sb + o_after % b], axis=1)
        faces.append(np.where(inner[:, None], tri_inner, tri_outer))
    F = np.concatenate(faces).astype(np.int64)
    return np.ascontiguousarray(V), np.ascontiguousarray(F)


def helicoid(
    width: float = 1.0, turns: float = 1.0, pitch: float = 1.0, n_u: int = 16, n_v: int = 64
) -> tuple[np.ndarray, np.ndarray]:
    """Patch of the helicoid, a ruled minimal surface (H = 0), with one boundary loop.

    Parameters
    ----------
    width : float > 0
        The ruling parameter runs over :math:`-w \\le s \\le w`.
    turns : float > 0
        The angle runs over :math:`0 \\le t \\le 2\\pi \\cdot turns`.
    pitch : float > 0
        Rise per radian, ``c`` below (one full turn rises by :math:`2\\pi c`).
    n_u : int >= 1
        Bands across the ruling (``n_u + 1`` samples of ``s``).
    n_v : int >= 1
        Bands along the angle (``n_v + 1`` samples of ``t``).

    Returns
    -------
    V : ((n_u + 1) * (n_v + 1), 3) float64
        Vertex ``i * (n_v + 1) + j`` is :math:`x(s_i, t_j) = (s\\cos t, s\\sin t, c\\,t)`.
    F : (2 * n_u * n_v, 3) int64, counter-clockwise with respect to the normal
        :math:`x_s \\times x_t = (c\\sin t, -c\\cos t, s)`.

    Notes
    -----
    Gaussian curvature :math:`K = -c^2 / (c^2 + s^2)^2`, mean curvature 0; area element
    :math:`\\sqrt{c^2 + s^2}\\,ds\\,dt`. The helicoid is locally isometric to the catenoid. The
    patch is a topological disk (:math:`\\chi = 1`).

    Examples
    --------
    >>> V, F = helicoid(n_u=2, n_v=3)
    >>> V.shape, F.shape
    ((12, 3), (12, 3))
    """
    w = as_number(width, "width", positive=True)
    turns = as_number(turns, "turns", positive=True)
    c = as_number(pitch, "pitch", positive=True)
    n_u = as_positive_int(n_u, "n_u", minimum=1)
    n_v = as_positive_int(n_v, "n_v", minimum=1)
    s = np.linspace(-w, w, n_u + 1)
    t = np.linspace(0.0, 2.0 * np.pi * turns, n_v + 1)
    S, T = np.meshgrid(s, t, indexing="ij")
    V = np.stack([S * np.cos(T), S * np.sin(T), c * T], axis=-1).reshape(-1, 3)
    F = _grid_faces(n_u + 1, n_v + 1, periodic_u=False, periodic_v=False)
    return np.ascontiguousarray(V), F


def catenoid(
    c: float = 1.0, height: float = 2.0, n_around: int = 48, n_height: int = 16
) -> tuple[np.ndarray, np.ndarray]:
    """Catenoid, the minimal surface of revolution (H = 0), open with two boundary loops.

    Parameters
    ----------
    c : float > 0
        Waist radius.
    height : float > 0
        The surface spans ``-height/2 <= z <= height/2``.
    n_around : int >= 3
        Vertices on each ring.
    n_height : int >= 1
        Bands along the axis (``n_height + 1`` rings).

    Returns
    -------
    V : ((n_height + 1) * n_around, 3) float64
        Vertex ``i * (n_height + 1) + j`` is :math:`(c\\cosh(z/c)\\cos\\theta,
        c\\cosh(z/c)\\sin\\theta, z)` at :math:`\\theta_i = 2\\pi i / n_{around}`,
        :math:`z_j = -h/2 + j h / n_{height}`.
    F : (2 * n_around * n_height, 3) int64, counter-clockwise seen from outside (normal away
        from the axis).

    Notes
    -----
    Principal curvatures :math:`\\pm 1 / (c\\cosh^2(z/c))`, so :math:`H = 0` and
    :math:`K = -1 / (c^2\\cosh^4(z/c))`; area
    :math:`\\pi c (h + c\\sinh(h/c))`. :math:`\\chi = 0` (an annulus).

    Examples
    --------
    >>> V, F = catenoid(1.0, 1.0, n_around=4, n_height=2)
    >>> V.shape, F.shape
    ((12, 3), (16, 3))
    """
    c = as_number(c, "c", positive=True)
    h = as_number(height, "height", positive=True)
    n_around = as_positive_int(n_around, "n_around", minimum=3)
    n_height = as_positive_int(n_height, "n_height", minimum=1)
    theta = 2.0 * np.pi * np.arange(n_around) / n_around
    z = -h / 2 + h * np.arange(n_height + 1) / n_height
    T, Z = np.meshgrid(theta, z, indexing="ij")
    rho = c * np.cosh(Z / c)
    V = np.stack([rho * np.cos(T), rho * np.sin(T), Z], axis=-1).reshape(-1, 3)
    F = _grid_faces(n_around, n_height + 1, periodic_u=True, periodic_v=False)
    return np.ascontiguousarray(V), F


# --------------------------------------------------------------------------------------------
# implicit surfaces
# --------------------------------------------------------------------------------------------


def implicit_surface(
    fn: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
    bounds,
    resolution: int = 64,
    level: float = 0.0,
    smooth_iterations: int = 5,
) -> tuple[np.ndarray, np.ndarray]:
    """Triangulate the level set ``fn(x, y, z) = level`` by marching cubes.

    Parameters
    ----------
    fn : callable
        Vectorized function ``fn(X, Y, Z) -> values`` taking three arrays of the same shape. The
        solid is where ``fn < level`` (negative inside, like a signed distance).
    bounds : array_like, shape (2, 3)
        ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]``; the surface should lie strictly inside;
        where the solid reaches the box it is closed off by a flat cap along the box wall.
    resolution : int >= 4
        Grid cells along the longest side of the box; the grid spacing is the same on all axes.
    level : float
        Iso-value.
    smooth_iterations : int >= 0
        Rounds of tangential smoothing, each followed by projection back onto the level set.
        Marching cubes leaves slivers (angles well below 1 degree) where the surface passes
        close to a grid node; five rounds typically lift the smallest angle above 15 degrees.
        0 returns the raw marching-cubes mesh.

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64, oriented so that normals point towards increasing ``fn`` (outward).

    Notes
    -----
    Uses :func:`skimage.measure.marching_cubes` (Lewiner et al.'s topologically consistent
    variant) with degenerate triangles dropped, then removes vertices no face uses and orients
    the faces by the sign of :math:`\\nabla f \\cdot n` (majority over faces, as marching cubes
    orients all faces consistently), and checks the result with
    :func:`ddglib.mesh.require_manifold` (edge- and vertex-manifold, consistently oriented).
    Smoothing moves each vertex by half its uniform-Laplacian
    displacement with the component along :math:`\\nabla f` removed, then takes two Newton steps
    :math:`x \\leftarrow x - (f(x) - \\ell)\\,\\nabla f / \\lVert \\nabla f \\rVert^2` (central
    differences) back onto the level set; the connectivity never changes. Grid values equal to
    ``level`` are nudged up by a tiny amount so that no vertex sits exactly on a grid node (which
    would create zero-area faces). Vertices of the cap where the solid meets the box wall are
    not smoothed.
    The box is padded by one cell of ``+inf``-like values so the surface closes at the box wall.

    References
    ----------
    T. Lewiner, H. Lopes, A. W. Vieira, G. Tavares, "Efficient implementation of marching
    cubes' cases with topological guarantees", Journal of Graphics Tools 8(2), 2003.

    Examples
    --------
    >>> f = lambda x, y, z: np.sqrt(x**2 + y**2 + z**2) - 1.0
    >>> V, F = implicit_surface(f, [[-1.3, -1.3, -1.3], [1.3, 1.3, 1.3]], resolution=16)
    >>> bool(np.allclose(np.linalg.norm(V, axis=1), 1.0, atol=0.02))
    True
    """
    if not callable(fn):
        raise DDGInputError(
            f"fn should be a callable fn(X, Y, Z) -> values, got {type(fn).__name__}"
        )
    b = np.asarray(bounds, dtype=np.float64) if _is_numeric_array(bounds) else None
    if b is None or b.shape != (2, 3) or not np.isfinite(b).all():
        raise DDGInputError(
            "bounds should be [[xmin, ymin, zmin], [xmax, ymax, zmax]] of finite numbers, "
            f"got {bounds!r}"
        )
    if np.any(b[1] <= b[0]):
        raise DDGInputError(
            f"bounds should have max > min on every axis, got min {b[0]} and max {b[1]}"
        )
    res = as_positive_int(resolution, "resolution", minimum=4)
    level = as_number(level, "level")
    n_smooth = as_positive_int(smooth_iterations, "smooth_iterations", minimum=0)
    try:
        from skimage.measure import marching_cubes
    except ImportError as err:  # pragma: no cover - depends on the environment
        raise ImportError("implicit_surface needs scikit-image: pip install scikit-image") from err

    h = float((b[1] - b[0]).max()) / res
    counts = np.maximum(2, np.ceil((b[1] - b[0]) / h).astype(np.int64) + 1)
    axes = [b[0, k] + h * np.arange(counts[k]) for k in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    vals = np.asarray(fn(X, Y, Z), dtype=np.float64)
    if vals.shape != X.shape:
        raise DDGInputError(f"fn returned shape {vals.shape}, expected the grid shape {X.shape}")
    if not np.isfinite(vals).all():
        raise DDGInputError(
            "fn returned NaN or inf on the grid; it should be finite everywhere in bounds"
        )
    span = float(np.abs(vals - level).max())
    if not ((vals < level).any() and (vals > level).any()):
        raise DDGInputError(
            f"fn never crosses level {level} on the grid "
            f"(values from {vals.min():.3g} to {vals.max():.3g}); "
            "widen bounds or raise resolution"
        )
    vals[vals == level] = level + 1e-9 * span
    pad = level + max(span, 1.0)
    vals = np.pad(vals, 1, mode="constant", constant_values=pad)
    V, F, _, _ = marching_cubes(vals, level=level, spacing=(h, h, h), allow_degenerate=False)
    V = V.astype(np.float64) + (b[0] - h)
    F = F.astype(np.int64)
    # remove unreferenced vertices
    used = np.zeros(V.shape[0], dtype=bool)
    used[F.ravel()] = True
    remap = np.cumsum(used) - 1
    V, F = V[used], remap[F]
    if n_smooth:
        # vertices in the padding band (the cap where the solid meets the box wall) stay put
        inside = np.all((V >= b[0] - 1e-9 * h) & (V <= b[1] + 1e-9 * h), axis=1)
        V = _smooth_on_level_set(V, F, fn, level, h, n_smooth, inside)
    # orient by the gradient of fn at face centroids (central differences along the face normal)
    P = V[F]
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), np.finfo(float).tiny)
    c = P.mean(axis=1)
    eps = 0.25 * h
    fp = _eval(fn, c + eps * n)
    fm = _eval(fn, c - eps * n)
    if np.sum(np.sign(fp - fm)) < 0:
        F = F[:, ::-1]
    V, F = np.ascontiguousarray(V), np.ascontiguousarray(F)
    try:
        return require_manifold(V, F)
    except DDGInputError as err:  # pragma: no cover - marching cubes output is manifold
        raise DDGInputError(
            f"marching cubes gave a mesh that is not a clean surface ({err}); "
            "raise resolution or move the level slightly"
        ) from None


def _eval(fn, P: np.ndarray) -> np.ndarray:
    return np.asarray(fn(P[:, 0], P[:, 1], P[:, 2]), dtype=np.float64)


def _level_set_gradient(fn, P: np.ndarray, h: float) -> np.ndarray:
    e = 1e-4 * h
    G = np.empty_like(P)
    for k in range(3):  # three axes
        d = np.zeros(3)
        d[k] = e
        G[:, k] = (_eval(fn, P + d) - _eval(fn, P - d)) / (2 * e)
    return G


def _smooth_on_level_set(V, F, fn, level, h, iterations, free):
    """Tangential uniform-Laplacian smoothing alternated with Newton projection onto fn = level.

    Only the vertices where ``free`` is True move.
    """
    from scipy import sparse

    n = V.shape[0]
    i = np.concatenate([F[:, 0], F[:, 1], F[:, 2], F[:, 1], F[:, 2], F[:, 0]])
    j = np.concatenate([F[:, 1], F[:, 2], F[:, 0], F[:, 0], F[:, 1], F[:, 2]])
    W = sparse.coo_matrix((np.ones(i.size), (i, j)), shape=(n, n)).tocsr()
    W.data[:] = 1.0  # merge the two copies of each interior edge
    deg = np.asarray(W.sum(axis=1)).ravel()
    tiny = np.finfo(float).tiny
    for _ in range(iterations):  # smoothing rounds
        G = _level_set_gradient(fn, V, h)
        N = G / np.maximum(np.linalg.norm(G, axis=1, keepdims=True), tiny)
        D = (W @ V) / deg[:, None] - V
        D -= np.einsum("ij,ij->i", D, N)[:, None] * N
        V = V + 0.5 * D * free[:, None]
        for _ in range(2):  # Newton steps
            G = _level_set_gradient(fn, V, h)
            gg = np.maximum(np.einsum("ij,ij->i", G, G), tiny)
            step = ((_eval(fn, V) - level) / gg)[:, None] * G
            length = np.linalg.norm(step, axis=1, keepdims=True)
            V = V - step * np.minimum(1.0, h / np.maximum(length, tiny)) * free[:, None]
    return V


def _is_numeric_array(x) -> bool:
    try:
        a = np.asarray(x)
    except (ValueError, TypeError):
        return False
    return a.dtype.kind in "iuf"


def _torus_distance(X, Y, Z, cx, R, r):
    return np.sqrt((np.sqrt((X - cx) ** 2 + Y**2) - R) ** 2 + Z**2) - r


def genus_surface(
    genus: int, resolution: int = 12, R: float = 1.0, r: float = 0.4
) -> tuple[np.ndarray, np.ndarray]:
    """Closed surface of the given genus (0 to 4) made by marching cubes of an implicit function.

    Parameters
    ----------
    genus : int, 0 <= genus <= 4
        0 gives a sphere of radius ``R``, 1 a torus (major radius ``R``, tube radius ``r``),
        g >= 2 a chain of g such tori along the x axis, each touching the next, whose tubes
        merge into one surface with g holes.
    resolution : int >= 4
        Grid cells per unit length ``R`` (the spacing is ``R / resolution``). Keep the tube
        radius at least ~4 cells wide: ``resolution * r / R >= 4``.
    R : float > 0
        Major radius (sphere radius for genus 0).
    r : float, 0 < r < R / 2
        Tube radius.

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64, outward (counter-clockwise seen from outside), closed, manifold, one
        component, Euler characteristic :math:`2 - 2g`.

    Notes
    -----
    The implicit function is the signed distance to the sphere, or the minimum of the torus
    distances :math:`\\sqrt{(\\sqrt{(x - c_i)^2 + y^2} - R)^2 + z^2} - r` with centres
    :math:`c_i = 2Ri`, the tori lying in the plane z = 0 and centred on the x axis. The union of g
    solid tori glued in a row along balls is a handlebody of genus g; its boundary is the
    surface. See :func:`implicit_surface` for the triangulation.

    Examples
    --------
    >>> V, F = genus_surface(2, resolution=8)
    >>> E = np.unique(np.sort(F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    >>> V.shape[0] - E.shape[0] + F.shape[0]
    -2
    """
    g = as_positive_int(genus, "genus", minimum=0)
    if g > 4:
        raise DDGInputError(f"genus should be 0, 1, 2, 3 or 4, got {g}")
    res = as_positive_int(resolution, "resolution", minimum=4)
    R = as_number(R, "R", positive=True)
    r = as_number(r, "r", positive=True)
    if g >= 1 and not r < R / 2:
        raise DDGInputError(
            f"genus_surface needs 0 < r < R/2 so the holes stay open; got R={R}, r={r}"
        )
    if g >= 1 and res * r / R < 3:
        raise DDGInputError(
            f"resolution {res} is too coarse for tube radius r={r} (R={R}): "
            "need resolution * r / R >= 3"
        )
    h = R / res
    # offset the box by a fraction of a cell so that grid nodes do not fall on symmetric points
    shift = 0.3183 * h
    if g == 0:
        ext = R + 2 * h
        lo = np.array([-ext, -ext, -ext]) + shift
        hi = np.array([ext, ext, ext]) + shift

        def fn(X, Y, Z):
            return np.sqrt(X**2 + Y**2 + Z**2) - R
    else:
        centres = 2.0 * R * np.arange(g)

        def fn(X, Y, Z):
            d = _torus_distance(X, Y, Z, centres[0], R, r)
            for cx in centres[1:]:  # a handful of tori, not a loop over vertices
                d = np.minimum(d, _torus_distance(X, Y, Z, cx, R, r))
            return d

        lo = np.array([-(R + r) - 2 * h, -(R + r) - 2 * h, -r - 2 * h]) + shift
        hi = np.array([centres[-1] + R + r + 2 * h, R + r + 2 * h, r + 2 * h]) + shift
    n_cells = int(np.ceil(float((hi - lo).max()) / h))
    hi = lo + h * np.ceil((hi - lo) / h)
    return implicit_surface(fn, np.stack([lo, hi]), resolution=n_cells)


# --------------------------------------------------------------------------------------------
# perturbations
# --------------------------------------------------------------------------------------------

PERTURB_DISTRIBUTIONS = ("ball", "normal", "box")


def perturb(
    V,
    amount: float,
    *,
    seed=0,
    distribution: str = "ball",
    fixed=None,
    tangent_to=None,
    along=None,
    project: Callable[[np.ndarray], np.ndarray] | None = None,
) -> np.ndarray:
    """Move vertices by random offsets: turn a regular mesh into an irregular or noisy one.

    Parameters
    ----------
    V : (n, 3) or (n, 2) float64
        Vertex positions (only they change; the faces stay as they are).
    amount : float >= 0
        Size of the offsets, in the units of ``V`` (e.g. ``0.3 * mean_edge_length(V, F)``).
    seed : int, None or numpy.random.Generator, default 0
        Passed to :func:`numpy.random.default_rng`: the same seed gives the same offsets; a
        Generator is used as it is (and advanced).
    distribution : {"ball", "normal", "box"}
        ``"ball"``: uniform in the ball of radius ``amount`` of the allowed directions (a disk in
        the tangent plane with ``tangent_to``, the segment ``[-amount, amount]`` with ``along``),
        so no vertex moves farther than ``amount``. ``"normal"``: a Gaussian with standard
        deviation ``amount`` along each allowed direction. ``"box"``: each coordinate uniform in
        ``[-amount, amount]`` (axis-aligned; not combined with ``tangent_to`` or ``along``).
    fixed : (n,) bool or (k,) int, optional
        Vertices that stay where they are, e.g. ``boundary_vertex_mask(F, len(V))``.
    tangent_to : (n, d) or (d,) float64, optional
        Normals (one per vertex, or one for all): offsets lie in the plane perpendicular to each
        (the tangent plane), so a flat mesh stays flat and a sphere is only slid along itself
        (to first order).
    along : (n, d) or (d,) float64, optional
        Directions: offsets are multiples of each (noise along the normals).
    project : callable, optional
        ``project(X) -> (n, d)`` applied to the moved positions, e.g. back onto a sphere with
        ``lambda X: X / np.linalg.norm(X, axis=1, keepdims=True)``. Fixed vertices keep their
        original positions exactly.

    Returns
    -------
    (n, d) float64
        New positions; ``V`` itself is not modified.

    Notes
    -----
    Offsets are drawn for every vertex, fixed ones included, so a vertex's offset does not depend
    on ``fixed``. ``"ball"`` draws a uniform direction (a normalized Gaussian in the allowed
    k-dimensional subspace) and a radius :math:`\\text{amount}\\cdot U^{1/k}`, which is uniform in
    the k-ball. Small amounts (below about a third of the shortest edge for ``"ball"``) keep
    every triangle of a reasonable mesh from folding over; large ones produce the obtuse and
    skinny triangles on which uniform and cotan operators differ.

    Examples
    --------
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> W = perturb(V, 0.1, fixed=[0], tangent_to=[0, 0, 1])      # slide in the plane z = 0
    >>> bool((W[0] == V[0]).all()), bool((W[:, 2] == 0).all())
    (True, True)
    >>> bool(np.linalg.norm(W - V, axis=1).max() <= 0.1)
    True
    """
    V = as_vertices(V, "V", dim=(2, 3))
    n, d = V.shape
    amount = as_number(amount, "amount", nonnegative=True)
    check_choice(distribution, "distribution", PERTURB_DISTRIBUTIONS)
    if tangent_to is not None and along is not None:
        raise DDGInputError("give tangent_to or along, not both")
    if distribution == "box" and (tangent_to is not None or along is not None):
        raise DDGInputError(
            'distribution="box" is axis-aligned: use "ball" or "normal" with tangent_to or along'
        )
    if project is not None and not callable(project):
        raise DDGInputError(f"project should be a callable X -> X, got {type(project).__name__}")
    mask = None if fixed is None else as_mask(fixed, n, "fixed")
    try:
        rng = np.random.default_rng(seed)
    except (TypeError, ValueError) as err:
        raise DDGInputError(f"seed should be an int, None or a numpy Generator: {err}") from None

    if distribution == "box":
        offset = amount * rng.uniform(-1.0, 1.0, size=(n, d))
    else:
        if along is not None:
            D = as_directions(along, n, d, "along", shared=True)
            g = rng.standard_normal((n, 1))
            k = 1
        else:
            g = rng.standard_normal((n, d))
            k = d
            if tangent_to is not None:
                N = as_directions(tangent_to, n, d, "tangent_to", shared=True)
                g -= np.einsum("ij,ij->i", g, N)[:, None] * N  # a Gaussian in the tangent plane
                k = d - 1
        if distribution == "ball":
            length = np.linalg.norm(g, axis=1, keepdims=True)
            radius = amount * rng.uniform(size=(n, 1)) ** (1.0 / k)
            g = g * np.divide(radius, length, out=np.zeros_like(length), where=length > 0)
        else:
            g = amount * g
        offset = g * D if along is not None else g

    X = V + offset
    if project is not None:
        X = as_vertices(project(X), "project(X)", dim=d)
        if X.shape[0] != n:
            raise DDGInputError(f"project(X) should return shape ({n}, {d}), got {X.shape}")
    if mask is not None:
        X[mask] = V[mask]
    return X
