"""Tests of ddglib.mesh: hand-made meshes, procedural shapes, the real meshes, libigl, errors."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REAL_MESHES, load_real_mesh, manifest

from ddglib import DDGInputError
from ddglib.mesh import (
    boundary_edges,
    boundary_loops,
    boundary_vertex_mask,
    connected_components,
    edges,
    euler_characteristic,
    genus,
    remove_unreferenced,
    require_disk,
    require_manifold,
    validate_mesh,
)
from ddglib.shapes import cylinder, disk, genus_surface, helicoid, icosphere, torus, uv_sphere

# ------------------------------------------------------------------------------------------
# small meshes derived by hand
# ------------------------------------------------------------------------------------------

TRI_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
TRI_F = np.array([[0, 1, 2]])

TET_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TET_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])  # outward


def cube():
    V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
    # vertex index = 4x + 2y + z; two outward triangles per side
    quads = [
        [0, 1, 3, 2],  # x = 0
        [4, 6, 7, 5],  # x = 1
        [0, 4, 5, 1],  # y = 0
        [2, 3, 7, 6],  # y = 1
        [0, 2, 6, 4],  # z = 0
        [1, 5, 7, 3],  # z = 1
    ]
    F = np.array([[q[0], q[1], q[2]] for q in quads] + [[q[0], q[2], q[3]] for q in quads])
    return V, F


def mobius(n=8):
    """Mobius strip: a band of n quads whose ends are glued with a half twist."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    V = np.concatenate(
        [
            np.column_stack([np.cos(t), np.sin(t), -0.2 + 0 * t]),
            np.column_stack([np.cos(t), np.sin(t), 0.2 + 0 * t]),
        ]
    )
    F = []
    for i in range(n):  # building a test mesh, not library code
        a, b = i, n + i
        if i < n - 1:
            c, d = i + 1, n + i + 1
        else:
            c, d = n, 0  # the twist: bottom meets top
        F += [[a, c, d], [a, d, b]]
    return V, np.array(F)


def test_triangle_by_hand():
    assert edges(TRI_F).tolist() == [[0, 1], [0, 2], [1, 2]]
    assert boundary_edges(TRI_F).tolist() == [[0, 1], [2, 0], [1, 2]]
    assert boundary_vertex_mask(TRI_F, 4).tolist() == [True, True, True, False]
    loops = boundary_loops(TRI_F)
    assert len(loops) == 1 and loops[0].tolist() == [0, 1, 2]
    assert loops[0].dtype == np.int64
    assert euler_characteristic(TRI_V, TRI_F) == 1
    assert genus(TRI_V, TRI_F) == 0
    assert connected_components(TRI_F).tolist() == [0]
    V, F = require_disk(TRI_V, TRI_F)
    assert V.dtype == np.float64 and F.dtype == np.int64


def test_tetrahedron_by_hand():
    E = edges(TET_F)
    assert E.shape == (6, 2) and E.dtype == np.int64
    assert np.all(E[:, 0] < E[:, 1])
    assert boundary_edges(TET_F).shape == (0, 2)
    assert not boundary_vertex_mask(TET_F, 4).any()
    assert boundary_loops(TET_F) == []
    assert euler_characteristic(TET_V, TET_F) == 2
    assert genus(TET_V, TET_F) == 0
    validate_mesh(TET_V, TET_F, manifold=True)


def test_cube_by_hand():
    V, F = cube()
    # outward orientation (positive signed volume 1), 8 - 18 + 12 = 2
    P = V[F]
    vol = np.einsum("ij,ij->i", P[:, 0], np.cross(P[:, 1], P[:, 2])).sum() / 6
    np.testing.assert_allclose(vol, 1.0, rtol=1e-14)
    assert edges(F).shape == (18, 2)
    assert euler_characteristic(V, F) == 2 and genus(V, F) == 0
    require_manifold(V, F)


