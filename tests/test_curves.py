"""ddglib.curves: hand-derived values, convergence, scaling laws, flow invariants, error paths."""

import re

import numpy as np
import pytest

from ddglib.curves import (
    CURVATURE_KINDS,
    arc_length,
    curve_shortening_flow,
    discrete_curvature,
    dual_lengths,
    fit_circle,
    frenet_frame,
    helix,
    osculating_circle,
    polynomial_curve,
    resample_by_arc_length,
    signed_area,
    signed_curvature,
    turning_angles,
    turning_number,
)
from ddglib.validation import DDGInputError

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])  # counter-clockwise


def regular_polygon(n, r=1.0, center=(0.0, 0.0), phase=0.0):
    t = phase + 2 * np.pi * np.arange(n) / n
    return np.asarray(center) + r * np.stack([np.cos(t), np.sin(t)], axis=-1)


def ellipse(n, a=2.0, b=1.0):
    t = 2 * np.pi * np.arange(n) / n
    P = np.stack([a * np.cos(t), b * np.sin(t)], axis=-1)
    kappa = a * b / (a**2 * np.sin(t) ** 2 + b**2 * np.cos(t) ** 2) ** 1.5
    return P, kappa


def blob(n=48):
    """A smooth, non-convex-looking but simple closed curve without symmetry."""
    t = 2 * np.pi * np.arange(n) / n
    r = 1 + 0.3 * np.cos(3 * t) + 0.1 * np.sin(2 * t)
    return np.stack([r * np.cos(t) + 0.5, 0.7 * r * np.sin(t) - 0.2], axis=-1)


def cyclic_polygon(n=12, R=2.0, center=(0.3, -0.2), seed=1):
    """Irregular polygon inscribed in a circle: vertices at random angles."""
    t = np.sort(np.random.default_rng(seed).uniform(0, 2 * np.pi, n))
    return np.asarray(center) + R * np.stack([np.cos(t), np.sin(t)], axis=-1), t


# ---------------------------------------------------------------------------------------------
# hand-derived values


def test_square_lengths():
    assert arc_length(SQUARE, closed=True) == 4.0
    assert arc_length(SQUARE) == 3.0
    np.testing.assert_array_equal(arc_length(SQUARE, closed=True, cumulative=True), [0, 1, 2, 3, 4])
    np.testing.assert_array_equal(arc_length(SQUARE, cumulative=True), [0, 1, 2, 3])
    np.testing.assert_array_equal(dual_lengths(SQUARE), np.ones(4))
    np.testing.assert_array_equal(dual_lengths(SQUARE, closed=False), np.ones(2))


def test_square_turning_angles_and_number():
    np.testing.assert_allclose(turning_angles(SQUARE), np.full(4, np.pi / 2), rtol=0, atol=1e-15)
    assert turning_number(SQUARE) == 1
    assert isinstance(turning_number(SQUARE), int)
    np.testing.assert_allclose(turning_number(SQUARE, rounded=False), 1.0, rtol=0, atol=1e-15)
    # clockwise: every angle changes sign, turning number -1
    np.testing.assert_allclose(turning_angles(SQUARE[::-1]), np.full(4, -np.pi / 2), atol=1e-15)
    assert turning_number(SQUARE[::-1]) == -1


def test_square_four_curvatures():
    expected = {
        "turning_angle": np.pi / 2,
        "two_sin": 2 * np.sin(np.pi / 4),
        "two_tan": 2 * np.tan(np.pi / 4),
        "circumcircle": 2 * np.sin(np.pi / 2) / np.sqrt(2),  # 1 / R, R = half the diagonal
    }
    for kind, value in expected.items():
        np.testing.assert_allclose(discrete_curvature(SQUARE, kind), np.full(4, value), rtol=1e-15)
        np.testing.assert_allclose(
            discrete_curvature(SQUARE[::-1], kind), np.full(4, -value), rtol=1e-15
        )


def test_open_polyline_has_interior_values_only():
    P = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [2.0, 2.0], [1.0, 3.0]])
    theta = turning_angles(P, closed=False)
    assert theta.shape == (3,)
    np.testing.assert_allclose(theta, [np.pi / 4, np.pi / 4, np.pi / 4], rtol=1e-15)
    for kind in CURVATURE_KINDS:
        assert discrete_curvature(P, kind, closed=False).shape == (3,)
    np.testing.assert_allclose(turning_angles(P)[1:4], theta, rtol=1e-15)  # same interior values


