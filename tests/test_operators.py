"""Tests of ddglib.operators: hand values, invariants on every mesh, convergence, libigl, errors."""

from __future__ import annotations

import igl
import numpy as np
import pytest
import scipy.sparse as sp

from ddglib import DDGInputError
from ddglib.mesh import boundary_edges, edges, remove_unreferenced
from ddglib.operators import (
    corner_angles,
    cotan_laplacian,
    cotangent_weights,
    dirichlet_energy,
    edge_cotan_weights,
    enclosed_volume,
    face_areas,
    face_gradient,
    face_normals,
    gradient,
    mass_matrix,
    mean_edge_length,
    uniform_laplacian,
    vertex_normals,
)
from ddglib.shapes import cylinder, disk, icosphere, torus, uv_sphere

# ------------------------------------------------------------------------------------------
# small meshes derived by hand
# ------------------------------------------------------------------------------------------

TRI_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])  # right angle at vertex 0
TRI_F = np.array([[0, 1, 2]])

# regular tetrahedron inscribed in the sphere of radius sqrt(3), faces outward
TET_V = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
TET_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])

# obtuse triangle: 120° at vertex 0
OBT_V = np.array([[0.0, 0, 0], [1, 0, 0], [np.cos(2 * np.pi / 3), np.sin(2 * np.pi / 3), 0]])


def kit_meshes():
    """Procedural meshes of every kind: closed genus 0 and 1, open with one and two loops."""
    return {
        "icosphere": icosphere(2),
        "uv_sphere": uv_sphere(8, 12, radius=1.5),
        "torus": torus(1.0, 0.4, 24, 12),
        "cylinder": cylinder(1.0, 2.0, 16, 6),
        "disk": disk(4),
    }


KIT = kit_meshes()


def random_rotation(seed=0):
    Q, R = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


# ------------------------------------------------------------------------------------------
# hand values
# ------------------------------------------------------------------------------------------


