"""The example surfaces of the course, each a :class:`~ddglib.parametric.ParametricSurface` with
exact partial derivatives: sphere (and its Mercator and Lambert maps), cylinder, torus,
catenoid, helicoid and the ruled surface of the Inria exercise.

Every surface of revolution here puts ``u`` around the z-axis and lets ``v`` run *upward* along
the profile, so its normal ``x_u × x_v`` points outward.
"""

from __future__ import annotations

import numpy as np

from ..validation import DDGInputError, as_number, check_choice
from .surfaces import TWO_PI, ParametricSurface, ruled_surface, stack3, surface_of_revolution

__all__ = [
    "SURFACE_NAMES",
    "make_surface",
    "sphere_surface",
    "cylinder_surface",
    "torus_surface",
    "helicoid_surface",
    "catenoid_surface",
    "mercator_sphere",
    "lambert_sphere",
    "ellipse_arc_ruled_surface",
]


def sphere_surface(r: float = 1.0, *, domain=None) -> ParametricSurface:
    """Sphere of radius r centred at the origin, outward normals.

    Parameters
    ----------
    r : float, default 1
    domain : optional
        Default ``((0, 2π), (0, π))``.

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = r(\\cos u\\sin v, \\sin u\\sin v, -\\cos v)`: u is the longitude,
        v the polar angle measured from the *south* pole (v = π/2 is the equator).

    Notes
    -----
    :math:`E = r^2\\sin^2 v`, :math:`F = 0`, :math:`G = r^2` (the first fundamental form of the
    Inria exercise, whose parametrization has z = +r cos v and inward ``x_u × x_v``; measuring v
    from the south pole makes ``x_u × x_v`` point outward with the same E, F, G).
    :math:`L = r\\sin^2 v`, :math:`M = 0`, :math:`N = r`; :math:`K = 1/r^2`, :math:`H = 1/r`.
    Singular (no normal) at the poles v = 0, π. Area :math:`4\\pi r^2`, equator length
    :math:`2\\pi r`.

    Examples
    --------
    >>> from ddglib.parametric import gaussian_and_mean_curvature
    >>> K, H = gaussian_and_mean_curvature(sphere_surface(2.0), 1.0, 1.0)
    >>> float(np.round(K, 12)), float(np.round(H, 12))
    (0.25, 0.5)
    """
    r = as_number(r, "r", positive=True)
    return surface_of_revolution(
        lambda t: r * np.sin(t),
        lambda t: -r * np.cos(t),
        lambda t: r * np.cos(t),
        lambda t: r * np.sin(t),
        lambda t: -r * np.sin(t),
        lambda t: r * np.cos(t),
        domain=((0.0, TWO_PI), (0.0, np.pi)) if domain is None else domain,
        name=f"sphere(r={r:g})",
    )


def cylinder_surface(r: float = 1.0, height: float = 2.0, *, domain=None) -> ParametricSurface:
    """Open circular cylinder about the z-axis, centred at the origin, outward normals.

    Parameters
    ----------
    r : float, default 1
    height : float, default 2
        Total height; the default domain is ``((0, 2π), (−height/2, height/2))``.
    domain : optional

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = (r\\cos u, r\\sin u, v)`.

    Notes
    -----
    :math:`E = r^2, F = 0, G = 1`; :math:`L = r, M = N = 0`; κ1 = 0 (along the rulings),
    κ2 = 1/r, :math:`K = 0` (developable), :math:`H = 1/(2r)`. Area :math:`2\\pi r\\cdot` height.

    Examples
    --------
    >>> from ddglib.parametric import surface_area
    >>> round(surface_area(cylinder_surface(1.0, 2.0)) / np.pi, 12)
    4.0
    """
    r, height = as_number(r, "r", positive=True), as_number(height, "height", positive=True)
    return surface_of_revolution(
        lambda t: r + 0.0 * t,
        lambda t: 1.0 * t,
        lambda t: 0.0 * t,
        lambda t: 1.0 + 0.0 * t,
        lambda t: 0.0 * t,
        lambda t: 0.0 * t,
        domain=((0.0, TWO_PI), (-height / 2, height / 2)) if domain is None else domain,
        name=f"cylinder(r={r:g}, height={height:g})",
    )


