"""Smoothing and mean curvature flow of triangle meshes.

Both flows move every vertex along a discrete Laplacian of the positions. On a surface the
Laplace-Beltrami operator of the position is the mean curvature normal, :math:`\\Delta x = -2Hn`
(:func:`ddglib.cotan_laplacian`), so the continuous flow :math:`\\partial_t x = \\Delta x` is the
mean curvature flow: it decreases the area fastest, and a round sphere of radius :math:`r_0`
shrinks through spheres of radius :math:`r(t) = \\sqrt{r_0^2 - 4t}`.

* :func:`laplacian_smoothing` takes explicit steps of a *normalized* Laplacian (each vertex
  moves a fraction ``lam`` of the way to a weighted average of its neighbours): dimensionless,
  stable for ``0 < lam <= 1``, whatever the mesh size; the uniform ("umbrella") weights also
  even out the triangles, the cotan weights follow the geometry.
* :func:`mean_curvature_flow` integrates :math:`\\partial_t x = \\Delta x` in time with the
  cotan Laplacian and the mass matrix: the explicit (forward Euler) step is stable only for
  :math:`\\tau \\lesssim h^2`, the implicit (backward Euler) step of Desbrun et al. for every
  :math:`\\tau`.

Both return the trajectory ``(steps + 1, n, 3)`` (entry 0 is the input), like
:func:`ddglib.curve_shortening_flow`, or only the final positions with ``trajectory=False``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .operators import cotan_laplacian, mass_matrix, uniform_laplacian
from .validation import (
    DDGInputError,
    as_bool,
    as_mask,
    as_mesh,
    as_number,
    as_positive_int,
    check_choice,
    require_used_vertices,
)

__all__ = ["laplacian_smoothing", "mean_curvature_flow"]

SMOOTHING_KINDS = ("uniform", "cotan")
FLOW_SCHEMES = ("implicit", "explicit")


class _Run:
    """The loop shared by both flows: trajectory or last positions, progress bar, divergence."""

    def __init__(self, V, steps, fixed, trajectory, progress, label):
        self.V0, self.steps, self.label = V, steps, label
        self.fixed = None if fixed is None else as_mask(fixed, V.shape[0], "fixed")
        self.trajectory = as_bool(trajectory, "trajectory")
        progress = as_bool(progress, "progress")
        self.out = np.empty((steps + 1,) + V.shape) if self.trajectory else None
        if self.trajectory:
            self.out[0] = V
        self.iterator = range(1, steps + 1)
        if progress:
            try:
                from tqdm.auto import tqdm
            except ImportError:  # pragma: no cover - tqdm is part of the course extras
                raise DDGInputError(
                    "progress=True needs the tqdm package (pip install tqdm)"
                ) from None
            self.iterator = tqdm(self.iterator, desc=label, total=steps)
        self.center = V.mean(axis=0)
        self.size = float(np.linalg.norm(V - self.center, axis=1).max())

    def run(self, step):
        """Apply ``step(X, k) -> X'`` ``steps`` times; return the trajectory or the last X."""
        X = self.V0
        for k in self.iterator:  # time steps
            try:
                with np.errstate(all="ignore"):
                    Y = step(X, k)
            except DDGInputError as err:
                raise DDGInputError(
                    f"{self.label} degenerated at step {k} of {self.steps}: {err}; "
                    "take a smaller step or fewer steps"
                ) from None
            if self.fixed is not None:
                Y[self.fixed] = self.V0[self.fixed]
            finite = bool(np.isfinite(Y).all())
            if not finite or float(np.abs(Y - self.center).max()) > 1e3 * max(self.size, 1e-300):
                what = "became NaN or inf" if not finite else "grew beyond 1000 times the mesh size"
                raise DDGInputError(
                    f"{self.label} diverged at step {k} of {self.steps}: positions {what}; "
                    "take a smaller step or fewer steps"
                )
            X = Y
            if self.trajectory:
                self.out[k] = X
        return self.out if self.trajectory else X


