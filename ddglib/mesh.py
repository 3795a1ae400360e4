"""Combinatorics of triangle meshes: edges, boundary, Euler characteristic, genus, components.

The functions here look only at ``F`` (and at ``V`` for its vertex count). A triangle mesh is a
*manifold* surface when

1. every edge lies in one face (a boundary edge) or two faces (an interior edge): *edge-manifold*;
2. the faces around every vertex form a single fan, closed (interior vertex) or open (boundary
   vertex): *vertex-manifold*; two cones touching at a vertex, or two sheets sharing it, fail;

and it is *consistently oriented* when each interior edge is traversed once in each direction by
its two faces (half-edge ``a -> b`` in one face, ``b -> a`` in the other).
:func:`require_manifold` and :func:`require_disk` (from :mod:`ddglib.validation`, listed here
too) check these properties; the half-edge structure behind them all is ``ddglib._halfedges``.

For a connected, orientable manifold surface with ``b`` boundary loops the Euler characteristic
:math:`\\chi = V - E + F` and the genus ``g`` satisfy :math:`\\chi = 2 - 2g - b`.

>>> F = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]          # a tetrahedron
>>> edges(F).tolist()
[[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
"""

from __future__ import annotations

import numpy as np

from . import _halfedges as he
from .validation import (
    DDGInputError,
    as_faces,
    as_faces_only,
    as_mesh,
    as_positive_int,
    check_manifold,
    require_disk,
    require_manifold,
    validate_mesh,
)

__all__ = [
    "validate_mesh",
    "edges",
    "boundary_edges",
    "boundary_vertex_mask",
    "boundary_loops",
    "euler_characteristic",
    "genus",
    "connected_components",
    "remove_unreferenced",
    "require_manifold",
    "require_disk",
]


def edges(F) -> np.ndarray:
    """Unique undirected edges of a triangle mesh.

    Parameters
    ----------
    F : array_like, (m, 3) int
        Triangles.

    Returns
    -------
    E : (k, 2) int64
        Each edge once, ``E[:, 0] < E[:, 1]``, rows sorted lexicographically.

    Notes
    -----
    On a closed mesh :math:`2E = 3F` (each edge has two faces, each face three edges).

    Examples
    --------
    >>> edges([[0, 1, 2], [2, 1, 3]]).tolist()
    [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]
    """
    return he.half_edges(as_faces_only(F)).E


def boundary_edges(F) -> np.ndarray:
    """Edges that lie in exactly one face, directed as in that face.

    Parameters
    ----------
    F : array_like, (m, 3) int
        Triangles.

    Returns
    -------
    B : (b, 2) int64
        Boundary edge ``a -> b`` as its face lists it, so on a consistently oriented mesh the
        surface lies to the left walking along ``B[i, 0] -> B[i, 1]`` seen from the outside
        (counter-clockwise around a flat disk with normal +z). Rows sorted by ``(min, max)``.
        Empty ``(0, 2)`` for a closed mesh.

    Notes
    -----
    Edges shared by three or more faces are not boundary edges (they are non-manifold edges,
    see :func:`validate_mesh`).

    Examples
    --------
    >>> boundary_edges([[0, 1, 2], [2, 1, 3]]).tolist()
    [[0, 1], [2, 0], [1, 3], [3, 2]]
    """
    t = he.half_edges(as_faces_only(F))
    h = np.flatnonzero(t.count[t.he_edge] == 1)  # half-edges whose edge lies in one face
    h = h[np.argsort(t.he_edge[h], kind="stable")]
    return np.ascontiguousarray(t.he[h], dtype=np.int64).reshape(-1, 2)


def boundary_vertex_mask(F, n) -> np.ndarray:
    """Boolean mask of the vertices that lie on a boundary edge.

    Parameters
    ----------
    F : array_like, (m, 3) int
        Triangles with indices in ``0..n-1``.
    n : int
        Number of vertices (``V.shape[0]``).

    Returns
    -------
    mask : (n,) bool
        True at vertices of some edge that lies in exactly one face.

    Notes
    -----
    One sort of the 3m undirected edge keys ``min * n + max``: a key that occurs once is a
    boundary edge. A closed mesh skips the sort: the XOR of a hash of every key is 0 when each
    edge is listed an even number of times. Edges in three or more faces are not boundary
    edges (see :func:`boundary_edges`). All False on a closed mesh.

    Examples
    --------
    >>> boundary_vertex_mask([[0, 1, 2], [2, 1, 3]], 5).tolist()
    [True, True, True, True, False]
    """
    n = as_positive_int(n, "n")
    return he.boundary_vertex_mask(as_faces(F, n, "F"), n)


def boundary_loops(F) -> list[np.ndarray]:
    """Ordered boundary loops of a triangle mesh.

    Parameters
    ----------
    F : array_like, (m, 3) int
        Triangles. Need not be consistently oriented.

    Returns
    -------
    loops : list of (k_i,) int64 arrays
        One array per connected component of the graph of boundary edges (edges in exactly one
        face), listing its vertices in walking order, the first vertex not repeated at the end.
        Each loop starts at its smallest vertex index and runs in the direction most of its
        edges have in their faces (the surface on the left, counter-clockwise around a flat disk
        with normal +z). Loops are sorted longest first, ties by first vertex. Empty list for a
        closed mesh.

    Raises
    ------
    DDGInputError
        If a component of the boundary graph cannot be walked as one closed or open path (more
        than two of its vertices have an odd number of boundary edges; only non-manifold meshes).

    Notes
    -----
    Loops are built from the *undirected* boundary edges, so a few flipped faces do not break
    them. On a manifold mesh every boundary vertex has two boundary edges and each loop is a
    simple cycle. Where a boundary touches itself at a vertex (a pinched, non-manifold vertex
    with four boundary edges) the loop is an Euler circuit that passes the vertex twice; where a
    non-manifold boundary has two odd-degree vertices the "loop" is the open Euler path between
    them.

    Examples
    --------
    >>> [loop.tolist() for loop in boundary_loops([[0, 1, 2], [0, 2, 3]])]
    [[0, 1, 2, 3]]
    >>> boundary_loops([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    []
    """
    t = he.half_edges(as_faces_only(F))
    bad = he.unwalkable_boundary(t)
    if bad is not None:
        raise DDGInputError(
            f"boundary edges around vertex {bad[0]} do not form a loop: {bad[1]} vertices of "
            "this boundary component have an odd number of boundary edges (the mesh is not "
            "manifold; see validate_mesh(V, F, manifold=True))"
        )
    return he.boundary_loops(t)


