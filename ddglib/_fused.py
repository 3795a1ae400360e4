"""Large meshes: the per-face formulas of :mod:`ddglib.operators` and :mod:`ddglib.curvature`
evaluated in cache-sized blocks.

Internal. Each function here computes what the public function it names computes with its
readable formula (or the sums inside it), and that function calls it when the mesh has more
than :data:`BLOCK` faces; ``tests/test_fused.py`` checks that both give the same result. The
formulas are the same; two things make them several times faster and lighter on memory at a
million faces:

* **blocks**: the faces are taken :data:`BLOCK` at a time, so every temporary of a block stays
  in the cache (and is reused by the allocator instead of being mapped afresh, page by page);
* **corner-major layout**: within a block, a vector per face is a (3, k) array whose rows are
  x, y, z, so each arithmetic step runs over long contiguous rows (no small trailing axis of
  3, no ``np.cross``, ``np.roll`` or small-axis ``einsum``).

Every function takes ``(V, F)`` already checked by :func:`ddglib.validation.as_mesh`; those
that divide by areas refuse zero-area faces in the same pass that computes the areas, with the
message of :func:`ddglib.validation.require_nondegenerate`. Each exercise declares the twins of
the functions it asks for off limits (``G.off_limits(...)`` in its first cell), so neither its
tests nor the integrity regrade let a student's code call them.
"""

from __future__ import annotations

import numpy as np

from .validation import require_nondegenerate, zero_area_limit

# Faces per block: small enough that the temporaries of a block stay in cache, large enough
# that the per-block overhead is negligible. 16k faces measured fastest on 1.3M-face meshes.
BLOCK = 1 << 14
# Faces whose per-corner values are buffered before one np.bincount sums them into the
# vertices: it bounds the buffer (6 MB per quantity) while the O(n) cost of each bincount is
# paid only every CHUNK faces.
CHUNK = 1 << 18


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


def _blocks(V: np.ndarray, F: np.ndarray, block: int | None, check: bool = True):
    """Yield ``(rows, e, c, dbl)`` for consecutive blocks of faces.

    ``rows`` is the slice of the block's faces in ``F``; ``e[i]`` (3, k) the edge opposite
    corner i, from ``F[:, i+1]`` to ``F[:, i+2]``; ``c`` (3, k) the cross product
    ``(v1 − v0) × (v2 − v0) = e_1 × e_2`` and ``dbl`` (k,) its length, twice the area. With
    ``check``, a face of (numerically) zero area is refused.
    """
    block = BLOCK if block is None else block
    VT = np.ascontiguousarray(V.T)
    limit = zero_area_limit(V)
    for start in range(0, F.shape[0], block):
        FT = np.ascontiguousarray(F[start : start + block].T)
        x = [np.take(VT, FT[i], axis=1) for i in range(3)]
        e = [x[2] - x[1], x[0] - x[2], x[1] - x[0]]
        c = _cross(e[1], e[2])
        dbl = np.sqrt(_dot(c, c))
        if check and np.any(dbl <= limit):
            require_nondegenerate(V, F)  # raises, naming the first zero-area face of the mesh
        yield slice(start, start + FT.shape[1]), e, c, dbl


def _corner_dots(e: list[np.ndarray]) -> list[np.ndarray]:
    """``a · b`` (k,) of the edges leaving each corner i, ``a = e_{i+2}`` and ``b = −e_{i+1}``."""
    return [-_dot(e[(i + 2) % 3], e[(i + 1) % 3]) for i in range(3)]


def _per_face(V, F, fill, shape: tuple, block: int | None, check: bool = True) -> np.ndarray:
    """An (m,) + ``shape`` array filled block by block: ``fill(e, c, dbl, out)`` writes the
    values of the block's faces into ``out``, a corner-major view (``shape`` first)."""
    out = np.empty((F.shape[0],) + shape)
    for rows, e, c, dbl in _blocks(V, F, block, check):
        fill(e, c, dbl, out[rows].T)
    return out


