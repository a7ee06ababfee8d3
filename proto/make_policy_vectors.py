"""Writes the shared policy test vectors: a policy file with a scan encoder and an actor MLP
(random float32 weights, fixed seed), inputs, and the outputs of a NumPy forward pass.

    .venv/bin/python proto/make_policy_vectors.py   # rewrites proto/vectors/policy_*.msgpack

The C++ engine must reproduce the outputs (tests/cpp/envs/faces/policy_test.cc); the Python test
re-runs the NumPy forward pass on the committed files (tests/python/test_policy_vectors.py).
"""

import pathlib

import msgpack
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent / "vectors"


def array(a):
    a = np.ascontiguousarray(a, dtype="<f4")
    return {"dtype": "float32", "shape": list(a.shape), "data": a.tobytes()}


def dense(rng, n_in, n_out, activation):
    return {"weight": array(rng.normal(0, 1 / np.sqrt(n_in), (n_out, n_in))),
            "bias": array(rng.normal(0, 0.1, n_out)), "activation": activation}


def make_policy(rng):
    return {
        "format": "barn-gym-policy",
        "version": 1,
        "face": "compensation",
        "inputs": [
            {"key": "obs:scan", "size": 720, "offset": 0.0, "scale": 0.5, "clip_low": 0.0, "clip_high": 1.0,
             "encoder": [dense(rng, 720, 64, "elu"), dense(rng, 64, 16, "linear")]},
            {"key": "obs:velocity", "size": 2, "offset": array([0.5, 0.0]), "scale": array([2.0, 0.5])},
            {"key": "obs:step", "size": 1, "scale": 0.25},
        ],
        "layers": [dense(rng, 19, 32, "relu"), dense(rng, 32, 32, "leaky_relu"), dense(rng, 32, 2, "tanh")],
        "output_scale": array([1.0, 0.8]),
        "output_offset": 0.05,
    }


ACTIVATIONS = {
    "linear": lambda x: x,
    "relu": lambda x: np.maximum(x, 0),
    "tanh": np.tanh,
    "sigmoid": lambda x: 1 / (1 + np.exp(-x)),
    "elu": lambda x: np.where(x > 0, x, np.exp(x) - 1),
    "leaky_relu": lambda x: np.where(x > 0, x, 0.01 * x),
}


def read(a, size=None, default=0.0):
    """A policy field: a float32 array, a number, or absent."""
    if a is None:
        return np.full(size, default, np.float32)
    if isinstance(a, dict):
        return np.frombuffer(a["data"], "<f4").reshape(a["shape"])
    return np.full(size, a, np.float32)


def mlp(layers, x):
    for layer in layers:
        x = read(layer["weight"]) @ x + read(layer["bias"])
        x = ACTIVATIONS[layer["activation"]](x).astype(np.float32)
    return x


def forward(policy, observation):
    """The reference forward pass in float32."""
    parts = []
    for spec in policy["inputs"]:
        x = np.asarray(observation[spec["key"]], np.float32)
        x = (x - read(spec.get("offset"), spec["size"], 0.0)) * read(spec.get("scale"), spec["size"], 1.0)
        x = np.clip(x, spec.get("clip_low", -1e30), spec.get("clip_high", 1e30)).astype(np.float32)
        if spec.get("encoder"):
            x = mlp(spec["encoder"], x)
        parts.append(x)
    y = mlp(policy["layers"], np.concatenate(parts))
    n = y.shape[0]
    return (y * read(policy.get("output_scale"), n, 1.0) + read(policy.get("output_offset"), n, 0.0)).astype(np.float32)


def main():
    rng = np.random.default_rng(20261215)
    policy = make_policy(rng)
    cases = []
    for _ in range(8):
        observation = {"obs:scan": rng.uniform(0.1, 4.0, 720).astype(np.float32),
                       "obs:velocity": rng.normal(0, 1, 2).astype(np.float32),
                       "obs:step": np.array([rng.integers(0, 5)], np.float32)}
        cases.append({"inputs": {k: array(v) for k, v in observation.items()},
                      "expected": array(forward(policy, observation))})
    HERE.mkdir(exist_ok=True)
    (HERE / "policy_mlp.msgpack").write_bytes(msgpack.packb(policy, use_bin_type=True))
    (HERE / "policy_mlp_cases.msgpack").write_bytes(msgpack.packb(cases, use_bin_type=True))
    print(f"wrote {HERE}/policy_mlp.msgpack and policy_mlp_cases.msgpack ({len(cases)} cases)")


if __name__ == "__main__":
    main()
