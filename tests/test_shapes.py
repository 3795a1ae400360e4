"""Tests of ddglib.shapes: counts, topology, orientation, geometry and every error path.

Topology is counted here with a few lines of numpy, independently of ``ddglib.mesh``, so these
tests also check that module's answers in ``test_mesh.py`` against something else.
"""

from __future__ import annotations

import numpy as np
import pytest

from ddglib import DDGInputError
from ddglib.shapes import (
    catenoid,
    cylinder,
    disk,
    genus_surface,
    helicoid,
    icosphere,
    implicit_surface,
    perturb,
    torus,
    uv_sphere,
)


def _topology(V, F):
    """Independent counts: chi, boundary edges, edges in > 2 faces, repeated half-edges."""
    he = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    und, count = np.unique(np.sort(he, axis=1), axis=0, return_counts=True)
    _, dcount = np.unique(he, axis=0, return_counts=True)
    n_used = np.unique(F).size
    return {
        "chi": n_used - und.shape[0] + F.shape[0],
        "boundary_edges": int((count == 1).sum()),
        "nonmanifold_edges": int((count > 2).sum()),
        "repeated_halfedges": int((dcount > 1).sum()),
        "unreferenced": V.shape[0] - n_used,
    }


def _normals(V, F):
    P = V[F]
    return np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])


def _signed_volume(V, F):
    P = V[F]
    return float(np.einsum("ij,ij->i", P[:, 0], np.cross(P[:, 1], P[:, 2])).sum() / 6.0)


def _area(V, F):
    return float(np.linalg.norm(_normals(V, F), axis=1).sum() / 2.0)


def _min_angle_deg(V, F):
    P = V[F]
    out = []
    for i in range(3):
        a = P[:, (i + 1) % 3] - P[:, i]
        b = P[:, (i + 2) % 3] - P[:, i]
        cos = np.einsum("ij,ij->i", a, b) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        out.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return float(np.min(out))


def _check_types(V, F):
    assert V.dtype == np.float64 and V.ndim == 2 and V.shape[1] == 3
    assert F.dtype == np.int64 and F.ndim == 2 and F.shape[1] == 3
    assert V.flags.c_contiguous and F.flags.c_contiguous
    assert np.isfinite(V).all()
    assert F.min() >= 0 and F.max() < V.shape[0]
    assert np.all(np.linalg.norm(_normals(V, F), axis=1) > 0)


# ------------------------------------------------------------------------------------------
# icosphere
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("s", [0, 1, 2, 3])
def test_icosphere_counts_topology_orientation(s):
    V, F = icosphere(s, radius=2.5)
    _check_types(V, F)
    assert F.shape[0] == 20 * 4**s
    assert V.shape[0] == 10 * 4**s + 2
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), 2.5, rtol=1e-14)
    t = _topology(V, F)
    assert t == {
        "chi": 2,
        "boundary_edges": 0,
        "nonmanifold_edges": 0,
        "repeated_halfedges": 0,
        "unreferenced": 0,
    }
    # outward: every face normal points away from the centre
    assert np.all(np.einsum("ij,ij->i", _normals(V, F), V[F].mean(axis=1)) > 0)


def test_icosphere_converges_to_sphere_area_and_volume():
    errs = []
    for s in [2, 3, 4]:
        V, F = icosphere(s)
        errs.append(abs(_area(V, F) - 4 * np.pi))
        # inscribed polyhedron: area and volume approach from below
        assert _signed_volume(V, F) < 4 * np.pi / 3
    # second order: the error drops by about 4 per subdivision (edge length halves)
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.05)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.05)
    assert errs[2] < 5e-3 * 4 * np.pi


def test_icosphere_matches_igl_manifold_checks():
    igl = pytest.importorskip("igl")
    V, F = icosphere(2)
    assert igl.is_edge_manifold(F)[0]
    assert igl.euler_characteristic(F) == 2


