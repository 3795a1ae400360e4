"""Tests of ddglib.examples: the generated and shipped examples, and downloads.

Nothing here touches the internet: downloads are tested against a local HTTP server on
127.0.0.1 with the URL table patched.
"""

from __future__ import annotations

import functools
import hashlib
import http.server
import threading

import numpy as np
import pytest
from conftest import manifest

import ddglib.examples as dex
from ddglib import DDGInputError
from ddglib.examples import (
    DDGDownloadError,
    download_example,
    example_cache_dir,
    list_examples,
    load_example,
)
from ddglib.io import load_mesh, save_mesh
from ddglib.mesh import (
    boundary_loops,
    connected_components,
    euler_characteristic,
    genus,
    validate_mesh,
)

TET_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TET_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


def test_download_table_carries_the_manifest_checksums():
    rows = manifest()
    for _, (fname, url, sha, _) in dex._DOWNLOADS.items():
        assert rows[fname]["sha256"] == sha
        assert url.startswith("https://raw.githubusercontent.com/") and url.endswith(fname)
        # pinned to the commit the manifest records
        commit = rows[fname]["source(repo@commit:path)"].split("@")[1].split(":")[0]
        assert commit in url


# ------------------------------------------------------------------------------------------
# examples
# ------------------------------------------------------------------------------------------

EXPECTED = {
    # name: (chi, boundary loops, components, genus or None)
    "icosphere": (2, 0, 1, 0),
    "uv_sphere": (2, 0, 1, 0),
    "torus": (0, 0, 1, 1),
    "cylinder": (0, 2, 1, 0),
    "disk": (1, 1, 1, 0),
    "helicoid": (1, 1, 1, 0),
    "catenoid": (0, 2, 1, 0),
    **{f"genus-{g}": (2 - 2 * g, 0, 1, g) for g in range(5)},
    "nut": (0, 0, 1, 1),
    "sphere": (2, 0, 1, 0),
    "ant": (30, 0, 15, None),
}


@pytest.mark.parametrize("name", list(EXPECTED))
def test_examples_have_their_topology(name):
    if name in dex._PYVISTA and dex._pyvista_examples_dir() is None:
        pytest.skip("pyvista is not installed")
    chi, b, c, g = EXPECTED[name]
    V, F = load_example(name)
    assert V.dtype == np.float64 and F.dtype == np.int64
    validate_mesh(V, F, manifold=True)
    assert euler_characteristic(V, F) == chi
    assert len(boundary_loops(F)) == b
    assert connected_components(F).max() + 1 == c
    if g is not None:
        assert genus(V, F) == g


def test_every_listed_local_example_loads():
    names = list_examples()
    assert len(names) == len(set(names))
    details = list_examples(details=True)
    assert list(details) == names and all(isinstance(v, str) and v for v in details.values())
    for name in names:
        if name in dex._DOWNLOADS:
            continue
        V, F = load_example(name)
        assert F.shape[0] > 0


def test_pyvista_airplane_is_the_dirty_mesh():
    if dex._pyvista_examples_dir() is None:
        pytest.skip("pyvista is not installed")
    V, F = load_example("airplane.ply")
    assert V.shape == (1335, 3) and F.shape == (2452, 3)
    with pytest.raises(DDGInputError, match=r"not edge-manifold.*\(1002, 1003\)"):
        validate_mesh(V, F, manifold=True)


def test_examples_are_fresh_arrays():
    V, F = load_example("icosphere")
    V[:] = 0
    V2, _ = load_example("icosphere")
    assert np.all(np.linalg.norm(V2, axis=1) > 0.99)


def test_unknown_example_lists_the_known_ones():
    with pytest.raises(DDGInputError, match="unknown example 'teapot'; known examples: icosphere"):
        load_example("teapot")
    with pytest.raises(DDGInputError, match="name should be a string"):
        load_example(3)
    with pytest.raises(DDGInputError, match="details should be True or False"):
        list_examples(details="yes")


def test_pyvista_examples_missing(monkeypatch):
    monkeypatch.setattr(dex, "_pyvista_examples_dir", lambda: None)
    with pytest.raises(DDGInputError, match="ships inside pyvista, which is not installed"):
        load_example("nut")
    assert "nut" not in list_examples()


def test_downloadable_example_not_yet_cached(monkeypatch, tmp_path):
    monkeypatch.setenv("DDGLIB_CACHE_DIR", str(tmp_path / "empty"))
    with pytest.raises(DDGInputError, match=r"run download_example\('spot'\) once"):
        load_example("spot")


# ------------------------------------------------------------------------------------------
# downloads, against a local server
# ------------------------------------------------------------------------------------------


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep test output clean
        pass


@pytest.fixture
def local_server(tmp_path):
    """Serve ``tmp_path / 'www'`` on 127.0.0.1; yields (folder, base URL, requests counter)."""
    www = tmp_path / "www"
    www.mkdir()
    hits = []

    class Handler(_QuietHandler):
        def do_GET(self):
            hits.append(self.path)
            super().do_GET()

    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Handler, directory=str(www))
    )
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield www, f"http://127.0.0.1:{server.server_address[1]}/", hits
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=5)


