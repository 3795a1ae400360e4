"""Tests of ddglib.parametrization: Tutte, harmonic and LSCM maps, energies, distortion, errors."""

from __future__ import annotations

import igl
import numpy as np
import pytest
from conftest import load_real_mesh

from ddglib import DDGInputError
from ddglib.mesh import boundary_loops, remove_unreferenced
from ddglib.operators import cotan_laplacian, uniform_laplacian
from ddglib.parametrization import (
    MapDistortion,
    conformal_energy,
    dirichlet_energy,
    harmonic_fold_example,
    harmonic_map,
    lscm,
    map_distortion,
    tutte_embedding,
)
from ddglib.shapes import cylinder, disk, icosphere, torus, uv_sphere


def _camelhead():
    return load_real_mesh("camelhead.off")


def hemisphere(n_lat=16, n_lon=32):
    """Upper half of a latitude-longitude unit sphere; its boundary is the equator."""
    V, F = uv_sphere(n_lat, n_lon)
    keep = (V[F][:, :, 2] >= -1e-12).all(axis=1)
    return remove_unreferenced(V, F[keep])


def cylinder_strip(n_around=12, n_height=6, angle=2.0, radius=1.0, height=1.5):
    """A piece of a cylinder (angles 0..angle): a developable disk, intrinsically flat."""
    t = np.linspace(0.0, angle, n_around + 1)
    z = np.linspace(0.0, height, n_height + 1)
    T, Z = np.meshgrid(t, z, indexing="ij")
    V = np.column_stack([radius * np.cos(T.ravel()), radius * np.sin(T.ravel()), Z.ravel()])
    i, j = np.meshgrid(np.arange(n_around), np.arange(n_height), indexing="ij")
    a = (i * (n_height + 1) + j).ravel()
    b, c, d = a + n_height + 1, a + n_height + 2, a + 1
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return V, F


def _signed_areas(UV, F):
    d1, d2 = UV[F[:, 1]] - UV[F[:, 0]], UV[F[:, 2]] - UV[F[:, 0]]
    return 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])


def _similarity_residual(X, Y, scale=True):
    """Max distance between Y and the best similarity (or rigid motion) image of X."""
    Xc, Yc = X - X.mean(axis=0), Y - Y.mean(axis=0)
    U, S, Wt = np.linalg.svd(Xc.T @ Yc)
    D = np.diag([1.0, np.sign(np.linalg.det(U @ Wt))])
    R = U @ D @ Wt
    s = np.trace(np.diag(S) @ D) / np.sum(Xc**2) if scale else 1.0
    return float(np.abs(s * Xc @ R - Yc).max()), s


FAN_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]])
FAN_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]])


# ------------------------------------------------------------------------------------------
# fixed-boundary maps by hand
# ------------------------------------------------------------------------------------------


def test_fan_by_hand():
    expected = np.array([[0.0, 0], [1, 0], [0, 1], [-1, 0], [0, -1]])
    for f in (tutte_embedding, harmonic_map):
        np.testing.assert_allclose(f(FAN_V, FAN_F), expected, rtol=0, atol=1e-15)
    # stretch it: Tutte still puts the centre at the mean of the (equally spaced) boundary
    V = FAN_V * [3.0, 1.0, 1.0]
    np.testing.assert_allclose(tutte_embedding(V, FAN_F), expected, rtol=0, atol=1e-15)


def test_arc_length_spacing_by_hand():
    # boundary edges of lengths sqrt2, 2*sqrt(5/4)... : a kite with one long side
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [-3, 0, 0], [0, -1, 0]])
    UV = tutte_embedding(V, FAN_F, boundary="arc_length")
    loop = boundary_loops(FAN_F)[0]
    np.testing.assert_array_equal(loop, [1, 2, 3, 4])
    length = np.linalg.norm(V[np.roll(loop, -1)] - V[loop], axis=1)
    angle = 2 * np.pi * np.concatenate([[0], np.cumsum(length)[:-1]]) / length.sum()
    circle = np.column_stack([np.cos(angle), np.sin(angle)])
    np.testing.assert_allclose(UV[loop], circle, atol=1e-15)
    np.testing.assert_allclose(UV[0], UV[loop].mean(axis=0), atol=1e-15)  # Tutte: the mean


