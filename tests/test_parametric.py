"""ddglib.parametric: exact forms and curvatures, Euler, Gauss-Bonnet, areas, sympy, errors."""

import numpy as np
import pytest

import ddglib
import ddglib.parametric as ps
from ddglib.curves import frenet_frame
from ddglib.parametric import (
    SURFACE_NAMES,
    ParametricSurface,
    catenoid_surface,
    curve_length_on_surface,
    cylinder_surface,
    ellipse_arc_ruled_surface,
    first_fundamental_form,
    gaussian_and_mean_curvature,
    graph_surface,
    helicoid_surface,
    integrate_over_surface,
    lambert_sphere,
    make_surface,
    mercator_sphere,
    normal_curvature,
    principal_curvatures_from_forms,
    ruled_surface,
    second_fundamental_form,
    shape_operator,
    sphere_surface,
    surface_area,
    surface_of_revolution,
    surface_principal_curvatures,
    torus_surface,
    unit_normal,
)
from ddglib.validation import DDGInputError

RNG = np.random.default_rng(2024)
U = RNG.uniform(0.0, 2 * np.pi, (6, 7))
V01 = RNG.uniform(0.0, 1.0, (6, 7))  # rescaled into each surface's domain
PARTS = ("x", "x_u", "x_v", "x_uu", "x_uv", "x_vv")


def sample(surface, margin=0.05):
    """Random (u, v) inside the surface's domain, away from its edges."""
    (u0, u1), (v0, v1) = surface.domain
    du, dv = margin * (u1 - u0), margin * (v1 - v0)
    return u0 + du + (u1 - u0 - 2 * du) * (U / (2 * np.pi)), v0 + dv + (v1 - v0 - 2 * dv) * V01


def kappa_n(surface, u, v, phi):
    return normal_curvature(surface, u, v, angle=phi)


# ---------------------------------------------------------------------------------------------
# exact fundamental forms (hand-derived)


@pytest.mark.parametrize("r", [0.5, 1.0, 3.0])
def test_sphere_forms_and_normal(r):
    S = sphere_surface(r)
    u, v = sample(S)
    E, F, G = first_fundamental_form(S, u, v)
    np.testing.assert_allclose(E, r**2 * np.sin(v) ** 2, rtol=1e-13)
    np.testing.assert_allclose(F, 0.0, atol=1e-15 * r**2)
    np.testing.assert_allclose(G, r**2, rtol=1e-14)
    L, M, N = second_fundamental_form(S, u, v)
    np.testing.assert_allclose(L, r * np.sin(v) ** 2, rtol=1e-13)
    np.testing.assert_allclose(M, 0.0, atol=1e-15 * r)
    np.testing.assert_allclose(N, r, rtol=1e-14)
    np.testing.assert_allclose(unit_normal(S, u, v), S(u, v) / r, atol=1e-15)  # outward
    np.testing.assert_allclose(np.linalg.norm(S(u, v), axis=-1), r, rtol=1e-15)


def test_sphere_matches_the_inria_exercise():
    """I = diag(sin² v, 1), equator length 2π, area 4π for the unit sphere."""
    S = sphere_surface(1.0)
    E, F, G = first_fundamental_form(S, 0.7, np.pi / 2)
    np.testing.assert_allclose([E, F, G], [1.0, 0.0, 1.0], atol=1e-15)
    equator = lambda t: np.stack([t, np.full_like(t, np.pi / 2)], axis=-1)  # noqa: E731
    np.testing.assert_allclose(
        curve_length_on_surface(S, equator, t_range=(0, 2 * np.pi)), 2 * np.pi, rtol=1e-12
    )
    np.testing.assert_allclose(surface_area(S), 4 * np.pi, rtol=1e-13)


@pytest.mark.parametrize("r", [0.3, 1.0, 4.0])
def test_cylinder_forms(r):
    S = cylinder_surface(r, height=3.0)
    u, v = sample(S)
    E, F, G = first_fundamental_form(S, u, v)
    L, M, N = second_fundamental_form(S, u, v)
    np.testing.assert_allclose([E, F, G], np.broadcast_arrays(r**2, 0.0, 1.0, u)[:3], atol=1e-14)
    np.testing.assert_allclose([L, M, N], np.broadcast_arrays(r, 0.0, 0.0, u)[:3], atol=1e-14)
    want_n = np.stack([np.cos(u), np.sin(u), 0 * u], axis=-1)
    np.testing.assert_allclose(unit_normal(S, u, v), want_n, atol=1e-15)


@pytest.mark.parametrize("R, r", [(10.0, 1.0), (2.0, 1.0), (3.0, 2.5)])
def test_torus_forms_and_normal(R, r):
    S = torus_surface(R, r)
    u, v = sample(S)
    rho = R + r * np.cos(v)
    E, F, G = first_fundamental_form(S, u, v)
    np.testing.assert_allclose(E, rho**2, rtol=1e-14)
    np.testing.assert_allclose(F, 0.0, atol=1e-14 * R * r)
    np.testing.assert_allclose(G, r**2, rtol=1e-14)
    L, M, N = second_fundamental_form(S, u, v)
    np.testing.assert_allclose(L, rho * np.cos(v), rtol=1e-12, atol=1e-13 * R)
    np.testing.assert_allclose(M, 0.0, atol=1e-14 * R)
    np.testing.assert_allclose(N, r, rtol=1e-13)
    tube_center = R * np.stack([np.cos(u), np.sin(u), 0 * u], axis=-1)
    np.testing.assert_allclose(unit_normal(S, u, v), (S(u, v) - tube_center) / r, atol=1e-13)