# ------------------------------------------------------------------------------------------
# uv_sphere
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n_lat,n_lon", [(2, 3), (3, 4), (8, 12), (16, 32)])
def test_uv_sphere_counts_topology_orientation(n_lat, n_lon):
    V, F = uv_sphere(n_lat, n_lon, radius=0.5)
    _check_types(V, F)
    assert V.shape[0] == (n_lat - 1) * n_lon + 2
    assert F.shape[0] == 2 * n_lon * (n_lat - 1)
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), 0.5, rtol=1e-14)
    np.testing.assert_allclose(V[0], [0, 0, 0.5], atol=1e-15)
    np.testing.assert_allclose(V[-1], [0, 0, -0.5], atol=1e-15)
    # each pole is a single vertex and no face repeats a vertex
    assert np.sum(np.isclose(np.abs(V[:, 2]), 0.5, rtol=0, atol=1e-12)) == 2
    assert np.all((F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 2] != F[:, 0]))
    t = _topology(V, F)
    assert t["chi"] == 2 and t["boundary_edges"] == 0 and t["nonmanifold_edges"] == 0
    assert t["repeated_halfedges"] == 0
    assert np.all(np.einsum("ij,ij->i", _normals(V, F), V[F].mean(axis=1)) > 0)


def test_uv_sphere_area_converges():
    errs = [abs(_area(*uv_sphere(n, 2 * n)) - 4 * np.pi) for n in (8, 16, 32)]
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.05)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.05)


# ------------------------------------------------------------------------------------------
# torus
# ------------------------------------------------------------------------------------------


def test_torus_vertex_positions_follow_the_parametrisation():
    R, r, nu, nv = 3.0, 1.0, 12, 8
    V, F = torus(R, r, nu, nv)
    _check_types(V, F)
    i, j = 5, 3
    u, v = 2 * np.pi * i / nu, 2 * np.pi * j / nv
    expect = [(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)]
    np.testing.assert_allclose(V[i * nv + j], expect, rtol=0, atol=1e-14)


def test_torus_returns_the_angles_of_its_vertices():
    R, r, nu, nv = 3.0, 1.0, 12, 8
    V, F, UV = torus(R, r, nu, nv, return_uv=True)
    V0, F0 = torus(R, r, nu, nv)
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)
    assert UV.shape == (nu * nv, 2) and UV.dtype == np.float64
    assert UV.min() >= 0 and UV.max() < 2 * np.pi
    u, v = UV.T
    rho = R + r * np.cos(v)
    np.testing.assert_allclose(
        V, np.column_stack([rho * np.cos(u), rho * np.sin(u), r * np.sin(v)]), rtol=0, atol=1e-14
    )
    # the angles recovered from the positions (what a caller had to do before)
    np.testing.assert_allclose(np.mod(np.arctan2(V[:, 1], V[:, 0]), 2 * np.pi), u, atol=1e-12)
    with pytest.raises(DDGInputError, match="return_uv should be True or False"):
        torus(R, r, nu, nv, return_uv="yes")


@pytest.mark.parametrize("nu,nv", [(6, 6), (12, 8), (48, 24)])
def test_torus_topology_and_orientation(nu, nv):
    R, r = 2.0, 0.7
    V, F = torus(R, r, nu, nv)
    assert V.shape[0] == nu * nv and F.shape[0] == 2 * nu * nv
    t = _topology(V, F)
    assert t == {
        "chi": 0,
        "boundary_edges": 0,
        "nonmanifold_edges": 0,
        "repeated_halfedges": 0,
        "unreferenced": 0,
    }
    # outward: the normal points away from the tube's core circle
    c = V[F].mean(axis=1)
    core = R * c[:, :2] / np.linalg.norm(c[:, :2], axis=1, keepdims=True)
    away = c - np.column_stack([core, np.zeros(len(c))])
    assert np.all(np.einsum("ij,ij->i", _normals(V, F), away) > 0)
    assert _signed_volume(V, F) > 0


def test_torus_area_and_volume_converge():
    R, r = 1.0, 0.4
    errs = []
    for n in (16, 32, 64):
        V, F = torus(R, r, 2 * n, n)
        errs.append(abs(_area(V, F) - 4 * np.pi**2 * R * r))
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.1)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.1)
    V, F = torus(R, r, 128, 64)
    np.testing.assert_allclose(_signed_volume(V, F), 2 * np.pi**2 * R * r**2, rtol=3e-3)