def test_single_triangle_has_no_interior():
    V = [[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]
    UV = tutte_embedding(V, [[0, 1, 2]])
    a = 2 * np.pi * np.arange(3) / 3
    np.testing.assert_allclose(UV, np.column_stack([np.cos(a), np.sin(a)]), atol=1e-15)
    assert _signed_areas(UV, np.array([[0, 1, 2]]))[0] > 0


def test_orientation_follows_the_faces():
    V, F = disk(3)
    for f in (tutte_embedding, harmonic_map, lscm):
        assert (_signed_areas(f(V, F), F) > 0).all()
        assert (_signed_areas(f(V, F[:, ::-1]), F[:, ::-1]) > 0).all()


def test_harmonic_map_of_a_flat_disk_is_the_identity_up_to_scale():
    # cotan weights reproduce linear functions, and the boundary of disk() is a regular polygon
    # whose arc-length spacing is the uniform one, starting at angle 0
    for radius in (1.0, 2.5):
        V, F = disk(6, radius=radius)
        np.testing.assert_allclose(harmonic_map(V, F), V[:, :2] / radius, rtol=0, atol=1e-12)
    # irregular interior (boundary unchanged): still the identity
    rng = np.random.default_rng(0)
    V, F = disk(5)
    inner = np.flatnonzero(np.linalg.norm(V[:, :2], axis=1) < 0.9)
    V[inner, :2] += rng.uniform(-0.04, 0.04, size=(inner.size, 2))
    np.testing.assert_allclose(harmonic_map(V, F), V[:, :2], rtol=0, atol=1e-12)


def test_fixed_boundary_maps_solve_their_laplace_equation():
    V, F = hemisphere()
    loop = boundary_loops(F)[0]
    interior = np.setdiff1d(np.arange(len(V)), loop)
    maps = [(tutte_embedding, uniform_laplacian(F, len(V))), (harmonic_map, cotan_laplacian(V, F))]
    for f, L in maps:
        UV = f(V, F)
        np.testing.assert_allclose(np.linalg.norm(UV[loop], axis=1), 1.0, rtol=1e-14)
        assert (np.linalg.norm(UV[interior], axis=1) < 1).all()
        np.testing.assert_allclose((L @ UV)[interior], 0.0, atol=1e-12)


@pytest.mark.parametrize(("n_lat", "n_lon"), [(8, 16), (16, 32), (32, 64)])
def test_harmonic_map_of_a_hemisphere_converges_to_stereographic_projection(n_lat, n_lon):
    # stereographic projection from the south pole, (x, y) / (1 + z), is conformal, hence
    # harmonic, and is the identity on the equator: the smooth harmonic map with the same
    # boundary values. The discrete one converges at second order in the edge length h.
    V, F = hemisphere(n_lat, n_lon)
    UV = harmonic_map(V, F)
    S = V[:, :2] / (1 + V[:, 2:3])
    loop0 = boundary_loops(F)[0][0]
    c, s = V[loop0, 0], V[loop0, 1]  # the first loop vertex lands at (1, 0)
    R = np.array([[c, -s], [s, c]])
    h = np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1).max()
    assert np.abs(UV @ R.T - S).max() <= 0.02 * h**2
    # nearly conformal, increasingly so
    assert map_distortion(V, F, UV).summary()["conformal_mean"] < 1 + 2.5 * h**2


