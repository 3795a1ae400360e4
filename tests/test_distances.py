"""Tests of ddglib.distances: point-triangle regions, point-mesh distance, Hausdorff bounds."""

from __future__ import annotations

import igl
import numpy as np
import pytest
from conftest import MANIFOLD_MESHES, load_real_mesh

from ddglib import DDGInputError
from ddglib.distances import (
    HausdorffBounds,
    hausdorff_distance,
    point_mesh_distance,
    point_triangle_distance,
)
from ddglib.shapes import icosphere


def _square_grid(n, size=1.0):
    """Flat grid of the square [0, size]^2 in z = 0, n x n cells, two triangles per cell."""
    x = np.linspace(0.0, size, n + 1)
    X, Y = np.meshgrid(x, x, indexing="ij")
    V = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = (i * (n + 1) + j).ravel()
    b, c, d = a + (n + 1), a + (n + 2), a + 1
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return V, F


def _brute_force(P, V, F):
    """Distance to every triangle, one point at a time (reference for small meshes)."""
    out = np.empty(len(P))
    for k, p in enumerate(P):
        d, _ = point_triangle_distance(np.repeat(p[None], len(F), axis=0), V[F])
        out[k] = d.min()
    return out


def _rotation(seed):
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


TET_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TET_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
TRI = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])


# ------------------------------------------------------------------------------------------
# point-triangle distance: each of Ericson's seven regions, by hand
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("p", "closest"),
    [
        ([-1.0, -1.0, 0.0], [0, 0, 0]),  # vertex A
        ([2.0, -0.5, 0.0], [1, 0, 0]),  # vertex B
        ([-0.5, 2.0, 0.0], [0, 1, 0]),  # vertex C
        ([0.5, -3.0, 0.0], [0.5, 0, 0]),  # edge AB
        ([-3.0, 0.25, 0.0], [0, 0.25, 0]),  # edge AC
        ([1.0, 1.0, 0.0], [0.5, 0.5, 0]),  # edge BC
        ([0.2, 0.3, 0.0], [0.2, 0.3, 0]),  # face (in the plane)
        ([0.2, 0.3, -4.0], [0.2, 0.3, 0]),  # face (below)
        ([-1.0, -1.0, 1.0], [0, 0, 0]),  # vertex A, off the plane
        ([1.0, 1.0, 5.0], [0.5, 0.5, 0]),  # edge BC, off the plane
    ],
)
def test_point_triangle_regions(p, closest):
    d, q = point_triangle_distance([p], TRI)
    np.testing.assert_allclose(q[0], closest, rtol=0, atol=1e-15)
    expected = np.linalg.norm(np.subtract(p, closest))
    np.testing.assert_allclose(d[0], expected, rtol=1e-15, atol=1e-15)