def test_square_loop_is_ordered_and_ccw():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    F = np.array([[0, 1, 2], [0, 2, 3]])
    assert [loop.tolist() for loop in boundary_loops(F)] == [[0, 1, 2, 3]]
    # the reversed surface walks its boundary the other way
    assert [loop.tolist() for loop in boundary_loops(F[:, ::-1])] == [[0, 3, 2, 1]]
    require_disk(V, F)


def test_boundary_edges_directed_like_their_faces():
    V, F = disk(3)
    B = boundary_edges(F)
    he = set(map(tuple, np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]).tolist()))
    assert all(tuple(e) in he for e in B.tolist())
    # counter-clockwise around the disk (normal +z): cross(p_a, p_b) > 0
    a, b = V[B[:, 0]], V[B[:, 1]]
    assert np.all(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0] > 0)


def test_disk_loop_is_the_outer_ring_counter_clockwise():
    V, F = disk(4, 20)
    (loop,) = boundary_loops(F)
    n = V.shape[0]
    np.testing.assert_array_equal(loop, np.arange(n - 20, n))


def test_cylinder_two_loops_and_annulus_rules():
    V, F = cylinder(1.0, 2.0, 12, 3)
    loops = boundary_loops(F)
    assert len(loops) == 2 and [loop.size for loop in loops] == [12, 12]
    z = sorted(float(V[loop, 2].mean()) for loop in loops)
    np.testing.assert_allclose(z, [-1.0, 1.0], atol=1e-14)
    assert euler_characteristic(V, F) == 0 and genus(V, F) == 0
    with pytest.raises(DDGInputError, match="several boundary loops"):
        require_disk(V, F)


def test_loops_survive_flipped_faces():
    V, F = disk(5)
    ref = boundary_loops(F)
    G = F.copy()
    flip = [0, 7, 40, len(F) - 1, len(F) - 3]  # some of them touch the boundary
    G[flip] = G[flip][:, ::-1]
    got = boundary_loops(G)
    assert len(got) == 1
    np.testing.assert_array_equal(got[0], ref[0])
    assert genus(V, G) == 0  # orientable: flipped faces do not change the genus
    with pytest.raises(DDGInputError, match="not consistently oriented"):
        validate_mesh(V, G, manifold=True)


def test_loops_on_beetle_with_flipped_faces():
    V, F = load_real_mesh("beetle.off")
    ref = boundary_loops(F)
    rng = np.random.default_rng(0)
    G = F.copy()
    flip = rng.choice(len(F), 200, replace=False)
    G[flip] = G[flip][:, ::-1]
    got = boundary_loops(G)
    assert len(got) == len(ref) == 11
    for a, b in zip(got, ref, strict=True):
        np.testing.assert_array_equal(a, b)


def test_torus_with_a_hole_has_genus_one():
    V, F = torus(1.0, 0.3, 16, 8)
    assert genus(V, F) == 1 and euler_characteristic(V, F) == 0
    with pytest.raises(DDGInputError, match="no boundary"):
        require_disk(V, F)
    holed = F[1:]
    assert len(boundary_loops(holed)) == 1
    assert genus(V, holed) == 1 and euler_characteristic(V, holed) == -1
    with pytest.raises(DDGInputError, match="genus 1 > 0"):
        require_disk(V, holed)


def test_two_components():
    V = np.vstack([TET_V, TET_V + 5.0])
    F = np.vstack([TET_F, TET_F + 4])
    labels = connected_components(F)
    assert labels.dtype == np.int64
    assert labels.tolist() == [0] * 4 + [1] * 4
    # numbered by first appearance
    assert connected_components(F[::-1]).tolist() == [0] * 4 + [1] * 4
    assert euler_characteristic(V, F) == 4
    with pytest.raises(DDGInputError, match="2 connected components"):
        genus(V, F)
    with pytest.raises(DDGInputError, match="2 connected components"):
        require_disk(V, np.vstack([TRI_F, TRI_F + 4]))
    # the per-component rule the error message suggests
    assert [genus(V, F[labels == c]) for c in range(labels.max() + 1)] == [0, 0]


