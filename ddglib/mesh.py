"""Combinatorics of triangle meshes: edges, boundary, Euler characteristic, genus, components.

The functions here look only at ``F`` (and at ``V`` for its vertex count): they are the topology
checks of the kit. A triangle mesh is a *manifold* surface when

1. every edge lies in one face (a boundary edge) or two faces (an interior edge): *edge-manifold*;
2. the faces around every vertex form a single fan, closed (interior vertex) or open (boundary
   vertex): *vertex-manifold*; two cones touching at a vertex, or two sheets sharing it, fail;

and it is *consistently oriented* when each interior edge is traversed once in each direction by
its two faces (half-edge ``a -> b`` in one face, ``b -> a`` in the other).

For a connected, orientable manifold surface with ``b`` boundary loops the Euler characteristic
:math:`\\chi = V - E + F` and the genus ``g`` satisfy :math:`\\chi = 2 - 2g - b`.

>>> F = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]          # a tetrahedron
>>> edges(F).tolist()
[[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from .validation import DDGInputError, as_faces, as_mesh, as_positive_int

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


# --------------------------------------------------------------------------------------------
# internal: the edge structure of F, built once per call
# --------------------------------------------------------------------------------------------


def _as_faces_only(F, name: str = "F") -> np.ndarray:
    """Validate a face array on its own (no V): the vertex count is taken as ``F.max() + 1``.

    Only for functions that are purely combinatorial (edges, boundary, components).
    """
    n = 1
    try:
        a = np.asarray(F)
        if a.size and (a.dtype.kind in "iu" or (a.dtype.kind == "f" and np.isfinite(a).all())):
            n = int(a.max()) + 1
    except (TypeError, ValueError, OverflowError):
        pass  # as_faces below names the problem
    return as_faces(F, max(n, 1), name)


@dataclass
class _Topology:
    """Half-edges of F and the undirected edges they belong to.

    Half-edge ``h = i * m + f`` (``i`` in 0, 1, 2) goes from ``F[f, i]`` to ``F[f, (i + 1) % 3]``.
    """

    F: np.ndarray
    he: np.ndarray  # (3m, 2) directed half-edges
    he_face: np.ndarray  # (3m,) face of each half-edge
    he_edge: np.ndarray  # (3m,) index into E of each half-edge
    E: np.ndarray  # (k, 2) sorted unique undirected edges, E[:, 0] < E[:, 1]
    count: np.ndarray  # (k,) number of half-edges (faces) on each edge


def _edge_keys(F: np.ndarray, n: int) -> np.ndarray:
    """(3m,) int64 key ``min * n + max`` of the undirected edge of each half-edge ``i * m + f``.

    Half-edge ``i * m + f`` runs from ``F[f, i]`` to ``F[f, (i + 1) % 3]``; ``n`` exceeds every
    vertex index, so equal keys mean the same undirected edge.
    """
    m = F.shape[0]
    keys = np.empty((3, m), dtype=np.int64)
    for i in range(3):  # the three half-edges of every face
        a, b = F[:, i], F[:, (i + 1) % 3]
        np.minimum(a, b, out=keys[i])
        keys[i] *= n
        keys[i] += np.maximum(a, b)
    return keys.ravel()


def _topology(F: np.ndarray) -> _Topology:
    m = F.shape[0]
    he = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    n = int(F.max()) + 1
    key, he_edge, count = np.unique(_edge_keys(F, n), return_inverse=True, return_counts=True)
    E = np.column_stack([key // n, key % n]).astype(np.int64)
    he_face = np.tile(np.arange(m, dtype=np.int64), 3)
    return _Topology(F, he, he_face, he_edge.ravel().astype(np.int64), E, count)


def _faces_on_edge(t: _Topology, e: int) -> np.ndarray:
    return np.sort(t.he_face[t.he_edge == e])


def _check_edge_manifold(t: _Topology) -> None:
    bad = np.flatnonzero(t.count > 2)
    if bad.size:
        e = int(bad[0])
        faces = _faces_on_edge(t, e)
        raise DDGInputError(
            f"F is not edge-manifold: {bad.size} edge(s) lie in more than 2 faces; first is edge "
            f"({t.E[e, 0]}, {t.E[e, 1]}), shared by {faces.size} faces {faces.tolist()}"
        )


def _vertex_fans(t: _Topology, n_vertices: int) -> np.ndarray:
    """Number of fans (edge-connected groups of faces) around each vertex; 0 where unused.

    Corners ``c = i * m + f`` (vertex ``F[f, i]``) are joined when their faces share an edge
    through that vertex. Assumes the mesh is edge-manifold.
    """
    F = t.F
    m = F.shape[0]
    # half-edge h = i*m + f runs from corner i to corner (i+1)%3 of face f
    corner_from = np.arange(3 * m)
    corner_to = ((np.arange(3 * m) // m + 1) % 3) * m + np.arange(3 * m) % m
    # the two half-edges of each interior edge: sort half-edges by edge id
    order = np.argsort(t.he_edge, kind="stable")
    start = np.concatenate([[0], np.cumsum(t.count)[:-1]])
    interior = np.flatnonzero(t.count == 2)
    h1 = order[start[interior]]
    h2 = order[start[interior] + 1]
    # corner at vertex he[h, 0] of h is corner_from[h]; at he[h, 1] it is corner_to[h]
    same_dir = t.he[h1, 0] == t.he[h2, 0]
    # link corners at the same vertex: first endpoint of h1 with whichever end of h2 matches
    a1 = corner_from[h1]
    a2 = np.where(same_dir, corner_from[h2], corner_to[h2])
    b1 = corner_to[h1]
    b2 = np.where(same_dir, corner_to[h2], corner_from[h2])
    rows = np.concatenate([a1, b1])
    cols = np.concatenate([a2, b2])
    G = sparse.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(3 * m, 3 * m)).tocsr()
    _, label = csgraph.connected_components(G, directed=False)
    corner_vertex = F.T.ravel()  # corner c = i*m + f has vertex F[f, i]
    pairs = np.unique(corner_vertex * (3 * m) + label)
    return np.bincount(pairs // (3 * m), minlength=n_vertices)


def _check_vertex_manifold(t: _Topology, n_vertices: int) -> None:
    fans = _vertex_fans(t, n_vertices)
    bad = np.flatnonzero(fans > 1)
    if bad.size:
        v = int(bad[0])
        raise DDGInputError(
            f"F is not vertex-manifold: {bad.size} vertex(es) where the faces around the vertex "
            "form more than one fan (e.g. two cones or two sheets touching there); first is "
            f"vertex {v}, with {int(fans[v])} separate fans"
        )


def _inconsistent_edges(t: _Topology) -> np.ndarray:
    """Edge ids of edges traversed in the same direction by two of their faces."""
    n = int(t.F.max()) + 1
    directed = t.he[:, 0] * n + t.he[:, 1]
    _, inv, cnt = np.unique(directed, return_inverse=True, return_counts=True)
    rep = cnt[inv.ravel()] > 1
    return np.unique(t.he_edge[rep])


def _check_orientation(t: _Topology) -> None:
    bad = _inconsistent_edges(t)
    if bad.size:
        e = int(bad[0])
        faces = _faces_on_edge(t, e)
        h = np.flatnonzero(t.he_edge == e)[0]
        raise DDGInputError(
            f"F is not consistently oriented: {bad.size} interior edge(s) are traversed in the "
            f"same direction by both their faces; first is edge {t.he[h, 0]} -> {t.he[h, 1]} "
            f"in faces {faces.tolist()} (flip one of them: F[i] = F[i, ::-1])"
        )


def _orientable(t: _Topology) -> bool:
    """Whether the faces can be flipped to a consistent orientation (assumes edge-manifold).

    Orientation double cover: node ``f`` is face f as given, node ``f + m`` is f flipped. Two faces
    on an interior edge join (f, g) and (f+m, g+m) when they agree, (f, g+m) and (f+m, g) when
    they do not. The surface is orientable iff no face lands in the same component as its flip.
    """
    m = t.F.shape[0]
    order = np.argsort(t.he_edge, kind="stable")
    start = np.concatenate([[0], np.cumsum(t.count)[:-1]])
    interior = np.flatnonzero(t.count == 2)
    h1 = order[start[interior]]
    h2 = order[start[interior] + 1]
    f, g = t.he_face[h1], t.he_face[h2]
    agree = t.he[h1, 0] == t.he[h2, 1]
    shift = np.where(agree, 0, m)
    rows = np.concatenate([f, f + m])
    cols = np.concatenate([g + shift, (g + m - shift)])
    G = sparse.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(2 * m, 2 * m)).tocsr()
    _, label = csgraph.connected_components(G, directed=False)
    return bool(np.all(label[:m] != label[m:]))


def _face_components(t: _Topology) -> tuple[int, np.ndarray]:
    """Number of edge-connected face components and a label per face (in scipy's order)."""
    m = t.F.shape[0]
    k = t.E.shape[0]
    G = sparse.coo_matrix(
        (np.ones(3 * m), (t.he_face, m + t.he_edge)), shape=(m + k, m + k)
    ).tocsr()
    n_comp, label = csgraph.connected_components(G, directed=False)
    return n_comp, label[:m]


def _component_labels(t: _Topology) -> np.ndarray:
    _, label = _face_components(t)
    # renumber by first appearance so that face 0 is in component 0
    _, first = np.unique(label, return_index=True)
    rank = np.empty(first.size, dtype=np.int64)
    rank[np.argsort(np.argsort(first))] = np.arange(first.size)
    uniq = np.unique(label)
    return rank[np.searchsorted(uniq, label)].astype(np.int64)


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------


def validate_mesh(V, F, *, manifold: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Check a triangle mesh and return it as ``(V float64, F int64)``.

    Parameters
    ----------
    V : array_like, (n, 3)
        Vertex positions, finite.
    F : array_like, (m, 3)
        Triangles, 0-based indices into ``V``, no face repeating a vertex.
    manifold : bool, default False
        Also require an edge-manifold, vertex-manifold, consistently oriented surface.

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64

    Raises
    ------
    DDGInputError
        Naming the problem and the first offending edge, vertex or face: a bad shape or dtype,
        NaN, an out-of-range index, a face repeating a vertex; with ``manifold=True`` also an edge
        in more than two faces, a vertex whose faces form several fans, or an interior edge
        traversed in the same direction by its two faces.

    Notes
    -----
    Unreferenced vertices (rows of ``V`` no face uses) are allowed; they do not count in
    :func:`euler_characteristic` and are not checked for manifoldness. Zero-area faces with three
    distinct vertices are allowed here; functions that divide by areas check for them.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]
    >>> V, F = validate_mesh(V, F, manifold=True)
    >>> V.dtype, F.dtype
    (dtype('float64'), dtype('int64'))
    >>> validate_mesh(V, [[0, 1, 2], [0, 1, 3]], manifold=True)
    Traceback (most recent call last):
    ...
    ddglib.validation.DDGInputError: F is not consistently oriented: 1 interior edge(s) are
    traversed in the same direction by both their faces; first is edge 0 -> 1 in faces [0, 1]
    (flip one of them: F[i] = F[i, ::-1])
    """
    V, F = as_mesh(V, F)
    if manifold:
        t = _topology(F)
        _check_edge_manifold(t)
        _check_vertex_manifold(t, V.shape[0])
        _check_orientation(t)
    return V, F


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
    F = _as_faces_only(F)
    return _topology(F).E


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
    F = _as_faces_only(F)
    t = _topology(F)
    on_bdry = t.count[t.he_edge] == 1
    h = np.flatnonzero(on_bdry)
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
    return _boundary_vertex_mask(as_faces(F, n, "F"), n)


def _every_edge_paired(F: np.ndarray, n: int) -> bool:
    """Whether (almost surely) every undirected edge of ``F`` is listed an even number of times.

    XOR of a 64-bit mixing hash (splitmix64's finalizer, a bijection) of the edge keys: pairs
    cancel, so the XOR is 0 on a closed mesh; an edge in one face (or three) leaves its hash
    in, and the rest cancel it only by a 2^-64 coincidence. One pass, in chunks of faces so the
    temporaries stay small, instead of a sort of 3m keys.
    """
    total = 0
    for start in range(0, F.shape[0], 1 << 16):
        h = _edge_keys(F[start : start + (1 << 16)], n).astype(np.uint64)
        with np.errstate(over="ignore"):
            h ^= h >> np.uint64(30)
            h *= np.uint64(0xBF58476D1CE4E5B9)
            h ^= h >> np.uint64(27)
            h *= np.uint64(0x94D049BB133111EB)
            h ^= h >> np.uint64(31)
        total ^= int(np.bitwise_xor.reduce(h))
    return total == 0


def _boundary_vertex_mask(F: np.ndarray, n: int) -> np.ndarray:
    """:func:`boundary_vertex_mask` of validated faces."""
    if _every_edge_paired(F, n):  # a closed mesh, the common case: no sort needed
        return np.zeros(n, dtype=bool)
    keys = _edge_keys(F, n)
    keys.sort()
    starts = np.empty(keys.size + 1, dtype=bool)  # where a run of equal keys starts (and ends)
    starts[0] = starts[-1] = True
    np.not_equal(keys[1:], keys[:-1], out=starts[1:-1])
    single = keys[starts[:-1] & starts[1:]]  # runs of length 1: edges in exactly one face
    mask = np.zeros(n, dtype=bool)
    mask[single // n] = True
    mask[single % n] = True
    return mask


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
    return _boundary_loops(_topology(_as_faces_only(F)))


def _boundary_loops(t: _Topology) -> list[np.ndarray]:
    F = t.F
    bmask = t.count == 1
    if not bmask.any():
        return []
    B = t.E[bmask]
    n = int(F.max()) + 1
    A = sparse.coo_matrix((np.ones(2 * len(B)), (B.ravel(), B[:, ::-1].ravel())), shape=(n, n))
    A = A.tocsr()
    A.sum_duplicates()
    deg = np.diff(A.indptr)
    _, comp = csgraph.connected_components(A, directed=False)
    bverts = np.flatnonzero(deg > 0)
    bcomp = comp[bverts]
    # directed boundary half-edges as their faces list them, to choose each loop's direction
    h = np.flatnonzero(t.count[t.he_edge] == 1)
    dkey = t.he[h, 0] * n + t.he[h, 1]
    loops = []
    order = np.argsort(bcomp, kind="stable")
    splits = np.flatnonzero(np.diff(bcomp[order])) + 1
    for verts in np.split(bverts[order], splits):  # one iteration per boundary loop
        if np.all(deg[verts] == 2):
            loop = _walk_cycle(A, int(verts.min()), verts.size)
        else:
            loop = _euler_walk(A, verts, deg)
        loop = np.asarray(loop, dtype=np.int64)
        nxt = np.roll(loop, -1)
        closed = deg[loop[0]] % 2 == 0
        fwd_keys = (loop[:-1] * n + loop[1:]) if not closed else (loop * n + nxt)
        bwd_keys = (loop[1:] * n + loop[:-1]) if not closed else (nxt * n + loop)
        if np.isin(bwd_keys, dkey).sum() > np.isin(fwd_keys, dkey).sum():
            loop = loop[::-1]
        if closed:
            loop = np.roll(loop, -int(np.argmin(loop)))
        loops.append(loop)
    loops.sort(key=lambda a: (-a.size, int(a[0])))
    return loops


def _walk_cycle(A: sparse.csr_matrix, start: int, length: int) -> list[int]:
    """Walk a cycle in which every vertex has exactly two neighbours (a successor-array walk)."""
    indptr, indices = A.indptr, A.indices
    loop = [start]
    prev, cur = start, int(indices[indptr[start]])
    while cur != start and len(loop) < length:  # steps along the loop
        loop.append(cur)
        a, b = indices[indptr[cur]], indices[indptr[cur] + 1]
        prev, cur = cur, int(b if a == prev else a)
    return loop


def _euler_walk(A: sparse.csr_matrix, verts: np.ndarray, deg: np.ndarray) -> list[int]:
    """Hierholzer's walk through every edge of one boundary component (non-manifold boundary)."""
    odd = verts[deg[verts] % 2 == 1]
    if odd.size > 2:
        raise DDGInputError(
            f"boundary edges around vertex {int(odd[0])} do not form a loop: {odd.size} "
            "vertices of this boundary component have an odd number of boundary edges (the "
            "mesh is not manifold; see validate_mesh(V, F, manifold=True))"
        )
    start = int(odd.min()) if odd.size else int(verts.min())
    indptr, indices = A.indptr, A.indices
    adj = {int(v): list(indices[indptr[v] : indptr[v + 1]].tolist()) for v in verts}
    stack, path = [start], []
    while stack:  # edges of this boundary component
        v = stack[-1]
        if adj[v]:
            w = adj[v].pop()
            adj[w].remove(v)
            stack.append(w)
        else:
            path.append(stack.pop())
    path = path[::-1]
    if odd.size == 0:
        path = path[:-1]  # a circuit: do not repeat the first vertex
    return path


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
    return _euler(_topology(F))


def _euler(t: _Topology) -> int:
    n_used = int(np.count_nonzero(np.bincount(t.F.ravel())))
    return n_used - int(t.E.shape[0]) + int(t.F.shape[0])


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
    t = _topology(F)
    _check_edge_manifold(t)
    _check_vertex_manifold(t, V.shape[0])
    return _genus(t)


def _genus(t: _Topology) -> int:
    """Genus of an edge- and vertex-manifold mesh (raises: several components, non-orientable)."""
    labels = _component_labels(t)
    n_comp = int(labels.max()) + 1
    if n_comp > 1:
        raise DDGInputError(
            f"F has {n_comp} connected components; genus is defined for one connected surface: "
            "compute it per component, labels = connected_components(F); "
            "genus(V, F[labels == c]) for each c"
        )
    if not _orientable(t):
        raise DDGInputError(
            "F is not orientable (no choice of face orientations agrees across every edge, like "
            "a Möbius strip); genus(V, F) = (2 - chi - b) / 2 holds for orientable surfaces only"
        )
    chi = _euler(t)
    b = len(_boundary_loops(t))
    twice = 2 - chi - b
    return twice // 2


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
    F = _as_faces_only(F)
    return _component_labels(_topology(F))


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


def require_manifold(V, F) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(V, F)`` if the mesh is a consistently oriented manifold, else raise.

    Same as ``validate_mesh(V, F, manifold=True)``; use it at the top of functions that walk the
    surface (boundary loops, parametrization, curvature flows).

    Raises
    ------
    DDGInputError
        Naming the first non-manifold edge or vertex, or the first inconsistently oriented edge.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 2, 0]]
    >>> require_manifold(V, [[0, 1, 2], [1, 3, 2], [3, 4, 1], [1, 4, 3]])
    Traceback (most recent call last):
    ...
    ddglib.validation.DDGInputError: F is not edge-manifold: 1 edge(s) lie in more than 2 faces;
    first is edge (1, 3), shared by 3 faces [1, 2, 3]
    """
    return validate_mesh(V, F, manifold=True)


def require_disk(V, F) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(V, F)`` if the mesh is a topological disk, else raise saying why not.

    A disk is a connected, consistently oriented manifold mesh with exactly one boundary loop
    and genus 0 (:math:`\\chi = 1`), the input that Tutte, harmonic and LSCM parametrizations
    need.

    Raises
    ------
    DDGInputError
        "not manifold" (the first bad edge / vertex), "several components", "no boundary" (a
        closed surface: cut it open first), "several boundary loops" (an annulus or a surface
        with holes: fill or cut them), or "genus > 0" (a handle: cut it).

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]
    >>> V2, F2 = require_disk(V, [[0, 1, 2], [1, 3, 2]])
    >>> F2.shape
    (2, 3)
    >>> require_disk(V + [[0, 0, 1]], [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    Traceback (most recent call last):
    ...
    ddglib.validation.DDGInputError: the mesh is not a disk: it has no boundary (a closed
    surface of genus 0); cut it open first
    """
    V, F, _ = _disk_and_boundary(V, F)
    return V, F