def test_figure_eight_and_double_loop_turning_numbers():
    t = 2 * np.pi * np.arange(200) / 200
    eight = np.stack([np.cos(t), np.sin(t) * np.cos(t)], axis=-1)  # lemniscate of Gerono
    assert turning_number(eight) == 0
    np.testing.assert_allclose(turning_number(eight, rounded=False), 0.0, atol=1e-13)
    t = 4 * np.pi * np.arange(101) / 101  # odd count: no vertex is visited twice
    double = np.stack([np.cos(t), np.sin(t)], axis=-1)
    assert turning_number(double) == 2
    assert turning_number(double[::-1]) == -2


def test_space_polygon_angles_are_unsigned():
    rot = np.linalg.qr(np.random.default_rng(3).normal(size=(3, 3)))[0]
    for P in (SQUARE, SQUARE[::-1]):
        P3 = np.column_stack([P, np.ones(4)]) @ rot.T
        np.testing.assert_allclose(turning_angles(P3), np.full(4, np.pi / 2), rtol=1e-14)
        np.testing.assert_allclose(
            discrete_curvature(P3, "circumcircle"), np.full(4, np.sqrt(2)), rtol=1e-14
        )


def test_circumcircle_curvature_is_inverse_circumradius():
    """κ^D against the circumcentre found by solving the perpendicular-bisector equations."""
    rng = np.random.default_rng(7)
    P = blob(30) + 0.01 * rng.normal(size=(30, 2))
    a, b, c = np.roll(P, 1, axis=0), P, np.roll(P, -1, axis=0)
    A = np.stack([b - a, c - b], axis=1)  # rows: (b − a)·x = (|b|² − |a|²)/2, ...
    rhs = 0.5 * np.stack([(b * b).sum(1) - (a * a).sum(1), (c * c).sum(1) - (b * b).sum(1)], axis=1)
    center = np.linalg.solve(A, rhs[..., None])[..., 0]
    R = np.linalg.norm(center - b, axis=1)
    np.testing.assert_allclose(np.abs(discrete_curvature(P, "circumcircle")), 1 / R, rtol=1e-9)


# ---------------------------------------------------------------------------------------------
# regular polygons, convergence and scaling


@pytest.mark.parametrize("n", [3, 7, 64])
@pytest.mark.parametrize("r", [0.1, 1.0, 25.0])
def test_regular_polygon_curvatures(n, r):
    P = regular_polygon(n, r, center=(3.0, -1.0), phase=0.3)
    ell = dual_lengths(P)
    np.testing.assert_allclose(ell, 2 * r * np.sin(np.pi / n), rtol=1e-12)
    theta = 2 * np.pi / n
    np.testing.assert_allclose(discrete_curvature(P, "turning_angle"), theta, rtol=1e-12)
    np.testing.assert_allclose(discrete_curvature(P, "circumcircle"), 1 / r, rtol=1e-12)
    np.testing.assert_allclose(discrete_curvature(P, "two_sin") / ell, 1 / r, rtol=1e-12)
    np.testing.assert_allclose(
        discrete_curvature(P, "two_tan") / ell, 1 / (r * np.cos(np.pi / n)), rtol=1e-12
    )
    np.testing.assert_allclose(discrete_curvature(P, "turning_angle").sum(), 2 * np.pi, rtol=1e-13)
    np.testing.assert_allclose(
        discrete_curvature(P, "two_sin").sum(), 2 * n * np.sin(np.pi / n), rtol=1e-13
    )


def test_integrated_curvatures_converge_like_n_to_minus_two_on_a_circle():
    errors = {"turning_angle": [], "two_tan": []}
    for n in (16, 32, 64, 128):
        P = regular_polygon(n, 2.0)
        for kind in errors:
            errors[kind].append(np.abs(discrete_curvature(P, kind) / dual_lengths(P) - 0.5).max())
    for kind, e in errors.items():
        order = np.log2(np.array(e[:-1]) / np.array(e[1:]))
        np.testing.assert_allclose(order, 2.0, atol=0.02, err_msg=kind)


@pytest.mark.parametrize("kind", CURVATURE_KINDS)
def test_second_order_convergence_on_an_ellipse(kind):
    errors = []
    for n in (32, 64, 128, 256):
        P, exact = ellipse(n)
        k = discrete_curvature(P, kind)
        if kind != "circumcircle":
            k = k / dual_lengths(P)  # integrated -> pointwise
        errors.append(np.abs(k - exact).max())
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(order > 1.9), order
    assert errors[-1] < 1e-3


@pytest.mark.parametrize("s", [1e-3, 0.5, 7.0, 1e4])
def test_scaling_laws(s):
    P = blob(40)
    for kind in ("turning_angle", "two_sin", "two_tan"):  # integrated: scale invariant
        np.testing.assert_allclose(
            discrete_curvature(s * P, kind), discrete_curvature(P, kind), rtol=1e-11, atol=1e-14
        )
    # pointwise: scales like 1/length
    np.testing.assert_allclose(
        discrete_curvature(s * P, "circumcircle"),
        discrete_curvature(P, "circumcircle") / s,
        rtol=1e-11,
    )
    np.testing.assert_allclose(
        arc_length(s * P, closed=True), s * arc_length(P, closed=True), rtol=1e-13
    )


