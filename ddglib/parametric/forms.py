"""The fundamental forms of a parametric surface and the curvatures they give.

Conventions
-----------
Normal
    ``unit_normal = x_u × x_v / |x_u × x_v|``: outward on the example surfaces of revolution
    (u around the z-axis, v upward along the profile), upward on a graph ``z = h(x, y)``.
Second fundamental form
    ``L = −x_uu · n``, ``M = −x_uv · n``, ``N = −x_vv · n`` (equivalently
    :math:`\\mathrm{II}(w, w) = \\langle d\\mathbf n(w), w \\rangle`, the sign of the USC notes),
    so a surface that bends *away* from its normal has positive normal curvature: on a sphere of
    radius r with outward normals every normal curvature is ``1/r`` and ``H = 1/r``, matching
    ``Δx = −2Hn`` and the mesh functions of ddglib. (The Inria notes write ``e = x_uu · n``, the
    opposite sign.) Principal curvatures are sorted ``κ1 ≤ κ2``; ``H = (κ1 + κ2)/2``,
    ``K = κ1 κ2``.

Every function evaluates on arrays ``u``, ``v`` of any broadcastable shapes and returns arrays
of the broadcast shape S (with a trailing axis of 3 for vectors and (2, 2) for matrices).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from ..validation import (
    DDGInputError,
    as_real_array,
    as_uv,
    broadcast_to_shape,
    broadcast_together,
)
from .surfaces import as_surface

__all__ = [
    "ParametricPrincipalCurvatures",
    "unit_normal",
    "first_fundamental_form",
    "second_fundamental_form",
    "shape_operator",
    "normal_curvature",
    "principal_curvatures_from_forms",
    "surface_principal_curvatures",
    "gaussian_and_mean_curvature",
]

ParametricPrincipalCurvatures = namedtuple(
    "ParametricPrincipalCurvatures", ["k1", "k2", "d1", "d2"]
)
ParametricPrincipalCurvatures.__doc__ = """Principal curvatures ``k1 ≤ k2`` and their directions.

From :func:`principal_curvatures_from_forms` the directions ``d1``, ``d2`` are parameter-space
vectors ``(du, dv)`` of shape (..., 2), unit and orthogonal in the first fundamental form; from
:func:`surface_principal_curvatures` they are the unit tangent vectors ``du x_u + dv x_v`` in R³,
shape (..., 3).
"""


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products of vectors along the last axis."""
    return np.einsum("...i,...i->...", a, b)


