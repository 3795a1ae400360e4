"""Reading and writing triangle meshes; the kit's example meshes.

:func:`load_mesh` reads OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) and returns
vertex positions and position indices only: texture coordinates, normals, colours and other
properties are skipped. Polygons are split into triangle fans ``(p0, p_j, p_{j+1})``.
:func:`save_mesh` writes OBJ, OFF, PLY and STL. Both are small numpy parsers with no dependency
beyond numpy.

:func:`load_example` gives meshes the kit makes itself (:mod:`ddglib.shapes`) and the few meshes
pyvista's wheel ships; :func:`download_example` fetches well-known public meshes once, checks
their SHA-256 and keeps them in a cache folder.

>>> list_examples()[:3]
['icosphere', 'uv_sphere', 'torus']
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import struct
import sys
import tempfile
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np

from . import shapes
from .validation import DDGInputError, as_mesh

__all__ = [
    "DDGDownloadError",
    "load_mesh",
    "save_mesh",
    "load_example",
    "download_example",
    "list_examples",
    "example_cache_dir",
]


class DDGDownloadError(OSError):
    """Raised when an example mesh cannot be downloaded or its checksum does not match."""


_FORMATS = (".obj", ".off", ".ply", ".stl")


def _suffix(path: Path, what: str) -> str:
    ext = path.suffix.lower()
    if ext not in _FORMATS:
        raise DDGInputError(
            f"{what} {str(path)!r} has extension {ext or '(none)'!r}; supported mesh formats are "
            + ", ".join(_FORMATS)
        )
    return ext


# --------------------------------------------------------------------------------------------
# load
# --------------------------------------------------------------------------------------------


def load_mesh(path) -> tuple[np.ndarray, np.ndarray]:
    """Read a triangle mesh from an OBJ, OFF, PLY or STL file.

    Parameters
    ----------
    path : str or os.PathLike
        File name; the format comes from the extension (``.obj``, ``.off``, ``.ply``, ``.stl``,
        any case).

    Returns
    -------
    V : (n, 3) float64
        Vertex positions, in file order; vertices no face uses are kept (see
        :func:`ddglib.mesh.remove_unreferenced`).
    F : (m, 3) int64
        Triangles, 0-based position indices.

    Raises
    ------
    DDGInputError
        If the file is missing, of an unsupported format, malformed (the message gives the line
        or byte offset), or holds an invalid mesh (an out-of-range index, a face repeating a
        vertex, NaN coordinates).

    Notes
    -----
    OBJ
        ``v x y z [w | r g b]`` lines give positions (extra values ignored); ``f`` lines accept
        ``i``, ``i/t``, ``i//n`` and ``i/t/n`` corners and only ``i`` is used, so texture seams do
        not split the mesh. Indices are 1-based; negative indices count back from the last
        vertex defined before the face line. Other lines (``vt``, ``vn``, ``o``, ``g``, ``l``,
        ``usemtl``, ...) are skipped.
    OFF
        ``OFF`` / ``COFF`` / ``NOFF`` / ``CNOFF`` / ``STOFF`` headers; per-vertex and per-face
        extras (colours, normals) are skipped; ``#`` comments allowed. Binary OFF is not read.
    PLY
        ``ascii``, ``binary_little_endian`` and ``binary_big_endian``; the ``vertex`` element's
        ``x, y, z`` and the ``face`` element's ``vertex_indices`` (or ``vertex_index``) list;
        every other element and property is skipped.
    STL
        ASCII or binary; STL stores each triangle's corners separately, so corners with
        bit-identical coordinates are merged into one vertex (first-appearance order).

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "square.obj")
    >>> with open(path, "w") as fh:
    ...     _ = fh.write("v 0 0 0\\nv 1 0 0\\nv 1 1 0\\nv 0 1 0\\nvt 0 0\\nf 1/1 2/1 3/1 4/1\\n")
    >>> V, F = load_mesh(path)
    >>> V.shape, F.tolist()
    ((4, 3), [[0, 1, 2], [0, 2, 3]])
    """
    if not isinstance(path, (str, os.PathLike)):
        raise DDGInputError(
            f"path should be a file name (str or os.PathLike), got {type(path).__name__}"
        )
    p = Path(path)
    ext = _suffix(p, "path")
    if not p.is_file():
        raise DDGInputError(
            f"mesh file {str(p)!r} does not exist"
            if not p.exists()
            else f"mesh path {str(p)!r} is not a file"
        )
    data = p.read_bytes()
    reader = {".obj": _read_obj, ".off": _read_off, ".ply": _read_ply, ".stl": _read_stl}[ext]
    try:
        V, F = reader(data)
    except DDGInputError as err:
        raise DDGInputError(f"cannot read {p.name}: {err}") from None
    if F.shape[0] == 0:
        raise DDGInputError(f"cannot read {p.name}: the file has no faces")
    try:
        return as_mesh(V, F)
    except DDGInputError as err:
        raise DDGInputError(f"{p.name} holds an invalid mesh: {err}") from None


def _floats(tokens: list[str], what: str) -> np.ndarray:
    try:
        return np.array(tokens, dtype=np.float64)
    except ValueError:
        bad = next(t for t in tokens if not _is_float(t))
        raise DDGInputError(f"{what}: {bad!r} is not a number") from None


def _is_float(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


def _ints(tokens: list[str], what: str) -> np.ndarray:
    try:
        return np.array([int(t) for t in tokens], dtype=np.int64)
    except ValueError:
        bad = next(t for t in tokens if not t.lstrip("+-").isdigit())
        raise DDGInputError(f"{what}: {bad!r} is not an integer index") from None


def _fan(sizes: np.ndarray, flat: np.ndarray) -> np.ndarray:
    """Triangle fans of polygons given by their sizes and concatenated vertex lists."""
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    n_tri = sizes - 2
    poly = np.repeat(np.arange(sizes.size), n_tri)
    j = np.arange(n_tri.sum()) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri) + 1
    s = starts[poly]
    return np.stack([flat[s], flat[s + j], flat[s + j + 1]], axis=1).astype(np.int64)


def _read_obj(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    text = data.decode("utf-8", errors="replace").replace("\\\r\n", " ").replace("\\\n", " ")
    lines = text.splitlines()
    parts = [ln.split() for ln in lines]
    v_rows = [i for i, p in enumerate(parts) if p and p[0] == "v"]
    f_rows = [i for i, p in enumerate(parts) if p and p[0] == "f"]
    if not v_rows:
        raise DDGInputError("no vertex ('v') lines")
    short = [i for i in v_rows if len(parts[i]) < 4]
    if short:
        raise DDGInputError(
            f"line {short[0] + 1}: a 'v' line needs 3 coordinates, got {lines[short[0]]!r}"
        )
    V = _floats([t for i in v_rows for t in parts[i][1:4]], "vertex coordinates").reshape(-1, 3)
    if not f_rows:
        return V, np.zeros((0, 3), dtype=np.int64)
    sizes = np.array([len(parts[i]) - 1 for i in f_rows], dtype=np.int64)
    if (sizes < 3).any():
        k = f_rows[int(np.flatnonzero(sizes < 3)[0])]
        raise DDGInputError(f"line {k + 1}: a face needs at least 3 corners, got {lines[k]!r}")
    corners = [t.split("/", 1)[0] for i in f_rows for t in parts[i][1:]]
    idx = _ints(corners, "face corners")
    # vertices defined before each face line, for negative (relative) indices
    n_before = np.searchsorted(np.asarray(v_rows), np.asarray(f_rows))
    n_before = np.repeat(n_before, sizes)
    if (idx == 0).any():
        k = f_rows[
            int(np.searchsorted(np.cumsum(sizes), np.flatnonzero(idx == 0)[0], side="right"))
        ]
        raise DDGInputError(f"line {k + 1}: OBJ indices start at 1, found index 0 in {lines[k]!r}")
    idx = np.where(idx > 0, idx - 1, n_before + idx)
    if (idx < 0).any():
        k = f_rows[int(np.searchsorted(np.cumsum(sizes), np.flatnonzero(idx < 0)[0], side="right"))]
        raise DDGInputError(
            f"line {k + 1}: negative index reaches before the first vertex: {lines[k]!r}"
        )
    return V, _fan(sizes, idx)


def _strip_comments(text: str) -> list[list[str]]:
    rows = []
    for ln in text.splitlines():
        ln = ln.split("#", 1)[0].split()
        if ln:
            rows.append(ln)
    return rows


def _read_off(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    rows = _strip_comments(data.decode("latin-1"))
    if not rows:
        raise DDGInputError("empty file")
    head = rows[0][0]
    if "OFF" not in head.upper() or head.upper().lstrip("STCNA").upper() != "OFF":
        raise DDGInputError(f"not an OFF file: the first word is {head!r}, expected OFF")
    if len(rows[0]) > 1 and rows[0][1].upper() == "BINARY":
        raise DDGInputError("binary OFF is not supported; convert it to ASCII OFF, OBJ or PLY")
    rest = rows[0][1:]
    start = 1
    if not rest:
        if len(rows) < 2:
            raise DDGInputError("missing the 'n_vertices n_faces n_edges' line")
        rest = rows[1]
        start = 2
    try:
        nv, nf = int(rest[0]), int(rest[1])
    except (ValueError, IndexError):
        raise DDGInputError(
            f"bad counts line {' '.join(rest)!r}; expected 'n_vertices n_faces n_edges'"
        ) from None
    if len(rows) < start + nv + nf:
        raise DDGInputError(
            f"header announces {nv} vertices and {nf} faces, but the file ends after "
            f"{len(rows) - start} data lines"
        )
    vrows = rows[start : start + nv]
    if any(len(r) < 3 for r in vrows):
        raise DDGInputError("a vertex line has fewer than 3 coordinates")
    V = _floats([t for r in vrows for t in r[:3]], "vertex coordinates").reshape(-1, 3)
    frows = rows[start + nv : start + nv + nf]
    try:
        sizes = np.array([int(r[0]) for r in frows], dtype=np.int64)
    except ValueError:
        raise DDGInputError("a face line does not start with its vertex count") from None
    if (sizes < 3).any() or any(len(r) < k + 1 for r, k in zip(frows, sizes.tolist(), strict=True)):
        i = next(
            i
            for i, (r, k) in enumerate(zip(frows, sizes.tolist(), strict=True))
            if k < 3 or len(r) < k + 1
        )
        raise DDGInputError(
            f"face {i} ({' '.join(frows[i])!r}) needs a count >= 3 followed by that many indices"
        )
    idx = _ints(
        [t for r, k in zip(frows, sizes.tolist(), strict=True) for t in r[1 : k + 1]],
        "face indices",
    )
    return V, _fan(sizes, idx)


_PLY_TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}


def _ply_type(name: str) -> str:
    if name not in _PLY_TYPES:
        raise DDGInputError(f"unknown PLY property type {name!r}")
    return _PLY_TYPES[name]


def _read_ply(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise DDGInputError("not a PLY file (no 'ply' magic or no 'end_header')")
    nl = data.find(b"\n", end)
    body_start = len(data) if nl < 0 else nl + 1
    header = data[:end].decode("latin-1").splitlines()
    fmt = None
    elements: list[tuple[str, int, list[tuple]]] = []
    for ln in header[1:]:
        w = ln.split()
        if not w or w[0] in ("comment", "obj_info"):
            continue
        if w[0] == "format":
            fmt = w[1] if len(w) > 1 else None
        elif w[0] == "element":
            if len(w) != 3 or not w[2].isdigit():
                raise DDGInputError(f"bad PLY header line {ln!r}")
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            if not elements:
                raise DDGInputError(f"PLY property before any element: {ln!r}")
            if len(w) == 5 and w[1] == "list":
                elements[-1][2].append(("list", w[4], _ply_type(w[2]), _ply_type(w[3])))
            elif len(w) == 3:
                elements[-1][2].append(("scalar", w[2], _ply_type(w[1])))
            else:
                raise DDGInputError(f"bad PLY header line {ln!r}")
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise DDGInputError(f"unknown PLY format {fmt!r}")
    names = [e[0] for e in elements]
    if "vertex" not in names or "face" not in names:
        raise DDGInputError(f"PLY file needs 'vertex' and 'face' elements, has {names}")
    vprops = [p[1] for p in elements[names.index("vertex")][2]]
    if not {"x", "y", "z"} <= set(vprops):
        raise DDGInputError(f"PLY vertex element needs x, y, z properties, has {vprops}")
    fprops = elements[names.index("face")][2]
    lists = [p for p in fprops if p[0] == "list" and p[1] in ("vertex_indices", "vertex_index")]
    if not lists:
        raise DDGInputError("PLY face element has no 'vertex_indices' list property")
    if fmt == "ascii":
        return _read_ply_ascii(data[body_start:], elements)
    return _read_ply_binary(
        data[body_start:], elements, "<" if fmt == "binary_little_endian" else ">"
    )


def _read_ply_ascii(body: bytes, elements) -> tuple[np.ndarray, np.ndarray]:
    lines = [ln.split() for ln in body.decode("latin-1").splitlines()]
    lines = [ln for ln in lines if ln]
    pos = 0
    V = F = None
    for name, count, props in elements:  # a handful of elements
        rows = lines[pos : pos + count]
        if len(rows) < count:
            raise DDGInputError(
                f"PLY element {name!r} announces {count} rows, the file has {len(rows)}"
            )
        pos += count
        if name == "vertex":
            cols = [p[1] for p in props]
            if any(p[0] == "list" for p in props):
                raise DDGInputError("list properties in the PLY vertex element are not supported")
            if any(len(r) < len(cols) for r in rows):
                raise DDGInputError("a PLY vertex row has fewer values than properties")
            ix = [cols.index(c) for c in "xyz"]
            V = _floats([r[i] for r in rows for i in ix], "PLY vertex coordinates").reshape(-1, 3)
        elif name == "face":
            k = next(
                i
                for i, p in enumerate(props)
                if p[0] == "list" and p[1] in ("vertex_indices", "vertex_index")
            )
            if any(p[0] == "list" for p in props[:k]):
                raise DDGInputError(
                    "PLY face element: lists before vertex_indices are not supported"
                )
            try:
                sizes = np.array([int(r[k]) for r in rows], dtype=np.int64)
            except (ValueError, IndexError):
                raise DDGInputError("a PLY face row does not hold its vertex count") from None
            if (sizes < 3).any() or any(
                len(r) < k + 1 + s for r, s in zip(rows, sizes.tolist(), strict=True)
            ):
                raise DDGInputError(
                    "a PLY face has fewer than 3 vertices or fewer indices than its count"
                )
            idx = _ints(
                [
                    t
                    for r, s in zip(rows, sizes.tolist(), strict=True)
                    for t in r[k + 1 : k + 1 + s]
                ],
                "PLY face indices",
            )
            F = _fan(sizes, idx)
    return V, F


def _read_ply_binary(body: bytes, elements, endian: str) -> tuple[np.ndarray, np.ndarray]:
    pos = 0
    V = F = None
    for name, count, props in elements:  # a handful of elements
        if not any(p[0] == "list" for p in props):
            dt = np.dtype([(p[1], endian + p[2]) for p in props])
            need = dt.itemsize * count
            if pos + need > len(body):
                raise DDGInputError(f"PLY element {name!r} runs past the end of the file")
            rec = np.frombuffer(body, dtype=dt, count=count, offset=pos)
            pos += need
            if name == "vertex":
                V = np.column_stack([rec[c].astype(np.float64) for c in "xyz"])
            continue
        if name == "vertex":
            raise DDGInputError("list properties in the PLY vertex element are not supported")
        rec, sizes, flat, pos = _ply_binary_lists(body, pos, count, props, endian, name)
        if name == "face":
            if sizes is None:
                raise DDGInputError("PLY face element has no 'vertex_indices' list property")
            if (sizes < 3).any():
                raise DDGInputError(
                    f"PLY face {int(np.flatnonzero(sizes < 3)[0])} has fewer than 3 vertices"
                )
            F = _fan(sizes, flat.astype(np.int64))
    return V, F


def _ply_binary_lists(body, pos, count, props, endian, name):
    """Read an element with list properties; fast path when all lists have the same length."""
    target = next(
        (
            i
            for i, p in enumerate(props)
            if p[0] == "list" and p[1] in ("vertex_indices", "vertex_index")
        ),
        None,
    )
    # fast path: guess constant list lengths from the first record
    fields, lengths, off = [], [], pos
    for i, p in enumerate(props):
        if p[0] == "scalar":
            fields.append((f"s{i}", endian + p[2]))
            off += np.dtype(p[2]).itemsize
        else:
            if off + np.dtype(p[2]).itemsize > len(body):
                raise DDGInputError(f"PLY element {name!r} runs past the end of the file")
            k = int(np.frombuffer(body, dtype=endian + p[2], count=1, offset=off)[0])
            fields.append((f"n{i}", endian + p[2]))
            fields.append((f"l{i}", endian + p[3], (k,)))
            lengths.append((i, k))
            off += np.dtype(p[2]).itemsize + k * np.dtype(p[3]).itemsize
    dt = np.dtype(fields)
    if count and pos + dt.itemsize * count <= len(body):
        rec = np.frombuffer(body, dtype=dt, count=count, offset=pos)
        if all(np.all(rec[f"n{i}"] == k) for i, k in lengths):
            sizes = flat = None
            if target is not None:
                k = dict(lengths)[target]
                sizes = np.full(count, k, dtype=np.int64)
                flat = rec[f"l{target}"].reshape(-1)
            return rec, sizes, flat, pos + dt.itemsize * count
    # general path: variable list lengths, record by record
    sizes_l, flat_l = [], []
    for _ in range(count):  # records of an element with polygons of several sizes
        for i, p in enumerate(props):
            if p[0] == "scalar":
                pos += np.dtype(p[2]).itemsize
                continue
            cs, es = np.dtype(p[2]).itemsize, np.dtype(p[3]).itemsize
            if pos + cs > len(body):
                raise DDGInputError(f"PLY element {name!r} runs past the end of the file")
            k = int(np.frombuffer(body, dtype=endian + p[2], count=1, offset=pos)[0])
            pos += cs
            if pos + k * es > len(body):
                raise DDGInputError(f"PLY element {name!r} runs past the end of the file")
            if i == target:
                sizes_l.append(k)
                flat_l.append(np.frombuffer(body, dtype=endian + p[3], count=k, offset=pos))
            pos += k * es
    if target is None:
        return None, None, None, pos
    flat = np.concatenate(flat_l) if flat_l else np.zeros(0, dtype=np.int64)
    return None, np.array(sizes_l, dtype=np.int64), flat, pos


def _read_stl(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    n_bin = struct.unpack("<I", data[80:84])[0] if len(data) >= 84 else -1
    if len(data) >= 84 and len(data) == 84 + 50 * n_bin:
        dt = np.dtype([("n", "<f4", (3,)), ("p", "<f4", (3, 3)), ("attr", "<u2")])
        rec = np.frombuffer(data, dtype=dt, count=n_bin, offset=84)
        P = rec["p"].reshape(-1, 3).astype(np.float64)
    else:
        text = data.decode("latin-1")
        if not text.lstrip().lower().startswith("solid"):
            raise DDGInputError(
                "neither binary STL (size does not match the triangle count) nor ASCII STL"
            )
        words = text.split()
        lower = [w.lower() for w in words]
        at = [i for i, w in enumerate(lower) if w == "vertex"]
        if len(at) % 3:
            raise DDGInputError(f"ASCII STL has {len(at)} 'vertex' lines, not a multiple of 3")
        P = _floats([words[i + k] for i in at for k in (1, 2, 3)], "STL vertex").reshape(-1, 3)
    if P.shape[0] == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    # merge corners with identical coordinates, keeping first-appearance order
    _, first, inv = np.unique(P, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    V = P[first[order]]
    F = rank[inv.ravel()].reshape(-1, 3)
    return V, F.astype(np.int64)


# --------------------------------------------------------------------------------------------
# save
# --------------------------------------------------------------------------------------------


def save_mesh(path, V, F, *, binary: bool = False) -> Path:
    """Write a triangle mesh to an OBJ, OFF, PLY or STL file.

    Parameters
    ----------
    path : str or os.PathLike
        File name; the format comes from the extension. The folder must exist.
    V : array_like, (n, 3)
    F : array_like, (m, 3) int
    binary : bool, default False
        Write binary little-endian PLY / binary STL instead of ASCII (ignored for OBJ and OFF).

    Returns
    -------
    path : pathlib.Path
        The file written.

    Notes
    -----
    ASCII formats write coordinates with 17 significant digits, so :func:`load_mesh` gives back
    exactly the same float64 values; binary PLY stores float64 (``double``) coordinates and int32
    indices. STL stores float32 corners without connectivity; reading it back merges equal
    corners, so unreferenced vertices and vertex order are not preserved.

    Examples
    --------
    >>> import os, tempfile
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> p = save_mesh(os.path.join(tempfile.mkdtemp(), "tri.off"), V, [[0, 1, 2]])
    >>> print(p.read_text())
    OFF
    3 1 0
    0 0 0
    1 0 0
    0 1 0
    3 0 1 2
    <BLANKLINE>
    """
    if not isinstance(path, (str, os.PathLike)):
        raise DDGInputError(
            f"path should be a file name (str or os.PathLike), got {type(path).__name__}"
        )
    p = Path(path)
    ext = _suffix(p, "path")
    if not isinstance(binary, bool):
        raise DDGInputError(f"binary should be True or False, got {binary!r}")
    V, F = as_mesh(V, F)
    if not p.parent.is_dir():
        raise DDGInputError(f"cannot write {str(p)!r}: folder {str(p.parent)!r} does not exist")
    if ext == ".obj":
        text = _rows("v ", V, "%.17g") + _rows("f ", F + 1, "%d")
        p.write_text(text)
    elif ext == ".off":
        p.write_text(
            f"OFF\n{V.shape[0]} {F.shape[0]} 0\n" + _rows("", V, "%.17g") + _rows("3 ", F, "%d")
        )
    elif ext == ".ply":
        fmt = "binary_little_endian" if binary else "ascii"
        header = (
            f"ply\nformat {fmt} 1.0\ncomment written by ddglib\nelement vertex {V.shape[0]}\n"
            "property double x\nproperty double y\nproperty double z\n"
            f"element face {F.shape[0]}\nproperty list uchar int vertex_indices\nend_header\n"
        )
        if binary:
            fdt = np.dtype([("n", "u1"), ("i", "<i4", (3,))])
            frec = np.empty(F.shape[0], dtype=fdt)
            frec["n"] = 3
            frec["i"] = F
            p.write_bytes(header.encode() + V.astype("<f8").tobytes() + frec.tobytes())
        else:
            p.write_text(header + _rows("", V, "%.17g") + _rows("3 ", F, "%d"))
    else:
        P = V[F]
        n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), np.finfo(float).tiny)
        if binary:
            dt = np.dtype([("n", "<f4", (3,)), ("p", "<f4", (3, 3)), ("attr", "<u2")])
            rec = np.zeros(F.shape[0], dtype=dt)
            rec["n"] = n
            rec["p"] = P
            head = b"binary STL written by ddglib".ljust(80, b" ")
            p.write_bytes(head + struct.pack("<I", F.shape[0]) + rec.tobytes())
        else:
            body = np.concatenate([n[:, None, :], P], axis=1).reshape(-1, 12)
            facet = (
                "facet normal %.9g %.9g %.9g\n outer loop\n  vertex %.9g %.9g %.9g\n"
                "  vertex %.9g %.9g %.9g\n  vertex %.9g %.9g %.9g\n endloop\nendfacet\n"
            )
            p.write_text(
                "solid ddglib\n"
                + "".join(facet % tuple(r) for r in body.tolist())
                + "endsolid ddglib\n"
            )
    return p


def _rows(prefix: str, A: np.ndarray, fmt: str) -> str:
    if A.shape[0] == 0:
        return ""
    line = prefix + " ".join([fmt] * A.shape[1]) + "\n"
    return "".join(line % tuple(r) for r in A.tolist())


# --------------------------------------------------------------------------------------------
# examples
# --------------------------------------------------------------------------------------------

_GENERATED = {
    "icosphere": (
        "unit sphere, icosphere(3): 642 vertices, 1280 faces, genus 0",
        lambda: shapes.icosphere(3),
    ),
    "uv_sphere": (
        "unit latitude-longitude sphere, uv_sphere(16, 32), genus 0",
        lambda: shapes.uv_sphere(16, 32),
    ),
    "torus": (
        "ring torus R = 1, r = 0.4, torus(1.0, 0.4, 48, 24), genus 1",
        lambda: shapes.torus(1.0, 0.4, 48, 24),
    ),
    "cylinder": (
        "open cylinder r = 1, h = 1, cylinder(), two boundary loops",
        lambda: shapes.cylinder(),
    ),
    "disk": ("flat unit disk, disk(8), one boundary loop", lambda: shapes.disk(8)),
    "helicoid": (
        "helicoid patch, helicoid(), a minimal surface with one boundary loop",
        lambda: shapes.helicoid(),
    ),
    "catenoid": (
        "catenoid, catenoid(), a minimal surface with two boundary loops",
        lambda: shapes.catenoid(),
    ),
}
for _g in range(5):
    _GENERATED[f"genus-{_g}"] = (
        f"closed surface of genus {_g} by marching cubes, genus_surface({_g}, resolution=12)",
        (lambda g=_g: shapes.genus_surface(g, resolution=12)),
    )

# meshes inside pyvista's wheel (pyvista/examples/*.ply): no download needed
_PYVISTA = {
    "nut": ("nut.ply", "pyvista's nut: closed, genus 1, 523 vertices"),
    "sphere": ("sphere.ply", "pyvista's sphere: closed, genus 0, 422 vertices"),
    "ant": ("ant.ply", "pyvista's ant: 15 closed components"),
    "airplane": ("airplane.ply", "pyvista's airplane: dirty, non-manifold, 7 components"),
}

_COMMON = "https://raw.githubusercontent.com/alecjacobson/common-3d-test-models/8a4f8642acaf43f9cd7b67858a1502e1055ef202/data/"
_DDG = "https://raw.githubusercontent.com/GeometryCollective/ddg-exercises/40ff1b75e3bc9fb0603fcbb9e8de1ee22aa3bc65/input/"
_IGL = "https://raw.githubusercontent.com/libigl/libigl-tutorial-data/c1f9ede366d02e3531ecbaec5e3769312f31cccd/"

# name -> (file name, URL, SHA-256, description and licence as its source states it)
_DOWNLOADS: dict[str, tuple[str, str, str, str]] = {
    "spot": (
        "spot.obj",
        _COMMON + "spot.obj",
        "0738b5e8608fed74e5e8c7aa8dd0af97b4b74f9f6cbf7aac84cd7e40b2e44a75",
        "Keenan Crane's cow Spot: closed, genus 0 (released into the public domain)",
    ),
    "stanford-bunny": (
        "stanford-bunny.obj",
        _COMMON + "stanford-bunny.obj",
        "1eb35d1e21ce99e5ce911353b6be278990713448dd9e8f5c9387f9de39b32205",
        "Stanford bunny scan: 5 holes, 1113 unreferenced vertices (Stanford 3D "
        "Scanning Repository: research use and redistribution, not commercial use)",
    ),
    "kitten": (
        "kitten.obj",
        _DDG + "kitten.obj",
        "811b03b3201da4d2802cf9637df3b743b50161c11007bfde72f5fb536fc85183",
        "kitten: closed, genus 1, well shaped (ddg-exercises repository, MIT)",
    ),
    "double-torus": (
        "double-torus.obj",
        _DDG + "double-torus.obj",
        "402dbb5d712a1b348cb7d6d16dc21f8791af89f88665e8ee837ea13e8684c978",
        "double torus: closed, genus 2 (ddg-exercises repository, MIT)",
    ),
    "camelhead": (
        "camelhead.off",
        _IGL + "camelhead.off",
        "bdafbd6330d698483b7b12945bbeee689a1bf998882e7baa61e00de963afd301",
        "camel head: a disk with one boundary loop, irregular (libigl tutorial data; "
        "no licence stated)",
    ),
    "beetle": (
        "beetle.off",
        _IGL + "beetle.off",
        "aaddee826c2ebec84ab5da51e3fbec47def4909db18cdfd7000d7b5d9c635cf1",
        "VW beetle: genus 0 with 11 boundary loops (libigl tutorial data; no licence stated)",
    ),
}


def _pyvista_examples_dir() -> Path | None:
    """pyvista's installed ``examples`` folder, found without importing pyvista."""
    try:
        spec = importlib.util.find_spec("pyvista")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    d = Path(next(iter(spec.submodule_search_locations))) / "examples"
    return d if d.is_dir() else None


