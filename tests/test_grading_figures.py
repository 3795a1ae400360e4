"""Pictures in the grading feedback: shown on a wrong result, never changing the verdict."""

import builtins
import io
import re

import numpy as np
import pytest

from ddglib.course import figures as GF
from ddglib.course import grading as G
from ddglib.shapes import icosphere
from ddglib.validation import DDGInputError

pytest.importorskip("pyvista")


@pytest.fixture(scope="module")
def sphere():
    return icosphere(2)


@pytest.fixture
def shown(monkeypatch):
    """Collect the PNGs that would be displayed in the notebook."""
    images = []

    def fake_display(png):
        images.append(png)
        return True

    monkeypatch.setattr(GF, "_display_png", fake_display)
    return images


def _pixels(png: bytes) -> np.ndarray:
    import matplotlib.image

    return matplotlib.image.imread(io.BytesIO(png), format="png")


def _message(fn) -> str:
    with pytest.raises(G.GradingError) as info:
        fn()
    return str(info.value)


def _without_location(message: str) -> str:
    """The verdict without the position of the worst vertex or face, which geometry= adds."""
    message = re.sub(r" \(the vertex at \([^)]*\)\)", "", message)
    return re.sub(r" \(the face with corners (\([^)]*\)(, )?)+\)", "", message)


