"""Tests of ddglib.io: every format and variant, round trips, the real meshes, error paths."""

from __future__ import annotations

import hashlib
import struct
from pathlib import Path

import numpy as np
import pytest
from conftest import REAL_MESHES, load_real_mesh, manifest, shared_mesh_path

from ddglib import DDGInputError
from ddglib.io import load_mesh, save_mesh
from ddglib.mesh import (
    connected_components,
    euler_characteristic,
    genus,
    validate_mesh,
)
from ddglib.shapes import disk, genus_surface, icosphere, torus

TET_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TET_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


def write(tmp_path, name, content):
    p = tmp_path / name
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content)
    return p


# ------------------------------------------------------------------------------------------
# OBJ
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "corner",
    ["{i}", "{i}/{i}", "{i}//{i}", "{i}/{i}/{i}", "{i}/7/9"],
    ids=["v", "v/vt", "v//vn", "v/vt/vn", "v/other"],
)
def test_obj_corner_forms_use_position_index_only(tmp_path, corner):
    lines = ["# a tetrahedron", "o tet", "g group", "s 1"]
    lines += [f"v {x} {y} {z}" for x, y, z in TET_V]
    lines += ["vt 0 0", "vt 1 0", "vn 0 0 1", "usemtl none"]
    lines += ["f " + " ".join(corner.format(i=i + 1) for i in f) for f in TET_F]
    V, F = load_mesh(write(tmp_path, "t.obj", "\n".join(lines) + "\n"))
    np.testing.assert_array_equal(V, TET_V)
    np.testing.assert_array_equal(F, TET_F)
    assert V.dtype == np.float64 and F.dtype == np.int64


def test_obj_polygons_are_fan_triangulated(tmp_path):
    # a pentagon and a quad
    text = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nv 3 0 0\nv 3 1 0\nf 1 2 3 4 5\nf 2 6 7 3\n"
    V, F = load_mesh(write(tmp_path, "p.obj", text))
    assert F.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4], [1, 5, 6], [1, 6, 2]]


def test_obj_negative_indices_are_relative_to_the_vertices_so_far(tmp_path):
    text = (
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"  # the first three vertices
        "v 1 1 0\nf -3 -1 -2\n"  # vertices 2, 4, 3 in 1-based terms
        "f 1/1 -1/2 3/3\n"
    )
    V, F = load_mesh(write(tmp_path, "n.obj", text))
    assert F.tolist() == [[0, 1, 2], [1, 3, 2], [0, 3, 2]]


def test_obj_tolerates_crlf_tabs_continuations_extra_values(tmp_path):
    text = (
        "v\t0 0 0 1.0\r\n"  # homogeneous w
        "v 1 0 0 0.5 0.5 0.5\r\n"  # vertex colour
        "v 0 1 0\r\n"
        "v 0 0 1\r\n"
        "f 1 3 \\\r\n 2\r\n"  # continued line
        "f 1 2 4\r\nf 2 3 4\r\nf 1 4 3\r\n"
    )
    V, F = load_mesh(write(tmp_path, "c.obj", text))
    np.testing.assert_array_equal(V, TET_V)
    np.testing.assert_array_equal(F, TET_F)


def test_spot_is_one_surface_despite_its_texture_indices():
    V, F = load_mesh(shared_mesh_path("spot.obj"))
    assert V.shape == (2930, 3) and F.shape == (5856, 3)
    assert connected_components(F).max() == 0
    assert genus(V, F) == 0


# ------------------------------------------------------------------------------------------
# OFF
# ------------------------------------------------------------------------------------------


def test_off_with_comments_colours_and_polygons(tmp_path):
    text = (
        "COFF\n# comment line\n5 2 0\n"
        "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 9\n2 2 2 1 1 1 1\n"
        "4 0 1 2 3 0.5 0.5 0.5  # a quad with a colour\n3 1 4 2\n"
    )
    V, F = load_mesh(write(tmp_path, "c.off", text))
    assert V.shape == (5, 3)
    np.testing.assert_array_equal(V[2], [1, 1, 0])
    assert F.tolist() == [[0, 1, 2], [0, 2, 3], [1, 4, 2]]


def test_off_counts_on_the_header_line(tmp_path):
    text = "OFF 4 4 6\n" + "".join(f"{x} {y} {z}\n" for x, y, z in TET_V)
    text += "".join(f"3 {a} {b} {c}\n" for a, b, c in TET_F)
    V, F = load_mesh(write(tmp_path, "h.OFF", text))
    np.testing.assert_array_equal(F, TET_F)


# ------------------------------------------------------------------------------------------
# PLY
# ------------------------------------------------------------------------------------------


