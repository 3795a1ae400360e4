"""Benchmark ddglib against libigl, side by side in one process.

Run ``python benchmarks/bench.py`` (``--help`` for the options, ``--quick`` for a one-minute run).
It times each operation with both libraries on icospheres of 20k, 80k, 330k and 1.3M faces, on a
100k-vertex curved disk (the parametrizations) and on real meshes, and prints one table:

operation, mesh, faces, ddglib and libigl seconds, their ratio (below 1: ddglib is faster),
ddglib's time per face, both peak memories, and how far apart the two results are.

How it measures
---------------
Time
    Wall-clock seconds of one call, the minimum over ``--repeats`` calls (fewer when a call is
    slow: as many as fit in ``--budget`` seconds, at least one). ddglib and libigl calls
    alternate, so a load from other processes hits both alike. Inputs are built beforehand and
    are not timed; every call starts from the raw ``(V, F)`` arrays, as a user's would, so
    ddglib's input validation is included. libigl runs its loops on every core
    (``igl::parallel_for``); numpy runs on one.
Peak memory
    For each (operation, library) one extra call runs in a child process forked after the mesh
    is loaded (Linux): the child's ``getrusage(RUSAGE_SELF).ru_maxrss`` after the call minus its
    value at the start is the memory the call needed on top of its inputs, C++ allocations
    included (tracemalloc does not see those). Before forking, the parent returns its freed
    memory to the system (``malloc_trim``) so the child cannot reuse it unseen. The child's
    call also counts as one timing sample.
Agreement
    ``max |a - b| / max(|a|, |b|)`` of the two results (for matrices, of their entries). Where both
    libraries compute the same quantity it is at rounding level; the principal curvatures are
    different estimators, and there it is a plain comparison. A second table gives their errors
    against the exact curvatures of a sphere and a torus.

The targets the kit is held to (``docs/benchmarks.md``) are checked at the end of the output.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import resource
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

__all__ = [
    "Operation",
    "Mesh",
    "Row",
    "Accuracy",
    "OPERATIONS",
    "icosphere_level",
    "icosphere_mesh",
    "disk_mesh",
    "load_real_mesh",
    "run",
    "accuracy",
    "format_table",
    "format_accuracy",
    "check_targets",
    "main",
]

DEFAULT_SIZES = ("20k", "80k", "330k", "1.3M")
QUICK_SIZES = ("20k", "80k")
# Operations whose ddglib/libigl time ratio at the largest icosphere must be at most 0.8.
FAST_TARGET = (
    "face_areas",
    "vertex_normals_area",
    "vertex_normals_angle",
    "cotan_laplacian",
    "mass_matrix",
    "angle_defect",
)


# ---------------------------------------------------------------------------------------------
# meshes
# ---------------------------------------------------------------------------------------------


@dataclass
class Mesh:
    """A benchmark mesh: positions, faces, a label, and what kind of surface it is."""

    label: str
    V: np.ndarray
    F: np.ndarray
    kind: str  # "sphere" (unit icosphere), "disk" (made for the parametrizations) or "real"
    is_disk: bool = False  # a topological disk: the parametrizations run on it

    @property
    def faces(self) -> int:
        return int(self.F.shape[0])


def _face_count(size: str | int) -> int:
    """``"20k"`` -> 20000, ``"1.3M"`` -> 1300000, ``"5000"`` -> 5000."""
    if isinstance(size, (int, np.integer)):
        return int(size)
    text = str(size).strip().lower()
    scale = {"k": 1e3, "m": 1e6}.get(text[-1:], 1.0)
    try:
        return int(float(text.rstrip("km")) * scale)
    except ValueError:
        msg = f"size should look like 20k, 1.3M or 5000: {size!r}"
        raise argparse.ArgumentTypeError(msg) from None


def icosphere_level(size: str | int) -> int:
    """Subdivision level of the icosphere whose face count ``20 * 4**level`` is nearest ``size``."""
    return max(0, round(math.log(max(_face_count(size), 20) / 20, 4)))


def icosphere_mesh(size: str | int) -> Mesh:
    """Unit icosphere with about ``size`` faces (see :func:`icosphere_level`)."""
    from ddglib.shapes import icosphere

    V, F = icosphere(icosphere_level(size))
    return Mesh(f"icosphere {_short(F.shape[0])}", V, F, "sphere")


def disk_mesh(vertices: int) -> Mesh:
    """Disk of about ``vertices`` vertices lifted onto the paraboloid ``z = (x² + y²) / 2``.

    Curved (not developable), so neither parametrization is the identity.
    """
    from ddglib.shapes import disk

    rings = max(1, round((-3 + math.sqrt(9 + 12 * (max(vertices, 7) - 1))) / 6))
    V, F = disk(n_rings=rings)
    V[:, 2] = 0.5 * (V[:, 0] ** 2 + V[:, 1] ** 2)
    return Mesh(f"disk {_short(V.shape[0])}V", V, F, "disk", is_disk=True)


def load_real_mesh(path: str | os.PathLike) -> Mesh:
    """A mesh file, with the vertices no face uses dropped (pointwise curvature needs cells)."""
    from ddglib.io import load_mesh
    from ddglib.mesh import remove_unreferenced, require_disk
    from ddglib.validation import DDGInputError

    V, F = remove_unreferenced(*load_mesh(path))
    try:
        require_disk(V, F)
        is_disk = True
    except DDGInputError:
        is_disk = False
    return Mesh(Path(path).stem, V, F, "real", is_disk=is_disk)


def _default_real_paths() -> list[Path]:
    """The real meshes that ship beside the kit (a scan and a disk), where they are present."""
    folder = os.environ.get("DDG_SHARED_MESHES")
    folder = Path(folder) if folder else Path(__file__).resolve().parents[2] / "shared" / "meshes"
    paths = [folder / "stanford-bunny.obj", folder / "camelhead.off"]
    return [p for p in paths if p.is_file()]


def _short(count: int) -> str:
    if count >= 995_000:
        return f"{count / 1e6:.1f}M"
    if count >= 1000:
        return f"{count / 1e3:.0f}k"
    return str(count)


# ---------------------------------------------------------------------------------------------
# operations: each builds a ddglib call and a libigl call of the same task from a mesh
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Operation:
    """One benchmarked task.

    ``setup(mesh)`` returns ``(ddglib_call, libigl_call)``, two argument-free functions, and
    optionally a ``compare`` for this mesh; the work ``setup`` does is not timed.
    ``compare(a, b)`` gives the agreement of their results.
    ``same`` says whether both compute the same quantity (else the agreement is informative).
    ``igl_key`` names the libigl call, so operations sharing it time it once per mesh. An
    operation with ``needs_disk`` runs on the topological disks only; the others run on every
    mesh except the disk made for the parametrizations. ``max_faces`` skips larger meshes.
    """

    name: str
    setup: Callable
    compare: Callable
    same: bool = True
    igl_key: str | None = None
    needs_disk: bool = False
    max_faces: int | None = None

    def runs_on(self, mesh: Mesh, max_faces: int | None = None) -> bool:
        limit = max_faces or self.max_faces
        if limit and mesh.faces > limit:
            return False
        return mesh.is_disk if self.needs_disk else mesh.kind != "disk"


def _rel(a, b, floor: float = 0.0) -> float:
    """``max |a - b| / max(|a|, |b|, floor)`` for arrays or sparse matrices.

    ``floor`` is a natural scale of the quantity (e.g. 1 / mesh size for a curvature), for
    results that may all be zero up to rounding.
    """
    import scipy.sparse as sp

    if sp.issparse(a) or sp.issparse(b):
        a, b = sp.csr_matrix(a), sp.csr_matrix(b)
        d = abs(a - b).max() if (a - b).nnz else 0.0
        return float(d / max(abs(a).max(), abs(b).max(), floor, np.finfo(float).tiny))
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)), floor, np.finfo(float).tiny)
    return float(np.max(np.abs(a - b)) / scale)


def _rel_up_to_rotation(a, b) -> float:
    """Agreement of two (n, 2) maps after the best orthogonal 2×2 map of ``a`` onto ``b``.

    Used for the harmonic map: libigl's boundary loop may start at another vertex or run the
    other way; with arc-length spacing that rotates or reflects the whole map.
    """
    u, _, vt = np.linalg.svd(a.T @ b)
    return _rel(a @ (u @ vt), b)


def _igl():
    import igl

    return igl


def _setup_areas(m: Mesh):
    import ddglib

    igl = _igl()
    return (lambda: ddglib.face_areas(m.V, m.F)), (lambda: 0.5 * igl.doublearea(m.V, m.F).ravel())


def _setup_normals(weighting: str):
    def setup(m: Mesh):
        import ddglib

        igl = _igl()
        kind = getattr(igl, f"PER_VERTEX_NORMALS_WEIGHTING_TYPE_{weighting.upper()}")
        return (lambda: ddglib.vertex_normals(m.V, m.F, weighting)), (
            lambda: igl.per_vertex_normals(m.V, m.F, kind)
        )

    return setup


def _setup_cotan(m: Mesh):
    import ddglib

    igl = _igl()
    return (lambda: ddglib.cotan_laplacian(m.V, m.F)), (lambda: igl.cotmatrix(m.V, m.F))


def _setup_mass(m: Mesh):
    import ddglib

    igl = _igl()
    return (lambda: ddglib.mass_matrix(m.V, m.F, "mixed")), (
        lambda: igl.massmatrix(m.V, m.F, igl.MASSMATRIX_TYPE_VORONOI)
    )


def _setup_defect(m: Mesh):
    import ddglib

    igl = _igl()
    # igl.gaussian_curvature gives 2π − Σθ everywhere; ddglib π − Σθ on the boundary.
    shift = np.pi * ddglib.boundary_vertex_mask(m.F, m.V.shape[0])
    return (lambda: ddglib.angle_defect(m.V, m.F)), (
        lambda: igl.gaussian_curvature(m.V, m.F) - shift
    )


def _igl_mean_curvature(V, F):
    """libigl's recipe (tutorial 203): ``H n = −½ M⁻¹ L V``, signed by the vertex normal.

    Where ``H n`` is orthogonal to the normal the sign is +, as in ddglib.
    """
    igl = _igl()
    L = igl.cotmatrix(V, F)
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
    Hn = -0.5 * (L @ V) / M.diagonal()[:, None]
    N = igl.per_vertex_normals(V, F, igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_ANGLE)
    sign = np.where(np.einsum("ij,ij->i", Hn, N) < 0, -1.0, 1.0)
    return sign * np.linalg.norm(Hn, axis=1)


def _setup_mean(m: Mesh):
    import ddglib

    # At boundary vertices the formula measures the boundary curve, not H (see
    # ddglib.mean_curvature_normal), and its sign there is a rounding accident: compare inside.
    inside = ~ddglib.boundary_vertex_mask(m.F, m.V.shape[0])
    return (
        (lambda: ddglib.mean_curvature(m.V, m.F)),
        (lambda: _igl_mean_curvature(m.V, m.F)),
        (lambda a, b: _rel(a[inside], b[inside], floor=1.0 / _size(m.V))),
    )


def _igl_principal(V, F):
    """``igl.principal_curvature`` (quadric fits, radius 5), as sorted ``(k1, k2)``."""
    out = _igl().principal_curvature(V, F)
    PV1, PV2 = out[2], out[3]
    return np.minimum(PV1, PV2), np.maximum(PV1, PV2)


def _setup_principal(method: str):
    def setup(m: Mesh):
        import ddglib

        def ours():
            pc = ddglib.principal_curvatures(m.V, m.F, method)
            return pc.k1, pc.k2

        return ours, (lambda: _igl_principal(m.V, m.F))

    return setup


def _compare_principal(a, b) -> float:
    return _rel(np.concatenate(a), np.concatenate(b))


def _setup_harmonic(m: Mesh):
    import ddglib

    igl = _igl()

    def theirs():
        loop = igl.boundary_loop(m.F)
        return igl.harmonic(m.V, m.F, loop, igl.map_vertices_to_circle(m.V, loop), 1)

    return (lambda: ddglib.harmonic_map(m.V, m.F)), theirs


def _setup_lscm(m: Mesh):
    import ddglib

    igl = _igl()
    loop = igl.boundary_loop(m.F)
    pins = np.array([loop[0], loop[loop.size // 2]], dtype=np.int64)
    pinned_uv = np.array([[0.0, 0.0], [1.0, 0.0]])

    def theirs():
        loop = igl.boundary_loop(m.F)  # part of libigl's task, as finding it is part of ddglib's
        b = np.array([loop[0], loop[loop.size // 2]], dtype=np.int64)
        return igl.lscm(m.V, m.F, b, pinned_uv)[0]

    return (lambda: ddglib.lscm(m.V, m.F, pins, pinned_uv)), theirs


def _size(V: np.ndarray) -> float:
    """Length of the bounding-box diagonal."""
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def _perturbed(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """A copy moved along the vertex normals by a smooth bump field of up to 1% of its size."""
    from ddglib.operators import vertex_normals

    lo, hi = V.min(axis=0), V.max(axis=0)
    size = float(np.linalg.norm(hi - lo))
    X = (V - lo) / size
    bump = np.sin(17 * X[:, 0] + 1) * np.sin(13 * X[:, 1] + 2) * np.sin(11 * X[:, 2] + 3)
    return V + 0.01 * size * bump[:, None] * vertex_normals(V, F, "area")


def _setup_hausdorff(m: Mesh):
    import ddglib

    igl = _igl()
    W = _perturbed(m.V, m.F)
    # samples=1: exact distances from the vertices of each mesh to the other surface, which is
    # what igl.hausdorff computes.
    return (
        (lambda: ddglib.hausdorff_distance(m.V, m.F, W, m.F, samples=1)),
        (lambda: igl.hausdorff(m.V, m.F, W, m.F)),
        (lambda a, b: _rel(a, b, floor=1e-3 * _size(m.V))),
    )


OPERATIONS: dict[str, Operation] = {
    op.name: op
    for op in [
        Operation("face_areas", _setup_areas, _rel),
        Operation("vertex_normals_area", _setup_normals("area"), _rel),
        Operation("vertex_normals_angle", _setup_normals("angle"), _rel),
        Operation("cotan_laplacian", _setup_cotan, _rel),
        Operation("mass_matrix", _setup_mass, _rel),
        Operation("angle_defect", _setup_defect, _rel),
        Operation("mean_curvature", _setup_mean, _rel),
        Operation(
            "principal_taubin",
            _setup_principal("taubin"),
            _compare_principal,
            same=False,
            igl_key="principal_curvature",
        ),
        Operation(
            "principal_rusinkiewicz",
            _setup_principal("rusinkiewicz"),
            _compare_principal,
            same=False,
            igl_key="principal_curvature",
        ),
        Operation("harmonic_map", _setup_harmonic, _rel_up_to_rotation, needs_disk=True),
        Operation("lscm", _setup_lscm, _rel, needs_disk=True),
        Operation("hausdorff", _setup_hausdorff, _rel, max_faces=100_000),
    ]
}


# ---------------------------------------------------------------------------------------------
# measuring
# ---------------------------------------------------------------------------------------------


def _malloc_trim() -> None:
    """Return freed heap memory to the system (glibc), so a forked child starts lean."""
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass


def _maxrss_bytes() -> int:
    scale = 1 if sys.platform == "darwin" else 1024  # bytes on macOS, KiB on Linux
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * scale


def _in_child(call: Callable) -> tuple[float | None, int | None]:
    """Run ``call`` once in a forked child: ``(seconds, peak bytes above the start)``.

    ``(None, None)`` where fork is not available or the child failed.
    """
    if not hasattr(os, "fork") or sys.platform != "linux":
        return None, None
    _malloc_trim()
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: measure, report on the pipe, exit without cleanup
        try:
            os.close(read)
            base = _maxrss_bytes()
            t0 = time.perf_counter()
            call()
            seconds = time.perf_counter() - t0
            report = json.dumps([seconds, _maxrss_bytes() - base]).encode()
        except BaseException as err:  # noqa: BLE001 - report any failure to the parent
            report = json.dumps([None, repr(err)]).encode()
        os.write(write, report)
        os._exit(0)
    os.close(write)
    chunks = []
    while chunk := os.read(read, 65536):
        chunks.append(chunk)
    os.close(read)
    os.waitpid(pid, 0)
    try:
        seconds, peak = json.loads(b"".join(chunks) or b"[null, null]")
    except ValueError:
        return None, None
    return (seconds, peak) if isinstance(peak, int) else (None, None)


@dataclass
class _Timer:
    call: Callable
    samples: list = field(default_factory=list)
    peak: int | None = None
    result: object = None

    @property
    def best(self) -> float:
        return min(self.samples) if self.samples else float("nan")

    @property
    def spent(self) -> float:
        return sum(self.samples)

    def time_once(self, keep: bool) -> None:
        t0 = time.perf_counter()
        out = self.call()
        self.samples.append(time.perf_counter() - t0)
        if keep:
            self.result = out
        del out


def _measure(timers: list[_Timer], repeats: int, budget: float, memory: bool) -> None:
    """Fill each timer: a memory child (optional), then alternating calls in this process."""
    for t in timers:
        if memory:
            seconds, t.peak = _in_child(t.call)
            if seconds is not None:
                t.samples.append(seconds)
    for round_ in range(max(repeats, 1)):
        for t in timers:
            first = t.result is None
            if first or (len(t.samples) < repeats and t.spent < budget):
                t.time_once(keep=first)
        if all(len(t.samples) >= repeats or t.spent >= budget for t in timers) and round_ > 0:
            break


@dataclass
class Row:
    """One line of the table (times in seconds, memory in bytes, agreement dimensionless)."""

    operation: str
    mesh: str
    kind: str
    faces: int
    ddglib_s: float
    libigl_s: float
    ratio: float
    us_per_face: float
    ddglib_peak: int | None
    libigl_peak: int | None
    agreement: float
    same_quantity: bool
    ddglib_calls: int
    libigl_calls: int


@dataclass
class Accuracy:
    """RMS and max error of (κ1, κ2) against the exact values, 1/length units."""

    surface: str
    faces: int
    method: str
    rms: float
    max: float
    seconds: float


def run(
    sizes=DEFAULT_SIZES,
    operations=None,
    repeats: int = 3,
    budget: float = 20.0,
    memory: bool = True,
    real_paths=None,
    disk_vertices: int = 100_000,
    hausdorff_max_faces: int | None = None,
    log=None,
) -> list[Row]:
    """Time every operation on every mesh; returns the table rows.

    ``sizes``: icosphere face counts (``"20k"``, ``"1.3M"`` or ints); ``operations``: names from
    :data:`OPERATIONS` (default all); ``real_paths``: mesh files (default: the real meshes that
    ship beside the kit, where present; ``[]`` for none); ``disk_vertices``: size of the disk
    for the parametrizations (0 for none); ``hausdorff_max_faces``: largest mesh the (slow)
    Hausdorff distance is run on (default 100k faces). ``log`` is called with progress lines.
    """
    names = list(OPERATIONS) if operations is None else list(operations)
    unknown = [n for n in names if n not in OPERATIONS]
    if unknown:
        raise ValueError(f"unknown operation(s) {unknown}; choose from {list(OPERATIONS)}")
    meshes = [icosphere_mesh(s) for s in sizes]
    if disk_vertices:
        meshes.append(disk_mesh(disk_vertices))
    paths = _default_real_paths() if real_paths is None else [Path(p) for p in real_paths]
    meshes += [load_real_mesh(p) for p in paths]
    rows = []
    for mesh in meshes:
        igl_cache: dict[str, _Timer] = {}
        for name in names:
            op = OPERATIONS[name]
            if not op.runs_on(mesh, hausdorff_max_faces if name == "hausdorff" else None):
                continue
            ours, theirs, *compare = op.setup(mesh)
            compare = compare[0] if compare else op.compare
            t_ours = _Timer(ours)
            shared = op.igl_key and op.igl_key in igl_cache
            t_igl = igl_cache[op.igl_key] if shared else _Timer(theirs)
            _measure([t_ours] if shared else [t_ours, t_igl], repeats, budget, memory)
            if op.igl_key:
                igl_cache[op.igl_key] = t_igl
            row = Row(
                operation=name,
                mesh=mesh.label,
                kind=mesh.kind,
                faces=mesh.faces,
                ddglib_s=t_ours.best,
                libigl_s=t_igl.best,
                ratio=t_ours.best / t_igl.best,
                us_per_face=1e6 * t_ours.best / mesh.faces,
                ddglib_peak=t_ours.peak,
                libigl_peak=t_igl.peak,
                agreement=compare(t_ours.result, t_igl.result),
                same_quantity=op.same,
                ddglib_calls=len(t_ours.samples),
                libigl_calls=len(t_igl.samples),
            )
            t_ours.result = None
            rows.append(row)
            if log:
                log(_format_row(row))
    return rows


def _exact_torus(V: np.ndarray, R: float, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact sorted principal curvatures of the torus of :func:`ddglib.torus` at points V."""
    c = (np.hypot(V[:, 0], V[:, 1]) - R) / r  # cos v
    parallel = c / (R + r * c)
    meridian = np.full_like(parallel, 1.0 / r)
    return np.minimum(parallel, meridian), np.maximum(parallel, meridian)