def test_helicoid_and_catenoid_forms():
    c = 0.8
    S = helicoid_surface(c)
    u, v = sample(S)
    E, F, G = first_fundamental_form(S, u, v)
    L, M, N = second_fundamental_form(S, u, v)
    np.testing.assert_allclose(E, v**2 + c**2, rtol=1e-14)
    np.testing.assert_allclose(
        [F, G, L, N], np.broadcast_arrays(0.0, 1.0, 0.0, 0.0, u)[:4], atol=1e-15
    )
    np.testing.assert_allclose(M, -c / np.sqrt(v**2 + c**2), rtol=1e-14)
    S = catenoid_surface(c)
    u, v = sample(S)
    E, F, G = first_fundamental_form(S, u, v)
    np.testing.assert_allclose(E, c**2 * np.cosh(v) ** 2, rtol=1e-14)
    np.testing.assert_allclose(G, E, rtol=1e-14)  # conformal
    np.testing.assert_allclose(F, 0.0, atol=1e-15)


def test_mercator_is_conformal_and_lambert_is_equiareal():
    r = 2.0
    S = mercator_sphere(r)
    u, w = sample(S)
    E, F, G = first_fundamental_form(S, u, w)
    np.testing.assert_allclose(E, r**2 / np.cosh(w) ** 2, rtol=1e-13)
    np.testing.assert_allclose(G, E, rtol=1e-13)
    np.testing.assert_allclose(F, 0.0, atol=1e-15)
    np.testing.assert_allclose(unit_normal(S, u, w), S(u, w) / r, atol=1e-14)
    S = lambert_sphere(r)
    u, z = sample(S)
    E, F, G = first_fundamental_form(S, u, z)
    np.testing.assert_allclose(E, r**2 * (1 - z**2), rtol=1e-13)
    np.testing.assert_allclose(G, r**2 / (1 - z**2), rtol=1e-13)
    np.testing.assert_allclose(np.sqrt(E * G - F**2), r**2, rtol=1e-13)
    np.testing.assert_allclose(unit_normal(S, u, z), S(u, z) / r, atol=1e-14)
    for S in (mercator_sphere(r), lambert_sphere(r)):  # both are the sphere: K = 1/r², H = 1/r
        K, H = gaussian_and_mean_curvature(S, *sample(S))
        np.testing.assert_allclose(K, 1 / r**2, rtol=1e-10)
        np.testing.assert_allclose(H, 1 / r, rtol=1e-10)


# ---------------------------------------------------------------------------------------------
# curvatures


@pytest.mark.parametrize("r", [0.25, 1.0, 7.0])
def test_sphere_and_cylinder_curvatures(r):
    S = sphere_surface(r)
    K, H = gaussian_and_mean_curvature(S, *sample(S))
    np.testing.assert_allclose(K, 1 / r**2, rtol=1e-12)
    np.testing.assert_allclose(H, 1 / r, rtol=1e-12)
    pc = surface_principal_curvatures(S, *sample(S))
    np.testing.assert_allclose([pc.k1, pc.k2], np.full((2, 6, 7), 1 / r), rtol=1e-12)  # umbilic
    S = cylinder_surface(r)
    u, v = sample(S)
    K, H = gaussian_and_mean_curvature(S, u, v)
    np.testing.assert_allclose(K, 0.0, atol=1e-15 / r**2)
    np.testing.assert_allclose(H, 1 / (2 * r), rtol=1e-13)
    pc = surface_principal_curvatures(S, u, v)
    np.testing.assert_allclose(pc.k1, 0.0, atol=1e-14 / r)
    np.testing.assert_allclose(pc.k2, 1 / r, rtol=1e-13)
    np.testing.assert_allclose(np.abs(pc.d1[..., 2]), 1.0, rtol=1e-13)  # κ1 = 0 along the rulings


@pytest.mark.parametrize("R, r", [(10.0, 1.0), (2.0, 1.0), (5.0, 0.2)])
def test_torus_curvatures(R, r):
    S = torus_surface(R, r)
    u, v = sample(S)
    K, H = gaussian_and_mean_curvature(S, u, v)
    np.testing.assert_allclose(
        K, np.cos(v) / (r * (R + r * np.cos(v))), rtol=1e-11, atol=1e-14 / r**2
    )
    np.testing.assert_allclose(
        H, (R + 2 * r * np.cos(v)) / (2 * r * (R + r * np.cos(v))), rtol=1e-12
    )
    pc = surface_principal_curvatures(S, u, v)
    around, tube = np.cos(v) / (R + r * np.cos(v)), np.full_like(v, 1 / r)
    np.testing.assert_allclose(pc.k1, np.minimum(around, tube), rtol=1e-11, atol=1e-14 / r)
    np.testing.assert_allclose(pc.k2, np.maximum(around, tube), rtol=1e-11)
    # the parameter lines are lines of curvature: x_u and x_v directions give κ "around" and 1/r
    np.testing.assert_allclose(
        normal_curvature(S, u, v, [1.0, 0.0]), around, rtol=1e-11, atol=1e-14
    )
    np.testing.assert_allclose(normal_curvature(S, u, v, [0.0, 2.5]), tube, rtol=1e-12)
    # elliptic outside, hyperbolic inside, parabolic on the top and bottom circles
    Kp = gaussian_and_mean_curvature(S, 0.3, np.array([0.0, np.pi / 2, np.pi]))[0]
    assert Kp[0] > 0 and abs(Kp[1]) < 1e-14 and Kp[2] < 0


def test_minimal_surfaces_have_zero_mean_curvature():
    for c in (0.5, 1.0, 2.0):
        S = helicoid_surface(c)
        u, v = sample(S)
        K, H = gaussian_and_mean_curvature(S, u, v)
        np.testing.assert_allclose(H, 0.0, atol=1e-14)
        np.testing.assert_allclose(K, -(c**2) / (c**2 + v**2) ** 2, rtol=1e-12)
        S = catenoid_surface(c)
        u, v = sample(S)
        K, H = gaussian_and_mean_curvature(S, u, v)
        np.testing.assert_allclose(H, 0.0, atol=1e-14 / c)
        np.testing.assert_allclose(K, -1 / (c**2 * np.cosh(v) ** 4), rtol=1e-12)
        pc = surface_principal_curvatures(S, u, v)
        np.testing.assert_allclose(pc.k1, -pc.k2, rtol=1e-12)