def torus_surface(R: float, r: float, *, domain=None) -> ParametricSurface:
    """Torus of major radius R and minor radius r about the z-axis, outward normals.

    Parameters
    ----------
    R, r : float
        ``R > r > 0`` (the Inria exercise uses R = 10, r = 1).
    domain : optional
        Default ``((0, 2π), (0, 2π))``.

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = ((R + r\\cos v)\\cos u, (R + r\\cos v)\\sin u, r\\sin v)`: u goes
        around the z-axis, v around the tube (v = 0 on the outer equator).

    Notes
    -----
    :math:`E = (R + r\\cos v)^2`, :math:`F = 0`, :math:`G = r^2`;
    :math:`K = \\cos v / (r(R + r\\cos v))`, :math:`H = (R + 2r\\cos v) / (2r(R + r\\cos v))`;
    area :math:`4\\pi^2 R r`; :math:`\\int K\\,dA = 0 = 2\\pi\\chi`.

    Examples
    --------
    >>> from ddglib.parametric import surface_area
    >>> round(surface_area(torus_surface(10.0, 1.0)) / np.pi**2, 10)
    40.0
    """
    R, r = as_number(R, "R", positive=True), as_number(r, "r", positive=True)
    if R <= r:
        raise DDGInputError(f"torus_surface needs R > r (a ring torus), got R={R:g}, r={r:g}")
    return surface_of_revolution(
        lambda t: R + r * np.cos(t),
        lambda t: r * np.sin(t),
        lambda t: -r * np.sin(t),
        lambda t: r * np.cos(t),
        lambda t: -r * np.cos(t),
        lambda t: -r * np.sin(t),
        domain=((0.0, TWO_PI), (0.0, TWO_PI)) if domain is None else domain,
        name=f"torus(R={R:g}, r={r:g})",
    )


def catenoid_surface(c: float = 1.0, *, domain=None) -> ParametricSurface:
    """Catenoid with neck radius c, a minimal surface of revolution, in isothermal coordinates.

    Parameters
    ----------
    c : float, default 1
    domain : optional
        Default ``((0, 2π), (−1, 1))`` (heights −c to c).

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = c(\\cosh v\\cos u, \\cosh v\\sin u, v)`, outward normals.

    Notes
    -----
    :math:`E = G = c^2\\cosh^2 v`, :math:`F = 0` (conformal); :math:`H = 0`,
    :math:`K = -1/(c^2\\cosh^4 v)`. Locally isometric to the helicoid of the same c: its point
    at height parameter v corresponds to the helicoid's :math:`v_h = c\\sinh v`.

    Examples
    --------
    >>> from ddglib.parametric import gaussian_and_mean_curvature
    >>> K, H = gaussian_and_mean_curvature(catenoid_surface(1.0), 0.0, 0.0)
    >>> float(np.round(K, 12)), float(np.round(H, 12)) + 0.0
    (-1.0, 0.0)
    """
    c = as_number(c, "c", positive=True)
    return surface_of_revolution(
        lambda t: c * np.cosh(t),
        lambda t: c * t,
        lambda t: c * np.sinh(t),
        lambda t: c + 0.0 * t,
        lambda t: c * np.cosh(t),
        lambda t: 0.0 * t,
        domain=((0.0, TWO_PI), (-1.0, 1.0)) if domain is None else domain,
        name=f"catenoid(c={c:g})",
    )


def mercator_sphere(r: float = 1.0, w_max: float = 3.0, *, domain=None) -> ParametricSurface:
    """The sphere in Mercator coordinates: a conformal parametrization.

    Parameters
    ----------
    r : float, default 1
    w_max : float, default 3
        Default domain ``((0, 2π), (−w_max, w_max))``; latitude :math:`\\arctan\\sinh w`
        reaches ±84.3° at w = ±3 (the poles are at w = ±∞).
    domain : optional

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, w) = r(\\cos u / \\cosh w, \\sin u / \\cosh w, \\tanh w)`,
        outward normals.

    Notes
    -----
    :math:`E = G = r^2/\\cosh^2 w`, :math:`F = 0`: the first fundamental form is a multiple of
    the identity, so angles are preserved (areas are not: the covered area is
    :math:`4\\pi r^2\\tanh w_{max}`).

    Examples
    --------
    >>> from ddglib.parametric import first_fundamental_form
    >>> E, F, G = first_fundamental_form(mercator_sphere(), 0.4, 1.2)
    >>> bool(np.isclose(E, G)), float(np.round(F, 12)) + 0.0
    (True, 0.0)
    """
    r, w_max = as_number(r, "r", positive=True), as_number(w_max, "w_max", positive=True)
    sech = lambda w: 1.0 / np.cosh(w)  # noqa: E731
    return surface_of_revolution(
        lambda w: r * sech(w),
        lambda w: r * np.tanh(w),
        lambda w: -r * sech(w) * np.tanh(w),
        lambda w: r * sech(w) ** 2,
        lambda w: r * (sech(w) * np.tanh(w) ** 2 - sech(w) ** 3),
        lambda w: -2.0 * r * sech(w) ** 2 * np.tanh(w),
        domain=((0.0, TWO_PI), (-w_max, w_max)) if domain is None else domain,
        name=f"mercator sphere(r={r:g})",
    )