def test_rigid_motions_and_reflections():
    P = blob(40)
    c, s = np.cos(1.1), np.sin(1.1)
    Q = P @ np.array([[c, -s], [s, c]]).T + [4.0, -2.0]
    mirror = P * [1.0, -1.0]
    for kind in CURVATURE_KINDS:
        k = discrete_curvature(P, kind)
        np.testing.assert_allclose(discrete_curvature(Q, kind), k, rtol=1e-11, atol=1e-14)
        np.testing.assert_allclose(discrete_curvature(mirror, kind), -k, rtol=1e-11, atol=1e-14)


# ---------------------------------------------------------------------------------------------
# smooth curves: Frenet frame, signed curvature, osculating circle


@pytest.mark.parametrize("a, b", [(1.0, 1.0), (2.0, 0.5), (0.5, -3.0)])
def test_helix_frenet_frame_is_exact(a, b):
    t = np.linspace(-3.0, 7.0, 23)
    fr = frenet_frame(helix(a, b), t=t)
    np.testing.assert_allclose(fr.kappa, a / (a * a + b * b), rtol=1e-14)
    np.testing.assert_allclose(fr.tau, b / (a * a + b * b), rtol=1e-14)
    np.testing.assert_allclose(fr.N, -np.stack([np.cos(t), np.sin(t), 0 * t], axis=-1), atol=1e-15)
    frame = np.stack([fr.T, fr.N, fr.B], axis=1)  # rows T, N, B
    np.testing.assert_allclose(
        frame @ frame.transpose(0, 2, 1), np.broadcast_to(np.eye(3), (23, 3, 3)), atol=1e-15
    )
    np.testing.assert_allclose(np.linalg.det(frame), 1.0, rtol=1e-14)  # right-handed: B = T × N


def test_frenet_serret_relations_on_a_helix():
    """T_s = κN, N_s = −κT + τB, B_s = −τN, by central differences of the analytic frame."""
    a, b, h = 1.5, 0.7, 1e-5
    curve = helix(a, b)
    t = np.linspace(0.0, 6.0, 13)
    fr = frenet_frame(curve, t=t)
    plus, minus = frenet_frame(curve, t=t + h), frenet_frame(curve, t=t - h)
    speed = np.sqrt(a * a + b * b)  # ds/dt
    d = {f: (getattr(plus, f) - getattr(minus, f)) / (2 * h * speed) for f in "TNB"}
    k, tau = fr.kappa[:, None], fr.tau[:, None]
    np.testing.assert_allclose(d["T"], k * fr.N, atol=1e-9)
    np.testing.assert_allclose(d["N"], -k * fr.T + tau * fr.B, atol=1e-9)
    np.testing.assert_allclose(d["B"], -tau * fr.N, atol=1e-9)


def test_sampled_helix_frame_converges_to_second_order():
    a, b = 2.0, 0.5
    gamma = helix(a, b)[0]
    errs = []
    for n in (50, 100, 200, 400):
        t = np.linspace(0, 4 * np.pi, n)
        fr = frenet_frame(gamma(t))
        exact = frenet_frame(helix(a, b), t=t)
        inner = slice(5, -5)
        errs.append(
            [
                np.abs(fr.kappa[inner] - exact.kappa[inner]).max(),
                np.abs(fr.tau[inner] - exact.tau[inner]).max(),
                np.abs(fr.T[inner] - exact.T[inner]).max(),
            ]
        )
        assert np.abs(fr.kappa - exact.kappa).max() < 60 * errs[-1][0]  # one-sided ends: same order
        np.testing.assert_allclose(fr.N[inner], exact.N[inner], atol=1e-12)  # exact by symmetry
    errs = np.array(errs)
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all(order > 1.9), order
    assert errs[-1, 0] < 2e-5 and errs[-1, 1] < 5e-5


def test_callables_may_return_coordinates_first():
    a, b = 1.0, 2.0
    columns = (
        lambda t: np.array([a * np.cos(t), a * np.sin(t), b * t]),
        lambda t: np.array([-a * np.sin(t), a * np.cos(t), b + 0 * t]),
        lambda t: np.array([-a * np.cos(t), -a * np.sin(t), 0 * t]),
        lambda t: np.array([a * np.sin(t), -a * np.cos(t), 0 * t]),
    )
    for t in ([0.3, 1.0, 2.0], [0.3, 1.0], [0.5], 0.5):  # three values: (3, 3) either way
        fr, ex = frenet_frame(columns, t=t), frenet_frame(helix(a, b), t=t)
        for got, want in zip(fr, ex, strict=True):
            np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)


