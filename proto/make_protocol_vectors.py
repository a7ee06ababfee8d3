"""Writes proto/vectors/protocol.msgpack: wire messages as bytes with what they must decode
to, checked by both tests/cpp/server/wire_test.cc and tests/python/test_protocol_vectors.py.

    .venv/bin/python proto/make_protocol_vectors.py

Each vector: {"name", "message": bin (the encoded message), "decoded": the same content
with every array written out as {"dtype", "shape", "values": [numbers]}}.
Vectors whose name starts with "server:" are byte-exact encodings the C++ side produces.
"""

import pathlib

import msgpack
import numpy as np

OUT = pathlib.Path(__file__).resolve().parent / "vectors" / "protocol.msgpack"


def wire(a):
    a = np.ascontiguousarray(a)
    return {"dtype": a.dtype.name, "shape": list(a.shape), "data": a.astype(a.dtype.newbyteorder("<")).tobytes()}


def plain(a):
    a = np.asarray(a)
    return {"dtype": a.dtype.name, "shape": list(a.shape), "values": a.ravel().tolist()}


def vector(name, message, decoded):
    return {"name": name, "message": msgpack.packb(message, use_bin_type=True), "decoded": decoded}


def main():
    action = np.array([[0.5, -1.0, 0.0, 1.0], [0.25, 0.125, -0.5, 0.75]], np.float32)
    mask = np.array([True, False, True])
    reward = np.array([-1.0, 0.5, 20.0], np.float64)
    vectors = [
        vector("hello", {"op": "hello", "protocol": 1, "id": 1}, {"op": "hello", "protocol": 1, "id": 1}),
        vector("make", {"op": "make", "face": "tuning", "count": 4, "seed": 7,
                        "config": {"world_set": "gen:0:50", "laser_clip": 2.5, "observe": ["goal"]}},
               {"op": "make", "face": "tuning", "count": 4, "seed": 7,
                "config": {"world_set": "gen:0:50", "laser_clip": 2.5, "observe": ["goal"]}}),
        vector("step", {"op": "step", "group": 3, "action": wire(action)},
               {"op": "step", "group": 3, "action": plain(action)}),
        vector("reset_masked", {"op": "reset", "group": 3, "mask": wire(mask), "seeds": [1, None, 2]},
               {"op": "reset", "group": 3, "mask": plain(mask), "seeds": [1, None, 2]}),
        vector("step_reply", {"ok": True, "reward": wire(reward), "terminated": wire(mask)},
               {"ok": True, "reward": plain(reward), "terminated": plain(mask)}),
        # What the server itself must produce, byte for byte.
        vector("server:error", {"ok": False, "id": 9, "error": {"code": "unknown_op", "message": "unknown op 'x'"}},
               {"ok": False, "id": 9, "error": {"code": "unknown_op", "message": "unknown op 'x'"}}),
        vector("server:array", wire(np.array([[1.5, -2.0, 0.0]], np.float32)),
               plain(np.array([[1.5, -2.0, 0.0]], np.float32))),
    ]
    OUT.parent.mkdir(exist_ok=True)
    OUT.write_bytes(msgpack.packb(vectors, use_bin_type=True))
    print(f"wrote {OUT} ({len(vectors)} vectors)")


if __name__ == "__main__":
    main()
