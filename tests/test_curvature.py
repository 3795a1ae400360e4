"""Tests of ddglib.curvature: hand values, invariants, convergence on sphere / torus / cylinder,
libigl cross-checks, errors."""

from __future__ import annotations

import igl
import numpy as np
import pytest

from ddglib import DDGInputError
from ddglib.curvature import (
    PrincipalCurvatures,
    angle_defect,
    gaussian_curvature,
    mean_curvature,
    mean_curvature_normal,
    principal_curvatures,
)
from ddglib.mesh import boundary_vertex_mask, remove_unreferenced
from ddglib.operators import cotan_laplacian, face_areas, mass_matrix, vertex_normals
from ddglib.shapes import cylinder, disk, icosphere, torus, uv_sphere

METHODS = ("formula", "taubin", "rusinkiewicz")

# ------------------------------------------------------------------------------------------
# small meshes derived by hand
# ------------------------------------------------------------------------------------------

TRI_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])  # right angle at vertex 0
TRI_F = np.array([[0, 1, 2]])

TET_V = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])  # regular, |v| = √3
TET_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])

OCT_V = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
OCT_F = np.array(
    [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
)

# the unit cube, two outward triangles per side; vertex index = 4x + 2y + z
CUBE_V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
CUBE_QUADS = np.array(
    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
)
CUBE_F = np.concatenate([CUBE_QUADS[:, [0, 1, 2]], CUBE_QUADS[:, [0, 2, 3]]])


def cube_with_centres():
    """The cube with a vertex at the centre of each side, fanned into four triangles."""
    centres = CUBE_V[CUBE_QUADS].mean(axis=1)
    V = np.vstack([CUBE_V, centres])
    c = 8 + np.arange(6)
    F = np.concatenate(
        [np.column_stack([CUBE_QUADS[:, k], CUBE_QUADS[:, (k + 1) % 4], c]) for k in range(4)]
    )
    return V, F


def torus_exact(V, R, r):
    """Exact κ1 ≤ κ2 of ddglib.torus at its vertices (cos v from the distance to the z axis)."""
    cos_v = (np.hypot(V[:, 0], V[:, 1]) - R) / r
    return cos_v / (R + r * cos_v), np.full(V.shape[0], 1.0 / r)


def random_rotation(seed=0):
    Q, R = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


def max_err(pc: PrincipalCurvatures, k1, k2, mask=slice(None)):
    return max(np.abs(pc.k1 - k1)[mask].max(), np.abs(pc.k2 - k2)[mask].max())


# ------------------------------------------------------------------------------------------
# hand values
# ------------------------------------------------------------------------------------------


def test_defects_of_a_single_triangle():
    """All three vertices are on the boundary: defect π − θ (the turning angle of the boundary)."""
    np.testing.assert_allclose(
        angle_defect(TRI_V, TRI_F), [np.pi / 2, 3 * np.pi / 4, 3 * np.pi / 4], rtol=1e-15
    )
    V = np.array([[0.0, 0, 0], [2, 0, 0], [0.5, 1.3, 0.2]])
    theta = np.array(
        [
            np.arccos(
                np.dot(V[1] - V[0], V[2] - V[0])
                / np.linalg.norm(V[1] - V[0])
                / np.linalg.norm(V[2] - V[0])
            ),
            np.arccos(
                np.dot(V[0] - V[1], V[2] - V[1])
                / np.linalg.norm(V[0] - V[1])
                / np.linalg.norm(V[2] - V[1])
            ),
            np.arccos(
                np.dot(V[0] - V[2], V[1] - V[2])
                / np.linalg.norm(V[0] - V[2])
                / np.linalg.norm(V[1] - V[2])
            ),
        ]
    )
    np.testing.assert_allclose(angle_defect(V, TRI_F), np.pi - theta, rtol=1e-13)
    assert angle_defect(V, TRI_F).sum() == pytest.approx(2 * np.pi, rel=1e-15)


def test_regular_tetrahedron():
    """Three 60° angles per vertex: defect π; K = π / (cell area) with cells a third of 4 faces."""
    np.testing.assert_allclose(angle_defect(TET_V, TET_F), np.full(4, np.pi), rtol=1e-14)
    face = face_areas(TET_V, TET_F)[0]
    np.testing.assert_allclose(
        gaussian_curvature(TET_V, TET_F), np.full(4, np.pi / face), rtol=1e-14
    )
    # H n = (1 / 4A) Σ (cot α + cot β)(x_i − x_j) with cot 60° = 1/√3 on all three edges
    Hn = mean_curvature_normal(TET_V, TET_F)
    expected = (2 / np.sqrt(3)) * (3 * TET_V - (TET_V.sum(axis=0) - TET_V)) / (4 * face)
    np.testing.assert_allclose(Hn, expected, rtol=1e-14)
    np.testing.assert_allclose(
        mean_curvature(TET_V, TET_F), np.linalg.norm(expected, axis=1), rtol=1e-14
    )


def test_cube_defects():
    """Three right angles at a corner: defect π/2 (however the sides are triangulated)."""
    np.testing.assert_allclose(angle_defect(CUBE_V, CUBE_F), np.full(8, np.pi / 2), rtol=1e-14)
    V, F = cube_with_centres()
    delta = angle_defect(V, F)
    np.testing.assert_allclose(delta[:8], np.pi / 2, rtol=1e-14)
    np.testing.assert_allclose(delta[8:], 0, atol=1e-14)  # flat side centres: 4 × 90°
    # the flat centres have zero mean curvature normal and zero Gaussian curvature
    np.testing.assert_allclose(mean_curvature_normal(V, F)[8:], 0, atol=1e-14)
    np.testing.assert_allclose(gaussian_curvature(V, F)[8:], 0, atol=1e-14)


def test_octahedron_all_methods():
    """Symmetric vertices: every method gives κ1 = κ2, the same value, positive outward."""
    np.testing.assert_allclose(angle_defect(OCT_V, OCT_F), np.full(6, 2 * np.pi / 3), rtol=1e-14)
    for method in ("taubin", "rusinkiewicz"):
        pc = principal_curvatures(OCT_V, OCT_F, method)
        np.testing.assert_allclose(pc.k1, pc.k2, rtol=1e-12)
        assert np.all(pc.k1 > 0)
    # Taubin's κ along every edge is exactly 1 (2 n·(v − u)/|v − u|² with the true normal)
    np.testing.assert_allclose(principal_curvatures(OCT_V, OCT_F, "taubin").k1, 1, rtol=1e-14)
    pc = principal_curvatures(OCT_V, OCT_F, "formula")
    assert pc.d1 is None and pc.d2 is None
    np.testing.assert_allclose(pc.k1 + pc.k2, 2 * mean_curvature(OCT_V, OCT_F), rtol=1e-14)


# ------------------------------------------------------------------------------------------
# invariants
# ------------------------------------------------------------------------------------------


def check_curvature_invariants(V, F, name):
    n = V.shape[0]
    boundary = boundary_vertex_mask(F, n)
    delta = angle_defect(V, F)
    K = gaussian_curvature(V, F)
    M = mass_matrix(V, F).diagonal()
    np.testing.assert_allclose(K * M, delta, rtol=1e-12, atol=1e-15, err_msg=name)
    # H n is −½ M⁻¹ L V with the assembled operators
    Hn = mean_curvature_normal(V, F)
    np.testing.assert_allclose(
        Hn,
        -0.5 * (cotan_laplacian(V, F) @ V) / M[:, None],
        rtol=1e-9,
        atol=1e-9 * np.abs(Hn).max(),
        err_msg=name,
    )
    H = mean_curvature(V, F)
    np.testing.assert_allclose(np.abs(H), np.linalg.norm(Hn, axis=1), rtol=1e-14, err_msg=name)
    N = vertex_normals(V, F)
    # H has the sign of ⟨H n, N⟩ (up to rounding where H n is nearly tangent)
    assert np.all(H * np.einsum("ij,ij->i", Hn, N) >= -1e-12 * H**2), name
    for method in METHODS:
        pc = principal_curvatures(V, F, method)
        assert np.all(pc.k1 <= pc.k2) and np.isfinite(pc.k1).all() and np.isfinite(pc.k2).all(), (
            name,
            method,
        )
        if method == "formula":
            # where H² ≥ K the formula splits H and K exactly
            ok = H**2 >= K
            np.testing.assert_allclose(
                (pc.k1 + pc.k2)[ok] / 2, H[ok], rtol=1e-12, atol=1e-12, err_msg=name
            )
            np.testing.assert_allclose(
                (pc.k1 * pc.k2)[ok], K[ok], rtol=1e-9, atol=1e-13 * (H**2).max()
            )
            continue
        Nm = vertex_normals(V, F, "max")
        for d in (pc.d1, pc.d2):
            np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1, rtol=1e-12, err_msg=name)
            np.testing.assert_allclose(np.einsum("ij,ij->i", d, Nm), 0, atol=1e-12, err_msg=name)
        np.testing.assert_allclose(np.einsum("ij,ij->i", pc.d1, pc.d2), 0, atol=1e-12, err_msg=name)
        np.testing.assert_allclose(np.cross(pc.d1, pc.d2), Nm, atol=1e-12, err_msg=name)
    return boundary


