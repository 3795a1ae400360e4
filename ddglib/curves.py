"""Curves: arc length, the Frenet frame, and the discrete curvatures of polygons.

A smooth curve is given either *analytically*, as a tuple of vectorized callables
``(gamma, gamma_t, gamma_tt, gamma_ttt)`` of the parameter ``t``, or *sampled*, as a polyline
``P`` of shape (n, 2) or (n, 3) whose rows are consecutive vertices. Polylines are read as
closed polygons (an edge from the last vertex back to the first) wherever the argument
``closed`` says so; list each vertex once (do not repeat the first vertex at the end).

The discrete curvatures follow Crane and Wardetzky's "game" of discrete differential geometry:
four smooth characterizations of the curvature of a plane curve give four inequivalent discrete
curvatures at a vertex with turning angle ``θ``:

=====================  =========================  ============  ==========================
``kind``               value at vertex i          quantity      what it comes from
=====================  =========================  ============  ==========================
``"turning_angle"``    κ^A = θ                    integrated    the tangent's turning
``"two_sin"``          κ^B = 2 sin(θ/2)           integrated    the gradient of length
``"two_tan"``          κ^C = 2 tan(θ/2)           integrated    Steiner offset, extended edges
``"circumcircle"``     κ^D = 2 sin θ / w          pointwise     circle through 3 vertices
=====================  =========================  ============  ==========================

with ``w = |γ_{i+1} − γ_{i−1}|``. The three integrated ones are angles (units 1) and do not
change when the polygon is scaled; divide them by :func:`dual_lengths` for a pointwise value.
κ^D is 1 / radius (units 1/length) and scales like the smooth curvature.

Sign conventions: for planar polygons ``θ`` is signed, positive where the polygon turns
counter-clockwise (left); for polygons in space ``θ ∈ [0, π)`` is the unsigned angle between
consecutive edges. The normal ``N`` of a planar curve is its tangent turned a quarter turn
counter-clockwise, so ``κ = <N, γ''>`` is positive on a counter-clockwise circle.

References
----------
K. Crane and M. Wardetzky, "A glimpse into discrete differential geometry", Notices of the
AMS 64(10), 2017.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .validation import (
    DDGInputError,
    as_bool,
    as_number,
    as_points,
    as_positive_int,
    as_real_array,
    check_choice,
)

__all__ = [
    "CURVATURE_KINDS",
    "FrenetFrame",
    "arc_length",
    "dual_lengths",
    "resample_by_arc_length",
    "signed_area",
    "fit_circle",
    "helix",
    "polynomial_curve",
    "frenet_frame",
    "osculating_circle",
    "signed_curvature",
    "turning_angles",
    "discrete_curvature",
    "turning_number",
    "curve_shortening_flow",
]

#: The four discrete curvatures of :func:`discrete_curvature`, in the order of the source text.
CURVATURE_KINDS = ("turning_angle", "two_sin", "two_tan", "circumcircle")

FrenetFrame = namedtuple("FrenetFrame", ["T", "N", "B", "kappa", "tau"])
FrenetFrame.__doc__ = """Frenet frame of a curve at k points.