def test_single_triangle_by_hand():
    np.testing.assert_allclose(face_areas(TRI_V, TRI_F), [0.5], rtol=1e-15)
    np.testing.assert_allclose(face_normals(TRI_V, TRI_F), [[0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(face_normals(TRI_V, TRI_F[:, ::-1]), [[0, 0, -1]], atol=1e-15)
    np.testing.assert_allclose(
        corner_angles(TRI_V, TRI_F), [[np.pi / 2, np.pi / 4, np.pi / 4]], rtol=1e-15
    )
    np.testing.assert_allclose(cotangent_weights(TRI_V, TRI_F), [[0, 1, 1]], atol=1e-15)
    # ½ cot 45° on the legs, ½ cot 90° = 0 on the hypotenuse
    L = cotan_laplacian(TRI_V, TRI_F).toarray()
    np.testing.assert_allclose(L, [[-1, 0.5, 0.5], [0.5, -0.5, 0], [0.5, 0, -0.5]], atol=1e-15)
    # right angle: the circumcentre is the hypotenuse midpoint, Voronoi = mixed = (A/2, A/4, A/4)
    for kind in ("mixed", "voronoi"):
        np.testing.assert_allclose(
            mass_matrix(TRI_V, TRI_F, kind).diagonal(), [0.25, 0.125, 0.125], rtol=1e-14
        )
    np.testing.assert_allclose(
        mass_matrix(TRI_V, TRI_F, "barycentric").diagonal(), [1 / 6] * 3, rtol=1e-15
    )
    np.testing.assert_allclose(vertex_normals(TRI_V, TRI_F), [[0, 0, 1]] * 3, atol=1e-15)


def test_gradient_of_a_linear_function_on_one_triangle():
    G = gradient(TRI_V, TRI_F)
    assert G.shape == (3, 3)
    np.testing.assert_allclose(G.toarray(), [[-1, 1, 0], [-1, 0, 1], [0, 0, 0]], atol=1e-15)
    # a tilted triangle: the gradient of u(x) = a·x is the projection of a onto the face plane
    V = np.array([[0.0, 0, 0], [2, 0, 1], [0, 1, 1]])
    a = np.array([0.3, -1.2, 2.0])
    n = face_normals(V, TRI_F)[0]
    g = (gradient(V, TRI_F) @ (V @ a)).reshape(3, 1).T[0]
    np.testing.assert_allclose(g, a - (a @ n) * n, atol=1e-14)


def test_regular_tetrahedron_by_hand():
    side = 2 * np.sqrt(2)
    np.testing.assert_allclose(face_areas(TET_V, TET_F), [np.sqrt(3) / 4 * side**2] * 4, rtol=1e-14)
    np.testing.assert_allclose(corner_angles(TET_V, TET_F), np.full((4, 3), np.pi / 3), rtol=1e-14)
    np.testing.assert_allclose(
        cotangent_weights(TET_V, TET_F), np.full((4, 3), 1 / np.sqrt(3)), rtol=1e-14
    )
    # every edge: ½ (cot 60° + cot 60°) = 1/√3; every vertex has three edges
    L = cotan_laplacian(TET_V, TET_F).toarray()
    expected = np.full((4, 4), 1 / np.sqrt(3))
    np.fill_diagonal(expected, -3 / np.sqrt(3))
    np.testing.assert_allclose(L, expected, rtol=1e-14)
    # equilateral faces: every kind of cell is a third of each face
    area = face_areas(TET_V, TET_F)[0]
    for kind in ("mixed", "voronoi", "barycentric"):
        np.testing.assert_allclose(
            mass_matrix(TET_V, TET_F, kind).diagonal(), [area] * 4, rtol=1e-14
        )
    for weighting in ("uniform", "area", "angle", "max"):
        np.testing.assert_allclose(
            vertex_normals(TET_V, TET_F, weighting), TET_V / np.sqrt(3), atol=1e-15
        )


def test_obtuse_triangle_cells():
    """120° at corner 0: mixed gives A/2, A/4, A/4; the circumcentric cells give A, 0, 0."""
    A = face_areas(OBT_V, TRI_F)[0]
    np.testing.assert_allclose(
        mass_matrix(OBT_V, TRI_F, "mixed").diagonal(), [A / 2, A / 4, A / 4], rtol=1e-14
    )
    vor = mass_matrix(OBT_V, TRI_F, "voronoi").diagonal()
    # by hand: legs of length 1, opposite side √3, angles 120°, 30°, 30°;
    # corner 1: (|e_10|² cot θ_2 + |e_12|² cot θ_0) / 8 = (1·√3 + 3·(−1/√3)) / 8 = 0
    cot30, cot120 = np.sqrt(3), -1 / np.sqrt(3)
    expected = [
        (1 * cot30 + 1 * cot30) / 8,
        (1 * cot30 + 3 * cot120) / 8,
        (1 * cot30 + 3 * cot120) / 8,
    ]
    np.testing.assert_allclose(vor, expected, atol=1e-15)
    np.testing.assert_allclose(vor, [A, 0, 0], atol=1e-15)


def test_voronoi_share_can_be_negative():
    """A very obtuse triangle: the circumcentre lies far outside, the acute corners' shares < 0."""
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 0.05, 0]])
    cells = mass_matrix(V, TRI_F, "voronoi").diagonal()
    assert cells[0] < 0 and cells[1] < 0 < cells[2]
    np.testing.assert_allclose(cells.sum(), face_areas(V, TRI_F).sum(), rtol=1e-13)
    assert np.all(mass_matrix(V, TRI_F, "mixed").diagonal() > 0)


def test_uniform_laplacian_by_hand():
    F = np.array([[0, 1, 2], [2, 1, 3]])  # two triangles; vertex 4 is unused
    L = uniform_laplacian(F, 5).toarray()
    expected = np.array(
        [
            [-2, 1, 1, 0, 0],
            [1, -3, 1, 1, 0],
            [1, 1, -3, 1, 0],
            [0, 1, 1, -2, 0],
            [0, 0, 0, 0, 0],
        ],
        dtype=float,
    )
    np.testing.assert_array_equal(L, expected)
    Ln = uniform_laplacian(F, 5, normalized=True).toarray()
    deg = np.array([2, 3, 3, 2, 1])  # 1 only to avoid 0/0 in the expected row of vertex 4
    exp_n = (expected - np.diag(np.diag(expected))) / deg[:, None] - np.diag([1, 1, 1, 1, 0])
    np.testing.assert_allclose(Ln, exp_n, rtol=1e-15)
    np.testing.assert_allclose(Ln @ np.ones(5), 0, atol=1e-15)