def lambert_sphere(r: float = 1.0, *, domain=None) -> ParametricSurface:
    """The sphere by Lambert's cylindrical equal-area map: an area-preserving parametrization.

    Parameters
    ----------
    r : float, default 1
    domain : optional
        Default ``((0, 2π), (−1, 1))``.

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, z) = r(\\sqrt{1 - z^2}\\cos u, \\sqrt{1 - z^2}\\sin u, z)`
        (Archimedes' projection of the sphere onto its circumscribed cylinder, inverted),
        outward normals.

    Notes
    -----
    :math:`E = r^2(1 - z^2)`, :math:`F = 0`, :math:`G = r^2/(1 - z^2)`, so
    :math:`\\sqrt{EG - F^2} = r^2` everywhere: equal parameter areas have equal surface areas
    (angles are not preserved). Singular at the poles z = ±1, which the area quadrature never
    evaluates.

    Examples
    --------
    >>> from ddglib.parametric import first_fundamental_form
    >>> E, F, G = first_fundamental_form(lambert_sphere(2.0), 0.4, 0.5)
    >>> float(np.round(np.sqrt(E * G - F**2), 12))
    4.0
    """
    r = as_number(r, "r", positive=True)
    return surface_of_revolution(
        lambda z: r * np.sqrt(1.0 - z * z),
        lambda z: r * z,
        lambda z: -r * z / np.sqrt(1.0 - z * z),
        lambda z: r + 0.0 * z,
        lambda z: -r / (1.0 - z * z) ** 1.5,
        lambda z: 0.0 * z,
        domain=((0.0, TWO_PI), (-1.0, 1.0)) if domain is None else domain,
        name=f"lambert sphere(r={r:g})",
    )


def helicoid_surface(c: float = 1.0, *, domain=None) -> ParametricSurface:
    """Helicoid of pitch 2πc, a ruled minimal surface.

    Parameters
    ----------
    c : float, default 1
    domain : optional
        Default ``((0, 2π), (−1, 1))``.

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = (v\\cos u, v\\sin u, c u)`.

    Notes
    -----
    :math:`E = v^2 + c^2`, :math:`F = 0`, :math:`G = 1`; :math:`L = N = 0`,
    :math:`M = -c/\\sqrt{v^2 + c^2}`; :math:`H = 0`, :math:`K = -c^2/(v^2 + c^2)^2`.

    Examples
    --------
    >>> from ddglib.parametric import gaussian_and_mean_curvature
    >>> K, H = gaussian_and_mean_curvature(helicoid_surface(1.0), 0.5, 0.0)
    >>> float(np.round(K, 12)), float(np.round(H, 12)) + 0.0
    (-1.0, 0.0)
    """
    c = as_number(c, "c", positive=True)
    return ParametricSurface(
        x=lambda u, v: stack3(v * np.cos(u), v * np.sin(u), c * u + 0.0 * v),
        x_u=lambda u, v: stack3(-v * np.sin(u), v * np.cos(u), c + 0.0 * (u + v)),
        x_v=lambda u, v: stack3(np.cos(u), np.sin(u), 0.0 * (u + v)),
        x_uu=lambda u, v: stack3(-v * np.cos(u), -v * np.sin(u), 0.0 * (u + v)),
        x_uv=lambda u, v: stack3(-np.sin(u), np.cos(u), 0.0 * (u + v)),
        x_vv=lambda u, v: np.zeros(np.broadcast(u, v).shape + (3,)),
        domain=((0.0, TWO_PI), (-1.0, 1.0)) if domain is None else domain,
        name=f"helicoid(c={c:g})",
    )