@pytest.mark.parametrize("alpha", [np.pi / 6, np.pi / 4, 1.2])
def test_cone_is_developable(alpha):
    """Cone of half-angle α: profile (t sin α, t cos α); K = 0, H = cot α / (2t)."""
    sa, ca = np.sin(alpha), np.cos(alpha)
    S = surface_of_revolution(
        lambda t: t * sa,
        lambda t: t * ca,
        lambda t: sa + 0 * t,
        lambda t: ca + 0 * t,
        lambda t: 0 * t,
        lambda t: 0 * t,
        domain=((0, 2 * np.pi), (0.5, 2.0)),
    )
    u, t = sample(S)
    K, H = gaussian_and_mean_curvature(S, u, t)
    np.testing.assert_allclose(K, 0.0, atol=1e-15)
    np.testing.assert_allclose(H, ca / (sa * 2 * t), rtol=1e-13)
    # lateral area of a truncated cone: π (t1² − t0²) sin α
    np.testing.assert_allclose(surface_area(S), np.pi * (4.0 - 0.25) * sa, rtol=1e-13)


def test_ellipse_arc_ruled_surface_matches_the_hand_derivation():
    a1, b1, a2, b2 = 1.0, 0.5, 0.5, 1.2
    S = ellipse_arc_ruled_surface(a1, b1, a2, b2)
    u, v = sample(S)
    A, B = (1 - v) * a1 + v * a2, (1 - v) * b1 + v * b2
    np.testing.assert_allclose(S(u, v), np.stack([v, A * np.cos(u), B * np.sin(u)], -1), atol=1e-15)
    c = np.stack(
        [
            -(A * (b2 - b1) * np.sin(u) ** 2 + B * (a2 - a1) * np.cos(u) ** 2),
            B * np.cos(u),
            A * np.sin(u),
        ],
        axis=-1,
    )
    np.testing.assert_allclose(
        unit_normal(S, u, v), c / np.linalg.norm(c, axis=-1, keepdims=True), atol=1e-15
    )
    K, _ = gaussian_and_mean_curvature(S, u, v)
    want = -((np.sin(u) * np.cos(u) * (a1 * b2 - a2 * b1)) ** 2) / np.sum(c * c, axis=-1) ** 2
    np.testing.assert_allclose(K, want, rtol=1e-11, atol=1e-15)
    assert np.all(K <= 0)
    # sections x = const are ellipse arcs with semi-axes A(v), B(v)
    P = S(np.linspace(0, np.pi, 9), 0.25)
    A4, B4 = 0.75 * a1 + 0.25 * a2, 0.75 * b1 + 0.25 * b2
    np.testing.assert_allclose(P[:, 0], 0.25, rtol=1e-15)
    np.testing.assert_allclose((P[:, 1] / A4) ** 2 + (P[:, 2] / B4) ** 2, 1.0, rtol=1e-14)


@pytest.mark.parametrize(
    "params", [(1.0, 0.5, 1.0, 0.5), (1.0, 0.5, 2.0, 1.0), (0.6, 0.9, 0.2, 0.3)]
)
def test_ellipse_arc_ruled_surface_is_a_cylinder_or_cone_when_a1_b2_equals_a2_b1(params):
    S = ellipse_arc_ruled_surface(*params)
    K, _ = gaussian_and_mean_curvature(S, *sample(S))
    np.testing.assert_allclose(K, 0.0, atol=1e-13)


def test_section_frenet_frame_and_the_surface_normal():
    """Exercise 2.5-2.6: the section x = 1/2 is a planar ellipse arc; B = ±e_x, and for the
    cylinder (a1 = a2, b1 = b2) its principal normal is minus the (outward) surface normal."""
    for a1, b1, a2, b2 in ((1.0, 0.5, 0.5, 1.2), (1.0, 0.5, 1.0, 0.5)):
        S = ellipse_arc_ruled_surface(a1, b1, a2, b2)
        A, B = (a1 + a2) / 2, (b1 + b2) / 2
        section = (
            lambda t, A=A, B=B: np.stack([0.5 + 0 * t, A * np.cos(t), B * np.sin(t)], -1),
            lambda t, A=A, B=B: np.stack([0 * t, -A * np.sin(t), B * np.cos(t)], -1),
            lambda t, A=A, B=B: np.stack([0 * t, -A * np.cos(t), -B * np.sin(t)], -1),
            lambda t, A=A, B=B: np.stack([0 * t, A * np.sin(t), -B * np.cos(t)], -1),
        )
        t = np.linspace(0.1, 3.0, 11)
        fr = frenet_frame(section, t=t)
        np.testing.assert_allclose(np.abs(fr.B[:, 0]), 1.0, rtol=1e-14)
        np.testing.assert_allclose(fr.tau, 0.0, atol=1e-14)
        n = unit_normal(S, t, 0.5)
        np.testing.assert_allclose(
            fr.T,
            S.partials(t, 0.5)["x_u"]
            / np.linalg.norm(S.partials(t, 0.5)["x_u"], axis=-1, keepdims=True),
            atol=1e-14,
        )
        if a1 == a2:
            np.testing.assert_allclose(fr.N, -n, atol=1e-14)
        else:
            assert np.abs(np.einsum("ij,ij->i", fr.N, n)).min() < 1 - 1e-3  # the normal tilts


def _euler_surfaces():
    yield torus_surface(3.0, 1.0)
    yield ellipse_arc_ruled_surface(1.0, 0.5, 0.5, 1.2)  # F ≠ 0, principal directions oblique
    yield graph_surface(
        lambda x, y: x * x * y + 0.3 * np.sin(2 * y) + 0.2 * x,
        lambda x, y: 2 * x * y + 0.2,
        lambda x, y: x * x + 0.6 * np.cos(2 * y),
        lambda x, y: 2 * y,
        lambda x, y: 2 * x,
        lambda x, y: -1.2 * np.sin(2 * y),
    )