def test_dirichlet_energy_by_hand():
    # u = x on the unit right triangle: |∇u| = 1 on area ½
    assert dirichlet_energy(TRI_V, TRI_F, [0.0, 1.0, 0.0]) == pytest.approx(0.25, rel=1e-15)
    # several functions at once, and constants have zero energy
    U = np.array([[0.0, 5.0], [1.0, 5.0], [0.0, 5.0]])
    np.testing.assert_allclose(dirichlet_energy(TRI_V, TRI_F, U), [0.25, 0.0], atol=1e-15)


# ------------------------------------------------------------------------------------------
# invariants on every mesh
# ------------------------------------------------------------------------------------------


def check_operator_invariants(V, F, name):
    """Every property of the operators that holds exactly on any manifold mesh."""
    n = V.shape[0]
    area = face_areas(V, F)
    L = cotan_laplacian(V, F)
    scale = abs(L).max()
    assert L.shape == (n, n) and sp.isspmatrix_csr(L), name
    assert abs(L - L.T).max() == 0, name  # exactly symmetric
    np.testing.assert_allclose(L @ np.ones(n), 0, atol=1e-12 * scale, err_msg=name)
    # L = −Gᵀ diag(A, A, A) G: the stiffness matrix of linear finite elements, hence NSD
    G = gradient(V, F)
    A3 = sp.diags(np.tile(area, 3))
    assert abs(L + G.T @ A3 @ G).max() <= 1e-10 * scale, name
    x = np.random.default_rng(1).normal(size=(n, 4))
    assert np.all(np.einsum("ij,ij->j", x, L @ x) <= 1e-12 * scale * n), name
    np.testing.assert_allclose(G @ np.ones(n), 0, atol=1e-9 * abs(G).max(), err_msg=name)
    # Dirichlet energy two ways
    gx = (G @ x[:, 0]).reshape(3, -1)
    np.testing.assert_allclose(
        dirichlet_energy(V, F, x[:, 0]),
        0.5 * np.sum(area * (gx**2).sum(axis=0)),
        rtol=1e-9,
        err_msg=name,
    )
    # every face's area is shared out completely, whatever the kind of cell
    for kind in ("barycentric", "mixed", "voronoi"):
        M = mass_matrix(V, F, kind)
        assert M.shape == (n, n) and M.nnz <= n, name
        np.testing.assert_allclose(M.sum(), area.sum(), rtol=1e-12, err_msg=f"{name} {kind}")
    used = np.bincount(F.ravel(), minlength=n) > 0
    assert np.all(mass_matrix(V, F).diagonal()[used] > 0), name
    np.testing.assert_allclose(corner_angles(V, F).sum(axis=1), np.pi, rtol=1e-13, err_msg=name)
    for weighting in ("uniform", "area", "angle", "max"):
        N = vertex_normals(V, F, weighting)
        np.testing.assert_allclose(np.linalg.norm(N[used], axis=1), 1, rtol=1e-13, err_msg=name)
    # the graph Laplacian: symmetric, rows sum to zero, degrees on the diagonal
    U = uniform_laplacian(F, n)
    assert abs(U - U.T).max() == 0 and np.all(U @ np.ones(n) == 0), name
    np.testing.assert_array_equal(-U.diagonal(), np.bincount(edges(F).ravel(), minlength=n))


@pytest.mark.parametrize("name", list(KIT))
def test_invariants_on_kit_meshes(name):
    V, F = KIT[name]
    check_operator_invariants(V, F, name)


def test_invariants_and_libigl_on_real_meshes(real_mesh):
    name, V, F = real_mesh
    check_operator_invariants(V, F, name)
    check_against_libigl(V, F, name)


