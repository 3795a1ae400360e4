"""Tests of ddglib.smoothing: single steps by hand, shrinking spheres, fixed boundaries, errors."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from ddglib import DDGInputError
from ddglib.mesh import boundary_vertex_mask
from ddglib.operators import cotan_laplacian, enclosed_volume, mass_matrix, uniform_laplacian
from ddglib.shapes import disk, icosphere, perturb
from ddglib.smoothing import laplacian_smoothing, mean_curvature_flow

TET_V = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
TET_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])


def random_rotation(seed=0):
    Q, R = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


def bumpy_sphere(s=3, seed=0):
    V, F = icosphere(s)
    V = perturb(V, 0.02, seed=seed, along=V, distribution="normal")
    return V, F


# ------------------------------------------------------------------------------------------
# one step, by hand
# ------------------------------------------------------------------------------------------


def test_one_step_of_each_flow_is_its_formula():
    V, F = bumpy_sphere(2)
    n = V.shape[0]
    U = uniform_laplacian(F, n, normalized=True)
    np.testing.assert_allclose(
        laplacian_smoothing(V, F, 0.3, 1)[1], V + 0.3 * (U @ V), rtol=0, atol=1e-15
    )
    L, M = cotan_laplacian(V, F), mass_matrix(V, F)
    expected = V + 0.3 * (L @ V) / (-L.diagonal())[:, None]
    np.testing.assert_allclose(
        laplacian_smoothing(V, F, 0.3, 1, "cotan")[1], expected, rtol=0, atol=1e-15
    )
    tau = 1e-3
    explicit = V + tau * (L @ V) / M.diagonal()[:, None]
    np.testing.assert_allclose(
        mean_curvature_flow(V, F, tau, 1, "explicit")[1], explicit, rtol=0, atol=1e-15
    )
    Y = mean_curvature_flow(V, F, 0.05, 1)[1]
    np.testing.assert_allclose((M - 0.05 * L) @ Y, M @ V, rtol=0, atol=1e-13)


def test_tetrahedron_shrinks_by_two_thirds_per_quarter_step():
    X = laplacian_smoothing(TET_V, TET_F, 0.25, 3)
    for k in range(4):
        np.testing.assert_allclose(X[k], (2 / 3) ** k * TET_V, rtol=1e-14)
    # the cotan average of a regular tetrahedron is the same: all weights are equal
    np.testing.assert_allclose(laplacian_smoothing(TET_V, TET_F, 0.25, 3, "cotan"), X, rtol=1e-14)


def test_trajectory_layout_and_final_positions():
    V, F = bumpy_sphere(1)
    for flow, args in [(laplacian_smoothing, (0.5, 4)), (mean_curvature_flow, (0.01, 4))]:
        X = flow(V, F, *args)
        assert X.shape == (5,) + V.shape
        np.testing.assert_array_equal(X[0], V)
        np.testing.assert_array_equal(flow(V, F, *args, trajectory=False), X[-1])


# ------------------------------------------------------------------------------------------
# the flows on spheres and other shapes
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "scheme, tau", [("explicit", 1e-3), ("implicit", 5e-3), ("implicit", 0.025)]
)
def test_sphere_shrinks_like_sqrt_of_one_minus_four_t(scheme, tau):
    V, F = icosphere(3)
    t_end = 0.1
    X = mean_curvature_flow(V, F, tau, round(t_end / tau), scheme)
    r = np.linalg.norm(X, axis=2)
    t = tau * np.arange(len(X))
    # Euler steps are first order in tau; the mesh adds O(h^2)
    np.testing.assert_allclose(r.mean(axis=1), np.sqrt(1 - 4 * t), rtol=0, atol=tau + 2e-3)
    assert np.all(r.std(axis=1) / r.mean(axis=1) < 1e-2)  # it stays round
    vol = enclosed_volume(X[-1], F)
    np.testing.assert_allclose(vol, 4 / 3 * np.pi * (1 - 4 * t_end) ** 1.5, rtol=10 * tau + 1e-2)


def spread(X):
    """Relative standard deviation of |x|: 0 on any sphere about the origin."""
    r = np.linalg.norm(X, axis=-1)
    return r.std(axis=-1) / r.mean(axis=-1)


def test_explicit_steps_past_the_stability_limit_blow_up_and_implicit_ones_do_not():
    V, F = icosphere(3)
    lam = abs(spla.eigsh(cotan_laplacian(V, F), k=1, M=mass_matrix(V, F), which="LM")[0][0])
    limit = 2 / lam
    V = perturb(V, 1e-8, seed=1, along=V, distribution="normal")  # a seed for the unstable modes
    stable = mean_curvature_flow(V, F, 0.5 * limit, 12, "explicit")
    unstable = mean_curvature_flow(V, F, 2.5 * limit, 12, "explicit")
    implicit = mean_curvature_flow(V, F, 2.5 * limit, 12, "implicit")
    assert spread(stable[-1]) < 1e-5 and spread(implicit[-1]) < 1e-4
    assert spread(unstable[-1]) > 1e-2


def test_every_flow_removes_noise_from_a_sphere_and_shrinks_it():
    V0, F = icosphere(3)
    V = perturb(V0, 0.02, seed=1, along=V0, distribution="normal")
    vol = enclosed_volume(V, F)
    results = {
        "uniform": laplacian_smoothing(V, F, 0.5, 3, trajectory=False),
        "cotan": laplacian_smoothing(V, F, 0.5, 3, "cotan", trajectory=False),
        "implicit flow": mean_curvature_flow(V, F, 2.5e-3, 5, trajectory=False),
    }
    for name, X in results.items():
        assert spread(X) < spread(V) / 3, name
        assert enclosed_volume(X, F) < vol, name


def test_fixed_boundary_flows_to_the_flat_disk():
    V, F = disk(6)
    V[:, 2] = 0.3 * np.exp(-4 * (V[:, 0] ** 2 + V[:, 1] ** 2))
    V[:, 2] -= V[boundary_vertex_mask(F, len(V)), 2].mean()
    boundary = boundary_vertex_mask(F, len(V))
    for X in (
        mean_curvature_flow(V, F, 0.05, 20, fixed=boundary, trajectory=False),
        laplacian_smoothing(V, F, 0.8, 200, "cotan", fixed=boundary, trajectory=False),
    ):
        np.testing.assert_array_equal(X[boundary], V[boundary])
        assert np.abs(X[:, 2]).max() < 0.02 * np.abs(V[:, 2]).max()
    # without fixing it the boundary shrinks too
    free = mean_curvature_flow(V, F, 0.05, 5, trajectory=False)
    assert np.linalg.norm(free[boundary, :2], axis=1).max() < 0.99


def test_flows_commute_with_rigid_motions_and_keep_planes_planar():
    V, F = bumpy_sphere(2, seed=3)
    Q = random_rotation(2)
    for flow, args in [
        (laplacian_smoothing, (0.5, 3, "uniform")),
        (laplacian_smoothing, (0.5, 3, "cotan")),
        (mean_curvature_flow, (0.01, 3, "explicit")),
        (mean_curvature_flow, (0.01, 3, "implicit")),
    ]:
        X = flow(V, F, *args, trajectory=False)
        Y = flow(V @ Q.T + [1.0, -2.0, 0.5], F, *args, trajectory=False)
        np.testing.assert_allclose(Y, X @ Q.T + [1.0, -2.0, 0.5], rtol=0, atol=1e-12)
    Vd, Fd = disk(4)
    for X in (laplacian_smoothing(Vd, Fd, 0.5, 3, "cotan"), mean_curvature_flow(Vd, Fd, 0.01, 3)):
        assert np.all(X[..., 2] == 0)


def test_progress_bar(capsys):
    V, F = icosphere(1)
    mean_curvature_flow(V, F, 0.01, 3, progress=True)
    laplacian_smoothing(V, F, 0.5, 3, progress=True)
    err = capsys.readouterr().err
    assert "mean_curvature_flow" in err and "laplacian_smoothing" in err


# ------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------


def test_bad_arguments():
    V, F = icosphere(1)
    for tau in (0.0, -1.0, np.nan, np.inf, True, "big"):
        with pytest.raises(DDGInputError, match="tau should be a positive"):
            mean_curvature_flow(V, F, tau, 3)
    for lam in (0.0, np.nan, np.inf, False, "half"):
        with pytest.raises(DDGInputError, match="lam should be a"):
            laplacian_smoothing(V, F, lam, 3)
    for steps in (0, -2, 2.5, True):
        with pytest.raises(DDGInputError, match="steps should be an integer >= 1"):
            mean_curvature_flow(V, F, 0.01, steps)
        with pytest.raises(DDGInputError, match="steps should be an integer >= 1"):
            laplacian_smoothing(V, F, 0.5, steps)
    with pytest.raises(DDGInputError, match="scheme must be one of 'implicit', 'explicit'"):
        mean_curvature_flow(V, F, 0.01, 3, scheme="crank-nicolson")
    with pytest.raises(DDGInputError, match="kind must be one of 'uniform', 'cotan'"):
        laplacian_smoothing(V, F, 0.5, 3, kind="mean")
    with pytest.raises(DDGInputError, match="progress should be True or False"):
        mean_curvature_flow(V, F, 0.01, 3, progress=1)
    with pytest.raises(DDGInputError, match="trajectory should be True or False"):
        laplacian_smoothing(V, F, 0.5, 3, trajectory="no")
    with pytest.raises(DDGInputError, match="fixed holds vertex index 99"):
        mean_curvature_flow(V, F, 0.01, 3, fixed=[0, 99])
    with pytest.raises(DDGInputError, match="boolean mask of shape"):
        laplacian_smoothing(V, F, 0.5, 3, fixed=np.ones(5, dtype=bool))
    with pytest.raises(DDGInputError, match="V has only 42 vertices"):
        mean_curvature_flow(V, F + 30, 0.01, 3)
    with pytest.raises(DDGInputError, match=r"V should have shape \(n, 3\)"):
        laplacian_smoothing(V[:, :2], F, 0.5, 3)


def test_unused_vertices_and_degenerate_faces():
    V, F = icosphere(1)
    V_extra = np.vstack([V, [[5.0, 5.0, 5.0]]])
    unused = "1 vertex/vertices of V belong to no face.*remove_unreferenced"
    with pytest.raises(DDGInputError, match=unused):
        mean_curvature_flow(V_extra, F, 0.01, 2)
    X = laplacian_smoothing(V_extra, F, 0.5, 2, "cotan", trajectory=False)
    np.testing.assert_array_equal(X[-1], V_extra[-1])  # an unused vertex stays put
    flat = V.copy()
    flat[F[0]] = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    with pytest.raises(DDGInputError, match="degenerated at step 1 of 2: .*zero area"):
        mean_curvature_flow(flat, F, 0.01, 2)
    with pytest.raises(DDGInputError, match="degenerated at step 1 of 2: .*zero area"):
        laplacian_smoothing(flat, F, 0.5, 2, "cotan")


def test_divergence_is_reported_with_its_step():
    V, F = icosphere(2)
    with pytest.raises(DDGInputError, match=r"diverged at step \d+ of 50: positions grew beyond"):
        laplacian_smoothing(V, F, 3.0, 50)  # lam > 1 amplifies the highest frequencies
