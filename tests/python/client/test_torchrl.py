"""torchrl's GymWrapper takes the server-backed vector env (it needs SAME_STEP or DISABLED)."""

import gymnasium as gym
import pytest
import torch
from client_helpers import SMALL_WORLDS
from torchrl.envs import GymWrapper

import barn_gym


@pytest.mark.parametrize("env_id", barn_gym.ENV_IDS)
def test_gym_wrapper_rollout(env_id):
    venv = gym.make_vec(env_id, num_envs=3, world_set=SMALL_WORLDS)
    env = GymWrapper(venv)
    assert env.batch_size == torch.Size([3])
    env.set_seed(0)
    rollout = env.rollout(8, break_when_any_done=False)
    assert rollout.batch_size == torch.Size([3, 8])
    assert rollout["next", "scan"].shape == (3, 8, 720)
    assert torch.isfinite(rollout["next", "reward"]).all()
    if env_id == "barn_gym/Compensation-v0":
        # 5-step episodes: every env ended once within 8 steps and went on from a reset.
        assert rollout["next", "done"][:, 4].all()
    env.close()