def _vertex_sums(V, F, fill, k: int, block: int | None, check: bool = True) -> np.ndarray:
    """(k, n) sums over the corners at each vertex of k per-corner quantities.

    ``fill(rows, e, c, dbl, out)`` writes the values of a block into ``out`` (k, 3, block
    size); they are buffered for ``CHUNK`` faces, then summed into the vertices with one
    ``np.bincount`` per quantity.
    """
    n, m = V.shape[0], F.shape[0]
    block = BLOCK if block is None else block
    chunk = block * max(1, CHUNK // block)
    total = np.zeros((k, n))
    buf = np.empty((k, 3, min(chunk, m)))
    for rows, e, c, dbl in _blocks(V, F, block, check):
        at = rows.start % chunk
        fill(rows, e, c, dbl, buf[:, :, at : at + rows.stop - rows.start])
        if rows.stop % chunk == 0 or rows.stop == m:  # the buffer is full: into the vertices
            first = rows.start - at
            corners = F[first : rows.stop].T.ravel()  # corner-major, like the buffer
            size = rows.stop - first
            for j in range(k):
                total[j] += np.bincount(corners, buf[j, :, :size].ravel(), minlength=n)
    return total


def face_areas(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """:func:`ddglib.face_areas`: ``½ |(v1 − v0) × (v2 − v0)|``."""

    def fill(e, c, dbl, out):
        np.multiply(dbl, 0.5, out=out)

    return _per_face(V, F, fill, (), block, check=False)


def face_normals(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """:func:`ddglib.face_normals`: ``c / |c|``."""

    def fill(e, c, dbl, out):
        np.divide(c, dbl, out=out)

    return _per_face(V, F, fill, (3,), block)


def corner_angles(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """:func:`ddglib.corner_angles`: ``atan2(|a × b|, a · b)``, with ``|a × b| = |c|``."""

    def fill(e, c, dbl, out):
        for i, dot in enumerate(_corner_dots(e)):
            np.arctan2(dbl, dot, out=out[i])

    return _per_face(V, F, fill, (3,), block)


def cotangents(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """:func:`ddglib.cotangent_weights`: ``a · b / |a × b|``."""

    def fill(e, c, dbl, out):
        for i, dot in enumerate(_corner_dots(e)):
            np.divide(dot, dbl, out=out[i])

    return _per_face(V, F, fill, (3,), block)


def squared_edge_lengths(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """:func:`ddglib.squared_edge_lengths`: ``|e_i|²``."""

    def fill(e, c, dbl, out):
        for i in range(3):
            out[i] = _dot(e[i], e[i])

    return _per_face(V, F, fill, (3,), block, check=False)


def _corner_areas(e, dbl, kind: str, out) -> None:
    """The (3, k) corner areas of :func:`ddglib.corner_areas` of one block, into ``out``."""
    if kind == "barycentric":
        out[:] = dbl / 6.0
        return
    cot = [dot / dbl for dot in _corner_dots(e)]
    w = [_dot(e[i], e[i]) * cot[i] for i in range(3)]  # |e_i|² cot θ_i
    for i in range(3):
        np.multiply(w[(i + 1) % 3] + w[(i + 2) % 3], 0.125, out=out[i])
    if kind == "mixed":
        obtuse = np.stack(cot) < 0
        any_obtuse = obtuse[0] | obtuse[1] | obtuse[2]
        quarter = 0.125 * dbl  # A / 4
        out[:, any_obtuse] = quarter[any_obtuse]
        out[obtuse] = np.broadcast_to(2.0 * quarter, out.shape)[obtuse]


def corner_areas(V: np.ndarray, F: np.ndarray, kind: str, block: int | None = None) -> np.ndarray:
    """:func:`ddglib.corner_areas`: the share of each face's area at each corner."""

    def fill(e, c, dbl, out):
        _corner_areas(e, dbl, kind, out)

    return _per_face(V, F, fill, (3,), block, check=kind != "barycentric")


def vertex_normal_sums(V, F, weighting: str, block: int | None = None):
    """The sums of :func:`ddglib.vertex_normals`: ``Σ α_T n_T`` (n, 3) and ``Σ α_T`` (n,)."""

    def fill(rows, e, c, dbl, out):
        w = out[3]  # α_T at the three corners
        if weighting == "uniform":
            w[:] = 1.0
        elif weighting == "area":
            w[:] = 0.5 * dbl
        elif weighting == "angle":
            for i, dot in enumerate(_corner_dots(e)):
                np.arctan2(dbl, dot, out=w[i])
        else:  # "max": 2A / (|a|² |b|²), a and b the edges leaving the corner
            sq = [_dot(x, x) for x in e]
            for i in range(3):
                np.divide(dbl, sq[(i + 1) % 3] * sq[(i + 2) % 3], out=w[i])
        for x in range(3):
            np.multiply(w, c[x] / dbl, out=out[x])

    S = _vertex_sums(V, F, fill, 4, block)
    return np.ascontiguousarray(S[:3].T), S[3]


def vertex_angle_sums(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """The sums of :func:`ddglib.angle_defect`: ``Σ_T θ_i^T`` at each vertex (n,)."""

    def fill(rows, e, c, dbl, out):
        for i, dot in enumerate(_corner_dots(e)):
            np.arctan2(dbl, dot, out=out[0, i])

    return _vertex_sums(V, F, fill, 1, block)[0]


def laplacian_of_positions(V: np.ndarray, F: np.ndarray, block: int | None = None) -> np.ndarray:
    """``cotan_laplacian(V, F) @ V`` (n, 3) of :func:`ddglib.mean_curvature_normal`, without the
    matrix.

    Corner k weighs the edge ``e_k = x_b − x_a`` opposite it, ``(a, b) = (F[:, k+1], F[:, k+2])``:
    ``(L V)_a`` gains ``d_k = ½ cot θ_k e_k`` and ``(L V)_b`` loses it. Collected per corner,
    corner i gets ``d_{i+2} − d_{i+1}``.
    """

    def fill(rows, e, c, dbl, out):
        d = [0.5 * dot / dbl * e[k] for k, dot in enumerate(_corner_dots(e))]
        for i in range(3):
            np.subtract(d[(i + 2) % 3], d[(i + 1) % 3], out=out[:, i])

    return np.ascontiguousarray(_vertex_sums(V, F, fill, 3, block).T)


def tangent_frames(N: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangent vectors (p, q), (3, k) each, with (p, q, N) right-handed, for unit normals N
    given as (3, k) columns.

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


def principal_tensor(V, F, N: np.ndarray, method: str, block: int | None = None) -> np.ndarray:
    """The per-vertex tensors ``(pp, pq, qq)`` (3, n) of :func:`ddglib.principal_curvatures`
    (``"taubin"`` or ``"rusinkiewicz"``) in the frames ``tangent_frames(N.T)``, from the
    vertex normals ``N`` (n, 3) with Max's weights."""
    NT = np.ascontiguousarray(N.T)
    FT_all = np.ascontiguousarray(F.T)
    if method == "rusinkiewicz":  # the weights: the corners' mixed areas
        WT = np.ascontiguousarray(corner_areas(V, F, "mixed", block).T)

    def taubin(rows, e, c, dbl, out):
        area = 0.5 * dbl
        for i in range(3):
            nv = np.take(NT, FT_all[i, rows], axis=1)
            pv, qv = tangent_frames(nv)  # the frame of the vertex, recomputed at the corner
            acc = np.zeros((3, dbl.shape[0]))
            for d in (e[(i + 2) % 3], -e[(i + 1) % 3]):  # u − v, both neighbours
                dp, dq, dn = _dot(d, pv), _dot(d, qv), _dot(d, nv)
                tt = dp * dp + dq * dq
                den = (tt + dn * dn) * tt
                wk = np.divide(-2.0 * area * dn, den, out=np.zeros_like(tt), where=tt > 0)
                acc += (wk * dp * dp, wk * dp * dq, wk * dq * dq)
            out[:, i] = acc

    def rusinkiewicz(rows, e, c, dbl, out):
        nf = c / dbl
        Nc = [np.take(NT, FT_all[i, rows], axis=1) for i in range(3)]
        # the face frame: eu along e_2 (from corner 0 to corner 1), ev = n_f × eu
        len2 = np.sqrt(_dot(e[2], e[2]))
        eu = e[2] / len2
        ev = _cross(nf, eu)
        # edge coordinates (a_k, b_k) and normal differences Δn_k = n_{k+2} − n_{k+1} in the
        # frame, (du_k, dv_k); the edges and the differences each sum to zero around the face
        a1, b1 = _dot(e[1], eu), _dot(e[1], ev)
        a2 = len2
        a0, b0 = -(a1 + a2), -b1
        dn1, dn2 = Nc[0] - Nc[2], Nc[1] - Nc[0]
        du1, dv1 = _dot(dn1, eu), _dot(dn1, ev)
        du2, dv2 = _dot(dn2, eu), _dot(dn2, ev)
        du0, dv0 = -(du1 + du2), -(dv1 + dv2)
        # the normal equations of the least squares for II = [[e, f], [f, g]], solved with the
        # adjugate; det = (saa + sbb)(saa sbb − sab²) > 0 for a non-degenerate face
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
        wb = WT[:, rows]
        for i in range(3):  # rotate into each corner's vertex frame, weigh by its mixed area
            nv = Nc[i]
            p, q = tangent_frames(nv)
            k = _dot(nv, eu) / np.maximum(1.0 + _dot(nf, nv), 1e-12)
            u1 = _dot(p, eu) - k * _dot(p, nf)
            u2 = _dot(q, eu) - k * _dot(q, nf)
            u11, u12, u22 = u1 * u1, u1 * u2, u2 * u2
            out[0, i] = wb[i] * (fe * u11 - 2.0 * ff * u12 + fg * u22)
            out[1, i] = wb[i] * ((fe - fg) * u12 + ff * (u11 - u22))
            out[2, i] = wb[i] * (fe * u22 + 2.0 * ff * u12 + fg * u11)

    # checked by the vertex normals N, which refused zero-area faces
    if method == "taubin":
        T = _vertex_sums(V, F, taubin, 3, block, check=False)
        weight = 2.0 * np.repeat(face_areas(V, F, block), 3)
    else:
        T = _vertex_sums(V, F, rusinkiewicz, 3, block, check=False)
        weight = WT.T.ravel()
    return T / np.bincount(F.ravel(), weights=weight, minlength=V.shape[0])