# ------------------------------------------------------------------------------------------
# cylinder
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("na,nh", [(3, 1), (32, 8), (10, 3)])
def test_cylinder_open_two_loops_outward(na, nh):
    V, F = cylinder(1.5, 3.0, na, nh)
    _check_types(V, F)
    assert V.shape[0] == na * (nh + 1) and F.shape[0] == 2 * na * nh
    t = _topology(V, F)
    assert t["chi"] == 0 and t["nonmanifold_edges"] == 0 and t["repeated_halfedges"] == 0
    assert t["boundary_edges"] == 2 * na
    np.testing.assert_allclose(np.linalg.norm(V[:, :2], axis=1), 1.5, rtol=1e-14)
    np.testing.assert_allclose([V[:, 2].min(), V[:, 2].max()], [-1.5, 1.5], atol=1e-14)
    radial = V[F].mean(axis=1).copy()
    radial[:, 2] = 0
    assert np.all(np.einsum("ij,ij->i", _normals(V, F), radial) > 0)


def test_cylinder_area_converges():
    r, h = 0.5, 2.0
    errs = [abs(_area(*cylinder(r, h, n, 4)) - 2 * np.pi * r * h) for n in (16, 32, 64)]
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.05)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.05)


# ------------------------------------------------------------------------------------------
# disk
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n_rings,n_around", [(1, 3), (1, 6), (8, None), (5, 17), (4, 40), (3, 5)])
def test_disk_flat_one_loop_ccw(n_rings, n_around):
    V, F = disk(n_rings, n_around, radius=2.0)
    _check_types(V, F)
    np.testing.assert_array_equal(V[:, 2], 0.0)
    np.testing.assert_allclose(V[0], 0.0)
    nb = 6 * n_rings if n_around is None else n_around
    np.testing.assert_allclose(np.linalg.norm(V[-nb:], axis=1), 2.0, rtol=1e-14)
    t = _topology(V, F)
    assert t["chi"] == 1 and t["nonmanifold_edges"] == 0 and t["repeated_halfedges"] == 0
    assert t["boundary_edges"] == nb and t["unreferenced"] == 0
    # counter-clockwise seen from +z
    assert np.all(_normals(V, F)[:, 2] > 0)


def test_disk_default_is_well_shaped_and_area_converges():
    V, F = disk(8)
    assert V.shape[0] == 1 + 6 * (1 + 2 + 3 + 4 + 5 + 6 + 7 + 8)
    assert _min_angle_deg(V, F) > 25.0
    errs = [abs(_area(*disk(n)) - np.pi) for n in (4, 8, 16)]
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.05)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.05)


# ------------------------------------------------------------------------------------------
# helicoid and catenoid
# ------------------------------------------------------------------------------------------


def test_helicoid_is_a_disk_on_the_surface():
    V, F = helicoid(width=1.0, turns=1.5, pitch=0.3, n_u=6, n_v=30)
    _check_types(V, F)
    t = _topology(V, F)
    assert t["chi"] == 1 and t["nonmanifold_edges"] == 0 and t["repeated_halfedges"] == 0
    assert t["boundary_edges"] == 2 * (6 + 30)
    # x = s cos t, y = s sin t, z = c t: (x, y) is parallel to (cos(z/c), sin(z/c))
    t_ = V[:, 2] / 0.3
    np.testing.assert_allclose(V[:, 0] * np.sin(t_) - V[:, 1] * np.cos(t_), 0.0, atol=1e-13)
    # normal agrees with x_s x x_t = (c sin t, -c cos t, s) at face centroids
    c = V[F].mean(axis=1)
    tt = c[:, 2] / 0.3
    s = c[:, 0] * np.cos(tt) + c[:, 1] * np.sin(tt)
    n_ref = np.column_stack([0.3 * np.sin(tt), -0.3 * np.cos(tt), s])
    assert np.all(np.einsum("ij,ij->i", _normals(V, F), n_ref) > 0)


