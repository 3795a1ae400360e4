"""Input checks of every public function of ddglib: one checker per kind of argument.

Each checker converts what it is given (lists are fine) to what the library works with and
raises :class:`DDGInputError`, a :class:`ValueError`, whose message names the argument and says
what was received. Public functions call them first, so bad input fails at the door with a
sentence instead of an ``IndexError`` or a silent NaN deep inside.

The vocabulary: ``as_<kind>(x, ...)`` converts and checks one argument and returns it;
``require_<property>(V, F)`` checks a property the mesh must have and returns the checked
``(V, F)``; ``check_choice`` checks an option.

=========  ==================================================================================
kind       checkers
=========  ==================================================================================
arrays     :func:`as_real_array`, :func:`as_positive_values`, :func:`as_vertices`,
           :func:`as_points`, :func:`as_vertex_values`, :func:`as_corner_values`,
           :func:`as_directions`; :func:`broadcast_together`, :func:`broadcast_to_shape`
meshes     :func:`as_faces`, :func:`as_faces_only`, :func:`as_mesh` (arrays: shapes, dtypes,
           index range, finite values), :func:`require_nondegenerate` (no zero-area face),
           :func:`require_manifold`, :func:`require_disk`, :func:`require_used_vertices`;
           :func:`validate_mesh` is the public spelling of :func:`as_mesh` and
           :func:`require_manifold`
numbers    :func:`as_number`, :func:`as_positive_int`, :func:`as_int_pair`, :func:`as_bool`
uv         :func:`as_uv` (parameters ``(u, v)``), :func:`as_vertex_uv` (a ``UV`` per vertex),
           :func:`as_domain` (a parameter rectangle)
masks      :func:`as_mask` (a boolean mask, or vertex indices)
options    :func:`check_choice`
=========  ==================================================================================

>>> as_faces([[0, 1, 3]], n_vertices=3)
Traceback (most recent call last):
...
ddglib.validation.DDGInputError: F holds vertex index 3, but V has only 3 vertices (valid
indices are 0..2); first bad face is row 0: [0 1 3]
"""

from __future__ import annotations

import numpy as np

from . import _halfedges as he

__all__ = [
    "DDGInputError",
    "as_real_array",
    "as_positive_values",
    "broadcast_together",
    "broadcast_to_shape",
    "as_vertices",
    "as_points",
    "as_vertex_values",
    "as_corner_values",
    "as_directions",
    "as_faces",
    "as_faces_only",
    "as_mesh",
    "require_nondegenerate",
    "validate_mesh",
    "require_manifold",
    "require_disk",
    "require_used_vertices",
    "as_number",
    "as_positive_int",
    "as_int_pair",
    "as_bool",
    "as_uv",
    "as_vertex_uv",
    "as_domain",
    "as_mask",
    "check_choice",
]


class DDGInputError(ValueError):
    """Raised when an argument of a ddglib function is not what the function needs."""


def _describe(a: np.ndarray) -> str:
    return f"shape {a.shape} and dtype {a.dtype}"


def _to_array(x, name: str) -> np.ndarray:
    if x is None:
        raise DDGInputError(f"{name} is None; expected an array")
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as err:  # ragged lists
        raise DDGInputError(f"{name} could not be read as an array: {err}") from None
    if a.dtype == object:
        raise DDGInputError(
            f"{name} could not be read as a numeric array (ragged rows or non-numbers)"
        )
    return a


# ---------------------------------------------------------------------------------------------
# arrays
# ---------------------------------------------------------------------------------------------


def as_real_array(x, name: str) -> np.ndarray:
    """Return ``x`` (a number or an array of any shape) as finite float64."""
    if x is None:
        raise DDGInputError(f"{name} is None; expected a number or an array of numbers")
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as err:
        raise DDGInputError(f"{name} could not be read as an array: {err}") from None
    if a.dtype.kind not in "iuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has {int((~np.isfinite(a)).sum())} NaN or inf entries")
    return a