@pytest.fixture
def served_tet(local_server, monkeypatch, tmp_path):
    www, base, hits = local_server
    p = save_mesh(www / "tet.off", TET_V, TET_F)
    sha = hashlib.sha256(p.read_bytes()).hexdigest()
    monkeypatch.setitem(dex._DOWNLOADS, "tet", ("tet.off", base + "tet.off", sha, "a tetrahedron"))
    monkeypatch.setenv("DDGLIB_CACHE_DIR", str(tmp_path / "cache"))
    return www, base, hits, sha


def test_download_verifies_caches_and_hits_the_cache(served_tet, tmp_path):
    www, base, hits, sha = served_tet
    path = download_example("tet")
    assert path == tmp_path / "cache" / "tet.off"
    assert hashlib.sha256(path.read_bytes()).hexdigest() == sha
    assert hits == ["/tet.off"]
    V, F = load_mesh(path)
    np.testing.assert_array_equal(F, TET_F)
    # second call: served from the cache, no request
    assert download_example("tet") == path
    assert hits == ["/tet.off"]
    # load_example reads the cached file too
    V2, F2 = load_example("tet")
    np.testing.assert_array_equal(F2, TET_F)
    # nothing but the file in the cache (no partial downloads left behind)
    assert sorted(q.name for q in path.parent.iterdir()) == ["tet.off"]


def test_download_into_an_explicit_cache_dir(served_tet, tmp_path):
    target = tmp_path / "elsewhere" / "deep"
    path = download_example("tet", cache_dir=target)
    assert path == target / "tet.off" and path.is_file()
    assert not (tmp_path / "cache" / "tet.off").exists()


def test_checksum_mismatch_raises_and_keeps_nothing(served_tet, monkeypatch, tmp_path):
    www, base, hits, sha = served_tet
    monkeypatch.setitem(dex._DOWNLOADS, "tet", ("tet.off", base + "tet.off", "0" * 64, "x"))
    with pytest.raises(
        DDGDownloadError,
        match=f"checksum mismatch for 'tet'.*expected SHA-256 {'0' * 64}, got {sha}",
    ):
        download_example("tet")
    cache = tmp_path / "cache"
    assert list(cache.iterdir()) == []


def test_corrupt_cached_file_is_downloaded_again(served_tet, tmp_path):
    www, base, hits, sha = served_tet
    cache = tmp_path / "cache"
    cache.mkdir()
    (cache / "tet.off").write_text("garbage")
    path = download_example("tet")
    assert hashlib.sha256(path.read_bytes()).hexdigest() == sha
    assert hits == ["/tet.off"]


def test_http_error_and_unreachable_server(served_tet, monkeypatch, tmp_path):
    www, base, hits, sha = served_tet
    monkeypatch.setitem(dex._DOWNLOADS, "tet", ("tet.off", base + "missing.off", sha, "x"))
    with pytest.raises(
        DDGDownloadError, match=r"cannot download 'tet' from http://127\.0\.0\.1:\d+/missing\.off"
    ):
        download_example("tet")
    assert list((tmp_path / "cache").iterdir()) == []
    # a port nobody listens on (bind one, close it, use its number)
    import socket

    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    monkeypatch.setitem(
        dex._DOWNLOADS, "tet", ("tet.off", f"http://127.0.0.1:{port}/tet.off", sha, "x")
    )
    with pytest.raises(DDGDownloadError, match="copy the file there by hand"):
        download_example("tet", timeout=5)


def test_download_argument_errors(tmp_path):
    with pytest.raises(DDGInputError, match="unknown downloadable example 'teapot'; known: spot"):
        download_example("teapot")
    with pytest.raises(DDGInputError, match="unknown downloadable example"):
        download_example(None)
    with pytest.raises(DDGInputError, match="cache_dir should be a folder name or None"):
        download_example("spot", cache_dir=3)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(DDGDownloadError, match="cannot create the cache folder"):
        download_example("spot", cache_dir=blocker / "sub")


def test_cache_dir_default_and_override(monkeypatch, tmp_path):
    monkeypatch.setenv("DDGLIB_CACHE_DIR", str(tmp_path / "c"))
    assert example_cache_dir() == tmp_path / "c"
    monkeypatch.delenv("DDGLIB_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setattr(dex.sys, "platform", "linux")
    assert example_cache_dir() == tmp_path / "xdg" / "ddglib"
    monkeypatch.setattr(dex.sys, "platform", "darwin")
    assert example_cache_dir().parts[-3:] == ("Library", "Caches", "ddglib")
    monkeypatch.setattr(dex.sys, "platform", "win32")
    monkeypatch.setenv("LOCALAPPDATA", str(tmp_path / "appdata"))
    assert example_cache_dir() == tmp_path / "appdata" / "ddglib" / "Cache"
