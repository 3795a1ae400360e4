"""Tests of ddglib.gauss_bonnet: Σ angle defect = 2πχ exactly, on hand-made, kit and real meshes."""

from __future__ import annotations

import igl
import numpy as np
import pytest
from conftest import shared_mesh_path

from ddglib import DDGInputError
from ddglib.curvature import angle_defect
from ddglib.gauss_bonnet import gauss_bonnet_residual, total_gaussian_curvature
from ddglib.io import load_mesh
from ddglib.mesh import boundary_vertex_mask, euler_characteristic
from ddglib.shapes import cylinder, disk, genus_surface, icosphere, torus, uv_sphere

TRI_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
TRI_F = np.array([[0, 1, 2]])
TET_V = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
TET_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])
CUBE_V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
CUBE_QUADS = np.array(
    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
)
CUBE_F = np.concatenate([CUBE_QUADS[:, [0, 1, 2]], CUBE_QUADS[:, [0, 2, 3]]])


def test_hand_meshes():
    """Tetrahedron and cube: 4π (χ = 2); one triangle: 2π (χ = 1, all of it boundary turning)."""
    assert total_gaussian_curvature(TET_V, TET_F) == pytest.approx(4 * np.pi, rel=1e-14)
    assert total_gaussian_curvature(CUBE_V, CUBE_F) == pytest.approx(4 * np.pi, rel=1e-14)
    assert total_gaussian_curvature(TRI_V, TRI_F) == pytest.approx(2 * np.pi, rel=1e-14)
    for V, F in ((TET_V, TET_F), (CUBE_V, CUBE_F), (TRI_V, TRI_F)):
        assert abs(gauss_bonnet_residual(V, F)) < 1e-13
    # an open box (cube without its top): χ = 1, one boundary loop
    open_box = CUBE_F[~np.isin(np.arange(12), [5, 11])]
    assert total_gaussian_curvature(CUBE_V, open_box) == pytest.approx(2 * np.pi, rel=1e-14)


def test_boundary_term_is_needed():
    """Without the π − Σθ boundary rule the sum is off by π per boundary vertex (libigl's sum)."""
    V, F = disk(4)
    nb = int(boundary_vertex_mask(F, V.shape[0]).sum())
    assert total_gaussian_curvature(V, F) == pytest.approx(2 * np.pi, rel=1e-13)
    assert np.sum(igl.gaussian_curvature(V, F)) == pytest.approx(2 * np.pi + nb * np.pi, rel=1e-13)


KIT = {
    "icosphere": (icosphere(3), 2),
    "uv_sphere": (uv_sphere(10, 20), 2),
    "torus": (torus(1.0, 0.4, 32, 16), 0),
    "cylinder": (cylinder(1.0, 1.0, 24, 4), 0),
    "disk": (disk(5), 1),
    "genus 2": (genus_surface(2, resolution=8), -2),
}


@pytest.mark.parametrize("name", list(KIT))
def test_kit_meshes(name):
    (V, F), chi = KIT[name]
    assert euler_characteristic(V, F) == chi
    assert total_gaussian_curvature(V, F) == pytest.approx(2 * np.pi * chi, abs=1e-9)
    assert abs(gauss_bonnet_residual(V, F)) < 1e-9


def test_real_meshes(real_mesh):
    name, V, F = real_mesh
    assert abs(gauss_bonnet_residual(V, F)) < 1e-9, name
    # the vertices no face uses (the bunny has 1113) contribute nothing
    assert total_gaussian_curvature(V, F) == pytest.approx(
        2 * np.pi * euler_characteristic(V, F), abs=1e-9
    )


def test_topological_invariance():
    """Moving the vertices anywhere (no face collapsing) leaves the total unchanged: 4π."""
    V, F = icosphere(2)
    rng = np.random.default_rng(7)
    for _ in range(3):
        W = V * rng.uniform(0.5, 2.0, size=(V.shape[0], 1)) + 0.05 * rng.normal(size=V.shape)
        assert total_gaussian_curvature(W, F) == pytest.approx(4 * np.pi, abs=1e-10)
    # scaling and moving the surface change nothing either
    assert total_gaussian_curvature(1e6 * V + 3.0, F) == pytest.approx(4 * np.pi, abs=1e-10)
    # the individual defects, of course, do change
    assert not np.allclose(angle_defect(W, F), angle_defect(V, F))


def test_non_manifold_mesh_breaks_the_identity():
    """Two triangles touching at one vertex (a bowtie): the pinched vertex has two boundary
    wedges but gets a single π, so the sum is π more than 2πχ."""
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]])
    F = np.array([[0, 1, 2], [0, 3, 4]])
    assert euler_characteristic(V, F) == 1
    assert total_gaussian_curvature(V, F) == pytest.approx(3 * np.pi, rel=1e-14)
    assert gauss_bonnet_residual(V, F) == pytest.approx(np.pi, rel=1e-13)


def test_dirty_real_mesh():
    """airplane.ply is non-manifold: the residual is a multiple of π, far from zero."""
    V, F = load_mesh(shared_mesh_path("airplane.ply"))
    residual = gauss_bonnet_residual(V, F)
    assert abs(residual) > 1.0
    assert residual / np.pi == pytest.approx(round(residual / np.pi), abs=1e-9)


@pytest.mark.parametrize("fn", [total_gaussian_curvature, gauss_bonnet_residual])
@pytest.mark.parametrize(
    "V, F, message",
    [
        (TRI_V[:, :2], TRI_F, r"V should have shape \(n, 3\)"),
        (np.array([[0.0, 0, 0], [1, 0, np.nan], [0, 1, 0]]), TRI_F, "NaN or inf"),
        (TRI_V, [[0, 1, 3]], "vertex index 3"),
        (TRI_V, [[1, 1, 2]], "repeat a vertex"),
        (np.array([[0.0, 0, 0], [1, 0, 0], [3, 0, 0]]), TRI_F, "zero area"),
    ],
)
def test_bad_meshes(fn, V, F, message):
    with pytest.raises(DDGInputError, match=message):
        fn(V, F)