def _disk_and_boundary(V, F) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`require_disk`'s checks, each done once; also returns the boundary loop.

    Once the mesh is known to be a connected, consistently oriented manifold, its genus follows
    from χ and the number of boundary loops alone (no second pass through :func:`_genus`).
    """
    V, F = as_mesh(V, F)
    t = _topology(F)
    _check_edge_manifold(t)
    _check_vertex_manifold(t, V.shape[0])
    _check_orientation(t)
    n_comp, _ = _face_components(t)
    if n_comp > 1:
        raise DDGInputError(
            f"the mesh is not a disk: it has {n_comp} connected components "
            "(see connected_components(F)); keep one of them"
        )
    loops = _boundary_loops(t)
    g = (2 - _euler(t) - len(loops)) // 2
    if not loops:
        raise DDGInputError(
            f"the mesh is not a disk: it has no boundary (a closed surface of genus {g}); "
            "cut it open first"
        )
    if len(loops) > 1:
        raise DDGInputError(
            f"the mesh is not a disk: it has several boundary loops ({len(loops)}, of "
            f"{', '.join(str(loop.size) for loop in loops[:5])}{', ...' if len(loops) > 5 else ''} "
            "vertices); fill the holes or cut between them"
        )
    if g > 0:
        raise DDGInputError(
            f"the mesh is not a disk: it has one boundary loop but genus {g} > 0 (a handle); "
            "cut the handles open first"
        )
    return V, F, loops[0]
