"""ddglib.grading: the verdicts the exercise tests give, and the traps for library calls.

The student's functions are looked up by name in the caller's globals, as in a notebook, so the
tests below put them into this module's globals with ``monkeypatch.setitem(globals(), ...)``.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
import scipy.sparse as sp

import ddglib
from ddglib import grading as G

V_TET = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
F_TET = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def _msg(excinfo) -> str:
    return str(excinfo.value)


# ---------------------------------------------------------------------------------------------
# check_array
# ---------------------------------------------------------------------------------------------


def test_check_array_passes_within_tolerance():
    G.check_array(np.array([1.0, 2.0 + 1e-12]), np.array([1.0, 2.0]), what="f", rtol=1e-9)


def test_check_array_values_message_names_everything():
    with pytest.raises(G.GradingError) as e:
        G.check_array(
            np.array([1.0, 2.0, 3.5]),
            np.array([1.0, 2.0, 3.0]),
            what="angle_defect",
            mesh="a tetrahedron",
            item="vertex",
        )
    m = _msg(e)
    assert m.startswith("angle_defect on a tetrahedron: wrong values.")
    assert "Largest error 0.5 at vertex 2" in m and "expected 3, got 3.5" in m
    assert "1 of 3 entries" in m


def test_check_array_names_a_constant_factor_and_a_flipped_sign():
    e = np.array([1.0, -2.0, 0.5])
    with pytest.raises(G.GradingError, match="2 times the expected one"):
        G.check_array(2 * e, e, what="f")
    with pytest.raises(G.GradingError, match="opposite sign"):
        G.check_array(-e, e, what="f")


def test_check_array_shape_mistake_is_reported_as_such():
    with pytest.raises(G.GradingError) as e:
        G.check_array(np.zeros((4, 1)), np.zeros(4), what="f", mesh="m", item="vertex")
    m = _msg(e)
    assert "shape mistake: expected shape (4,) (one per vertex), got (4, 1)" in m
    assert "wrong values" not in m
    with pytest.raises(G.GradingError, match="looks transposed"):
        G.check_array(np.zeros((3, 5)), np.zeros((5, 3)), what="f")


def test_check_array_dtype_mistake_is_reported_as_such():
    with pytest.raises(G.GradingError, match="dtype mistake: expected floating-point values"):
        G.check_array(np.array([1, 2]), np.array([1.0, 2.0]), what="f")
    with pytest.raises(G.GradingError, match="dtype mistake: expected float64, got float32"):
        G.check_array(np.array([1, 2], dtype=np.float32), np.array([1.0, 2.0]), what="f")


def test_check_array_type_mistakes():
    with pytest.raises(G.GradingError, match="returned None"):
        G.check_array(None, np.zeros(2), what="f")
    with pytest.raises(G.GradingError, match="got a Python list"):
        G.check_array([0.0, 0.0], np.zeros(2), what="f")
    with pytest.raises(G.GradingError, match="got a sparse"):
        G.check_array(sp.eye(2), np.eye(2), what="f")


def test_check_array_reports_nan():
    with pytest.raises(G.GradingError, match="NaN or infinite; the first is at vertex 1"):
        G.check_array(np.array([1.0, np.nan]), np.array([1.0, 2.0]), what="f", item="vertex")


def test_check_array_up_to_sign():
    N = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    G.check_array(-N, N, what="normals", sign="global")
    G.check_array(N * [[1], [-1]], N, what="directions", sign="rows")
    with pytest.raises(G.GradingError, match="up to a global sign"):
        G.check_array(N * [[1], [-1]], N, what="normals", sign="global")
    with pytest.raises(G.GradingError, match="each row compared up to sign"):
        G.check_array(N * 2, N, what="directions", sign="rows")


def test_check_array_says_when_unit_vectors_are_not_normalized():
    N = np.array([[0.0, 0.0, 1.0], [0.6, 0.8, 0.0]])
    with pytest.raises(G.GradingError, match="not normalized"):
        G.check_array(N * [[2.0], [0.5]], N, what="vertex_normals", item="vertex")


# ---------------------------------------------------------------------------------------------
# sparse, scalar, integer
# ---------------------------------------------------------------------------------------------


def test_check_sparse():
    L = sp.csr_matrix(np.array([[-2.0, 2.0], [2.0, -2.0]]))
    G.check_sparse(L.tocoo(), L, what="L")
    with pytest.raises(G.GradingError, match="got a dense numpy array"):
        G.check_sparse(L.toarray(), L, what="L")
    G.check_sparse(L.toarray(), L, what="L", allow_dense=True)
    with pytest.raises(G.GradingError, match="shape mistake: expected a 2 x 2 matrix, got 3 x 3"):
        G.check_sparse(sp.eye(3), L, what="L")
    with pytest.raises(G.GradingError) as e:
        G.check_sparse(L * 0.5, L, what="cotan_laplacian", mesh="a tetrahedron")
    m = _msg(e)
    assert "wrong entries. Largest error 1 at row 0, column 0 (diagonal; expected -2, got -1)" in m
    assert "0.5 = 1/2 times the expected one (a missing factor 2?)" in m
    with pytest.raises(G.GradingError, match="dtype mistake"):
        G.check_sparse(sp.csr_matrix(np.array([[1, 0], [0, 1]])), L, what="L")


def test_check_scalar_and_integer():
    G.check_scalar(np.float64(2.0), 2.0, what="area")
    G.check_scalar(np.array([2.0]), 2.0, what="area")
    with pytest.raises(G.GradingError, match="expected 2, got -2 .* The sign is flipped"):
        G.check_scalar(-2.0, 2.0, what="area")
    with pytest.raises(G.GradingError, match="expected a single number, got an array of shape"):
        G.check_scalar(np.zeros(3), 2.0, what="area")
    G.check_integer(np.int64(2), 2, what="chi")
    with pytest.raises(G.GradingError, match="type mistake: expected an int, got the float 2.0"):
        G.check_integer(2.0, 2, what="chi")
    with pytest.raises(G.GradingError, match="expected 2, got 0"):
        G.check_integer(0, 2, what="chi")
    with pytest.raises(G.GradingError, match="got the boolean"):
        G.check_integer(True, 1, what="chi")


def test_check_true():
    G.check_true(True, "never shown")
    with pytest.raises(G.GradingError, match="^f on m: L @ 1 is not zero$"):
        G.check_true(False, "L @ 1 is not zero", what="f", mesh="m")


# ---------------------------------------------------------------------------------------------
# call and compare: the student's function
# ---------------------------------------------------------------------------------------------


def _student_face_areas(V, F):
    V, F = np.asarray(V), np.asarray(F)
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)


def test_compare_passes_a_correct_function(monkeypatch):
    monkeypatch.setitem(globals(), "face_areas", _student_face_areas)
    assert G.compare("face_areas", V_TET, F_TET, mesh="a tetrahedron") is None
    got = G.call("face_areas", V_TET, F_TET, mesh="a tetrahedron")
    np.testing.assert_allclose(got, ddglib.face_areas(V_TET, F_TET), rtol=1e-12)


def test_missing_function_and_library_function_are_named(monkeypatch):
    with pytest.raises(G.GradingError, match="no function named 'no_such_function' is defined"):
        G.call("no_such_function", 1)
    monkeypatch.setitem(globals(), "face_areas", ddglib.face_areas)
    with pytest.raises(G.GradingError, match="is the library's own function"):
        G.call("face_areas", V_TET, F_TET)
    monkeypatch.setitem(globals(), "face_areas", 3)
    with pytest.raises(G.GradingError, match="should be a function"):
        G.call("face_areas", V_TET, F_TET)


@pytest.mark.parametrize("how", ["package", "module", "alias", "partial", "caught"])
def test_a_function_that_only_calls_the_library_fails(monkeypatch, how):
    from ddglib import face_areas as alias
    from ddglib import operators

    bound = functools.partial(ddglib.face_areas)

    def cheat(V, F):
        if how == "package":
            return ddglib.face_areas(V, F)
        if how == "module":
            return operators.face_areas(V, F)
        if how == "alias":
            return alias(V, F)
        if how == "partial":
            return bound(V, F)
        try:
            return ddglib.face_areas(V, F)
        except Exception:  # a student hiding the trap: still caught
            return _student_face_areas(V, F)

    monkeypatch.setitem(globals(), "face_areas", cheat)
    with pytest.raises(G.GradingError) as e:
        G.compare("face_areas", V_TET, F_TET, mesh="a tetrahedron")
    assert "face_areas on a tetrahedron calls ddglib.face_areas" in _msg(e)
    # the traps are gone afterwards
    np.testing.assert_allclose(ddglib.face_areas(V_TET, F_TET), _student_face_areas(V_TET, F_TET))
    np.testing.assert_allclose(alias(V_TET, F_TET), _student_face_areas(V_TET, F_TET))


def test_a_function_that_calls_libigl_instead_fails(monkeypatch):
    igl = pytest.importorskip("igl")

    def cheat(V, F):
        return igl.cotmatrix(V, F)

    monkeypatch.setitem(globals(), "cotan_laplacian", cheat)
    with pytest.raises(G.GradingError, match="calls igl.cotmatrix"):
        G.compare("cotan_laplacian", V_TET, F_TET, mesh="a tetrahedron")
    assert igl.cotmatrix(V_TET, F_TET).shape == (4, 4)


def test_threads_without_traps_leave_the_library_alone(monkeypatch):
    """The regrade's threads call student functions with traps off; no code object is swapped."""
    import threading

    original = ddglib.face_areas.__code__
    seen = []

    def proxy(V, F):  # the regrade's stand-in: the real work happens in another process
        seen.append(ddglib.face_areas.__code__ is original)
        return ddglib.face_areas(V, F)

    monkeypatch.setitem(globals(), "face_areas", proxy)

    def regrade():
        with G._without_traps():
            for _ in range(50):
                G.compare("face_areas", V_TET, F_TET)

    threads = [threading.Thread(target=regrade) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert seen and all(seen)
    assert ddglib.face_areas.__code__ is original
    with pytest.raises(G.GradingError, match="calls ddglib.face_areas"):  # traps on again
        G.compare("face_areas", V_TET, F_TET)


def test_other_library_functions_stay_usable(monkeypatch):
    def uses_library_normals(V, F):
        n = ddglib.face_normals(V, F)  # allowed: it is not the function being written
        return _student_face_areas(V, F) + 0 * n[:, 0]

    monkeypatch.setitem(globals(), "face_areas", uses_library_normals)
    G.compare("face_areas", V_TET, F_TET)


def test_exceptions_name_the_line(monkeypatch):
    def broken(V, F):
        x = np.zeros(2)
        return x[5]

    monkeypatch.setitem(globals(), "face_areas", broken)
    with pytest.raises(G.GradingError) as e:
        G.call("face_areas", V_TET, F_TET, mesh="a tetrahedron")
    m = _msg(e)
    assert m.startswith("face_areas on a tetrahedron raised IndexError")
    assert "of broken: `return x[5]`" in m

    def stub(V, F):
        raise NotImplementedError()

    monkeypatch.setitem(globals(), "face_areas", stub)
    with pytest.raises(G.GradingError, match="not implemented yet"):
        G.call("face_areas", V_TET, F_TET)


def test_a_loop_that_never_ends_is_stopped_once(monkeypatch):
    def forever(V, F):
        while True:
            pass

    monkeypatch.setitem(globals(), "face_areas", forever)
    with pytest.raises(G.GradingError, match="did not finish within 0.2 s"):
        G.call("face_areas", V_TET, F_TET, time_limit=0.2)
    with pytest.raises(G.GradingError, match="not run, because face_areas did not finish"):
        G.call("face_areas", V_TET, F_TET, time_limit=0.2)


def test_inputs_are_copied(monkeypatch):
    def vandal(V, F):
        V[:] = 0.0
        return _student_face_areas(V, F)

    monkeypatch.setitem(globals(), "face_areas", vandal)
    V = V_TET.copy()
    G.call("face_areas", V, F_TET)
    np.testing.assert_array_equal(V, V_TET)


def test_compare_tuples_field_by_field(monkeypatch):
    from collections import namedtuple

    Pair = namedtuple("Pair", ["k", "d"])

    def reference(x):
        return Pair(np.array([1.0, 2.0]), np.array([[1.0, 0.0], [0.0, 1.0]]))

    monkeypatch.setattr(ddglib, "pair_for_test", reference, raising=False)

    def mine(x):
        return Pair(np.array([1.0, 2.0]), np.array([[-1.0, 0.0], [0.0, 1.0]]))

    monkeypatch.setitem(globals(), "pair_for_test", mine)
    G.compare("pair_for_test", 0, sign={"d": "rows"})
    with pytest.raises(G.GradingError, match=r"pair_for_test \(d\)"):
        G.compare("pair_for_test", 0)

    def wrong_type(x):
        return np.zeros(2)

    monkeypatch.setitem(globals(), "pair_for_test", wrong_type)
    with pytest.raises(G.GradingError, match=r"expected a tuple of 2 values \(k, d\)"):
        G.compare("pair_for_test", 0)


# ---------------------------------------------------------------------------------------------
# test inputs
# ---------------------------------------------------------------------------------------------


def test_rigid_motion_keeps_distances_and_scales():
    X = np.random.default_rng(0).normal(size=(10, 3))
    Y = G.rigid_motion(X, seed=4, scale=2.0)
    d = lambda A: np.linalg.norm(A[:, None] - A[None], axis=2)  # noqa: E731
    np.testing.assert_allclose(d(Y), 2.0 * d(X), rtol=1e-12)
    P = X[:, :2]
    Q = G.rigid_motion(P, seed=1)
    area = lambda A: np.linalg.det(np.stack([A[1] - A[0], A[2] - A[0]]))  # noqa: E731
    np.testing.assert_allclose(area(Q), area(P), rtol=1e-12)  # a rotation, not a reflection


def test_jitter_is_bounded_and_reproducible():
    V = np.random.default_rng(1).normal(size=(20, 3))
    diag = np.linalg.norm(V.max(0) - V.min(0))
    W = G.jitter(V, 0.01, seed=3)
    assert np.abs(W - V).max() <= 0.01 * diag + 1e-15
    np.testing.assert_array_equal(W, G.jitter(V, 0.01, seed=3))
