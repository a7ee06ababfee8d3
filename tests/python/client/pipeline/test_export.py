"""barn_gym.pipeline.export and policy_check: torch networks of every supported shape
round-trip through the policy file into the engine's inference (barn-policy) within 1e-5;
what the engine cannot run is refused; a wrong file is caught."""

import copy
import subprocess

import msgpack
import numpy as np
import pytest
import torch
from barn_paths import build_dir
from torch import nn

from barn_gym.pipeline import export
from barn_gym.pipeline.action_map import ActionMap
from barn_gym.pipeline.features import FeatureEncoder, InputSpec, compensation_inputs, tuning_inputs
from barn_gym.pipeline.policy_check import PolicyMismatch, check_policy, engine_outputs

ACTIVATIONS = [nn.ReLU, nn.Tanh, nn.Sigmoid, nn.ELU, lambda: nn.LeakyReLU(0.01), nn.Identity]


def random_mlp(rng, sizes, activations):
    """PyTorch's own initialisation (as training starts from), drawn from `rng`'s seed."""
    torch.manual_seed(int(rng.integers(2**31)))
    layers = []
    for i, (a, b) in enumerate(zip(sizes, sizes[1:], strict=False)):
        layers.append(nn.Linear(a, b))
        layers.append(activations[i % len(activations)]())
    return nn.Sequential(*layers).eval()


def random_obs(rng, inputs, n=256):
    return {spec.key.split(":", 1)[1]: rng.uniform(-0.5, 2.5, (n, spec.size)).astype(np.float32) for spec in inputs}


def torch_forward(inputs, encoder, actor):
    """PyTorch's float64 pass of the modules: the check's reference."""
    features = FeatureEncoder(inputs, encoder).exact()
    actor = copy.deepcopy(actor).double()

    @torch.no_grad()
    def forward(obs):
        return actor(torch.from_numpy(features(obs))).numpy()
    return forward


@pytest.mark.parametrize("depth", [1, 2, 3])
@pytest.mark.parametrize("first", range(len(ACTIVATIONS)))
def test_random_networks_of_every_shape_round_trip_within_1e_5(depth, first):
    rng = np.random.default_rng(depth * 10 + first)
    activations = ACTIVATIONS[first:] + ACTIVATIONS[:first]
    encoder = random_mlp(rng, [720, 24, 8][: depth + 1] if depth < 3 else [720, 32, 16, 8], activations)
    latent = encoder[-2].out_features
    inputs = [InputSpec("obs:scan", 720, 0.0, 0.5, 0.0, 1.0, encoded=True), *compensation_inputs(2.0, 720)[1:]]
    width = latent + sum(s.size for s in inputs[1:])
    hidden = [int(rng.integers(4, 40)) for _ in range(depth)]
    actor = random_mlp(rng, [width, *hidden, 2], activations[::-1])
    data = export.policy_bytes("compensation", {}, inputs, encoder, actor)
    difference = check_policy(data, random_obs(rng, inputs), torch_forward(inputs, encoder, actor), "random")
    assert difference <= 1e-5


def test_a_tuning_policy_with_extra_inputs_round_trips():
    rng = np.random.default_rng(3)
    encoder = random_mlp(rng, [720, 16, 4], [nn.ELU, nn.Identity])
    inputs = tuning_inputs(2.0, 720, ["goal", "velocity", "params"], 4)
    assert [s.key for s in inputs] == ["obs:scan", "obs:goal", "obs:velocity", "obs:params"]
    actor = random_mlp(rng, [4 + 2 + 2 + 4, 32, 4], [nn.ReLU, nn.Tanh])
    data = export.policy_bytes("tuning", {"tuned_params": ["max_vel_x", "max_vel_theta", "weight_obstacle",
                                                           "inflation_radius"]}, inputs, encoder, actor)
    assert check_policy(data, random_obs(rng, inputs), torch_forward(inputs, encoder, actor), "t") <= 1e-5