def as_positive_values(x, name: str, why: str = "") -> np.ndarray:
    """Return ``x`` as a 1D float64 array of positive finite numbers (mesh sizes, errors).

    ``why`` ends the message for a value that is not positive, e.g. ``" (a log-log fit needs
    it)"``.
    """
    a = _to_array(x, name)
    if a.ndim != 1 or a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should be a 1D array of real numbers, got {_describe(a)}")
    a = _finite_float(a, name)
    if (a <= 0).any():
        bad = int(np.flatnonzero(a <= 0)[0])
        raise DDGInputError(f"{name} should be positive{why}; entry {bad} is {a[bad]}")
    return a


def broadcast_together(named: dict[str, np.ndarray]) -> list[np.ndarray]:
    """The arrays of ``named`` (name -> array) broadcast to one shape, in their order."""
    try:
        return np.broadcast_arrays(*named.values())
    except ValueError:
        names, shapes = list(named), [str(np.shape(a)) for a in named.values()]
        raise DDGInputError(
            f"{', '.join(names[:-1])} and {names[-1]} could not be broadcast together: shapes "
            f"{', '.join(shapes[:-1])} and {shapes[-1]} are not broadcastable"
        ) from None


def broadcast_to_shape(x: np.ndarray, shape: tuple, name: str, target: str) -> np.ndarray:
    """``x`` broadcast to ``shape``; ``target`` says what that shape is ("the shape of u")."""
    try:
        return np.broadcast_to(x, shape)
    except ValueError:
        raise DDGInputError(
            f"{name} of shape {np.shape(x)} does not broadcast to {target}, {shape}"
        ) from None