@pytest.mark.parametrize(
    "name, mesh",
    [
        ("icosphere", icosphere(2)),
        ("uv_sphere", uv_sphere(8, 12)),
        ("torus", torus(1.0, 0.4, 24, 12)),
        ("cylinder", cylinder(1.0, 2.0, 16, 6)),
        ("disk", disk(4)),
    ],
)
def test_invariants_on_kit_meshes(name, mesh):
    check_curvature_invariants(*mesh, name)


def test_invariants_and_libigl_on_real_meshes(real_mesh):
    name, V, F = real_mesh
    V, F = remove_unreferenced(V, F)  # pointwise curvatures need a cell at every vertex
    boundary = check_curvature_invariants(V, F, name)
    # libigl's defect is 2π − Σθ everywhere: equal inside, π more on the boundary
    delta, delta_igl = angle_defect(V, F), igl.gaussian_curvature(V, F)
    np.testing.assert_allclose(delta[~boundary], delta_igl[~boundary], atol=1e-12)
    np.testing.assert_allclose(delta_igl[boundary] - delta[boundary], np.pi, atol=1e-12)


def test_rigid_motion_scale_and_orientation():
    V, F = torus(1.0, 0.4, 24, 12)
    Q, t, s = random_rotation(5), np.array([1.0, 2.0, -3.0]), 2.5
    W = s * V @ Q.T + t
    np.testing.assert_allclose(angle_defect(W, F), angle_defect(V, F), atol=1e-12)
    np.testing.assert_allclose(
        gaussian_curvature(W, F), gaussian_curvature(V, F) / s**2, rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(
        mean_curvature(W, F), mean_curvature(V, F) / s, rtol=1e-10, atol=1e-12
    )
    np.testing.assert_allclose(
        mean_curvature_normal(W, F), mean_curvature_normal(V, F) @ Q.T / s, atol=1e-11
    )
    for method in METHODS:
        a, b = principal_curvatures(V, F, method), principal_curvatures(W, F, method)
        np.testing.assert_allclose(b.k1, a.k1 / s, rtol=1e-9, atol=1e-11)
        np.testing.assert_allclose(b.k2, a.k2 / s, rtol=1e-9, atol=1e-11)
        if method != "formula":  # directions rotate with the surface, up to sign
            np.testing.assert_allclose(
                np.abs(np.einsum("ij,ij->i", b.d1, a.d1 @ Q.T)), 1, atol=1e-8
            )
    # flipping every face: H, κ change sign (and swap), H n and the defects do not
    Fr = F[:, ::-1]
    np.testing.assert_allclose(mean_curvature(V, Fr), -mean_curvature(V, F), rtol=1e-13)
    np.testing.assert_allclose(
        mean_curvature_normal(V, Fr), mean_curvature_normal(V, F), atol=1e-13
    )
    np.testing.assert_allclose(angle_defect(V, Fr), angle_defect(V, F), atol=1e-13)
    for method in METHODS:
        a, b = principal_curvatures(V, F, method), principal_curvatures(V, Fr, method)
        np.testing.assert_allclose(b.k1, -a.k2, rtol=1e-9, atol=1e-11)
        np.testing.assert_allclose(b.k2, -a.k1, rtol=1e-9, atol=1e-11)


def test_unreferenced_vertices():
    """The defect of an unused vertex is 0; pointwise curvatures there are refused."""
    V = np.vstack([TET_V, [[9.0, 9.0, 9.0]]])
    np.testing.assert_allclose(angle_defect(V, TET_F), [np.pi] * 4 + [0.0], rtol=1e-14)
    for fn in (gaussian_curvature, mean_curvature_normal, mean_curvature):
        with pytest.raises(
            DDGInputError,
            match="1 vertex/vertices of V belong to no face.*vertex 4.*remove_unreferenced",
        ):
            fn(V, TET_F)
    for method in METHODS:
        with pytest.raises(DDGInputError, match="belong to no face"):
            principal_curvatures(V, TET_F, method)


# ------------------------------------------------------------------------------------------
# convergence to the smooth answers
# ------------------------------------------------------------------------------------------


def test_sphere_convergence():
    """Icospheres of radius 2: H → 1/2 and K → 1/4 at second order, κ1 = κ2 = 1/2."""
    r = 2.0
    err_H, err_K, hs = [], [], []
    for level in (2, 3, 4):
        V, F = icosphere(level, radius=r)
        h = np.sqrt(face_areas(V, F).mean())
        hs.append(h)
        err_H.append(np.abs(mean_curvature(V, F) - 1 / r).max())
        err_K.append(np.abs(gaussian_curvature(V, F) - 1 / r**2).max())
        # the vector's tangential error is first order at the irregular vertices; its length,
        # the mean curvature, converges at second order
        np.testing.assert_allclose(mean_curvature_normal(V, F), V / r**2, atol=0.03 * h)
        pc = principal_curvatures(V, F, "formula")
        assert max_err(pc, 1 / r, 1 / r) <= 0.01 * h**2
        # Max normals are exact on a sphere, and so is Rusinkiewicz's estimate
        pc = principal_curvatures(V, F, "rusinkiewicz")
        assert max_err(pc, 1 / r, 1 / r) <= 1e-12
        # Taubin: the mean is right; the split is biased by the uneven spread of edge directions
        pc = principal_curvatures(V, F, "taubin")
        np.testing.assert_allclose((pc.k1 + pc.k2) / 2, 1 / r, rtol=1e-11)
        assert max_err(pc, 1 / r, 1 / r) <= 0.3 / r
    for eH, eK, h in zip(err_H, err_K, hs, strict=True):
        assert eH <= 0.01 * h**2 and eK <= 0.06 * h**2, (eH, eK, h)
    assert err_H[2] < err_H[1] / 3 < err_H[0] / 9
    assert err_K[2] < err_K[1] / 3 < err_K[0] / 9


def test_sphere_of_any_radius_and_uv_sphere():
    """H = 1/r, K = 1/r² up to the resolution on a latitude-longitude sphere too."""
    for r in (0.1, 1.0, 30.0):
        V, F = uv_sphere(32, 64, radius=r)
        np.testing.assert_allclose(mean_curvature(V, F) * r, 1, atol=2e-3)
        np.testing.assert_allclose(gaussian_curvature(V, F) * r**2, 1, atol=5e-3)
        pc = principal_curvatures(V, F, "rusinkiewicz")
        np.testing.assert_allclose(np.c_[pc.k1, pc.k2] * r, 1, atol=1e-9)


def test_torus_convergence():
    """K, H, κ1, κ2 against cos v / (R + r cos v) and 1/r, second order on the regular grid."""
    R, r = 1.0, 0.4
    errs = {key: [] for key in ("H", "K", "formula", "rusinkiewicz")}
    for n_major, n_minor in ((24, 12), (48, 24), (96, 48)):
        V, F = torus(R, r, n_major, n_minor)
        h = 2 * np.pi * r / n_minor
        k1, k2 = torus_exact(V, R, r)
        errs["H"].append(np.abs(mean_curvature(V, F) - (k1 + k2) / 2).max() / h**2)
        errs["K"].append(np.abs(gaussian_curvature(V, F) - k1 * k2).max() / h**2)
        for method in ("formula", "rusinkiewicz"):
            errs[method].append(max_err(principal_curvatures(V, F, method), k1, k2) / h**2)
    # error / h² stays bounded (and nearly constant): second-order convergence
    bounds = {"H": 1.0, "K": 5.0, "formula": 2.0, "rusinkiewicz": 5.0}
    for key, values in errs.items():
        assert max(values) <= bounds[key], (key, values)
        assert values[-1] <= 1.2 * values[0], (key, values)


def test_torus_principal_directions():
    """Away from umbilics the directions are those of the parallels (κ1) and meridians (κ2)."""
    V, F = torus(1.0, 0.4, 48, 24)
    along_u = np.column_stack([-V[:, 1], V[:, 0], np.zeros(V.shape[0])])
    along_u /= np.linalg.norm(along_u, axis=1)[:, None]
    pc = principal_curvatures(V, F, "rusinkiewicz")
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", pc.d1, along_u)), 1, atol=1e-4)
    np.testing.assert_allclose(np.einsum("ij,ij->i", pc.d2, along_u), 0, atol=1e-2)


def test_taubin_is_biased_on_the_torus_grid():
    """Taubin's split of κ1, κ2 does not converge on the split-quad grid (documented)."""
    R, r = 1.0, 0.4
    errors = []
    for n_major, n_minor in ((24, 12), (48, 24)):
        V, F = torus(R, r, n_major, n_minor)
        errors.append(max_err(principal_curvatures(V, F, "taubin"), *torus_exact(V, R, r)))
    assert errors[1] > 0.5 * errors[0] > 0.1


def test_cylinder_interior_and_boundary():
    """Inside: H = 1/(2r), K = 0, κ = (0, 1/r). On the boundary the cotan H blows up like 1/h."""
    rad = 1.0
    V, F = cylinder(rad, 2.0, 32, 16)
    b = boundary_vertex_mask(F, V.shape[0])
    np.testing.assert_allclose(mean_curvature(V, F)[~b], 1 / (2 * rad), rtol=1e-12)
    np.testing.assert_allclose(gaussian_curvature(V, F)[~b], 0, atol=1e-12)
    for method in ("formula", "rusinkiewicz"):
        pc = principal_curvatures(V, F, method)
        np.testing.assert_allclose(pc.k1[~b], 0, atol=1e-10)
        np.testing.assert_allclose(pc.k2[~b], 1 / rad, rtol=1e-10)
    # Rusinkiewicz also stays right on the boundary; the cotan formula does not
    pc = principal_curvatures(V, F, "rusinkiewicz")
    np.testing.assert_allclose(
        np.c_[pc.k1[b], pc.k2[b]], np.c_[0 * pc.k1[b], pc.k2[b] * 0 + 1], atol=1e-10
    )
    h = 2.0 / 16
    assert np.all(mean_curvature(V, F)[b] > 0.5 / h)
    # the strip is flat and its rims are geodesics: every boundary defect is 0 (π − 2 · 90°)
    np.testing.assert_allclose(angle_defect(V, F), 0, atol=1e-12)


def test_flat_disk():
    V, F = disk(6)
    b = boundary_vertex_mask(F, V.shape[0])
    np.testing.assert_allclose(gaussian_curvature(V, F)[~b], 0, atol=1e-10)
    np.testing.assert_allclose(mean_curvature_normal(V, F)[~b], 0, atol=1e-10)
    np.testing.assert_allclose(
        angle_defect(V, F)[b].sum(), 2 * np.pi, rtol=1e-13
    )  # turning number 1
    for method in ("taubin", "rusinkiewicz"):
        pc = principal_curvatures(V, F, method)
        np.testing.assert_allclose(np.c_[pc.k1, pc.k2], 0, atol=1e-12)


# ------------------------------------------------------------------------------------------
# libigl
# ------------------------------------------------------------------------------------------


def test_gaussian_curvature_against_libigl_on_a_disk():
    V, F = disk(5)
    b = boundary_vertex_mask(F, V.shape[0])
    delta_igl = igl.gaussian_curvature(V, F)
    np.testing.assert_allclose(angle_defect(V, F)[~b], delta_igl[~b], atol=1e-13)
    np.testing.assert_allclose(delta_igl[b] - angle_defect(V, F)[b], np.pi, atol=1e-13)
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI).diagonal()
    np.testing.assert_allclose(gaussian_curvature(V, F)[~b], (delta_igl / M)[~b], atol=1e-12)


