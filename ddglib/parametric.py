"""Parametric surfaces: fundamental forms, curvatures, areas and lengths of smooth surfaces.

A :class:`ParametricSurface` holds a map :math:`\\mathbf x(u, v)` into R³ together with its first
and second partial derivatives, each a vectorized callable ``(u, v) -> (..., 3)``, a parameter
domain and a name. Every function below evaluates on arrays ``u``, ``v`` of any broadcastable
shapes and returns arrays of the broadcast shape (with a trailing axis of 3 for vectors and
(2, 2) for matrices), so a whole grid is one call.

Conventions
-----------
Normal
    ``unit_normal = x_u × x_v / |x_u × x_v|``. The constructors here put ``u`` around the z-axis
    and let ``v`` run *upward* along the profile, so the normal is **outward** on the sphere,
    the torus, the cylinder, the catenoid and the Mercator and Lambert maps of the sphere, and
    upward on a graph ``z = h(x, y)``.
Second fundamental form
    ``L = −x_uu · n``, ``M = −x_uv · n``, ``N = −x_vv · n`` (equivalently
    :math:`\\mathrm{II}(w, w) = \\langle d\\mathbf n(w), w \\rangle`, the sign of the USC notes),
    so a surface that bends *away* from its normal has positive normal curvature: on a sphere of
    radius r with outward normals every normal curvature is ``1/r`` and ``H = 1/r``, matching
    ``Δx = −2Hn`` and the mesh functions of ddglib. (The Inria notes write ``e = x_uu · n``, the
    opposite sign.) Principal curvatures are sorted ``κ1 ≤ κ2``; ``H = (κ1 + κ2)/2``,
    ``K = κ1 κ2``.
Short names
    ``ddglib.parametric.sphere``, ``cylinder``, ``torus``, ``helicoid`` and ``catenoid`` are
    aliases of the ``*_surface`` constructors. They are not re-exported from ``ddglib`` itself,
    where those names belong to the mesh generators of :mod:`ddglib.shapes`.

References
----------
M. P. do Carmo, *Differential Geometry of Curves and Surfaces*, 1976, chapter 3.
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .validation import DDGInputError, check_choice

__all__ = [
    "ParametricSurface",
    "ParametricPrincipalCurvatures",
    "SURFACE_NAMES",
    "make_surface",
    "sphere_surface",
    "cylinder_surface",
    "torus_surface",
    "helicoid_surface",
    "catenoid_surface",
    "mercator_sphere",
    "lambert_sphere",
    "surface_of_revolution",
    "ruled_surface",
    "ellipse_arc_ruled_surface",
    "graph_surface",
    "from_sympy",
    "unit_normal",
    "first_fundamental_form",
    "second_fundamental_form",
    "shape_operator",
    "normal_curvature",
    "principal_curvatures_from_forms",
    "surface_principal_curvatures",
    "gaussian_and_mean_curvature",
    "surface_area",
    "integrate_over_surface",
    "curve_length_on_surface",
]

_PARTS = ("x", "x_u", "x_v", "x_uu", "x_uv", "x_vv")
TWO_PI = 2.0 * np.pi

ParametricPrincipalCurvatures = namedtuple(
    "ParametricPrincipalCurvatures", ["k1", "k2", "d1", "d2"]
)
ParametricPrincipalCurvatures.__doc__ = """Principal curvatures ``k1 ≤ k2`` and their directions.

From :func:`principal_curvatures_from_forms` the directions ``d1``, ``d2`` are parameter-space
vectors ``(du, dv)`` of shape (..., 2), unit and orthogonal in the first fundamental form; from
:func:`surface_principal_curvatures` they are the unit tangent vectors ``du x_u + dv x_v`` in R³,
shape (..., 3).
"""


# --------------------------------------------------------------------------------------------
# input checks


def _real_array(x, name: str) -> np.ndarray:
    if x is None:
        raise DDGInputError(f"{name} is None; expected a number or an array of numbers")
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as err:
        raise DDGInputError(f"{name} could not be read as an array: {err}") from None
    if a.dtype.kind not in "iuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has {int((~np.isfinite(a)).sum())} NaN or inf entries")
    return a


def _as_uv(u, v) -> tuple[np.ndarray, np.ndarray]:
    a, b = _real_array(u, "u"), _real_array(v, "v")
    try:
        a, b = np.broadcast_arrays(a, b)
    except ValueError:
        raise DDGInputError(
            f"u and v could not be broadcast together: shapes {a.shape} and {b.shape}"
        ) from None
    return a, b


def _as_domain(domain, name: str = "domain") -> tuple[tuple[float, float], tuple[float, float]]:
    a = _real_array(domain, name)
    if a.shape != (2, 2):
        raise DDGInputError(
            f"{name} should be ((u_min, u_max), (v_min, v_max)), got shape {a.shape}"
        )
    if not (a[:, 0] < a[:, 1]).all():
        raise DDGInputError(f"{name} should have u_min < u_max and v_min < v_max, got {a.tolist()}")
    return (float(a[0, 0]), float(a[0, 1])), (float(a[1, 0]), float(a[1, 1]))


def _number(x, name: str, positive: bool = True) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise DDGInputError(f"{name} should be a number, got {x!r}")
    x = float(x)
    if not np.isfinite(x) or (positive and x <= 0):
        raise DDGInputError(
            f"{name} should be a {'positive ' if positive else ''}finite number, got {x}"
        )
    return x


def _as_surface(surface) -> "ParametricSurface":
    if not isinstance(surface, ParametricSurface):
        raise DDGInputError(
            "surface should be a ParametricSurface (e.g. sphere_surface(1.0)), "
            f"got {type(surface).__name__}"
        )
    return surface


def _as_n(n, name: str = "n") -> tuple[int, int]:
    pair = n if isinstance(n, (tuple, list)) else (n, n)
    if len(pair) != 2:
        raise DDGInputError(f"{name} should be an integer or a pair of integers, got {n!r}")
    out = []
    for k in pair:
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
            raise DDGInputError(f"{name} should be an integer >= 1 or a pair of them, got {n!r}")
        out.append(int(k))
    return out[0], out[1]


def _is_sympy(obj) -> bool:
    return type(obj).__module__.split(".")[0] == "sympy"


def _stack3(a, b, c) -> np.ndarray:
    return np.stack(
        np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float), np.asarray(c, float)),
        axis=-1,
    )


# --------------------------------------------------------------------------------------------
# the surface object


@dataclass(frozen=True)
class ParametricSurface:
    """A parametrized surface with its first and second partial derivatives.

    Parameters
    ----------
    x, x_u, x_v, x_uu, x_uv, x_vv : callables
        Vectorized maps ``(u, v) -> (..., 3)`` for arrays ``u``, ``v`` of one (broadcast) shape;
        a constant result such as ``np.zeros(3)`` is broadcast. ``np.array([x, y, z])`` with
        the coordinate first, shape (3, ...), is accepted too.
    domain : ((u_min, u_max), (v_min, v_max)), default ((0, 1), (0, 1))
        Parameter rectangle used by :func:`surface_area` and :func:`integrate_over_surface`
        (the callables may be evaluated anywhere).
    name : str
        Used in messages.
    expressions : optional
        The sympy expressions the callables came from (set by :func:`from_sympy`).

    Notes
    -----
    Build one with a constructor (:func:`sphere_surface`, :func:`torus_surface`,
    :func:`surface_of_revolution`, :func:`ruled_surface`, :func:`from_sympy`, ...) rather than
    by hand; call it as ``surface(u, v)`` for points.

    Examples
    --------
    >>> S = sphere_surface(2.0)
    >>> np.round(S(0.0, np.pi / 2), 12) + 0.0
    array([2., 0., 0.])
    >>> S.partials(0.0, np.pi / 2)["x_v"].round(12)
    array([0., 0., 2.])
    """

    x: Callable
    x_u: Callable
    x_v: Callable
    x_uu: Callable
    x_uv: Callable
    x_vv: Callable
    domain: Any = ((0.0, 1.0), (0.0, 1.0))
    name: str = "surface"
    expressions: Any = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        for part in _PARTS:
            if not callable(getattr(self, part)):
                raise DDGInputError(
                    f"{part} should be a callable (u, v) -> (..., 3), got {getattr(self, part)!r}"
                )
        if not isinstance(self.name, str):
            raise DDGInputError(f"name should be a string, got {self.name!r}")
        object.__setattr__(self, "domain", _as_domain(self.domain))

    def __call__(self, u, v) -> np.ndarray:
        """Points ``x(u, v)``, shape (..., 3)."""
        u, v = _as_uv(u, v)
        return _evaluate(self, "x", u, v)

    def partials(self, u, v) -> dict[str, np.ndarray]:
        """All six of ``x, x_u, x_v, x_uu, x_uv, x_vv`` at ``(u, v)``, each (..., 3)."""
        u, v = _as_uv(u, v)
        return {part: _evaluate(self, part, u, v) for part in _PARTS}


def _evaluate(surface: ParametricSurface, part: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Call one of the surface's callables and check the result: (..., 3), finite."""
    fn = getattr(surface, part)
    target = u.shape + (3,)

    def call(uu, vv):
        with np.errstate(all="ignore"):
            try:
                return np.asarray(fn(uu, vv), dtype=np.float64)
            except (ValueError, TypeError, IndexError) as err:
                raise DDGInputError(
                    f"surface {surface.name!r}: {part}(u, v) failed or did not return numbers "
                    f"({err})"
                ) from None

    r = call(u, v)
    first = (3,) + u.shape
    if r.shape == first and first != target:
        r = np.moveaxis(r, 0, -1)
    elif r.shape == first == target and u.size > 0:  # e.g. u of shape (3,): which axis is xyz?
        probe = call(u.reshape(-1)[:1], v.reshape(-1)[:1])
        if probe.shape == (3, 1):
            r = np.moveaxis(r, 0, -1)
    if r.shape != target:
        try:
            r = np.broadcast_to(r, target)
        except ValueError:
            raise DDGInputError(
                f"surface {surface.name!r}: {part}(u, v) returned shape {r.shape}; "
                f"expected {target} (u.shape + (3,))"
            ) from None
    bad = ~np.isfinite(r).all(axis=-1)
    if bad.any():
        idx = tuple(np.argwhere(bad)[0])
        raise DDGInputError(
            f"surface {surface.name!r}: {part}(u, v) is NaN or inf at {int(bad.sum())} point(s), "
            f"first at (u, v) = ({u[idx]:.6g}, {v[idx]:.6g})"
        )
    return r


