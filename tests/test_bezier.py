"""Tests of ddglib.bezier: Bernstein basis, evaluation, derivatives, flat patches, the bound."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ddglib import DDGInputError
from ddglib.bezier import (
    bezier_bernstein,
    bezier_control_index,
    bezier_flat_control_points,
    bezier_hausdorff_bound,
    bezier_mesh,
    bezier_triangle,
    bezier_triangle_derivatives,
    bezier_triangle_normal,
    pn_triangle_control_points,
)
from ddglib.distances import hausdorff_distance
from ddglib.mesh import edges
from ddglib.shapes import icosphere

T0 = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.2, 0.9, 0.0]])
ROW = {tuple(ijk): r for r, ijk in enumerate(bezier_control_index())}


def _lattice(n):
    """Parameters (i/n, j/n) of the triangular lattice and its triangles (counter-clockwise)."""
    idx = {}
    uv = []
    for i in range(n + 1):
        for j in range(n + 1 - i):
            idx[i, j] = len(uv)
            uv.append((i / n, j / n))
    faces = []
    for i in range(n):
        for j in range(n - i):
            faces.append((idx[i, j], idx[i + 1, j], idx[i, j + 1]))
            if i + j < n - 1:
                faces.append((idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]))
    uv = np.array(uv)
    return uv[:, 0], uv[:, 1], np.array(faces, dtype=np.int64)


def _patch_mesh(B, n=12):
    """The patch sampled on the lattice: vertices exactly on the patch."""
    u, v, F = _lattice(n)
    return bezier_triangle(B, u, v), F


def _sampled_hausdorff(B, T, n=12):
    """Hausdorff distance between the tessellated patch and the triangle T (see module tests)."""
    P, F = _patch_mesh(B, n)
    return hausdorff_distance(P, F, T, [[0, 1, 2]], samples=2)


# ------------------------------------------------------------------------------------------
# basis and evaluation
# ------------------------------------------------------------------------------------------


def test_control_index_order():
    idx = bezier_control_index()
    assert idx.shape == (10, 3) and idx.dtype == np.int64
    np.testing.assert_array_equal(idx.sum(axis=1), 3)
    assert len({tuple(r) for r in idx}) == 10
    expected = [(3, 0, 0), (2, 1, 0), (2, 0, 1), (1, 2, 0), (1, 1, 1), (1, 0, 2)]
    expected += [(0, 3, 0), (0, 2, 1), (0, 1, 2), (0, 0, 3)]
    assert [tuple(r) for r in idx] == expected
    idx[0] = 0  # a copy: the module's table is unchanged
    assert tuple(bezier_control_index()[0]) == (3, 0, 0)


def test_bernstein_by_hand():
    # at the centre w = u = v = 1/3: B_ijk = 3!/(i!j!k!) / 27
    np.testing.assert_allclose(
        bezier_bernstein(1 / 3, 1 / 3),
        np.array([1, 3, 3, 3, 6, 3, 1, 3, 3, 1]) / 27,
        rtol=1e-14,
    )
    # at the corners a single polynomial is 1
    np.testing.assert_allclose(bezier_bernstein(0.0, 0.0), np.eye(10)[0], atol=0)
    np.testing.assert_allclose(bezier_bernstein(1.0, 0.0), np.eye(10)[6], atol=0)
    np.testing.assert_allclose(bezier_bernstein(0.0, 1.0), np.eye(10)[9], atol=0)
    # on the edge v = 0 only the j + i = 3 ones (cubic Bernstein of the segment) survive
    b = bezier_bernstein(0.25, 0.0)
    w, u = 0.75, 0.25
    np.testing.assert_allclose(b[[0, 1, 3, 6]], [w**3, 3 * w * w * u, 3 * w * u * u, u**3])
    np.testing.assert_allclose(b[[2, 4, 5, 7, 8, 9]], 0.0, atol=0)


@settings(max_examples=50, deadline=None, database=None)
@given(st.floats(0, 1), st.floats(0, 1))
def test_bernstein_partition_of_unity(a, b):
    u, v = a * (1 - b), b * (1 - a) * 0.999  # inside the triangle
    assume(u + v <= 1)
    B = bezier_bernstein(u, v)
    assert B.min() >= 0
    np.testing.assert_allclose(B.sum(), 1.0, rtol=1e-14)


def test_shapes_broadcast():
    B = bezier_flat_control_points(T0)
    u = np.full((4, 5), 0.2)
    assert bezier_triangle(B, u, 0.3).shape == (4, 5, 3)
    assert bezier_triangle(B, 0.2, 0.3).shape == (3,)
    su, sv = bezier_triangle_derivatives(B, u, u)
    assert su.shape == sv.shape == (4, 5, 3)
    assert bezier_bernstein([0.1, 0.2], [0.3, 0.4]).shape == (2, 10)
    # planar (10, 2) control points work too
    assert bezier_triangle(B[:, :2], 0.1, 0.1).shape == (2,)


def test_corners_and_flat_patch_reproduce_the_triangle():
    rng = np.random.default_rng(0)
    T = rng.normal(size=(3, 3))
    B = bezier_flat_control_points(T)
    np.testing.assert_allclose(B[[0, 6, 9]], T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(B[ROW[1, 1, 1]], T.mean(axis=0), rtol=0, atol=1e-15)
    np.testing.assert_allclose(B[ROW[2, 1, 0]], (2 * T[0] + T[1]) / 3, rtol=0, atol=1e-15)
    u, v = rng.dirichlet([1, 1, 1], size=200)[:, :2].T
    expected = (1 - u - v)[:, None] * T[0] + u[:, None] * T[1] + v[:, None] * T[2]
    np.testing.assert_allclose(bezier_triangle(B, u, v), expected, rtol=0, atol=1e-14)
    # any patch passes through its corner control points
    C = rng.normal(size=(10, 3))
    np.testing.assert_allclose(bezier_triangle(C, [0, 1, 0], [0, 0, 1]), C[[0, 6, 9]], atol=1e-15)


def test_cubic_reproduction():
    # u^3 is the Bernstein polynomial B_030: control value 1 at b030, 0 elsewhere
    B = np.zeros((10, 3))
    B[ROW[0, 3, 0], 0] = 1.0
    u = np.linspace(0, 1, 7)
    np.testing.assert_allclose(bezier_triangle(B, u, 0 * u)[:, 0], u**3, rtol=1e-14, atol=1e-15)
    # and u (degree 1) has control values j / 3 (degree elevation)
    B = np.zeros((10, 3))
    B[:, 0] = bezier_control_index()[:, 1] / 3
    u, v = np.meshgrid(np.linspace(0, 0.5, 5), np.linspace(0, 0.5, 5))
    np.testing.assert_allclose(bezier_triangle(B, u, v)[..., 0], u, rtol=1e-14, atol=1e-15)


def test_derivatives_against_finite_differences():
    rng = np.random.default_rng(1)
    B = rng.normal(size=(10, 3))
    u, v = rng.dirichlet([2, 2, 2], size=50)[:, :2].T
    h = 1e-6
    su, sv = bezier_triangle_derivatives(B, u, v)
    fd_u = (bezier_triangle(B, u + h, v) - bezier_triangle(B, u - h, v)) / (2 * h)
    fd_v = (bezier_triangle(B, u, v + h) - bezier_triangle(B, u, v - h)) / (2 * h)
    np.testing.assert_allclose(su, fd_u, rtol=0, atol=1e-7)
    np.testing.assert_allclose(sv, fd_v, rtol=0, atol=1e-7)
    # at the corner (w = 1) the derivatives are 3 (b210 - b300) and 3 (b201 - b300)
    su, sv = bezier_triangle_derivatives(B, 0.0, 0.0)
    np.testing.assert_allclose(su, 3 * (B[1] - B[0]), rtol=1e-14)
    np.testing.assert_allclose(sv, 3 * (B[2] - B[0]), rtol=1e-14)


def test_normal_of_flat_and_curved_patches():
    B = bezier_flat_control_points(T0)
    n = bezier_triangle_normal(B, np.array([0.1, 0.3]), np.array([0.2, 0.0]))
    np.testing.assert_allclose(n, [[0, 0, 1], [0, 0, 1]], atol=1e-15)
    # reversed corner order flips it
    np.testing.assert_allclose(
        bezier_triangle_normal(bezier_flat_control_points(T0[[0, 2, 1]]), 0.2, 0.2), [0, 0, -1]
    )
    # a lifted centre tilts the normals towards the outside, unit length
    B[ROW[1, 1, 1], 2] = 1.0
    u, v = np.meshgrid(np.linspace(0.05, 0.45, 5), np.linspace(0.05, 0.45, 5))
    n = bezier_triangle_normal(B, u, v)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, rtol=1e-14)
    su, sv = bezier_triangle_derivatives(B, u, v)
    np.testing.assert_allclose(np.einsum("...i,...i", n, su), 0.0, atol=1e-14)
    assert (n[..., 2] > 0).all()


# ------------------------------------------------------------------------------------------
# the Hausdorff bound
# ------------------------------------------------------------------------------------------


def test_bound_by_hand():
    B = bezier_flat_control_points(T0)
    assert bezier_hausdorff_bound(B) == 0.0
    B[ROW[1, 2, 0]] += [0.0, 0.0, 0.4]
    assert bezier_hausdorff_bound(B) == pytest.approx(0.4, rel=1e-14)
    # the convex-hull bound: largest corner-to-control-point distance
    C = B[:, None, :] - T0[None, :, :]
    expected = np.linalg.norm(C, axis=2).max()
    np.testing.assert_allclose(bezier_hausdorff_bound(B, kind="convex_hull"), expected, rtol=1e-14)
    # moving a corner changes the default reference triangle (the patch's own corners)
    B = bezier_flat_control_points(T0)
    B[0] += [0, 0, 1.0]
    assert bezier_hausdorff_bound(B) == pytest.approx(np.linalg.norm(B[1] - (2 * B[0] + T0[1]) / 3))
    assert bezier_hausdorff_bound(B, T=T0) == pytest.approx(1.0, rel=1e-14)


@pytest.mark.parametrize(
    ("ijk", "factor", "uv"),
    [
        ((3, 0, 0), 1.0, (0.0, 0.0)),  # a corner: B300 = 1 at w = 1
        ((0, 3, 0), 1.0, (1.0, 0.0)),
        ((2, 1, 0), 4 / 9, (1 / 3, 0.0)),  # an edge point: max 3 w^2 u = 4/9 at w = 2/3
        ((1, 1, 1), 2 / 9, (1 / 3, 1 / 3)),  # the centre: max 6 w u v = 2/9
    ],
)
def test_sampled_distance_for_one_displaced_control_point(ijk, factor, uv):
    # moving one control point by h along the normal of T lifts the patch by h * B_ijk(u, v)
    # above the point of T with the same parameters, so d_H = h * max B_ijk; the bound is h,
    # attained (equality) for a corner
    h = 0.3
    B = bezier_flat_control_points(T0)
    B[ROW[ijk], 2] += h
    d = _sampled_hausdorff(B, T0)  # the lattice (n = 12) contains the maximiser
    np.testing.assert_allclose(d, factor * h, rtol=1e-12)
    assert d <= bezier_hausdorff_bound(B, T=T0) + 1e-15
    np.testing.assert_allclose(bezier_hausdorff_bound(B, T=T0), h, rtol=1e-14)
    lifted = bezier_triangle(B, *uv)
    np.testing.assert_allclose(lifted[2], factor * h, rtol=1e-12)


control_displacements = arrays(
    np.float64, (10, 3), elements=st.floats(-0.3, 0.3, allow_nan=False, allow_infinity=False)
)


@settings(max_examples=40, deadline=None, database=None)
@given(control_displacements)
def test_sampled_hausdorff_never_exceeds_the_bound(D):
    # The tessellated patch has its vertices on the patch, and for x in T at parameters (u, v)
    # |sigma(u, v) - tau(u, v)| <= bound, with the tessellation's linear interpolation just as
    # close; so even the distance between the tessellation and T respects the bound.
    B = bezier_flat_control_points(T0) + D
    P, F = _patch_mesh(B, n=8)
    e1, e2 = P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]
    assume(np.linalg.norm(np.cross(e1, e2), axis=1).min() > 1e-9)
    d = hausdorff_distance(P, F, T0, [[0, 1, 2]], samples=2)
    disp = bezier_hausdorff_bound(B, T=T0)
    hull = bezier_hausdorff_bound(B, T=T0, kind="convex_hull")
    assert d <= disp + 1e-12
    assert disp <= hull + 1e-12
    # with the patch's own corners as the reference triangle, too
    Tc = B[[0, 6, 9]]
    assume(np.linalg.norm(np.cross(Tc[1] - Tc[0], Tc[2] - Tc[0])) > 1e-6)
    d = hausdorff_distance(P, F, Tc, [[0, 1, 2]], samples=2)
    bound = bezier_hausdorff_bound(B)
    assert d <= bound + 1e-12
    assert bound <= bezier_hausdorff_bound(B, kind="convex_hull") + 1e-12


def test_bound_is_invariant_under_rigid_motion():
    rng = np.random.default_rng(2)
    B = bezier_flat_control_points(T0) + 0.2 * rng.normal(size=(10, 3))
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    t = rng.normal(size=3)
    for kind in ("displacement", "convex_hull"):
        np.testing.assert_allclose(
            bezier_hausdorff_bound(B @ q.T + t, kind=kind), bezier_hausdorff_bound(B, kind=kind)
        )


# ------------------------------------------------------------------------------------------
# rounding at the edge, meshes of patches, stacks, PN triangles
# ------------------------------------------------------------------------------------------


def test_bernstein_is_never_negative_on_the_edge_u_plus_v_is_one():
    k = 24
    i = np.arange(k + 1)
    u, v = i / k, (k - i) / k
    assert np.any(1.0 - u - v < 0)  # rounding does produce w = -1e-16 here
    B = bezier_bernstein(u, v)
    assert B.min() >= 0
    np.testing.assert_allclose(B.sum(axis=1), 1, rtol=0, atol=1e-15)
    # within the tolerance outside the triangle: clamped onto it
    np.testing.assert_array_equal(bezier_bernstein(-1e-13, 0.5), bezier_bernstein(0.0, 0.5))


def test_bezier_mesh_lattice_and_orientation():
    B = bezier_flat_control_points(T0)
    B[4, 2] = 0.5
    for k in (1, 2, 5):
        V, F, UV = bezier_mesh(B, k, return_uv=True)
        u, v, F_ref = _lattice(k)
        assert V.shape == ((k + 1) * (k + 2) // 2, 3) and F.shape == (k * k, 3)
        np.testing.assert_array_equal(UV, np.column_stack([u, v]))
        assert {tuple(f) for f in F.tolist()} == {tuple(f) for f in F_ref.tolist()}
        np.testing.assert_allclose(V, bezier_triangle(B, u, v), rtol=0, atol=1e-15)
        assert F.dtype == np.int64 and edges(F).shape[0] == 3 * k * (k + 1) // 2
    V, F = bezier_mesh(bezier_flat_control_points(T0), 6)
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    assert np.all(n[:, 2] > 0)  # counter-clockwise like the corners of T0
    np.testing.assert_allclose(np.linalg.norm(n, axis=1).sum() / 2, 0.45, rtol=1e-13)  # area of T0


def test_bezier_mesh_of_a_stack_and_its_convergence():
    B = bezier_flat_control_points(T0)
    B[[1, 4, 8], 2] += [0.3, 0.6, -0.2]
    stack = np.stack([B, B + [2.0, 0, 0]])
    V, F = bezier_mesh(stack, 4)
    V1, F1 = bezier_mesh(B, 4)
    np.testing.assert_array_equal(V[: len(V1)], V1)
    np.testing.assert_allclose(V[len(V1) :], V1 + [2.0, 0, 0], atol=1e-15)
    np.testing.assert_array_equal(F, np.concatenate([F1, F1 + len(V1)]))
    # the lattice mesh approaches the patch like k^-2
    ref = bezier_mesh(B, 64)
    d = [hausdorff_distance(*bezier_mesh(B, k), *ref, samples=2) for k in (4, 8, 16)]
    assert 3.0 < d[0] / d[1] < 5.0 and 3.0 < d[1] / d[2] < 5.0, d
    V2, F2 = bezier_mesh(B[:, :2], 3)  # a planar patch gives planar vertices
    assert V2.shape == (10, 2)


def test_flat_control_points_and_bound_accept_stacks():
    V, F = icosphere(1)
    T = V[F]
    flat = bezier_flat_control_points(T)
    assert flat.shape == (len(F), 10, 3)
    np.testing.assert_allclose(flat[7], bezier_flat_control_points(T[7]), rtol=0, atol=0)
    B = pn_triangle_control_points(V, F, V)
    for kind in ("displacement", "convex_hull"):
        bound = bezier_hausdorff_bound(B, kind=kind)
        loop = [bezier_hausdorff_bound(b, kind=kind) for b in B]
        assert bound.shape == (len(F),)
        np.testing.assert_allclose(bound, loop, rtol=1e-15, atol=0)
        np.testing.assert_allclose(
            bezier_hausdorff_bound(B, T=T, kind=kind), bound, rtol=1e-15, atol=1e-16
        )
    shifted = bezier_hausdorff_bound(B, T=T[0] + [0, 0, 1.0])  # one triangle for all patches
    np.testing.assert_allclose(
        shifted, [bezier_hausdorff_bound(b, T=T[0] + [0, 0, 1.0]) for b in B], rtol=1e-15
    )


def test_pn_triangles_interpolate_and_are_tangent_to_the_normals():
    V, F = icosphere(1)
    rng = np.random.default_rng(0)
    N = V + 0.2 * rng.normal(size=V.shape)  # any normals, of any length
    N_unit = N / np.linalg.norm(N, axis=1, keepdims=True)
    B = pn_triangle_control_points(V, F, 3.0 * N)
    assert B.shape == (len(F), 10, 3)
    np.testing.assert_allclose(B, pn_triangle_control_points(V, F, N), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(B[:, [0, 6, 9]], V[F])
    for f in (0, 17, 63):
        for (u, v), c in zip([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)], F[f], strict=True):
            n = bezier_triangle_normal(B[f], u, v)
            np.testing.assert_allclose(abs(n @ N_unit[c]), 1, rtol=0, atol=1e-12)


def test_pn_triangles_share_their_edges_and_keep_flat_faces_flat():
    V, F = icosphere(2)
    B = pn_triangle_control_points(V, F, V)
    # a face and its neighbour across the edge F[0, 0] - F[0, 1]
    a, b = F[0, 0], F[0, 1]
    g = next(g for g in range(1, len(F)) if {a, b} <= set(F[g].tolist()))
    t = np.linspace(0, 1, 7)
    points = []
    for f in (0, g):
        bary = {F[f, 0]: (0, 0), F[f, 1]: (1, 0), F[f, 2]: (0, 1)}
        (ua, va), (ub, vb) = bary[a], bary[b]
        points.append(bezier_triangle(B[f], (1 - t) * ua + t * ub, (1 - t) * va + t * vb))
    np.testing.assert_allclose(points[0], points[1], rtol=0, atol=1e-15)
    # vertex normals equal to the face normal: the patch is the flat triangle
    T = np.array([[0.0, 0, 0], [2, 0.3, 0], [0.4, 1.1, 0]])
    flat = pn_triangle_control_points(T, [[0, 1, 2]], np.tile([0.0, 0, 1], (3, 1)))
    np.testing.assert_allclose(flat[0], bezier_flat_control_points(T), rtol=0, atol=1e-15)


def test_pn_triangles_converge_to_the_sphere_at_fourth_order():
    h, err = [], []
    for level in (1, 2, 3):
        V, F = icosphere(level)
        X, _ = bezier_mesh(pn_triangle_control_points(V, F, V), 8)
        E = edges(F)
        h.append(np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean())
        err.append(np.abs(np.linalg.norm(X, axis=1) - 1).max())
    order = np.polyfit(np.log(h), np.log(err), 1)[0]
    assert 3.6 < order < 4.4, (order, err)


def test_pn_triangles_follow_rigid_motions():
    V, F = icosphere(1)
    Q, _ = np.linalg.qr(np.random.default_rng(4).normal(size=(3, 3)))
    B = pn_triangle_control_points(V, F, V)
    B2 = pn_triangle_control_points(2.0 * V @ Q.T + [1, 2, 3], F, V @ Q.T)
    np.testing.assert_allclose(B2, 2.0 * B @ Q.T + [1, 2, 3], rtol=0, atol=1e-13)


def test_errors_of_stacks_meshes_and_pn_triangles():
    B = bezier_flat_control_points(T0)
    with pytest.raises(DDGInputError, match="one patch"):
        bezier_triangle(np.stack([B, B]), 0.1, 0.1)
    with pytest.raises(DDGInputError, match=r"stack \(m, 10, 3\)"):
        bezier_hausdorff_bound(np.zeros((2, 9, 3)))
    with pytest.raises(DDGInputError, match="NaN"):
        bezier_mesh(np.full((2, 10, 3), np.nan), 3)
    with pytest.raises(DDGInputError, match="holds 3 triangles for 2 patches"):
        bezier_hausdorff_bound(np.stack([B, B]), T=np.stack([T0] * 3))
    with pytest.raises(DDGInputError, match=r"T should have shape \(n, 3\)"):
        bezier_hausdorff_bound(np.stack([B, B]), T=np.zeros((2, 3, 2)))
    with pytest.raises(DDGInputError, match="k should be an integer >= 1"):
        bezier_mesh(B, 0)
    with pytest.raises(DDGInputError, match="return_uv should be True or False"):
        bezier_mesh(B, 2, return_uv=None)
    V, F = icosphere(0)
    with pytest.raises(DDGInputError, match="N should have one row per vertex"):
        pn_triangle_control_points(V, F, V[:5])
    with pytest.raises(DDGInputError, match="N has 1 zero row"):
        pn_triangle_control_points(V, F, np.vstack([V[:-1], [0, 0, 0]]))
    with pytest.raises(DDGInputError, match="vertex index 12"):
        pn_triangle_control_points(V, F + 1, V)
    with pytest.raises(DDGInputError, match=r"N should have shape \(n, 3\)"):
        pn_triangle_control_points(V, F, V[:, :2])


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("cp", "match"),
    [
        (np.zeros((9, 3)), "10 control points"),
        (np.zeros((10, 4)), "shape"),
        (np.full((10, 3), np.nan), "NaN"),
        ([["x"] * 3] * 10, "real numbers"),
    ],
)
def test_bad_control_points(cp, match):
    for fn in (bezier_triangle, bezier_triangle_derivatives, bezier_triangle_normal):
        with pytest.raises(DDGInputError, match=match):
            fn(cp, 0.1, 0.1)
    with pytest.raises(DDGInputError, match=match):
        bezier_hausdorff_bound(cp)


@pytest.mark.parametrize(
    ("u", "v", "match"),
    [
        (-0.1, 0.2, "reference triangle"),
        (0.7, 0.7, "reference triangle"),
        ([0.1, 1.5], 0.0, "reference triangle"),
        (np.nan, 0.1, "NaN"),
        ([0.1, 0.2], [0.1, 0.2, 0.3], "broadcastable"),
        ("a", 0.1, "real numbers"),
    ],
)
def test_bad_parameters(u, v, match):
    B = bezier_flat_control_points(T0)
    for fn in (bezier_triangle, bezier_triangle_derivatives, bezier_triangle_normal):
        with pytest.raises(DDGInputError, match=match):
            fn(B, u, v)
    with pytest.raises(DDGInputError, match=match):
        bezier_bernstein(u, v)


def test_other_errors():
    B = bezier_flat_control_points(T0)
    with pytest.raises(DDGInputError, match="kind must be one of"):
        bezier_hausdorff_bound(B, kind="max")
    with pytest.raises(DDGInputError, match="3 corners"):
        bezier_hausdorff_bound(B, T=np.zeros((4, 3)))
    with pytest.raises(DDGInputError, match="T should have shape"):
        bezier_hausdorff_bound(B, T=np.zeros((3, 2)))
    with pytest.raises(DDGInputError, match="3 corners"):
        bezier_flat_control_points(np.zeros((2, 3)))
    with pytest.raises(DDGInputError, match="singular"):
        bezier_triangle_normal(np.ones((10, 3)), 0.2, 0.2)
    with pytest.raises(DDGInputError, match=r"shape \(10, 3\) for a normal"):
        bezier_triangle_normal(B[:, :2], 0.2, 0.2)