def ellipse_arc_ruled_surface(
    a1: float = 1.0, b1: float = 0.5, a2: float = 0.5, b2: float = 1.0, *, domain=None
) -> ParametricSurface:
    """The ruled surface of the Inria exercise joining two half-ellipses in the planes x = 0, 1.

    Parameters
    ----------
    a1, b1, a2, b2 : float
        Positive semi-axes of :math:`\\alpha(u) = (0, a_1\\cos u, b_1\\sin u)` and
        :math:`\\beta(u) = (1, a_2\\cos u, b_2\\sin u)`, 0 ≤ u ≤ π.
    domain : optional
        Default ``((0, π), (0, 1))``.

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = (1 - v)\\alpha(u) + v\\beta(u) = (v, A(v)\\cos u, B(v)\\sin u)`
        with :math:`A = (1 - v)a_1 + v a_2`, :math:`B = (1 - v) b_1 + v b_2`.

    Notes
    -----
    Each section x = const = v is a half-ellipse with semi-axes A(v), B(v). With
    :math:`\\mathbf x_u \\times \\mathbf x_v = (-(A(b_2 - b_1)\\sin^2 u + B(a_2 - a_1)\\cos^2 u),
    B\\cos u, A\\sin u)` one finds :math:`M \\propto (a_1 b_2 - a_2 b_1)\\sin u\\cos u`, so the
    surface is developable (K = 0) iff :math:`a_1 b_2 = a_2 b_1`: a cylinder when
    :math:`a_1 = a_2, b_1 = b_2`, otherwise a cone with apex where A and B vanish together.
    Otherwise K < 0 away from u = 0, π/2, π.

    Examples
    --------
    >>> from ddglib.parametric import gaussian_and_mean_curvature
    >>> cone = ellipse_arc_ruled_surface(1.0, 0.5, 2.0, 1.0)
    >>> K, H = gaussian_and_mean_curvature(cone, 0.7, 0.3)
    >>> abs(float(K)) < 1e-12
    True
    """
    named = ((a1, "a1"), (b1, "b1"), (a2, "a2"), (b2, "b2"))
    a1, b1, a2, b2 = (as_number(x, name, positive=True) for x, name in named)

    def ellipse(x0, a, b, k):
        def c(u):
            u = np.asarray(u, dtype=np.float64)
            if k == 0:
                return stack3(x0 + 0.0 * u, a * np.cos(u), b * np.sin(u))
            if k == 1:
                return stack3(0.0 * u, -a * np.sin(u), b * np.cos(u))
            return stack3(0.0 * u, -a * np.cos(u), -b * np.sin(u))

        return c

    return ruled_surface(
        ellipse(0.0, a1, b1, 0),
        ellipse(1.0, a2, b2, 0),
        ellipse(0.0, a1, b1, 1),
        ellipse(1.0, a2, b2, 1),
        ellipse(0.0, a1, b1, 2),
        ellipse(1.0, a2, b2, 2),
        domain=((0.0, np.pi), (0.0, 1.0)) if domain is None else domain,
        name=f"ellipse-arc ruled surface(a1={a1:g}, b1={b1:g}, a2={a2:g}, b2={b2:g})",
    )


_CONSTRUCTORS = {
    "sphere": sphere_surface,
    "cylinder": cylinder_surface,
    "torus": torus_surface,
    "helicoid": helicoid_surface,
    "catenoid": catenoid_surface,
    "mercator_sphere": mercator_sphere,
    "lambert_sphere": lambert_sphere,
    "ellipse_arc_ruled_surface": ellipse_arc_ruled_surface,
}
#: Names accepted by :func:`make_surface`.
SURFACE_NAMES = tuple(_CONSTRUCTORS)


def make_surface(name: str, **params) -> ParametricSurface:
    """A named example surface, e.g. ``make_surface("torus", R=10, r=1)``.

    Parameters
    ----------
    name : str
        One of :data:`SURFACE_NAMES`: "sphere", "cylinder", "torus", "helicoid", "catenoid",
        "mercator_sphere", "lambert_sphere", "ellipse_arc_ruled_surface".
    **params
        Keyword arguments of the matching ``*_surface`` constructor.

    Returns
    -------
    ParametricSurface

    Examples
    --------
    >>> make_surface("torus", R=10, r=1).name
    'torus(R=10, r=1)'
    """
    check_choice(name, "name", SURFACE_NAMES)
    try:
        return _CONSTRUCTORS[name](**params)
    except TypeError as err:
        raise DDGInputError(f"make_surface({name!r}): {err}") from None


# short names (not re-exported by ddglib, where ddglib.shapes owns them)
sphere = sphere_surface
cylinder = cylinder_surface
torus = torus_surface
helicoid = helicoid_surface
catenoid = catenoid_surface