def as_vertices(V, name: str = "V", dim: int | tuple[int, ...] = 3) -> np.ndarray:
    """Return ``V`` as a C-contiguous float64 array of shape (n, dim), n >= 1, finite.

    ``dim`` may be a tuple of accepted column counts, e.g. ``(2, 3)`` for planar or space points.
    """
    a = _to_array(V, name)
    dims = (dim,) if isinstance(dim, int) else tuple(dim)
    want = " or ".join(f"(n, {d})" for d in dims)
    if a.ndim != 2 or a.shape[1] not in dims:
        raise DDGInputError(f"{name} should have shape {want}, got {_describe(a)}")
    if a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    if a.shape[0] == 0:
        raise DDGInputError(f"{name} is empty: shape {a.shape}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    # min and max propagate NaN and are inf where an entry is: two fast reductions, and the
    # per-row search only when something is wrong
    if not (np.isfinite(a.min(initial=0.0)) and np.isfinite(a.max(initial=0.0))):
        finite = np.isfinite(a).all(axis=1)
        bad = int(np.flatnonzero(~finite)[0])
        raise DDGInputError(
            f"{name} has {int((~finite).sum())} row(s) with NaN or inf; first is row {bad}: "
            f"{a[bad]}"
        )
    return a


def as_points(P, name: str = "P", dims: tuple[int, ...] = (2, 3), min_points: int = 2):
    """Return a polyline or point sample as float64 (n, d), d in ``dims``, n >= ``min_points``."""
    a = as_vertices(P, name, dim=dims)
    if a.shape[0] < min_points:
        raise DDGInputError(f"{name} needs at least {min_points} points, got {a.shape[0]}")
    return a


def _finite_float(a: np.ndarray, name: str) -> np.ndarray:
    """``a`` (numbers or booleans) as C-contiguous float64 with finite entries."""
    if a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has NaN or inf entries")
    return a


def as_vertex_values(f, n_vertices: int, name: str = "f") -> np.ndarray:
    """Return per-vertex values as float64 of shape (n,) or (n, k)."""
    a = _to_array(f, name)
    if a.ndim not in (1, 2) or a.shape[0] != n_vertices:
        raise DDGInputError(
            f"{name} should have one row per vertex, shape ({n_vertices},) or "
            f"({n_vertices}, k); got {_describe(a)}"
        )
    return _finite_float(a, name)


def as_corner_values(x, n_faces: int, name: str) -> np.ndarray:
    """Return per-corner values, one row per face and one column per corner, as float64 (m, 3)."""
    a = _to_array(x, name)
    if a.shape != (n_faces, 3):
        raise DDGInputError(
            f"{name} should have one row per face and one column per corner, shape "
            f"({n_faces}, 3); got {_describe(a)}"
        )
    return _finite_float(a, name)


def as_directions(N, n: int, d: int, name: str, shared: bool = False) -> np.ndarray:
    """Return (n, d) direction vectors, one per vertex, normalized; zero rows are refused.

    With ``shared``, a single (d,) vector is accepted and used for every vertex.
    """
    if shared and np.ndim(N) == 1:
        N = np.broadcast_to(np.asarray(N), (n, np.size(N)))
    N = as_vertices(N, name, dim=d)
    if N.shape[0] != n:
        raise DDGInputError(
            f"{name} should have one row per vertex, shape ({n}, {d}); got {N.shape}"
        )
    length = np.linalg.norm(N, axis=1)
    if np.any(length == 0):
        i = int(np.flatnonzero(length == 0)[0])
        raise DDGInputError(f"{name} has {int((length == 0).sum())} zero row(s); first is row {i}")
    return N / length[:, None]


# ---------------------------------------------------------------------------------------------
# meshes
# ---------------------------------------------------------------------------------------------


def _repeats_a_vertex(F: np.ndarray) -> bool:
    """Whether some row of the (m, 3) int64 array ``F`` lists a vertex twice (a fast test)."""
    for i, j in ((0, 1), (1, 2), (2, 0)):
        if np.equal(F[:, i], F[:, j]).any():
            return True
    return False


def as_faces(F, n_vertices: int, name: str = "F") -> np.ndarray:
    """Return ``F`` as a C-contiguous int64 array of shape (m, 3) with indices in ``0..n-1``.

    A face that repeats a vertex (``[0, 0, 1]``) is combinatorially degenerate and refused.
    Float arrays are accepted only when every entry is a whole number.
    """
    a = _to_array(F, name)
    if a.ndim != 2 or a.shape[1] != 3:
        raise DDGInputError(f"{name} should have shape (m, 3) (triangles), got {_describe(a)}")
    if a.shape[0] == 0:
        raise DDGInputError(f"{name} is empty: shape {a.shape}")
    if a.dtype.kind == "b" or a.dtype.kind not in "iuf":
        raise DDGInputError(f"{name} should hold integer vertex indices, got dtype {a.dtype}")
    if a.dtype.kind == "f":
        if not np.isfinite(a).all() or not np.all(a == np.round(a)):
            raise DDGInputError(
                f"{name} should hold integer vertex indices, got non-integer {a.dtype} values"
            )
    a = np.ascontiguousarray(a, dtype=np.int64)
    lo, hi = int(a.min()), int(a.max())
    if lo < 0:
        row = int(np.flatnonzero((a < 0).any(axis=1))[0])
        raise DDGInputError(
            f"{name} holds negative vertex index {lo}; first bad face is row {row}: {a[row]}"
        )
    if hi >= n_vertices:
        row = int(np.flatnonzero((a >= n_vertices).any(axis=1))[0])
        raise DDGInputError(
            f"{name} holds vertex index {hi}, but V has only {n_vertices} vertices "
            f"(valid indices are 0..{n_vertices - 1}); first bad face is row {row}: {a[row]}"
        )
    if _repeats_a_vertex(a):  # the full search only when one does
        rep = (a[:, 0] == a[:, 1]) | (a[:, 1] == a[:, 2]) | (a[:, 2] == a[:, 0])
        row = int(np.flatnonzero(rep)[0])
        raise DDGInputError(
            f"{name} has {int(rep.sum())} degenerate face(s) that repeat a vertex; "
            f"first is row {row}: {a[row]}"
        )
    return a


def as_faces_only(F, name: str = "F") -> np.ndarray:
    """Check a face array on its own (no V): the vertex count is taken as ``F.max() + 1``.

    Only for the purely combinatorial functions (edges, boundary, components).
    """
    n = 1
    try:
        a = np.asarray(F)
        if a.size and (a.dtype.kind in "iu" or (a.dtype.kind == "f" and np.isfinite(a).all())):
            n = int(a.max()) + 1
    except (TypeError, ValueError, OverflowError):
        pass  # as_faces below names the problem
    return as_faces(F, max(n, 1), name)


def zero_area_limit(V: np.ndarray) -> float:
    """Twice the area below which a face of the checked ``V`` counts as degenerate.

    ``2e-14`` times the squared diagonal of the bounding box: scale-invariant, and far below
    the area of any face a mesh of double-precision coordinates can meaningfully have.
    """
    # column by column: numpy's V.max(axis=0) over a small last axis is 20 times slower
    scale = sum((float(x.max()) - float(x.min())) ** 2 for x in V.T)
    return 2e-14 * max(scale, np.finfo(float).tiny)


def zero_area_error(F: np.ndarray, small: np.ndarray) -> DDGInputError:
    """The error for the faces ``small`` (an (m,) mask) of (numerically) zero area."""
    row = int(np.flatnonzero(small)[0])
    return DDGInputError(
        f"F has {int(small.sum())} face(s) of zero area (collinear vertices); "
        f"first is row {row}: {F[row]}"
    )


def require_nondegenerate(V: np.ndarray, F: np.ndarray) -> None:
    """Raise if a face of the checked ``(V, F)`` has (numerically) zero area.

    Functions that divide by face areas or take cotangents ask for this.
    """
    c = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    small = np.sqrt(np.einsum("ij,ij->i", c, c)) <= zero_area_limit(V)
    if small.any():
        raise zero_area_error(F, small)


def as_mesh(V, F, *, nondegenerate: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Check a triangle mesh and return ``(V, F)`` as float64 (n, 3) and int64 (m, 3).

    With ``nondegenerate=True`` also :func:`require_nondegenerate`.
    """
    V = as_vertices(V, "V")
    F = as_faces(F, V.shape[0], "F")
    if nondegenerate:
        require_nondegenerate(V, F)
    return V, F


def _check_edge_manifold(t: he.HalfEdges) -> None:
    bad = np.flatnonzero(t.count > 2)
    if bad.size:
        e = int(bad[0])
        faces = he.faces_on_edge(t, e)
        raise DDGInputError(
            f"F is not edge-manifold: {bad.size} edge(s) lie in more than 2 faces; first is edge "
            f"({t.E[e, 0]}, {t.E[e, 1]}), shared by {faces.size} faces {faces.tolist()}"
        )


def _check_vertex_manifold(t: he.HalfEdges, n_vertices: int) -> None:
    fans = he.vertex_fans(t, n_vertices)
    bad = np.flatnonzero(fans > 1)
    if bad.size:
        v = int(bad[0])
        raise DDGInputError(
            f"F is not vertex-manifold: {bad.size} vertex(es) where the faces around the vertex "
            "form more than one fan (e.g. two cones or two sheets touching there); first is "
            f"vertex {v}, with {int(fans[v])} separate fans"
        )


def _check_orientation(t: he.HalfEdges) -> None:
    bad = he.inconsistent_edges(t)
    if bad.size:
        e = int(bad[0])
        faces = he.faces_on_edge(t, e)
        h = np.flatnonzero(t.he_edge == e)[0]
        raise DDGInputError(
            f"F is not consistently oriented: {bad.size} interior edge(s) are traversed in the "
            f"same direction by both their faces; first is edge {t.he[h, 0]} -> {t.he[h, 1]} "
            f"in faces {faces.tolist()} (flip one of them: F[i] = F[i, ::-1])"
        )


def check_manifold(t: he.HalfEdges, n_vertices: int, *, oriented: bool = True) -> None:
    """Raise unless the faces of ``t`` are edge- and vertex-manifold (and, with ``oriented``,
    consistently oriented)."""
    _check_edge_manifold(t)
    _check_vertex_manifold(t, n_vertices)
    if oriented:
        _check_orientation(t)


def validate_mesh(V, F, *, manifold: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Check a triangle mesh and return it as ``(V float64, F int64)``.

    The public spelling of :func:`as_mesh` and, with ``manifold=True``, of
    :func:`require_manifold`.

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
    :func:`ddglib.euler_characteristic` and are not checked for manifoldness. Zero-area faces
    with three distinct vertices are allowed here; functions that divide by areas check for
    them.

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
    if manifold:
        return require_manifold(V, F)
    return as_mesh(V, F)


def require_manifold(V, F) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(V, F)`` if the mesh is a consistently oriented manifold, else raise.

    Use it at the top of functions that walk the surface (boundary loops, parametrization,
    curvature flows). Same as ``validate_mesh(V, F, manifold=True)``.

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
    V, F = as_mesh(V, F)
    check_manifold(he.half_edges(F), V.shape[0])
    return V, F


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
    V, F = as_mesh(V, F)
    disk_boundary(V, F)
    return V, F


def disk_boundary(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """The boundary loop of a checked ``(V, F)`` that is a disk (:func:`require_disk`'s check).

    Once the mesh is known to be a connected, consistently oriented manifold, its genus follows
    from χ and the number of boundary loops alone. The loop runs with the surface on its left.
    """
    t = he.half_edges(F)
    check_manifold(t, V.shape[0])
    n_comp, _ = he.face_components(t)
    if n_comp > 1:
        raise DDGInputError(
            f"the mesh is not a disk: it has {n_comp} connected components "
            "(see connected_components(F)); keep one of them"
        )
    loops = he.boundary_loops(t)
    g = (2 - he.euler_characteristic(t) - len(loops)) // 2
    if not loops:
        raise DDGInputError(
            f"the mesh is not a disk: it has no boundary (a closed surface of genus {g}); "
            "cut it open first"
        )
    if len(loops) > 1:
        sizes = ", ".join(str(loop.size) for loop in loops[:5]) + (", ..." * (len(loops) > 5))
        raise DDGInputError(
            f"the mesh is not a disk: it has several boundary loops ({len(loops)}, of {sizes} "
            "vertices); fill the holes or cut between them"
        )
    if g > 0:
        raise DDGInputError(
            f"the mesh is not a disk: it has one boundary loop but genus {g} > 0 (a handle); "
            "cut the handles open first"
        )
    return loops[0]


def require_used_vertices(V: np.ndarray, F: np.ndarray, consequence: str) -> None:
    """Raise if a row of the checked ``V`` belongs to no face; ``consequence`` says why it
    matters to the caller (e.g. "their mass is 0")."""
    used = np.zeros(V.shape[0], dtype=bool)
    used[F.ravel()] = True
    if not used.all():
        unused = np.flatnonzero(~used)
        raise DDGInputError(
            f"{unused.size} vertex/vertices of V belong to no face (first is vertex "
            f"{int(unused[0])}): {consequence}; drop them with ddglib.remove_unreferenced(V, F)"
        )


# ---------------------------------------------------------------------------------------------
# numbers
# ---------------------------------------------------------------------------------------------


def as_number(
    x, name: str, *, positive: bool = False, nonnegative: bool = False, nonzero: bool = False
) -> float:
    """Return ``x`` as a finite float (> 0, >= 0 or != 0 when asked); bools are refused."""
    if positive:
        kind = "a positive finite number"
    elif nonnegative:
        kind = "a finite number >= 0"
    elif nonzero:
        kind = "a finite non-zero number"
    else:
        kind = "a finite number"
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        sign = "positive " if positive or nonnegative else ""
        raise DDGInputError(f"{name} should be a {sign}number, got {x!r}")
    v = float(x)
    bad = (positive and v <= 0) or (nonnegative and v < 0) or (nonzero and v == 0)
    if not np.isfinite(v) or bad:
        raise DDGInputError(f"{name} should be {kind}, got {x!r}")
    return v


def as_positive_int(x, name: str, minimum: int = 1) -> int:
    """Return ``x`` as an int >= minimum (bools and non-integral floats are refused)."""
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)):
        raise DDGInputError(f"{name} should be an integer >= {minimum}, got {x!r}")
    if x < minimum:
        raise DDGInputError(f"{name} should be an integer >= {minimum}, got {x}")
    return int(x)


def as_int_pair(n, name: str = "n") -> tuple[int, int]:
    """Return ``n`` as a pair ``(n_u, n_v)`` of integers >= 1; one integer stands for both."""
    pair = (n, n) if isinstance(n, (int, np.integer)) else n
    ok = isinstance(pair, (tuple, list)) and len(pair) == 2
    ok = ok and all(
        isinstance(k, (int, np.integer)) and not isinstance(k, bool) and k >= 1 for k in pair
    )
    if not ok:
        raise DDGInputError(
            f"{name} should be an integer >= 1 or a pair (n_u, n_v) of them, got {n!r}"
        )
    return int(pair[0]), int(pair[1])


def as_bool(x, name: str) -> bool:
    """Return ``x`` if it is True or False (numpy's bool too); anything else is refused."""
    if not isinstance(x, (bool, np.bool_)):
        raise DDGInputError(f"{name} should be True or False, got {x!r}")
    return bool(x)


# ---------------------------------------------------------------------------------------------
# uv
# ---------------------------------------------------------------------------------------------


def as_uv(u, v, *, triangle: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Return parameters ``u``, ``v`` as finite float64 arrays broadcast to one shape.

    With ``triangle``, they must lie in the reference triangle ``u, v >= 0``, ``u + v <= 1``;
    points outside it by rounding only (1e-12) are moved onto it.
    """
    a, b = broadcast_together({"u": as_real_array(u, "u"), "v": as_real_array(v, "v")})
    if triangle:
        tol = 1e-12
        outside = (a < -tol) | (b < -tol) | (a + b > 1 + tol)
        if outside.any():
            first = np.flatnonzero(outside.ravel())[0]
            raise DDGInputError(
                f"(u, v) must lie in the reference triangle u >= 0, v >= 0, u + v <= 1; "
                f"{int(outside.sum())} point(s) do not, "
                f"first is ({a.ravel()[first]}, {b.ravel()[first]})"
            )
        a, b = np.maximum(a, 0.0), np.maximum(b, 0.0)
    return a, b


def as_vertex_uv(UV, n_vertices: int, name: str = "UV") -> np.ndarray:
    """Return a parametrization, one point of the plane per vertex, as float64 (n, 2)."""
    UV = as_vertices(UV, name, dim=2)
    if UV.shape[0] != n_vertices:
        raise DDGInputError(
            f"{name} should have one row per vertex, shape ({n_vertices}, 2); got shape {UV.shape}"
        )
    return UV


def as_domain(domain, name: str = "domain") -> tuple[tuple[float, float], tuple[float, float]]:
    """Return a parameter rectangle ``((u_min, u_max), (v_min, v_max))`` of floats."""
    a = as_real_array(domain, name)
    if a.shape != (2, 2):
        raise DDGInputError(
            f"{name} should be ((u_min, u_max), (v_min, v_max)), got shape {a.shape}"
        )
    if not (a[:, 0] < a[:, 1]).all():
        raise DDGInputError(f"{name} should have u_min < u_max and v_min < v_max, got {a.tolist()}")
    return (float(a[0, 0]), float(a[0, 1])), (float(a[1, 0]), float(a[1, 1]))


# ---------------------------------------------------------------------------------------------
# masks
# ---------------------------------------------------------------------------------------------


def as_mask(x, n: int, name: str, *, of: str = "vertex", indices: bool = True) -> np.ndarray:
    """Return a boolean (n,) mask of the vertices (or faces, ``of="face"``).

    ``x`` is a boolean mask, or (with ``indices``) a 1-D array of indices to mark.
    """
    a = np.asarray(x)
    if a.dtype == bool:
        if a.shape != (n,):
            raise DDGInputError(
                f"{name} should be a boolean mask of shape ({n},), one entry per {of}; got "
                f"shape {a.shape} and dtype {a.dtype}"
            )
        return a
    array, items = {"vertex": ("V", "vertices"), "face": ("F", "faces")}[of]
    if not indices or a.dtype.kind not in "iu" or a.ndim != 1:
        alternative = f" or a 1-D array of {of} indices" if indices else f", shape ({n},)"
        raise DDGInputError(
            f"{name} should be a boolean mask of the {items}{alternative}, got shape {a.shape} "
            f"and dtype {a.dtype}"
        )
    bad = a[(a < 0) | (a >= n)]
    if bad.size:
        raise DDGInputError(
            f"{name} holds {of} index {int(bad[0])}, but {array} has {n} {items} "
            f"(valid indices are 0..{n - 1})"
        )
    mask = np.zeros(n, dtype=bool)
    mask[a] = True
    return mask


# ---------------------------------------------------------------------------------------------
# options
# ---------------------------------------------------------------------------------------------


def check_choice(value, name: str, choices) -> str:
    """Return ``value`` if it is one of ``choices``; otherwise say which values are allowed."""
    if value not in choices:
        allowed = ", ".join(repr(c) for c in choices)
        raise DDGInputError(f"{name} must be one of {allowed}; got {value!r}")
    return value
