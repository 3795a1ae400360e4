"""The kit's example meshes by name: generated, shipped in pyvista's wheel, or downloaded once.

:func:`load_example` gives meshes the kit makes itself (:mod:`ddglib.shapes`) and the few meshes
pyvista's wheel ships; :func:`download_example` fetches well-known public meshes once, checks
their SHA-256 and keeps them in a cache folder (nothing else here touches the network).

>>> list_examples()[:3]
['icosphere', 'uv_sphere', 'torus']
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np

from . import shapes
from .io import MESH_FORMATS, load_mesh
from .validation import DDGInputError, as_bool

__all__ = [
    "DDGDownloadError",
    "load_example",
    "download_example",
    "list_examples",
    "example_cache_dir",
]


class DDGDownloadError(OSError):
    """Raised when an example mesh cannot be downloaded or its checksum does not match."""


_GENERATED = {
    "icosphere": (
        "unit sphere, icosphere(3): 642 vertices, 1280 faces, genus 0",
        lambda: shapes.icosphere(3),
    ),
    "uv_sphere": (
        "unit latitude-longitude sphere, uv_sphere(16, 32), genus 0",
        lambda: shapes.uv_sphere(16, 32),
    ),
    "torus": (
        "ring torus R = 1, r = 0.4, torus(1.0, 0.4, 48, 24), genus 1",
        lambda: shapes.torus(1.0, 0.4, 48, 24),
    ),
    "cylinder": (
        "open cylinder r = 1, h = 1, cylinder(), two boundary loops",
        lambda: shapes.cylinder(),
    ),
    "disk": ("flat unit disk, disk(8), one boundary loop", lambda: shapes.disk(8)),
    "helicoid": (
        "helicoid patch, helicoid(), a minimal surface with one boundary loop",
        lambda: shapes.helicoid(),
    ),
    "catenoid": (
        "catenoid, catenoid(), a minimal surface with two boundary loops",
        lambda: shapes.catenoid(),
    ),
}
for _g in range(5):
    _GENERATED[f"genus-{_g}"] = (
        f"closed surface of genus {_g} by marching cubes, genus_surface({_g}, resolution=12)",
        (lambda g=_g: shapes.genus_surface(g, resolution=12)),
    )

# meshes inside pyvista's wheel (pyvista/examples/*.ply): no download needed
_PYVISTA = {
    "nut": ("nut.ply", "pyvista's nut: closed, genus 1, 523 vertices"),
    "sphere": ("sphere.ply", "pyvista's sphere: closed, genus 0, 422 vertices"),
    "ant": ("ant.ply", "pyvista's ant: 15 closed components"),
    "airplane": ("airplane.ply", "pyvista's airplane: dirty, non-manifold, 7 components"),
}

_COMMON = "https://raw.githubusercontent.com/alecjacobson/common-3d-test-models/8a4f8642acaf43f9cd7b67858a1502e1055ef202/data/"
_DDG = "https://raw.githubusercontent.com/GeometryCollective/ddg-exercises/40ff1b75e3bc9fb0603fcbb9e8de1ee22aa3bc65/input/"
_IGL = "https://raw.githubusercontent.com/libigl/libigl-tutorial-data/c1f9ede366d02e3531ecbaec5e3769312f31cccd/"

# name -> (file name, URL, SHA-256, description and licence as its source states it)
_DOWNLOADS: dict[str, tuple[str, str, str, str]] = {
    "spot": (
        "spot.obj",
        _COMMON + "spot.obj",
        "0738b5e8608fed74e5e8c7aa8dd0af97b4b74f9f6cbf7aac84cd7e40b2e44a75",
        "Keenan Crane's cow Spot: closed, genus 0 (released into the public domain)",
    ),
    "stanford-bunny": (
        "stanford-bunny.obj",
        _COMMON + "stanford-bunny.obj",
        "1eb35d1e21ce99e5ce911353b6be278990713448dd9e8f5c9387f9de39b32205",
        "Stanford bunny scan: 5 holes, 1113 unreferenced vertices (Stanford 3D "
        "Scanning Repository: research use and redistribution, not commercial use)",
    ),
    "kitten": (
        "kitten.obj",
        _DDG + "kitten.obj",
        "811b03b3201da4d2802cf9637df3b743b50161c11007bfde72f5fb536fc85183",
        "kitten: closed, genus 1, well shaped (ddg-exercises repository, MIT)",
    ),
    "double-torus": (
        "double-torus.obj",
        _DDG + "double-torus.obj",
        "402dbb5d712a1b348cb7d6d16dc21f8791af89f88665e8ee837ea13e8684c978",
        "double torus: closed, genus 2 (ddg-exercises repository, MIT)",
    ),
    "camelhead": (
        "camelhead.off",
        _IGL + "camelhead.off",
        "bdafbd6330d698483b7b12945bbeee689a1bf998882e7baa61e00de963afd301",
        "camel head: a disk with one boundary loop, irregular (libigl tutorial data; "
        "no licence stated)",
    ),
    "beetle": (
        "beetle.off",
        _IGL + "beetle.off",
        "aaddee826c2ebec84ab5da51e3fbec47def4909db18cdfd7000d7b5d9c635cf1",
        "VW beetle: genus 0 with 11 boundary loops (libigl tutorial data; no licence stated)",
    ),
}


def _pyvista_examples_dir() -> Path | None:
    """pyvista's installed ``examples`` folder, found without importing pyvista."""
    try:
        spec = importlib.util.find_spec("pyvista")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    d = Path(next(iter(spec.submodule_search_locations))) / "examples"
    return d if d.is_dir() else None