def test_planar_curves_signed_curvature_and_frame():
    P = regular_polygon(64, 3.0)
    np.testing.assert_allclose(signed_curvature(P, closed=True), 1 / 3.0, rtol=2e-3)
    np.testing.assert_allclose(signed_curvature(P[::-1], closed=True), -1 / 3.0, rtol=2e-3)
    fr = frenet_frame(P, closed=True)
    np.testing.assert_allclose(fr.B, np.broadcast_to([0, 0, 1.0], (64, 3)), atol=1e-12)
    np.testing.assert_allclose(frenet_frame(P[::-1], closed=True).B[:, 2], -1.0, atol=1e-12)
    np.testing.assert_allclose(fr.tau, 0.0, atol=1e-12)
    np.testing.assert_allclose(fr.N[:, :2], -P / 3.0, atol=2e-3)  # towards the centre
    errs = []
    for n in (64, 128, 256):
        E, exact = ellipse(n)
        errs.append(np.abs(signed_curvature(E, closed=True) - exact).max())
        np.testing.assert_allclose(
            frenet_frame(E, closed=True).kappa, np.abs(signed_curvature(E, closed=True)), rtol=1e-12
        )
    assert np.all(np.log2(np.array(errs[:-1]) / np.array(errs[1:])) > 1.9)


def test_signed_curvature_at_an_inflection_point():
    curve = (
        lambda t: np.stack([t, np.sin(t)], axis=-1),
        lambda t: np.stack([np.ones_like(t), np.cos(t)], axis=-1),
        lambda t: np.stack([np.zeros_like(t), -np.sin(t)], axis=-1),
    )
    t = np.array([-np.pi / 2, 0.0, np.pi / 2])
    np.testing.assert_allclose(signed_curvature(curve, t=t), [1.0, 0.0, -1.0], atol=1e-15)


def test_osculating_circles():
    c, r = osculating_circle(regular_polygon(128, 2.0, center=(1.0, 5.0)), closed=True)
    np.testing.assert_allclose(c, np.broadcast_to([1.0, 5.0], (128, 2)), atol=2e-3)
    np.testing.assert_allclose(r, 2.0, rtol=2e-4)
    a, b = 2.0, 1.0
    t = np.linspace(0, 3, 7)
    c, r = osculating_circle(helix(a, b), t=t)
    np.testing.assert_allclose(r, (a * a + b * b) / a, rtol=1e-14)
    want = np.stack([-(b * b / a) * np.cos(t), -(b * b / a) * np.sin(t), b * t], axis=-1)
    np.testing.assert_allclose(c, want, atol=1e-14)


# ---------------------------------------------------------------------------------------------
# curve-shortening flow: what each discrete curvature preserves (Crane & Wardetzky 2017, Fig. 4)


def test_flow_trajectory_layout_and_open_ends():
    P = blob(30)
    traj = curve_shortening_flow(P, 0.01, 5, "turning_angle")
    assert traj.shape == (6, 30, 2) and traj.dtype == np.float64
    np.testing.assert_array_equal(traj[0], P)
    arc = P[:12]
    traj = curve_shortening_flow(arc, 0.01, 20, "two_sin", closed=False)
    np.testing.assert_array_equal(traj[:, 0], np.broadcast_to(arc[0], (21, 2)))
    np.testing.assert_array_equal(traj[:, -1], np.broadcast_to(arc[-1], (21, 2)))
    assert arc_length(traj[-1]) < arc_length(arc)
    space = np.column_stack([P, 0.1 * np.sin(np.arange(30))])
    assert curve_shortening_flow(space, None, 3, "circumcircle").shape == (4, 30, 3)


def test_flow_progress_bar(capsys):
    traj = curve_shortening_flow(blob(20), 0.01, 3, progress=True)
    assert traj.shape == (4, 20, 2)
    assert "curve-shortening flow" in capsys.readouterr().err


@pytest.mark.parametrize("kind", CURVATURE_KINDS)
def test_default_step_shortens_the_curve_steadily(kind):
    traj = curve_shortening_flow(blob(), steps=100, kind=kind)
    lengths = np.array([arc_length(X, closed=True) for X in traj])
    assert np.all(np.diff(lengths) < 0)
    assert all(turning_number(X) == 1 for X in traj)


def test_two_sin_flow_keeps_the_centre_of_mass():
    """κ^B N = T_{i,i+1} − T_{i−1,i} sums to zero on a closed polygon: the vertex mean is fixed."""
    P = blob()
    drift = {}
    for kind in CURVATURE_KINDS:
        traj = curve_shortening_flow(P, steps=100, kind=kind)
        drift[kind] = np.abs(traj.mean(axis=1) - P.mean(axis=0)).max()
    assert drift["two_sin"] < 1e-14
    for kind in ("turning_angle", "two_tan", "circumcircle"):
        assert drift[kind] > 1e-5, (kind, drift[kind])