# --------------------------------------------------------------------------------------------
# constructors


def _numeric_derivative(fn: Callable, order: int) -> Callable:
    """Five-point central difference of a function of one variable (error about 1e-10)."""
    eps = np.finfo(float).eps
    rel = eps ** (1 / 5) if order == 1 else eps ** (1 / 6)

    def d(t):
        t = np.asarray(t, dtype=np.float64)
        h = rel * np.maximum(1.0, np.abs(t))
        f = [np.asarray(fn(t + k * h), dtype=np.float64) for k in (-2, -1, 0, 1, 2)]
        if order == 1:
            num, den = f[0] - 8 * f[1] + 8 * f[3] - f[4], 12 * h
        else:
            num, den = -f[0] + 16 * f[1] - 30 * f[2] + 16 * f[3] - f[4], 12 * h * h
        den = den.reshape(den.shape + (1,) * (num.ndim - den.ndim))
        return num / den

    return d


def _lambdify1(expr, t):
    import sympy

    fn = sympy.lambdify(t, expr, modules="numpy")
    return lambda s: (
        np.asarray(fn(s), dtype=np.float64) + np.zeros_like(np.asarray(s, dtype=np.float64))
    )


def surface_of_revolution(
    f,
    g,
    df=None,
    dg=None,
    d2f=None,
    d2g=None,
    *,
    t=None,
    domain=((0.0, TWO_PI), (0.0, 1.0)),
    name: str = "surface of revolution",
) -> ParametricSurface:
    """The surface swept by the profile curve ``(ρ, z) = (f(t), g(t))`` rotating about the z-axis.

    Parameters
    ----------
    f, g : callables of one variable, or sympy expressions in the symbol ``t``
        Distance from the axis and height of the profile.
    df, dg, d2f, d2g : callables, optional
        First and second derivatives of f and g. With sympy expressions they are derived
        symbolically; with callables any that are missing are computed by five-point central
        differences (accurate to about 1e-10 relative).
    t : sympy.Symbol, optional
        The profile parameter, when f and g are sympy expressions (inferred if they share a
        single free symbol).
    domain : ((u_min, u_max), (v_min, v_max)), default ((0, 2π), (0, 1))
        ``u`` is the rotation angle, ``v`` the profile parameter t.
    name : str

    Returns
    -------
    ParametricSurface
        :math:`\\mathbf x(u, v) = (f(v)\\cos u, f(v)\\sin u, g(v))`.

    Notes
    -----
    :math:`E = f^2`, :math:`F = 0`, :math:`G = f'^2 + g'^2`, so the area element is
    :math:`f\\sqrt{f'^2 + g'^2}`; for a unit-speed profile the area is
    :math:`2\\pi\\int \\rho\\,dt` (Pappus). The unit normal is
    :math:`(g'\\cos u, g'\\sin u, -f') / \\sqrt{f'^2 + g'^2}`: it points away from the axis where
    the profile climbs (g' > 0). Parallels and meridians are lines of curvature.

    Examples
    --------
    >>> cone = surface_of_revolution(lambda t: t, lambda t: t, lambda t: 1 + 0 * t,
    ...                              lambda t: 1 + 0 * t, domain=((0, 2 * np.pi), (1, 2)))
    >>> K, H = gaussian_and_mean_curvature(cone, 0.3, 1.5)
    >>> round(float(K), 8), round(float(H), 8)
    (0.0, 0.23570226)
    """
    if _is_sympy(f) or _is_sympy(g):
        import sympy

        f, g = sympy.sympify(f), sympy.sympify(g)
        if t is None:
            free = f.free_symbols | g.free_symbols
            if len(free) != 1:
                raise DDGInputError(
                    "f and g should depend on one symbol t (pass t=...), got free symbols "
                    f"{sorted(map(str, free))}"
                )
            (t,) = free
        elif not isinstance(t, sympy.Symbol):
            raise DDGInputError(f"t should be a sympy Symbol, got {t!r}")
        extra = (f.free_symbols | g.free_symbols) - {t}
        if extra:
            raise DDGInputError(
                f"f and g depend on symbols other than t: {sorted(map(str, extra))}"
            )
        df, dg = sympy.diff(f, t), sympy.diff(g, t)
        d2f, d2g = sympy.diff(df, t), sympy.diff(dg, t)
        f, g, df, dg, d2f, d2g = (_lambdify1(e, t) for e in (f, g, df, dg, d2f, d2g))
    else:
        for label, fn in (("f", f), ("g", g), ("df", df), ("dg", dg), ("d2f", d2f), ("d2g", d2g)):
            if fn is not None and not callable(fn):
                raise DDGInputError(
                    f"{label} should be a callable of one variable (or a sympy expression), "
                    f"got {fn!r}"
                )
        if f is None or g is None:
            raise DDGInputError("f and g (the profile curve) are required")
        df = df if df is not None else _numeric_derivative(f, 1)
        dg = dg if dg is not None else _numeric_derivative(g, 1)
        d2f = d2f if d2f is not None else _numeric_derivative(f, 2)
        d2g = d2g if d2g is not None else _numeric_derivative(g, 2)

    return ParametricSurface(
        x=lambda u, v: _stack3(f(v) * np.cos(u), f(v) * np.sin(u), g(v)),
        x_u=lambda u, v: _stack3(-f(v) * np.sin(u), f(v) * np.cos(u), 0.0 * u),
        x_v=lambda u, v: _stack3(df(v) * np.cos(u), df(v) * np.sin(u), dg(v) + 0.0 * u),
        x_uu=lambda u, v: _stack3(-f(v) * np.cos(u), -f(v) * np.sin(u), 0.0 * u),
        x_uv=lambda u, v: _stack3(-df(v) * np.sin(u), df(v) * np.cos(u), 0.0 * u),
        x_vv=lambda u, v: _stack3(d2f(v) * np.cos(u), d2f(v) * np.sin(u), d2g(v) + 0.0 * u),
        domain=domain,
        name=name,
    )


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
    >>> K, H = gaussian_and_mean_curvature(sphere_surface(2.0), 1.0, 1.0)
    >>> float(np.round(K, 12)), float(np.round(H, 12))
    (0.25, 0.5)
    """
    r = _number(r, "r")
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
    >>> round(surface_area(cylinder_surface(1.0, 2.0)) / np.pi, 12)
    4.0
    """
    r, height = _number(r, "r"), _number(height, "height")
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
    >>> round(surface_area(torus_surface(10.0, 1.0)) / np.pi**2, 10)
    40.0
    """
    R, r = _number(R, "R"), _number(r, "r")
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
    >>> K, H = gaussian_and_mean_curvature(catenoid_surface(1.0), 0.0, 0.0)
    >>> float(np.round(K, 12)), float(np.round(H, 12)) + 0.0
    (-1.0, 0.0)
    """
    c = _number(c, "c")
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
    >>> E, F, G = first_fundamental_form(mercator_sphere(), 0.4, 1.2)
    >>> bool(np.isclose(E, G)), float(np.round(F, 12)) + 0.0
    (True, 0.0)
    """
    r, w_max = _number(r, "r"), _number(w_max, "w_max")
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
    >>> E, F, G = first_fundamental_form(lambert_sphere(2.0), 0.4, 0.5)
    >>> float(np.round(np.sqrt(E * G - F**2), 12))
    4.0
    """
    r = _number(r, "r")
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
    >>> K, H = gaussian_and_mean_curvature(helicoid_surface(1.0), 0.5, 0.0)
    >>> float(np.round(K, 12)), float(np.round(H, 12)) + 0.0
    (-1.0, 0.0)
    """
    c = _number(c, "c")
    return ParametricSurface(
        x=lambda u, v: _stack3(v * np.cos(u), v * np.sin(u), c * u + 0.0 * v),
        x_u=lambda u, v: _stack3(-v * np.sin(u), v * np.cos(u), c + 0.0 * (u + v)),
        x_v=lambda u, v: _stack3(np.cos(u), np.sin(u), 0.0 * (u + v)),
        x_uu=lambda u, v: _stack3(-v * np.cos(u), -v * np.sin(u), 0.0 * (u + v)),
        x_uv=lambda u, v: _stack3(-np.sin(u), np.cos(u), 0.0 * (u + v)),
        x_vv=lambda u, v: np.zeros(np.broadcast(u, v).shape + (3,)),
        domain=((0.0, TWO_PI), (-1.0, 1.0)) if domain is None else domain,
        name=f"helicoid(c={c:g})",
    )


def ruled_surface(
    a,
    b,
    da=None,
    db=None,
    d2a=None,
    d2b=None,
    *,
    domain=((0.0, 1.0), (0.0, 1.0)),
    name="ruled surface",
) -> ParametricSurface:
    """The ruled surface ``x(u, v) = (1 − v) a(u) + v b(u)`` joining two curves by segments.

    Parameters
    ----------
    a, b : callables
        Curves ``u -> (..., 3)``.
    da, db, d2a, d2b : callables, optional
        Their first and second derivatives; missing ones are computed by five-point central
        differences (about 1e-10 relative accuracy).
    domain : default ((0, 1), (0, 1))
        ``v = 0`` on a, ``v = 1`` on b.
    name : str

    Returns
    -------
    ParametricSurface

    Notes
    -----
    :math:`\\mathbf x_v = b - a` and :math:`\\mathbf x_{vv} = 0`, so :math:`N = 0` and
    :math:`K = -M^2/(EG - F^2) \\le 0`: a ruled surface is nowhere elliptic, and it is
    developable (K = 0) exactly where :math:`\\mathbf x_{uv} = b' - a'` lies in the tangent plane.

    Examples
    --------
    >>> a = lambda u: np.stack([np.cos(u), np.sin(u), 0 * u], axis=-1)
    >>> b = lambda u: np.stack([np.cos(u), np.sin(u), 1 + 0 * u], axis=-1)
    >>> S = ruled_surface(a, b, domain=((0, 2 * np.pi), (0, 1)))  # a cylinder
    >>> round(surface_area(S) / np.pi, 8)
    2.0
    """
    for label, fn in (("a", a), ("b", b), ("da", da), ("db", db), ("d2a", d2a), ("d2b", d2b)):
        if fn is not None and not callable(fn):
            raise DDGInputError(f"{label} should be a callable u -> (..., 3), got {fn!r}")
        if label in "ab" and fn is None:
            raise DDGInputError(f"{label} (a boundary curve) is required")
    da = da if da is not None else _numeric_derivative(a, 1)
    db = db if db is not None else _numeric_derivative(b, 1)
    d2a = d2a if d2a is not None else _numeric_derivative(a, 2)
    d2b = d2b if d2b is not None else _numeric_derivative(b, 2)

    def blend(fa, fb):
        def h(u, v):
            w = np.asarray(v, dtype=np.float64)[..., None]
            return (1.0 - w) * np.asarray(fa(u), dtype=np.float64) + w * np.asarray(
                fb(u), dtype=np.float64
            )

        return h

    def diff(fa, fb):
        def h(u, v):
            return (
                np.asarray(fb(u), dtype=np.float64)
                - np.asarray(fa(u), dtype=np.float64)
                + 0.0 * np.asarray(v)[..., None]
            )

        return h

    return ParametricSurface(
        x=blend(a, b),
        x_u=blend(da, db),
        x_v=diff(a, b),
        x_uu=blend(d2a, d2b),
        x_uv=diff(da, db),
        x_vv=lambda u, v: np.zeros(np.broadcast(u, v).shape + (3,)),
        domain=domain,
        name=name,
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
    >>> cone = ellipse_arc_ruled_surface(1.0, 0.5, 2.0, 1.0)
    >>> K, H = gaussian_and_mean_curvature(cone, 0.7, 0.3)
    >>> abs(float(K)) < 1e-12
    True
    """
    a1, b1, a2, b2 = (
        _number(x, name) for x, name in ((a1, "a1"), (b1, "b1"), (a2, "a2"), (b2, "b2"))
    )

    def ellipse(x0, a, b, k):
        def c(u):
            u = np.asarray(u, dtype=np.float64)
            if k == 0:
                return _stack3(x0 + 0.0 * u, a * np.cos(u), b * np.sin(u))
            if k == 1:
                return _stack3(0.0 * u, -a * np.sin(u), b * np.cos(u))
            return _stack3(0.0 * u, -a * np.cos(u), -b * np.sin(u))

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