def test_helicoid_area_converges():
    # area of s in [-w, w], t in [0, T]: T * (w sqrt(w^2 + c^2) + c^2 asinh(w / c))
    w, c, turns = 1.0, 0.5, 1.0
    exact = 2 * np.pi * turns * (w * np.sqrt(w**2 + c**2) + c**2 * np.arcsinh(w / c))
    errs = [abs(_area(*helicoid(w, turns, c, n, 4 * n)) - exact) for n in (8, 16, 32)]
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.1)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.1)


def test_catenoid_annulus_outward_and_on_surface():
    c, h = 0.8, 2.0
    V, F = catenoid(c, h, 24, 10)
    _check_types(V, F)
    t = _topology(V, F)
    assert t["chi"] == 0 and t["boundary_edges"] == 48 and t["repeated_halfedges"] == 0
    np.testing.assert_allclose(
        np.linalg.norm(V[:, :2], axis=1), c * np.cosh(V[:, 2] / c), rtol=1e-14
    )
    radial = V[F].mean(axis=1).copy()
    radial[:, 2] = 0
    assert np.all(np.einsum("ij,ij->i", _normals(V, F), radial) > 0)
    errs = [
        abs(_area(*catenoid(c, h, 4 * n, n)) - np.pi * c * (h + c * np.sinh(h / c)))
        for n in (8, 16, 32)
    ]
    np.testing.assert_allclose(errs[0] / errs[1], 4.0, rtol=0.1)
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.1)


# ------------------------------------------------------------------------------------------
# implicit surfaces of known genus
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("g", [0, 1, 2, 3, 4])
def test_genus_surface_topology(g):
    V, F = genus_surface(g, resolution=8)
    _check_types(V, F)
    t = _topology(V, F)
    assert t == {
        "chi": 2 - 2 * g,
        "boundary_edges": 0,
        "nonmanifold_edges": 0,
        "repeated_halfedges": 0,
        "unreferenced": 0,
    }
    assert _signed_volume(V, F) > 0
    assert _min_angle_deg(V, F) > 10.0


@pytest.mark.parametrize("g", [0, 1, 2])
def test_genus_surface_one_component_vertex_manifold_and_outward(g):
    igl = pytest.importorskip("igl")
    V, F = genus_surface(g, resolution=10)
    assert igl.is_edge_manifold(F)[0]
    assert np.all(igl.is_vertex_manifold(F))
    _, C, _ = igl.connected_components(_adjacency(F, V.shape[0]))
    assert np.unique(C).size == 1
    # outward: the normal points towards increasing distance from the sphere / torus core
    c = V[F].mean(axis=1)
    if g == 0:
        away = c
    else:
        cx = np.round(c[:, 0] / 2.0) * 2.0  # centre of the nearest torus of the chain (R = 1)
        cx = np.clip(cx, 0.0, 2.0 * (g - 1))
        q = c - np.column_stack([cx, np.zeros(len(c)), np.zeros(len(c))])
        core = q[:, :2] / np.linalg.norm(q[:, :2], axis=1, keepdims=True)
        away = q - np.column_stack([core, np.zeros(len(c))])
    agree = np.einsum("ij,ij->i", _normals(V, F), away) > 0
    assert (
        agree.mean() > 0.99
    )  # all but faces at the junction crease, where the nearest torus is ambiguous


def _adjacency(F, n):
    import scipy.sparse as sp

    i = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    j = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    return sp.csr_matrix((np.ones(i.size), (i, j)), shape=(n, n))


def test_genus_surface_sphere_and_torus_geometry():
    V, F = genus_surface(0, resolution=16, R=1.5)
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), 1.5, atol=1e-6)
    np.testing.assert_allclose(_area(V, F), 4 * np.pi * 1.5**2, rtol=5e-3)
    V, F = genus_surface(1, resolution=16, R=1.0, r=0.4)
    rho = np.linalg.norm(V[:, :2], axis=1)
    np.testing.assert_allclose(np.hypot(rho - 1.0, V[:, 2]), 0.4, atol=1e-6)
    np.testing.assert_allclose(_area(V, F), 4 * np.pi**2 * 0.4, rtol=1e-2)


