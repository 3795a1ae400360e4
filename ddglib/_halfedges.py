"""The half-edge structure of a face array: what :mod:`ddglib.mesh` and the mesh requirements of
:mod:`ddglib.validation` are built on.

Internal. Every function takes faces that are already validated (int64, shape (m, 3)) and
returns facts about them; none raises: the public functions turn the facts into answers or
into :class:`~ddglib.validation.DDGInputError` messages.

Half-edge ``h = i * m + f`` (``i`` in 0, 1, 2) runs from ``F[f, i]`` to ``F[f, (i + 1) % 3]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph


@dataclass
class HalfEdges:
    """Half-edges of F and the undirected edges they belong to."""

    F: np.ndarray
    he: np.ndarray  # (3m, 2) directed half-edges
    he_face: np.ndarray  # (3m,) face of each half-edge
    he_edge: np.ndarray  # (3m,) index into E of each half-edge
    E: np.ndarray  # (k, 2) sorted unique undirected edges, E[:, 0] < E[:, 1]
    count: np.ndarray  # (k,) number of half-edges (faces) on each edge


def edge_keys(F: np.ndarray, n: int) -> np.ndarray:
    """(3m,) int64 key ``min * n + max`` of the undirected edge of each half-edge ``i * m + f``.

    ``n`` exceeds every vertex index, so equal keys mean the same undirected edge.
    """
    m = F.shape[0]
    keys = np.empty((3, m), dtype=np.int64)
    for i in range(3):  # the three half-edges of every face
        a, b = F[:, i], F[:, (i + 1) % 3]
        np.minimum(a, b, out=keys[i])
        keys[i] *= n
        keys[i] += np.maximum(a, b)
    return keys.ravel()


def half_edges(F: np.ndarray) -> HalfEdges:
    """The :class:`HalfEdges` of validated faces (one sort of the 3m edge keys)."""
    m = F.shape[0]
    he = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    n = int(F.max()) + 1
    key, he_edge, count = np.unique(edge_keys(F, n), return_inverse=True, return_counts=True)
    E = np.column_stack([key // n, key % n]).astype(np.int64)
    he_face = np.tile(np.arange(m, dtype=np.int64), 3)
    return HalfEdges(F, he, he_face, he_edge.ravel().astype(np.int64), E, count)


def faces_on_edge(t: HalfEdges, e: int) -> np.ndarray:
    """The faces around edge ``e``, sorted."""
    return np.sort(t.he_face[t.he_edge == e])


def _interior_pairs(t: HalfEdges) -> tuple[np.ndarray, np.ndarray]:
    """The two half-edges of every edge that lies in exactly two faces."""
    order = np.argsort(t.he_edge, kind="stable")
    start = np.concatenate([[0], np.cumsum(t.count)[:-1]])
    interior = np.flatnonzero(t.count == 2)
    return order[start[interior]], order[start[interior] + 1]


def vertex_fans(t: HalfEdges, n_vertices: int) -> np.ndarray:
    """Number of fans (edge-connected groups of faces) around each vertex; 0 where unused.

    Corners ``c = i * m + f`` (vertex ``F[f, i]``) are joined when their faces share an edge
    through that vertex. Meaningful on edge-manifold faces.
    """
    m = t.F.shape[0]
    # half-edge h = i*m + f runs from corner i to corner (i+1)%3 of face f
    corner_from = np.arange(3 * m)
    corner_to = ((np.arange(3 * m) // m + 1) % 3) * m + np.arange(3 * m) % m
    h1, h2 = _interior_pairs(t)
    # corner at vertex he[h, 0] of h is corner_from[h]; at he[h, 1] it is corner_to[h]
    same_dir = t.he[h1, 0] == t.he[h2, 0]
    # link corners at the same vertex: first endpoint of h1 with whichever end of h2 matches
    a2 = np.where(same_dir, corner_from[h2], corner_to[h2])
    b2 = np.where(same_dir, corner_to[h2], corner_from[h2])
    rows = np.concatenate([corner_from[h1], corner_to[h1]])
    cols = np.concatenate([a2, b2])
    G = sparse.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(3 * m, 3 * m)).tocsr()
    _, label = csgraph.connected_components(G, directed=False)
    corner_vertex = t.F.T.ravel()  # corner c = i*m + f has vertex F[f, i]
    pairs = np.unique(corner_vertex * (3 * m) + label)
    return np.bincount(pairs // (3 * m), minlength=n_vertices)


def inconsistent_edges(t: HalfEdges) -> np.ndarray:
    """Edge ids of edges traversed in the same direction by two of their faces."""
    n = int(t.F.max()) + 1
    directed = t.he[:, 0] * n + t.he[:, 1]
    _, inv, cnt = np.unique(directed, return_inverse=True, return_counts=True)
    rep = cnt[inv.ravel()] > 1
    return np.unique(t.he_edge[rep])


def orientable(t: HalfEdges) -> bool:
    """Whether the faces can be flipped to a consistent orientation (on edge-manifold faces).

    Orientation double cover: node ``f`` is face f as given, node ``f + m`` is f flipped. Two faces
    on an interior edge join (f, g) and (f+m, g+m) when they agree, (f, g+m) and (f+m, g) when
    they do not. The surface is orientable iff no face lands in the same component as its flip.
    """
    m = t.F.shape[0]
    h1, h2 = _interior_pairs(t)
    f, g = t.he_face[h1], t.he_face[h2]
    shift = np.where(t.he[h1, 0] == t.he[h2, 1], 0, m)
    rows = np.concatenate([f, f + m])
    cols = np.concatenate([g + shift, (g + m - shift)])
    G = sparse.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(2 * m, 2 * m)).tocsr()
    _, label = csgraph.connected_components(G, directed=False)
    return bool(np.all(label[:m] != label[m:]))


def face_components(t: HalfEdges) -> tuple[int, np.ndarray]:
    """Number of edge-connected face components and a label per face (in scipy's order)."""
    m, k = t.F.shape[0], t.E.shape[0]
    G = sparse.coo_matrix(
        (np.ones(3 * m), (t.he_face, m + t.he_edge)), shape=(m + k, m + k)
    ).tocsr()
    n_comp, label = csgraph.connected_components(G, directed=False)
    return n_comp, label[:m]


def component_labels(t: HalfEdges) -> np.ndarray:
    """Component of each face, numbered by first appearance (face 0 is in component 0)."""
    _, label = face_components(t)
    _, first = np.unique(label, return_index=True)
    rank = np.empty(first.size, dtype=np.int64)
    rank[np.argsort(np.argsort(first))] = np.arange(first.size)
    uniq = np.unique(label)
    return rank[np.searchsorted(uniq, label)].astype(np.int64)


def euler_characteristic(t: HalfEdges) -> int:
    """``V_used - E + F``."""
    n_used = int(np.count_nonzero(np.bincount(t.F.ravel())))
    return n_used - int(t.E.shape[0]) + int(t.F.shape[0])


def _every_edge_paired(F: np.ndarray, n: int) -> bool:
    """Whether (almost surely) every undirected edge of ``F`` is listed an even number of times.

    XOR of a 64-bit mixing hash (splitmix64's finalizer, a bijection) of the edge keys: pairs
    cancel, so the XOR is 0 on a closed mesh; an edge in one face (or three) leaves its hash
    in, and the rest cancel it only by a 2^-64 coincidence. One pass, in chunks of faces so the
    temporaries stay small, instead of a sort of 3m keys.
    """
    total = 0
    for start in range(0, F.shape[0], 1 << 16):
        h = edge_keys(F[start : start + (1 << 16)], n).astype(np.uint64)
        with np.errstate(over="ignore"):
            h ^= h >> np.uint64(30)
            h *= np.uint64(0xBF58476D1CE4E5B9)
            h ^= h >> np.uint64(27)
            h *= np.uint64(0x94D049BB133111EB)
            h ^= h >> np.uint64(31)
        total ^= int(np.bitwise_xor.reduce(h))
    return total == 0


def boundary_vertex_mask(F: np.ndarray, n: int) -> np.ndarray:
    """(n,) True at the vertices of edges that lie in exactly one face.

    A closed mesh, the common case, skips the sort of the 3m edge keys (see
    :func:`_every_edge_paired`); otherwise a key that occurs once is a boundary edge.
    """
    if _every_edge_paired(F, n):
        return np.zeros(n, dtype=bool)
    keys = edge_keys(F, n)
    keys.sort()
    starts = np.empty(keys.size + 1, dtype=bool)  # where a run of equal keys starts (and ends)
    starts[0] = starts[-1] = True
    np.not_equal(keys[1:], keys[:-1], out=starts[1:-1])
    single = keys[starts[:-1] & starts[1:]]  # runs of length 1: edges in exactly one face
    mask = np.zeros(n, dtype=bool)
    mask[single // n] = True
    mask[single % n] = True
    return mask


# ---------------------------------------------------------------------------------------------
# boundary loops
# ---------------------------------------------------------------------------------------------


@dataclass
class _BoundaryGraph:
    A: sparse.csr_matrix  # adjacency of the boundary edges (edges in exactly one face)
    deg: np.ndarray  # (n,) number of boundary edges at each vertex
    components: list[np.ndarray]  # the vertices of each connected component, in label order


def _boundary_graph(t: HalfEdges) -> _BoundaryGraph | None:
    B = t.E[t.count == 1]
    if B.shape[0] == 0:
        return None
    n = int(t.F.max()) + 1
    A = sparse.coo_matrix((np.ones(2 * len(B)), (B.ravel(), B[:, ::-1].ravel())), shape=(n, n))
    A = A.tocsr()
    A.sum_duplicates()
    deg = np.diff(A.indptr)
    _, comp = csgraph.connected_components(A, directed=False)
    bverts = np.flatnonzero(deg > 0)
    bcomp = comp[bverts]
    order = np.argsort(bcomp, kind="stable")
    splits = np.flatnonzero(np.diff(bcomp[order])) + 1
    return _BoundaryGraph(A, deg, np.split(bverts[order], splits))


def unwalkable_boundary(t: HalfEdges) -> tuple[int, int] | None:
    """A boundary component that is no single closed or open path, or None if there is none.

    Returns ``(v, k)``: the component's smallest vertex with an odd number of boundary edges and
    its number ``k > 2`` of such vertices (only non-manifold meshes have one).
    """
    g = _boundary_graph(t)
    for verts in [] if g is None else g.components:  # one iteration per boundary component
        odd = verts[g.deg[verts] % 2 == 1]
        if odd.size > 2:
            return int(odd[0]), int(odd.size)
    return None


def boundary_loops(t: HalfEdges) -> list[np.ndarray]:
    """The boundary loops of ``t`` in walking order (see :func:`ddglib.boundary_loops`).

    Each component must be walkable (:func:`unwalkable_boundary` returns None).
    """
    g = _boundary_graph(t)
    if g is None:
        return []
    n = g.deg.shape[0]
    # directed boundary half-edges as their faces list them, to choose each loop's direction
    h = np.flatnonzero(t.count[t.he_edge] == 1)
    dkey = t.he[h, 0] * n + t.he[h, 1]
    loops = []
    for verts in g.components:  # one iteration per boundary loop
        if np.all(g.deg[verts] == 2):
            loop = _walk_cycle(g.A, int(verts.min()), verts.size)
        else:
            loop = _euler_walk(g.A, verts, g.deg)
        loop = np.asarray(loop, dtype=np.int64)
        nxt = np.roll(loop, -1)
        closed = g.deg[loop[0]] % 2 == 0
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