def test_rigid_motion_and_scale():
    """Angles, cotangents, L are invariant; areas and masses scale with s², gradients with 1/s."""
    V, F = KIT["torus"]
    Q, t, s = random_rotation(3), np.array([0.3, -2.0, 5.0]), 3.7
    W = s * V @ Q.T + t
    np.testing.assert_allclose(corner_angles(W, F), corner_angles(V, F), rtol=1e-12)
    np.testing.assert_allclose(
        cotangent_weights(W, F), cotangent_weights(V, F), rtol=1e-10, atol=1e-12
    )
    np.testing.assert_allclose(
        cotan_laplacian(W, F).toarray(), cotan_laplacian(V, F).toarray(), atol=1e-11
    )
    np.testing.assert_allclose(face_areas(W, F), s**2 * face_areas(V, F), rtol=1e-12)
    for kind in ("barycentric", "mixed", "voronoi"):
        np.testing.assert_allclose(
            mass_matrix(W, F, kind).diagonal(),
            s**2 * mass_matrix(V, F, kind).diagonal(),
            rtol=1e-11,
        )
    np.testing.assert_allclose(face_normals(W, F), face_normals(V, F) @ Q.T, atol=1e-13)
    for weighting in ("uniform", "area", "angle", "max"):
        np.testing.assert_allclose(
            vertex_normals(W, F, weighting), vertex_normals(V, F, weighting) @ Q.T, atol=1e-12
        )
    # the gradient of the same function rotates and shrinks by 1/s
    u = np.sin(V[:, 0]) + V[:, 2]
    m = F.shape[0]
    gV = (gradient(V, F) @ u).reshape(3, m).T
    gW = (gradient(W, F) @ u).reshape(3, m).T
    np.testing.assert_allclose(gW, gV @ Q.T / s, atol=1e-12)
    # and the Dirichlet energy of a surface is scale invariant
    assert dirichlet_energy(W, F, u) == pytest.approx(dirichlet_energy(V, F, u), rel=1e-11)
    # extreme scales (libigl's test habit): still symmetric, still L·1 = 0, same matrix
    for s in (1e-8, 1e8):
        L = cotan_laplacian(s * V, F)
        np.testing.assert_allclose(L.toarray(), cotan_laplacian(V, F).toarray(), atol=1e-9)
        np.testing.assert_allclose(L @ np.ones(V.shape[0]), 0, atol=1e-12)


def test_orientation_flip():
    """Reversing every face flips face and vertex normals; the operators do not change."""
    V, F = KIT["icosphere"]
    Fr = F[:, ::-1]
    np.testing.assert_allclose(face_normals(V, Fr), -face_normals(V, F), atol=1e-15)
    np.testing.assert_allclose(vertex_normals(V, Fr), -vertex_normals(V, F), atol=1e-15)
    np.testing.assert_allclose(
        cotan_laplacian(V, Fr).toarray(), cotan_laplacian(V, F).toarray(), atol=1e-15
    )
    np.testing.assert_allclose(
        mass_matrix(V, Fr).diagonal(), mass_matrix(V, F).diagonal(), rtol=1e-15
    )


def test_unreferenced_vertices():
    """Unused vertices get empty rows: zero mass, zero normal, a zero Laplacian row."""
    V, F = KIT["icosphere"]
    V2 = np.vstack([V, [[5.0, 5.0, 5.0]]])
    n = V.shape[0]
    assert mass_matrix(V2, F).diagonal()[n] == 0
    np.testing.assert_array_equal(vertex_normals(V2, F)[n], 0)
    assert abs(cotan_laplacian(V2, F)[n]).sum() == 0
    assert abs(uniform_laplacian(F, n + 1, normalized=True)[n]).sum() == 0
    np.testing.assert_allclose(vertex_normals(V2, F)[:n], vertex_normals(V, F), atol=0)


# ------------------------------------------------------------------------------------------
# convergence to the smooth answers
# ------------------------------------------------------------------------------------------