def test_implicit_surface_raw_and_smoothed_share_connectivity():
    fn = lambda x, y, z: x**2 + y**2 / 0.5 + z**2 / 0.3 - 1.0  # noqa: E731
    b = [[-1.2, -0.8, -0.6], [1.2, 0.8, 0.6]]
    V0, F0 = implicit_surface(fn, b, resolution=20, smooth_iterations=0)
    V1, F1 = implicit_surface(fn, b, resolution=20)
    np.testing.assert_array_equal(F0, F1)
    assert _topology(V1, F1)["chi"] == 2
    np.testing.assert_allclose(fn(*V1.T), 0.0, atol=1e-8)
    assert _min_angle_deg(V1, F1) > _min_angle_deg(V0, F0)
    assert _signed_volume(V1, F1) > 0


def test_implicit_surface_orientation_follows_the_sign_of_fn():
    inside_out = lambda x, y, z: 1.0 - np.sqrt(x**2 + y**2 + z**2)  # noqa: E731
    V, F = implicit_surface(inside_out, [[-1.5] * 3, [1.5] * 3], resolution=12)
    # solid is where fn < 0, i.e. outside the unit sphere: normals point to the centre
    assert _signed_volume(V, F) < 0


def test_implicit_surface_cut_by_the_box_is_closed_at_the_wall():
    fn = lambda x, y, z: np.sqrt(x**2 + y**2 + z**2) - 1.0  # noqa: E731
    for smooth in (0, 5):
        V, F = implicit_surface(
            fn, [[0.0, -1.5, -1.5], [1.5, 1.5, 1.5]], resolution=16, smooth_iterations=smooth
        )
        t = _topology(V, F)
        assert t["boundary_edges"] == 0 and t["chi"] == 2
        # a half sphere and a cap just beyond the wall x = 0 (in the padding cell)
        cap = V[:, 0] < 0
        assert np.all(V[cap, 0] > -0.1) and cap.sum() > 50
        np.testing.assert_allclose(np.linalg.norm(V[~cap], axis=1), 1.0, atol=0.02)
        assert _min_angle_deg(V, F) > 0.5


# ------------------------------------------------------------------------------------------
# perturb
# ------------------------------------------------------------------------------------------


def test_perturb_box_is_the_classic_uniform_jitter():
    V, _ = icosphere(2)
    W = perturb(V, 0.05, seed=7, distribution="box")
    expected = V + 0.05 * np.random.default_rng(7).uniform(-1.0, 1.0, size=V.shape)
    np.testing.assert_array_equal(W, expected)
    assert np.abs(W - V).max() <= 0.05


def test_perturb_ball_is_bounded_and_uniform():
    V = np.zeros((40000, 3))
    D = perturb(V, 0.2, seed=1)
    r = np.linalg.norm(D, axis=1)
    assert r.max() <= 0.2
    # uniform in the ball: P(|x| < a/2) = 1/8, and no direction is preferred
    assert abs((r < 0.1).mean() - 1 / 8) < 0.01
    np.testing.assert_allclose(D.mean(axis=0), 0, atol=3e-3)
    np.testing.assert_allclose(np.cov(D.T), np.eye(3) * 0.2**2 / 5, atol=5e-4)


def test_perturb_normal_has_the_given_standard_deviation():
    D = perturb(np.zeros((40000, 3)), 0.3, seed=2, distribution="normal")
    np.testing.assert_allclose(D.std(axis=0), 0.3, rtol=0.02)


def test_perturb_in_the_tangent_plane_and_along_normals():
    V, F = icosphere(3)
    W = perturb(V, 0.02, seed=3, tangent_to=V)
    D = W - V
    np.testing.assert_allclose(np.einsum("ij,ij->i", D, V), 0, atol=1e-15)
    r = np.linalg.norm(D, axis=1)
    assert r.max() <= 0.02 and abs((r < 0.01).mean() - 1 / 4) < 0.04  # uniform in a disk
    # normals of any length; a flat mesh stays flat
    Vd, _ = disk(6)
    Wd = perturb(Vd, 0.05, seed=4, tangent_to=np.tile([0.0, 0.0, 5.0], (len(Vd), 1)))
    assert np.all(Wd[:, 2] == 0)
    np.testing.assert_array_equal(perturb(Vd, 0.05, seed=4, tangent_to=[0, 0, 1]), Wd)  # shared
    Z = perturb(Vd, 0.05, seed=4, along=[0, 0, 1])
    assert np.all(Z[:, :2] == Vd[:, :2]) and np.abs(Z[:, 2]).max() > 0
    A = perturb(V, 0.02, seed=5, along=V, distribution="normal")
    np.testing.assert_allclose(np.cross(A - V, V), 0, atol=1e-15)
    assert np.abs(np.linalg.norm(A, axis=1) - 1).max() > 0.02  # Gaussian: some beyond 1 std
    B = perturb(V, 0.02, seed=5, along=V)
    np.testing.assert_array_less(np.abs(np.linalg.norm(B, axis=1) - 1), 0.02 + 1e-15)