def test_bowtie_is_not_vertex_manifold():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]])
    F = np.array([[0, 1, 2], [0, 3, 4]])
    with pytest.raises(
        DDGInputError, match=r"not vertex-manifold: 1 vertex\(es\).*vertex 0, with 2 separate fans"
    ):
        validate_mesh(V, F, manifold=True)
    validate_mesh(V, F)  # without manifold=True the bowtie is a valid array pair
    assert connected_components(F).tolist() == [0, 1]  # faces sharing only a vertex
    # the pinched boundary is one loop, an Euler circuit through vertex 0 twice
    (loop,) = boundary_loops(F)
    assert loop.size == 6 and np.sum(loop == 0) == 2
    assert sorted(loop.tolist()) == [0, 0, 1, 2, 3, 4]


def test_two_cones_sharing_a_vertex_are_not_vertex_manifold():
    V = np.vstack([TET_V, TET_V[1:] * -1.0])
    F = np.vstack([TET_F, np.where(TET_F == 0, 0, TET_F + 3)[:, ::-1]])
    with pytest.raises(DDGInputError, match="vertex 0, with 2 separate fans"):
        require_manifold(V, F)


def test_book_of_three_pages_is_not_edge_manifold():
    V = np.array([[0.0, 0, 0], [0, 0, 1], [1, 0, 0], [0, 1, 0], [-1, 0, 0]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(DDGInputError, match=r"edge \(0, 1\), shared by 3 faces \[0, 1, 2\]"):
        validate_mesh(V, F, manifold=True)
    with pytest.raises(DDGInputError, match="not edge-manifold"):
        genus(V, F)
    # its boundary graph has two odd vertices: an open Euler path from 0 to 1
    (path,) = boundary_loops(F)
    assert path.size == 7 and {int(path[0]), int(path[-1])} == {0, 1}


def test_boundary_that_is_no_path_raises():
    # two books glued at vertex 2: four odd-degree boundary vertices in one component
    F = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4], [2, 5, 6], [2, 5, 7], [2, 5, 8]])
    with pytest.raises(DDGInputError, match="do not form a loop"):
        boundary_loops(F)


def test_mobius_strip_is_not_orientable():
    V, F = mobius()
    assert euler_characteristic(V, F) == 0
    assert len(boundary_loops(F)) == 1  # a Mobius strip has one boundary curve
    with pytest.raises(DDGInputError, match="not orientable"):
        genus(V, F)
    with pytest.raises(DDGInputError, match="not consistently oriented"):
        validate_mesh(V, F, manifold=True)


def test_flipped_face_message_names_the_edge_and_faces():
    F = TET_F.copy()
    F[2] = F[2, ::-1]
    with pytest.raises(DDGInputError, match=r"3 interior edge\(s\).*in faces \[\d, \d\]"):
        validate_mesh(TET_V, F, manifold=True)


def test_remove_unreferenced():
    V = np.vstack([[[7.0, 7, 7]], TET_V, [[8.0, 8, 8]]])
    F = TET_F + 1
    V2, F2 = remove_unreferenced(V, F)
    np.testing.assert_array_equal(V2, TET_V)
    np.testing.assert_array_equal(F2, TET_F)
    assert F2.dtype == np.int64
    # nothing to remove: unchanged
    V3, F3 = remove_unreferenced(TET_V, TET_F)
    np.testing.assert_array_equal(V3, TET_V)
    np.testing.assert_array_equal(F3, TET_F)
    # unreferenced vertices do not count in chi
    assert euler_characteristic(V, F) == 2


# ------------------------------------------------------------------------------------------
# procedural shapes: known topology
# ------------------------------------------------------------------------------------------

SHAPES = {
    "icosphere": (lambda: icosphere(2), 2, 0, 0),
    "uv_sphere": (lambda: uv_sphere(8, 12), 2, 0, 0),
    "torus": (lambda: torus(1.0, 0.4, 24, 12), 0, 0, 1),
    "cylinder": (lambda: cylinder(), 0, 2, 0),
    "disk": (lambda: disk(), 1, 1, 0),
    "helicoid": (lambda: helicoid(n_u=4, n_v=16), 1, 1, 0),
    **{
        f"genus-{g}": ((lambda g=g: genus_surface(g, resolution=8)), 2 - 2 * g, 0, g)
        for g in range(5)
    },
}


