"""Writes the fuzzer's seed corpus, tests/fuzz/corpus/: every request of the protocol
vectors (proto/vectors/protocol.msgpack) alone, and request sequences that make, reset,
step, render, load a policy into and close groups of both faces (handles 1, 2, ... as the
fuzzer's server gives them). Each file is the fuzzer's input format: requests as
[u16 little-endian length][msgpack bytes].

    .venv/bin/python tests/fuzz/make_corpus.py
"""

import hashlib
import pathlib
import struct

import msgpack
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
OUT = HERE / "corpus"


def wire(a):
    a = np.ascontiguousarray(a)
    return {"dtype": a.dtype.name, "shape": list(a.shape), "data": a.tobytes()}


def frame(requests):
    out = b""
    for request in requests:
        body = request if isinstance(request, bytes) else msgpack.packb(request, use_bin_type=True)
        out += struct.pack("<H", len(body)) + body
    return out


def policy(face, inputs, outputs):
    f32 = lambda a: wire(np.asarray(a, "<f4"))  # noqa: E731
    return msgpack.packb({
        "format": "barn-gym-policy", "version": 1, "face": face, "face_config": {},
        "inputs": inputs,
        "layers": [{"weight": f32(np.zeros((outputs, sum(i["size"] for i in inputs)))),
                    "bias": f32(np.zeros(outputs)), "activation": "linear"}],
    }, use_bin_type=True)


def sequences():
    gen = {"world_set": "gen:0:4"}
    for face, width in (("tuning", 4), ("compensation", 2)):
        steps = [{"op": "step", "group": 1, "action": wire(np.zeros((2, width), np.float32))}]
        yield [{"op": "make", "face": face, "count": 2, "config": gen, "seed": 3},
               {"op": "reset", "group": 1, "seed": 1}, *steps,
               {"op": "reset", "group": 1, "mask": wire(np.array([True, False])),
                "options": [{"world_index": 2}, None]},
               {"op": "render", "group": 1, "envs": [1]}, {"op": "stats"},
               {"op": "close", "group": 1}, *steps]
    yield [{"op": "make", "face": "tuning", "count": 1, "config": gen},
           {"op": "load_policy", "group": 1, "role": "compensation",
            "policy": policy("compensation", [{"key": "obs:feedforward", "size": 2}], 2)},
           {"op": "reset", "group": 1},
           {"op": "step", "group": 1, "action": wire(np.zeros((1, 4), np.float32))}]
    yield [{"op": "hello", "protocol": 1}, {"op": "spec", "face": "tuning", "config": gen},
           {"op": "ping", "id": [1, "x"]}, {"op": "nope"}, b"\x81\xa2op\xa2\xff\xfe"]


def main():
    OUT.mkdir(exist_ok=True)
    inputs = []
    vectors = msgpack.unpackb((ROOT / "proto" / "vectors" / "protocol.msgpack").read_bytes(), raw=False)
    for v in vectors:
        if not v["name"].startswith("server:") and not v["name"].endswith("_reply"):
            inputs.append(frame([v["message"]]))
    inputs.extend(frame(s) for s in sequences())
    for data in inputs:
        (OUT / hashlib.sha1(data).hexdigest()).write_bytes(data)
    print(f"wrote {len(inputs)} inputs to {OUT}")


if __name__ == "__main__":
    main()