def test_perturb_fixed_vertices_and_projection():
    V, F = icosphere(3)
    free = perturb(V, 0.05, seed=6, tangent_to=V)
    mask = V[:, 2] > 0.5
    W = perturb(V, 0.05, seed=6, tangent_to=V, fixed=mask)
    np.testing.assert_array_equal(W[mask], V[mask])
    np.testing.assert_array_equal(W[~mask], free[~mask])  # offsets do not depend on `fixed`
    idx = np.flatnonzero(mask)
    np.testing.assert_array_equal(perturb(V, 0.05, seed=6, tangent_to=V, fixed=idx), W)

    def sphere(X):
        return X / np.linalg.norm(X, axis=1, keepdims=True)

    h = np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1).mean()
    P = perturb(V, 0.3 * h, seed=8, tangent_to=V, project=sphere, fixed=mask)
    np.testing.assert_allclose(np.linalg.norm(P, axis=1), 1, rtol=1e-15)
    np.testing.assert_array_equal(P[mask], V[mask])
    # a tangential slide by 0.3 mean edge lengths folds no face of the icosphere
    n = np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]])
    assert np.all(np.einsum("ij,ij->i", n, P[F].mean(axis=1)) > 0)


def test_perturb_seeds_planar_points_and_input_unchanged():
    V = np.random.default_rng(0).normal(size=(30, 2))
    V0 = V.copy()
    np.testing.assert_array_equal(perturb(V, 0.1, seed=3), perturb(V, 0.1, seed=3))
    assert not np.array_equal(perturb(V, 0.1, seed=3), perturb(V, 0.1, seed=4))
    rng = np.random.default_rng(9)
    first, second = perturb(V, 0.1, seed=rng), perturb(V, 0.1, seed=rng)
    assert not np.array_equal(first, second)  # a Generator is advanced, not restarted
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(perturb(V, 0.0), V)
    assert perturb(V, 0.1).shape == (30, 2)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"amount": -0.1}, "amount should be a finite number >= 0"),
        ({"amount": np.nan}, "amount should be a finite number"),
        ({"amount": True}, "amount should be a positive number"),
        ({"distribution": "cauchy"}, "distribution must be one of"),
        ({"tangent_to": np.ones((12, 3)), "along": np.ones((12, 3))}, "not both"),
        ({"distribution": "box", "tangent_to": np.ones((12, 3))}, "axis-aligned"),
        ({"tangent_to": np.ones((11, 3))}, r"tangent_to should have one row per vertex"),
        ({"tangent_to": np.ones((12, 2))}, r"tangent_to should have shape \(n, 3\)"),
        ({"tangent_to": [0, 1]}, r"tangent_to should have shape \(n, 3\)"),
        ({"along": [0, 0, 0]}, "along has 12 zero row"),
        ({"along": np.zeros((12, 3))}, "along has 12 zero row"),
        ({"fixed": np.ones(11, dtype=bool)}, "boolean mask of shape"),
        ({"fixed": [0, 12]}, "fixed holds vertex index 12"),
        ({"fixed": [0.5]}, "1-D array of vertex indices"),
        ({"project": "sphere"}, "project should be a callable"),
        ({"project": lambda X: X[:5]}, r"project\(X\) should return shape"),
        ({"project": lambda X: X * np.nan}, r"project\(X\) has 12 row"),
        ({"seed": "abc"}, "seed should be"),
    ],
)
def test_perturb_errors(kwargs, match):
    V, _ = icosphere(0)
    args = {"amount": 0.1}
    args.update(kwargs)
    with pytest.raises(DDGInputError, match=match):
        perturb(V, **args)
    with pytest.raises(DDGInputError, match=r"V should have shape"):
        perturb(np.zeros((4, 4)), 0.1)


