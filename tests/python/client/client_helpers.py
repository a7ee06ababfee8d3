"""What the client tests share: small world sets and frozen policy files."""

import msgpack
import numpy as np

SMALL_WORLDS = "gen:0:6"  # a few generated worlds: quick to load, still varied


def policy_bytes(face="compensation", dw=0.5):
    """A frozen policy (proto/POLICY.md) with one linear layer: constant output (0, dw)
    from obs:feedforward; it fits the role "compensation" under the tuning face."""
    def f32(a):
        a = np.ascontiguousarray(a, "<f4")
        return {"dtype": "float32", "shape": list(a.shape), "data": a.tobytes()}
    return msgpack.packb({
        "format": "barn-gym-policy", "version": 1, "face": face, "face_config": {},
        "inputs": [{"key": "obs:feedforward", "size": 2}],
        "layers": [{"weight": f32(np.zeros((2, 2))), "bias": f32([0.0, dw]), "activation": "linear"}],
    }, use_bin_type=True)
