"""Every error path of ddglib.validation: the message names the argument and what was received."""

import numpy as np
import pytest

from ddglib.validation import (
    DDGInputError,
    as_faces,
    as_mesh,
    as_points,
    as_positive_int,
    as_positive_values,
    as_vertex_values,
    as_vertices,
    broadcast_to_shape,
    broadcast_together,
    check_choice,
)

TRI_V = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
TRI_F = [[0, 1, 2]]


def test_error_is_a_value_error():
    assert issubclass(DDGInputError, ValueError)


def test_lists_are_accepted_and_converted():
    V, F = as_mesh(TRI_V, TRI_F)
    assert V.dtype == np.float64 and V.shape == (3, 3) and V.flags.c_contiguous
    assert F.dtype == np.int64 and F.shape == (1, 3)


def test_integral_float_faces_are_accepted():
    assert as_faces(np.array([[0.0, 1.0, 2.0]]), 3).dtype == np.int64


@pytest.mark.parametrize(
    "V, match",
    [
        (np.zeros((3, 2)), r"V should have shape \(n, 3\), got shape \(3, 2\)"),
        (np.zeros(9), r"V should have shape \(n, 3\), got shape \(9,\)"),
        (np.zeros((0, 3)), "V is empty"),
        ([[0, 0, 0], [1, 1]], "could not be read"),
        (np.array([["a", "b", "c"]]), "real numbers"),
        ([[0, 0, 0], [np.nan, 0, 0]], r"NaN or inf; first is row 1"),
        ([[0, 0, np.inf]], "NaN or inf"),
        (None, "V is None"),
    ],
)
def test_bad_vertices(V, match):
    with pytest.raises(DDGInputError, match=match):
        as_vertices(V)


@pytest.mark.parametrize(
    "F, match",
    [
        ([[0, 1]], r"F should have shape \(m, 3\)"),
        (np.zeros((0, 3), dtype=int), "F is empty"),
        ([[0, 1, 3]], r"vertex index 3, but V has only 3 vertices"),
        ([[0, -1, 2]], "negative vertex index -1"),
        ([[0.5, 1, 2]], "non-integer"),
        (np.array([[True, False, True]]), "integer vertex indices, got dtype bool"),
        ([[0, 0, 1]], "degenerate face"),
    ],
)
def test_bad_faces(F, match):
    with pytest.raises(DDGInputError, match=match):
        as_faces(F, 3)


def test_zero_area_face_rejected_only_when_asked():
    V = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    as_mesh(V, TRI_F)
    with pytest.raises(DDGInputError, match="zero area"):
        as_mesh(V, TRI_F, nondegenerate=True)


def test_points_and_values():
    assert as_points([[0, 0], [1, 0]]).shape == (2, 2)
    with pytest.raises(DDGInputError, match="at least 3 points"):
        as_points([[0, 0], [1, 0]], min_points=3)
    with pytest.raises(DDGInputError, match=r"one row per vertex"):
        as_vertex_values(np.zeros(4), 3)
    with pytest.raises(DDGInputError, match="NaN"):
        as_vertex_values([0.0, np.nan, 1.0], 3)


def test_positive_values():
    np.testing.assert_array_equal(as_positive_values([1, 2.5], "h"), [1.0, 2.5])
    with pytest.raises(DDGInputError, match=r"h should be positive \(a fit\); entry 1 is -2.0"):
        as_positive_values([1.0, -2.0], "h", " (a fit)")
    with pytest.raises(DDGInputError, match=r"h should be a 1D array .* shape \(1, 2\)"):
        as_positive_values([[1.0, 2.0]], "h")
    with pytest.raises(DDGInputError, match="h should be a 1D array .* dtype <U3"):
        as_positive_values("abc", "h")
    with pytest.raises(DDGInputError, match="h has NaN or inf"):
        as_positive_values([1.0, np.inf], "h")


def test_broadcasting_names_the_arrays_and_their_shapes():
    a, b = broadcast_together({"u": np.zeros((2, 1)), "v": np.zeros(3)})
    assert a.shape == b.shape == (2, 3)
    with pytest.raises(
        DDGInputError,
        match=r"^a, b and c could not be broadcast together: shapes \(2,\), \(3,\) and \(\) are",
    ):
        broadcast_together({"a": np.zeros(2), "b": np.zeros(3), "c": np.float64(1.0)})
    assert broadcast_to_shape(np.ones(2), (3, 2), "d", "the shape of u").shape == (3, 2)
    with pytest.raises(
        DDGInputError, match=r"^d of shape \(3,\) does not broadcast to the shape of u, \(4,\)$"
    ):
        broadcast_to_shape(np.ones(3), (4,), "d", "the shape of u")


def test_choices_and_integers():
    assert check_choice("area", "weighting", ("uniform", "area")) == "area"
    expected = "weighting must be one of 'uniform', 'area'; got 'cot'"
    with pytest.raises(DDGInputError, match=expected):
        check_choice("cot", "weighting", ("uniform", "area"))
    assert as_positive_int(np.int64(3), "n") == 3
    for bad in (True, 2.0, 0, "3"):
        with pytest.raises(DDGInputError, match="n should be an integer"):
            as_positive_int(bad, "n")
