"""Tests of ddglib.viz: off-screen renders, scalar association, fitted orders, error paths."""

from __future__ import annotations

import os

import numpy as np
import pytest

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ddglib import viz  # noqa: E402
from ddglib.validation import DDGInputError  # noqa: E402

pv = pytest.importorskip("pyvista")

# A tetrahedron with outward (counter-clockwise) faces: n = m = 4.
TET_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TET_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
# Two triangles of the unit square: n = 4, m = 2, so per-vertex and per-face lengths differ.
SQ_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
SQ_F = np.array([[0, 1, 2], [1, 3, 2]])


def _icosphere(subdivisions: int = 2):
    """An icosphere from ddglib.shapes when it exists, else pyvista's."""
    try:
        from ddglib.shapes import icosphere

        return icosphere(subdivisions)
    except ImportError:
        s = pv.Icosphere(nsub=subdivisions)
        return np.asarray(s.points, dtype=np.float64), np.asarray(s.regular_faces, dtype=np.int64)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")
    pv.close_all()


def _mesh_actor_association(pl, name: str) -> str:
    """Where the array ``name`` lives on the mesh actors of ``pl``: "point" or "cell"."""
    for actor in pl.actors.values():
        ds = getattr(actor.mapper, "dataset", None) if hasattr(actor, "mapper") else None
        if ds is None:
            continue
        if name in ds.point_data:
            return "point"
        if name in ds.cell_data:
            return "cell"
    raise AssertionError(f"no actor carries an array named {name!r}")


# ------------------------------------------------------------------ set-up and conversion
def test_setup_notebook_follows_environment_and_is_idempotent(monkeypatch):
    monkeypatch.setenv("PYVISTA_JUPYTER_BACKEND", "static")
    assert viz.setup_notebook() == "static"
    assert os.environ["VTK_DEFAULT_OPENGL_WINDOW"]  # set (or left as the user set it)
    assert pv.global_theme.jupyter_backend == "static"
    size = list(pv.global_theme.window_size)
    assert viz.setup_notebook() == "static"
    assert list(pv.global_theme.window_size) == size == [700, 500]
    assert matplotlib.rcParams["figure.dpi"] == 100


def test_setup_notebook_explicit_backend_and_bad_backend(monkeypatch):
    monkeypatch.setenv("PYVISTA_JUPYTER_BACKEND", "static")
    assert viz.setup_notebook("none") == "none"
    with pytest.raises(DDGInputError, match="backend"):
        viz.setup_notebook("no-such-backend")
    with pytest.raises(DDGInputError, match="backend"):
        viz.setup_notebook(3)
    viz.setup_notebook()  # leave the static backend for the other tests


def test_to_pyvista_keeps_order():
    mesh = viz.to_pyvista(TET_V, TET_F)
    assert (mesh.n_points, mesh.n_cells) == (4, 4)
    np.testing.assert_array_equal(np.asarray(mesh.points), TET_V)
    np.testing.assert_array_equal(mesh.regular_faces, TET_F)


def test_to_pyvista_rejects_bad_mesh():
    with pytest.raises(DDGInputError, match="vertex index 4"):
        viz.to_pyvista(TET_V, [[0, 1, 4]])
    with pytest.raises(DDGInputError, match="shape"):
        viz.to_pyvista(TET_V[:, :2], TET_F)


# ------------------------------------------------------------------ renders
def test_icosphere_coloured_by_a_quantity_renders_non_blank():
    V, F = _icosphere(2)
    pl = viz.show_mesh(V, F, scalars=V[:, 2], show=False, off_screen=True, title="height")
    img = viz.screenshot(pl)
    assert img.shape == (500, 700, 3) and img.dtype == np.uint8
    assert img.std() > 20.0, f"image looks blank: pixel std {img.std():.2f}"
    # the colormap is used: many distinct colours, not one flat grey
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50
    empty = pv.Plotter(off_screen=True)
    assert viz.screenshot(empty).std() < 1.0  # what blank looks like


def test_screenshot_after_show_uses_last_image():
    pl = viz.show_mesh(TET_V, TET_F, show=True, off_screen=True)
    img = viz.screenshot(pl)
    assert img.ndim == 3 and img.shape[2] == 3 and img.std() > 5.0
    with pytest.raises(DDGInputError, match="Plotter"):
        viz.screenshot("not a plotter")