Fields: ``T``, ``N``, ``B`` (k, 3) unit tangent, principal normal and binormal (a right-handed
orthonormal frame, ``B = T × N``); ``kappa`` (k,) curvature ``≥ 0`` (units 1/length); ``tau``
(k,) torsion (units 1/length; zero for planar curves).
"""


# --------------------------------------------------------------------------------------------
# polylines


def _polyline(P, closed: bool, min_points: int) -> np.ndarray:
    as_bool(closed, "closed")
    return as_points(P, "P", dims=(2, 3), min_points=min_points)


def _edge_vectors(P: np.ndarray, closed: bool) -> np.ndarray:
    """Edge vectors: (n, d) for a closed polygon (the last one closes it), (n − 1, d) if open."""
    return (np.roll(P, -1, axis=0) - P) if closed else np.diff(P, axis=0)


def _check_no_repeated_vertices(P: np.ndarray, closed: bool, name: str = "P") -> np.ndarray:
    """Return the edge lengths; raise if two consecutive vertices coincide."""
    lengths = np.linalg.norm(_edge_vectors(P, closed), axis=1)
    zero = lengths == 0.0
    if zero.any():
        i = int(np.flatnonzero(zero)[0])
        j = (i + 1) % P.shape[0]
        if closed and i == P.shape[0] - 1:
            raise DDGInputError(
                f"{name} repeats its first vertex at the end (rows {i} and 0 coincide: {P[0]}); "
                "with closed=True list each vertex once"
            )
        raise DDGInputError(
            f"{name} has {int(zero.sum())} repeated consecutive vertex/vertices (zero-length "
            f"edge); first: rows {i} and {j} are both {P[i]}"
        )
    return lengths


def _vertex_tangents(P: np.ndarray, closed: bool, name: str = "P"):
    """Unit tangents of the edges before and after each vertex, their lengths and the angle θ.

    Closed polygons: every vertex; open polylines: the interior vertices 1..n−2.
    """
    lengths = _check_no_repeated_vertices(P, closed, name)
    T = _edge_vectors(P, closed) / lengths[:, None]
    if closed:
        T_prev, T_next = np.roll(T, 1, axis=0), T
        l_prev, l_next = np.roll(lengths, 1), lengths
        offset = 0
    else:
        T_prev, T_next = T[:-1], T[1:]
        l_prev, l_next = lengths[:-1], lengths[1:]
        offset = 1
    dot = np.einsum("ij,ij->i", T_prev, T_next)
    if P.shape[1] == 2:
        cross = T_prev[:, 0] * T_next[:, 1] - T_prev[:, 1] * T_next[:, 0]
        reverse = (cross == 0.0) & (dot < 0.0)
    else:
        cross = np.linalg.norm(np.cross(T_prev, T_next), axis=1)
        reverse = (cross == 0.0) & (dot < 0.0)
    if reverse.any():
        i = int(np.flatnonzero(reverse)[0]) + offset
        raise DDGInputError(
            f"{name} doubles back on itself at vertex {i} ({P[i]}): the edges before and after it "
            "point in opposite directions, so its turning angle (±π) is undefined"
        )
    theta = np.arctan2(cross, dot)
    return T_prev, T_next, l_prev, l_next, theta


def arc_length(P, closed: bool = False, cumulative: bool = False):
    """Length of a polyline, or the arc length at each vertex.

    Parameters
    ----------
    P : (n, d) array_like, d = 2 or 3
        Vertices in order.
    closed : bool, default False
        Add the edge from the last vertex back to the first.
    cumulative : bool, default False
        Return the arc length from vertex 0 to each vertex instead of the total.

    Returns
    -------
    float or ndarray
        The total length ``Σ |γ_{i+1} − γ_i|``; with ``cumulative=True`` a float64 array ``s``
        of shape (n,) (open) or (n + 1,) (closed: the last entry is back at vertex 0 and equals
        the total), with ``s[0] = 0``.

    Notes
    -----
    The chord length :math:`\\sum_i \\|\\gamma_{i+1} - \\gamma_i\\|` of samples of a smooth curve
    converges to its arc length :math:`\\int \\|\\gamma'(t)\\|\\,dt` with error
    :math:`O(h^2)` for sample spacing :math:`h`. Repeated vertices are allowed (they add 0).

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> float(arc_length(square, closed=True))
    4.0
    >>> arc_length(square, cumulative=True)
    array([0., 1., 2., 3.])
    """
    P = _polyline(P, closed, 3 if closed else 2)
    lengths = np.linalg.norm(_edge_vectors(P, closed), axis=1)
    if cumulative:
        return np.concatenate([[0.0], np.cumsum(lengths)])
    return float(lengths.sum())


def dual_lengths(P, closed: bool = True) -> np.ndarray:
    """Length of the dual cell of each vertex: half the sum of its two edges.

    Parameters
    ----------
    P : (n, d) array_like, d = 2 or 3
    closed : bool, default True

    Returns
    -------
    (n,) float64 for a closed polygon, (n − 2,) for the interior vertices of an open one.

    Notes
    -----
    :math:`\\ell_i = \\tfrac12(|\\gamma_i - \\gamma_{i-1}| + |\\gamma_{i+1} - \\gamma_i|)`. An
    integrated curvature divided by :math:`\\ell_i` is a pointwise one (units 1/length); the
    :math:`\\ell_i` of a closed polygon add up to its length.

    Examples
    --------
    >>> dual_lengths([[0, 0], [2, 0], [2, 1], [0, 1]])
    array([1.5, 1.5, 1.5, 1.5])
    """
    P = _polyline(P, closed, 3)
    _, _, l_prev, l_next, _ = _vertex_tangents(P, closed)
    return 0.5 * (l_prev + l_next)


def resample_by_arc_length(P, n: int, closed: bool = False) -> np.ndarray:
    """Points equally spaced in arc length along a polyline or a closed polygon.

    Parameters
    ----------
    P : (k, d) array_like, d = 2 or 3
        Vertices in order; a closed polygon lists each vertex once.
    n : int
        Number of points to return (>= 2 for an open polyline, >= 3 for a closed polygon).
    closed : bool, default False
        Read ``P`` as a closed polygon (an edge from the last vertex back to the first).

    Returns
    -------
    Q : (n, d) float64
        Open: ``Q[0] = P[0]``, ``Q[-1] = P[-1]`` and the points at arc lengths
        :math:`s_j = jL/(n-1)` in between. Closed: ``Q[0] = P[0]`` and the points at
        :math:`s_j = jL/n`, ``j = 0 .. n-1`` (the first point is not repeated), so ``Q`` is again a
        closed polygon listed once.

    Notes
    -----
    Each point is the linear interpolation on the edge that contains its arc length
    (:func:`arc_length` with ``cumulative=True``), so ``Q`` lies on ``P`` and its chords are all
    equal to first order. To sample a smooth curve by arc length, resample a fine polyline of it:
    the points are then within :math:`O(h^2 \\kappa)` of the curve for a fine spacing ``h``.
    Zero-length edges (repeated vertices) are allowed; a polyline of zero length is refused.

    Examples
    --------
    >>> resample_by_arc_length([[0, 0], [1, 0], [3, 0]], 4)
    array([[0., 0.],
           [1., 0.],
           [2., 0.],
           [3., 0.]])
    >>> resample_by_arc_length([[0, 0], [2, 0], [2, 2], [0, 2]], 8, closed=True)[:3]
    array([[0., 0.],
           [1., 0.],
           [2., 0.]])
    """
    P = _polyline(P, closed, 3 if closed else 2)
    n = as_positive_int(n, "n", minimum=3 if closed else 2)
    X = np.concatenate([P, P[:1]]) if closed else P
    E = np.diff(X, axis=0)
    lengths = np.linalg.norm(E, axis=1)
    s = np.concatenate([[0.0], np.cumsum(lengths)])
    total = float(s[-1])
    if total == 0.0:
        raise DDGInputError(
            f"P has length 0 (all {P.shape[0]} vertices coincide); nothing to resample"
        )
    targets = total * np.arange(n) / (n if closed else n - 1)
    edge = np.clip(np.searchsorted(s, targets, side="right") - 1, 0, E.shape[0] - 1)
    t = np.divide(targets - s[edge], lengths[edge], out=np.zeros(n), where=lengths[edge] > 0)
    Q = X[edge] + t[:, None] * E[edge]
    if not closed:
        Q[-1] = P[-1]  # exactly, not up to the rounding of the cumulative sum
    return Q


def signed_area(P) -> float:
    """Signed area enclosed by a closed planar polygon (the shoelace formula).

    Parameters
    ----------
    P : (n, 2) array_like
        Vertices of a closed polygon, each listed once, n >= 3.

    Returns
    -------
    float
        :math:`A = \\tfrac12 \\sum_i (x_i y_{i+1} - x_{i+1} y_i)`, units of length². Positive when
        the polygon runs counter-clockwise, negative clockwise.

    Notes
    -----
    Green's theorem, :math:`A = \\tfrac12 \\oint x\\,dy - y\\,dx`, is exact on polygons. For a
    self-intersecting polygon it is :math:`\\int w(x)\\,dA`, each region counted with its winding
    number ``w`` (a figure eight gives 0). Unchanged by translations; a reflection flips the
    sign. Together with :func:`arc_length` it gives the isoperimetric ratio
    :math:`4\\pi A / L^2 \\le 1`, with equality only for a circle.

    Examples
    --------
    >>> signed_area([[0, 0], [2, 0], [2, 1], [0, 1]])
    2.0
    >>> signed_area([[0, 0], [0, 1], [2, 1], [2, 0]])
    -2.0
    """
    P = _planar_polygon(P)
    X = P - P.mean(axis=0)  # fewer cancelling digits far from the origin; the area is the same
    x, y = X[:, 0], X[:, 1]
    return float(0.5 * (x @ np.roll(y, -1) - y @ np.roll(x, -1)))


def fit_circle(P) -> tuple[np.ndarray, float]:
    """Least-squares circle through planar points (Kåsa's algebraic fit).

    Parameters
    ----------
    P : (n, 2) array_like
        At least 3 points, not all on one line.

    Returns
    -------
    center : (2,) float64
    radius : float
        Exact (up to rounding) when the points lie on a circle.

    Notes
    -----
    Kåsa's fit minimizes the algebraic residual
    :math:`\\sum_i (\\lVert p_i - c\\rVert^2 - r^2)^2`, which is linear in
    :math:`(c, k = r^2 - \\lVert c\\rVert^2)`:
    :math:`2 p_i \\cdot c + k = \\lVert p_i \\rVert^2` in the least-squares sense, and
    :math:`r = \\sqrt{k + \\lVert c \\rVert^2}`. The points are centred at their mean first, which
    keeps the system well conditioned. Unlike the geometric fit (minimizing
    :math:`\\sum (\\lVert p_i - c\\rVert - r)^2`, iterative) it needs no starting guess; for noisy
    points on a short arc it underestimates the radius.

    References
    ----------
    I. Kåsa, "A circle fitting procedure and its error analysis", IEEE Transactions on
    Instrumentation and Measurement 25(1), 1976.

    Examples
    --------
    >>> center, radius = fit_circle([[3, 1], [1, 3], [-1, 1], [1, -1]])
    >>> np.round(center, 12) + 0.0, round(radius, 12)
    (array([1., 1.]), 2.0)
    """
    P = as_points(P, "P", dims=(2,), min_points=3)
    mean = P.mean(axis=0)
    X = P - mean
    A = np.column_stack([2.0 * X, np.ones(X.shape[0])])
    b = np.einsum("ij,ij->i", X, X)
    sol, _, rank, sv = np.linalg.lstsq(A, b, rcond=None)
    scale = float(np.abs(X).max())
    if rank < 3 or sv[-1] <= 1e-12 * max(sv[0], np.finfo(float).tiny) or scale == 0.0:
        raise DDGInputError(
            f"P ({P.shape[0]} points) lies on a line (or in a point): no circle fits it"
        )
    c = sol[:2]
    radius = float(np.sqrt(max(sol[2] + c @ c, 0.0)))
    return c + mean, radius


def _planar_polygon(P, name: str = "P") -> np.ndarray:
    a = as_points(P, name, dims=(2, 3), min_points=3)
    if a.shape[1] != 2:
        raise DDGInputError(
            f"{name} should be a planar polygon of shape (n, 2), got shape {a.shape}"
        )
    return a


# --------------------------------------------------------------------------------------------
# smooth curves: analytic (callables) or sampled (finite differences)


def helix(a: float = 1.0, b: float = 1.0):
    """The circular helix ``γ(t) = (a cos t, a sin t, b t)`` and its first three derivatives.

    Returns
    -------
    tuple of four callables
        ``(gamma, gamma_t, gamma_tt, gamma_ttt)``, each mapping t of shape (k,) to (k, 3), ready
        for :func:`frenet_frame`.

    Notes
    -----
    Curvature :math:`\\kappa = a / (a^2 + b^2)` and torsion :math:`\\tau = b / (a^2 + b^2)`
    everywhere; arc length per turn :math:`2\\pi\\sqrt{a^2 + b^2}`.

    Examples
    --------
    >>> gamma, *_ = helix(2.0, 1.0)
    >>> gamma(np.array([0.0]))
    array([[2., 0., 0.]])
    """
    a, b = as_number(a, "a"), as_number(b, "b")
    if a <= 0:
        raise DDGInputError(f"a (the helix radius) should be > 0, got {a}")

    def gamma(t):
        t = np.asarray(t, dtype=float)
        return np.stack([a * np.cos(t), a * np.sin(t), b * t], axis=-1)

    def gamma_t(t):
        t = np.asarray(t, dtype=float)
        return np.stack([-a * np.sin(t), a * np.cos(t), np.full_like(t, b)], axis=-1)

    def gamma_tt(t):
        t = np.asarray(t, dtype=float)
        return np.stack([-a * np.cos(t), -a * np.sin(t), np.zeros_like(t)], axis=-1)

    def gamma_ttt(t):
        t = np.asarray(t, dtype=float)
        return np.stack([a * np.sin(t), -a * np.cos(t), np.zeros_like(t)], axis=-1)

    return gamma, gamma_t, gamma_tt, gamma_ttt


def polynomial_curve(coefficients):
    """The polynomial curve ``γ(t) = Σ_k c_k t^k`` and its first three derivatives.

    Parameters
    ----------
    coefficients : (m, d) array_like, d = 2 or 3, m >= 1
        Row k is the vector coefficient ``c_k`` of ``t^k``.

    Returns
    -------
    tuple of four callables
        ``(gamma, gamma_t, gamma_tt, gamma_ttt)``, each mapping t of shape (k,) to (k, d), ready
        for :func:`frenet_frame`, :func:`osculating_circle` and :func:`signed_curvature`.

    Notes
    -----
    The derivatives are exact, :math:`\\gamma^{(j)}(t) = \\sum_{k \\ge j} \frac{k!}{(k-j)!}\\,
    c_k\\, t^{k-j}`. Examples with closed forms: the parabola ``(t, t²)`` has curvature
    :math:`2/(1 + 4t^2)^{3/2}` (2 at its vertex, where the osculating circle has radius 1/2 and
    centre (0, 1/2)); the twisted cubic ``(t, t², t³)`` has
    :math:`\\kappa = 2\\sqrt{9t^4 + 9t^2 + 1}/(1 + 4t^2 + 9t^4)^{3/2}` and
    :math:`\tau = 3/(9t^4 + 9t^2 + 1)`. Unlike :func:`helix`, the speed varies along them.

    Examples
    --------
    >>> gamma, *_ = polynomial_curve([[0, 0], [1, 0], [0, 1]])   # the parabola (t, t^2)
    >>> gamma([2.0])
    array([[2., 4.]])
    >>> fr = frenet_frame(polynomial_curve([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]), t=[0.0])
    >>> float(fr.kappa[0]), float(fr.tau[0])   # the twisted cubic at t = 0
    (2.0, 3.0)
    """
    try:
        C = np.asarray(coefficients, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise DDGInputError(
            f"coefficients could not be read as an array of numbers: {err}"
        ) from None
    if C.ndim != 2 or C.shape[0] < 1 or C.shape[1] not in (2, 3):
        raise DDGInputError(
            f"coefficients should have shape (m, 2) or (m, 3), one row per power of t; "
            f"got shape {C.shape}"
        )
    if not np.isfinite(C).all():
        raise DDGInputError("coefficients has NaN or inf entries")
    derivs = [C]
    for _ in range(3):  # d/dt of sum c_k t^k: the row of t^(k-1) gets k c_k
        D = derivs[-1]
        derivs.append(D[1:] * np.arange(1, len(D))[:, None] if len(D) > 1 else np.zeros_like(C[:1]))

    def evaluate(D):
        def fn(t):
            t = np.asarray(t, dtype=float)
            return np.vander(np.atleast_1d(t), len(D), increasing=True) @ D

        return fn

    return tuple(evaluate(D) for D in derivs)


def _as_parameter(t) -> np.ndarray:
    a = np.atleast_1d(as_real_array(t, "t"))
    if a.ndim != 1 or a.size == 0:
        raise DDGInputError(
            f"t should be a non-empty 1-D array of parameter values, got shape {a.shape}"
        )
    return a


def _eval_curve_fn(fn, t: np.ndarray, name: str) -> np.ndarray:
    """Evaluate a vectorized curve callable; accept (k, d) or (d, k) results (d = 2 or 3)."""
    if not callable(fn):
        raise DDGInputError(f"{name} should be a callable of t, got {type(fn).__name__}")

    def call(tt):
        with np.errstate(all="ignore"):
            try:
                r = np.asarray(fn(tt), dtype=np.float64)
            except (ValueError, TypeError) as err:
                raise DDGInputError(
                    f"{name}(t) did not return a numeric array ({err}); return e.g. "
                    "np.stack([x, y, z], axis=-1) with every component an array like t"
                ) from None
        return r

    probe = call(t[:1])  # shape (1, d) if rows are points, (d, 1) if rows are coordinates
    if probe.shape in ((1, 2), (1, 3)):
        rows = True
    elif probe.shape in ((2, 1), (3, 1)):
        rows = False
    else:
        raise DDGInputError(
            f"{name}(t) should return shape (len(t), d) with d = 2 or 3; for t of shape (1,) it "
            f"returned shape {probe.shape}"
        )
    r = call(t)
    r = r if rows else r.T
    if r.shape != (t.size, probe.size):
        raise DDGInputError(f"{name}(t) returned shape {r.shape} for t of shape {t.shape}")
    bad = ~np.isfinite(r).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise DDGInputError(
            f"{name}(t) is NaN or inf at {int(bad.sum())} value(s) of t; first t = {t[i]}"
        )
    return r


def _embed3(X: np.ndarray) -> np.ndarray:
    return X if X.shape[1] == 3 else np.column_stack([X, np.zeros(X.shape[0])])


def _sampled_derivatives(P: np.ndarray, closed: bool, order: int):
    """Derivatives of the samples with respect to chord arc length (np.gradient, 2nd order).

    Returns the list of the first ``order`` derivatives, each (n, d), and the curve's length.
    Closed curves are padded periodically so that every sample gets central differences.
    """
    s = arc_length(P, closed=closed, cumulative=True)
    n = P.shape[0]
    if closed:
        pad = 4
        idx = np.arange(-pad, n + pad)
        s_pad = s[idx % n] + s[-1] * np.floor_divide(idx, n)
        X = P[idx % n]
    else:
        pad, s_pad, X = 0, s, P
    derivs = []
    D = X
    for _ in range(order):
        D = np.gradient(D, s_pad, axis=0, edge_order=2)
        derivs.append(D[pad : pad + n])
    return derivs, float(s[-1])


def _curve_derivatives(curve, t, closed: bool, order: int, dims=(2, 3)):
    """Return (position, [derivatives...], length scale or None, where-label) for either input."""
    if isinstance(curve, (tuple, list)) and len(curve) > 0 and all(callable(c) for c in curve):
        if len(curve) < order + 1:
            raise DDGInputError(
                f"curve should be a tuple of {order + 1} callables (gamma and its first {order} "
                f"derivatives), got {len(curve)}"
            )
        t = _as_parameter(t)
        names = ["gamma", "gamma_t", "gamma_tt", "gamma_ttt"]
        vals = [_eval_curve_fn(fn, t, names[i]) for i, fn in enumerate(curve[: order + 1])]
        d = vals[0].shape[1]
        for name, val in zip(names, vals, strict=False):
            if val.shape[1] != d:
                raise DDGInputError(
                    f"{name} returns points of dimension {val.shape[1]}, gamma of dimension {d}"
                )
        if d not in dims:
            raise DDGInputError(f"curve should be planar (d = 2) here, got points of dimension {d}")
        return vals[0], vals[1:], None, ("t", t)
    if t is not None:
        raise DDGInputError(
            "t is only used with an analytic curve (a tuple of callables); got samples and t"
        )
    P = _polyline(curve, closed, 5 if closed else 4)
    if P.shape[1] not in dims:
        raise DDGInputError(
            f"P should have shape (n, 2) (a planar curve) here, got shape {P.shape}"
        )
    _check_no_repeated_vertices(P, closed)
    derivs, length = _sampled_derivatives(P, closed, order)
    return P, derivs, length, ("sample", np.arange(P.shape[0]))


def frenet_frame(curve, t=None, *, closed: bool = False) -> FrenetFrame:
    """Frenet frame, curvature and torsion of an analytic or a sampled curve.

    Parameters
    ----------
    curve : tuple of 4 callables, or (n, d) array_like with d = 2 or 3
        Either ``(gamma, gamma_t, gamma_tt, gamma_ttt)``: vectorized callables mapping t of
        shape (k,) to points / derivatives of shape (k, d) (or (d, k), as
        ``np.array([x(t), y(t), z(t)])`` gives); or samples ``P`` of the curve in order.
    t : (k,) array_like, optional
        Parameter values (analytic curves only).
    closed : bool, default False
        Sampled curves only: treat ``P`` as a closed curve (periodic differences).

    Returns
    -------
    FrenetFrame
        ``(T, N, B, kappa, tau)``: (k, 3) or (n, 3) unit vectors and (k,) or (n,) curvature and
        torsion. Planar input is embedded in the plane z = 0, so ``B = ±e_z`` and ``tau = 0``.

    Notes
    -----
    For any regular parametrization

    .. math::
        T = \\frac{\\gamma'}{|\\gamma'|},\\quad B = \\frac{\\gamma' \\times \\gamma''}{|\\gamma'
        \\times \\gamma''|},\\quad N = B \\times T,\\quad \\kappa = \\frac{|\\gamma' \\times
        \\gamma''|}{|\\gamma'|^3},\\quad \\tau = \\frac{\\det(\\gamma', \\gamma'',
        \\gamma''')}{|\\gamma' \\times \\gamma''|^2},

    and the Frenet-Serret equations :math:`T_s = \\kappa N`, :math:`N_s = -\\kappa T + \\tau B`,
    :math:`B_s = -\\tau N` hold. For samples the derivatives are taken with respect to the chord
    arc length by second-order finite differences (``np.gradient``; periodic when ``closed``,
    one-sided at the two ends of an open curve), so κ and τ converge like :math:`O(h^2)` in the
    interior for smoothly spaced samples. ``kappa`` is pointwise (units 1/length) and
    unsigned; see :func:`signed_curvature` for planar curves.

    The frame does not exist where :math:`\\gamma' \\times \\gamma'' = 0` (straight pieces,
    inflection points): such input raises :class:`DDGInputError` rather than returning NaN.

    Examples
    --------
    >>> fr = frenet_frame(helix(1.0, 1.0), t=[0.0])
    >>> float(fr.kappa[0]), float(fr.tau[0])
    (0.5, 0.5)
    >>> np.round(fr.N[0], 6)
    array([-1.,  0.,  0.])
    """
    X, (d1, d2, d3), length, (label, where) = _curve_derivatives(curve, t, closed, 3)
    d1, d2, d3 = _embed3(d1), _embed3(d2), _embed3(d3)
    speed = np.linalg.norm(d1, axis=1)
    if (speed == 0).any():
        i = int(np.flatnonzero(speed == 0)[0])
        raise DDGInputError(f"the curve is not regular (gamma' = 0) at {label} {where[i]}")
    c = np.cross(d1, d2)
    cn = np.linalg.norm(c, axis=1)
    kappa = cn / speed**3
    flat = cn <= 1e-10 * speed * np.linalg.norm(d2, axis=1)
    if length is not None:
        flat |= kappa * length <= 1e-8
    if flat.any():
        i = int(np.flatnonzero(flat)[0])
        raise DDGInputError(
            f"the Frenet frame is undefined where the curvature vanishes (gamma' x gamma'' = 0): "
            f"{int(flat.sum())} point(s), first at {label} {where[i]}"
        )
    T = d1 / speed[:, None]
    B = c / cn[:, None]
    N = np.cross(B, T)
    tau = np.einsum("ij,ij->i", c, d3) / cn**2
    return FrenetFrame(T, N, B, kappa, tau)


def osculating_circle(curve, t=None, *, closed: bool = False):
    """Centre and radius of the osculating circle of a curve.

    Parameters
    ----------
    curve, t, closed
        As in :func:`frenet_frame`.

    Returns
    -------
    center : (k, d) float64
        ``γ + N / κ``, in the dimension of the input.
    radius : (k,) float64
        ``1 / κ`` (units of length).

    Notes
    -----
    The osculating circle lies in the osculating plane (spanned by T and N) and has second-order
    contact with the curve. Its discrete cousin, the circle through three consecutive vertices,
    gives the curvature κ^D of :func:`discrete_curvature`.

    Examples
    --------
    >>> c, r = osculating_circle(helix(1.0, 0.0), t=[0.3])
    >>> print(np.round(c[0], 6) + 0.0, float(r[0]))
    [0. 0. 0.] 1.0
    """
    fr = frenet_frame(curve, t, closed=closed)
    X, _, _, _ = _curve_derivatives(curve, t, closed, 0)
    radius = 1.0 / fr.kappa
    center = _embed3(X) + fr.N * radius[:, None]
    return center[:, : X.shape[1]], radius


def signed_curvature(curve, t=None, *, closed: bool = False) -> np.ndarray:
    """Signed curvature of a planar curve, positive where it turns counter-clockwise.

    Parameters
    ----------
    curve : tuple of callables ``(gamma, gamma_t, gamma_tt, ...)``, or (n, 2) array_like
        Analytic planar curve (the first three callables are used) or samples in order.
    t : (k,) array_like, optional
        Parameter values (analytic curves only).
    closed : bool, default False
        Sampled curves only: periodic differences.

    Returns
    -------
    (k,) or (n,) float64
        :math:`\\kappa = (x' y'' - y' x'') / (x'^2 + y'^2)^{3/2} = \\langle N, \\gamma_{ss}
        \\rangle`, pointwise (units 1/length); ``+1/r`` on a circle traversed counter-clockwise.

    Notes
    -----
    ``N`` is the unit tangent turned a quarter turn counter-clockwise. Unlike
    :func:`frenet_frame` this is defined at inflection points (κ = 0 there). Samples are
    differentiated as in :func:`frenet_frame`.

    Examples
    --------
    >>> cw = lambda t: np.stack([np.cos(-t), np.sin(-t)], axis=-1)
    >>> cw_t = lambda t: np.stack([np.sin(-t), -np.cos(-t)], axis=-1)
    >>> cw_tt = lambda t: np.stack([-np.cos(-t), -np.sin(-t)], axis=-1)
    >>> signed_curvature((cw, cw_t, cw_tt), t=[0.0, 1.0])
    array([-1., -1.])
    """
    X, (d1, d2), _, (label, where) = _curve_derivatives(curve, t, closed, 2, dims=(2,))
    speed2 = np.einsum("ij,ij->i", d1, d1)
    if (speed2 == 0).any():
        i = int(np.flatnonzero(speed2 == 0)[0])
        raise DDGInputError(f"the curve is not regular (gamma' = 0) at {label} {where[i]}")
    return (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed2**1.5


# --------------------------------------------------------------------------------------------
# discrete curvature of polygons


def turning_angles(P, closed: bool = True) -> np.ndarray:
    """Turning (exterior) angle at each vertex of a polygon.

    Parameters
    ----------
    P : (n, 2) or (n, 3) array_like
        Vertices in order; a closed polygon lists each vertex once.
    closed : bool, default True
        Closed polygon (every vertex has two edges) or open polyline (interior vertices only).

    Returns
    -------
    (n,) float64 if closed, (n − 2,) for the interior vertices 1..n−2 of an open polyline.

    Notes
    -----
    :math:`\\theta_i = \\varphi_{i,i+1} - \\varphi_{i-1,i}`, the angle from the direction of the
    edge into vertex i to the edge out of it. Planar polygons: signed, in :math:`(-\\pi, \\pi)`,
    positive for a counter-clockwise (left) turn. Space polygons: unsigned, in :math:`[0, \\pi)`.
    It is the integrated curvature κ^A: units 1 (radians), unchanged by scaling. Repeated
    consecutive vertices or an edge that doubles back (θ = ±π) raise :class:`DDGInputError`.

    Examples
    --------
    >>> np.round(turning_angles([[0, 0], [1, 0], [1, 1], [0, 1]]) / np.pi, 6)
    array([0.5, 0.5, 0.5, 0.5])
    >>> np.round(turning_angles([[0, 0], [1, 0], [1, 1]], closed=False) / np.pi, 6)
    array([0.5])
    """
    P = _polyline(P, closed, 3)
    return _vertex_tangents(P, closed)[4]


def discrete_curvature(P, kind: str, closed: bool = True) -> np.ndarray:
    """One of the four discrete curvatures of a polygon at each vertex.

    Parameters
    ----------
    P : (n, 2) or (n, 3) array_like
        Vertices in order; a closed polygon lists each vertex once.
    kind : {"turning_angle", "two_sin", "two_tan", "circumcircle"}
        κ^A, κ^B, κ^C or κ^D below.
    closed : bool, default True
        Closed polygon, or open polyline (then only the interior vertices 1..n−2 have a value).

    Returns
    -------
    (n,) float64 if closed, (n − 2,) if open.

    Notes
    -----
    With θ_i the turning angle (:func:`turning_angles`) and
    :math:`w_i = |\\gamma_{i+1} - \\gamma_{i-1}|`:

    - ``"turning_angle"``: :math:`\\kappa^A_i = \\theta_i` (the tangent's turning; integrated,
      units 1; :math:`\\sum_i \\kappa^A_i = 2\\pi \\cdot` turning number exactly),
    - ``"two_sin"``: :math:`\\kappa^B_i = 2\\sin(\\theta_i/2)`, the length of
      :math:`T_{i,i+1} - T_{i-1,i} = -\\partial_{\\gamma_i} L` (integrated, units 1),
    - ``"two_tan"``: :math:`\\kappa^C_i = 2\\tan(\\theta_i/2)`, from offsetting the edges by ε
      and extending them until they meet (integrated, units 1),
    - ``"circumcircle"``: :math:`\\kappa^D_i = 1/R_i = 2\\sin\\theta_i / w_i`, the inverse
      radius of the circle through :math:`\\gamma_{i-1}, \\gamma_i, \\gamma_{i+1}` (pointwise,
      units 1/length).

    Under a scaling :math:`P \\to sP` (s > 0) κ^A, κ^B, κ^C are unchanged and κ^D becomes
    κ^D / s. Divide an integrated curvature by :func:`dual_lengths` to compare it with κ^D or
    with the smooth curvature. Signs follow θ: signed for planar polygons (positive turning
    counter-clockwise), non-negative for polygons in space. On a regular n-gon inscribed in a
    circle of radius r, κ^B / ℓ and κ^D equal 1/r exactly, κ^A / ℓ and κ^C / ℓ up to
    :math:`O(n^{-2})`.

    References
    ----------
    K. Crane and M. Wardetzky, "A glimpse into discrete differential geometry", Notices of the
    AMS 64(10), 2017, equations (2)-(6).

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> np.round(discrete_curvature(square, "two_sin"), 6)
    array([1.414214, 1.414214, 1.414214, 1.414214])
    >>> np.round(discrete_curvature(square, "circumcircle"), 6)
    array([1.414214, 1.414214, 1.414214, 1.414214])
    """
    check_choice(kind, "kind", CURVATURE_KINDS)
    P = _polyline(P, closed, 3)
    theta = _vertex_tangents(P, closed)[4]
    if kind == "turning_angle":
        return theta
    if kind == "two_sin":
        return 2.0 * np.sin(theta / 2.0)
    if kind == "two_tan":
        return 2.0 * np.tan(theta / 2.0)
    nxt, prv = (np.roll(P, -1, axis=0), np.roll(P, 1, axis=0)) if closed else (P[2:], P[:-2])
    w = np.linalg.norm(nxt - prv, axis=1)
    return 2.0 * np.sin(theta) / w


def turning_number(P, *, rounded: bool = True):
    """Turning number of a closed planar polygon: total turning angle over 2π.

    Parameters
    ----------
    P : (n, 2) array_like
        Vertices of a closed polygon, each listed once.
    rounded : bool, default True
        Return the nearest integer; ``False`` returns the float :math:`\\sum_i \\theta_i / 2\\pi`
        (an integer up to rounding error, which it lets you inspect).

    Returns
    -------
    int or float

    Notes
    -----
    The discrete turning number theorem: :math:`\\sum_i \\theta_i = 2\\pi k` exactly, since the
    edge directions return to where they started. k = 1 for a simple counter-clockwise polygon,
    −1 clockwise, 0 for a figure eight.

    Examples
    --------
    >>> turning_number([[0, 0], [1, 0], [1, 1], [0, 1]])
    1
    >>> turning_number([[0, 0], [0, 1], [1, 1], [1, 0]])
    -1
    """
    P = _polyline(P, True, 3)
    if P.shape[1] != 2:
        raise DDGInputError(
            "the turning number is defined for planar polygons: P should have shape (n, 2), "
            f"got shape {P.shape}"
        )
    k = float(_vertex_tangents(P, True)[4].sum() / (2.0 * np.pi))
    return int(np.round(k)) if rounded else k


def _flow_velocity(P: np.ndarray, kind: str, closed: bool, name: str) -> np.ndarray:
    """Curvature normal κ_i N_i of the chosen kind at every vertex (zero at open ends)."""
    T_prev, T_next, _, _, theta = _vertex_tangents(P, closed, name)
    if kind == "circumcircle":
        X = _embed3(P)
        prv, nxt = (np.roll(X, 1, axis=0), np.roll(X, -1, axis=0)) if closed else (X[:-2], X[2:])
        mid = X if closed else X[1:-1]
        a, b = prv - mid, nxt - mid
        m = np.einsum("ij,ij->i", a, a)[:, None] * b - np.einsum("ij,ij->i", b, b)[:, None] * a
        # circumcenter − γ_i = (m × (a × b)) / (2 |a × b|^2); its length is R, so the vector
        # towards the centre of length 1/R is 2 m × (a × b) / |m|^2 (|m| = |a||b|w > 0).
        vel = 2.0 * np.cross(m, np.cross(a, b)) / np.einsum("ij,ij->i", m, m)[:, None]
        vel = vel[:, : P.shape[1]]
    else:
        vel = T_next - T_prev  # = 2 sin(θ/2) N_i, N_i the unit angle bisector normal
        if kind == "turning_angle":
            vel = vel / np.sinc(theta / (2.0 * np.pi))[:, None]  # θ / (2 sin(θ/2))
        elif kind == "two_tan":
            vel = vel / np.cos(theta / 2.0)[:, None]
    if closed:
        return vel
    out = np.zeros_like(P)
    out[1:-1] = vel
    return out


def curve_shortening_flow(
    P,
    tau: float | None = None,
    steps: int = 100,
    kind: str = "two_sin",
    *,
    closed: bool = True,
    progress: bool = False,
) -> np.ndarray:
    """Explicit discrete curve-shortening flow ``γ_i ← γ_i + τ κ_i N_i``.

    Parameters
    ----------
    P : (n, 2) or (n, 3) array_like
        Initial polygon, each vertex listed once.
    tau : float, optional
        Fixed time step (> 0). Default: a tenth of the shortest edge ``h`` of ``P`` for the
        integrated kinds and ``0.1 h²`` for ``"circumcircle"`` (whose κ has units 1/length),
        well inside the explicit scheme's stability limit (about ``h / 2``, resp. ``h² / 2``).
    steps : int, default 100
        Number of steps.
    kind : {"turning_angle", "two_sin", "two_tan", "circumcircle"}, default "two_sin"
        Which discrete curvature normal moves the vertices (see Notes).
    closed : bool, default True
        Closed polygon, or open polyline with its two end vertices held fixed.
    progress : bool, default False
        Show a tqdm progress bar (needs the optional ``tqdm`` package).

    Returns
    -------
    (steps + 1, n, d) float64
        The trajectory; entry 0 is ``P``.

    Notes
    -----
    The velocity at vertex i is κ_i N_i with

    - ``"two_sin"``: :math:`\\kappa^B N = T_{i,i+1} - T_{i-1,i} = -\\partial_{\\gamma_i} L`,
      the exact negative gradient of length (N the unit angle bisector normal),
    - ``"turning_angle"``: :math:`\\theta_i N_i`, ``"two_tan"``: :math:`2\\tan(\\theta_i/2) N_i`,
    - ``"circumcircle"``: :math:`(1/R_i)` times the unit vector from :math:`\\gamma_i` towards the
      centre of the circle through its two neighbours and itself.

    What each flow keeps exactly (Crane and Wardetzky 2017, Figure 4): with κ^A the total
    curvature :math:`\\sum \\kappa^A = 2\\pi` (turning number) never changes; with κ^B the
    velocities sum to zero (a telescoping sum), so the centre of mass (mean of the vertices) of
    a closed polygon stays fixed; with κ^D a polygon inscribed in a circle moves every vertex
    towards the common centre by τ / R, so it stays inscribed in a concentric circle and similar
    to itself (circular polygons shrink without changing shape). No kind keeps all three; every
    kind keeps a regular polygon regular, by symmetry. (The source's Figure 4 caption credits
    the circle property to κ^C; its text and the computation credit κ^D.) For κ^A, κ^B, κ^C the
    step τ has units of length, for κ^D length².

    Stability: linearized, the κ^B step is :math:`\\gamma_i \\mathrel{+}= (\\tau/h)(\\gamma_{i+1}
    - 2\\gamma_i + \\gamma_{i-1})` in the normal direction, stable for :math:`\\tau \\lesssim h/2`
    (:math:`\\tau \\lesssim h^2/2` for κ^D). The step is fixed while the polygon shrinks, so a
    long run eventually breaks this bound (zig-zags, a changed turning number) and, for κ^D,
    overshoots the centre once :math:`R^2 < \\tau` (then vertices jump to the far side). The flow
    does not hide this; it stops with an error only when positions become NaN, inf or grow
    beyond 1000 times the initial size (diverged), or the polygon degenerates.

    Raises
    ------
    DDGInputError
        For bad input, and when a step produces NaN or inf (diverged: take a smaller ``tau``),
        two coincident consecutive vertices, or an edge that doubles back; the message names the
        step.

    Examples
    --------
    >>> square = [[1, 0], [0, 1], [-1, 0], [0, -1]]
    >>> traj = curve_shortening_flow(square, tau=0.1, steps=2)
    >>> traj.shape
    (3, 4, 2)
    >>> np.round(traj[1, 0], 6)
    array([0.858579, 0.      ])
    """
    check_choice(kind, "kind", CURVATURE_KINDS)
    progress = as_bool(progress, "progress")
    P = _polyline(P, closed, 3)
    steps = as_positive_int(steps, "steps")
    lengths = _check_no_repeated_vertices(P, closed)
    if tau is None:
        h = float(lengths.min())
        tau = 0.1 * h * h if kind == "circumcircle" else 0.1 * h
    else:
        tau = as_number(tau, "tau", positive=True)

    out = np.empty((steps + 1,) + P.shape)
    out[0] = P
    iterator = range(1, steps + 1)
    if progress:
        try:
            from tqdm.auto import tqdm
        except ImportError:  # pragma: no cover - tqdm is part of the course extras
            raise DDGInputError("progress=True needs the tqdm package (pip install tqdm)") from None
        iterator = tqdm(iterator, desc=f"curve-shortening flow ({kind})", total=steps)
    X = P
    center = P.mean(axis=0)
    size = float(np.linalg.norm(P - center, axis=1).max())
    for k in iterator:
        with np.errstate(all="ignore"):
            vel = _flow_velocity(X, kind, closed, "the polygon")
            X = X + tau * vel
            finite = bool(np.isfinite(X).all())
            grown = finite and float(np.linalg.norm(X - center, axis=1).max()) > 1e3 * size
        if not finite or grown:
            what = "became NaN or inf" if not finite else "grew beyond 1000 times the initial size"
            raise DDGInputError(
                f"curve_shortening_flow ({kind!r}, tau={tau:g}) diverged at step {k} of {steps}: "
                f"positions {what}; take a smaller tau or fewer steps"
            )
        try:
            _vertex_tangents(X, closed, "the polygon")
        except DDGInputError as err:
            raise DDGInputError(
                f"curve_shortening_flow ({kind!r}, tau={tau:g}) degenerated at step {k} of "
                f"{steps}: {err}; take a smaller tau or fewer steps"
            ) from None
        out[k] = X
    return out
