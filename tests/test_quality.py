"""Tests of ddglib.quality: hand-computed shapes, invariants, the manifest, cotan signs."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MANIFOLD_MESHES, load_real_mesh, manifest

from ddglib import DDGInputError
from ddglib.operators import cotan_laplacian
from ddglib.quality import TriangleQuality, triangle_quality
from ddglib.shapes import disk, icosphere, torus

EQUILATERAL = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
RIGHT = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
OBTUSE = np.array([[0.0, 0, 0], [np.sqrt(3), 0, 0], [np.sqrt(3) / 2, 0.5, 0]])  # 30-30-120
TET_V = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])  # regular
TET_F = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])


def test_equilateral_triangle():
    q = triangle_quality(EQUILATERAL, [[0, 1, 2]])
    assert isinstance(q, TriangleQuality)
    np.testing.assert_allclose(q.angles, np.pi / 3, rtol=1e-14)
    np.testing.assert_allclose(q.aspect_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(q.radius_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(q.edge_ratio, 1.0, rtol=1e-14)
    np.testing.assert_allclose(q.area, np.sqrt(3) / 4, rtol=1e-14)
    assert not q.obtuse[0]


def test_right_isosceles_triangle():
    # R = sqrt(2)/2 (half the hypotenuse), r = (a + b - c)/2 = (2 - sqrt 2)/2
    q = triangle_quality(RIGHT, [[0, 1, 2]])
    np.testing.assert_allclose(q.angles, [[np.pi / 2, np.pi / 4, np.pi / 4]], rtol=1e-14)
    R, r = np.sqrt(2) / 2, (2 - np.sqrt(2)) / 2
    np.testing.assert_allclose(q.aspect_ratio, R / (2 * r), rtol=1e-14)
    np.testing.assert_allclose(q.edge_ratio, np.sqrt(2), rtol=1e-14)
    assert not q.obtuse[0]  # exactly 90 degrees is not obtuse


def test_obtuse_triangle():
    # sides 1, 1, sqrt 3: R = 1, r = A / s = (sqrt3/4) / ((2 + sqrt3)/2)
    q = triangle_quality(OBTUSE, [[0, 1, 2]])
    np.testing.assert_allclose(np.degrees(q.angles), [[30, 30, 120]], rtol=1e-13)
    np.testing.assert_allclose(q.max_angle, 2 * np.pi / 3, rtol=1e-14)
    np.testing.assert_allclose(q.min_angle, np.pi / 6, rtol=1e-14)
    np.testing.assert_allclose(q.aspect_ratio, (2 + np.sqrt(3)) / np.sqrt(3), rtol=1e-14)
    np.testing.assert_allclose(q.edge_ratio, np.sqrt(3), rtol=1e-14)
    assert q.obtuse[0]
    s = q.summary()
    assert s["frac_obtuse_F"] == 1.0 and s["max_angle_deg"] == pytest.approx(120.0)


def test_regular_tetrahedron_and_summary():
    q = triangle_quality(TET_V, TET_F)
    np.testing.assert_allclose(q.angles, np.pi / 3, rtol=1e-14)
    s = q.summary()
    assert s["n_faces"] == 4
    assert s["min_angle_deg"] == pytest.approx(60.0) and s["max_angle_deg"] == pytest.approx(60.0)
    assert s["frac_obtuse_F"] == 0.0 and s["frac_F_minangle<10deg"] == 0.0
    assert s["edge_len_max/min"] == pytest.approx(1.0)
    assert s["aspect_ratio_max"] == pytest.approx(1.0)
    assert s["radius_ratio_min"] == pytest.approx(1.0)


@pytest.mark.parametrize("mesh", [icosphere(2), torus(1.0, 0.3, 12, 8), disk(4)])
def test_invariants(mesh):
    V, F = mesh
    q = triangle_quality(V, F)
    np.testing.assert_allclose(q.angles.sum(axis=1), np.pi, rtol=1e-13)
    assert (q.aspect_ratio >= 1 - 1e-12).all() and (q.radius_ratio <= 1 + 1e-12).all()
    assert (q.edge_ratio >= 1).all()
    np.testing.assert_array_equal(q.obtuse, q.max_angle > np.pi / 2 + 1e-12)
    # invariant under rigid motions and scaling
    rng = np.random.default_rng(0)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q2 = triangle_quality(2.5 * V @ Q.T + [1.0, 2.0, 3.0], F)
    for field in ("angles", "aspect_ratio", "radius_ratio", "edge_ratio"):
        np.testing.assert_allclose(getattr(q2, field), getattr(q, field), rtol=1e-10)
    np.testing.assert_allclose(q2.area, 2.5**2 * q.area, rtol=1e-12)


def test_aspect_ratio_matches_its_formula_in_edge_lengths():
    rng = np.random.default_rng(1)
    V = rng.normal(size=(60, 3))
    F = rng.permuted(np.tile(np.arange(60), (20, 1)), axis=1)[:, :3]
    q = triangle_quality(V, F)
    a, b, c = np.linalg.norm(V[F[:, [2, 0, 1]]] - V[F[:, [1, 2, 0]]], axis=2).T
    np.testing.assert_allclose(
        q.aspect_ratio, a * b * c / ((b + c - a) * (c + a - b) * (a + b - c)), rtol=1e-9
    )


def test_sliver_quality_degrades():
    # an isosceles triangle of height h over a unit base: R ~ 1/(8h) and r ~ h/2, so the
    # aspect ratio R/(2r) grows like 1/(8h^2)
    ratios = []
    for h in (1e-1, 1e-2, 1e-3):
        q = triangle_quality([[0.0, 0, 0], [1, 0, 0], [0.5, h, 0]], [[0, 1, 2]])
        ratios.append(q.aspect_ratio[0])
        assert q.obtuse[0]
    np.testing.assert_allclose(np.array(ratios[1:]) / ratios[:-1], 100.0, rtol=0.05)
    np.testing.assert_allclose(ratios[-1], 1 / (8 * 1e-3**2), rtol=1e-3)


@pytest.mark.parametrize("name", MANIFOLD_MESHES)
def test_summary_matches_manifest(name):
    row = manifest()[name]
    V, F = load_real_mesh(name)
    s = triangle_quality(V, F).summary()
    # the manifest prints 6 significant digits
    for key in ("min_angle_deg", "max_angle_deg", "frac_obtuse_F", "frac_F_minangle<10deg"):
        np.testing.assert_allclose(s[key], float(row[key]), rtol=1e-5, atol=1e-6, err_msg=key)
    np.testing.assert_allclose(s["edge_len_max/min"], float(row["edge_len_max/min"]), rtol=1e-6)


def test_summary_matches_manifest_on_the_dirty_airplane():
    # positions stored in single precision: the manifest's angles agree to ~1e-5 relative
    row = manifest()["airplane.ply"]
    V, F = load_real_mesh("airplane.ply")
    s = triangle_quality(V, F).summary()
    for key in ("min_angle_deg", "max_angle_deg", "frac_obtuse_F", "frac_F_minangle<10deg"):
        np.testing.assert_allclose(s[key], float(row[key]), rtol=1e-4, err_msg=key)
    np.testing.assert_allclose(s["edge_len_max/min"], float(row["edge_len_max/min"]), rtol=1e-4)


def _opposite_angle_sums(V, F, q):
    """Per interior edge: the sum of the two angles opposite it, and the edge's vertex pair."""
    i = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    j = np.concatenate([F[:, 2], F[:, 0], F[:, 1]])
    a = np.concatenate([q.angles[:, 0], q.angles[:, 1], q.angles[:, 2]])
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    key, inv = np.unique(lo * len(V) + hi, return_inverse=True)
    interior = np.bincount(inv) == 2
    total = np.bincount(inv, weights=a)
    return total[interior], key[interior] // len(V), key[interior] % len(V)


@pytest.mark.parametrize("name", ["camelhead.off", "spot.obj", "kitten.obj"])
def test_negative_cotan_weight_iff_opposite_angles_exceed_pi(name):
    V, F = load_real_mesh(name)
    q = triangle_quality(V, F)
    total, i, j = _opposite_angle_sums(V, F, q)
    w = np.asarray(cotan_laplacian(V, F)[i, j]).ravel()
    big = total > np.pi + 1e-9
    small = total < np.pi - 1e-9
    assert (w[big] < 0).all() and (w[small] > 0).all()
    # a negative weight needs an obtuse angle on one side of the edge
    if not q.obtuse.any():
        assert not big.any()


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("V", "F", "match"),
    [
        ([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]], "zero area"),
        (RIGHT, [[0, 1, 1]], "repeat a vertex"),
        (RIGHT, [[0, 1, 3]], "vertex index 3"),
        (RIGHT[:, :2], [[0, 1, 2]], "V should have shape"),
        (RIGHT, [[0, 1]], "F should have shape"),
        ([[0.0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], "NaN"),
    ],
)
def test_bad_input(V, F, match):
    with pytest.raises(DDGInputError, match=match):
        triangle_quality(V, F)