def test_vectors_and_edges_render():
    V, F = _icosphere(1)
    pl = viz.show_mesh(V, F, vectors=V, edges=True, show=False, off_screen=True)
    assert viz.screenshot(pl).std() > 20.0
    assert len(pl.actors) >= 2  # surface and arrows


@pytest.mark.parametrize(
    ("V", "F", "length", "association"),
    [
        (SQ_V, SQ_F, 4, "point"),
        (SQ_V, SQ_F, 2, "cell"),
        (TET_V, TET_F, 4, "point"),  # n == m: per vertex by default
    ],
)
def test_scalar_association_detected_by_length(V, F, length, association):
    pl = viz.show_mesh(V, F, scalars=np.arange(length, dtype=float), show=False, off_screen=True)
    assert _mesh_actor_association(pl, "value") == association


def test_scalar_association_forced_to_cell_when_ambiguous():
    pl = viz.show_mesh(
        TET_V, TET_F, scalars=[1.0, 2, 3, 4], association="cell", show=False, off_screen=True
    )
    assert _mesh_actor_association(pl, "value") == "cell"


def test_symmetric_colour_range_is_centred():
    pl = viz.show_mesh(
        SQ_V, SQ_F, scalars=[-1.0, 3, 0, 2], symmetric=True, show=False, off_screen=True
    )
    actor = next(a for a in pl.actors.values() if getattr(a.mapper, "dataset", None) is not None)
    np.testing.assert_allclose(actor.mapper.scalar_range, (-3.0, 3.0), rtol=0, atol=1e-12)
    pl = viz.show_mesh(SQ_V, SQ_F, scalars=[5.0, 5, 5, 5], show=False, off_screen=True)  # constant
    assert viz.screenshot(pl).std() > 1.0


def test_show_meshes_side_by_side_with_linked_cameras():
    V, F = _icosphere(1)
    pl = viz.show_meshes(
        [(V, F), (V, F, V[:, 0]), {"V": V, "F": F, "scalars": V[:, 1], "symmetric": True}],
        titles=["plain", "x", "y"],
        show=False,
        off_screen=True,
    )
    assert pl.shape == (1, 3)
    assert pl.renderers[0].camera is pl.renderers[1].camera is pl.renderers[2].camera
    img = viz.screenshot(pl)
    assert img.shape == (400, 1200, 3) and img.std() > 20.0


def test_show_curve_3d_renders_helix_with_frame():
    t = np.linspace(0, 4 * np.pi, 80)
    P = np.column_stack([np.cos(t), np.sin(t), 0.2 * t])
    T = np.gradient(P, axis=0)
    T /= np.linalg.norm(T, axis=1, keepdims=True)
    pl = viz.show_curve_3d(
        P, values=t, vectors={"T": T}, tube_radius=0.03, show=False, off_screen=True
    )
    assert viz.screenshot(pl).std() > 10.0

    def arrow_points(every):
        pl = viz.show_curve_3d(
            P, vectors={"T": T}, every=every, show=False, off_screen=True, camera_position="xy"
        )
        return sum(
            a.mapper.dataset.n_points
            for a in pl.actors.values()
            if a.mapper.dataset.n_points != len(P)
        )

    assert arrow_points(1) == 10 * arrow_points(10)  # 80 arrows, then 8
    with pytest.raises(DDGInputError, match="every"):
        viz.show_curve_3d(P, vectors=T, every=0, show=False, off_screen=True)
    with pytest.raises(DDGInputError, match="one row per point"):
        viz.show_curve_3d(P, vectors=T[:5], show=False, off_screen=True)
    with pytest.raises(DDGInputError, match="values"):
        viz.show_curve_3d(P, values=t[:5], show=False, off_screen=True)


def test_checkerboard_texture_renders_two_colours():
    V, F = _icosphere(2)
    UV = V[:, :2]
    pl = viz.checkerboard_texture_plot(V, F, UV, n_checks=6, show=False, off_screen=True)
    img = viz.screenshot(pl)
    assert img.std() > 20.0
    blue = (img[..., 2].astype(int) - img[..., 0].astype(int)) > 60
    assert blue.mean() > 0.02, "no checker squares visible"
    with pytest.raises(DDGInputError, match="one row per vertex"):
        viz.checkerboard_texture_plot(V, F, UV[:-1], show=False, off_screen=True)
    with pytest.raises(DDGInputError, match="n_checks"):
        viz.checkerboard_texture_plot(V, F, UV, n_checks=0, show=False, off_screen=True)


