"""The regrade's wire format, fuzzed: whatever the worker sends, the trusted side's decoder
answers with plain data or :class:`FrameError`, and nothing else (no other exception, no object
with behaviour, no memory spent on what a frame only claims to hold)."""

from __future__ import annotations

import collections
import dataclasses
import io
import json
import os
import struct
import threading
import time
import zipfile

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ddglib.course import _regrade_worker as wire

FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])

_PLAIN = (type(None), bool, int, float, complex, str, np.ndarray, np.generic, wire.Rejected)


def _is_plain(x, depth=0) -> bool:
    if sp.issparse(x):
        return True
    if isinstance(x, _PLAIN):
        return not isinstance(x, np.ndarray) or x.dtype.kind in "biufc"
    if isinstance(x, (list, tuple)):
        return all(_is_plain(i, depth + 1) for i in x)
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return all(_is_plain(getattr(x, f.name), depth + 1) for f in dataclasses.fields(x))
    return False


def _decode(payload: bytes):
    try:
        meta = wire.decode_payload(payload)
    except wire.FrameError:
        return None
    assert isinstance(meta, dict)
    assert _is_plain(meta.get("value")), meta.get("value")
    return meta


def _npz(arrays: dict, meta) -> bytes:
    buf = io.BytesIO()
    raw = json.dumps(meta).encode() if not isinstance(meta, bytes) else meta
    np.savez(buf, **arrays, meta=np.frombuffer(raw, dtype=np.uint8))
    return buf.getvalue()


@FUZZ
@given(st.binary(max_size=4096))
def test_arbitrary_bytes(data):
    _decode(data)


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=20),
    lambda children: st.lists(children, max_size=5)
    | st.dictionaries(st.sampled_from(["t", "v", "k", "items", "fields", "name", "fmt", "shape",
                                       "data", "row", "col", "re", "im", "type", "fn", "args"]),
                      children, max_size=6),
    max_leaves=40,
)  # fmt: skip
kinds = st.sampled_from(
    ["none", "bool", "int", "float", "complex", "str", "array", "scalar", "tuple", "list",
     "sparse", "dataclass", "rejected", "recipe", "dict", "other"]
)  # fmt: skip


@st.composite
def value_nodes(draw, depth=0):
    """Value descriptions near the protocol's own: right kinds, wrong or odd contents."""
    t = draw(kinds)
    node = {"t": t}
    for key in draw(
        st.sets(
            st.sampled_from(
                [
                    "v",
                    "k",
                    "items",
                    "fields",
                    "name",
                    "fmt",
                    "shape",
                    "data",
                    "row",
                    "col",
                    "re",
                    "im",
                ]
            ),
            max_size=5,
        )
    ):
        if key == "items" and depth < 4:
            node[key] = draw(st.lists(value_nodes(depth + 1), max_size=4))
        elif key in ("k", "data", "row", "col"):
            node[key] = draw(st.sampled_from(["a0", "a1", "meta", "zz"]) | json_values)
        else:
            node[key] = draw(json_values)
    return node


arrays = st.dictionaries(
    st.sampled_from(["a0", "a1"]),
    st.one_of(
        st.builds(np.arange, st.integers(0, 20)),
        st.builds(lambda n: np.zeros(n, dtype="<U3"), st.integers(0, 3)),
        st.builds(lambda n: np.ones((n, 2)), st.integers(0, 4)),
        st.just(np.array(3.5)),
        st.just(np.zeros(2, dtype=[("x", "f8")])),
    ),
    max_size=2,
)


@FUZZ
@given(value_nodes(), arrays)
def test_arbitrary_structures(node, arrs):
    _decode(_npz(arrs, {"op": "result", "value": node}))


@FUZZ
@given(json_values, arrays)
def test_arbitrary_descriptions(meta, arrs):
    _decode(_npz(arrs, meta))


@FUZZ
@given(st.data())
def test_corrupted_frames(data):
    NT = collections.namedtuple("NT", "a b")
    value = data.draw(
        st.sampled_from(
            [np.arange(6.0).reshape(2, 3), (1, [2.0, "x"]), NT(1, np.ones(3)), sp.eye(3).tocsr()]
        )
    )
    frame = bytearray(wire.encode_frame({"op": "result"}, value, has_value=True)[8:])
    for _ in range(data.draw(st.integers(1, 8))):
        i = data.draw(st.integers(0, len(frame) - 1))
        frame[i] = data.draw(st.integers(0, 255))
    _decode(bytes(frame))


def test_round_trip_of_plain_data():
    NT = collections.namedtuple("Curvatures", "k1 k2")
    values = [None, True, 3, 10**80, 2.5, 1 + 2j, "text", np.arange(4), np.float32(1.5)]
    values += [(1, [2, (3.0,)]), NT(np.ones(2), 2.0), sp.random(5, 4, density=0.3, format="csc")]
    for value in values:
        got = wire.decode_payload(wire.encode_frame({}, value, has_value=True)[8:])["value"]
        if sp.issparse(value):
            assert (got != value).nnz == 0 and got.format == value.format
        elif isinstance(value, np.ndarray):
            assert np.array_equal(got, value) and got.dtype == value.dtype
        else:
            assert repr(got) == repr(value)


def test_claims_are_not_trusted():
    """A header promising a terabyte, a compressed member (a zip bomb), an object array."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("meta.npy", b"\0" * 50_000_000)  # 50 MB that deflate to 50 KB
    with pytest.raises(wire.FrameError):
        wire.decode_payload(buf.getvalue())
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (10**12,)}
    )
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED) as zf:
        zf.writestr("a0.npy", b"\x93NUMPY\x01\x00" + header.getvalue()[8:] + b"\0" * 64)
        zf.writestr("meta.npy", _npz({}, {"value": {"t": "array", "k": "a0"}})[0:0])
    t0 = time.monotonic()
    with pytest.raises(wire.FrameError):
        wire.decode_payload(buf.getvalue())
    assert time.monotonic() - t0 < 1
    with pytest.raises(wire.FrameError):
        wire.decode_payload(_npz({"a0": np.array([object()], dtype=object)}, {}))


def test_dataclass_fields_cannot_reach_the_class():
    node = {"t": "dataclass", "name": "R", "items": [["__class__", {"t": "none"}]]}
    with pytest.raises(wire.FrameError):
        wire.decode_payload(_npz({}, {"value": node}))


def test_a_half_sent_frame_does_not_hang_the_reader():
    r, w = os.pipe()
    try:
        os.write(w, struct.pack(">Q", 1000) + b"x" * 10)  # promises 1000 bytes, sends 10
        t0 = time.monotonic()
        with pytest.raises(TimeoutError):
            wire.read_frame(r, time.monotonic() + 0.5)
        assert time.monotonic() - t0 < 3
        threading.Thread(target=os.close, args=(w,)).start()
    finally:
        os.close(r)
