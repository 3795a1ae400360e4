"""Smoke test of the benchmark (``python benchmarks/bench.py``) on tiny meshes: no timing
assertions.

It checks that every operation runs with both libraries, that the table has its columns, and
that where ddglib and libigl compute the same quantity they agree to rounding.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("igl")

from conftest import load_script  # noqa: E402

from ddglib.io import save_mesh  # noqa: E402
from ddglib.shapes import disk  # noqa: E402

bench = load_script("benchmarks/bench.py")


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    path = tmp_path_factory.mktemp("bench") / "flat_disk.obj"
    save_mesh(path, *disk(n_rings=4))
    return bench.run(
        sizes=["320"], repeats=1, budget=1.0, memory=True, real_paths=[path], disk_vertices=200
    )


def test_every_operation_runs(rows):
    assert {r.operation for r in rows} == set(bench.OPERATIONS)
    meshes = {r.mesh for r in rows}
    assert meshes == {"icosphere 320", "disk 217V", "flat_disk"}
    # The parametrizations run on the disks only; the made-up disk runs nothing else.
    on = {m: {r.operation for r in rows if r.mesh == m} for m in meshes}
    assert on["disk 217V"] == {"harmonic_map", "lscm"}
    assert on["icosphere 320"] == set(bench.OPERATIONS) - {"harmonic_map", "lscm"}
    assert on["flat_disk"] == set(bench.OPERATIONS)


def test_rows_are_complete(rows):
    for r in rows:
        assert r.ddglib_s > 0 and r.libigl_s > 0, r
        assert r.ratio == pytest.approx(r.ddglib_s / r.libigl_s)
        assert r.us_per_face == pytest.approx(1e6 * r.ddglib_s / r.faces)
        assert r.ddglib_calls >= 1 and r.libigl_calls >= 1
        assert np.isfinite(r.agreement)
        if bench.sys.platform == "linux":
            assert r.ddglib_peak is not None and r.ddglib_peak >= 0, r
            assert r.libigl_peak is not None and r.libigl_peak >= 0, r


def test_same_quantities_agree(rows):
    for r in rows:
        if r.same_quantity:
            assert r.agreement < 1e-8, f"{r.operation} on {r.mesh}: {r.agreement}"
        else:  # different principal-curvature estimators: close, not equal
            assert r.agreement < 1.0, f"{r.operation} on {r.mesh}: {r.agreement}"


def test_table_columns(rows):
    table = bench.format_table(rows).splitlines()
    header = [c.strip() for c in table[0].strip("|").split("|")]
    assert header == list(bench.COLUMNS)
    assert len(table) == 2 + len(rows)
    assert all(line.count("|") == len(bench.COLUMNS) + 1 for line in table)


def test_targets_are_reported(rows):
    checks = bench.check_targets(rows)
    texts = [t for _, t in checks]
    assert any(t.startswith("cotan_laplacian: ratio") for t in texts)
    assert any(t.startswith("cotan_laplacian: peak") for t in texts)
    assert all(isinstance(met, bool) for met, _ in checks)


def test_accuracy_table():
    acc = bench.accuracy(faces=500)
    assert {(a.surface, a.method) for a in acc} == {
        (s, m)
        for s in ("sphere", "torus")
        for m in ("ddglib taubin", "ddglib rusinkiewicz", "igl.principal_curvature")
    }
    assert all(np.isfinite(a.rms) and a.max >= a.rms for a in acc)
    assert "RMS error" in bench.format_accuracy(acc)


def test_command_line(capsys):
    code = bench.main(
        "--sizes 80 --ops face_areas cotan_laplacian --repeats 1 --disk-vertices 0 --real "
        "--no-memory --no-accuracy".split()
    )
    out = capsys.readouterr().out
    assert code == 0
    assert "| operation" in out and "Targets:" in out
    assert "cotan_laplacian" in out and "icosphere 80" in out


def test_sizes_parse():
    assert bench._face_count("20k") == 20_000
    assert bench._face_count("1.3M") == 1_300_000
    assert [bench.icosphere_level(s) for s in bench.DEFAULT_SIZES] == [5, 6, 7, 8]
    with pytest.raises(bench.argparse.ArgumentTypeError):
        bench._face_count("big")