def test_vertex_normals_converge_on_spheres():
    """On icospheres angle/area normals err by O(h); Max's weights are exact on a sphere."""
    errors = {}
    for level in (2, 3, 4):
        V, F = icosphere(level, radius=2.0)
        exact = V / 2.0
        np.testing.assert_allclose(vertex_normals(V, F, "max"), exact, atol=1e-13)
        errors[level] = np.abs(vertex_normals(V, F, "angle") - exact).max()
    h = {level: np.sqrt(face_areas(*icosphere(level, 2.0)).mean()) for level in errors}
    for level, err in errors.items():
        assert err <= 0.05 * h[level], (level, err)  # first order, with a small constant
    assert errors[4] < errors[3] < errors[2]


def test_laplace_beltrami_converges_on_spheres():
    """M⁻¹ L z → Δz = −2z/r² on the sphere of radius r.

    Pointwise, the error is first order in h at the icosphere's irregular vertices (its normal
    part, the mean curvature, converges at second order: see test_curvature).
    """
    r = 1.5
    errors, hs = [], []
    for level in (2, 3, 4):
        V, F = icosphere(level, radius=r)
        lap = (cotan_laplacian(V, F) @ V[:, 2]) / mass_matrix(V, F).diagonal()
        errors.append(np.abs(lap + 2 * V[:, 2] / r**2).max())
        hs.append(np.sqrt(face_areas(V, F).mean()))
    for err, h in zip(errors, hs, strict=True):
        assert err <= 0.1 * h
    assert errors[1] < errors[0] / 1.7 and errors[2] < errors[1] / 1.7


def test_gradient_is_exact_for_linear_functions():
    V, F = KIT["torus"]
    a = np.array([1.0, -2.0, 0.5])
    N = face_normals(V, F)
    g = (gradient(V, F) @ (V @ a)).reshape(3, -1).T
    np.testing.assert_allclose(g, a - (N @ a)[:, None] * N, atol=1e-12)


def test_mass_of_sphere_and_torus():
    """Total mass → exact surface area: 4πr² and 4π²Rr (the mesh is inscribed, so from below)."""
    for level in (3, 4):
        V, F = icosphere(level)
        total = mass_matrix(V, F).sum()
        assert 4 * np.pi * (1 - 5.0 / 4**level) < total < 4 * np.pi
    V, F = torus(1.0, 0.4, 96, 48)
    assert mass_matrix(V, F).sum() == pytest.approx(4 * np.pi**2 * 0.4, rel=2e-3)


# ------------------------------------------------------------------------------------------
# libigl computes the same quantities
# ------------------------------------------------------------------------------------------


def check_against_libigl(V, F, name):
    L = cotan_laplacian(V, F)
    Li = igl.cotmatrix(V, F)
    assert abs(L - Li).max() <= 1e-12 * abs(Li).max(), name
    for kind, t in (
        ("mixed", igl.MASSMATRIX_TYPE_VORONOI),
        ("barycentric", igl.MASSMATRIX_TYPE_BARYCENTRIC),
    ):
        Mi = igl.massmatrix(V, F, t).diagonal()
        np.testing.assert_allclose(
            mass_matrix(V, F, kind).diagonal(),
            Mi,
            rtol=1e-12,
            atol=1e-14 * Mi.max(),
            err_msg=f"{name} {kind}",
        )
    G, Gi = gradient(V, F), igl.grad(V, F)
    assert abs(G - Gi).max() <= 1e-12 * abs(Gi).max(), name
    np.testing.assert_allclose(
        face_normals(V, F), igl.per_face_normals(V, F, np.zeros(3)), atol=1e-14
    )
    Vu, Fu = remove_unreferenced(V, F)  # libigl gives NaN normals at unused vertices
    for weighting, t in (
        ("uniform", igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_UNIFORM),
        ("area", igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA),
        ("angle", igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_ANGLE),
    ):
        np.testing.assert_allclose(
            vertex_normals(Vu, Fu, weighting),
            igl.per_vertex_normals(Vu, Fu, t),
            atol=1e-12,
            err_msg=f"{name} {weighting}",
        )


@pytest.mark.parametrize("name", list(KIT))
def test_libigl_on_kit_meshes(name):
    check_against_libigl(*KIT[name], name)


def test_uniform_laplacian_matches_libigl_adjacency():
    V, F = KIT["torus"]
    A = igl.adjacency_matrix(F)
    expected = A - sp.diags(np.asarray(A.sum(axis=1), dtype=float).ravel())
    assert abs(uniform_laplacian(F, V.shape[0]) - expected).max() == 0