def igl_principal(V, F):
    """``igl.principal_curvature`` sorted as (κ1 ≤ κ2); it returns (PD1 max, PD2 min, PV1 max,
    PV2 min, bad vertices), with the same sign convention (positive on an outward sphere)."""
    out = igl.principal_curvature(V, F)
    return out[3], out[2]


def test_libigl_sign_convention():
    V, F = icosphere(3)
    k1, k2 = igl_principal(V, F)
    assert np.all(k1 > 0) and np.all(k2 >= k1)
    k1r, _ = igl_principal(V, F[:, ::-1])
    assert np.all(k1r < 0)


@pytest.mark.parametrize("level", [2, 3, 4])
def test_accuracy_against_libigl_on_spheres(level):
    """On icospheres Rusinkiewicz and the formula beat libigl's quadric fit (exact curvature 1)."""
    V, F = icosphere(level)
    err_igl = max_err(PrincipalCurvatures(*igl_principal(V, F), None, None), 1.0, 1.0)
    for method in ("formula", "rusinkiewicz"):
        assert max_err(principal_curvatures(V, F, method), 1.0, 1.0) <= err_igl, method


@pytest.mark.parametrize("n_major, n_minor", [(24, 12), (48, 24), (96, 48)])
def test_accuracy_against_libigl_on_tori(n_major, n_minor):
    R, r = 1.0, 0.4
    V, F = torus(R, r, n_major, n_minor)
    k1, k2 = torus_exact(V, R, r)
    err_igl = max_err(PrincipalCurvatures(*igl_principal(V, F), None, None), k1, k2)
    for method in ("formula", "rusinkiewicz"):
        assert max_err(principal_curvatures(V, F, method), k1, k2) <= err_igl, method


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------

