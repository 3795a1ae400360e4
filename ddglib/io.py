"""Reading and writing triangle meshes: OBJ, OFF, PLY and STL.

:func:`load_mesh` reads OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) and returns
vertex positions and position indices only: texture coordinates, normals, colours and other
properties are skipped. Polygons are split into triangle fans ``(p0, p_j, p_{j+1})``.
:func:`save_mesh` writes OBJ, OFF, PLY and STL. Both are small numpy parsers with no dependency
beyond numpy. The kit's example meshes by name are in :mod:`ddglib.examples`.
"""

from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np

from .validation import DDGInputError, as_bool, as_mesh

__all__ = ["load_mesh", "save_mesh"]

#: The file extensions :func:`load_mesh` reads and :func:`save_mesh` writes.
MESH_FORMATS = (".obj", ".off", ".ply", ".stl")


def _suffix(path: Path, what: str) -> str:
    ext = path.suffix.lower()
    if ext not in MESH_FORMATS:
        raise DDGInputError(
            f"{what} {str(path)!r} has extension {ext or '(none)'!r}; supported mesh formats are "
            + ", ".join(MESH_FORMATS)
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
    binary = as_bool(binary, "binary")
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