@pytest.mark.parametrize("name", list(SHAPES))
def test_shape_topology(name):
    make, chi, b, g = SHAPES[name]
    V, F = make()
    require_manifold(V, F)
    assert euler_characteristic(V, F) == chi
    assert len(boundary_loops(F)) == b
    assert genus(V, F) == g
    assert connected_components(F).max() == 0
    assert boundary_vertex_mask(F, V.shape[0]).sum() == sum(loop.size for loop in boundary_loops(F))
    # each loop is a closed chain of boundary edges
    E = {tuple(e) for e in np.sort(boundary_edges(F), axis=1).tolist()}
    for loop in boundary_loops(F):
        steps = np.sort(np.column_stack([loop, np.roll(loop, -1)]), axis=1)
        assert {tuple(s) for s in steps.tolist()} <= E
    if name in ("disk", "helicoid"):
        require_disk(V, F)


def test_handshake_identities_on_closed_shapes():
    for g in range(3):
        V, F = genus_surface(g, resolution=8)
        assert 2 * edges(F).shape[0] == 3 * F.shape[0]


# ------------------------------------------------------------------------------------------
# the real meshes: agreement with MANIFEST.tsv
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", REAL_MESHES)
def test_real_mesh_topology_matches_manifest(name):
    row = manifest()[name]
    V, F = load_real_mesh(name)
    assert V.shape[0] == int(row["V_file"]) and F.shape[0] == int(row["F"])
    assert edges(F).shape[0] == int(row["E"])
    assert euler_characteristic(V, F) == int(row["chi"])
    assert len(boundary_loops(F)) == int(row["boundary_loops"])
    assert connected_components(F).max() + 1 == int(row["components"])
    assert boundary_edges(F).shape[0] == int(row["boundary_edges"])
    assert boundary_vertex_mask(F, V.shape[0]).sum() == int(row["boundary_vertices"])
    V2, _ = remove_unreferenced(V, F)
    assert V2.shape[0] == int(row["V_ref"])
    if name == "airplane.ply":
        return
    assert genus(V, F) == int(row["genus"])
    validate_mesh(V, F, manifold=True)


def test_real_mesh_fixture_is_manifold(real_mesh):
    name, V, F = real_mesh
    require_manifold(V, F)
    chi = euler_characteristic(V, F)
    assert chi == 2 - 2 * genus(V, F) - len(boundary_loops(F))


def test_airplane_is_rejected_with_the_non_manifold_edge():
    V, F = load_real_mesh("airplane.ply")
    with pytest.raises(
        DDGInputError,
        match=r"not edge-manifold: 1 edge\(s\).*edge \(1002, 1003\), shared by 3 faces",
    ):
        validate_mesh(V, F, manifold=True)
    with pytest.raises(DDGInputError, match="not edge-manifold"):
        require_disk(V, F)
    with pytest.raises(DDGInputError, match="not edge-manifold"):
        genus(V, F)
    # loops: 10 boundary-graph components (libigl's boundary_loop_all splits pinched ones, 35)
    loops = boundary_loops(F)
    assert len(loops) == 10 and sum(loop.size for loop in loops) >= 217


def test_airplane_components_after_removing_the_third_face():
    """Without the non-manifold edge the vertex-manifold check is the one that fires."""
    V, F = load_real_mesh("airplane.ply")
    G = np.delete(F, 1913, axis=0)
    with pytest.raises(
        DDGInputError, match=r"not vertex-manifold: 7 vertex\(es\).*first is vertex 62,"
    ):
        validate_mesh(V, G, manifold=True)
    igl = pytest.importorskip("igl")
    used = np.bincount(G.ravel(), minlength=V.shape[0]) > 0
    bad = np.flatnonzero(~np.asarray(igl.is_vertex_manifold(G)) & used)
    assert bad.tolist() == [62, 417, 541, 629, 1003, 1128, 1216]