def test_harmonic_map_minimises_the_dirichlet_energy():
    V, F = hemisphere()
    loop = boundary_loops(F)[0]
    UV = harmonic_map(V, F)
    E = dirichlet_energy(V, F, UV).sum()
    # any other map with the same boundary values has more energy
    rng = np.random.default_rng(1)
    for _ in range(3):
        W = UV + 0.01 * rng.normal(size=UV.shape)
        W[loop] = UV[loop]
        assert dirichlet_energy(V, F, W).sum() > E
    assert dirichlet_energy(V, F, tutte_embedding(V, F, boundary="arc_length")).sum() > E
    # E_D >= area of the image (equality iff conformal): the unit disk's polygon area
    area = _signed_areas(UV, F).sum()
    assert E >= area > 0


def test_agrees_with_libigl_harmonic():
    V, F = _camelhead()
    loop = boundary_loops(F)[0]
    UV = harmonic_map(V, F)
    ref = igl.harmonic(V, F, loop.astype(np.int64), UV[loop], 1)
    np.testing.assert_allclose(UV, ref, rtol=0, atol=1e-9)
    # igl.map_vertices_to_circle spaces by arc length too (it starts where the loop starts)
    circle = igl.map_vertices_to_circle(V, loop.astype(np.int64))
    np.testing.assert_allclose(UV[loop], circle, rtol=0, atol=1e-12)


# ------------------------------------------------------------------------------------------
# Tutte never folds; harmonic maps can
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("boundary", ["uniform", "arc_length"])
def test_tutte_embedding_of_camelhead_has_no_flipped_triangle(boundary):
    V, F = _camelhead()
    UV = tutte_embedding(V, F, boundary=boundary)
    A = _signed_areas(UV, F)
    assert (A > 0).all()  # every triangle positively oriented, none degenerate
    np.testing.assert_allclose(A.sum(), igl.doublearea(UV, F).sum() / 2, rtol=1e-12)
    d = map_distortion(V, F, UV)
    assert d.flipped.sum() == 0 and d.degenerate.sum() == 0


@pytest.mark.parametrize("mesh", ["hemisphere", "strip", "fold", "irregular"])
def test_tutte_embedding_never_folds(mesh):
    if mesh == "hemisphere":
        V, F = hemisphere(12, 24)
    elif mesh == "strip":
        V, F = cylinder_strip()
    elif mesh == "fold":
        V, F = harmonic_fold_example()
    else:  # a random lift of a disk with jittered vertices
        rng = np.random.default_rng(2)
        V, F = disk(5)
        V = V + rng.uniform(-0.05, 0.05, size=V.shape)
    for boundary in ("uniform", "arc_length"):
        assert (_signed_areas(tutte_embedding(V, F, boundary=boundary), F) > 0).all()


def test_harmonic_map_folds_on_the_fold_example():
    V, F = harmonic_fold_example()
    L = cotan_laplacian(V, F).toarray()
    assert L[0, 3] < 0  # the negative weight that does it
    d_harm = map_distortion(V, F, harmonic_map(V, F))
    d_tutte = map_distortion(V, F, tutte_embedding(V, F))
    assert d_harm.flipped.sum() >= 1 and d_harm.flipped[0]
    assert d_tutte.flipped.sum() == 0
    # the interior vertex leaves the boundary polygon: Tutte's stays inside
    assert np.linalg.norm(harmonic_map(V, F)[0]) < 1
    assert d_harm.summary()["n_flipped"] == int(d_harm.flipped.sum())


# ------------------------------------------------------------------------------------------
# least-squares conformal maps
# ------------------------------------------------------------------------------------------


def test_lscm_of_a_planar_mesh_is_a_rigid_motion_of_it():
    rng = np.random.default_rng(3)
    V, F = disk(5)
    V[:, :2] += rng.uniform(-0.04, 0.04, size=(len(V), 2))  # irregular, still planar
    V[:, 0] *= 1.7
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    V3 = V @ Q.T + [1.0, -2.0, 0.5]  # a tilted plane in space
    UV = lscm(V3, F)
    residual, _ = _similarity_residual(V[:, :2], UV, scale=False)
    assert residual < 1e-10
    np.testing.assert_allclose(conformal_energy(V3, F, UV), 0.0, atol=1e-12)
    d = map_distortion(V3, F, UV)
    np.testing.assert_allclose(d.conformal, 1.0, rtol=1e-9)
    np.testing.assert_allclose(d.isometric, 1.0, rtol=1e-9)