def test_turning_angle_flow_keeps_total_curvature():
    """Σ κ^A = 2π exactly at every step; the totals of κ^B and κ^C change along their flows."""
    P = blob()
    totals = {}
    for kind in ("turning_angle", "two_sin", "two_tan"):
        traj = curve_shortening_flow(P, steps=100, kind=kind)
        totals[kind] = np.array([discrete_curvature(X, kind).sum() for X in traj])
    np.testing.assert_allclose(totals["turning_angle"], 2 * np.pi, rtol=0, atol=1e-12)
    for kind in ("two_sin", "two_tan"):
        assert np.ptp(totals[kind]) > 1e-4, kind
        assert np.abs(totals[kind] - 2 * np.pi).max() > 1e-3, kind
    assert np.all(totals["two_sin"] < 2 * np.pi) and np.all(totals["two_tan"] > 2 * np.pi)


def test_circumcircle_flow_keeps_inscribed_polygons_inscribed():
    """κ^D: every vertex of an inscribed polygon moves towards the common centre by τ / R."""
    P, angles = cyclic_polygon()
    center, tau, steps = np.array([0.3, -0.2]), 0.01, 50
    traj = curve_shortening_flow(P, tau, steps, "circumcircle")
    R = [2.0]
    for _ in range(steps):
        R.append(R[-1] - tau / R[-1])
    dist = np.linalg.norm(traj - center, axis=2)
    np.testing.assert_allclose(dist, np.broadcast_to(np.array(R)[:, None], dist.shape), rtol=1e-12)
    polar = np.arctan2(traj[..., 1] - center[1], traj[..., 0] - center[0])
    np.testing.assert_allclose(np.angle(np.exp(1j * (polar - angles))), 0.0, atol=1e-12)  # similar
    for kind in ("turning_angle", "two_sin", "two_tan"):  # the others lose the circle
        X = curve_shortening_flow(P, tau, steps, kind)[-1]
        assert np.ptp(np.linalg.norm(X - center, axis=1)) > 1e-2, kind


@pytest.mark.parametrize("kind", CURVATURE_KINDS)
def test_every_flow_keeps_a_regular_polygon_regular(kind):
    P = regular_polygon(10, 1.0, center=(0.5, 0.5), phase=0.2)
    traj = curve_shortening_flow(P, 0.02, 15, kind)
    for X in traj:
        edges = np.linalg.norm(np.roll(X, -1, axis=0) - X, axis=1)
        np.testing.assert_allclose(edges, edges.mean(), rtol=1e-12)
        np.testing.assert_allclose(turning_angles(X), 2 * np.pi / 10, rtol=1e-11)
    np.testing.assert_allclose(traj[-1].mean(axis=0), [0.5, 0.5], atol=1e-13)


# ---------------------------------------------------------------------------------------------
# resampling by arc length, signed area, circle fit


def test_resample_square_and_polyline_by_hand():
    Q = resample_by_arc_length(2 * SQUARE, 8, closed=True)
    np.testing.assert_allclose(
        Q, [[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2], [0, 1]], atol=1e-15
    )
    # open: both ends kept, spacing L / (n - 1); a repeated vertex changes nothing
    P = [[0.0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 3, 0]]
    np.testing.assert_allclose(
        resample_by_arc_length(P, 5),
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 2, 0], [1, 3, 0]],
        atol=1e-15,
    )
    np.testing.assert_array_equal(resample_by_arc_length(P, 2), [[0, 0, 0], [1, 3, 0]])


def test_resample_lies_on_the_polygon_with_equal_arc_length_steps():
    P = blob(40)
    n = 97
    Q = resample_by_arc_length(P, n, closed=True)
    np.testing.assert_array_equal(Q[0], P[0])
    # every point lies on an edge of P (distance 0), at arc length j L / n along P
    A, B = P, np.roll(P, -1, axis=0)
    lengths = np.linalg.norm(B - A, axis=1)
    t = np.clip(np.einsum("qej,ej->qe", Q[:, None] - A[None], B - A) / lengths**2, 0, 1)
    dist = np.linalg.norm(Q[:, None] - (A + t[..., None] * (B - A)), axis=2)
    edge = dist.argmin(axis=1)
    assert dist.min(axis=1).max() < 1e-14
    s = arc_length(P, closed=True, cumulative=True)[edge] + t[np.arange(n), edge] * lengths[edge]
    L = arc_length(P, closed=True)
    np.testing.assert_allclose(s, L * np.arange(n) / n, rtol=0, atol=1e-13)