def list_examples(details: bool = False):
    """Names accepted by :func:`load_example`.

    Parameters
    ----------
    details : bool, default False
        Return a dict ``name -> description`` instead of a list of names.

    Returns
    -------
    names : list of str, or dict
        The meshes the kit generates (``icosphere``, ``uv_sphere``, ``torus``, ``cylinder``,
        ``disk``, ``helicoid``, ``catenoid``, ``genus-0`` .. ``genus-4``), the meshes shipped in
        pyvista's wheel when pyvista is installed (``nut``, ``sphere``, ``ant``, ``airplane``)
        and the downloadable meshes (``spot``, ``stanford-bunny``, ``kitten``,
        ``double-torus``, ``camelhead``, ``beetle``), which :func:`load_example` reads once
        :func:`download_example` has put them in the cache.

    Examples
    --------
    >>> "genus-2" in list_examples()
    True
    """
    details = as_bool(details, "details")
    out = {name: desc for name, (desc, _) in _GENERATED.items()}
    if _pyvista_examples_dir() is not None:
        out.update({name: desc for name, (_, desc) in _PYVISTA.items()})
    out.update({name: desc + " [download_example]" for name, (_, _, _, desc) in _DOWNLOADS.items()})
    return out if details else list(out)


def load_example(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Load one of the kit's example meshes by name (see :func:`list_examples`).

    Parameters
    ----------
    name : str
        A generated shape (``"torus"``, ``"genus-3"``, ...), a pyvista wheel mesh (``"nut"``,
        also accepted as ``"nut.ply"``), or a downloadable mesh already in the cache
        (``"spot"``).

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64

    Raises
    ------
    DDGInputError
        For an unknown name (the message lists the known ones), a pyvista mesh when pyvista is
        not installed, or a downloadable mesh not yet downloaded (the message says to call
        :func:`download_example`; nothing is downloaded here).

    Examples
    --------
    >>> V, F = load_example("icosphere")
    >>> V.shape, F.shape
    ((642, 3), (1280, 3))
    """
    if not isinstance(name, str):
        raise DDGInputError(f"name should be a string, got {type(name).__name__}")
    key = name.strip()
    if key in _GENERATED:
        return _GENERATED[key][1]()
    stem = key[:-4] if key.lower().endswith(".ply") else key
    if stem in _PYVISTA:
        d = _pyvista_examples_dir()
        if d is None or not (d / _PYVISTA[stem][0]).is_file():
            raise DDGInputError(
                f"example {name!r} ships inside pyvista, which is not installed: "
                "pip install pyvista"
            )
        return load_mesh(d / _PYVISTA[stem][0])
    stem = Path(key).stem if Path(key).suffix.lower() in MESH_FORMATS else key
    if stem in _DOWNLOADS:
        path = _cache_root(None) / _DOWNLOADS[stem][0]
        if path.is_file() and _sha256(path) == _DOWNLOADS[stem][2]:
            return load_mesh(path)
        raise DDGInputError(
            f"example {name!r} is downloaded on request: run download_example({stem!r}) once "
            f"(needs the internet), then load_example({stem!r}) reads it from {path.parent}"
        )
    known = ", ".join(list_examples())
    raise DDGInputError(f"unknown example {name!r}; known examples: {known}")


def example_cache_dir() -> Path:
    """Folder where :func:`download_example` keeps its files (it is not created here).

    ``$DDGLIB_CACHE_DIR`` if set; otherwise the user cache folder: ``$XDG_CACHE_HOME/ddglib`` or
    ``~/.cache/ddglib`` on Linux, ``~/Library/Caches/ddglib`` on macOS,
    ``%LOCALAPPDATA%\\ddglib\\Cache`` on Windows.

    Examples
    --------
    >>> example_cache_dir().name in ("ddglib", "Cache") or "DDGLIB_CACHE_DIR" in os.environ
    True
    """
    return _cache_root(None)


def _cache_root(cache: str | os.PathLike | None) -> Path:
    if cache is not None:
        return Path(cache).expanduser()
    env = os.environ.get("DDGLIB_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or str(Path.home() / "AppData" / "Local")
        return Path(base) / "ddglib" / "Cache"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "ddglib"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "ddglib"


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def download_example(
    name: str, cache_dir: str | os.PathLike | None = None, *, timeout: float = 60.0
) -> Path:
    """Download a well-known public mesh once, verify its SHA-256 and return its cached path.

    Parameters
    ----------
    name : str
        One of ``spot``, ``stanford-bunny``, ``kitten``, ``double-torus``, ``camelhead``,
        ``beetle`` (see ``list_examples(details=True)`` for sources and licences).
    cache_dir : str or os.PathLike, optional
        Folder to keep the file in; default :func:`example_cache_dir` (``$DDGLIB_CACHE_DIR`` or the
        user cache folder). Created if missing.
    timeout : float, default 60
        Seconds to wait for the server.

    Returns
    -------
    path : pathlib.Path
        The verified file, ready for :func:`load_mesh`.

    Raises
    ------
    DDGInputError
        Unknown name.
    DDGDownloadError
        The server cannot be reached or answers with an error, or the file's SHA-256 differs
        from the recorded one (the partial file is removed, nothing is cached).

    Notes
    -----
    A file already in the cache with the right checksum is returned without touching the
    network; a cached file with a wrong checksum is downloaded again. URLs point at fixed
    commits of their repositories, so their content, and checksum, does not change. The
    download goes to a temporary file in the cache folder and is renamed only once verified.
    To work offline, copy the file into the cache folder under the name the error message
    gives.
    """
    if not isinstance(name, str) or name.strip() not in _DOWNLOADS:
        known = ", ".join(_DOWNLOADS)
        raise DDGInputError(f"unknown downloadable example {name!r}; known: {known}")
    fname, url, sha, _ = _DOWNLOADS[name.strip()]
    if cache_dir is not None and not isinstance(cache_dir, (str, os.PathLike)):
        raise DDGInputError(
            f"cache_dir should be a folder name or None, got {type(cache_dir).__name__}"
        )
    root = _cache_root(cache_dir)
    target = root / fname
    if target.is_file() and _sha256(target) == sha:
        return target
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise DDGDownloadError(f"cannot create the cache folder {str(root)!r}: {err}") from None
    fd, tmp_name = tempfile.mkstemp(prefix=fname + ".", suffix=".part", dir=root)
    tmp = Path(tmp_name)
    try:
        h = hashlib.sha256()
        with os.fdopen(fd, "wb") as out:
            try:
                with urllib.request.urlopen(url, timeout=timeout) as resp:
                    for chunk in iter(lambda: resp.read(1 << 16), b""):
                        out.write(chunk)
                        h.update(chunk)
            except (urllib.error.URLError, OSError, ValueError) as err:
                reason = getattr(err, "reason", err)
                raise DDGDownloadError(
                    f"cannot download {name!r} from {url}: {reason}. Without internet, copy the "
                    f"file there by hand as {str(target)!r}"
                ) from None
        got = h.hexdigest()
        if got != sha:
            raise DDGDownloadError(
                f"checksum mismatch for {name!r} downloaded from {url}: expected SHA-256 {sha}, "
                f"got {got}; the file was not kept"
            )
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()
    return target