ALL = [
    angle_defect,
    gaussian_curvature,
    mean_curvature_normal,
    mean_curvature,
    principal_curvatures,
]


@pytest.mark.parametrize("fn", ALL)
@pytest.mark.parametrize(
    "V, F, message",
    [
        (TRI_V[:, :2], TRI_F, r"V should have shape \(n, 3\)"),
        (np.array([[0.0, 0, 0], [1, np.inf, 0], [0, 1, 0]]), TRI_F, "NaN or inf"),
        (TRI_V, [[0, 1, 5]], "vertex index 5"),
        (TRI_V, [[0, 2, 2]], "repeat a vertex"),
        (TRI_V, [[0, 1, 2, 0]], r"F should have shape \(m, 3\)"),
        (np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]), TRI_F, "zero area.*row 0"),
        ("abc", TRI_F, "V should hold real numbers|could not be read|V should have shape"),
    ],
)
def test_bad_meshes(fn, V, F, message):
    with pytest.raises(DDGInputError, match=message):
        fn(V, F)


def test_bad_method():
    with pytest.raises(
        DDGInputError, match="method must be one of 'formula', 'taubin', 'rusinkiewicz'"
    ):
        principal_curvatures(TET_V, TET_F, method="quadric")


def test_folded_mesh_has_no_vertex_normals():
    F = np.array([[0, 1, 2], [0, 2, 1]])
    for fn in (mean_curvature, lambda V, F: principal_curvatures(V, F, "rusinkiewicz")):
        with pytest.raises(DDGInputError, match="cancel out"):
            fn(TRI_V, F)