# ------------------------------------------------------------------ error paths of show_mesh
def test_wrong_length_scalars_name_both_expected_lengths():
    with pytest.raises(DDGInputError, match=r"\(4,\).*\(2,\).*\(3,\)"):
        viz.show_mesh(SQ_V, SQ_F, scalars=[1.0, 2, 3], show=False, off_screen=True)
    with pytest.raises(DDGInputError, match="association='cell'.*\\(2,\\)"):
        viz.show_mesh(SQ_V, SQ_F, scalars=[1.0, 2, 3, 4], association="cell", show=False)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"scalars": [1.0, np.nan, 0, 0]}, "NaN"),
        ({"scalars": np.zeros((4, 2))}, "1D"),
        ({"scalars": ["a", "b", "c", "d"]}, "real numbers"),
        ({"scalars": [1.0, 2, 3, 4], "association": "edge"}, "association"),
        ({"scalars": [1.0, 2, 3, 4], "clim": (1, 0)}, "clim"),
        ({"vectors": np.zeros((3, 3))}, "one row per vertex"),
        ({"vectors": np.zeros((4, 2))}, "vectors"),
    ],
)
def test_show_mesh_error_paths(kwargs, match):
    with pytest.raises(DDGInputError, match=match):
        viz.show_mesh(SQ_V, SQ_F, show=False, off_screen=True, **kwargs)


def test_show_meshes_error_paths():
    with pytest.raises(DDGInputError, match="non-empty"):
        viz.show_meshes([], show=False)
    with pytest.raises(DDGInputError, match="views"):
        viz.show_meshes([(SQ_V, SQ_F)] * 3, shape=(1, 2), show=False)
    with pytest.raises(DDGInputError, match="'V' and 'F'"):
        viz.show_meshes([{"V": SQ_V}], show=False)
    with pytest.raises(DDGInputError, match="titles"):
        viz.show_meshes([(SQ_V, SQ_F)], titles=["a", "b"], show=False)
    with pytest.raises(DDGInputError, match=r"meshes\[0\]"):
        viz.show_meshes([SQ_V], show=False)


# ------------------------------------------------------------------ fitted orders
@pytest.mark.parametrize("p", [0.5, 1.0, 2.0, 3.0, -1.0])
def test_fitted_order_exact_on_power_laws(p):
    h = 2.0 ** -np.arange(2, 9)
    for C in (1e-3, 1.0, 42.0):
        np.testing.assert_allclose(viz.fitted_order(h, C * h**p), p, rtol=0, atol=1e-12)