# ------------------------------------------------------------------------------------------
# per-edge weights, mesh size, face gradients, enclosed volume
# ------------------------------------------------------------------------------------------


def test_area_gradient_is_minus_L_V():
    """Finite differences of the total area: grad Area = -L V (not -L V / 2, not -2 L V)."""
    V, F = icosphere(1)
    V = V * [1.0, 0.8, 1.3] + 0.05 * np.random.default_rng(2).normal(size=V.shape)
    eps = 1e-6
    grad = np.zeros_like(V)
    for i in range(V.shape[0]):  # a check by finite differences, coordinate by coordinate
        for k in range(3):
            d = np.zeros_like(V)
            d[i, k] = eps
            grad[i, k] = (face_areas(V + d, F).sum() - face_areas(V - d, F).sum()) / (2 * eps)
    LV = cotan_laplacian(V, F) @ V
    np.testing.assert_allclose(grad, -LV, rtol=0, atol=1e-8)
    # -1/2 L V is the integrated mean curvature normal: H n A_i = A_i / r outward on a sphere
    Vs, Fs = icosphere(4, radius=2.0)
    Hn_int = -0.5 * (cotan_laplacian(Vs, Fs) @ Vs)
    A = mass_matrix(Vs, Fs).diagonal()
    np.testing.assert_allclose(Hn_int, (A / 2.0)[:, None] * Vs / 2.0, rtol=0, atol=2e-3 * A.max())


def test_mean_edge_length_by_hand_and_libigl():
    assert mean_edge_length(TRI_V, TRI_F) == pytest.approx((2 + np.sqrt(2)) / 3, rel=1e-15)
    assert mean_edge_length(TET_V, TET_F) == pytest.approx(2 * np.sqrt(2), rel=1e-15)
    for name, (V, F) in KIT.items():
        h = mean_edge_length(V, F)
        np.testing.assert_allclose(h, igl.avg_edge_length(V, F), rtol=1e-12, err_msg=name)
        np.testing.assert_allclose(mean_edge_length(3.0 * V + 1.0, F), 3 * h, rtol=1e-13)
    # an edge shared by two faces counts once
    V2 = np.array([[0.0, 0, 0], [4, 0, 0], [0, 1, 0], [4, 1, 0]])
    expected = (4 + 1 + 4 + 1 + 17**0.5) / 5
    assert mean_edge_length(V2, [[0, 1, 2], [1, 3, 2]]) == pytest.approx(expected, rel=1e-15)
    assert mean_edge_length(DEGENERATE_V, DEGENERATE_F) > 0  # zero-area faces are fine here