def test_point_triangle_one_triangle_per_point():
    P = np.array([[0.0, 0.0, 1.0], [5.0, 0.0, 0.0]])
    T = np.stack([TRI, TRI + [4.0, 0, 0]])
    d, q = point_triangle_distance(P, T)
    np.testing.assert_allclose(d, [1.0, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(q, [[0, 0, 0], [5, 0, 0]], rtol=0, atol=1e-15)


def test_point_triangle_closest_point_is_on_the_triangle_and_nearest():
    rng = np.random.default_rng(0)
    T = rng.normal(size=(2000, 3, 3))
    P = rng.normal(size=(2000, 3)) * 2
    d, q = point_triangle_distance(P, T)
    # q is in the triangle: barycentric coordinates in [0, 1]
    A, B, C = T[:, 0], T[:, 1], T[:, 2]
    M = np.stack([B - A, C - A], axis=2)  # (k, 3, 2)
    st = np.einsum("kij,kj->ki", np.linalg.pinv(M), q - A)
    assert st.min() >= -1e-9 and (st.sum(axis=1) <= 1 + 1e-9).all()
    np.testing.assert_allclose(A + np.einsum("kij,kj->ki", M, st), q, rtol=0, atol=1e-9)
    # and no point of a dense barycentric sample is nearer
    g = np.linspace(0, 1, 21)
    S, U = np.meshgrid(g, g, indexing="ij")
    keep = S + U <= 1
    S, U = S[keep], U[keep]
    samples = A[:, None] + S[None, :, None] * (B - A)[:, None] + U[None, :, None] * (C - A)[:, None]
    sampled = np.linalg.norm(samples - P[:, None], axis=2).min(axis=1)
    assert np.all(d <= sampled + 1e-12)


# ------------------------------------------------------------------------------------------
# point-mesh distance
# ------------------------------------------------------------------------------------------


def test_tetrahedron_by_hand():
    P = [[1, 1, 1], [0.25, 0.25, -2], [-1, -1, -1], [0.1, 0.1, 0.1], [2, 0, 0]]
    d, face, q = point_mesh_distance(P, TET_V, TET_F)
    np.testing.assert_allclose(d, [2 / np.sqrt(3), 2, np.sqrt(3), 0.1, 1], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(q[0], [1 / 3, 1 / 3, 1 / 3], rtol=0, atol=1e-15)
    np.testing.assert_allclose(q[2], [0, 0, 0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(q[4], [1, 0, 0], rtol=0, atol=1e-15)
    assert face[0] == 2 and face[1] == 0
    assert face.dtype == np.int64


def test_vertices_lie_on_the_mesh_and_results_are_consistent():
    V, F = icosphere(3)
    d, face, q = point_mesh_distance(V, V, F)
    np.testing.assert_allclose(d, 0.0, rtol=0, atol=1e-15)
    rng = np.random.default_rng(1)
    P = rng.normal(size=(500, 3)) * 1.5
    d, face, q = point_mesh_distance(P, V, F)
    np.testing.assert_allclose(d, np.linalg.norm(P - q, axis=1), rtol=1e-14, atol=1e-15)
    # the closest point is on the reported face
    dq, _ = point_triangle_distance(q, V[F[face]])
    np.testing.assert_allclose(dq, 0.0, rtol=0, atol=1e-12)


def test_against_brute_force_on_an_irregular_mesh():
    rng = np.random.default_rng(2)
    V, F = _square_grid(6)
    V = V + rng.normal(scale=0.05, size=V.shape)
    V[:, 2] = rng.normal(scale=0.2, size=len(V))
    P = rng.uniform(-0.5, 1.5, size=(300, 3))
    d, _, _ = point_mesh_distance(P, V, F)
    np.testing.assert_allclose(d, _brute_force(P, V, F), rtol=1e-13, atol=1e-15)


def test_triangles_of_very_different_sizes():
    # a large triangle next to tiny ones: the size groups must not miss the large one
    big = np.array([[0.0, 0, 0], [100, 0, 0], [0, 100, 0]])
    small_V, small_F = _square_grid(4, size=0.01)
    V = np.concatenate([big, small_V + [0, 0, 5]])
    F = np.concatenate([[[0, 1, 2]], small_F + 3])
    P = np.array([[50.0, 40.0, 1.0], [0.005, 0.005, 4.0], [0.005, 0.005, 2.0], [-1, -1, 5.0]])
    d, face, _ = point_mesh_distance(P, V, F)
    np.testing.assert_allclose(d, _brute_force(P, V, F), rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(d[:3], [1.0, 1.0, 2.0], rtol=1e-14)
    assert face[0] == 0 and face[1] > 0


def test_invariant_under_rigid_motion_and_scaling():
    V, F = icosphere(2)
    rng = np.random.default_rng(3)
    P = rng.normal(size=(200, 3))
    d0, f0, q0 = point_mesh_distance(P, V, F)
    Rm, t, s = _rotation(4), np.array([0.3, -2.0, 7.0]), 3.5
    d1, f1, q1 = point_mesh_distance(s * P @ Rm.T + t, s * V @ Rm.T + t, F)
    np.testing.assert_allclose(d1, s * d0, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(q1, s * q0 @ Rm.T + t, rtol=0, atol=1e-11)


@pytest.mark.parametrize("subdivisions", [1, 2, 3, 4])
def test_distance_from_centre_of_icosphere_converges_to_radius(subdivisions):
    # every triangle is a candidate from the centre; the nearest face plane is at the inradius,
    # 1 - O(h^2) for edge length h
    V, F = icosphere(subdivisions)
    d, face, _ = point_mesh_distance([[0.0, 0.0, 0.0]], V, F)
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    plane = np.abs(np.einsum("ij,ij->i", n / np.linalg.norm(n, axis=1)[:, None], V[F[:, 0]]))
    np.testing.assert_allclose(d[0], plane.min(), rtol=1e-14)
    h = np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1).max()
    assert 0 < 1 - d[0] <= h**2 / 2


def test_agrees_with_libigl_on_shapes():
    V, F = icosphere(3)
    rng = np.random.default_rng(5)
    P = rng.normal(size=(3000, 3)) * rng.uniform(0.2, 2.0, size=(3000, 1))
    d, _, q = point_mesh_distance(P, V, F)
    d2, _, q2 = igl.point_mesh_squared_distance(P, V, F)
    np.testing.assert_allclose(d**2, d2, rtol=0, atol=1e-10)
    np.testing.assert_allclose(q, q2, rtol=0, atol=1e-10)


@pytest.mark.parametrize("name", MANIFOLD_MESHES)
def test_agrees_with_libigl_on_real_meshes(name):
    V, F = load_real_mesh(name)
    rng = np.random.default_rng(6)
    diag = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    f = rng.integers(0, len(F), 3000)
    bary = rng.dirichlet([1, 1, 1], size=3000)
    near = np.einsum("pc,pcx->px", bary, V[F[f]]) + rng.normal(scale=0.01 * diag, size=(3000, 3))
    far = V.mean(axis=0) + rng.normal(scale=diag, size=(300, 3))
    P = np.concatenate([near, far])
    d, _, _ = point_mesh_distance(P, V, F)
    d2, _, _ = igl.point_mesh_squared_distance(P, V, F)
    np.testing.assert_allclose(d, np.sqrt(d2), rtol=0, atol=1e-10)


def test_unreferenced_vertices_are_ignored():
    V = np.concatenate([TRI, [[0.0, 0.0, 0.5]]])  # vertex 3 is used by no face
    d, _, _ = point_mesh_distance([[0.0, 0.0, 0.6]], V, [[0, 1, 2]])
    np.testing.assert_allclose(d, [0.6], rtol=1e-15)


# ------------------------------------------------------------------------------------------
# Hausdorff distance
# ------------------------------------------------------------------------------------------


def test_concentric_polyhedral_spheres():
    # scaled copies of one icosphere: h(outer -> inner) = r1 - r2, attained at the vertices
    # (each vertex direction is in the inner polytope's normal cone there); h(inner -> outer)
    # is smaller (the inner vertices are closer to the outer faces' planes)
    V, F = icosphere(2)
    r1, r2 = 1.3, 1.0
    out_to_in = hausdorff_distance(r1 * V, F, r2 * V, F, one_sided=True, return_bounds=True)
    in_to_out = hausdorff_distance(r2 * V, F, r1 * V, F, one_sided=True)
    np.testing.assert_allclose(out_to_in.lower, r1 - r2, rtol=1e-13)
    assert out_to_in.lower <= r1 - r2 + 1e-13 <= out_to_in.upper + 2e-13
    assert in_to_out < r1 - r2
    np.testing.assert_allclose(hausdorff_distance(r1 * V, F, r2 * V, F), r1 - r2, rtol=1e-13)


def test_concentric_spheres_converge_to_radius_difference():
    # polyhedral spheres approximate round ones: d_H -> r1 - r2
    for s in (1, 2, 3):
        V, F = icosphere(s)
        Vb, Fb = icosphere(3)
        d = hausdorff_distance(1.5 * V, F, Vb, Fb)
        h = np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1).max() * 1.5
        assert abs(d - 0.5) <= h**2


@pytest.mark.parametrize("t", [[0, 0, 0.5], [0.25, 0, 0], [0.1, -0.2, 0.3]])
def test_plane_and_translated_copy(t):
    V, F = _square_grid(5)
    t = np.array(t)
    d = hausdorff_distance(V, F, V + t, F, return_bounds=True)
    np.testing.assert_allclose(d.lower, np.linalg.norm(t), rtol=1e-13)
    assert d.upper >= d.lower
    one = hausdorff_distance(V, F, V + t, F, one_sided=True)
    np.testing.assert_allclose(one, np.linalg.norm(t), rtol=1e-13)


def test_vertex_samples_equal_libigl_hausdorff():
    # igl.hausdorff measures exact point-to-surface distances at the vertices of both meshes
    V, F = icosphere(2)
    rng = np.random.default_rng(7)
    W = V * (1 + 0.1 * rng.normal(size=(len(V), 1)))
    Vb, Fb = icosphere(3)
    for A, FA, B, FB in [(V, F, W, F), (W, F, 1.2 * Vb, Fb)]:
        np.testing.assert_allclose(
            hausdorff_distance(A, FA, B, FB, samples=1), igl.hausdorff(A, FA, B, FB), rtol=1e-12
        )


def test_maximum_inside_faces_is_missed_by_vertices_only():
    # two triangulations of one non-planar quad: same vertices, so vertex sampling (and
    # igl.hausdorff) says 0, yet the diagonals lie apart
    V = np.array([[0.0, 0, 0], [1, 0, 0.5], [1, 1, 0], [0, 1, 0.5]])
    FA = np.array([[0, 1, 2], [0, 2, 3]])  # split along 0-2 (the valley)
    FB = np.array([[0, 1, 3], [1, 2, 3]])  # split along 1-3 (the ridge)
    assert hausdorff_distance(V, FA, V, FB, samples=1) == 0.0
    assert igl.hausdorff(V, FA, V, FB) == 0.0
    coarse = hausdorff_distance(V, FA, V, FB, samples=2, return_bounds=True)
    fine = hausdorff_distance(V, FA, V, FB, samples=64, return_bounds=True)
    # the centre of the valley diagonal, (0.5, 0.5, 0), is a sample of both lattices
    centre = point_mesh_distance([[0.5, 0.5, 0.0]], V, FB)[0][0]
    assert 0 < centre <= coarse.lower <= fine.lower + 1e-15 <= fine.upper + 1e-15
    assert fine.upper - fine.lower < coarse.upper - coarse.lower


def test_bounds_bracket_and_tighten_with_samples():
    rng = np.random.default_rng(8)
    V, F = _square_grid(4)
    W = V.copy()
    W[:, 2] = 0.1 * np.sin(3 * W[:, 0]) + 0.05 * rng.normal(size=len(W))
    lowers, uppers = [], []
    for k in (1, 2, 4, 8):  # nested lattices: the lower bound can only grow
        b = hausdorff_distance(V, F, W, F, samples=k, return_bounds=True)
        assert isinstance(b, HausdorffBounds) and b.lower <= b.upper
        lowers.append(b.lower)
        uppers.append(b.upper)
    assert all(np.diff(lowers) >= -1e-15)
    assert uppers[-1] - lowers[-1] < uppers[0] - lowers[0]
    best = lowers[-1]
    assert all(u >= best - 1e-15 for u in uppers)


def test_refinement_reaches_tolerance():
    rng = np.random.default_rng(9)
    V, F = _square_grid(4)
    W = V.copy()
    W[:, 2] = 0.05 * rng.normal(size=len(W))
    b = hausdorff_distance(V, F, W, F, tol=1e-2, max_rounds=8, return_bounds=True)
    assert b.upper - b.lower <= 1e-2
    # any sampled value is attained, hence below the certified upper bound
    dense = hausdorff_distance(V, F, W, F, samples=16)
    assert max(dense, b.lower) <= b.upper + 1e-12
    unrefined = hausdorff_distance(V, F, W, F, return_bounds=True)
    assert unrefined.upper - unrefined.lower > 1e-2


def test_hausdorff_is_symmetric_and_zero_on_itself():
    V, F = icosphere(2)
    W = V * [1.0, 1.2, 0.9]
    np.testing.assert_allclose(hausdorff_distance(V, F, W, F), hausdorff_distance(W, F, V, F))
    np.testing.assert_allclose(hausdorff_distance(V, F, V, F), 0.0, rtol=0, atol=1e-15)


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("P", "match"),
    [
        (np.zeros((3, 2)), "P should have shape"),
        (np.zeros(3), "P should have shape"),
        (np.array([[0.0, np.nan, 0.0]]), "NaN"),
        (np.zeros((0, 3)), "empty"),
        ([["a", "b", "c"]], "real numbers"),
    ],
)
def test_bad_points(P, match):
    with pytest.raises(DDGInputError, match=match):
        point_mesh_distance(P, TET_V, TET_F)


@pytest.mark.parametrize(
    ("V", "F", "match"),
    [
        (TET_V, [[0, 1, 7]], "vertex index 7"),
        (TET_V, [[0, 1, 1]], "repeat a vertex"),
        ([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]], "zero area"),
        (TET_V[:, :2], TET_F, "V should have shape"),
        (TET_V, [[0.5, 1, 2]], "integer"),
    ],
)
def test_bad_meshes(V, F, match):
    with pytest.raises(DDGInputError, match=match):
        point_mesh_distance([[0.0, 0, 0]], V, F)
    with pytest.raises(DDGInputError, match=match):
        hausdorff_distance(V, F, TET_V, TET_F)
    with pytest.raises(DDGInputError, match=match):
        hausdorff_distance(TET_V, TET_F, V, F)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"samples": 0}, "samples"),
        ({"samples": 2.5}, "samples"),
        ({"tol": -1.0}, "tol"),
        ({"tol": float("nan")}, "tol"),
        ({"tol": "small"}, "tol"),
        ({"max_rounds": -1}, "max_rounds"),
        ({"max_points": 0}, "max_points"),
    ],
)
def test_bad_hausdorff_options(kwargs, match):
    with pytest.raises(DDGInputError, match=match):
        hausdorff_distance(TET_V, TET_F, TET_V, TET_F, **kwargs)


@pytest.mark.parametrize(
    ("T", "match"),
    [
        (np.zeros((2, 3)), "shape"),
        (np.zeros((5, 3, 3)), "one triangle per point"),
        ([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]], "zero area"),
        ([[0.0, 0, 0], [1, 0, 0], [np.inf, 0, 0]], "NaN or inf"),
        ([["a", "b", "c"]] * 3, "float"),
    ],
)
def test_bad_triangles(T, match):
    with pytest.raises(DDGInputError, match=match):
        point_triangle_distance([[0.0, 0, 0]], T)