def test_a_residual_tuner_exports_its_map_and_the_engine_applies_it():
    rng = np.random.default_rng(5)
    encoder = random_mlp(rng, [720, 16, 4], [nn.ELU, nn.Identity])
    inputs = tuning_inputs(2.0, 720, [], 4)
    actor = random_mlp(rng, [4, 16, 4], [nn.ReLU, nn.Tanh])
    action_map = ActionMap.residual([0.4, -0.1, 0.2, 1.0], 0.25)
    data = export.policy_bytes("tuning", {}, inputs, encoder, actor, action_map)
    document = msgpack.unpackb(data, raw=False)
    assert document["output_scale"] == 0.25
    forward = torch_forward(inputs, encoder, actor)
    obs = random_obs(rng, inputs)
    assert check_policy(data, obs, lambda o: action_map.raw(forward(o)), "residual") <= 1e-5
    with pytest.raises(PolicyMismatch):  # the map is part of what the file computes
        check_policy(data, obs, forward, "residual")


def test_what_the_engine_cannot_run_is_refused():
    with pytest.raises(ValueError, match="cannot export a Softplus"):
        export.dense_layers(nn.Sequential(nn.Linear(2, 2), nn.Softplus()))
    with pytest.raises(ValueError, match="negative_slope=0.2"):
        export.dense_layers(nn.Sequential(nn.Linear(2, 2), nn.LeakyReLU(0.2)))
    with pytest.raises(ValueError, match="must follow a Linear layer"):
        export.dense_layers(nn.Sequential(nn.Linear(2, 2), nn.ReLU(), nn.Tanh()))
    with pytest.raises(ValueError, match="ReLU must follow a Linear layer"):
        export.dense_layers(nn.Sequential(nn.ReLU()))
    with pytest.raises(ValueError, match="no Linear layer"):
        export.dense_layers(nn.Sequential())


def test_a_policy_that_computes_something_else_fails_the_check_naming_the_difference():
    rng = np.random.default_rng(5)
    inputs = [InputSpec("obs:feedforward", 2)]
    actor = random_mlp(rng, [2, 8, 2], [nn.ReLU, nn.Tanh])
    data = export.policy_bytes("compensation", {}, inputs, None, actor)
    other = random_mlp(np.random.default_rng(6), [2, 8, 2], [nn.ReLU, nn.Tanh])
    with pytest.raises(PolicyMismatch, match=r"rc policy: PyTorch and the C\+\+ inference differ by .* at input"):
        check_policy(data, random_obs(rng, inputs), torch_forward(inputs, None, other), "rc policy")


def test_barn_policy_reproduces_the_shared_vectors_and_names_bad_inputs(tmp_path):
    vectors = build_dir().parent / "proto" / "vectors"
    cases = msgpack.unpackb((vectors / "policy_mlp_cases.msgpack").read_bytes(), raw=False)
    policy = (vectors / "policy_mlp.msgpack").read_bytes()
    for case in cases:
        inputs = {k: np.frombuffer(v["data"], "<f4").reshape(1, -1) for k, v in case["inputs"].items()}
        expected = np.frombuffer(case["expected"]["data"], "<f4")
        np.testing.assert_allclose(engine_outputs(policy, inputs)[0], expected, atol=1e-5)
    bad = tmp_path / "inputs.msgpack"
    bad.write_bytes(msgpack.packb({"obs:scan": export.array(np.zeros((3, 720))),
                                   "obs:velocity": export.array(np.zeros((2, 2))),
                                   "obs:step": export.array(np.zeros((3, 1)))}, use_bin_type=True))
    (tmp_path / "p.msgpack").write_bytes(policy)
    result = subprocess.run([str(build_dir() / "bin" / "barn-policy"), str(tmp_path / "p.msgpack"), "--inputs",
                             str(bad), "--out", str(tmp_path / "out.msgpack")], capture_output=True, text=True)
    assert result.returncode != 0
    assert "inputs.obs:velocity" in result.stderr and "same N" in result.stderr