def test_camelhead_is_a_disk_and_the_others_are_not():
    V, F = load_real_mesh("camelhead.off")
    require_disk(V, F)
    V, F = load_real_mesh("beetle.off")
    with pytest.raises(DDGInputError, match=r"several boundary loops \(11"):
        require_disk(V, F)
    V, F = load_real_mesh("kitten.obj")
    with pytest.raises(DDGInputError, match="no boundary .*genus 1"):
        require_disk(V, F)


# ------------------------------------------------------------------------------------------
# libigl cross-checks (same quantities, computed independently)
# ------------------------------------------------------------------------------------------


def _cyclic_equal(a, b):
    """Same cycle up to rotation and direction."""
    if a.size != b.size or set(a.tolist()) != set(b.tolist()):
        return False
    k = int(np.flatnonzero(b == a[0])[0])
    r = np.roll(b, -k)
    return np.array_equal(r, a) or np.array_equal(np.roll(r[::-1], 1), a)


@pytest.mark.parametrize("name", ["camelhead.off", "beetle.off", "stanford-bunny.obj"])
def test_loops_match_libigl(name):
    igl = pytest.importorskip("igl")
    V, F = load_real_mesh(name)
    ours = boundary_loops(F)
    theirs = [np.asarray(loop) for loop in igl.boundary_loop_all(F)]
    assert len(ours) == len(theirs)
    for a in ours:
        assert any(_cyclic_equal(a, b) for b in theirs)
    # libigl's boundary_loop returns the longest loop; ours come longest first
    assert _cyclic_equal(ours[0], np.asarray(igl.boundary_loop(F)))


def test_edges_components_and_checks_match_libigl(real_mesh):
    igl = pytest.importorskip("igl")
    name, V, F = real_mesh
    E = edges(F)
    Ei = np.asarray(igl.edges(F))
    Ei = np.unique(np.sort(Ei, axis=1), axis=0)
    np.testing.assert_array_equal(E, Ei)
    ours = connected_components(F)
    theirs = np.asarray(igl.facet_components(F)[1]).ravel()
    # same partition: a one-to-one map between labels
    pairs = np.unique(np.column_stack([ours, theirs]), axis=0)
    assert pairs.shape[0] == ours.max() + 1 == theirs.max() + 1
    assert igl.is_edge_manifold(F)[0]
    V2, F2 = remove_unreferenced(V, F)
    assert igl.euler_characteristic(F2) == euler_characteristic(V, F)


def test_airplane_components_match_libigl():
    igl = pytest.importorskip("igl")
    V, F = load_real_mesh("airplane.ply")
    ours = connected_components(F)
    theirs = np.asarray(igl.facet_components(F)[1]).ravel()
    pairs = np.unique(np.column_stack([ours, theirs]), axis=0)
    assert pairs.shape[0] == ours.max() + 1 == theirs.max() + 1 == 7
    assert not igl.is_edge_manifold(F)[0]


# ------------------------------------------------------------------------------------------
# error paths
# ------------------------------------------------------------------------------------------

F_ONLY = [edges, boundary_edges, boundary_loops, connected_components]


@pytest.mark.parametrize("fn", F_ONLY, ids=lambda f: f.__name__)
@pytest.mark.parametrize(
    "F,match",
    [
        ([[0, 1]], r"shape \(m, 3\)"),
        (np.zeros((2, 3, 1), dtype=int), r"shape \(m, 3\)"),
        (np.zeros((0, 3), dtype=int), "empty"),
        ([[0, 1, -1]], "negative"),
        ([[0.0, 1.0, 2.5]], "non-integer"),
        ([[0.0, 1.0, np.nan]], "non-integer"),
        ([[True, False, True]], "integer vertex indices"),
        ([["a", "b", "c"]], "integer vertex indices"),
        ([[0, 1, 1]], "degenerate"),
        ([[0, 1, 2], [3, 4]], "ragged|could not be read"),
        (None, "None"),
    ],
)
def test_face_only_functions_reject_bad_F(fn, F, match):
    with pytest.raises(DDGInputError, match=match):
        fn(F)