def test_resample_regular_polygon_returns_its_vertices():
    P = regular_polygon(9, 2.0, phase=0.3)
    np.testing.assert_allclose(resample_by_arc_length(P, 9, closed=True), P, atol=1e-14)
    np.testing.assert_allclose(resample_by_arc_length(P, 18, closed=True)[::2], P, atol=1e-14)


def test_resampled_smooth_curve_has_unit_speed_to_second_order():
    errors = []
    for n in (100, 200, 400):
        t = 2 * np.pi * np.arange(20 * n) / (20 * n)
        X = resample_by_arc_length(np.column_stack([2 * np.cos(t), np.sin(t)]), n, closed=True)
        chords = np.linalg.norm(np.roll(X, -1, axis=0) - X, axis=1)
        errors.append(np.abs(chords / chords.mean() - 1).max())
    # equal arc-length steps give chords equal up to the curvature term O(h^2)
    assert errors[0] / errors[1] > 3.5 and errors[1] / errors[2] > 3.5, errors


def test_signed_area_by_hand_and_invariants():
    assert signed_area(SQUARE) == 1.0
    assert signed_area(SQUARE[::-1]) == -1.0
    assert signed_area([[0, 0], [4, 0], [0, 3]]) == 6.0
    figure_eight = [[0, 0], [1, 1], [1, 0], [0, 1]]  # two opposite loops of equal area
    assert abs(signed_area(figure_eight)) < 1e-15
    P = blob(50)
    a = signed_area(P)
    Q, _ = np.linalg.qr(np.random.default_rng(3).normal(size=(2, 2)))
    np.testing.assert_allclose(signed_area(P @ Q.T + [1e3, -2e3]), np.linalg.det(Q) * a, rtol=1e-10)
    np.testing.assert_allclose(signed_area(2.5 * P), 6.25 * a, rtol=1e-13)


@pytest.mark.parametrize("n", [3, 10, 1000])
def test_signed_area_of_regular_polygons(n):
    exact = 0.5 * n * 1.5**2 * np.sin(2 * np.pi / n)
    np.testing.assert_allclose(signed_area(regular_polygon(n, 1.5, (2.0, -1.0))), exact, rtol=1e-13)


def test_signed_area_converges_on_an_ellipse():
    err = [abs(signed_area(ellipse(n)[0]) - 2 * np.pi) for n in (32, 64, 128)]
    assert 3.9 < err[0] / err[1] < 4.1 and 3.9 < err[1] / err[2] < 4.1  # O(n^-2)


def test_fit_circle_is_exact_on_circles_and_close_with_noise():
    P, _ = cyclic_polygon(12, R=2.0, center=(0.3, -0.2))
    c, r = fit_circle(P)
    np.testing.assert_allclose(c, [0.3, -0.2], atol=1e-13)
    np.testing.assert_allclose(r, 2.0, rtol=1e-13)
    # three points determine the circle
    c3, r3 = fit_circle([[1e6 + 1, 5], [1e6, 6], [1e6 - 1, 5]])
    np.testing.assert_allclose(c3, [1e6, 5], atol=1e-8)
    np.testing.assert_allclose(r3, 1, rtol=1e-9)
    rng = np.random.default_rng(2)
    t = rng.uniform(0, 2 * np.pi, 2000)
    noisy = 5.0 * np.column_stack([np.cos(t), np.sin(t)]) + 0.01 * rng.normal(size=(2000, 2))
    c, r = fit_circle(noisy + [3, 4])
    np.testing.assert_allclose(c, [3, 4], atol=2e-3)
    np.testing.assert_allclose(r, 5, atol=2e-3)


def test_resample_area_and_fit_errors():
    with pytest.raises(DDGInputError, match="n should be an integer >= 3"):
        resample_by_arc_length(SQUARE, 2, closed=True)
    with pytest.raises(DDGInputError, match="n should be an integer >= 2"):
        resample_by_arc_length(SQUARE, 1.5)
    with pytest.raises(DDGInputError, match="closed should be True or False"):
        resample_by_arc_length(SQUARE, 5, closed=1)
    with pytest.raises(DDGInputError, match="has length 0"):
        resample_by_arc_length([[1, 1], [1, 1], [1, 1]], 5)
    with pytest.raises(DDGInputError, match="NaN or inf"):
        resample_by_arc_length([[0, 0], [np.inf, 0]], 5)
    with pytest.raises(DDGInputError, match=r"planar polygon of shape \(n, 2\)"):
        signed_area(np.column_stack([SQUARE, np.zeros(4)]))
    with pytest.raises(DDGInputError, match="at least 3 points"):
        signed_area([[0, 0], [1, 0]])
    with pytest.raises(DDGInputError, match="lies on a line"):
        fit_circle([[0, 0], [1, 1], [2, 2], [3, 3]])
    with pytest.raises(DDGInputError, match="lies on a line"):
        fit_circle([[1, 1], [1, 1], [1, 1]])
    with pytest.raises(DDGInputError, match=r"P should have shape \(n, 2\)"):
        fit_circle(np.zeros((5, 3)))
    with pytest.raises(DDGInputError, match="at least 3 points"):
        fit_circle([[0, 0], [1, 0]])