def _ply_header(fmt, nv, nf, extra_vertex=(), extra_face_after=(), extra_elements=""):
    h = f"ply\nformat {fmt} 1.0\ncomment test\nelement vertex {nv}\n"
    h += "property float x\nproperty float y\nproperty float z\n"
    h += "".join(f"property {t} {n}\n" for t, n in extra_vertex)
    h += f"element face {nf}\nproperty list uchar int vertex_indices\n"
    h += "".join(f"property {t} {n}\n" for t, n in extra_face_after)
    return h + extra_elements + "end_header\n"


def test_ply_ascii_with_extra_properties_and_elements(tmp_path):
    h = _ply_header(
        "ascii",
        4,
        4,
        extra_vertex=[("float", "nx"), ("uchar", "red")],
        extra_face_after=[("uchar", "red")],
        extra_elements="element edge 1\nproperty int vertex1\nproperty int vertex2\n",
    )
    body = "".join(f"{x} {y} {z} 0.5 200\n" for x, y, z in TET_V)
    body += "".join(f"3 {a} {b} {c} 7\n" for a, b, c in TET_F)
    body += "0 1\n"
    V, F = load_mesh(write(tmp_path, "a.ply", h + body))
    np.testing.assert_array_equal(V, TET_V)
    np.testing.assert_array_equal(F, TET_F)


@pytest.mark.parametrize("endian,fmt", [("<", "binary_little_endian"), (">", "binary_big_endian")])
def test_ply_binary_both_endians(tmp_path, endian, fmt):
    h = _ply_header(
        fmt, 4, 4, extra_vertex=[("double", "quality")], extra_face_after=[("ushort", "flags")]
    )
    vdt = np.dtype(
        [("x", endian + "f4"), ("y", endian + "f4"), ("z", endian + "f4"), ("q", endian + "f8")]
    )
    vrec = np.zeros(4, vdt)
    vrec["x"], vrec["y"], vrec["z"] = TET_V.T
    fdt = np.dtype([("n", "u1"), ("i", endian + "i4", (3,)), ("flags", endian + "u2")])
    frec = np.zeros(4, fdt)
    frec["n"] = 3
    frec["i"] = TET_F
    V, F = load_mesh(write(tmp_path, "b.ply", h.encode() + vrec.tobytes() + frec.tobytes()))
    np.testing.assert_array_equal(V, TET_V)
    np.testing.assert_array_equal(F, TET_F)


def test_ply_binary_mixed_polygon_sizes_take_the_general_path(tmp_path):
    h = _ply_header(
        "binary_little_endian",
        5,
        2,
        extra_elements="element note 2\nproperty list uchar uchar text\n",
    )
    V0 = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0]], dtype="<f4")
    faces = struct.pack("<B4i", 4, 0, 1, 2, 3) + struct.pack("<B3i", 3, 1, 4, 2)
    notes = struct.pack("<B2B", 2, 65, 66) + struct.pack("<B", 0)
    V, F = load_mesh(write(tmp_path, "m.ply", h.encode() + V0.tobytes() + faces + notes))
    np.testing.assert_array_equal(V, V0.astype(float))
    assert F.tolist() == [[0, 1, 2], [0, 2, 3], [1, 4, 2]]


def test_pyvista_binary_plys_match_libigl():
    igl = pytest.importorskip("igl")
    d = Path(pytest.importorskip("pyvista").__file__).parent / "examples"
    for name in ("nut.ply", "sphere.ply", "ant.ply"):
        V, F = load_mesh(d / name)
        Vi, Fi = igl.read_triangle_mesh(str(d / name))
        np.testing.assert_allclose(V, Vi, rtol=0, atol=0)
        np.testing.assert_array_equal(F, Fi)


# ------------------------------------------------------------------------------------------
# STL
# ------------------------------------------------------------------------------------------


def test_stl_ascii_and_binary_weld_shared_corners(tmp_path):
    V0, F0 = icosphere(1)
    for binary in (False, True):
        p = save_mesh(tmp_path / f"s{int(binary)}.stl", V0, F0, binary=binary)
        V, F = load_mesh(p)
        assert V.shape == V0.shape and F.shape == F0.shape
        # same triangles, float32 corners, vertices renumbered by first appearance
        np.testing.assert_allclose(V[F], V0[F0], rtol=0, atol=1e-6)
        assert euler_characteristic(V, F) == 2
        validate_mesh(V, F, manifold=True)


def test_stl_ascii_by_hand(tmp_path):
    text = "solid t\n"
    for f in TET_F:
        text += " facet normal 0 0 0\n  outer loop\n"
        text += "".join(f"   vertex {x} {y} {z}\n" for x, y, z in TET_V[f])
        text += "  endloop\n endfacet\n"
    text += "endsolid t\n"
    V, F = load_mesh(write(tmp_path, "t.STL", text))
    np.testing.assert_array_equal(V[F], TET_V[TET_F])
    assert V.shape == (4, 3)


