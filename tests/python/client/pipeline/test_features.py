"""barn_gym.pipeline.features: the policy's inputs as the engine preprocesses them, the
float64 reference, and the feature VecEnv's episode ends."""

import numpy as np
import torch
from client_helpers import SMALL_WORLDS

from barn_gym.pipeline.features import FeatureEncoder, FeatureVecEnv, InputSpec, compensation_inputs, preprocess
from barn_gym.sb3 import make_sb3_vec_env


def test_preprocessing_is_the_engines_offset_scale_and_clip_in_float32():
    spec = InputSpec("obs:velocity", 2, offset=0.5, scale=2.0, clip_low=-1.0, clip_high=1.0)
    x = np.array([[0.5, 1.0], [-3.0, 0.75]])
    y = preprocess(spec, x)
    assert y.dtype == np.float32
    np.testing.assert_array_equal(y, [[0.0, 1.0], [-1.0, 0.5]])


def test_the_exact_encoder_is_the_same_function_in_float64():
    torch.manual_seed(0)
    encoder = torch.nn.Sequential(torch.nn.Linear(720, 16), torch.nn.ELU(), torch.nn.Linear(16, 4))
    features = FeatureEncoder(compensation_inputs(2.0, 720), encoder)
    assert features.size == 4 + 15 + 1 + 3 + 2 + 2
    rng = np.random.default_rng(1)
    obs = {"scan": rng.uniform(0, 2, (8, 720)), "waypoints": rng.normal(0, 0.1, (8, 5, 3)),
           "step": rng.integers(0, 5, (8, 1)), "pose": rng.normal(0, 0.1, (8, 3)),
           "velocity": rng.normal(0, 1, (8, 2)), "feedforward": rng.normal(0, 1, (8, 2))}
    single, exact = features(obs), features.exact()(obs)
    assert single.dtype == np.float32 and exact.dtype == np.float64
    np.testing.assert_allclose(single, exact, atol=1e-5)
    assert features.encoder is not None and next(features.encoder.parameters()).dtype == torch.float32


def run_until_an_episode_ends(venv, steps):
    venv.reset()
    ends = []
    for _ in range(steps):
        venv.step_async(np.zeros((venv.num_envs, *venv.action_space.shape), np.float32))
        _, _, done, infos = venv.step_wait()
        ends += [infos[j] for j in np.flatnonzero(done)]
    return ends


def test_compensation_windows_end_as_terminal_for_the_learner_when_asked():
    encoder = torch.nn.Sequential(torch.nn.Linear(720, 4))
    for fixed in (False, True):
        raw = make_sb3_vec_env("barn_gym/Compensation-v0", n_envs=2, world_set=SMALL_WORLDS)
        venv = FeatureVecEnv(raw, FeatureEncoder(compensation_inputs(2.0, 720), encoder), fixed_length_episodes=fixed)
        try:
            ends = run_until_an_episode_ends(venv, 5)
        finally:
            venv.close()
        assert len(ends) == 2  # both windows ended after 5 steps
        for info in ends:
            assert info["TimeLimit.truncated"] is (not fixed)  # the face reports a truncation
            assert info["terminal_observation"].shape == (4 + 23,)  # features, not the raw dict