def test_lscm_of_a_developable_strip_is_isometric_up_to_scale():
    V, F = cylinder_strip()
    d = map_distortion(V, F, lscm(V, F))
    np.testing.assert_allclose(d.conformal, 1.0, rtol=1e-9)
    np.testing.assert_allclose(d.area, 1.0, rtol=1e-9)
    np.testing.assert_allclose(d.isometric, 1.0, rtol=1e-9)


@pytest.mark.parametrize("mesh", ["camelhead", "hemisphere"])
def test_lscm_agrees_with_libigl(mesh):
    V, F = _camelhead() if mesh == "camelhead" else hemisphere()
    loop = boundary_loops(F)[0]
    pins = np.array([loop[0], loop[len(loop) // 2]])
    bc = np.array([[0.0, 0.0], [1.0, 0.0]])
    UV = lscm(V, F, pinned=pins, pinned_uv=bc)
    ref, _ = igl.lscm(V, F, pins, bc)
    np.testing.assert_allclose(UV, ref, rtol=0, atol=1e-8)
    # the default pinned positions (0, 0), (d, 0): the same map up to a similarity of scale 1/d
    residual, scale = _similarity_residual(lscm(V, F, pinned=pins), ref)
    assert residual < 1e-8
    np.testing.assert_allclose(scale, 1 / np.linalg.norm(V[pins[1]] - V[pins[0]]), rtol=1e-9)


def test_pinned_positions_only_choose_the_similarity():
    V, F = hemisphere()
    loop = boundary_loops(F)[0]
    pins = [loop[3], 0]
    a = lscm(V, F, pinned=pins)
    b = lscm(V, F, pinned=pins, pinned_uv=[[5.0, 1.0], [2.0, -3.0]])
    residual, _ = _similarity_residual(a, b)
    assert residual < 1e-9
    np.testing.assert_allclose(b[pins], [[5.0, 1.0], [2.0, -3.0]], atol=1e-14)
    # pinning other vertices changes the map, a little, on a curved surface
    c = lscm(V, F)
    residual, _ = _similarity_residual(a, c)
    assert 1e-6 < residual < 0.1 * np.ptp(c)
    ca = map_distortion(V, F, a).summary()["conformal_mean"]
    cc = map_distortion(V, F, c).summary()["conformal_mean"]
    np.testing.assert_allclose(ca, cc, rtol=0.05)
    # more pins than two: still honoured
    three = [loop[0], loop[5], loop[10]]
    c = lscm(V, F, pinned=three, pinned_uv=[[0, 0], [1, 0], [1, 1]])
    np.testing.assert_allclose(c[three], [[0, 0], [1, 0], [1, 1]], atol=1e-14)
    # on a developable strip any pins give the same map up to similarity
    V, F = cylinder_strip()
    residual, _ = _similarity_residual(lscm(V, F), lscm(V, F, pinned=[0, 5]))
    assert residual < 1e-9


def test_default_pins_are_the_farthest_boundary_pair_at_their_distance():
    V, F = _camelhead()
    loop = boundary_loops(F)[0]
    D = np.linalg.norm(V[loop][:, None] - V[loop][None], axis=2)
    a, b = np.unravel_index(np.argmax(D), D.shape)
    UV = lscm(V, F)
    pins = {loop[a], loop[b]}
    at_origin = [p for p in pins if np.allclose(UV[p], 0.0, atol=1e-14)]
    assert len(at_origin) == 1
    (other,) = pins - set(at_origin)
    np.testing.assert_allclose(UV[other], [D[a, b], 0.0], atol=1e-12)


def test_lscm_minimises_the_conformal_energy():
    V, F = hemisphere()
    UV = lscm(V, F)
    E = conformal_energy(V, F, UV)
    assert E >= 0
    # the harmonic map moved by a similarity onto the same two pins has more
    loop = boundary_loops(F)[0]
    D = np.linalg.norm(V[loop][:, None] - V[loop][None], axis=2)
    a, b = np.unravel_index(np.argmax(D), D.shape)
    p, q = (loop[a], loop[b]) if np.allclose(UV[loop[a]], 0) else (loop[b], loop[a])
    H = harmonic_map(V, F)
    z = (H[:, 0] - H[p, 0]) + 1j * (H[:, 1] - H[p, 1])
    w = z * (UV[q, 0] + 1j * UV[q, 1]) / z[q]
    H2 = np.column_stack([w.real, w.imag])
    assert conformal_energy(V, F, H2) > E
    # and LSCM beats Tutte by far on angle distortion
    lscm_c = map_distortion(V, F, UV).summary()["conformal_mean"]
    tutte_c = map_distortion(V, F, tutte_embedding(V, F)).summary()["conformal_mean"]
    assert lscm_c < 1.1 < tutte_c


def test_conformal_energy_equals_its_per_face_form():
    # E_C = sum_T A_T (sigma1 - sigma2)^2 / 2 for an orientation-preserving map
    V, F = _camelhead()
    UV = tutte_embedding(V, F)
    d = map_distortion(V, F, UV, normalize=False)
    expected = np.sum(d.surface_area * 0.5 * (d.sigma1 - d.sigma2) ** 2)
    np.testing.assert_allclose(conformal_energy(V, F, UV), expected, rtol=1e-9)
    # and E_D = sum_T A_T (sigma1^2 + sigma2^2) / 2
    np.testing.assert_allclose(
        dirichlet_energy(V, F, UV).sum(),
        np.sum(d.surface_area * 0.5 * (d.sigma1**2 + d.sigma2**2)),
        rtol=1e-9,
    )
    # a mirror image is maximally non-conformal: E_C = E_D + A
    mirrored = UV * [1.0, -1.0]
    np.testing.assert_allclose(
        conformal_energy(V, F, mirrored),
        dirichlet_energy(V, F, UV).sum() + _signed_areas(UV, F).sum(),
        rtol=1e-9,
    )


# ------------------------------------------------------------------------------------------
# distortion
# ------------------------------------------------------------------------------------------


def test_distortion_of_isometries_and_scalings():
    rng = np.random.default_rng(4)
    T2 = np.array([[0.0, 0], [2, 0.3], [0.4, 1.1]])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    V = np.column_stack([T2, np.zeros(3)]) @ Q.T + rng.normal(size=3)
    F = [[0, 1, 2]]
    d = map_distortion(V, F, T2)
    assert isinstance(d, MapDistortion)
    for field in ("sigma1", "sigma2", "conformal", "area", "isometric"):
        np.testing.assert_allclose(getattr(d, field), 1.0, rtol=1e-12, err_msg=field)
    area = 0.5 * abs(T2[1, 0] * T2[2, 1] - T2[1, 1] * T2[2, 0])
    np.testing.assert_allclose(d.surface_area, area, rtol=1e-12)
    raw = map_distortion(V, F, 3 * T2, normalize=False)
    np.testing.assert_allclose([raw.sigma1[0], raw.sigma2[0]], [3, 3], rtol=1e-12)
    got = [raw.conformal[0], raw.area[0], raw.isometric[0]]
    np.testing.assert_allclose(got, [1, 9, 3], rtol=1e-12)
    norm = map_distortion(V, F, 3 * T2)
    got = [norm.area[0], norm.isometric[0], norm.scale]
    np.testing.assert_allclose(got, [1, 1, 1 / 3], rtol=1e-12)
    # an anisotropic stretch by (4, 1): sigma = 4 and 1, conformal distortion 4
    s = map_distortion(V, F, T2 * [4.0, 1.0], normalize=False)
    np.testing.assert_allclose([s.sigma1[0], s.sigma2[0], s.conformal[0]], [4, 1, 4], rtol=1e-12)
    np.testing.assert_allclose(map_distortion(V, F, T2 * [4.0, 1.0]).isometric, 2.0, rtol=1e-12)


def test_closed_form_singular_values_match_numpy_svd():
    rng = np.random.default_rng(5)
    m = 500
    V = rng.normal(size=(3 * m, 3))
    F = np.arange(3 * m).reshape(m, 3)
    UV = rng.normal(size=(3 * m, 2))
    d = map_distortion(V, F, UV, normalize=False)
    E = np.stack([V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]], axis=2)  # (m, 3, 2)
    D = np.stack([UV[F[:, 1]] - UV[F[:, 0]], UV[F[:, 2]] - UV[F[:, 0]]], axis=2)  # (m, 2, 2)
    J = D @ np.linalg.pinv(E)  # (m, 2, 3): the differential on the tangent plane
    sv = np.linalg.svd(J, compute_uv=False)
    np.testing.assert_allclose(d.sigma1, sv[:, 0], rtol=1e-9)
    np.testing.assert_allclose(d.sigma2, sv[:, 1], rtol=1e-9, atol=1e-12)


def test_flipped_and_degenerate_faces():
    V, F = disk(2)
    UV = V[:, :2].copy()
    assert map_distortion(V, F, UV).flipped.sum() == 0
    # a mirror image: every face reversed, but consistently, so nothing is "flipped"
    d = map_distortion(V, F, UV * [-1.0, 1.0])
    assert d.flipped.sum() == 0 and (d.signed_area < 0).all()
    # push the centre vertex across a boundary edge: the faces around it fold
    W = UV.copy()
    W[0] = [2.0, 0.0]
    d = map_distortion(V, F, W)
    assert 0 < d.flipped.sum() < len(F) / 2
    np.testing.assert_array_equal(d.flipped, d.signed_area < 0)
    # collapse an edge: its faces are degenerate, with infinite distortion, not flipped
    W = UV.copy()
    W[1] = W[0]
    d = map_distortion(V, F, W)
    assert d.degenerate.any() and not d.flipped[d.degenerate].any()
    assert np.isinf(d.conformal[d.degenerate]).all() and np.isinf(d.isometric[d.degenerate]).all()
    s = d.summary()
    assert s["n_degenerate"] == int(d.degenerate.sum()) and np.isfinite(s["conformal_mean"])
    assert not any(isinstance(v, float) and np.isnan(v) for v in s.values())


def test_distortion_is_invariant_under_rigid_motion_of_the_surface():
    V, F = hemisphere()
    UV = lscm(V, F)
    rng = np.random.default_rng(6)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    a = map_distortion(V, F, UV)
    b = map_distortion(V @ Q.T + 1.0, F, UV)
    for field in ("sigma1", "sigma2", "conformal", "area", "isometric"):
        np.testing.assert_allclose(getattr(b, field), getattr(a, field), rtol=1e-10)
    # and the maps themselves are invariant too, for the same pins (the default pair, the
    # farthest apart, is not unique on this symmetric boundary: rounding picks one)
    pins = [0, boundary_loops(F)[0][7]]
    residual, _ = _similarity_residual(lscm(V @ Q.T + 1.0, F, pinned=pins), lscm(V, F, pinned=pins))
    assert residual < 1e-9


def test_summary_of_real_parametrizations():
    V, F = _camelhead()
    harm = map_distortion(V, F, harmonic_map(V, F)).summary()
    tutte = map_distortion(V, F, tutte_embedding(V, F)).summary()
    conf = map_distortion(V, F, lscm(V, F)).summary()
    assert tutte["n_flipped"] == 0 and conf["n_flipped"] == 0
    # cotan-based maps are far more conformal than Tutte's on this irregular mesh
    assert conf["conformal_mean"] < 1.2 and harm["conformal_mean"] < 1.2
    assert tutte["conformal_mean"] > 2.0
    assert set(conf) >= {"n_faces", "n_flipped", "frac_flipped", "conformal_mean", "area_min"}


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------


def _two_triangles_apart():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]])
    return V, np.array([[0, 1, 2], [3, 4, 5]])


