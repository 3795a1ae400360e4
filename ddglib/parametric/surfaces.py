"""Parametric surfaces: the :class:`ParametricSurface` object and the ways to build one.

A surface holds a map :math:`\\mathbf x(u, v)` into R³ and its first and second partial
derivatives, each a vectorized callable ``(u, v) -> (..., 3)``. Build one from a profile curve
(:func:`surface_of_revolution`), two curves (:func:`ruled_surface`), a height function
(:func:`graph_surface`) or sympy expressions (:func:`from_sympy`); :func:`parametric_mesh`
samples one on a grid for drawing. The example surfaces are in
:mod:`ddglib.parametric.examples`, the forms and curvatures in :mod:`ddglib.parametric.forms`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..validation import (
    DDGInputError,
    as_domain,
    as_int_pair,
    as_uv,
    as_vertices,
)

__all__ = [
    "ParametricSurface",
    "surface_of_revolution",
    "ruled_surface",
    "graph_surface",
    "from_sympy",
    "parametric_mesh",
]

PARTS = ("x", "x_u", "x_v", "x_uu", "x_uv", "x_vv")
TWO_PI = 2.0 * np.pi


def as_surface(surface) -> ParametricSurface:
    """Return ``surface`` if it is a :class:`ParametricSurface`; otherwise say what it is."""
    if not isinstance(surface, ParametricSurface):
        raise DDGInputError(
            "surface should be a ParametricSurface (e.g. sphere_surface(1.0)), "
            f"got {type(surface).__name__}"
        )
    return surface


def is_sympy(obj) -> bool:
    """Whether ``obj`` is a sympy object (without importing sympy)."""
    return type(obj).__module__.split(".")[0] == "sympy"


def stack3(a, b, c) -> np.ndarray:
    """Three coordinate arrays (broadcast together) as one array of points (..., 3)."""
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
    >>> from ddglib.parametric import sphere_surface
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
        for part in PARTS:
            if not callable(getattr(self, part)):
                raise DDGInputError(
                    f"{part} should be a callable (u, v) -> (..., 3), got {getattr(self, part)!r}"
                )
        if not isinstance(self.name, str):
            raise DDGInputError(f"name should be a string, got {self.name!r}")
        object.__setattr__(self, "domain", as_domain(self.domain))

    def __call__(self, u, v) -> np.ndarray:
        """Points ``x(u, v)``, shape (..., 3)."""
        u, v = as_uv(u, v)
        return _evaluate(self, "x", u, v)

    def partials(self, u, v) -> dict[str, np.ndarray]:
        """All six of ``x, x_u, x_v, x_uu, x_uv, x_vv`` at ``(u, v)``, each (..., 3)."""
        u, v = as_uv(u, v)
        return {part: _evaluate(self, part, u, v) for part in PARTS}

    def evaluate(self, part: str, u, v) -> np.ndarray:
        """One of ``x, x_u, x_v, x_uu, x_uv, x_vv`` at ``(u, v)``, shape (..., 3), finite."""
        u, v = as_uv(u, v)
        return _evaluate(self, part, u, v)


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


def central_difference(fn: Callable, order: int) -> Callable:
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
    >>> from ddglib.parametric import gaussian_and_mean_curvature
    >>> cone = surface_of_revolution(lambda t: t, lambda t: t, lambda t: 1 + 0 * t,
    ...                              lambda t: 1 + 0 * t, domain=((0, 2 * np.pi), (1, 2)))
    >>> K, H = gaussian_and_mean_curvature(cone, 0.3, 1.5)
    >>> round(float(K), 8), round(float(H), 8)
    (0.0, 0.23570226)
    """
    if is_sympy(f) or is_sympy(g):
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
        df = df if df is not None else central_difference(f, 1)
        dg = dg if dg is not None else central_difference(g, 1)
        d2f = d2f if d2f is not None else central_difference(f, 2)
        d2g = d2g if d2g is not None else central_difference(g, 2)

    return ParametricSurface(
        x=lambda u, v: stack3(f(v) * np.cos(u), f(v) * np.sin(u), g(v)),
        x_u=lambda u, v: stack3(-f(v) * np.sin(u), f(v) * np.cos(u), 0.0 * u),
        x_v=lambda u, v: stack3(df(v) * np.cos(u), df(v) * np.sin(u), dg(v) + 0.0 * u),
        x_uu=lambda u, v: stack3(-f(v) * np.cos(u), -f(v) * np.sin(u), 0.0 * u),
        x_uv=lambda u, v: stack3(-df(v) * np.sin(u), df(v) * np.cos(u), 0.0 * u),
        x_vv=lambda u, v: stack3(d2f(v) * np.cos(u), d2f(v) * np.sin(u), d2g(v) + 0.0 * u),
        domain=domain,
        name=name,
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
    >>> from ddglib.parametric import surface_area
    >>> S = ruled_surface(a, b, domain=((0, 2 * np.pi), (0, 1)))  # a cylinder
    >>> round(surface_area(S) / np.pi, 8)
    2.0
    """
    for label, fn in (("a", a), ("b", b), ("da", da), ("db", db), ("d2a", d2a), ("d2b", d2b)):
        if fn is not None and not callable(fn):
            raise DDGInputError(f"{label} should be a callable u -> (..., 3), got {fn!r}")
        if label in "ab" and fn is None:
            raise DDGInputError(f"{label} (a boundary curve) is required")
    da = da if da is not None else central_difference(a, 1)
    db = db if db is not None else central_difference(b, 1)
    d2a = d2a if d2a is not None else central_difference(a, 2)
    d2b = d2b if d2b is not None else central_difference(b, 2)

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
    >>> from ddglib.parametric import gaussian_and_mean_curvature
    >>> saddle = graph_surface(lambda x, y: (x * x - y * y) / 2, lambda x, y: x, lambda x, y: -y,
    ...                        lambda x, y: 1 + 0 * x, lambda x, y: 0 * x, lambda x, y: -1 + 0 * x)
    >>> K, H = gaussian_and_mean_curvature(saddle, 0.0, 0.0)
    >>> float(K), float(H) + 0.0
    (-1.0, 0.0)
    """
    if is_sympy(h):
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
        x=lambda u, v: stack3(u + zero(u, v), v + zero(u, v), h(u, v)),
        x_u=lambda u, v: stack3(one(u, v), zero(u, v), h_x(u, v)),
        x_v=lambda u, v: stack3(zero(u, v), one(u, v), h_y(u, v)),
        x_uu=lambda u, v: stack3(zero(u, v), zero(u, v), h_xx(u, v)),
        x_uv=lambda u, v: stack3(zero(u, v), zero(u, v), h_xy(u, v)),
        x_vv=lambda u, v: stack3(zero(u, v), zero(u, v), h_yy(u, v)),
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
    >>> from ddglib.parametric import first_fundamental_form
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
            return stack3(
                *(np.asarray(c(uu, vv), dtype=np.float64) + 0.0 * (uu + vv) for c in comps)
            )

        return fn

    return ParametricSurface(
        **{k: numpy_fn(M) for k, M in exprs.items()}, domain=domain, name=name, expressions=exprs
    )


# --------------------------------------------------------------------------------------------
# sampling for drawing


def parametric_mesh(surface, n=(64, 32), domain=None):
    """Sample a parametric surface on a grid and triangulate it, for drawing.

    Parameters
    ----------
    surface : callable (u, v) -> (..., 3)
        E.g. a :class:`ddglib.parametric.ParametricSurface`; it is called once on the whole grid.
    n : int or (int, int)
        Grid cells along u and along v (the grid has ``(n_u + 1) (n_v + 1)`` vertices).
    domain : ((u_min, u_max), (v_min, v_max)), optional
        Default ``surface.domain``. Shrink it a little to stay off singular points (the poles of
        the sphere) when the surface is to be coloured by a curvature.

    Returns
    -------
    V : ((n_u + 1)(n_v + 1), 3) float64
        Grid points, vertex ``i (n_v + 1) + j`` at ``(u_i, v_j)``.
    F : (2 n_u n_v, 3) int64
        Two triangles per grid cell, listed so their normals point along ``x_u × x_v``.
    U, W : ((n_u + 1)(n_v + 1),) float64
        The parameters ``u`` and ``v`` of each vertex, to evaluate quantities at.

    Notes
    -----
    A drawing mesh: a closed surface keeps its seam (the first and last grid lines are distinct
    vertices at the same points), so do not compute topology on it; :mod:`ddglib.shapes` makes
    watertight meshes.

    Examples
    --------
    >>> plane = lambda u, v: np.stack([u, v, 0 * u], axis=-1)
    >>> V, F, U, W = parametric_mesh(plane, n=(2, 1), domain=((0, 2), (0, 1)))
    >>> V.shape, F.shape
    ((6, 3), (4, 3))
    >>> F[0].tolist()
    [0, 2, 3]
    """
    nu, nv = as_int_pair(n)
    if domain is None:
        domain = getattr(surface, "domain", None)
        if domain is None:
            raise DDGInputError("domain is needed: the surface has no .domain attribute")
    if not callable(surface):
        raise DDGInputError(f"surface should be callable (u, v) -> (..., 3), got {surface!r}")
    (u0, u1), (v0, v1) = as_domain(domain)
    u, v = np.linspace(u0, u1, nu + 1), np.linspace(v0, v1, nv + 1)
    U, W = (a.ravel() for a in np.meshgrid(u, v, indexing="ij"))
    V = as_vertices(np.asarray(surface(U, W), dtype=np.float64).reshape(-1, 3), "surface(u, v)")
    idx = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, e = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, e])]).astype(np.int64)
    return V, F, U, W