def check_edge_weights(V, F, name):
    E, w, angle_sum = edge_cotan_weights(V, F)
    np.testing.assert_array_equal(E, edges(F))
    L = cotan_laplacian(V, F)
    np.testing.assert_allclose(w, np.asarray(L[E[:, 0], E[:, 1]]).ravel(), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(angle_sum.sum(), np.pi * F.shape[0], rtol=1e-12, err_msg=name)
    # negative weight <=> opposite angles sum past pi (interior) or pi/2 (boundary edge)
    n = V.shape[0]
    B = np.sort(boundary_edges(F), axis=1)
    on_boundary = np.isin(E[:, 0] * n + E[:, 1], B[:, 0] * n + B[:, 1])
    limit = np.where(on_boundary, np.pi / 2, np.pi)
    clear = np.abs(angle_sum - limit) > 1e-9
    np.testing.assert_array_equal((w < 0)[clear], (angle_sum > limit)[clear], err_msg=name)
    assert np.all(angle_sum < np.where(on_boundary, np.pi, 2 * np.pi)), name


def test_edge_cotan_weights_by_hand():
    E, w, angle_sum = edge_cotan_weights(TRI_V, TRI_F)
    assert E.tolist() == [[0, 1], [0, 2], [1, 2]]
    np.testing.assert_allclose(w, [0.5, 0.5, 0.0], atol=1e-15)
    np.testing.assert_allclose(angle_sum, [np.pi / 4, np.pi / 4, np.pi / 2], rtol=1e-15)
    # regular tetrahedron: every edge sees two 60° angles, weight cot 60° = 1/sqrt(3)
    E, w, angle_sum = edge_cotan_weights(TET_V, TET_F)
    np.testing.assert_allclose(w, 1 / np.sqrt(3), rtol=1e-14)
    np.testing.assert_allclose(angle_sum, 2 * np.pi / 3, rtol=1e-14)
    # two flat triangles over a long diagonal: the angles opposite it sum past pi
    V = np.array([[0.0, 0, 0], [4, 0, 0], [2, 0.5, 0], [2, -0.5, 0]])
    E, w, angle_sum = edge_cotan_weights(V, [[0, 1, 2], [1, 0, 3]])
    diagonal = E.tolist().index([0, 1])
    assert angle_sum[diagonal] > np.pi and w[diagonal] < 0


@pytest.mark.parametrize("name", list(KIT))
def test_edge_cotan_weights_on_kit_meshes(name):
    check_edge_weights(*KIT[name], name)


def test_edge_cotan_weights_on_real_meshes(real_mesh):
    name, V, F = real_mesh
    check_edge_weights(V, F, name)


def test_face_gradient_matches_the_gradient_matrix():
    V, F = KIT["torus"]
    u = np.random.default_rng(3).normal(size=(V.shape[0], 2))
    g = face_gradient(V, F, u)
    assert g.shape == (F.shape[0], 3, 2)
    for k in range(2):
        np.testing.assert_array_equal(face_gradient(V, F, u[:, k]), g[:, :, k])
        np.testing.assert_array_equal(g[:, :, k], (gradient(V, F) @ u[:, k]).reshape(3, -1).T)
    # in the face plane; exact on linear functions
    N = face_normals(V, F)
    np.testing.assert_allclose(np.einsum("ij,ij->i", g[:, :, 0], N), 0, atol=1e-12)
    a = np.array([0.3, -1.2, 2.0])
    ga = face_gradient(V, F, V @ a)
    np.testing.assert_allclose(ga, a - (N @ a)[:, None] * N, atol=1e-12)


CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
CUBE_F = np.array(
    [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1]]
    + [[2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
)


def test_enclosed_volume_by_hand():
    assert enclosed_volume(TET_V, TET_F) == pytest.approx(8 / 3, rel=1e-14)
    assert enclosed_volume(TET_V, TET_F[:, ::-1]) == pytest.approx(-8 / 3, rel=1e-14)
    for shift in ([0, 0, 0], [10.0, -3.0, 7.0]):  # closed: the origin does not matter
        assert enclosed_volume(2.0 * CUBE_V + shift, CUBE_F) == pytest.approx(8.0, rel=1e-12)
    # an open surface: the cone from the origin, which moves with the origin
    Vd, Fd = disk(3)
    assert enclosed_volume(Vd, Fd) == 0.0
    lifted = enclosed_volume(Vd + [0, 0, 1.0], Fd)
    assert lifted == pytest.approx(face_areas(Vd, Fd).sum() / 3, rel=1e-12)


def test_enclosed_volume_converges_on_sphere_and_torus():
    err = [abs(enclosed_volume(*icosphere(s, radius=1.5)) - 4.5 * np.pi) for s in (2, 3, 4)]
    assert 3.8 < err[0] / err[1] < 4.2 and 3.8 < err[1] / err[2] < 4.2, err  # O(h^2)
    exact = 2 * np.pi**2 * 1.0 * 0.4**2
    err = [abs(enclosed_volume(*torus(1.0, 0.4, 2 * k, k)) - exact) for k in (16, 32, 64)]
    assert 3.8 < err[0] / err[1] < 4.2 and 3.8 < err[1] / err[2] < 4.2, err
    assert err[-1] < 3e-3 * exact
    Q = random_rotation(5)
    V, F = icosphere(2)
    np.testing.assert_allclose(
        enclosed_volume(2.0 * V @ Q.T + [1, 2, 3], F), 8 * enclosed_volume(V, F), rtol=1e-12
    )


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------

DEGENERATE_V = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])  # face 0 is collinear
DEGENERATE_F = np.array([[0, 1, 2], [0, 1, 3]])