# ------------------------------------------------------------------------------------------
# round trips
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "ext,binary", [(".obj", False), (".off", False), (".ply", False), (".ply", True)]
)
@pytest.mark.parametrize("shape", ["torus", "genus-2", "disk", "unreferenced"])
def test_round_trip_is_exact(tmp_path, ext, binary, shape):
    if shape == "torus":
        V, F = torus(1.0, 0.3, 12, 8)
    elif shape == "genus-2":
        V, F = genus_surface(2, resolution=8)
    elif shape == "disk":
        V, F = disk(3)
        V = V * np.pi  # digits that need all 17
    else:
        V = np.vstack([TET_V, [[1e-300, -1e300, 1 / 3]]])
        F = TET_F
    p = save_mesh(tmp_path / f"m{ext}", V, F, binary=binary)
    assert isinstance(p, Path) and p.is_file()
    V2, F2 = load_mesh(p)
    np.testing.assert_array_equal(V2, V)
    np.testing.assert_array_equal(F2, F)


def test_save_accepts_lists_and_returns_the_path(tmp_path):
    p = save_mesh(str(tmp_path / "t.obj"), TET_V.tolist(), TET_F.tolist())
    assert p == tmp_path / "t.obj"
    assert p.read_text().splitlines()[4] == "f 1 3 2"


# ------------------------------------------------------------------------------------------
# the real meshes
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", REAL_MESHES)
def test_real_meshes_load_with_manifest_counts(name):
    row = manifest()[name]
    V, F = load_real_mesh(name)
    assert V.shape == (int(row["V_file"]), 3)
    assert F.shape == (int(row["F"]), 3)
    assert V.dtype == np.float64 and F.dtype == np.int64


@pytest.mark.parametrize("name", REAL_MESHES)
def test_real_meshes_agree_with_libigl_reader(name):
    igl = pytest.importorskip("igl")
    V, F = load_real_mesh(name)
    Vi, Fi = igl.read_triangle_mesh(str(shared_mesh_path(name)))
    # OBJ / OFF text: both parse doubles, so the positions agree to rounding. ASCII PLY declaring
    # float32 properties: libigl rounds each value to float32, we keep the decimal text as a
    # double (e.g. 896.994 vs 896.9940185546875), a relative difference below 2**-24.
    rtol = 1e-7 if name.endswith(".ply") else 1e-12
    np.testing.assert_allclose(V, Vi, rtol=rtol, atol=0)
    np.testing.assert_array_equal(F, Fi)


@pytest.mark.parametrize("name", REAL_MESHES)
def test_real_mesh_checksums_match_manifest(name):
    row = manifest()[name]
    digest = hashlib.sha256(shared_mesh_path(name).read_bytes()).hexdigest()
    assert digest == row["sha256"]


@pytest.mark.parametrize("name", ["double-torus.obj", "airplane.ply"])
def test_real_mesh_round_trip_through_every_format(tmp_path, name):
    V, F = load_real_mesh(name)
    for ext in (".obj", ".off", ".ply"):
        V2, F2 = load_mesh(save_mesh(tmp_path / f"r{ext}", V, F))
        np.testing.assert_array_equal(V2, V)
        np.testing.assert_array_equal(F2, F)


# ------------------------------------------------------------------------------------------
# error paths of load_mesh and save_mesh
# ------------------------------------------------------------------------------------------

_TET_OBJ_V = "".join(f"v {x} {y} {z}\n" for x, y, z in TET_V)


