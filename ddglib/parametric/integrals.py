"""Lengths, areas and integrals on a parametric surface, measured with its first fundamental
form by Gauss-Legendre quadrature."""

from __future__ import annotations

import numpy as np

from ..validation import DDGInputError, as_domain, as_int_pair, as_real_array
from .forms import first_fundamental_form
from .surfaces import as_surface, central_difference

__all__ = ["integrate_over_surface", "surface_area", "curve_length_on_surface"]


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
    >>> from ddglib.parametric import sphere_surface, gaussian_and_mean_curvature
    >>> S = sphere_surface(1.0)
    >>> K = lambda u, v: gaussian_and_mean_curvature(S, u, v)[0]
    >>> round(integrate_over_surface(S, K) / np.pi, 10)
    4.0
    """
    surface = as_surface(surface)
    domain = surface.domain if domain is None else as_domain(domain)
    U, V, W = _quadrature(domain, as_int_pair(n))
    E, F, G = first_fundamental_form(surface, U, V)
    dA = np.sqrt(np.maximum(E * G - F * F, 0.0))
    if f is None:
        values = 1.0
    else:
        if not callable(f):
            raise DDGInputError(f"f should be a callable (u, v) -> values, or None, got {f!r}")
        with np.errstate(all="ignore"):
            values = f(U, V)
        values = as_real_array(values, "f(u, v)")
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
    >>> from ddglib.parametric import sphere_surface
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
    >>> from ddglib.parametric import sphere_surface
    >>> S = sphere_surface(1.0)
    >>> equator = lambda t: np.stack([t, np.full_like(t, np.pi / 2)], axis=-1)
    >>> d_equator = lambda t: np.stack([np.ones_like(t), np.zeros_like(t)], axis=-1)
    >>> round(curve_length_on_surface(S, equator, d_equator, t_range=(0, 2 * np.pi)) / np.pi, 12)
    2.0
    """
    surface = as_surface(surface)
    if not callable(uv):
        if duv is not None or t_range is not None:
            raise DDGInputError(
                "duv and t_range are only used with a callable uv, not with a polyline"
            )
        P = as_real_array(uv, "uv")
        if P.ndim != 2 or P.shape[1] != 2 or P.shape[0] < 2:
            raise DDGInputError(
                f"a polyline uv should have shape (k, 2) with k >= 2, got shape {P.shape}"
            )
        mid, delta = 0.5 * (P[1:] + P[:-1]), np.diff(P, axis=0)
        E, F, G = first_fundamental_form(surface, mid[:, 0], mid[:, 1])
        du, dv = delta[:, 0], delta[:, 1]
        return float(np.sum(np.sqrt(np.maximum(E * du * du + 2 * F * du * dv + G * dv * dv, 0.0))))
    if duv is not None and not callable(duv):
        raise DDGInputError(f"duv should be a callable t -> (k, 2), got {duv!r}")
    if t_range is None:
        a, b = 0.0, 1.0
    else:
        tr = as_real_array(t_range, "t_range")
        if tr.shape != (2,):
            raise DDGInputError(f"t_range should be (t_min, t_max), got shape {tr.shape}")
        a, b = float(tr[0]), float(tr[1])
    if not a < b:
        raise DDGInputError(f"t_range should have t_min < t_max, got ({a}, {b})")
    nn = as_int_pair(n)[0]
    x, w = np.polynomial.legendre.leggauss(nn)
    t = 0.5 * (b - a) * x + 0.5 * (b + a)
    P = _eval_param_curve(uv, t, "uv")
    if duv is None:
        D = central_difference(lambda s: _eval_param_curve(uv, np.atleast_1d(s), "uv"), 1)(t)
    else:
        D = _eval_param_curve(duv, t, "duv")
    E, F, G = first_fundamental_form(surface, P[:, 0], P[:, 1])
    du, dv = D[:, 0], D[:, 1]
    speed = np.sqrt(np.maximum(E * du * du + 2 * F * du * dv + G * dv * dv, 0.0))
    return float(0.5 * (b - a) * np.sum(w * speed))