@pytest.mark.parametrize(
    "fn",
    [
        face_normals,
        corner_angles,
        cotangent_weights,
        vertex_normals,
        gradient,
        cotan_laplacian,
        mass_matrix,
        edge_cotan_weights,
        lambda V, F: face_gradient(V, F, np.zeros(len(V))),
    ],
)
def test_zero_area_faces_are_refused(fn):
    with pytest.raises(DDGInputError, match="zero area.*row 0"):
        fn(DEGENERATE_V, DEGENERATE_F)


def test_zero_area_faces_where_harmless():
    np.testing.assert_allclose(face_areas(DEGENERATE_V, DEGENERATE_F), [0, 0.5], atol=1e-16)
    masses = mass_matrix(DEGENERATE_V, DEGENERATE_F, "barycentric").diagonal()
    np.testing.assert_allclose(masses, [1 / 6, 1 / 6, 0, 1 / 6], rtol=1e-15)


ALL_VF = [
    face_areas,
    face_normals,
    corner_angles,
    cotangent_weights,
    vertex_normals,
    gradient,
    cotan_laplacian,
    mass_matrix,
    mean_edge_length,
    edge_cotan_weights,
    enclosed_volume,
]


@pytest.mark.parametrize("fn", ALL_VF)
@pytest.mark.parametrize(
    "V, F, message",
    [
        (TRI_V[:, :2], TRI_F, r"V should have shape \(n, 3\)"),
        (np.array([[0.0, 0, 0], [1, 0, np.nan], [0, 1, 0]]), TRI_F, "NaN or inf"),
        (TRI_V, [[0, 1, 3]], "vertex index 3"),
        (TRI_V, [[0, 1, -1]], "negative vertex index"),
        (TRI_V, [[0, 1, 1]], "repeat a vertex"),
        (TRI_V, [[0, 1]], r"F should have shape \(m, 3\)"),
        (TRI_V, [[0.0, 1.5, 2.0]], "integer vertex indices"),
        (TRI_V, np.zeros((0, 3), dtype=int), "F is empty"),
        (None, TRI_F, "V is None"),
    ],
)
def test_bad_meshes(fn, V, F, message):
    with pytest.raises(DDGInputError, match=message):
        fn(V, F)


def test_bad_choices():
    with pytest.raises(DDGInputError, match="weighting must be one of"):
        vertex_normals(TRI_V, TRI_F, weighting="cotan")
    with pytest.raises(DDGInputError, match="kind must be one of"):
        mass_matrix(TRI_V, TRI_F, kind="full")


def test_bad_uniform_laplacian_arguments():
    with pytest.raises(DDGInputError, match="n should be an integer"):
        uniform_laplacian(TRI_F, 0)
    with pytest.raises(DDGInputError, match="n should be an integer"):
        uniform_laplacian(TRI_F, 3.0)
    with pytest.raises(DDGInputError, match="vertex index 2"):
        uniform_laplacian(TRI_F, 2)
    with pytest.raises(DDGInputError, match="normalized should be True or False"):
        uniform_laplacian(TRI_F, 3, normalized="yes")


def test_bad_dirichlet_values():
    for fn in (dirichlet_energy, face_gradient):
        with pytest.raises(DDGInputError, match="u should have one row per vertex"):
            fn(TRI_V, TRI_F, [0.0, 1.0])
        with pytest.raises(DDGInputError, match="u has NaN"):
            fn(TRI_V, TRI_F, [0.0, np.nan, 1.0])
    with pytest.raises(DDGInputError, match=r"F should have shape \(m, 3\)"):
        face_gradient(TRI_V, [[0, 1]], [0.0, 1.0, 2.0])


def test_cancelling_face_normals():
    """A face listed twice with opposite orientations: no normal is defined at its vertices."""
    F = np.array([[0, 1, 2], [0, 2, 1]])
    with pytest.raises(DDGInputError, match="cancel out.*first is vertex 0"):
        vertex_normals(TRI_V, F)
