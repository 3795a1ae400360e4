"""Input checks shared by every public function of ddglib.

Each checker converts what it is given (lists are fine) to the array the library works with and
raises :class:`DDGInputError`, a :class:`ValueError`, whose message names the argument and says
what was received. Public functions call these first, so a bad mesh fails at the door with a
sentence instead of an ``IndexError`` or a silent NaN deep inside.

>>> as_faces([[0, 1, 3]], n_vertices=3)
Traceback (most recent call last):
...
ddglib.validation.DDGInputError: F holds vertex index 3, but V has only 3 vertices (valid indices are 0..2); first bad face is row 0: [0 1 3]
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "DDGInputError",
    "as_vertices",
    "as_faces",
    "as_mesh",
    "as_points",
    "as_vertex_values",
    "as_positive_int",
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


def as_vertices(
    V, name: str = "V", dim: int | tuple[int, ...] = 3, allow_empty: bool = False
) -> np.ndarray:
    """Return ``V`` as a C-contiguous float64 array of shape (n, dim) with finite entries.

    ``dim`` may be a tuple of accepted column counts, e.g. ``(2, 3)`` for planar or space points.
    """
    a = _to_array(V, name)
    dims = (dim,) if isinstance(dim, int) else tuple(dim)
    want = " or ".join(f"(n, {d})" for d in dims)
    if a.ndim != 2 or a.shape[1] not in dims:
        raise DDGInputError(f"{name} should have shape {want}, got {_describe(a)}")
    if a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    if a.shape[0] == 0 and not allow_empty:
        raise DDGInputError(f"{name} is empty: shape {a.shape}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    # min and max propagate NaN and are inf where an entry is: two fast reductions, and the
    # per-row search only when something is wrong
    if not (np.isfinite(a.min(initial=0.0)) and np.isfinite(a.max(initial=0.0))):
        finite = np.isfinite(a).all(axis=1)
        bad = int(np.flatnonzero(~finite)[0])
        raise DDGInputError(
            f"{name} has {int((~finite).sum())} row(s) with NaN or inf; first is row {bad}: {a[bad]}"
        )
    return a


def _repeats_a_vertex(F: np.ndarray) -> bool:
    """Whether some row of the (m, 3) int64 array ``F`` lists a vertex twice (a fast test)."""
    for i, j in ((0, 1), (1, 2), (2, 0)):
        if np.equal(F[:, i], F[:, j]).any():
            return True
    return False


def as_faces(
    F, n_vertices: int, name: str = "F", allow_empty: bool = False, allow_repeated: bool = False
) -> np.ndarray:
    """Return ``F`` as a C-contiguous int64 array of shape (m, 3) with indices in ``0..n_vertices-1``.

    A face that repeats a vertex (``[0, 0, 1]``) is combinatorially degenerate and rejected unless
    ``allow_repeated``. Float arrays are accepted only when every entry is a whole number.
    """
    a = _to_array(F, name)
    if a.ndim != 2 or a.shape[1] != 3:
        raise DDGInputError(f"{name} should have shape (m, 3) (triangles), got {_describe(a)}")
    if a.shape[0] == 0:
        if allow_empty:
            return np.zeros((0, 3), dtype=np.int64)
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
    if not allow_repeated and _repeats_a_vertex(a):  # the full search only when one does
        rep = (a[:, 0] == a[:, 1]) | (a[:, 1] == a[:, 2]) | (a[:, 2] == a[:, 0])
        row = int(np.flatnonzero(rep)[0])
        raise DDGInputError(
            f"{name} has {int(rep.sum())} degenerate face(s) that repeat a vertex; "
            f"first is row {row}: {a[row]}"
        )
    return a


def as_mesh(
    V, F, *, nondegenerate: bool = False, rtol_area: float = 1e-14
) -> tuple[np.ndarray, np.ndarray]:
    """Check a triangle mesh and return ``(V, F)`` as float64 (n, 3) and int64 (m, 3).

    With ``nondegenerate=True`` also reject faces of (numerically) zero area: area below
    ``rtol_area`` times the squared bounding-box diagonal. Functions that divide by face areas or
    take cotangents ask for this.
    """
    V = as_vertices(V, "V")
    F = as_faces(F, V.shape[0], "F")
    if nondegenerate:
        e1 = V[F[:, 1]] - V[F[:, 0]]
        e2 = V[F[:, 2]] - V[F[:, 0]]
        double_area = np.linalg.norm(np.cross(e1, e2), axis=1)
        scale = float(np.sum((V.max(axis=0) - V.min(axis=0)) ** 2))
        small = double_area <= 2 * rtol_area * max(scale, np.finfo(float).tiny)
        if small.any():
            row = int(np.flatnonzero(small)[0])
            raise DDGInputError(
                f"F has {int(small.sum())} face(s) of zero area (collinear vertices); "
                f"first is row {row}: {F[row]}"
            )
    return V, F


def as_points(
    P, name: str = "P", dims: tuple[int, ...] = (2, 3), min_points: int = 2
) -> np.ndarray:
    """Return a polyline / point sample ``P`` as float64 (n, d) with d in ``dims`` and n >= min_points."""
    a = as_vertices(P, name, dim=dims)
    if a.shape[0] < min_points:
        raise DDGInputError(f"{name} needs at least {min_points} points, got {a.shape[0]}")
    return a


def as_vertex_values(f, n_vertices: int, name: str = "f") -> np.ndarray:
    """Return per-vertex values as float64 of shape (n,) or (n, k)."""
    a = _to_array(f, name)
    if a.ndim not in (1, 2) or a.shape[0] != n_vertices:
        raise DDGInputError(
            f"{name} should have one row per vertex, shape ({n_vertices},) or ({n_vertices}, k); got {_describe(a)}"
        )
    if a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    a = np.asarray(a, dtype=np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has NaN or inf entries")
    return a


def as_positive_int(x, name: str, minimum: int = 1) -> int:
    """Return ``x`` as an int >= minimum (bools and non-integral floats are refused)."""
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)):
        raise DDGInputError(f"{name} should be an integer >= {minimum}, got {x!r}")
    if x < minimum:
        raise DDGInputError(f"{name} should be an integer >= {minimum}, got {x}")
    return int(x)


def check_choice(value, name: str, choices) -> str:
    """Return ``value`` if it is one of ``choices``; otherwise say which values are allowed."""
    if value not in choices:
        allowed = ", ".join(repr(c) for c in choices)
        raise DDGInputError(f"{name} must be one of {allowed}; got {value!r}")
    return value
