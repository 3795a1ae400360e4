"""The blocked twins of ddglib._fused compute what the readable formulas compute.

Public functions run their readable formula up to ``_fused.BLOCK`` faces and the fused twin
above. Here both run on the same meshes: the readable one with ``BLOCK`` raised out of reach,
the twin with blocks of 97 faces and a buffer of a few blocks, so that every mesh spans many
blocks and several bincount flushes (and a last, partial block).
"""

from __future__ import annotations

import numpy as np
import pytest

import ddglib
from ddglib import DDGInputError, _fused
from ddglib.shapes import disk, genus_surface, perturb, torus

SMALL_BLOCK = 97


def _meshes():
    V, F = torus(2.0, 0.7, 40, 24)  # 1920 faces: many blocks
    yield "jittered torus", perturb(V, 0.05, seed=3), F
    V, F = disk(12)
    yield "jittered disk (boundary)", perturb(V, 0.02, seed=4), F
    V, F = genus_surface(2, resolution=10)
    yield "genus-2 marching cubes (irregular)", V, F


MESHES = list(_meshes())


@pytest.fixture(params=MESHES, ids=[name for name, _, _ in MESHES])
def mesh(request, monkeypatch):
    """A mesh, with the public functions held to their readable formulas and the twins' buffer
    shrunk to five small blocks."""
    monkeypatch.setattr(_fused, "BLOCK", 10**9)
    monkeypatch.setattr(_fused, "CHUNK", 5 * SMALL_BLOCK)
    return request.param


def _close(got, expected, name):
    scale = max(float(np.max(np.abs(expected))), 1.0)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-13 * scale, err_msg=name)


@pytest.mark.parametrize(
    "name, twin",
    [
        ("face_areas", _fused.face_areas),
        ("face_normals", _fused.face_normals),
        ("corner_angles", _fused.corner_angles),
        ("cotangent_weights", _fused.cotangents),
        ("squared_edge_lengths", _fused.squared_edge_lengths),
    ],
)
def test_per_face_formulas(mesh, name, twin):
    label, V, F = mesh
    _close(twin(V, F, block=SMALL_BLOCK), getattr(ddglib, name)(V, F), f"{name} on {label}")


@pytest.mark.parametrize("kind", ["mixed", "voronoi", "barycentric"])
def test_corner_areas(mesh, kind):
    label, V, F = mesh
    expected = ddglib.corner_areas(V, F, kind)
    _close(_fused.corner_areas(V, F, kind, block=SMALL_BLOCK), expected, label)


@pytest.mark.parametrize("weighting", ["uniform", "area", "angle", "max"])
def test_vertex_normal_sums(mesh, weighting):
    label, V, F = mesh
    S, total = _fused.vertex_normal_sums(V, F, weighting, block=SMALL_BLOCK)
    N = ddglib.vertex_normals(V, F, weighting)
    _close(S / np.linalg.norm(S, axis=1, keepdims=True), N, f"{weighting} normals on {label}")
    alpha = {
        "uniform": np.ones(F.shape),
        "area": np.repeat(ddglib.face_areas(V, F)[:, None], 3, axis=1),
        "angle": ddglib.corner_angles(V, F),
    }.get(weighting)
    if alpha is not None:  # the total weight at each vertex
        _close(total, ddglib.vertex_sums(F, alpha, len(V)), f"{weighting} weights on {label}")


def test_laplacian_of_positions(mesh):
    label, V, F = mesh
    expected = ddglib.cotan_laplacian(V, F) @ V
    _close(_fused.laplacian_of_positions(V, F, block=SMALL_BLOCK), expected, label)


def test_vertex_angle_sums(mesh):
    label, V, F = mesh
    expected = ddglib.vertex_sums(F, ddglib.corner_angles(V, F), len(V))
    _close(_fused.vertex_angle_sums(V, F, block=SMALL_BLOCK), expected, label)


@pytest.mark.parametrize("method", ["taubin", "rusinkiewicz"])
def test_principal_tensors(mesh, monkeypatch, method):
    label, V, F = mesh
    readable = ddglib.principal_curvatures(V, F, method)
    monkeypatch.setattr(_fused, "BLOCK", SMALL_BLOCK)  # now the public function takes the twin
    fused = ddglib.principal_curvatures(V, F, method)
    for got, expected in zip(fused, readable, strict=True):
        _close(got, expected, f"{method} on {label}")


def test_large_meshes_take_the_twin(monkeypatch):
    """Above BLOCK faces the public functions call the twins (and agree with their formulas)."""
    V, F = torus(2.0, 0.7, 40, 24)
    V = perturb(V, 0.05, seed=3)
    readable = {
        "angle_defect": ddglib.angle_defect(V, F),
        "mass_matrix": ddglib.mass_matrix(V, F).diagonal(),
        "vertex_normals": ddglib.vertex_normals(V, F),
        "mean_curvature": ddglib.mean_curvature(V, F),
    }
    called = []
    twins = ("vertex_angle_sums", "corner_areas", "vertex_normal_sums", "laplacian_of_positions")
    for name in twins:
        real = getattr(_fused, name)
        monkeypatch.setattr(
            _fused,
            name,
            lambda *a, _real=real, _name=name, **k: (called.append(_name), _real(*a, **k))[1],
        )
    monkeypatch.setattr(_fused, "BLOCK", SMALL_BLOCK)
    _close(ddglib.angle_defect(V, F), readable["angle_defect"], "angle_defect")
    _close(ddglib.mass_matrix(V, F).diagonal(), readable["mass_matrix"], "mass_matrix")
    _close(ddglib.vertex_normals(V, F), readable["vertex_normals"], "vertex_normals")
    _close(ddglib.mean_curvature(V, F), readable["mean_curvature"], "mean_curvature")
    assert set(called) == set(twins)


@pytest.mark.parametrize(
    "twin",
    [
        lambda V, F: _fused.face_normals(V, F, block=SMALL_BLOCK),
        lambda V, F: _fused.corner_angles(V, F, block=SMALL_BLOCK),
        lambda V, F: _fused.cotangents(V, F, block=SMALL_BLOCK),
        lambda V, F: _fused.corner_areas(V, F, "mixed", block=SMALL_BLOCK),
        lambda V, F: _fused.vertex_normal_sums(V, F, "angle", block=SMALL_BLOCK),
        lambda V, F: _fused.vertex_angle_sums(V, F, block=SMALL_BLOCK),
    ],
)
def test_a_zero_area_face_in_a_late_block_is_refused_like_the_formula(twin):
    V, F = torus(2.0, 0.7, 40, 24)
    a, b, c = F[1500]
    V[c] = 0.5 * (V[a] + V[b])  # face 1500, in the 16th block of 97, collapses onto a line
    with pytest.raises(DDGInputError, match=r"1 face\(s\) of zero area .* first is row 1500"):
        ddglib.corner_angles(V, F)
    with pytest.raises(DDGInputError, match=r"1 face\(s\) of zero area .* first is row 1500"):
        twin(V, F)
