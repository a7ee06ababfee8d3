"""barn_gym.pipeline.td3_stage: an actor started at a setting outputs it in every state."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3.common.vec_env import DummyVecEnv

from barn_gym.pipeline.learner import OverlappedTD3, StagedReplayBuffer
from barn_gym.pipeline.td3_stage import INIT_ACTION_LIMIT, start_actor_at


def model_for(action_size: int, seed: int = 3) -> OverlappedTD3:
    env = DummyVecEnv([lambda: gym.wrappers.TimeLimit(gym.make("Pendulum-v1"), 20)])
    env.action_space = gym.spaces.Box(-1.0, 1.0, (action_size,), np.float32)
    return OverlappedTD3("MlpPolicy", env, learning_starts=8, batch_size=4, replay_buffer_class=StagedReplayBuffer,
                         policy_kwargs={"net_arch": [32, 32]}, seed=seed, device="cpu")


def actions(model: OverlappedTD3, network: torch.nn.Module, count: int = 256) -> np.ndarray:
    states = torch.as_tensor(np.random.default_rng(0).uniform(-8, 8, (count, 3)), dtype=torch.float32)
    with torch.no_grad():
        return network(states).numpy()


@pytest.mark.parametrize("setting", [[0.0, 0.0], [0.5, -0.3, 0.99]])
def test_a_started_actor_gives_its_setting_in_every_state(setting):
    model = model_for(len(setting))
    before = actions(model, model.actor)
    start_actor_at(model, setting)
    target = np.clip(setting, -INIT_ACTION_LIMIT, INIT_ACTION_LIMIT)
    for network in (model.actor, model.actor_target):
        after = actions(model, network)
        # Near the setting everywhere (the state's influence on the pre-activation a tenth of
        # what it was), still varying with the state.
        spread = np.abs(np.arctanh(after) - np.arctanh(target)).max()
        assert spread <= 0.1 * np.abs(np.arctanh(before)).max() * (1 + 1e-4)
        assert after.std(axis=0).min() > 0
    assert np.array_equal(actions(model, model._behaviour), actions(model, model.actor))


def test_a_setting_of_the_wrong_size_is_refused():
    with pytest.raises(ValueError, match="the fixed setting has 3 values, the actor outputs 2"):
        start_actor_at(model_for(2), [0.1, 0.2, 0.3])