@pytest.mark.parametrize(
    "fn",
    [
        euler_characteristic,
        genus,
        remove_unreferenced,
        require_manifold,
        require_disk,
        lambda V, F: validate_mesh(V, F, manifold=True),
    ],
)
@pytest.mark.parametrize(
    "V,F,match",
    [
        (TET_V[:, :2], TET_F, r"V should have shape \(n, 3\)"),
        (np.where(np.arange(12).reshape(4, 3) == 5, np.nan, TET_V), TET_F, "NaN"),
        (TET_V, TET_F + 1, "holds vertex index 4, but V has only 4 vertices"),
        (TET_V, [[0, 0, 1]], "degenerate"),
        (TET_V, np.zeros((0, 3), dtype=int), "empty"),
        (TET_V.astype(str), TET_F, "real numbers"),
    ],
)
def test_mesh_functions_reject_bad_input(fn, V, F, match):
    with pytest.raises(DDGInputError, match=match):
        fn(V, F)


def test_boundary_vertex_mask_agrees_with_boundary_edges_on_awkward_meshes():
    """Flipped faces, an edge in three faces, a pinched vertex, unused vertices: the mask is the
    set of vertices of the edges in exactly one face, whatever the mesh looks like."""
    V, F = icosphere(2)
    F = F.copy()
    F[::7] = F[::7, ::-1]  # inconsistent orientation does not matter
    fin = np.array([[F[0, 0], F[0, 1], V.shape[0]]])  # a third face on edge F[0, :2]
    pinch = np.array([[V.shape[0] + 1, V.shape[0] + 2, 5], [V.shape[0] + 3, V.shape[0] + 4, 5]])
    cases = {
        "flipped faces": (F, V.shape[0]),
        "fin": (np.concatenate([F, fin]), V.shape[0] + 3),
        "pinched": (np.concatenate([F[10:], pinch]), V.shape[0] + 7),
    }
    for name, (FF, n) in cases.items():
        expected = np.zeros(n, dtype=bool)
        expected[boundary_edges(FF).ravel()] = True
        np.testing.assert_array_equal(boundary_vertex_mask(FF, n), expected, err_msg=name)
    assert not boundary_vertex_mask(F, V.shape[0]).any()
    # the fin's edge is in three faces: not a boundary edge, but the fin's other two edges are
    mask = boundary_vertex_mask(cases["fin"][0], V.shape[0] + 3)
    assert np.flatnonzero(mask).tolist() == sorted([F[0, 0], F[0, 1], V.shape[0]])


def test_boundary_vertex_mask_errors():
    with pytest.raises(DDGInputError, match="holds vertex index 2, but V has only 2"):
        boundary_vertex_mask(TRI_F, 2)
    with pytest.raises(DDGInputError, match="n should be an integer"):
        boundary_vertex_mask(TRI_F, 3.0)
    with pytest.raises(DDGInputError, match="n should be an integer >= 1"):
        boundary_vertex_mask(TRI_F, 0)
    with pytest.raises(DDGInputError, match="n should be an integer"):
        boundary_vertex_mask(TRI_F, True)


@pytest.mark.parametrize("seed", range(6))
def test_boundary_vertex_mask_matches_counting_edges(seed):
    """The closed-mesh shortcut (paired edge hashes) and the sort agree with plain counting."""
    rng = np.random.default_rng(seed)
    V, F = icosphere(2)
    if seed % 3 == 1:  # holes
        F = F[rng.random(len(F)) > 0.1]
    elif seed % 3 == 2:  # flipped faces and one edge in three faces
        F = F.copy()
        flip = rng.random(len(F)) < 0.2
        F[flip] = F[flip, ::-1]
        F = np.vstack([F, [[F[0, 0], F[0, 1], len(V) - 1]]])
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges_, count = np.unique(E, axis=0, return_counts=True)
    expected = np.zeros(len(V), dtype=bool)
    expected[edges_[count == 1].ravel()] = True
    np.testing.assert_array_equal(boundary_vertex_mask(F, len(V)), expected)