# ---------------------------------------------------------------------------------------------
# error paths


@pytest.mark.parametrize(
    "P, match",
    [
        (np.zeros((4, 4)), r"P should have shape \(n, 2\) or \(n, 3\)"),
        (np.zeros(8), r"P should have shape"),
        ([[0, 0], [1, 0], [np.nan, 1]], "NaN or inf"),
        ([[0, 0], [1, 0]], "at least 3 points"),
        ([[0, 0], [1, 0], [1, 0], [0, 1]], r"repeated consecutive vertex.*rows 1 and 2"),
        ([[0, 0], [1, 0], [1, 1], [0, 0]], "repeats its first vertex at the end"),
        ([[0, 0], [1, 0], [2, 0], [1, 0]], "doubles back on itself at vertex 0"),
        ([["a", "b"], ["c", "d"], ["e", "f"]], "real numbers"),
    ],
)
def test_bad_polygons(P, match):
    with pytest.raises(DDGInputError, match=match):
        discrete_curvature(P, "two_sin")
    with pytest.raises(DDGInputError, match=match):
        curve_shortening_flow(P, 0.1, 2)


def test_other_polyline_errors():
    with pytest.raises(DDGInputError, match="kind must be one of 'turning_angle'"):
        discrete_curvature(SQUARE, "gaussian")
    with pytest.raises(DDGInputError, match="closed should be True or False"):
        turning_angles(SQUARE, closed="yes")
    with pytest.raises(DDGInputError, match="at least 2 points"):
        arc_length([[0.0, 0.0]])
    with pytest.raises(DDGInputError, match="planar polygons"):
        turning_number(np.column_stack([SQUARE, np.zeros(4)]))
    with pytest.raises(DDGInputError, match="doubles back on itself at vertex 1"):
        turning_angles([[0, 0, 0], [1, 0, 0], [0, 0, 0.0]], closed=False)


def test_flow_argument_errors():
    P = blob(20)
    for tau in (0.0, -1.0, np.nan, np.inf, True, "big"):
        with pytest.raises(DDGInputError, match="tau should be a positive"):
            curve_shortening_flow(P, tau, 3)
    for steps in (0, -2, 2.5, True):
        with pytest.raises(DDGInputError, match="steps should be an integer >= 1"):
            curve_shortening_flow(P, 0.1, steps)
    with pytest.raises(DDGInputError, match="kind must be one of"):
        curve_shortening_flow(P, 0.1, 3, kind="mean")
    with pytest.raises(DDGInputError, match="progress should be True or False"):
        curve_shortening_flow(P, 0.1, 3, progress=1)


def test_flow_divergence_and_degeneration_are_reported_with_their_step():
    small_circle = regular_polygon(16, 0.1)
    with pytest.raises(DDGInputError, match=r"diverged at step 1 of 5: positions grew beyond 1000"):
        curve_shortening_flow(small_circle, 100.0, 5, "circumcircle")  # jumps ~1e3 past the centre
    with pytest.raises(
        DDGInputError, match=r"diverged at step 1 of 5: positions became NaN or inf"
    ):
        curve_shortening_flow(small_circle, 1e308, 5, "circumcircle")  # 1e308 / R overflows
    diamond = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    with pytest.raises(DDGInputError, match=r"degenerated at step 1 of 3: .*repeated consecutive"):
        curve_shortening_flow(diamond, np.sqrt(2) / 2, 3, "two_sin")  # all four meet at the origin