def laplacian_smoothing(
    V,
    F,
    lam: float = 0.5,
    steps: int = 10,
    kind: str = "uniform",
    *,
    fixed=None,
    trajectory: bool = True,
    progress: bool = False,
) -> np.ndarray:
    """Explicit Laplacian smoothing: move each vertex toward a weighted average of its neighbours.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles (with ``kind="cotan"``, faces of zero area are rejected).
    lam : float, default 0.5
        Fraction of the way to the average moved per step: ``0 < lam <= 1`` smooths stably;
        a negative ``lam`` inflates (the second step of Taubin's :math:`\\lambda|\\mu` scheme);
        ``lam > 1`` overshoots and oscillates.
    steps : int >= 1
        Number of steps.
    kind : {"uniform", "cotan"}
        Weights of the average: 1 for every neighbour (the "umbrella" operator), or the cotan
        weights :math:`w_{ij} = \\tfrac12(\\cot\\alpha_{ij} + \\cot\\beta_{ij})` of the current
        positions (recomputed every step).
    fixed : (n,) bool or (k,) int, optional
        Vertices that do not move, e.g. ``boundary_vertex_mask(F, len(V))``. By default every
        vertex moves, boundary vertices too (the boundary then shrinks along itself).
    trajectory : bool, default True
        Return every step; False returns only the final positions.
    progress : bool, default False
        Show a tqdm progress bar.

    Returns
    -------
    (steps + 1, n, 3) float64, or (n, 3) with ``trajectory=False``
        Entry 0 of the trajectory is ``V``.

    Notes
    -----
    .. math:: x_i \\leftarrow x_i + \\lambda \\Big(\\frac{\\sum_{j} w_{ij} x_j}{\\sum_j w_{ij}}
              - x_i\\Big)

    i.e. :math:`V \\leftarrow V + \\lambda D^{-1} L V` with ``L`` the uniform
    (:func:`ddglib.uniform_laplacian`) or cotan (:func:`ddglib.cotan_laplacian`) Laplacian and
    ``D`` minus its diagonal. The step is dimensionless and does not depend on the mesh size.
    With uniform weights the eigenvalues of :math:`D^{-1}L` lie in :math:`[-2, 0]`, so every
    mode is damped for :math:`0 < \\lambda \\le 1`. Uniform weights also pull the vertices
    toward a regular distribution (a tangential drift); cotan weights move them (nearly) along
    the normal, :math:`D^{-1} L x \\approx -2 H n\\, A_i / \\sum_j w_{ij}`, so the shape is
    smoothed with less sliding, at the price of a step that depends on the local geometry.
    Both shrink a closed surface. Vertices no face uses stay where they are.

    References
    ----------
    G. Taubin, "A signal processing approach to fair surface design", SIGGRAPH 1995.
    M. Desbrun, M. Meyer, P. Schröder and A. H. Barr, "Implicit fairing of irregular meshes
    using diffusion and curvature flow", SIGGRAPH 1999.

    Examples
    --------
    A regular tetrahedron centred at the origin: each vertex moves a quarter of the way to the
    mean of the other three, ``-x_i / 3``, so each step scales the tetrahedron by 2/3.

    >>> V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    >>> F = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]
    >>> X = laplacian_smoothing(V, F, lam=0.25, steps=2)
    >>> X.shape, np.round(X[2, 0], 6)
    ((3, 4, 3), array([0.444444, 0.444444, 0.444444]))
    """
    V, F = as_mesh(V, F)
    lam = as_number(lam, "lam", nonzero=True)
    steps = as_positive_int(steps, "steps")
    check_choice(kind, "kind", SMOOTHING_KINDS)
    run = _Run(
        V, steps, fixed, trajectory, progress, f"laplacian_smoothing ({kind!r}, lam={lam:g})"
    )
    n = V.shape[0]
    if kind == "uniform":
        U = uniform_laplacian(F, n, normalized=True)
        return run.run(lambda X, k: X + lam * (U @ X))

    def cotan_step(X, k):
        L = cotan_laplacian(X, F)
        total = -L.diagonal()  # sum of the weights, > 0 at every used vertex
        scale = np.divide(lam, total, out=np.zeros(n), where=total > 0)
        return X + scale[:, None] * (L @ X)

    return run.run(cotan_step)


