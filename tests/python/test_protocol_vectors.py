"""The shared protocol vectors decode in Python exactly as documented (the C++ side checks
the same file in tests/cpp/server/wire_test.cc), and regenerate byte for byte."""

import importlib.util
import pathlib

import msgpack
import numpy as np

PROTO = pathlib.Path(__file__).resolve().parents[2] / "proto"


def matches(actual, expected):
    if isinstance(expected, dict) and "values" in expected:
        a = np.frombuffer(actual["data"], np.dtype(actual["dtype"]).newbyteorder("<")).reshape(actual["shape"])
        return (actual["dtype"] == expected["dtype"] and list(a.shape) == expected["shape"]
                and a.ravel().tolist() == expected["values"])
    if isinstance(expected, dict):
        return isinstance(actual, dict) and actual.keys() == expected.keys() and all(
            matches(actual[k], expected[k]) for k in expected)
    if isinstance(expected, list):
        return len(actual) == len(expected) and all(matches(a, e) for a, e in zip(actual, expected, strict=True))
    return actual == expected and type(actual) is type(expected)


def test_vectors_decode_as_documented():
    vectors = msgpack.unpackb((PROTO / "vectors" / "protocol.msgpack").read_bytes(), raw=False)
    assert len(vectors) == 7
    for v in vectors:
        assert matches(msgpack.unpackb(v["message"], raw=False), v["decoded"]), v["name"]


def test_vectors_regenerate_identically(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("make_protocol_vectors", PROTO / "make_protocol_vectors.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module, "OUT", tmp_path / "protocol.msgpack")
    module.main()
    assert (tmp_path / "protocol.msgpack").read_bytes() == (PROTO / "vectors" / "protocol.msgpack").read_bytes()
