"""Shared test helpers: the real meshes of ``../shared/meshes`` (skipped where absent), their
manifest, and whether the tests run in CI."""

from __future__ import annotations

import csv
import functools
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED_MESHES = Path(os.environ.get("DDG_SHARED_MESHES", ROOT.parent / "shared" / "meshes"))

# The clean manifold meshes curvature and operator invariants are checked on.
MANIFOLD_MESHES = [
    "spot.obj",
    "kitten.obj",
    "double-torus.obj",
    "camelhead.off",
    "beetle.off",
    "stanford-bunny.obj",
]
# Every mesh of the folder the loaders and the MANIFEST checks read: the manifold ones and a
# deliberately dirty mesh (boundaries, non-manifold edges and vertices, seven components).
REAL_MESHES = [*MANIFOLD_MESHES, "airplane.ply"]


def shared_mesh_path(name: str) -> Path:
    """Path of a mesh in ``../shared/meshes``; skip the test with a message where it is absent."""
    path = SHARED_MESHES / name
    if not path.exists():
        pytest.skip(
            f"real mesh {name} not found: {SHARED_MESHES} is absent (it ships beside the kit, "
            "not in it)"
        )
    return path


@functools.lru_cache(maxsize=None)
def load_real_mesh(name: str):
    """``(V, F)`` of a mesh in ``../shared/meshes``, read once per test session.

    The arrays are read-only (copy before editing); the test is skipped where the folder is
    absent.
    """
    from ddglib import load_mesh

    V, F = load_mesh(shared_mesh_path(name))
    V.flags.writeable = False
    F.flags.writeable = False
    return V, F


def manifest() -> dict[str, dict[str, str]]:
    """Rows of ``MANIFEST.tsv`` keyed by file name; skip where the folder is absent."""
    path = shared_mesh_path("MANIFEST.tsv")
    with path.open(newline="") as fh:
        return {row["filename"]: row for row in csv.DictReader(fh, delimiter="\t")}


@pytest.fixture(params=MANIFOLD_MESHES)
def real_mesh(request):
    """``(name, V, F)`` for each clean manifold mesh of ``../shared/meshes``."""
    V, F = load_real_mesh(request.param)
    return request.param, V.copy(), F.copy()


def in_ci() -> bool:
    """Whether the tests run in CI (``CI=true``), where what CI installs must not be skipped."""
    return os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}


def load_script(relative: str):
    """Import a script of the kit (``benchmarks/bench.py``) as a module, by its path."""
    import importlib.util
    import sys

    path = ROOT / relative
    name = path.stem
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up while the script runs
    spec.loader.exec_module(module)
    return module