def _matrix(a, b, c) -> np.ndarray:
    """The symmetric 2 × 2 matrices [[a, b], [b, c]], (..., 2, 2)."""
    return np.stack([np.stack([a, b], -1), np.stack([b, c], -1)], -2)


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
    >>> from ddglib.parametric import torus_surface
    >>> np.round(unit_normal(torus_surface(2.0, 1.0), 0.0, 0.0), 12)
    array([1., 0., 0.])
    """
    surface = as_surface(surface)
    xu, xv = surface.evaluate("x_u", u, v), surface.evaluate("x_v", u, v)
    c = np.cross(xu, xv)
    length = np.linalg.norm(c, axis=-1)
    singular = length <= 1e-12 * np.linalg.norm(xu, axis=-1) * np.linalg.norm(xv, axis=-1)
    if singular.any():
        uu, vv = as_uv(u, v)
        idx = tuple(np.argwhere(singular)[0])
        raise DDGInputError(
            f"surface {surface.name!r} is singular (x_u × x_v = 0, no normal) at "
            f"{int(singular.sum())} point(s), first at (u, v) = ({uu[idx]:.6g}, {vv[idx]:.6g})"
        )
    return c / length[..., None]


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
    >>> from ddglib.parametric import sphere_surface
    >>> E, F, G = first_fundamental_form(sphere_surface(), 0.0, np.pi / 6)
    >>> float(np.round(E, 12)), float(F), float(G)
    (0.25, 0.0, 1.0)
    """
    surface = as_surface(surface)
    xu, xv = surface.evaluate("x_u", u, v), surface.evaluate("x_v", u, v)
    return _dot(xu, xu), _dot(xu, xv), _dot(xv, xv)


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
    >>> from ddglib.parametric import sphere_surface
    >>> L, M, N = second_fundamental_form(sphere_surface(2.0), 0.0, np.pi / 2)
    >>> float(np.round(L, 12)), float(np.round(M, 12)) + 0.0, float(np.round(N, 12))
    (2.0, 0.0, 2.0)
    """
    n = unit_normal(surface, u, v)
    return tuple(-_dot(surface.evaluate(part, u, v), n) for part in ("x_uu", "x_uv", "x_vv"))


def _as_form(form, name: str) -> np.ndarray:
    """A fundamental form as (..., 2, 2): from a tuple of three coefficient arrays or a matrix."""
    if isinstance(form, (tuple, list)) and len(form) == 3:
        a, b, c = broadcast_together(
            {f"{name}[{i}]": as_real_array(x, f"{name}[{i}]") for i, x in enumerate(form)}
        )
        return np.stack([np.stack([a, b], -1), np.stack([b, c], -1)], -2)
    m = as_real_array(form, name)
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
    >>> from ddglib.parametric import sphere_surface
    >>> np.round(shape_operator(sphere_surface(2.0), 0.0, 1.0), 12) + 0.0
    array([[0.5, 0. ],
           [0. , 0.5]])
    """
    I = _matrix(*first_fundamental_form(surface, u, v))  # noqa: E741
    II = _matrix(*second_fundamental_form(surface, u, v))
    return np.linalg.solve(I, II)  # I⁻¹ II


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
    Im, IIm = broadcast_together({"I": _as_form(I, "I"), "II": _as_form(II, "II")})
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
    >>> from ddglib.parametric import cylinder_surface
    >>> pc = surface_principal_curvatures(cylinder_surface(2.0), 0.0, 0.0)
    >>> round(float(pc.k1), 12) + 0.0, float(pc.k2)
    (0.0, 0.5)
    >>> np.abs(np.round(pc.d1, 12))
    array([0., 0., 1.])
    """
    I = first_fundamental_form(surface, u, v)  # noqa: E741
    pc = principal_curvatures_from_forms(I, second_fundamental_form(surface, u, v))
    xu, xv = surface.evaluate("x_u", u, v), surface.evaluate("x_v", u, v)
    e1 = pc.d1[..., :1] * xu + pc.d1[..., 1:] * xv  # (du, dv) -> du x_u + dv x_v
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
    >>> from ddglib.parametric import cylinder_surface
    >>> S = cylinder_surface(2.0)
    >>> float(normal_curvature(S, 0.0, 0.0, [1.0, 0.0]))
    0.5
    >>> float(normal_curvature(S, 0.0, 0.0, [0.0, 1.0]))
    0.0
    >>> round(float(normal_curvature(S, 0.0, 0.0, angle=np.pi / 3)), 12)
    0.375
    """
    surface = as_surface(surface)
    u, v = as_uv(u, v)
    if (direction is None) == (angle is None):
        raise DDGInputError(
            "give exactly one of direction (du, dv) and angle (from the first principal direction)"
        )
    form1 = first_fundamental_form(surface, u, v)
    form2 = second_fundamental_form(surface, u, v)
    if angle is None:
        d = as_real_array(direction, "direction")
        if d.ndim == 0 or d.shape[-1] != 2:
            raise DDGInputError(
                f"direction should have shape (..., 2) (du, dv), got shape {d.shape}"
            )
        d = broadcast_to_shape(
            d, u.shape + (2,), "direction", "the parameters' shape with a last axis of 2"
        )
    else:
        phi = broadcast_to_shape(
            as_real_array(angle, "angle"), u.shape, "angle", "the parameters' shape"
        )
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
    >>> from ddglib.parametric import torus_surface
    >>> K, H = gaussian_and_mean_curvature(torus_surface(10.0, 1.0), 0.0, np.array([0.0, np.pi]))
    >>> np.round(K, 6), np.round(H, 6)
    (array([ 0.090909, -0.111111]), array([0.545455, 0.444444]))
    """
    E, F, G = first_fundamental_form(surface, u, v)
    L, M, N = second_fundamental_form(surface, u, v)
    det = E * G - F * F
    return (L * N - M * M) / det, (E * N - 2 * F * M + G * L) / (2 * det)