@pytest.mark.parametrize("S", list(_euler_surfaces()), ids=lambda S: S.name)
def test_euler_theorem_and_principal_frame(S):
    u, v = sample(S)
    pc = principal_curvatures_from_forms(
        first_fundamental_form(S, u, v), second_fundamental_form(S, u, v)
    )
    assert np.all(pc.k1 <= pc.k2)
    # I-orthonormal principal directions
    E, F, G = first_fundamental_form(S, u, v)

    def first_form(a, b):
        return (
            E * a[..., 0] * b[..., 0]
            + F * (a[..., 0] * b[..., 1] + a[..., 1] * b[..., 0])
            + G * a[..., 1] * b[..., 1]
        )

    np.testing.assert_allclose(first_form(pc.d1, pc.d1), 1.0, rtol=1e-12)
    np.testing.assert_allclose(first_form(pc.d2, pc.d2), 1.0, rtol=1e-12)
    np.testing.assert_allclose(first_form(pc.d1, pc.d2), 0.0, atol=1e-12)
    for phi in np.linspace(0, np.pi, 7):
        np.testing.assert_allclose(
            kappa_n(S, u, v, phi),
            pc.k1 * np.cos(phi) ** 2 + pc.k2 * np.sin(phi) ** 2,
            rtol=1e-10,
            atol=1e-12,
        )
    # κ1, κ2 are the extremes of κn over all directions
    d = RNG.normal(size=u.shape + (2,))
    kn = normal_curvature(S, u, v, d)
    assert np.all(kn >= pc.k1 - 1e-12) and np.all(kn <= pc.k2 + 1e-12)
    # the shape operator: eigenpairs (κi, di), det = K, trace = 2H
    K, H = gaussian_and_mean_curvature(S, u, v)
    Sm = shape_operator(S, u, v)
    np.testing.assert_allclose(np.linalg.det(Sm), K, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(np.trace(Sm, axis1=-2, axis2=-1), 2 * H, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(pc.k1 * pc.k2, K, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(
        (Sm @ pc.d1[..., None])[..., 0], pc.k1[..., None] * pc.d1, rtol=1e-9, atol=1e-12
    )
    # 3-D principal directions: orthonormal tangent vectors
    p3 = surface_principal_curvatures(S, u, v)
    n = unit_normal(S, u, v)
    for e in (p3.d1, p3.d2):
        np.testing.assert_allclose(np.linalg.norm(e, axis=-1), 1.0, rtol=1e-12)
        np.testing.assert_allclose(np.einsum("...i,...i", e, n), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("...i,...i", p3.d1, p3.d2), 0.0, atol=1e-12)


def test_graph_curvature_at_a_saddle_and_a_cup():
    saddle = graph_surface(
        lambda x, y: (x * x - y * y) / 2,
        lambda x, y: x,
        lambda x, y: -y,
        lambda x, y: 1 + 0 * x,
        lambda x, y: 0 * x,
        lambda x, y: -1 + 0 * x,
    )
    pc = principal_curvatures_from_forms(
        first_fundamental_form(saddle, 0.0, 0.0), second_fundamental_form(saddle, 0.0, 0.0)
    )
    np.testing.assert_allclose([pc.k1, pc.k2], [-1.0, 1.0], rtol=1e-15)
    np.testing.assert_allclose(
        np.abs(pc.d1), [1.0, 0.0], atol=1e-15
    )  # κ = −1 along x: the graph rises there
    np.testing.assert_allclose(unit_normal(saddle, 0.3, -0.2)[2] > 0, True)  # upward normal
    K, H = gaussian_and_mean_curvature(saddle, 0.4, -0.3)
    W2 = 1 + 0.4**2 + 0.3**2
    np.testing.assert_allclose(K, -1 / W2**2, rtol=1e-14)


# ---------------------------------------------------------------------------------------------
# integrals: area, Gauss-Bonnet, lengths


@pytest.mark.parametrize(
    "S, area",
    [
        (sphere_surface(1.0), 4 * np.pi),
        (sphere_surface(2.5), 4 * np.pi * 2.5**2),
        (torus_surface(10.0, 1.0), 4 * np.pi**2 * 10.0),
        (torus_surface(2.0, 0.5), 4 * np.pi**2),
        (cylinder_surface(1.0, 2.0), 4 * np.pi),  # Inria: radius 1, height 2h with h = 1
        (cylinder_surface(0.7, 3.0), 2 * np.pi * 0.7 * 3.0),
        (lambert_sphere(1.5), 4 * np.pi * 1.5**2),
        (mercator_sphere(1.0, 2.0), 4 * np.pi * np.tanh(2.0)),
        (catenoid_surface(1.0), np.pi * (2 + np.sinh(2.0))),  # 2π ∫ cosh² from −1 to 1
        (catenoid_surface(2.0), 4 * np.pi * (2 + np.sinh(2.0))),
    ],
    ids=lambda x: x.name if isinstance(x, ParametricSurface) else "",
)
def test_areas(S, area):
    np.testing.assert_allclose(surface_area(S), area, rtol=1e-12)


def test_area_quadrature_options_and_subdomains():
    S = torus_surface(10.0, 1.0)
    halves = surface_area(S, ((0, np.pi), (0, 2 * np.pi))) + surface_area(
        S, ((np.pi, 2 * np.pi), (0, 2 * np.pi))
    )
    np.testing.assert_allclose(halves, 4 * np.pi**2 * 10, rtol=1e-13)
    np.testing.assert_allclose(
        surface_area(S, n=(2, 40)), 4 * np.pi**2 * 10, rtol=1e-12
    )  # dA has no u
    np.testing.assert_allclose(
        surface_area(sphere_surface(), ((0, 2 * np.pi), (0, np.pi / 2))), 2 * np.pi, rtol=1e-13
    )  # southern hemisphere
    np.testing.assert_allclose(
        integrate_over_surface(S, lambda u, v: 1.0), surface_area(S), rtol=1e-15
    )


def test_gauss_bonnet_and_total_mean_curvature():
    for S, chi in (
        (torus_surface(10.0, 1.0), 0),
        (torus_surface(2.0, 1.5), 0),
        (sphere_surface(3.0), 2),
    ):
        total = integrate_over_surface(S, lambda u, v, S=S: gaussian_and_mean_curvature(S, u, v)[0])
        np.testing.assert_allclose(total, 2 * np.pi * chi, atol=1e-10)
    S = sphere_surface(3.0)
    total_H = integrate_over_surface(S, lambda u, v: gaussian_and_mean_curvature(S, u, v)[1])
    np.testing.assert_allclose(total_H, 4 * np.pi * 3.0, rtol=1e-12)
    # a geodesic-free check of the Theorema Egregium: the catenoid and helicoid are isometric
    c = 1.3
    v = np.linspace(-1, 1, 9)
    Kc = gaussian_and_mean_curvature(catenoid_surface(c), 0.2, v)[0]
    Kh = gaussian_and_mean_curvature(helicoid_surface(c), 0.2, c * np.sinh(v))[0]
    np.testing.assert_allclose(Kc, Kh, rtol=1e-12)


def test_curve_lengths_on_surfaces():
    S = sphere_surface(2.0)
    circle = lambda v0: lambda t: np.stack([t, np.full_like(t, v0)], -1)  # noqa: E731
    d_circle = lambda t: np.stack([np.ones_like(t), np.zeros_like(t)], -1)  # noqa: E731
    for v0 in (np.pi / 2, 0.4, 2.5):
        want = 2 * np.pi * 2.0 * np.sin(v0)
        np.testing.assert_allclose(
            curve_length_on_surface(S, circle(v0), d_circle, (0, 2 * np.pi)), want, rtol=1e-13
        )
        np.testing.assert_allclose(
            curve_length_on_surface(S, circle(v0), None, (0, 2 * np.pi)), want, rtol=1e-9
        )
    meridian = lambda t: np.stack([np.full_like(t, 1.0), t], -1)  # noqa: E731
    np.testing.assert_allclose(
        curve_length_on_surface(S, meridian, t_range=(0, np.pi)), 2 * np.pi, rtol=1e-9
    )
    # a polyline in the parameter domain: exact along a parallel (E constant), 2nd order otherwise
    T = torus_surface(10.0, 1.0)
    uv = np.stack([np.linspace(0, 2 * np.pi, 50), np.zeros(50)], -1)
    np.testing.assert_allclose(curve_length_on_surface(T, uv), 2 * np.pi * 11, rtol=1e-13)
    spiral = lambda t: np.stack([t, 3 * t], -1)  # noqa: E731
    exact = curve_length_on_surface(
        T, spiral, lambda t: np.stack([1 + 0 * t, 3 + 0 * t], -1), (0, 1.5), n=200
    )
    errs = []
    for k in (50, 100, 200):
        t = np.linspace(0, 1.5, k + 1)
        errs.append(abs(curve_length_on_surface(T, spiral(t)) - exact))
    assert np.all(np.log2(np.array(errs[:-1]) / np.array(errs[1:])) > 1.9)
    # (2, k) results (np.array([u(t), v(t)])) are read as well
    np.testing.assert_allclose(
        curve_length_on_surface(
            S, lambda t: np.array([t, np.pi / 2 + 0 * t]), t_range=(0, 2 * np.pi), n=2
        ),
        4 * np.pi,
        rtol=1e-9,
    )


def test_surface_area_of_a_triangulated_grid_converges_and_matches_libigl():
    """Sampling the torus on a grid: the mesh area converges to 4π²Rr at second order, and the
    angle defects over barycentric areas (libigl) approach the analytic K."""
    igl = pytest.importorskip("igl")
    R, r = 3.0, 1.0
    S = torus_surface(R, r)
    errs = []
    for n in (16, 32, 64):
        m = n // 2
        uu, vv = np.meshgrid(
            2 * np.pi * np.arange(n) / n, 2 * np.pi * np.arange(m) / m, indexing="ij"
        )
        Vx = S(uu, vv).reshape(-1, 3)
        i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
        a, b = i * m + j, ((i + 1) % n) * m + j
        c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
        Fx = np.concatenate(
            [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
        )
        errs.append(abs(0.5 * igl.doublearea(Vx, Fx).sum() - 4 * np.pi**2 * R * r))
    assert np.all(np.log2(np.array(errs[:-1]) / np.array(errs[1:])) > 1.9)
    Mb = igl.massmatrix(Vx, Fx, igl.MASSMATRIX_TYPE_BARYCENTRIC).diagonal()
    K_mesh = igl.gaussian_curvature(Vx, Fx) / Mb
    K_exact = gaussian_and_mean_curvature(S, uu.ravel(), vv.ravel())[0]
    np.testing.assert_allclose(K_mesh, K_exact, atol=0.02)


# ---------------------------------------------------------------------------------------------
# symbolic and numeric partials


def _finite_difference_partials(S, u, v, h=1e-5):
    X = lambda a, b: S(a, b)  # noqa: E731
    xu = (X(u + h, v) - X(u - h, v)) / (2 * h)
    xv = (X(u, v + h) - X(u, v - h)) / (2 * h)
    xuu = (X(u + h, v) - 2 * X(u, v) + X(u - h, v)) / h**2
    xvv = (X(u, v + h) - 2 * X(u, v) + X(u, v - h)) / h**2
    xuv = (X(u + h, v + h) - X(u + h, v - h) - X(u - h, v + h) + X(u - h, v - h)) / (4 * h * h)
    return {"x_u": xu, "x_v": xv, "x_uu": xuu, "x_uv": xuv, "x_vv": xvv}


@pytest.mark.parametrize("name", SURFACE_NAMES)
def test_hand_written_partials_agree_with_finite_differences(name):
    S = make_surface(name, **({"R": 3.0, "r": 1.0} if name == "torus" else {}))
    u, v = sample(S, margin=0.1)
    P = S.partials(u, v)
    for part, approx in _finite_difference_partials(S, u, v).items():
        tol = 1e-7 if part in ("x_u", "x_v") else 2e-4
        np.testing.assert_allclose(P[part], approx, atol=tol, err_msg=f"{name} {part}")


def test_from_sympy_agrees_with_the_hand_written_torus():
    sp = pytest.importorskip("sympy")
    u, v = sp.symbols("u v")
    R, r = 10, 1
    X = [(R + r * sp.cos(v)) * sp.cos(u), (R + r * sp.cos(v)) * sp.sin(u), r * sp.sin(v)]
    Ss = ps.from_sympy(X, u, v, domain=((0, 2 * np.pi), (0, 2 * np.pi)), name="sympy torus")
    T = torus_surface(10.0, 1.0)
    uu, vv = sample(T)
    for part in PARTS:
        np.testing.assert_allclose(
            getattr(Ss, part)(uu, vv), getattr(T, part)(uu, vv), atol=1e-12, err_msg=part
        )
    assert set(Ss.expressions) == set(PARTS)
    xu, xv = Ss.expressions["x_u"], Ss.expressions["x_v"]
    assert sp.trigsimp(xv.dot(xv)) == r**2  # G
    assert sp.expand(sp.trigsimp(xu.dot(xu)) - (R + r * sp.cos(v)) ** 2) == 0  # E
    np.testing.assert_allclose(surface_area(Ss), 4 * np.pi**2 * 10, rtol=1e-12)
    Ms = ps.from_sympy(sp.Matrix(X), u, v)  # a Matrix works too
    np.testing.assert_allclose(Ms(1.0, 2.0), T(1.0, 2.0), atol=1e-13)


def test_sympy_and_numeric_profiles_of_revolution():
    sp = pytest.importorskip("sympy")
    t = sp.symbols("t")
    c = 1.3
    sym = surface_of_revolution(c * sp.cosh(t), c * t, domain=((0, 2 * np.pi), (-1, 1)))
    num = surface_of_revolution(
        lambda s: c * np.cosh(s), lambda s: c * s, domain=((0, 2 * np.pi), (-1, 1))
    )
    exact = catenoid_surface(c, domain=((0, 2 * np.pi), (-1, 1)))
    u, v = sample(exact)
    for part in PARTS:
        np.testing.assert_allclose(
            getattr(sym, part)(u, v), getattr(exact, part)(u, v), atol=1e-13, err_msg=part
        )
        np.testing.assert_allclose(
            getattr(num, part)(u, v), getattr(exact, part)(u, v), atol=1e-8, err_msg=part
        )
    np.testing.assert_allclose(gaussian_and_mean_curvature(num, u, v)[1], 0.0, atol=1e-7)


def test_numeric_partials_of_a_ruled_surface_and_a_sympy_graph():
    sp = pytest.importorskip("sympy")
    a1, b1, a2, b2 = 1.0, 0.5, 0.5, 1.2
    exact = ellipse_arc_ruled_surface(a1, b1, a2, b2)
    numeric = ruled_surface(
        lambda s: np.stack([0 * s, a1 * np.cos(s), b1 * np.sin(s)], -1),
        lambda s: np.stack([1 + 0 * s, a2 * np.cos(s), b2 * np.sin(s)], -1),
        domain=((0, np.pi), (0, 1)),
    )
    u, v = sample(exact)
    for part in PARTS:
        np.testing.assert_allclose(
            getattr(numeric, part)(u, v), getattr(exact, part)(u, v), atol=1e-8, err_msg=part
        )
    x, y = sp.symbols("x y")
    h = x**2 * y + sp.Rational(3, 10) * sp.sin(2 * y) + sp.Rational(1, 5) * x
    gs = graph_surface(h)
    gn = next(s for s in _euler_surfaces() if s.name == "graph")
    uu, vv = sample(gn)
    for part in PARTS:
        np.testing.assert_allclose(
            getattr(gs, part)(uu, vv), getattr(gn, part)(uu, vv), atol=1e-13, err_msg=part
        )


# ---------------------------------------------------------------------------------------------
# shapes, names, and the flat namespace


def test_broadcasting_and_shapes():
    S = torus_surface(3.0, 1.0)
    u, v = np.linspace(0, 1, 4)[:, None], np.linspace(0, 2, 5)[None, :]
    assert S(u, v).shape == (4, 5, 3)
    assert unit_normal(S, u, v).shape == (4, 5, 3)
    assert all(a.shape == (4, 5) for a in first_fundamental_form(S, u, v))
    assert all(a.shape == (4, 5) for a in second_fundamental_form(S, u, v))
    assert shape_operator(S, u, v).shape == (4, 5, 2, 2)
    assert all(a.shape == (4, 5) for a in gaussian_and_mean_curvature(S, u, v))
    pc = surface_principal_curvatures(S, u, v)
    assert pc.k1.shape == (4, 5) and pc.d1.shape == (4, 5, 3)
    assert normal_curvature(S, u, v, [1.0, 1.0]).shape == (4, 5)
    assert normal_curvature(S, u, v, angle=np.zeros((4, 1))).shape == (4, 5)
    assert S(0.5, 0.5).shape == (3,) and gaussian_and_mean_curvature(S, 0.5, 0.5)[0].shape == ()
    assert S(np.zeros(3), np.zeros(3)).shape == (3, 3)
    pf = principal_curvatures_from_forms(np.eye(2), np.diag([3.0, 1.0]))
    np.testing.assert_allclose([pf.k1, pf.k2], [1.0, 3.0])


def test_callables_with_coordinates_first_are_accepted():
    T = torus_surface(3.0, 1.0)

    def coordinates_first(f):
        return lambda u, v: np.moveaxis(f(u, v), -1, 0)

    cols = ParametricSurface(*(coordinates_first(getattr(T, p)) for p in PARTS))
    for u in (np.linspace(0, 1, 3), np.linspace(0, 1, 4), 0.3):
        np.testing.assert_allclose(cols(u, 0.7), T(u, 0.7), atol=1e-15)
        np.testing.assert_allclose(
            gaussian_and_mean_curvature(cols, u, 0.7)[0],
            gaussian_and_mean_curvature(T, u, 0.7)[0],
            rtol=1e-14,
        )


def test_make_surface_and_short_names():
    for name in SURFACE_NAMES:
        kwargs = {"R": 2.0, "r": 1.0} if name == "torus" else {}
        assert isinstance(make_surface(name, **kwargs), ParametricSurface)
    assert (
        ps.torus is torus_surface
        and ps.sphere is sphere_surface
        and ps.cylinder is cylinder_surface
    )
    assert ps.helicoid is helicoid_surface and ps.catenoid is catenoid_surface
    # the flat namespace keeps the mesh generators of ddglib.shapes under the short names
    for short in ("torus", "cylinder", "helicoid", "catenoid", "sphere"):
        assert short not in ps.__all__
    assert ddglib.torus_surface is torus_surface
    assert getattr(ddglib, "torus", None) is not torus_surface


# ---------------------------------------------------------------------------------------------
# error paths


def test_parameter_errors():
    S = sphere_surface()
    with pytest.raises(
        DDGInputError, match=r"u and v could not be broadcast together: shapes \(3,\) and \(4,\)"
    ):
        first_fundamental_form(S, np.zeros(3), np.zeros(4))
    with pytest.raises(DDGInputError, match="u has 1 NaN or inf"):
        first_fundamental_form(S, [0.0, np.nan], 1.0)
    with pytest.raises(DDGInputError, match="v should hold real numbers"):
        first_fundamental_form(S, 0.0, "a")
    with pytest.raises(DDGInputError, match="v is None"):
        first_fundamental_form(S, 0.0, None)
    with pytest.raises(DDGInputError, match="u could not be read"):
        first_fundamental_form(S, [[0.0], [1.0, 2.0]], 1.0)
    with pytest.raises(DDGInputError, match="surface should be a ParametricSurface"):
        gaussian_and_mean_curvature("sphere", 0.0, 0.0)
    with pytest.raises(DDGInputError, match="surface should be a ParametricSurface"):
        surface_area(None)


def test_singular_points_and_bad_callables():
    S = sphere_surface()
    with pytest.raises(
        DDGInputError,
        match=r"singular \(x_u × x_v = 0, no normal\) at 1 point\(s\), "
        r"first at \(u, v\) = \(0.5, 0\)",
    ):
        unit_normal(S, [0.5, 0.5], [0.0, 1.0])
    with pytest.raises(DDGInputError, match="singular"):
        gaussian_and_mean_curvature(S, 0.0, 0.0)
    E, F, G = first_fundamental_form(S, 0.0, 0.0)  # the metric itself is defined at a pole
    assert float(E) == 0.0
    with pytest.raises(
        DDGInputError,
        match=r"lambert sphere\(r=1\)': x_u\(u, v\) is NaN or inf|x_v\(u, v\) is NaN or inf",
    ):
        first_fundamental_form(lambert_sphere(), 0.0, 1.0)
    bad_shape = ParametricSurface(*(lambda u, v: np.zeros(4),) * 6, name="bad")
    with pytest.raises(
        DDGInputError, match=r"surface 'bad': x\(u, v\) returned shape \(4,\); expected \(2, 3\)"
    ):
        bad_shape(np.zeros(2), np.zeros(2))

    def boom(u, v):
        raise ValueError("nope")

    failing = ParametricSurface(*(boom,) * 6, name="failing")
    with pytest.raises(
        DDGInputError,
        match=r"surface 'failing': x_u\(u, v\) failed or did not return numbers \(nope\)",
    ):
        first_fundamental_form(failing, 0.0, 0.0)
    with pytest.raises(DDGInputError, match="x_vv should be a callable"):
        ParametricSurface(*(boom,) * 5, 3.0)
    with pytest.raises(DDGInputError, match="name should be a string"):
        ParametricSurface(*(boom,) * 6, name=3)


@pytest.mark.parametrize(
    "domain, match",
    [
        ((0, 1), r"domain should be \(\(u_min, u_max\), \(v_min, v_max\)\), got shape \(2,\)"),
        (((1, 0), (0, 1)), "u_min < u_max"),
        (((0, 1), (0, np.inf)), "NaN or inf"),
    ],
)
def test_domain_errors(domain, match):
    with pytest.raises(DDGInputError, match=match):
        surface_area(sphere_surface(), domain)
    with pytest.raises(DDGInputError, match=match):
        sphere_surface(domain=domain)


def test_constructor_errors():
    for bad in (0.0, -1.0, np.nan, np.inf, True, "1", None):
        with pytest.raises(DDGInputError, match="r should be a"):
            sphere_surface(bad)
    with pytest.raises(DDGInputError, match=r"needs R > r \(a ring torus\), got R=1, r=2"):
        torus_surface(1.0, 2.0)
    with pytest.raises(DDGInputError, match="height should be a positive"):
        cylinder_surface(1.0, 0.0)
    with pytest.raises(DDGInputError, match="b2 should be a positive"):
        ellipse_arc_ruled_surface(1.0, 1.0, 1.0, -1.0)
    with pytest.raises(DDGInputError, match="name must be one of 'sphere'"):
        make_surface("klein bottle")
    with pytest.raises(
        DDGInputError, match=r"make_surface\('torus'\): .*unexpected keyword argument 'rr'"
    ):
        make_surface("torus", R=2.0, rr=1.0)
    with pytest.raises(DDGInputError, match="df should be a callable of one variable"):
        surface_of_revolution(np.cos, np.sin, 3.0)
    with pytest.raises(DDGInputError, match=r"f and g \(the profile curve\) are required"):
        surface_of_revolution(None, np.sin)
    with pytest.raises(DDGInputError, match="da should be a callable"):
        ruled_surface(np.cos, np.sin, da="x")
    with pytest.raises(DDGInputError, match=r"b \(a boundary curve\) is required"):
        ruled_surface(np.cos, None)
    with pytest.raises(DDGInputError, match="h_xy should be a callable"):
        graph_surface(lambda x, y: x * y, lambda x, y: y, lambda x, y: x, lambda x, y: 0 * x)


def test_sympy_errors():
    sp = pytest.importorskip("sympy")
    u, v, a = sp.symbols("u v a")
    with pytest.raises(
        DDGInputError, match=r"depends on symbols other than u, v: \['a'\]; substitute"
    ):
        ps.from_sympy([u, v, a * u], u, v)
    with pytest.raises(DDGInputError, match="should have 3 components"):
        ps.from_sympy([u, v], u, v)
    with pytest.raises(DDGInputError, match="v should be a sympy Symbol"):
        ps.from_sympy([u, v, u], u, "v")
    with pytest.raises(DDGInputError, match="two different symbols"):
        ps.from_sympy([u, v, u], u, u)
    with pytest.raises(DDGInputError, match="could not be read as three sympy expressions"):
        ps.from_sympy(42, u, v)
    with pytest.raises(DDGInputError, match=r"depend on one symbol t \(pass t=...\)"):
        surface_of_revolution(u * v, u)
    with pytest.raises(DDGInputError, match=r"depend on symbols other than t: \['a'\]"):
        surface_of_revolution(a * u, u, t=u)
    with pytest.raises(DDGInputError, match="t should be a sympy Symbol"):
        surface_of_revolution(u, u, t="u")
    with pytest.raises(DDGInputError, match="should depend on two symbols"):
        graph_surface(u * v * a)


def test_curvature_argument_errors():
    T = torus_surface(3.0, 1.0)
    with pytest.raises(DDGInputError, match="give exactly one of direction"):
        normal_curvature(T, 0.0, 0.0)
    with pytest.raises(DDGInputError, match="give exactly one of direction"):
        normal_curvature(T, 0.0, 0.0, [1.0, 0.0], angle=0.3)
    with pytest.raises(DDGInputError, match=r"direction should have shape \(..., 2\)"):
        normal_curvature(T, 0.0, 0.0, [1.0, 0.0, 0.0])
    with pytest.raises(DDGInputError, match="zero vector"):
        normal_curvature(T, [0.0, 1.0], 0.0, [[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(DDGInputError, match="does not broadcast"):
        normal_curvature(T, np.zeros(3), 0.0, np.ones((4, 2)))
    with pytest.raises(DDGInputError, match="angle of shape"):
        normal_curvature(T, np.zeros(3), 0.0, angle=np.zeros(4))
    with pytest.raises(DDGInputError, match="I is not positive definite at 1 point"):
        principal_curvatures_from_forms((1.0, 2.0, 1.0), (1.0, 0.0, 1.0))
    with pytest.raises(DDGInputError, match="I is not positive definite"):
        principal_curvatures_from_forms((-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))
    with pytest.raises(
        DDGInputError,
        match=r"II should be a tuple of 3 coefficient arrays or an array \(..., 2, 2\)",
    ):
        principal_curvatures_from_forms(np.eye(2), np.eye(3))
    with pytest.raises(DDGInputError, match="I should be symmetric"):
        principal_curvatures_from_forms(np.array([[1.0, 0.5], [0.0, 1.0]]), np.eye(2))
    with pytest.raises(DDGInputError, match=r"II\[1\] has 1 NaN"):
        principal_curvatures_from_forms(np.eye(2), (1.0, np.nan, 1.0))
    with pytest.raises(DDGInputError, match="could not be broadcast together"):
        principal_curvatures_from_forms((np.ones(2), 0.0, np.ones(3)), np.eye(2))


def test_integration_argument_errors():
    S = sphere_surface()
    for n in (0, 2.5, (3,), (3, 0), True):
        with pytest.raises(DDGInputError, match="n should be an integer"):
            surface_area(S, n=n)
    with pytest.raises(DDGInputError, match="f should be a callable"):
        integrate_over_surface(S, 3.0)
    with pytest.raises(DDGInputError, match=r"f\(u, v\) returned shape \(5,\)"):
        integrate_over_surface(S, lambda u, v: np.ones(5))
    with pytest.raises(DDGInputError, match=r"f\(u, v\) has .* NaN"):
        integrate_over_surface(S, lambda u, v: np.log(u - 3.0))
    line = np.stack([np.linspace(0, 1, 5), np.full(5, 1.0)], -1)
    with pytest.raises(DDGInputError, match="only used with a callable uv"):
        curve_length_on_surface(S, line, duv=lambda t: t)
    with pytest.raises(DDGInputError, match=r"a polyline uv should have shape \(k, 2\)"):
        curve_length_on_surface(S, np.zeros((5, 3)))
    f = lambda t: np.stack([t, t], -1)  # noqa: E731
    with pytest.raises(DDGInputError, match="t_min < t_max"):
        curve_length_on_surface(S, f, t_range=(1.0, 0.0))
    with pytest.raises(DDGInputError, match=r"t_range should be \(t_min, t_max\)"):
        curve_length_on_surface(S, f, t_range=(0.0, 1.0, 2.0))
    with pytest.raises(DDGInputError, match="duv should be a callable"):
        curve_length_on_surface(S, f, duv=3.0)
    with pytest.raises(DDGInputError, match=r"uv\(t\) should return \(len\(t\), 2\)"):
        curve_length_on_surface(S, lambda t: np.zeros((len(t), 3)))
    with pytest.raises(DDGInputError, match=r"uv\(t\) returned NaN or inf"):
        curve_length_on_surface(S, lambda t: np.stack([np.log(t - 2), t], -1))