def mean_curvature_flow(
    V,
    F,
    tau: float,
    steps: int,
    scheme: str = "implicit",
    *,
    fixed=None,
    trajectory: bool = True,
    progress: bool = False,
) -> np.ndarray:
    """Mean curvature flow :math:`\\partial_t x = \\Delta x = -2Hn` by explicit or implicit steps.

    Parameters
    ----------
    V : (n, 3) float64
        Vertex positions.
    F : (m, 3) int64
        Triangles; faces of zero area are rejected (also when the flow creates them).
    tau : float > 0
        Time step, units of length² (the flow shrinks the unit sphere to a point at t = 1/4).
    steps : int >= 1
        Number of steps.
    scheme : {"implicit", "explicit"}
        Backward Euler (Desbrun et al.) or forward Euler, see Notes.
    fixed : (n,) bool or (k,) int, optional
        Vertices that do not move (a fixed boundary: the flow then tends to a minimal surface
        spanning it). By default every vertex moves.
    trajectory : bool, default True
        Return every step; False returns only the final positions.
    progress : bool, default False
        Show a tqdm progress bar.

    Returns
    -------
    (steps + 1, n, 3) float64, or (n, 3) with ``trajectory=False``
        Entry 0 of the trajectory is ``V``; entry k is the surface at time :math:`k\\tau`.

    Notes
    -----
    With the cotan Laplacian ``L`` (:func:`ddglib.cotan_laplacian`, integrated) and the mixed
    mass matrix ``M`` (:func:`ddglib.mass_matrix`), :math:`M^{-1} L V \\approx \\Delta x`.

    ``"explicit"``: :math:`V' = V + \\tau M^{-1} L V`. Stable only while
    :math:`\\tau < 2 / |\\lambda_{max}(M^{-1}L)|`, a bound proportional to :math:`h^2` (about
    :math:`0.2 h^2` on an icosphere); beyond it the highest frequencies grow every step.

    ``"implicit"``: :math:`(M - \\tau L) V' = M V`, a sparse symmetric positive definite system
    per step (solved by LU). Unconditionally stable, so large steps are possible; it is first
    order in :math:`\\tau` like the explicit step, and smooths the highest frequencies most.

    ``M`` and ``L`` are recomputed from the current positions at every step in both schemes
    (the semi-implicit linearization of Desbrun et al.): the operator follows the shrinking
    surface, so a sphere stays a sphere with :math:`r(t) \\approx \\sqrt{r_0^2 - 4t}`.
    Positions that become NaN or grow beyond 1000 times the mesh size, and faces that
    collapse to zero area, stop the flow with a :class:`DDGInputError` naming the step. The
    flow shrinks closed surfaces and does not preserve volume.

    References
    ----------
    M. Desbrun, M. Meyer, P. Schröder and A. H. Barr, "Implicit fairing of irregular meshes
    using diffusion and curvature flow", SIGGRAPH 1999.

    Examples
    --------
    The unit sphere at t = 0.05 has radius sqrt(1 - 4 t) = 0.8944; five implicit steps of 0.01
    lag behind by O(tau), fifty explicit steps of 0.001 much less:

    >>> from ddglib.shapes import icosphere
    >>> V, F = icosphere(3)
    >>> X = mean_curvature_flow(V, F, tau=0.01, steps=5)
    >>> X.shape, round(float(np.linalg.norm(X[-1], axis=1).mean()), 4)
    ((6, 642, 3), 0.898)
    >>> X = mean_curvature_flow(V, F, 0.001, 50, "explicit", trajectory=False)
    >>> round(float(np.linalg.norm(X, axis=1).mean()), 4)
    0.8946
    """
    V, F = as_mesh(V, F)
    tau = as_number(tau, "tau", positive=True)
    steps = as_positive_int(steps, "steps")
    check_choice(scheme, "scheme", FLOW_SCHEMES)
    require_used_vertices(V, F, "their mass is 0")
    run = _Run(
        V, steps, fixed, trajectory, progress, f"mean_curvature_flow ({scheme!r}, tau={tau:g})"
    )
    free = None if run.fixed is None else ~run.fixed

    def explicit_step(X, k):
        L, M = cotan_laplacian(X, F), mass_matrix(X, F).diagonal()
        return X + tau * (L @ X) / M[:, None]

    def implicit_step(X, k):
        L, M = cotan_laplacian(X, F), mass_matrix(X, F)
        A = (M - tau * L).tocsc()
        rhs = M @ X
        if free is None:
            return spla.splu(A).solve(rhs)
        Y = X.copy()
        A_ff = A[free][:, free]
        rhs_f = rhs[free] + tau * (L[free][:, ~free] @ X[~free])
        Y[free] = spla.splu(sp.csc_matrix(A_ff)).solve(rhs_f)
        return Y

    return run.run(implicit_step if scheme == "implicit" else explicit_step)