def list_examples(details: bool = False):
    """Names accepted by :func:`load_example`.

    Parameters
    ----------
    details : bool, default False
        Return a dict ``name -> description`` instead of a list of names.

    Returns
    -------
    names : list of str, or dict
        The meshes the kit generates (``icosphere``, ``uv_sphere``, ``torus``, ``cylinder``,
        ``disk``, ``helicoid``, ``catenoid``, ``genus-0`` .. ``genus-4``), the meshes shipped in
        pyvista's wheel when pyvista is installed (``nut``, ``sphere``, ``ant``, ``airplane``)
        and the downloadable meshes (``spot``, ``stanford-bunny``, ``kitten``,
        ``double-torus``, ``camelhead``, ``beetle``), which :func:`load_example` reads once
        :func:`download_example` has put them in the cache.

    Examples
    --------
    >>> "genus-2" in list_examples()
    True
    """
    if not isinstance(details, bool):
        raise DDGInputError(f"details should be True or False, got {details!r}")
    out = {name: desc for name, (desc, _) in _GENERATED.items()}
    if _pyvista_examples_dir() is not None:
        out.update({name: desc for name, (_, desc) in _PYVISTA.items()})
    out.update({name: desc + " [download_example]" for name, (_, _, _, desc) in _DOWNLOADS.items()})
    return out if details else list(out)


