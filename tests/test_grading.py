"""ddglib.course.grading: the verdicts the exercise tests give, and the traps for library calls.

The student's functions are looked up by name in the caller's globals, as in a notebook, so the
tests below put them into this module's globals with ``monkeypatch.setitem(globals(), ...)``.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
import scipy.sparse as sp

import ddglib
from ddglib.course import grading as G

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


# ---------------------------------------------------------------------------------------------
# off limits: every function of the exercise trapped in every call, as in the regrade
# ---------------------------------------------------------------------------------------------


@pytest.fixture
def off_limits(monkeypatch):
    """Declare functions off limits for one test (the module keeps the declaration otherwise)."""
    monkeypatch.setattr(G, "_OFF_LIMITS", ())

    def declare(*names):
        G.off_limits(*names, quiet=True)

    return declare


def test_off_limits_traps_the_other_functions_of_the_exercise(monkeypatch, off_limits):
    def face_areas_via_normals(V, F):  # honest, but built on the library's face_normals
        n = ddglib.face_normals(V, F)
        return _student_face_areas(V, F) + 0 * n[:, 0]

    monkeypatch.setitem(globals(), "face_areas", face_areas_via_normals)
    G.compare("face_areas", V_TET, F_TET)  # only face_areas itself is trapped without a declaration
    off_limits("face_areas", "face_normals")
    with pytest.raises(G.GradingError) as e:
        G.compare("face_areas", V_TET, F_TET, mesh="a tetrahedron")
    m = _msg(e)
    assert m.startswith("face_areas on a tetrahedron calls ddglib.face_normals")
    assert "off limits in this exercise" in m and "call your own face_normals instead" in m
    assert m == G._reference_message("face_areas", "ddglib.face_normals", " on a tetrahedron")
    assert ddglib.face_normals(V_TET, F_TET).shape == (4, 3)  # the traps are gone afterwards


def test_off_limits_adds_libigl_equivalents_and_says_what_it_declares(capsys, monkeypatch):
    monkeypatch.setattr(G, "_OFF_LIMITS", ())
    G.off_limits("boundary_loops", "genus", "ddglib.curves._vertex_tangents")
    assert set(G._OFF_LIMITS) == {
        "ddglib.boundary_loops",
        "ddglib.genus",
        "ddglib.curves._vertex_tangents",
        "igl.boundary_loop",
        "igl.boundary_loop_all",
    }
    out = " ".join(capsys.readouterr().out.split())
    assert (
        "Off limits in this exercise, in all of your code: ddglib.boundary_loops, ddglib.genus"
        in out
    )
    assert "the private helpers ddglib.curves._vertex_tangents" in out
    assert "libigl's igl.boundary_loop, igl.boundary_loop_all" in out
    with pytest.raises(ValueError, match="function names as strings"):
        G.off_limits(ddglib.genus)


def test_declared_off_limits_reads_the_declaration_the_regrade_uses():
    source = (
        "import numpy as np\nfrom ddglib.course import grading as G\n%matplotlib inline\n"
        'G.off_limits("cotan_laplacian", "ddglib.curves._flow_velocity")\n'
        'G.forbid("ddglib.mass_matrix")\n'
    )
    assert G.declared_off_limits(source) == [
        "ddglib.cotan_laplacian",
        "ddglib.curves._flow_velocity",
        "ddglib.mass_matrix",
        "igl.cotmatrix",
        "igl.massmatrix",
    ]
    assert G.declared_off_limits("def broken(:") == []
    assert G.declared_off_limits("x = 1") == []


def test_the_regrade_blocks_what_the_notebook_declares(tmp_path):
    import nbformat

    from ddglib.course.regrade import load_plan

    nb = nbformat.v4.new_notebook()
    setup = nbformat.v4.new_code_cell(
        'from ddglib.course import grading as G\nG.off_limits("corner_angles")'
    )
    setup.metadata["nbgrader"] = {
        "grade": False,
        "solution": False,
        "locked": True,
        "grade_id": "s",
    }
    nb.cells = [setup]
    nbformat.write(nb, str(tmp_path / "x.ipynb"))
    plan = load_plan(tmp_path, "x")
    assert "ddglib.corner_angles" in plan.blocked and "igl.internal_angles" in plan.blocked


# ---------------------------------------------------------------------------------------------
# diagnoses: the simple mistake behind a wrong result, named
# ---------------------------------------------------------------------------------------------

E = np.random.default_rng(1).normal(size=(9, 2))
E1 = np.array([0.3, -1.2, 2.5, 0.8, 1.9, -0.4])


def _why(got, expected, **kwargs) -> str:
    with pytest.raises(G.GradingError) as e:
        G.check_array(got, expected, what="f", **kwargs)
    return _msg(e)


@pytest.mark.parametrize(
    "got, words",
    [
        (E1 * 2 / np.pi**2, "0.202642 = 2/π² times the expected one (a missing factor π²/2?)"),
        (E1 * np.pi / 2, "1.5708 = π/2 times the expected one (an extra factor π/2?)"),
        (E1 * 3, "Every value is 3 times the expected one (an extra factor 3?)"),
        (E1 * 0.37, "Every value is 0.37 times the expected one (a missing or extra factor?)"),
        (E1 + np.pi, "off by the same amount, 3.14159 = π (an angle off by π: a boundary term?)"),
        (E1 - 2 * np.pi, "-6.28319 = -2π (an angle off by a multiple of π: a boundary term?)"),
        (E1 + 0.25, "Every value is off by the same amount, 0.25 = 1/4."),
        (
            np.roll(E1, 1),
            "shifted by 1 position: your vertex i holds the expected value of vertex i - 1",
        ),
        (
            np.roll(E1, -2),
            "shifted by 2 positions: your vertex i holds the expected value of vertex i + 2",
        ),
        (E1[::-1], "Your vertices are the expected ones in reverse order."),
        (E1[[2, 0, 5, 1, 4, 3]], "hold the expected values in another order (a permutation"),
    ],
)
def test_check_array_names_the_mistake_1d(got, words):
    assert words in _why(got, E1, item="vertex")


def test_check_array_names_the_mistake_of_a_map():
    assert "Columns 0 and 1 are swapped" in _why(E[:, ::-1], E)
    assert "Your map is mirrored: the mirror image of the expected one" in _why(E * [1, -1] + 3, E)
    rotated = E @ np.array([[0.0, 1.0], [-1.0, 0.0]])  # a quarter turn
    assert "rotated by 90 degrees" in _why(rotated, E)
    assert "Every row is off by the same vector (0.5, -1) (a translation" in _why(E + [0.5, -1], E)
    M = np.arange(9.0).reshape(3, 3) ** 1.5
    assert "transpose of the expected array" in _why(M.T, M)


def test_check_array_names_nothing_without_a_simple_explanation():
    got = E1 + np.random.default_rng(5).normal(size=E1.size) * 0.1
    m = _why(got, E1, item="vertex")
    assert m.endswith("* |expected|.")
    # two equal errors are no evidence of an offset (unless the offset is a telling constant)
    two = E1.copy()
    two[[1, 4]] += 0.123
    assert _why(two, E1).endswith("* |expected|.")
    two[[1, 4]] += np.pi - 0.123
    assert "The 2 wrong entries are all off by the same amount, 3.14159 = π" in _why(two, E1)


def test_check_sparse_and_check_scalar_name_constants():
    L = sp.csr_matrix(np.array([[-2.0, 1.0], [1.0, -2.0]]))
    with pytest.raises(
        G.GradingError, match=r"0.5 = 1/2 times the expected one \(a missing factor 2"
    ):
        G.check_sparse(L / 2, L, what="L")
    A = sp.csr_matrix(np.array([[1.0, 2.0], [3.0, 4.0]]))
    with pytest.raises(G.GradingError, match="transpose of the expected matrix"):
        G.check_sparse(A.T, A, what="A")
    with pytest.raises(
        G.GradingError, match=r"That is 0.785398 = π/4 times .* \(a missing factor 4/π\?\)"
    ):
        G.check_scalar(np.pi, 4.0, what="area")
    with pytest.raises(G.GradingError, match=r"That is the expected value \+ π\."):
        G.check_scalar(1.0 + np.pi, 1.0, what="defect")


def test_check_array_gives_the_input_of_the_worst_entry():
    P = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])
    m = _why(np.array([1.0, 5.0]), np.array([1.0, 2.0]), item="point", at=("the point", P))
    assert "at point 1 (the point (1, 2, 3))" in m
    m = _why(np.array([1.0, 5.0]), np.array([1.0, 2.0]), at=("t =", np.array([0.5, 0.75])))
    assert "at entry 1 (t = 0.75)" in m
    V, F = V_TET, F_TET
    m = _why(np.zeros(4) + [0, 0, 1, 0], np.zeros(4), item="vertex", geometry=(V, F))
    assert "at vertex 2 (the vertex at (0, 1, 0))" in m
    m = _why(np.array([0.0, 2.0]), np.zeros(2), item="face", geometry=(V, F[:2]))
    assert "at face 1 (the face with corners (0, 0, 0), (1, 0, 0), (0, 0, 1))" in m


# ---------------------------------------------------------------------------------------------
# NaN never passes where a number is expected
# ---------------------------------------------------------------------------------------------


def test_nan_never_passes_where_a_number_is_expected():
    expected = np.array([1.0, np.inf, 3.0])
    with pytest.raises(G.GradingError, match="NaN or infinite where they should not be"):
        G.check_array(np.full(3, np.nan), expected, what="f")
    with pytest.raises(G.GradingError, match="expected inf, got -inf"):
        G.check_array(np.array([1.0, -np.inf, 3.0]), expected, what="f")
    with pytest.raises(G.GradingError, match="finite where they should be NaN or infinite"):
        G.check_array(np.array([1.0, 1e300, 3.0]), expected, what="f")
    G.check_array(np.array([1.0, np.inf, 3.0]), expected, what="f")  # the same infinity passes
    G.check_array(
        np.array([np.nan, 2.0]), np.array([np.nan, 2.0]), what="f"
    )  # NaN where NaN is due
    with pytest.raises(G.GradingError, match="expected 3, got 4"):
        G.check_array(
            np.array([1.0, np.inf, 4.0]), expected, what="f"
        )  # the finite part still counts
    with pytest.raises(G.GradingError, match="got nan"):
        G.check_scalar(np.nan, 1.0, what="f")


# ---------------------------------------------------------------------------------------------
# several outputs: every wrong one reported, swaps named; a sign inherited from upstream
# ---------------------------------------------------------------------------------------------


def test_check_fields_reports_every_wrong_output_and_names_a_swap():
    from collections import namedtuple

    Q = namedtuple("Q", ["k1", "k2", "area"])
    want = {"k1": np.array([-1.0, 0.5]), "k2": np.array([2.0, 1.5]), "area": np.array([1.0, 2.0])}
    G.check_fields(Q(*want.values()), want, what="q")
    with pytest.raises(G.GradingError) as e:
        G.check_fields(Q(want["k2"], want["k1"], want["area"]), want, what="q", mesh="m")
    assert _msg(e) == (
        "q on m: your k1 and k2 are swapped: your k1 is the expected k2, and your k2 the expected "
        "k1 (k1 is the smaller one)."
    )
    with pytest.raises(G.GradingError) as e:
        G.check_fields(Q(want["k1"], 2 * want["k2"], 0 * want["area"]), want, what="q", mesh="m")
    m = _msg(e)
    assert m.startswith("q on m: 2 of 3 outputs are wrong:\n  - q (k2) on m: wrong values.")
    assert "\n  - q (area) on m: wrong values." in m
    with pytest.raises(G.GradingError, match=r"expected a tuple of 2 values \(d, q\), got float"):
        G.check_fields(1.0, {"d": 1.0}, fields=("d", "q"), what="f")
    G.check_fields((3.0, np.zeros(2)), {"d": 3.0}, fields=("d", "q"), what="f")
    with pytest.raises(G.GradingError, match="has no 'kappa'"):
        G.check_fields(Q(*want.values()), {"kappa": 1.0}, what="q")


def test_compare_names_swapped_outputs(monkeypatch):
    V, F = ddglib.torus(2.0, 0.7, 12, 8)  # no umbilics: k1 < k2 everywhere
    reference = ddglib.principal_curvatures(V, F)

    def swapped(V, F, method="formula"):
        return ddglib.PrincipalCurvatures(reference.k2, reference.k1, None, None)

    monkeypatch.setitem(globals(), "principal_curvatures", swapped)
    with pytest.raises(G.GradingError, match="your k1 and k2 are swapped"):
        G.compare("principal_curvatures", V, F)


def test_inherited_sign(monkeypatch):
    S = ddglib.sphere_surface(2.0)

    def second_form(surface, u, v, sign=-1.0):  # the student's: L = sign x_uu . n, ...
        p = surface.partials(u, v)
        n = np.cross(p["x_u"], p["x_v"])
        n = n / np.linalg.norm(n)
        return tuple(sign * np.dot(p[k], n) for k in ("x_uu", "x_uv", "x_vv"))

    flipped = functools.partial(second_form, sign=1.0)
    monkeypatch.setitem(globals(), "second_fundamental_form", flipped)
    assert G.inherited_sign("second_fundamental_form", S, 0.3, 1.0) == "global"
    G.check_scalar(-0.5, 0.5, what="kappa_n", sign="global")
    with pytest.raises(G.GradingError, match=r"expected 0.5, got -0.6 \(compared up to sign\)"):
        G.check_scalar(-0.6, 0.5, what="kappa_n", sign="global")
    monkeypatch.setitem(globals(), "second_fundamental_form", second_form)
    assert G.inherited_sign("second_fundamental_form", S, 0.3, 1.0) is None

    def broken(s, u, v):
        raise NotImplementedError

    monkeypatch.setitem(globals(), "second_fundamental_form", broken)
    assert G.inherited_sign("second_fundamental_form", S, 0.3, 1.0) is None


def test_expect_calls_and_checks_in_one_line(monkeypatch):
    """G.expect is G.call followed by the check that follows the expected value's type, with the
    mesh named once in every verdict."""

    def scaled_areas(V, F, s=1.0):
        return s * ddglib.face_areas(V, F)  # a library function the test does not block

    monkeypatch.setitem(globals(), "scaled_areas", scaled_areas)
    areas = ddglib.face_areas(V_TET, F_TET)
    G.expect("scaled_areas", V_TET, F_TET, s=3.0, equals=3.0 * areas, mesh="a tetrahedron")
    with pytest.raises(G.GradingError) as err:
        G.expect(
            "scaled_areas",
            V_TET,
            F_TET,
            s=3.0,
            equals=9.0 * areas,
            mesh="a tetrahedron",
            what="areas after scaling by 3",
        )
    assert _msg(err).startswith("areas after scaling by 3 on a tetrahedron: wrong values")
    assert "1/3 times the expected one" in _msg(err)

    def count(V, F):
        return int(F.shape[0])

    monkeypatch.setitem(globals(), "count", count)
    G.expect("count", V_TET, F_TET, equals=4, mesh="a tetrahedron")
    with pytest.raises(G.GradingError, match=r"^count on a tetrahedron: expected 5, got 4"):
        G.expect("count", V_TET, F_TET, equals=5, mesh="a tetrahedron")
    with pytest.raises(G.GradingError, match=r"count on a tetrahedron raised TypeError"):
        G.expect("count", V_TET, equals=4, mesh="a tetrahedron")  # F missing: the call fails
    monkeypatch.setitem(globals(), "face_areas", scaled_areas)
    with pytest.raises(G.GradingError, match="face_areas on a tetrahedron"):
        G.expect("face_areas", V_TET, F_TET, equals=areas, mesh="a tetrahedron")  # traps fire


def test_expect_passes_the_sign_mode_to_a_number(monkeypatch):
    """A normal curvature whose sign depends on the normal's orientation: sign="global"."""

    def curvature_of_circle(r):
        return -1.0 / r

    monkeypatch.setitem(globals(), "curvature_of_circle", curvature_of_circle)
    G.expect("curvature_of_circle", 2.0, equals=0.5, sign="global", mesh="a circle of radius 2")
    with pytest.raises(G.GradingError, match="curvature_of_circle on a circle of radius 2"):
        G.expect("curvature_of_circle", 2.0, equals=0.5, mesh="a circle of radius 2")