def graph_surface(
    h,
    h_x=None,
    h_y=None,
    h_xx=None,
    h_xy=None,
    h_yy=None,
    *,
    symbols=None,
    domain=((-1.0, 1.0), (-1.0, 1.0)),
    name: str = "graph",
) -> ParametricSurface:
    """The graph ``z = h(x, y)`` parametrized by ``x(u, v) = (u, v, h(u, v))``, upward normal.

    Parameters
    ----------
    h : callable (x, y) -> (...), or a sympy expression
        The height function.
    h_x, h_y, h_xx, h_xy, h_yy : callables, optional
        Its partial derivatives; required for a callable h, derived symbolically for a sympy h.
    symbols : (sympy.Symbol, sympy.Symbol), optional
        The variables (x, y) of a sympy h (inferred, sorted by name, if h has exactly two).
    domain : default ((−1, 1), (−1, 1))
    name : str

    Returns
    -------
    ParametricSurface

    Notes
    -----
    :math:`E = 1 + h_x^2`, :math:`F = h_x h_y`, :math:`G = 1 + h_y^2`; with
    :math:`W = \\sqrt{1 + h_x^2 + h_y^2}`, :math:`(L, M, N) = -(h_{xx}, h_{xy}, h_{yy}) / W`
    (negative where the graph curves up towards its upward normal) and
    :math:`K = (h_{xx} h_{yy} - h_{xy}^2) / W^4`.

    Examples
    --------
    >>> saddle = graph_surface(lambda x, y: (x * x - y * y) / 2, lambda x, y: x, lambda x, y: -y,
    ...                        lambda x, y: 1 + 0 * x, lambda x, y: 0 * x, lambda x, y: -1 + 0 * x)
    >>> K, H = gaussian_and_mean_curvature(saddle, 0.0, 0.0)
    >>> float(K), float(H) + 0.0
    (-1.0, 0.0)
    """
    if _is_sympy(h):
        import sympy

        h = sympy.sympify(h)
        if symbols is None:
            free = sorted(h.free_symbols, key=str)
            if len(free) != 2:
                raise DDGInputError(
                    "a sympy h should depend on two symbols (pass symbols=(x, y)), got "
                    f"{[str(s) for s in free]}"
                )
            symbols = free
        x, y = symbols
        return from_sympy([x, y, h], x, y, domain=domain, name=name)
    parts = {"h": h, "h_x": h_x, "h_y": h_y, "h_xx": h_xx, "h_xy": h_xy, "h_yy": h_yy}
    for label, fn in parts.items():
        if not callable(fn):
            raise DDGInputError(
                f"{label} should be a callable (x, y) -> (...) (or pass a sympy expression h), "
                f"got {fn!r}"
            )
    zero = lambda u, v: 0.0 * (u + v)  # noqa: E731
    one = lambda u, v: 1.0 + zero(u, v)  # noqa: E731
    return ParametricSurface(
        x=lambda u, v: _stack3(u + zero(u, v), v + zero(u, v), h(u, v)),
        x_u=lambda u, v: _stack3(one(u, v), zero(u, v), h_x(u, v)),
        x_v=lambda u, v: _stack3(zero(u, v), one(u, v), h_y(u, v)),
        x_uu=lambda u, v: _stack3(zero(u, v), zero(u, v), h_xx(u, v)),
        x_uv=lambda u, v: _stack3(zero(u, v), zero(u, v), h_xy(u, v)),
        x_vv=lambda u, v: _stack3(zero(u, v), zero(u, v), h_yy(u, v)),
        domain=domain,
        name=name,
    )