def accuracy(faces: int = 80_000) -> list[Accuracy]:
    """Errors of ddglib's tensor methods and ``igl.principal_curvature`` on a sphere and a torus.

    The unit icosphere and a torus (R = 1, r = 0.4, grid 5:2 around) of about ``faces`` faces.
    """
    import ddglib

    sphere = icosphere_mesh(faces)
    n_minor = max(4, round(math.sqrt(faces / 5)))
    Vt, Ft = ddglib.torus(1.0, 0.4, 5 * n_minor // 2, n_minor)
    cases = [
        ("sphere", sphere.V, sphere.F, (np.ones(len(sphere.V)), np.ones(len(sphere.V)))),
        ("torus", Vt, Ft, _exact_torus(Vt, 1.0, 0.4)),
    ]
    out = []
    for surface, V, F, (k1, k2) in cases:
        methods = {
            "ddglib taubin": lambda V=V, F=F: ddglib.principal_curvatures(V, F, "taubin")[:2],
            "ddglib rusinkiewicz": lambda V=V, F=F: ddglib.principal_curvatures(
                V, F, "rusinkiewicz"
            )[:2],
            "igl.principal_curvature": lambda V=V, F=F: _igl_principal(V, F),
        }
        for method, call in methods.items():
            t0 = time.perf_counter()
            a, b = call()
            seconds = time.perf_counter() - t0
            err = np.concatenate([a - k1, b - k2])
            out.append(
                Accuracy(
                    surface,
                    F.shape[0],
                    method,
                    float(np.sqrt(np.mean(err**2))),
                    float(np.max(np.abs(err))),
                    seconds,
                )
            )
    return out


# ---------------------------------------------------------------------------------------------
# reporting
# ---------------------------------------------------------------------------------------------

COLUMNS = (
    "operation",
    "mesh",
    "faces",
    "ddglib s",
    "libigl s",
    "ratio",
    "ddglib µs/face",
    "ddglib MiB",
    "libigl MiB",
    "agreement",
)


def _mib(peak) -> str:
    return "n/a" if peak is None else f"{peak / 2**20:.0f}"


def _cells(row: Row) -> list[str]:
    return [
        row.operation,
        row.mesh,
        f"{row.faces:,}",
        f"{row.ddglib_s:.4f}",
        f"{row.libigl_s:.4f}",
        f"{row.ratio:.2f}",
        f"{row.us_per_face:.3f}",
        _mib(row.ddglib_peak),
        _mib(row.libigl_peak),
        f"{row.agreement:.1e}" + ("" if row.same_quantity else " (other method)"),
    ]


def _format_row(row: Row) -> str:
    return " | ".join(_cells(row))


def _markdown(header, lines) -> str:
    widths = [
        max(len(h), *(len(c[i]) for c in lines)) if lines else len(h) for i, h in enumerate(header)
    ]
    out = ["| " + " | ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)) + " |"]
    out.append("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    out += [
        "| " + " | ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)) + " |"
        for cells in lines
    ]
    return "\n".join(out)


def format_table(rows: list[Row]) -> str:
    """The table as Markdown, one line per (operation, mesh)."""
    return _markdown(COLUMNS, [_cells(r) for r in rows])


def format_accuracy(results: list[Accuracy]) -> str:
    header = ("surface", "faces", "method", "RMS error", "max error", "seconds")
    return _markdown(
        header,
        [
            [
                a.surface,
                f"{a.faces:,}",
                a.method,
                f"{a.rms:.2e}",
                f"{a.max:.2e}",
                f"{a.seconds:.3f}",
            ]
            for a in results
        ],
    )


def check_targets(rows: list[Row], acc: list[Accuracy] | None = None) -> list[tuple[bool, str]]:
    """The kit's performance targets, each as ``(met, description with the measured figure)``."""
    out = []
    spheres = [r for r in rows if r.kind == "sphere"]
    if spheres:
        top = max(r.faces for r in spheres)
        at_top = {r.operation: r for r in spheres if r.faces == top}
        where = f"icosphere {_short(top)}"
        for name in FAST_TARGET:
            if name in at_top:
                r = at_top[name]
                out.append((r.ratio <= 0.8, f"{name}: ratio {r.ratio:.2f} <= 0.8 at {where}"))
        for name in ("principal_taubin", "principal_rusinkiewicz"):
            if name in at_top:
                r = at_top[name]
                out.append((r.ratio <= 0.1, f"{name}: ratio {r.ratio:.3f} <= 0.1 at {where}"))
        for name in sorted({r.operation for r in spheres}):
            per = [r for r in spheres if r.operation == name]
            if len(per) > 1:
                us = [r.us_per_face for r in per]
                spread = max(us) / min(us)
                out.append(
                    (
                        spread <= 1.5,
                        f"{name}: time per face spread {spread:.2f}x <= 1.5x "
                        f"({_short(min(r.faces for r in per))}..{_short(top)} faces)",
                    )
                )
    for r in rows:
        if r.operation in ("harmonic_map", "lscm") and r.faces >= 150_000:
            out.append((r.ratio <= 1.0, f"{r.operation}: ratio {r.ratio:.2f} <= 1 on {r.mesh}"))
    # Memory on the largest icosphere and the large disk, where the arrays dominate; on small
    # meshes a few MiB of fixed costs (temporaries of validation, sparse bookkeeping) decide.
    for r in rows:
        large = (r.kind == "sphere" and spheres and r.faces == top) or (
            r.kind == "disk" and r.faces >= 150_000
        )
        if large and r.ddglib_peak is not None and r.libigl_peak is not None:
            q = r.ddglib_peak / max(r.libigl_peak, 2**20)
            out.append(
                (
                    q <= 1.5,
                    f"{r.operation}: peak {_mib(r.ddglib_peak)} MiB <= 1.5 x "
                    f"libigl's {_mib(r.libigl_peak)} on {r.mesh}",
                )
            )
    if acc:
        for surface in sorted({a.surface for a in acc}):
            ref = next(a for a in acc if a.surface == surface and a.method.startswith("igl"))
            for a in acc:
                if a.surface == surface and a is not ref:
                    out.append(
                        (
                            a.rms <= ref.rms,
                            f"{a.method} on the {surface}: RMS error "
                            f"{a.rms:.2e} <= libigl's {ref.rms:.2e}",
                        )
                    )
    return out


# ---------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python benchmarks/bench.py",
        description="Time ddglib against libigl on icospheres, a disk and real meshes.",
    )
    p.add_argument(
        "--sizes",
        nargs="+",
        default=None,
        metavar="FACES",
        help="icosphere face counts, e.g. 20k 1.3M (nearest subdivision level); "
        f"default {' '.join(DEFAULT_SIZES)}",
    )
    p.add_argument(
        "--ops",
        nargs="+",
        default=None,
        choices=list(OPERATIONS),
        metavar="OP",
        help="operations to run (default all): " + ", ".join(OPERATIONS),
    )
    p.add_argument(
        "--repeats",
        type=int,
        default=None,
        help="calls per (operation, library); the minimum is reported (default 3)",
    )
    p.add_argument(
        "--budget",
        type=float,
        default=20.0,
        help="stop repeating a call once it has used this many seconds (default 20)",
    )
    p.add_argument(
        "--disk-vertices",
        type=int,
        default=None,
        help="vertices of the disk for harmonic_map and lscm (default 100000; 0: none)",
    )
    p.add_argument(
        "--real",
        nargs="*",
        default=None,
        metavar="PATH",
        help="real mesh files (default: the meshes shipped beside the kit, if present;"
        " give no path for none)",
    )
    p.add_argument(
        "--hausdorff-max-faces",
        type=_face_count,
        default=None,
        metavar="FACES",
        help="largest mesh for the Hausdorff distance (default 100k: libigl's "
        "takes a minute at 1.3M)",
    )
    p.add_argument("--no-memory", action="store_true", help="skip the peak-memory measurement")
    p.add_argument(
        "--no-accuracy", action="store_true", help="skip the principal-curvature accuracy table"
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="small run for a quick look: 20k and 80k faces, a 20k-vertex disk, 1 repeat",
    )
    p.add_argument("--json", metavar="PATH", help="also write the rows to this JSON file")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    sizes = args.sizes or (QUICK_SIZES if args.quick else DEFAULT_SIZES)
    repeats = args.repeats or (1 if args.quick else 3)
    disk_vertices = args.disk_vertices
    if disk_vertices is None:
        disk_vertices = 20_000 if args.quick else 100_000
    from importlib.metadata import version

    import scipy

    print(
        f"# ddglib vs libigl {version('libigl')}: numpy {np.__version__}, "
        f"scipy {scipy.__version__}, {os.cpu_count()} cores, repeats {repeats}, "
        f"budget {args.budget:g} s",
        flush=True,
    )
    t0 = time.perf_counter()
    rows = run(
        sizes,
        args.ops,
        repeats,
        args.budget,
        not args.no_memory,
        args.real,
        disk_vertices,
        args.hausdorff_max_faces,
        log=lambda line: print("  " + line, flush=True),
    )
    print("\n" + format_table(rows) + "\n")
    acc = None
    if not args.no_accuracy:
        acc = accuracy(20_000 if args.quick else 80_000)
        print("Principal curvatures against the exact values:\n")
        print(format_accuracy(acc) + "\n")
    print("Targets:")
    for met, text in check_targets(rows, acc):
        print(f"  [{'met' if met else 'MISSED'}] {text}")
    print(f"\nTotal {time.perf_counter() - t0:.0f} s")
    if args.json:
        payload = {"rows": [asdict(r) for r in rows], "accuracy": [asdict(a) for a in acc or []]}
        Path(args.json).write_text(json.dumps(payload, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
