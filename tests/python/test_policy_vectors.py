"""The shared policy vectors: the committed expected outputs are the NumPy forward pass of
the committed policy file (the C++ engine is checked against the same files in
tests/cpp/envs/faces/policy_test.cc)."""

import importlib.util
import pathlib

import msgpack
import numpy as np

PROTO = pathlib.Path(__file__).resolve().parents[2] / "proto"


def load_generator():
    spec = importlib.util.spec_from_file_location("make_policy_vectors", PROTO / "make_policy_vectors.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_expected_outputs_are_the_numpy_forward_pass():
    gen = load_generator()
    policy = msgpack.unpackb((PROTO / "vectors" / "policy_mlp.msgpack").read_bytes(), raw=False)
    cases = msgpack.unpackb((PROTO / "vectors" / "policy_mlp_cases.msgpack").read_bytes(), raw=False)
    assert len(cases) == 8
    for case in cases:
        observation = {k: gen.read(v) for k, v in case["inputs"].items()}
        np.testing.assert_allclose(gen.forward(policy, observation), gen.read(case["expected"]), rtol=0, atol=1e-6)


def test_regenerating_gives_the_committed_files(tmp_path, monkeypatch):
    gen = load_generator()
    monkeypatch.setattr(gen, "HERE", tmp_path)
    gen.main()
    # The policy and the inputs come from the seeded generator: the same bytes anywhere.
    assert (tmp_path / "policy_mlp.msgpack").read_bytes() == (PROTO / "vectors" / "policy_mlp.msgpack").read_bytes()
    fresh = msgpack.unpackb((tmp_path / "policy_mlp_cases.msgpack").read_bytes(), raw=False)
    committed = msgpack.unpackb((PROTO / "vectors" / "policy_mlp_cases.msgpack").read_bytes(), raw=False)
    assert len(fresh) == len(committed) == 8
    for new, old in zip(fresh, committed, strict=True):
        assert new["inputs"] == old["inputs"]
        # The expected outputs are a float32 forward pass: its last bits follow the machine's
        # BLAS and libm (an AVX-512 Intel and an AVX2 AMD machine differ there).
        np.testing.assert_allclose(gen.read(new["expected"]), gen.read(old["expected"]), rtol=0, atol=1e-6)