def _wrong_normals(V):
    N = V / np.linalg.norm(V, axis=1, keepdims=True)
    W = N.copy()
    W[: len(W) // 3] *= 0.5
    return W, N


def test_error_values_per_vertex_and_per_face(sphere):
    V, F = sphere
    err, where = GF.error_values(V, F, np.ones((len(V), 3)), np.zeros((len(V), 3)))
    np.testing.assert_allclose(err, np.sqrt(3.0), rtol=1e-12)
    assert where == "point"
    err, where = GF.error_values(V, F, np.full(len(F), 2.0), np.ones(len(F)))
    np.testing.assert_allclose(err, 1.0, rtol=1e-12)
    assert where == "cell"
    with pytest.raises(DDGInputError, match="one row per vertex"):
        GF.error_values(V, F, np.ones(7), np.ones(7))


def test_wrong_result_shows_an_image_and_the_same_message(sphere, shown):
    V, F = sphere
    got, expected = _wrong_normals(V)
    plain = _message(lambda: G.check_array(got, expected, what="vertex_normals", mesh="a sphere"))
    assert not shown
    with_image = _message(
        lambda: G.check_array(
            got, expected, what="vertex_normals", mesh="a sphere", geometry=(V, F)
        )
    )
    assert _without_location(with_image) == plain
    assert "(the vertex at (" in with_image  # where the worst vertex is
    assert len(shown) == 1
    img = _pixels(shown[0])
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
    assert float(img[..., :3].std()) > 0.05  # not a blank image


def test_per_face_error_image(sphere, shown):
    V, F = sphere
    expected = np.arange(len(F), dtype=np.float64)
    got = expected.copy()
    got[::5] += 1.0
    _message(lambda: G.check_array(got, expected, what="face_areas", geometry=(V, F)))
    assert len(shown) == 1 and float(_pixels(shown[0])[..., :3].std()) > 0.05


def test_parametrization_shows_flipped_faces(shown):
    from ddglib.shapes import disk

    V, F = disk(n_rings=4, n_around=12)
    expected = V[:, :2].copy()
    got = expected.copy()
    got[0] += [0.9, 0.0]  # drags the centre across its ring: flips triangles
    _message(
        lambda: G.check_array(got, expected, what="tutte_embedding", geometry=(V, F), uv_faces=F)
    )
    assert len(shown) == 2  # the error on the mesh, and the map with its flipped faces
    assert all(float(_pixels(p)[..., :3].std()) > 0.05 for p in shown)


def test_correct_result_shows_no_image(sphere, shown):
    V, F = sphere
    _, expected = _wrong_normals(V)
    G.check_array(expected.copy(), expected, what="vertex_normals", geometry=(V, F))
    assert not shown


def test_shape_mistake_shows_no_image(sphere, shown):
    V, F = sphere
    _, expected = _wrong_normals(V)
    msg = _message(lambda: G.check_array(expected.T, expected, what="n", geometry=(V, F)))
    assert "transposed" in msg
    assert not shown


def test_render_failure_keeps_the_verdict(sphere, shown, monkeypatch):
    V, F = sphere
    got, expected = _wrong_normals(V)
    plain = _message(lambda: G.check_array(got, expected, what="vertex_normals"))
    real_import = builtins.__import__

    def no_pyvista(name, *args, **kwargs):
        if name == "pyvista" or name.startswith("pyvista."):
            raise ImportError("No module named 'pyvista'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pyvista)
    msg = _message(lambda: G.check_array(got, expected, what="vertex_normals", geometry=(V, F)))
    assert _without_location(msg) == plain
    assert not shown


def test_display_failure_keeps_the_verdict(sphere, monkeypatch):
    V, F = sphere
    got, expected = _wrong_normals(V)
    plain = _message(lambda: G.check_array(got, expected, what="vertex_normals"))

    def broken(png):
        raise RuntimeError("no display")

    monkeypatch.setattr(GF, "_display_png", broken)
    msg = _message(lambda: G.check_array(got, expected, what="vertex_normals", geometry=(V, F)))
    assert _without_location(msg) == plain
    assert GF.show_error_figure(V, F, got, expected, title="x") is False


def test_bad_geometry_keeps_the_verdict(shown):
    got, expected = np.zeros(4), np.ones(4)
    plain = _message(lambda: G.check_array(got, expected, what="f"))
    msg = _message(lambda: G.check_array(got, expected, what="f", geometry=("no", "mesh")))
    assert msg == plain and not shown


def test_compare_forwards_geometry(sphere, shown):
    V, F = sphere
    ns = {"face_areas": lambda V, F: np.ones(len(F))}
    import ddglib

    expected = ddglib.face_areas(V, F)
    with pytest.raises(G.GradingError) as info:
        G._compare_value(
            ns["face_areas"](V, F),
            expected,
            what="face_areas",
            mesh=None,
            rtol=1e-7,
            atol=1e-10,
            sign=None,
            item=None,
            geometry=(V, F),
        )
    assert "wrong values" in str(info.value)
    assert len(shown) == 1


# ---------------------------------------------------------------------------------------------
# "see your result": the student's result next to the expected one
# ---------------------------------------------------------------------------------------------


def test_compare_on_mesh_draws_three_linked_views(sphere, capsys):
    V, F = sphere
    expected = V[:, 2].copy()  # changes sign: a diverging scale centred at 0
    got = expected * 0.8
    pl = GF.compare_on_mesh(
        V, F, got, expected, title="z on a sphere", scalar_bar_title="z", show=False
    )
    try:
        assert pl.shape == (1, 3)
        img = pl.screenshot(return_img=True)
        assert img.shape[1] > 3 * img.shape[0] // 2 and float(img[..., :3].std()) > 5
    finally:
        pl.close()
    assert "z on a sphere" in capsys.readouterr().out


def test_compare_on_mesh_says_why_it_cannot_draw(sphere, capsys):
    V, F = sphere
    assert GF.compare_on_mesh(V, F, np.zeros(3), np.zeros(len(V)), title="H", show=False) is None
    assert "your result has shape (3,), the expected one" in capsys.readouterr().out
    assert GF.compare_on_mesh(V, F, "no", np.zeros(len(V)), title="H", show=False) is None
    assert "not an array of numbers" in capsys.readouterr().out
    got = np.zeros(len(V))
    got[0] = np.nan
    pl = GF.compare_on_mesh(V, F, got, np.zeros(len(V)), title="H", show=False)
    pl.close()
    assert "1 of your values are NaN or infinite" in capsys.readouterr().out


def test_compare_maps_marks_flipped_and_mirrored_maps():
    from ddglib.parametrization import harmonic_fold_example, harmonic_map, tutte_embedding

    V, F = harmonic_fold_example()
    fig = GF.compare_maps(
        F, tutte_embedding(V, F) * [1, -1], harmonic_map(V, F), title="maps", show=False
    )
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[0] == "yours: 0 flipped, mirrored (clockwise)"
    assert titles[1] == "expected (ddglib): 1 flipped (red)"
    assert all(ax.get_legend() is None for ax in fig.axes)
    assert "largest distance between yours and expected" in fig._suptitle.get_text()
    assert (
        GF.compare_maps(F, np.zeros((2, 2)), harmonic_map(V, F), title="maps", show=False) is None
    )