def test_fitted_order_is_least_squares_slope():
    rng = np.random.default_rng(0)
    h = np.sort(rng.uniform(1e-3, 1e-1, 12))
    err = 5.0 * h**2 * np.exp(rng.normal(0.0, 0.1, h.size))
    slope = np.polyfit(np.log(h), np.log(err), 1)[0]
    np.testing.assert_allclose(viz.fitted_order(h, err), slope, rtol=0, atol=1e-12)
    # two points: the exact slope between them; order of samples does not matter
    np.testing.assert_allclose(viz.fitted_order([0.2, 0.1], [4.0, 1.0]), 2.0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(
        viz.fitted_order(h[::-1], err[::-1]), viz.fitted_order(h, err), rtol=0, atol=1e-12
    )


@pytest.mark.parametrize(
    ("h", "err", "match"),
    [
        ([0.1, 0.05], [1e-2, 0.0], "positive"),
        ([0.1, -0.05], [1e-2, 1e-3], "positive"),
        ([0.1, 0.05], [1e-2, np.nan], "NaN"),
        ([0.1, 0.05, 0.025], [1e-2, 1e-3], "same length"),
        ([0.1], [1e-2], "at least 2"),
        ([0.1, 0.1], [1e-2, 1e-3], "different"),
        ([[0.1, 0.05]], [1e-2, 1e-3], "1D"),
    ],
)
def test_fitted_order_error_paths(h, err, match):
    with pytest.raises(DDGInputError, match=match):
        viz.fitted_order(h, err)


def test_convergence_plot_legend_and_orders():
    h = np.array([0.2, 0.1, 0.05, 0.025])
    ax, orders = viz.convergence_plot(
        h, {"first": 3 * h, "second": 0.5 * h**2}, reference_orders=(1, 2), ylabel="|κ − 1|"
    )
    np.testing.assert_allclose([orders["first"], orders["second"]], [1.0, 2.0], rtol=0, atol=1e-12)
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "first (order 1.00)" in texts and "second (order 2.00)" in texts
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert ax.get_ylabel() == "|κ − 1|"
    with pytest.raises(DDGInputError, match="dict"):
        viz.convergence_plot(h, [3 * h])
    with pytest.raises(DDGInputError, match=r"errors\['a'\].*one entry per mesh size"):
        viz.convergence_plot(h, {"a": h[:2]})


def test_convergence_plot_reference_slopes_apart_and_no_colliding_minor_labels():
    from matplotlib.ticker import NullFormatter

    h = np.array([0.8, 0.4, 0.2, 0.1, 0.05, 0.025])  # 1.5 decades around 10^-1
    ax, _ = viz.convergence_plot(h, {"a": h**2}, reference_orders=(2, 4))
    refs = [line for line in ax.get_lines() if line.get_label().startswith("$h^")]
    assert len({line.get_linestyle() for line in refs}) == 2, "two slopes, two dash patterns"
    assert isinstance(ax.xaxis.get_minor_formatter(), NullFormatter)
    short = np.array([0.08, 0.06, 0.04, 0.03])  # no power of ten inside: keep the minor labels
    ax2, _ = viz.convergence_plot(short, {"a": short**2})
    assert not isinstance(ax2.xaxis.get_minor_formatter(), NullFormatter)


def test_colour_bar_title_stands_off_the_bar():
    pl = viz.show_mesh(TET_V, TET_F, scalars=[0, 1, 2, 3], scalar_bar_title="K", show=False)
    assert pl.scalar_bars["K"].GetVerticalTitleSeparation() >= 6  # "K" over "3" reads "K3"
    P = np.column_stack([np.cos(np.arange(8)), np.sin(np.arange(8)), np.arange(8)])
    pl = viz.show_curve_3d(P, values=np.arange(8.0), scalar_bar_title="tau", show=False)
    assert pl.scalar_bars["tau"].GetVerticalTitleSeparation() >= 6


def test_trame_views_open_with_the_toolbar_folded(monkeypatch):
    trame_pyvista = pytest.importorskip("trame_pyvista")
    seen = []
    monkeypatch.setattr(trame_pyvista, "show_trame", lambda plotter, **kw: seen.append(kw))
    try:
        assert viz.setup_notebook("trame") == "trame"
        handlers = {r.name: r.handler for r in pv.registered_jupyter_backends()}
        handlers["trame"]("a plotter")
        handlers["trame"]("a plotter", collapse_menu=False)  # a caller can still unfold it
        assert seen == [
            {"mode": "trame", "collapse_menu": True},
            {"mode": "trame", "collapse_menu": False},
        ]
    finally:
        monkeypatch.undo()
        viz.setup_notebook("trame")  # register the real show_trame again
        viz.setup_notebook("static")  # and leave the static backend for the other tests


# ------------------------------------------------------------------ matplotlib curves and UV maps
def test_plot_curve_half_edges_per_vertex():
    t = np.linspace(0, 2 * np.pi, 10, endpoint=False)
    P = np.column_stack([np.cos(t), np.sin(t)])
    ax = viz.plot_curve(P, values=np.arange(10.0))
    (lc,) = ax.collections
    assert len(lc.get_segments()) == 20  # two half-edges per vertex on a closed curve
    np.testing.assert_array_equal(np.sort(lc.get_array()), np.sort(np.repeat(np.arange(10.0), 2)))
    ax = viz.plot_curve(P, values=np.arange(10.0), closed=False, colorbar=False)
    assert len(ax.collections[0].get_segments()) == 18
    ax = viz.plot_curve(P, closed=True)
    np.testing.assert_allclose(ax.lines[0].get_xydata()[-1], P[0])  # joined back to the start


def test_plot_curve_error_paths():
    P = np.zeros((5, 2))
    P[:, 0] = np.arange(5)
    with pytest.raises(DDGInputError, match="values"):
        viz.plot_curve(P, values=np.ones(4))
    with pytest.raises(DDGInputError, match="P"):
        viz.plot_curve(np.ones((5, 4)))
    with pytest.raises(DDGInputError, match="at least 2"):
        viz.plot_curve([[0.0, 0.0]])


def test_plot_uv_highlights_flipped_faces():
    UV = np.array([[0.0, 0], [1, 0], [0, 1], [1, 1], [2, 0.5]])
    F = np.array([[0, 1, 2], [1, 3, 2], [1, 4, 3], [1, 3, 4]])  # the last one is clockwise
    ax = viz.plot_uv(UV, F)
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["1 flipped face(s)"]
    ax = viz.plot_uv(UV, F[:3])
    assert ax.get_legend() is None
    ax = viz.plot_uv(UV, F, flipped=False)
    assert ax.get_legend() is None
    ax = viz.plot_uv(UV, F, flipped=np.array([True, True, False, False]))
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["2 flipped face(s)"]


def test_plot_uv_error_paths():
    UV = np.array([[0.0, 0], [1, 0], [0, 1]])
    with pytest.raises(DDGInputError, match="flipped"):
        viz.plot_uv(UV, [[0, 1, 2]], flipped=np.array([1, 0]))
    with pytest.raises(DDGInputError, match="UV"):
        viz.plot_uv(np.zeros((3, 3)), [[0, 1, 2]])
    with pytest.raises(DDGInputError, match="vertex index 3"):
        viz.plot_uv(UV, [[0, 1, 3]])


# ------------------------------------------------------------------ parametric surfaces
def _torus_fn(R=2.0, r=0.5):
    def x(u, v):
        return np.stack(
            [(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1
        )

    return x


def test_parametric_mesh_grid_and_orientation():
    x = _torus_fn()
    V, F, U, W = viz.parametric_mesh(x, n=(24, 12), domain=((0, 2 * np.pi), (0, 2 * np.pi)))
    assert V.shape == (25 * 13, 3) and F.shape == (2 * 24 * 12, 3) and F.dtype == np.int64
    np.testing.assert_allclose(V, x(U, W), atol=1e-15)
    # faces follow x_u × x_v, which points outward on this torus: away from the tube's core circle
    c = V[F].mean(axis=1)
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    rho = np.hypot(c[:, 0], c[:, 1])
    core = np.column_stack([2.0 * c[:, 0] / rho, 2.0 * c[:, 1] / rho, np.zeros(len(c))])
    assert np.all(np.einsum("ij,ij->i", n, c - core) > 0)
    # total area of the drawing mesh approaches 4π²Rr
    area = 0.5 * np.linalg.norm(n, axis=1).sum()
    np.testing.assert_allclose(area, 4 * np.pi**2 * 2.0 * 0.5, rtol=2e-2)


def test_parametric_mesh_uses_surface_domain_and_rejects_bad_input():
    x = _torus_fn()
    with pytest.raises(DDGInputError, match="domain is needed"):
        viz.parametric_mesh(x)
    x.domain = ((0.0, 1.0), (0.0, 1.0))
    V, F, U, W = viz.parametric_mesh(x, n=3)
    assert U.max() == 1.0 and W.max() == 1.0 and V.shape == (16, 3)
    with pytest.raises(DDGInputError, match="domain"):
        viz.parametric_mesh(x, domain=((1, 0), (0, 1)))
    with pytest.raises(DDGInputError, match="n_u"):
        viz.parametric_mesh(x, n=(0, 4))
    with pytest.raises(DDGInputError, match="n should be"):
        viz.parametric_mesh(x, n="many")
    with pytest.raises(DDGInputError, match="callable"):
        viz.parametric_mesh(np.zeros(3), domain=((0, 1), (0, 1)))


def test_show_surface_coloured_by_a_function_of_the_parameters():
    x = _torus_fn()
    dom = ((0, 2 * np.pi), (0, 2 * np.pi))
    pl = viz.show_surface(
        x,
        lambda u, v: np.cos(v),
        domain=dom,
        n=(32, 16),
        show=False,
        off_screen=True,
        symmetric=True,
        title="cos v",
    )
    assert viz.screenshot(pl).std() > 20.0
    assert _mesh_actor_association(pl, "cos v") == "point"
    pl = viz.show_surface(x, 1.0, domain=dom, n=8, show=False, off_screen=True)  # a constant
    with pytest.raises(DDGInputError, match="one value per vertex"):
        viz.show_surface(x, np.ones(5), domain=dom, n=8, show=False, off_screen=True)