def euler_characteristic(V, F) -> int:
    """Euler characteristic :math:`\\chi = V - E + F` of a triangle mesh.

    Parameters
    ----------
    V : array_like, (n, 3)
        Vertex positions (only their number matters).
    F : array_like, (m, 3) int
        Triangles.

    Returns
    -------
    chi : int
        ``V_used - E + F`` where ``V_used`` counts the vertices some face uses (unreferenced
        rows of ``V`` are ignored), ``E`` the undirected edges, ``F`` the faces.

    Notes
    -----
    For a closed orientable surface of genus g, :math:`\\chi = 2 - 2g`; each boundary loop
    lowers it by one and each further connected component adds its own. The angle defects
    of any triangulation sum to :math:`2\\pi\\chi` (discrete Gauss-Bonnet).

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> euler_characteristic(V, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    2
    >>> euler_characteristic(V, [[0, 1, 2]])        # one triangle, vertex 3 unused
    1
    """
    V, F = as_mesh(V, F)
    return he.euler_characteristic(he.half_edges(F))


def genus(V, F) -> int:
    """Genus of a connected, orientable, manifold triangle mesh (with or without boundary).

    Parameters
    ----------
    V : array_like, (n, 3)
    F : array_like, (m, 3) int
        Must be edge- and vertex-manifold, orientable (individually flipped faces are fine:
        orientability, not the given orientation, matters) and connected.

    Returns
    -------
    g : int
        :math:`g = (2 - \\chi - b) / 2` with :math:`\\chi` from :func:`euler_characteristic` and
        ``b`` the number of boundary loops.

    Raises
    ------
    DDGInputError
        If the mesh is not manifold, not orientable (a Möbius strip), or has several connected
        components: genus is a per-component number, so compute it per component with
        :func:`connected_components`, e.g.
        ``[genus(V, F[labels == c]) for c in range(labels.max() + 1)]``.

    Notes
    -----
    Classification of surfaces: a compact connected orientable surface is a sphere with g
    handles and b disks removed, and :math:`\\chi = 2 - 2g - b`. A sphere and a disk have genus
    0, a torus and an annulus genus 1 and 0, respectively.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> genus(V, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    0
    """
    V, F = as_mesh(V, F)
    t = he.half_edges(F)
    check_manifold(t, V.shape[0], oriented=False)
    n_comp = int(he.component_labels(t).max()) + 1
    if n_comp > 1:
        raise DDGInputError(
            f"F has {n_comp} connected components; genus is defined for one connected surface: "
            "compute it per component, labels = connected_components(F); "
            "genus(V, F[labels == c]) for each c"
        )
    if not he.orientable(t):
        raise DDGInputError(
            "F is not orientable (no choice of face orientations agrees across every edge, like "
            "a Möbius strip); genus(V, F) = (2 - chi - b) / 2 holds for orientable surfaces only"
        )
    chi, b = he.euler_characteristic(t), len(he.boundary_loops(t))
    return (2 - chi - b) // 2


def connected_components(F) -> np.ndarray:
    """Label each face with its connected component (faces joined across shared edges).

    Parameters
    ----------
    F : array_like, (m, 3) int
        Triangles.

    Returns
    -------
    labels : (m,) int64
        Component of each face, numbered ``0 .. c-1`` in order of first appearance (face 0 is
        in component 0). ``labels.max() + 1`` is the number of components.

    Notes
    -----
    Two faces are in the same component when a chain of faces, each sharing an *edge* with the
    next, joins them (like ``igl.facet_components``). Faces that share only a vertex are
    separate components; such a vertex is not vertex-manifold. Computed with
    :func:`scipy.sparse.csgraph.connected_components` on the bipartite face-edge graph.

    Examples
    --------
    >>> connected_components([[0, 1, 2], [2, 1, 3], [4, 5, 6]]).tolist()
    [0, 0, 1]
    """
    return he.component_labels(he.half_edges(as_faces_only(F)))


def remove_unreferenced(V, F) -> tuple[np.ndarray, np.ndarray]:
    """Drop the vertices no face uses and renumber the faces.

    Parameters
    ----------
    V : array_like, (n, 3)
    F : array_like, (m, 3) int

    Returns
    -------
    V : (n_used, 3) float64
        The used vertices, in their original order.
    F : (m, 3) int64
        The same faces with the new indices.

    Examples
    --------
    >>> V = [[9, 9, 9], [0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> V2, F2 = remove_unreferenced(V, [[1, 2, 3]])
    >>> V2.shape, F2.tolist()
    ((3, 3), [[0, 1, 2]])
    """
    V, F = as_mesh(V, F)
    used = np.zeros(V.shape[0], dtype=bool)
    used[F.ravel()] = True
    remap = np.cumsum(used) - 1
    return np.ascontiguousarray(V[used]), np.ascontiguousarray(remap[F], dtype=np.int64)