def from_sympy(
    expr_x, u, v, *, domain=((0.0, 1.0), (0.0, 1.0)), name: str = "sympy surface"
) -> ParametricSurface:
    """Build a surface from a sympy expression, deriving its partials symbolically.

    Parameters
    ----------
    expr_x : sequence of 3 sympy expressions, or a sympy Matrix with 3 entries
        The coordinates of :math:`\\mathbf x(u, v)`; they may depend on ``u`` and ``v`` only
        (substitute numbers for any other parameters first).
    u, v : sympy.Symbol
    domain : default ((0, 1), (0, 1))
    name : str

    Returns
    -------
    ParametricSurface
        Its callables are ``sympy.lambdify``-ed numpy functions; ``surface.expressions`` holds
        the sympy expressions of ``x, x_u, x_v, x_uu, x_uv, x_vv`` (3×1 matrices) for display.

    Notes
    -----
    Needs sympy (part of the course extras). Exact derivatives make this the reference against
    which hand-written or finite-difference partials can be checked.

    Examples
    --------
    >>> import sympy as sp
    >>> s, t = sp.symbols("s t")
    >>> S = from_sympy([sp.cos(s) * sp.sin(t), sp.sin(s) * sp.sin(t), -sp.cos(t)], s, t)
    >>> S.expressions["x_u"].T
    Matrix([[-sin(s)*sin(t), sin(t)*cos(s), 0]])
    >>> np.round(first_fundamental_form(S, 0.3, np.pi / 2), 12) + 0.0
    array([1., 0., 1.])
    """
    try:
        import sympy
    except ImportError:  # pragma: no cover - sympy is part of the course extras
        raise DDGInputError("from_sympy needs the sympy package (pip install sympy)") from None
    for label, s in (("u", u), ("v", v)):
        if not isinstance(s, sympy.Symbol):
            raise DDGInputError(f"{label} should be a sympy Symbol, got {s!r}")
    if u == v:
        raise DDGInputError(f"u and v should be two different symbols, got {u} twice")
    try:
        X = sympy.Matrix(
            [
                sympy.sympify(e)
                for e in (list(expr_x) if not isinstance(expr_x, sympy.MatrixBase) else expr_x)
            ]
        )
    except (sympy.SympifyError, TypeError, ValueError) as err:
        raise DDGInputError(f"expr_x could not be read as three sympy expressions: {err}") from None
    if X.shape != (3, 1):
        raise DDGInputError(f"expr_x should have 3 components (x, y, z), got {len(X)}")
    extra = set().union(*(e.free_symbols for e in X)) - {u, v}
    if extra:
        raise DDGInputError(
            f"expr_x depends on symbols other than {u}, {v}: {sorted(map(str, extra))}; "
            "substitute numbers first"
        )
    exprs = {
        "x": X,
        "x_u": X.diff(u),
        "x_v": X.diff(v),
        "x_uu": X.diff(u, 2),
        "x_uv": X.diff(u).diff(v),
        "x_vv": X.diff(v, 2),
    }

    def numpy_fn(M):
        comps = [sympy.lambdify((u, v), e, modules="numpy") for e in M]

        def fn(uu, vv):
            return _stack3(
                *(np.asarray(c(uu, vv), dtype=np.float64) + 0.0 * (uu + vv) for c in comps)
            )

        return fn

    return ParametricSurface(
        **{k: numpy_fn(M) for k, M in exprs.items()}, domain=domain, name=name, expressions=exprs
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


# --------------------------------------------------------------------------------------------
# differential geometry


def _first_form_from_partials(xu, xv):
    E = np.einsum("...i,...i->...", xu, xu)
    F = np.einsum("...i,...i->...", xu, xv)
    G = np.einsum("...i,...i->...", xv, xv)
    return E, F, G


def _normal(surface, u, v, xu, xv) -> np.ndarray:
    c = np.cross(xu, xv)
    cn = np.linalg.norm(c, axis=-1)
    singular = cn <= 1e-12 * np.linalg.norm(xu, axis=-1) * np.linalg.norm(xv, axis=-1)
    if singular.any():
        idx = tuple(np.argwhere(singular)[0])
        raise DDGInputError(
            f"surface {surface.name!r} is singular (x_u × x_v = 0, no normal) at "
            f"{int(singular.sum())} point(s), first at (u, v) = ({u[idx]:.6g}, {v[idx]:.6g})"
        )
    return c / cn[..., None]


def _forms(surface, u, v):
    xu, xv = _evaluate(surface, "x_u", u, v), _evaluate(surface, "x_v", u, v)
    n = _normal(surface, u, v, xu, xv)
    E, F, G = _first_form_from_partials(xu, xv)
    L = -np.einsum("...i,...i->...", _evaluate(surface, "x_uu", u, v), n)
    M = -np.einsum("...i,...i->...", _evaluate(surface, "x_uv", u, v), n)
    N = -np.einsum("...i,...i->...", _evaluate(surface, "x_vv", u, v), n)
    return (E, F, G), (L, M, N), xu, xv


def unit_normal(surface, u, v) -> np.ndarray:
    """Unit normal ``x_u × x_v / |x_u × x_v|`` of a parametric surface.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Parameters, broadcast together to a shape S.

    Returns
    -------
    (*S, 3) float64

    Notes
    -----
    The orientation is the parametrization's: outward for the sphere, torus, cylinder, catenoid
    and the Mercator / Lambert spheres built here (u around the axis, v upward along the profile),
    upward for graphs. Where :math:`\\mathbf x_u \\times \\mathbf x_v` vanishes (the poles of the
    sphere) there is no normal and :class:`DDGInputError` names the first such point.

    Examples
    --------
    >>> np.round(unit_normal(torus_surface(2.0, 1.0), 0.0, 0.0), 12)
    array([1., 0., 0.])
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    return _normal(surface, u, v, _evaluate(surface, "x_u", u, v), _evaluate(surface, "x_v", u, v))


def first_fundamental_form(surface, u, v) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients ``(E, F, G)`` of the first fundamental form.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Broadcast together to a shape S.

    Returns
    -------
    E, F, G : (*S,) float64
        :math:`E = \\mathbf x_u\\cdot\\mathbf x_u`, :math:`F = \\mathbf x_u\\cdot\\mathbf x_v`,
        :math:`G = \\mathbf x_v\\cdot\\mathbf x_v`.

    Notes
    -----
    :math:`\\mathrm I` is the inner product of tangent vectors in parameter coordinates:
    :math:`ds^2 = E\\,du^2 + 2F\\,du\\,dv + G\\,dv^2` and :math:`dA = \\sqrt{EG - F^2}\\,du\\,dv`.
    It is intrinsic (it determines lengths, angles, areas and K). Defined at singular points too.

    Examples
    --------
    >>> E, F, G = first_fundamental_form(sphere_surface(), 0.0, np.pi / 6)
    >>> float(np.round(E, 12)), float(F), float(G)
    (0.25, 0.0, 1.0)
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    return _first_form_from_partials(
        _evaluate(surface, "x_u", u, v), _evaluate(surface, "x_v", u, v)
    )


def second_fundamental_form(surface, u, v) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients ``(L, M, N)`` of the second fundamental form, relative to :func:`unit_normal`.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Broadcast together to a shape S.

    Returns
    -------
    L, M, N : (*S,) float64
        :math:`L = -\\mathbf x_{uu}\\cdot\\mathbf n`, :math:`M = -\\mathbf x_{uv}\\cdot\\mathbf n`,
        :math:`N = -\\mathbf x_{vv}\\cdot\\mathbf n`.

    Notes
    -----
    Equivalently :math:`L = \\mathbf x_u\\cdot\\mathbf n_u` etc.: :math:`\\mathrm{II}(w, w) =
    \\langle d\\mathbf n(w), w\\rangle`. With this sign a sphere with outward normals has
    :math:`\\mathrm{II} = \\mathrm I / r` (positive curvature, H = 1/r). Flipping the normal
    flips the sign of II, κ1, κ2 and H, but not K. The Inria notes write
    :math:`e = \\mathbf x_{uu}\\cdot\\mathbf n`, the negative of L here.

    Examples
    --------
    >>> L, M, N = second_fundamental_form(sphere_surface(2.0), 0.0, np.pi / 2)
    >>> float(np.round(L, 12)), float(np.round(M, 12)) + 0.0, float(np.round(N, 12))
    (2.0, 0.0, 2.0)
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    return _forms(surface, u, v)[1]


def _as_form(form, name: str) -> np.ndarray:
    """A fundamental form as (..., 2, 2): from a tuple of three coefficient arrays or a matrix."""
    if isinstance(form, (tuple, list)) and len(form) == 3:
        a, b, c = (_real_array(x, f"{name}[{i}]") for i, x in enumerate(form))
        try:
            a, b, c = np.broadcast_arrays(a, b, c)
        except ValueError:
            raise DDGInputError(
                f"the three coefficients of {name} could not be broadcast together"
            ) from None
        return np.stack([np.stack([a, b], -1), np.stack([b, c], -1)], -2)
    m = _real_array(form, name)
    if m.ndim < 2 or m.shape[-2:] != (2, 2):
        raise DDGInputError(
            f"{name} should be a tuple of 3 coefficient arrays or an array (..., 2, 2), "
            f"got shape {m.shape}"
        )
    if not np.allclose(m[..., 0, 1], m[..., 1, 0], rtol=1e-12, atol=0):
        raise DDGInputError(f"{name} should be symmetric")
    return m


def shape_operator(surface, u, v) -> np.ndarray:
    """Matrix of the shape operator ``S = I⁻¹ II`` in the basis ``(x_u, x_v)``.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Broadcast together to a shape S.

    Returns
    -------
    (*S, 2, 2) float64
        Acting on parameter-space columns ``(du, dv)``: the tangent vector ``w = du x_u + dv x_v``
        goes to :math:`d\\mathbf n(w)`, with coordinates ``S @ (du, dv)``.

    Notes
    -----
    :math:`S = \\begin{pmatrix}E & F\\\\ F & G\\end{pmatrix}^{-1}\\begin{pmatrix}L & M\\\\ M &
    N\\end{pmatrix}` (the Weingarten equations). It is self-adjoint for I but not a symmetric
    matrix unless F = 0 and E = G; its eigenvalues are κ1, κ2, :math:`\\det S = K`,
    :math:`\\operatorname{tr} S = 2H`.

    Examples
    --------
    >>> np.round(shape_operator(sphere_surface(2.0), 0.0, 1.0), 12)
    array([[0.5, 0. ],
           [0. , 0.5]])
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    (E, F, G), (L, M, N), _, _ = _forms(surface, u, v)
    det = E * G - F * F
    inv = np.stack([np.stack([G, -F], -1), np.stack([-F, E], -1)], -2) / det[..., None, None]
    II = np.stack([np.stack([L, M], -1), np.stack([M, N], -1)], -2)
    return inv @ II


def principal_curvatures_from_forms(I, II) -> ParametricPrincipalCurvatures:  # noqa: E741
    """Principal curvatures ``κ1 ≤ κ2`` and directions from the two fundamental forms.

    Parameters
    ----------
    I : (E, F, G) tuple of arrays, or (..., 2, 2) array
        First fundamental form (positive definite).
    II : (L, M, N) tuple of arrays, or (..., 2, 2) array
        Second fundamental form.

    Returns
    -------
    ParametricPrincipalCurvatures
        ``k1``, ``k2`` (...,) with ``k1 ≤ k2``; ``d1``, ``d2`` (..., 2) parameter-space directions
        ``(du, dv)`` with :math:`d_i^T \\mathrm I d_j = \\delta_{ij}` (unit and orthogonal on the
        surface; the sign of each is arbitrary).

    Notes
    -----
    The κ are the stationary values of the normal curvature
    :math:`\\kappa_n(d) = d^T\\mathrm{II}\\,d / d^T\\mathrm I\\,d`, i.e. the generalized eigenvalues
    :math:`\\mathrm{II}\\,d = \\kappa\\,\\mathrm I\\,d`. They are computed stably, umbilics
    included, with the Cholesky factor :math:`\\mathrm I = CC^T` and a symmetric eigensolver
    for :math:`C^{-1}\\mathrm{II}\\,C^{-T}`. Euler's theorem follows:
    :math:`\\kappa_n(\\cos\\varphi\\,d_1 + \\sin\\varphi\\,d_2) = \\kappa_1\\cos^2\\varphi +
    \\kappa_2\\sin^2\\varphi`.

    Examples
    --------
    >>> pc = principal_curvatures_from_forms((1.0, 0.0, 4.0), (2.0, 0.0, -4.0))
    >>> float(pc.k1), float(pc.k2)
    (-1.0, 2.0)
    >>> np.abs(pc.d1), np.abs(pc.d2)
    (array([0. , 0.5]), array([1., 0.]))
    """
    Im, IIm = _as_form(I, "I"), _as_form(II, "II")
    try:
        Im, IIm = np.broadcast_arrays(Im, IIm)
    except ValueError:
        raise DDGInputError(
            f"I and II could not be broadcast together: shapes {Im.shape} and {IIm.shape}"
        ) from None
    E, F, G = Im[..., 0, 0], Im[..., 0, 1], Im[..., 1, 1]
    det = E * G - F * F
    bad = ~((E > 0) & (det > 1e-14 * E * G))
    if bad.any():
        raise DDGInputError(
            f"I is not positive definite at {int(bad.sum())} point(s) "
            "(E > 0 and EG − F² > 0 are needed); "
            f"first: E={E[bad].flat[0]:.6g}, F={F[bad].flat[0]:.6g}, G={G[bad].flat[0]:.6g}"
        )
    a = np.sqrt(E)
    b = F / a
    c = np.sqrt(det) / a  # sqrt(G − b²)
    zero = np.zeros_like(a)
    Cinv = np.stack([np.stack([1 / a, zero], -1), np.stack([-b / (a * c), 1 / c], -1)], -2)
    A = Cinv @ IIm @ np.swapaxes(Cinv, -1, -2)
    A = 0.5 * (A + np.swapaxes(A, -1, -2))
    k, Y = np.linalg.eigh(A)
    D = np.swapaxes(Cinv, -1, -2) @ Y  # columns: I-orthonormal directions
    return ParametricPrincipalCurvatures(k[..., 0], k[..., 1], D[..., :, 0], D[..., :, 1])


def surface_principal_curvatures(surface, u, v) -> ParametricPrincipalCurvatures:
    """Principal curvatures ``κ1 ≤ κ2`` of a parametric surface and unit principal directions in R³.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Broadcast together to a shape S.

    Returns
    -------
    ParametricPrincipalCurvatures
        ``k1``, ``k2`` (*S,), and ``d1``, ``d2`` (*S, 3): orthonormal tangent vectors with
        ``d1 × d2 = ±n``.

    Notes
    -----
    See :func:`principal_curvatures_from_forms`; the directions are mapped to R³ by
    :math:`(du, dv) \\mapsto du\\,\\mathbf x_u + dv\\,\\mathbf x_v`. Units 1/length; signs relative
    to :func:`unit_normal` (κ = 1/r on a sphere with outward normals).

    Examples
    --------
    >>> pc = surface_principal_curvatures(cylinder_surface(2.0), 0.0, 0.0)
    >>> round(float(pc.k1), 12) + 0.0, float(pc.k2)
    (0.0, 0.5)
    >>> np.abs(np.round(pc.d1, 12))
    array([0., 0., 1.])
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    form1, form2, xu, xv = _forms(surface, u, v)
    pc = principal_curvatures_from_forms(form1, form2)
    e1 = pc.d1[..., :1] * xu + pc.d1[..., 1:] * xv
    e2 = pc.d2[..., :1] * xu + pc.d2[..., 1:] * xv
    return ParametricPrincipalCurvatures(pc.k1, pc.k2, e1, e2)


def normal_curvature(surface, u, v, direction=None, *, angle=None) -> np.ndarray:
    """Normal curvature of a surface in a tangent direction.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Broadcast together to a shape S.
    direction : (..., 2) array_like, optional
        Tangent direction in parameter coordinates ``(du, dv)`` (the vector
        ``du x_u + dv x_v``; its length does not matter), broadcastable to (*S, 2).
    angle : array_like, optional
        Instead of ``direction``: the angle φ (radians, broadcastable to S) from the first
        principal direction d1 (of κ1) towards d2.

    Returns
    -------
    (*S,) float64

    Notes
    -----
    :math:`\\kappa_n(d) = \\dfrac{d^T\\mathrm{II}\\,d}{d^T\\mathrm I\\,d} = \\dfrac{L\\,du^2 +
    2M\\,du\\,dv + N\\,dv^2}{E\\,du^2 + 2F\\,du\\,dv + G\\,dv^2}`, the curvature of the normal
    section in direction d, signed like :func:`second_fundamental_form`. With ``angle`` the
    direction is :math:`\\cos\\varphi\\,d_1 + \\sin\\varphi\\,d_2` and Euler's theorem says the
    result is :math:`\\kappa_1\\cos^2\\varphi + \\kappa_2\\sin^2\\varphi` (the formula is *not*
    used: this evaluates II / I, so it can be checked). The Inria notes measure φ from
    :math:`\\mathbf x_u` instead; the two agree where :math:`\\mathbf x_u` is the first principal
    direction (on a surface of revolution the parameter lines are lines of curvature, so x_u is
    d1 or d2 there).

    Examples
    --------
    >>> S = cylinder_surface(2.0)
    >>> float(normal_curvature(S, 0.0, 0.0, [1.0, 0.0]))
    0.5
    >>> float(normal_curvature(S, 0.0, 0.0, [0.0, 1.0]))
    0.0
    >>> round(float(normal_curvature(S, 0.0, 0.0, angle=np.pi / 3)), 12)
    0.375
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    if (direction is None) == (angle is None):
        raise DDGInputError(
            "give exactly one of direction (du, dv) and angle (from the first principal direction)"
        )
    form1, form2, _, _ = _forms(surface, u, v)
    if angle is None:
        d = _real_array(direction, "direction")
        if d.ndim == 0 or d.shape[-1] != 2:
            raise DDGInputError(
                f"direction should have shape (..., 2) (du, dv), got shape {d.shape}"
            )
        try:
            d = np.broadcast_to(d, u.shape + (2,))
        except ValueError:
            raise DDGInputError(
                f"direction of shape {d.shape} does not broadcast to the parameters' shape "
                f"{u.shape} + (2,)"
            ) from None
    else:
        phi = _real_array(angle, "angle")
        try:
            phi = np.broadcast_to(phi, u.shape)
        except ValueError:
            raise DDGInputError(
                f"angle of shape {phi.shape} does not broadcast to the parameters' shape {u.shape}"
            ) from None
        pc = principal_curvatures_from_forms(form1, form2)
        d = np.cos(phi)[..., None] * pc.d1 + np.sin(phi)[..., None] * pc.d2
    (E, F, G), (L, M, N) = form1, form2
    du, dv = d[..., 0], d[..., 1]
    den = E * du * du + 2 * F * du * dv + G * dv * dv
    if (den <= 0).any():
        raise DDGInputError(
            "direction has a zero vector (du, dv) = (0, 0); a tangent direction needs a length"
        )
    return (L * du * du + 2 * M * du * dv + N * dv * dv) / den


def gaussian_and_mean_curvature(surface, u, v) -> tuple[np.ndarray, np.ndarray]:
    """Gaussian curvature K and mean curvature H of a parametric surface.

    Parameters
    ----------
    surface : ParametricSurface
    u, v : array_like
        Broadcast together to a shape S.

    Returns
    -------
    K, H : (*S,) float64
        Pointwise; K in 1/length², H in 1/length.

    Notes
    -----
    :math:`K = \\dfrac{LN - M^2}{EG - F^2} = \\kappa_1\\kappa_2` and
    :math:`H = \\dfrac{EN - 2FM + GL}{2(EG - F^2)} = \\dfrac{\\kappa_1 + \\kappa_2}{2}`. H is signed
    relative to :func:`unit_normal`: H = 1/r > 0 on a sphere of radius r with outward normals,
    H = 1/(2r) on a cylinder, H = 0 on minimal surfaces (helicoid, catenoid). K does not depend
    on the normal (Theorema Egregium: it depends on I alone).

    Examples
    --------
    >>> K, H = gaussian_and_mean_curvature(torus_surface(10.0, 1.0), 0.0, np.array([0.0, np.pi]))
    >>> np.round(K, 6), np.round(H, 6)
    (array([ 0.090909, -0.111111]), array([0.545455, 0.444444]))
    """
    surface = _as_surface(surface)
    u, v = _as_uv(u, v)
    (E, F, G), (L, M, N), _, _ = _forms(surface, u, v)
    det = E * G - F * F
    return (L * N - M * M) / det, (E * N - 2 * F * M + G * L) / (2 * det)


def _quadrature(domain, n):
    (u0, u1), (v0, v1) = domain
    nu, nv = n
    xu, wu = np.polynomial.legendre.leggauss(nu)
    xv, wv = np.polynomial.legendre.leggauss(nv)
    uq = 0.5 * (u1 - u0) * xu + 0.5 * (u1 + u0)
    vq = 0.5 * (v1 - v0) * xv + 0.5 * (v1 + v0)
    W = np.outer(wu, wv) * 0.25 * (u1 - u0) * (v1 - v0)
    U, V = np.meshgrid(uq, vq, indexing="ij")
    return U, V, W


def integrate_over_surface(surface, f, domain=None, n=64) -> float:
    """Integral ``∫ f dA`` of a function of the parameters over a rectangle of the domain.

    Parameters
    ----------
    surface : ParametricSurface
    f : callable (u, v) -> array of u's shape, or None
        The integrand (e.g. ``lambda u, v: gaussian_and_mean_curvature(S, u, v)[0]``); None
        integrates 1 (the area).
    domain : ((u_min, u_max), (v_min, v_max)), optional
        Default ``surface.domain``.
    n : int or (int, int), default 64
        Gauss-Legendre nodes per parameter direction.

    Returns
    -------
    float

    Notes
    -----
    Tensor-product Gauss-Legendre quadrature of
    :math:`\\int\\!\\!\\int f\\,\\sqrt{EG - F^2}\\,du\\,dv`;
    exact for polynomial integrands of degree 2n − 1 in each variable and exponentially
    accurate for analytic ones (the torus area to 1e-15 relative with n = 64). Nodes are
    interior, so integrable singularities on the domain's edges (the sphere's poles) are never
    evaluated.

    Examples
    --------
    >>> S = sphere_surface(1.0)
    >>> K = lambda u, v: gaussian_and_mean_curvature(S, u, v)[0]
    >>> round(integrate_over_surface(S, K) / np.pi, 10)
    4.0
    """
    surface = _as_surface(surface)
    domain = surface.domain if domain is None else _as_domain(domain)
    U, V, W = _quadrature(domain, _as_n(n))
    E, F, G = _first_form_from_partials(
        _evaluate(surface, "x_u", U, V), _evaluate(surface, "x_v", U, V)
    )
    dA = np.sqrt(np.maximum(E * G - F * F, 0.0))
    if f is None:
        values = 1.0
    else:
        if not callable(f):
            raise DDGInputError(f"f should be a callable (u, v) -> values, or None, got {f!r}")
        with np.errstate(all="ignore"):
            values = f(U, V)
        values = _real_array(values, "f(u, v)")
        try:
            values = np.broadcast_to(values, U.shape)
        except ValueError:
            raise DDGInputError(
                f"f(u, v) returned shape {values.shape}; expected the shape of u, {U.shape}"
            ) from None
    return float(np.sum(W * dA * values))


def surface_area(surface, domain=None, n=64) -> float:
    """Area ``∫∫ sqrt(EG − F²) du dv`` of a parametric surface over a parameter rectangle.

    Parameters
    ----------
    surface : ParametricSurface
    domain : ((u_min, u_max), (v_min, v_max)), optional
        Default ``surface.domain``.
    n : int or (int, int), default 64
        Gauss-Legendre nodes per parameter direction.

    Returns
    -------
    float

    Notes
    -----
    See :func:`integrate_over_surface`. Sphere :math:`4\\pi r^2`, torus :math:`4\\pi^2 R r`,
    cylinder :math:`2\\pi r h`; for a surface of revolution :math:`2\\pi\\int\\rho\\,ds` (Pappus).

    Examples
    --------
    >>> round(surface_area(sphere_surface(1.0)) / np.pi, 10)
    4.0
    """
    return integrate_over_surface(surface, None, domain=domain, n=n)


def _eval_param_curve(fn, t: np.ndarray, name: str) -> np.ndarray:
    def call(tt):
        with np.errstate(all="ignore"):
            try:
                return np.asarray(fn(tt), dtype=np.float64)
            except (ValueError, TypeError) as err:
                raise DDGInputError(f"{name}(t) failed or did not return numbers ({err})") from None

    r = call(t)
    if r.shape == (2, t.size) and r.shape != (t.size, 2):
        r = r.T
    elif r.shape == (2, 2):
        if call(t[:1]).shape == (2, 1):
            r = r.T
    if r.shape != (t.size, 2):
        try:
            r = np.broadcast_to(r, (t.size, 2))
        except ValueError:
            raise DDGInputError(
                f"{name}(t) should return (len(t), 2) values (u, v), got shape {r.shape}"
            ) from None
    if not np.isfinite(r).all():
        raise DDGInputError(f"{name}(t) returned NaN or inf")
    return r


def curve_length_on_surface(surface, uv, duv=None, t_range=None, n=64) -> float:
    """Length of the surface curve ``x(u(t), v(t))`` measured with the first fundamental form.

    Parameters
    ----------
    surface : ParametricSurface
    uv : callable t -> (k, 2), or (k, 2) array_like
        The curve in the parameter domain: a vectorized callable returning ``(u(t), v(t))`` for
        t of shape (k,), or a polyline of parameter points.
    duv : callable t -> (k, 2), optional
        Derivative ``(u'(t), v'(t))`` of a callable ``uv``; if missing it is computed by
        five-point central differences. Not used with a polyline.
    t_range : (float, float), default (0, 1)
        Parameter interval of a callable ``uv``.
    n : int, default 64
        Gauss-Legendre nodes (callable ``uv``).

    Returns
    -------
    float

    Notes
    -----
    :math:`\\int_a^b \\sqrt{E u'^2 + 2F u'v' + G v'^2}\\,dt` by Gauss-Legendre quadrature. For a
    polyline in the domain the midpoint rule
    :math:`\\sum_j \\sqrt{\\Delta_j^T\\,\\mathrm I(m_j)\\,\\Delta_j}` (second order in the spacing).

    Examples
    --------
    >>> S = sphere_surface(1.0)
    >>> equator = lambda t: np.stack([t, np.full_like(t, np.pi / 2)], axis=-1)
    >>> d_equator = lambda t: np.stack([np.ones_like(t), np.zeros_like(t)], axis=-1)
    >>> round(curve_length_on_surface(S, equator, d_equator, t_range=(0, 2 * np.pi)) / np.pi, 12)
    2.0
    """
    surface = _as_surface(surface)
    if not callable(uv):
        if duv is not None or t_range is not None:
            raise DDGInputError(
                "duv and t_range are only used with a callable uv, not with a polyline"
            )
        P = _real_array(uv, "uv")
        if P.ndim != 2 or P.shape[1] != 2 or P.shape[0] < 2:
            raise DDGInputError(
                f"a polyline uv should have shape (k, 2) with k >= 2, got shape {P.shape}"
            )
        mid, delta = 0.5 * (P[1:] + P[:-1]), np.diff(P, axis=0)
        xu, xv = (
            _evaluate(surface, "x_u", mid[:, 0], mid[:, 1]),
            _evaluate(surface, "x_v", mid[:, 0], mid[:, 1]),
        )
        E, F, G = _first_form_from_partials(xu, xv)
        du, dv = delta[:, 0], delta[:, 1]
        return float(np.sum(np.sqrt(np.maximum(E * du * du + 2 * F * du * dv + G * dv * dv, 0.0))))
    if duv is not None and not callable(duv):
        raise DDGInputError(f"duv should be a callable t -> (k, 2), got {duv!r}")
    if t_range is None:
        a, b = 0.0, 1.0
    else:
        tr = _real_array(t_range, "t_range")
        if tr.shape != (2,):
            raise DDGInputError(f"t_range should be (t_min, t_max), got shape {tr.shape}")
        a, b = float(tr[0]), float(tr[1])
    if not a < b:
        raise DDGInputError(f"t_range should have t_min < t_max, got ({a}, {b})")
    nn = _as_n(n)[0]
    x, w = np.polynomial.legendre.leggauss(nn)
    t = 0.5 * (b - a) * x + 0.5 * (b + a)
    P = _eval_param_curve(uv, t, "uv")
    if duv is None:
        D = _numeric_derivative(lambda s: _eval_param_curve(uv, np.atleast_1d(s), "uv"), 1)(t)
    else:
        D = _eval_param_curve(duv, t, "duv")
    E, F, G = _first_form_from_partials(
        _evaluate(surface, "x_u", P[:, 0], P[:, 1]), _evaluate(surface, "x_v", P[:, 0], P[:, 1])
    )
    du, dv = D[:, 0], D[:, 1]
    speed = np.sqrt(np.maximum(E * du * du + 2 * F * du * dv + G * dv * dv, 0.0))
    return float(0.5 * (b - a) * np.sum(w * speed))