def _torus_with_a_hole():
    V, F = torus(1.0, 0.4, 8, 6)
    return V, F[1:]


def _three_faces_on_an_edge():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    return V, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (_two_triangles_apart, "connected components"),
        (lambda: icosphere(1), "no boundary"),
        (lambda: cylinder(n_around=8, n_height=2), "several boundary loops"),
        (_torus_with_a_hole, "genus 1"),
        (_three_faces_on_an_edge, "manifold"),
    ],
)
@pytest.mark.parametrize("fn", [tutte_embedding, harmonic_map, lscm])
def test_not_a_disk(make, match, fn):
    V, F = make()
    with pytest.raises(DDGInputError, match=match):
        fn(V, F)


@pytest.mark.parametrize("name", ["spot.obj", "kitten.obj", "beetle.off", "airplane.ply"])
def test_real_meshes_that_are_not_disks(name):
    V, F = load_real_mesh(name)
    with pytest.raises(DDGInputError, match="not a disk|manifold|oriented"):
        tutte_embedding(V, F)


def test_other_errors():
    V, F = disk(2)
    with pytest.raises(DDGInputError, match="belong to no face"):
        tutte_embedding(np.concatenate([V, [[9.0, 9, 9]]]), F)
    with pytest.raises(DDGInputError, match="boundary must be one of"):
        tutte_embedding(V, F, boundary="chord")
    with pytest.raises(DDGInputError, match="boundary must be one of"):
        harmonic_map(V, F, boundary=None)
    Vd = V.copy()
    Vd[1] = Vd[0]  # a zero-area face
    for fn in (tutte_embedding, harmonic_map, lscm):
        with pytest.raises(DDGInputError, match="zero area"):
            fn(Vd, F)
    with pytest.raises(DDGInputError, match="V should have shape"):
        lscm(V[:, :2], F)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"pinned": [0]}, "at least 2"),
        ({"pinned": [[0, 1]]}, "1-D"),
        ({"pinned": [0.5, 1.0]}, "integer"),
        ({"pinned": [0, 99]}, "vertex index 99"),
        ({"pinned": [-1, 2]}, "vertex index -1"),
        ({"pinned": [3, 3]}, "repeats"),
        ({"pinned": [0, 1, 2]}, "pinned_uv too"),
        ({"pinned": [0, 1], "pinned_uv": [[0, 0]]}, "one row per pinned vertex"),
        ({"pinned": [0, 1], "pinned_uv": [[0, 0], [0, 0]]}, "same point"),
        ({"pinned": [0, 1], "pinned_uv": [[0, 0], [np.nan, 0]]}, "NaN"),
        ({"pinned_uv": [[0, 0], [1, 0]]}, "without pinned"),
    ],
)
def test_bad_pins(kwargs, match):
    V, F = disk(2)
    with pytest.raises(DDGInputError, match=match):
        lscm(V, F, **kwargs)


@pytest.mark.parametrize(
    ("UV", "match"),
    [
        (np.zeros((5, 2)), "one row per vertex"),
        (np.zeros((19, 3)), "UV should have shape"),
        (np.full((19, 2), np.inf), "NaN or inf"),
    ],
)
def test_bad_uv(UV, match):
    V, F = disk(2)
    assert len(V) == 19
    with pytest.raises(DDGInputError, match=match):
        map_distortion(V, F, UV)
    with pytest.raises(DDGInputError, match=match):
        conformal_energy(V, F, UV)


def test_bad_distortion_options():
    V, F = disk(2)
    with pytest.raises(DDGInputError, match="normalize"):
        map_distortion(V, F, V[:, :2], normalize="yes")
    with pytest.raises(DDGInputError, match="zero area"):
        map_distortion([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]], np.eye(3)[:, :2])
    with pytest.raises(DDGInputError, match="no boundary"):
        conformal_energy(*icosphere(1), np.zeros((42, 2)))