def test_frenet_frame_errors():
    line = (
        lambda t: np.stack([t, 2 * t, 0 * t], axis=-1),
        lambda t: np.stack([1 + 0 * t, 2 + 0 * t, 0 * t], axis=-1),
        lambda t: np.zeros((np.size(t), 3)),
        lambda t: np.zeros((np.size(t), 3)),
    )
    with pytest.raises(DDGInputError, match="undefined where the curvature vanishes"):
        frenet_frame(line, t=[0.0, 1.0])
    with pytest.raises(DDGInputError, match="undefined where the curvature vanishes"):
        frenet_frame(np.linspace([0, 0, 0], [1, 2, 3], 10))
    with pytest.raises(DDGInputError, match="t is None"):
        frenet_frame(helix())
    with pytest.raises(DDGInputError, match="t is only used with an analytic curve"):
        frenet_frame(np.random.default_rng(0).normal(size=(10, 3)), t=[0.0])
    with pytest.raises(DDGInputError, match="tuple of 4 callables"):
        frenet_frame(helix()[:3], t=[0.0])
    with pytest.raises(DDGInputError, match="t has 1 NaN or inf"):
        frenet_frame(helix(), t=[0.0, np.nan])
    with pytest.raises(DDGInputError, match="1-D array"):
        frenet_frame(helix(), t=np.zeros((2, 2)))
    bad_shape = (lambda t: np.zeros((np.size(t), 4)),) + helix()[1:]
    with pytest.raises(DDGInputError, match=r"gamma\(t\) should return shape \(len\(t\), d\)"):
        frenet_frame(bad_shape, t=[0.0, 1.0])
    nan_curve = (lambda t: np.stack([np.log(t), t, t], axis=-1),) + helix()[1:]
    with pytest.raises(
        DDGInputError, match=r"gamma\(t\) is NaN or inf at 1 value\(s\) of t; first t = -1"
    ):
        frenet_frame(nan_curve, t=[-1.0, 1.0])
    ragged = (lambda t: np.array([np.cos(t), np.sin(t), 1.0], dtype=object),) + helix()[1:]
    with pytest.raises(DDGInputError, match="did not return a numeric array"):
        frenet_frame(ragged, t=[0.0, 1.0])
    stopped = (helix()[0], lambda t: np.zeros((np.size(t), 3))) + helix()[2:]
    with pytest.raises(DDGInputError, match="not regular"):
        frenet_frame(stopped, t=[0.0])
    with pytest.raises(
        DDGInputError,
        match=r"a \(the helix radius\) should be > 0",
    ):
        helix(0.0, 1.0)
    with pytest.raises(DDGInputError, match="b should be a finite number"):
        helix(1.0, np.nan)


def test_signed_curvature_errors():
    with pytest.raises(DDGInputError, match=r"shape \(n, 2\) \(a planar curve\)"):
        signed_curvature(np.random.default_rng(0).normal(size=(10, 3)))
    with pytest.raises(DDGInputError, match="planar"):
        signed_curvature(helix(), t=[0.0])
    with pytest.raises(DDGInputError, match="repeated consecutive"):
        signed_curvature([[0, 0], [1, 0], [1, 0], [2, 1], [3, 3.0]])


# ---------------------------------------------------------------------------------------------
# polynomial_curve: exact derivatives, closed forms
# ---------------------------------------------------------------------------------------------


def test_polynomial_curve_twisted_cubic_has_the_closed_forms():
    t = np.linspace(-1.5, 1.5, 41)
    fr = frenet_frame(polynomial_curve([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]), t=t)
    kappa = 2 * np.sqrt(9 * t**4 + 9 * t**2 + 1) / (1 + 4 * t**2 + 9 * t**4) ** 1.5
    np.testing.assert_allclose(fr.kappa, kappa, rtol=1e-12)
    np.testing.assert_allclose(fr.tau, 3 / (9 * t**4 + 9 * t**2 + 1), rtol=1e-12)


def test_polynomial_curve_derivatives_match_finite_differences():
    C = np.random.default_rng(4).normal(size=(5, 3))
    curve = polynomial_curve(C)
    t, h = np.linspace(-1.0, 1.0, 9), 1e-5
    for lower, higher in zip(curve[:-1], curve[1:], strict=True):
        np.testing.assert_allclose(
            (lower(t + h) - lower(t - h)) / (2 * h), higher(t), rtol=1e-7, atol=1e-7
        )
    assert curve[3](t).shape == (9, 3)
    np.testing.assert_allclose(polynomial_curve([[1.0, 2.0]])[1](t), 0.0)  # a constant


def test_polynomial_curve_parabola_osculating_circle():
    center, radius = osculating_circle(polynomial_curve([[0, 0], [1, 0], [0, 1]]), t=[0.0, 1.0])
    np.testing.assert_allclose(radius, [0.5, 5**1.5 / 2], rtol=1e-12)
    np.testing.assert_allclose(center[0], [0.0, 0.5], atol=1e-15)


@pytest.mark.parametrize(
    "bad, words",
    [
        ([1.0, 2.0], "shape (m, 2) or (m, 3)"),
        ([[1, 2, 3, 4]], "got shape (1, 4)"),
        ([[np.nan, 0.0]], "NaN"),
        ([["a", "b"]], "could not be read"),
    ],
)
def test_polynomial_curve_refuses_bad_coefficients(bad, words):
    with pytest.raises(DDGInputError, match=re.escape(words)):
        polynomial_curve(bad)