@pytest.mark.parametrize(
    "name,content,match",
    [
        ("a.obj", _TET_OBJ_V + "f 0 1 2\n", "indices start at 1, found index 0"),
        (
            "a.obj",
            _TET_OBJ_V + "f 1 2 9\n",
            "invalid mesh: F holds vertex index 8, but V has only 4",
        ),
        ("a.obj", _TET_OBJ_V + "f 1 2 -5\n", "negative index reaches before the first vertex"),
        ("a.obj", _TET_OBJ_V + "f 1 2\n", "line 5: a face needs at least 3 corners"),
        ("a.obj", _TET_OBJ_V + "f 1 2 x\n", "'x' is not an integer index"),
        ("a.obj", _TET_OBJ_V + "f 1 2 2\n", "degenerate"),
        ("a.obj", "v 0 0\nf 1 1 1\n", "line 1: a 'v' line needs 3 coordinates"),
        ("a.obj", "v 0 0 zero\n", "'zero' is not a number"),
        ("a.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN"),
        ("a.obj", "# nothing\n", "no vertex"),
        ("a.obj", _TET_OBJ_V, "the file has no faces"),
        ("a.off", "", "empty file"),
        ("a.off", "PLY\n3 1 0\n", "not an OFF file"),
        ("a.off", "OFF BINARY\n", "binary OFF is not supported"),
        ("a.off", "OFF\n", "missing the"),
        ("a.off", "OFF\nthree 1 0\n", "bad counts line"),
        ("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "announces 3 vertices and 1 faces"),
        ("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n3 0 1 2\n", "fewer than 3 coordinates"),
        ("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "needs a count >= 3"),
        ("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "needs a count >= 3"),
        (
            "a.off",
            "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nx 0 1 2\n",
            "does not start with its vertex count",
        ),
        ("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "holds vertex index 3"),
        ("a.ply", "ply\nformat ascii 1.0\n", "no 'end_header'"),
        ("a.ply", "plyformat\nend_header\n", "unknown PLY format"),
        (
            "a.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n",
            "needs 'vertex' and 'face'",
        ),
        (
            "a.ply",
            "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
            "property before any element",
        ),
        (
            "a.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
            "unknown PLY property type 'quad'",
        ),
        ("a.ply", "ply\nformat ascii 1.0\nelement vertex x\nend_header\n", "bad PLY header line"),
        (
            "a.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float\nend_header\n",
            "bad PLY header line",
        ),
        (
            "a.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n",
            "needs x, y, z",
        ),
        (
            "a.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty uchar flags\nend_header\n",
            "no 'vertex_indices'",
        ),
        (
            "a.ply",
            _ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n",
            "announces 3 rows, the file has 2",
        ),
        (
            "a.ply",
            _ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
            "fewer than 3 vertices",
        ),
        (
            "a.ply",
            _ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1\n3 0 1 2\n",
            "fewer values than properties",
        ),
        (
            "a.ply",
            _ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\nx 0 1 2\n",
            "does not hold its vertex count",
        ),
        (
            "a.ply",
            _ply_header("binary_little_endian", 3, 1).encode() + b"\0" * 20,
            "runs past the end",
        ),
        (
            "a.ply",
            _ply_header("binary_little_endian", 3, 1).encode() + b"\0" * 36 + b"\x03" + b"\0" * 4,
            "runs past the end",
        ),
        (
            "a.ply",
            _ply_header("binary_little_endian", 3, 1).encode() + b"\0" * 36 + b"\x02" + b"\0" * 8,
            "fewer than 3",
        ),
        ("a.stl", "not an stl at all", "neither binary STL"),
        (
            "a.stl",
            "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
            "endloop\nendfacet\n",
            "not a multiple of 3",
        ),
    ],
)
def test_load_mesh_errors(tmp_path, name, content, match):
    p = write(tmp_path, name, content)
    with pytest.raises(DDGInputError, match=match) as info:
        load_mesh(p)
    assert name in str(info.value)  # every message names the file


def test_load_mesh_path_errors(tmp_path):
    with pytest.raises(DDGInputError, match="does not exist"):
        load_mesh(tmp_path / "missing.obj")
    (tmp_path / "dir.obj").mkdir()
    with pytest.raises(DDGInputError, match="is not a file"):
        load_mesh(tmp_path / "dir.obj")
    with pytest.raises(DDGInputError, match=r"extension '\.vtk'; supported mesh formats are \.obj"):
        load_mesh(tmp_path / "m.vtk")
    with pytest.raises(DDGInputError, match=r"extension '\(none\)'"):
        load_mesh(tmp_path / "m")
    with pytest.raises(DDGInputError, match="path should be a file name"):
        load_mesh(3)


def test_save_mesh_errors(tmp_path):
    with pytest.raises(DDGInputError, match=r"extension '\.xyz'"):
        save_mesh(tmp_path / "m.xyz", TET_V, TET_F)
    with pytest.raises(DDGInputError, match="folder .* does not exist"):
        save_mesh(tmp_path / "no" / "m.obj", TET_V, TET_F)
    with pytest.raises(DDGInputError, match=r"V should have shape \(n, 3\)"):
        save_mesh(tmp_path / "m.obj", TET_V[:, :2], TET_F)
    with pytest.raises(DDGInputError, match="holds vertex index 4"):
        save_mesh(tmp_path / "m.obj", TET_V, TET_F + 1)
    with pytest.raises(DDGInputError, match="binary should be True or False"):
        save_mesh(tmp_path / "m.ply", TET_V, TET_F, binary=1)
    with pytest.raises(DDGInputError, match="path should be a file name"):
        save_mesh(None, TET_V, TET_F)
    assert not any(tmp_path.iterdir())