# ------------------------------------------------------------------------------------------
# error paths
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: icosphere(-1), "subdivisions"),
        (lambda: icosphere(1.5), "subdivisions"),
        (lambda: icosphere(True), "subdivisions"),
        (lambda: icosphere(10), "at most 9"),
        (lambda: icosphere(1, radius=0.0), "radius"),
        (lambda: icosphere(1, radius=-1.0), "radius"),
        (lambda: icosphere(1, radius=np.nan), "radius"),
        (lambda: icosphere(1, radius="1"), "radius"),
        (lambda: uv_sphere(1, 8), "n_lat"),
        (lambda: uv_sphere(4, 2), "n_lon"),
        (lambda: uv_sphere(4, 8, radius=np.inf), "radius"),
        (lambda: torus(1.0, 1.0, 8, 8), "r < R"),
        (lambda: torus(1.0, 2.0, 8, 8), "r < R"),
        (lambda: torus(1.0, 0.0, 8, 8), "r should"),
        (lambda: torus(-1.0, 0.2, 8, 8), "R should"),
        (lambda: torus(1.0, 0.2, 2, 8), "n_major"),
        (lambda: torus(1.0, 0.2, 8, 2), "n_minor"),
        (lambda: cylinder(0.0), "radius"),
        (lambda: cylinder(1.0, -2.0), "height"),
        (lambda: cylinder(1.0, 1.0, 2, 4), "n_around"),
        (lambda: cylinder(1.0, 1.0, 8, 0), "n_height"),
        (lambda: disk(0), "n_rings"),
        (lambda: disk(3, 2), "n_around"),
        (lambda: disk(3, radius=0), "radius"),
        (lambda: helicoid(width=0), "width"),
        (lambda: helicoid(turns=-1), "turns"),
        (lambda: helicoid(pitch=0), "pitch"),
        (lambda: helicoid(n_u=0), "n_u"),
        (lambda: helicoid(n_v=0), "n_v"),
        (lambda: catenoid(0.0), "c should"),
        (lambda: catenoid(1.0, 0.0), "height"),
        (lambda: catenoid(1.0, 1.0, 2), "n_around"),
        (lambda: catenoid(1.0, 1.0, 8, 0), "n_height"),
        (lambda: genus_surface(5), "genus should be"),
        (lambda: genus_surface(-1), "genus"),
        (lambda: genus_surface(2, R=1.0, r=0.6), "r < R/2"),
        (lambda: genus_surface(2, resolution=4), "too coarse"),
        (lambda: genus_surface(1, resolution=3), "resolution"),
    ],
)
def test_shape_argument_errors(call, match):
    with pytest.raises(DDGInputError, match=match):
        call()


_BOX = [[-1.5] * 3, [1.5] * 3]


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"fn": "not callable"}, "callable"),
        ({"bounds": [[0, 0, 0]]}, "bounds should be"),
        ({"bounds": [[0, 0, 0], [1, 1, np.nan]]}, "bounds should be"),
        ({"bounds": [["a", "b", "c"], [1, 1, 1]]}, "bounds should be"),
        ({"bounds": [[0, 0, 0], [1, 0, 1]]}, "max > min"),
        ({"resolution": 3}, "resolution"),
        ({"level": np.nan}, "level"),
        ({"level": 5.0}, "never crosses"),
        ({"smooth_iterations": -1}, "smooth_iterations"),
        ({"fn": lambda x, y, z: np.full(3, -1.0)}, "returned shape"),
        ({"fn": lambda x, y, z: np.where(x > 0, np.nan, x)}, "NaN or inf"),
    ],
)
def test_implicit_surface_errors(kwargs, match):
    args = {
        "fn": lambda x, y, z: np.sqrt(x**2 + y**2 + z**2) - 1.0,
        "bounds": _BOX,
        "resolution": 8,
    }
    args.update(kwargs)
    with pytest.raises(DDGInputError, match=match):
        implicit_surface(**args)