def load_example(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Load one of the kit's example meshes by name (see :func:`list_examples`).

    Parameters
    ----------
    name : str
        A generated shape (``"torus"``, ``"genus-3"``, ...), a pyvista wheel mesh (``"nut"``,
        also accepted as ``"nut.ply"``), or a downloadable mesh already in the cache
        (``"spot"``).

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64

    Raises
    ------
    DDGInputError
        For an unknown name (the message lists the known ones), a pyvista mesh when pyvista is
        not installed, or a downloadable mesh not yet downloaded (the message says to call
        :func:`download_example`; nothing is downloaded here).

    Examples
    --------
    >>> V, F = load_example("icosphere")
    >>> V.shape, F.shape
    ((642, 3), (1280, 3))
    """
    if not isinstance(name, str):
        raise DDGInputError(f"name should be a string, got {type(name).__name__}")
    key = name.strip()
    if key in _GENERATED:
        return _GENERATED[key][1]()
    stem = key[:-4] if key.lower().endswith(".ply") else key
    if stem in _PYVISTA:
        d = _pyvista_examples_dir()
        if d is None or not (d / _PYVISTA[stem][0]).is_file():
            raise DDGInputError(
                f"example {name!r} ships inside pyvista, which is not installed: "
                "pip install pyvista"
            )
        return load_mesh(d / _PYVISTA[stem][0])
    stem = Path(key).stem if Path(key).suffix.lower() in _FORMATS else key
    if stem in _DOWNLOADS:
        path = _cache_root(None) / _DOWNLOADS[stem][0]
        if path.is_file() and _sha256(path) == _DOWNLOADS[stem][2]:
            return load_mesh(path)
        raise DDGInputError(
            f"example {name!r} is downloaded on request: run download_example({stem!r}) once "
            f"(needs the internet), then load_example({stem!r}) reads it from {path.parent}"
        )
    known = ", ".join(list_examples())
    raise DDGInputError(f"unknown example {name!r}; known examples: {known}")


def example_cache_dir() -> Path:
    """Folder where :func:`download_example` keeps its files (it is not created here).

    ``$DDGLIB_CACHE_DIR`` if set; otherwise the user cache folder: ``$XDG_CACHE_HOME/ddglib`` or
    ``~/.cache/ddglib`` on Linux, ``~/Library/Caches/ddglib`` on macOS,
    ``%LOCALAPPDATA%\\ddglib\\Cache`` on Windows.

    Examples
    --------
    >>> example_cache_dir().name in ("ddglib", "Cache") or "DDGLIB_CACHE_DIR" in os.environ
    True
    """
    return _cache_root(None)


def _cache_root(cache: str | os.PathLike | None) -> Path:
    if cache is not None:
        return Path(cache).expanduser()
    env = os.environ.get("DDGLIB_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or str(Path.home() / "AppData" / "Local")
        return Path(base) / "ddglib" / "Cache"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "ddglib"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "ddglib"


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def download_example(
    name: str, cache_dir: str | os.PathLike | None = None, *, timeout: float = 60.0
) -> Path:
    """Download a well-known public mesh once, verify its SHA-256 and return its cached path.

    Parameters
    ----------
    name : str
        One of ``spot``, ``stanford-bunny``, ``kitten``, ``double-torus``, ``camelhead``,
        ``beetle`` (see ``list_examples(details=True)`` for sources and licences).
    cache_dir : str or os.PathLike, optional
        Folder to keep the file in; default :func:`example_cache_dir` (``$DDGLIB_CACHE_DIR`` or the
        user cache folder). Created if missing.
    timeout : float, default 60
        Seconds to wait for the server.

    Returns
    -------
    path : pathlib.Path
        The verified file, ready for :func:`load_mesh`.

    Raises
    ------
    DDGInputError
        Unknown name.
    DDGDownloadError
        The server cannot be reached or answers with an error, or the file's SHA-256 differs
        from the recorded one (the partial file is removed, nothing is cached).

    Notes
    -----
    A file already in the cache with the right checksum is returned without touching the
    network; a cached file with a wrong checksum is downloaded again. URLs point at fixed
    commits of their repositories, so their content, and checksum, does not change. The
    download goes to a temporary file in the cache folder and is renamed only once verified.
    To work offline, copy the file into the cache folder under the name the error message
    gives.
    """
    if not isinstance(name, str) or name.strip() not in _DOWNLOADS:
        known = ", ".join(_DOWNLOADS)
        raise DDGInputError(f"unknown downloadable example {name!r}; known: {known}")
    fname, url, sha, _ = _DOWNLOADS[name.strip()]
    if cache_dir is not None and not isinstance(cache_dir, (str, os.PathLike)):
        raise DDGInputError(
            f"cache_dir should be a folder name or None, got {type(cache_dir).__name__}"
        )
    root = _cache_root(cache_dir)
    target = root / fname
    if target.is_file() and _sha256(target) == sha:
        return target
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise DDGDownloadError(f"cannot create the cache folder {str(root)!r}: {err}") from None
    fd, tmp_name = tempfile.mkstemp(prefix=fname + ".", suffix=".part", dir=root)
    tmp = Path(tmp_name)
    try:
        h = hashlib.sha256()
        with os.fdopen(fd, "wb") as out:
            try:
                with urllib.request.urlopen(url, timeout=timeout) as resp:
                    for chunk in iter(lambda: resp.read(1 << 16), b""):
                        out.write(chunk)
                        h.update(chunk)
            except (urllib.error.URLError, OSError, ValueError) as err:
                reason = getattr(err, "reason", err)
                raise DDGDownloadError(
                    f"cannot download {name!r} from {url}: {reason}. Without internet, copy the "
                    f"file there by hand as {str(target)!r}"
                ) from None
        got = h.hexdigest()
        if got != sha:
            raise DDGDownloadError(
                f"checksum mismatch for {name!r} downloaded from {url}: expected SHA-256 {sha}, "
                f"got {got}; the file was not kept"
            )
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()
    return target
