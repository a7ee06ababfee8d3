"""barn_gym.sb3: the SB3 VecEnv adapter (terminal_observation, TimeLimit.truncated) and
TD3 with a MultiInputPolicy training on both faces."""

import numpy as np
import pytest
from client_helpers import SMALL_WORLDS
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise

import barn_gym
from barn_gym.sb3 import make_sb3_vec_env


def test_done_envs_carry_their_terminal_observation():
    venv = make_sb3_vec_env("barn_gym/Compensation-v0", n_envs=2, world_set=SMALL_WORLDS)
    venv.seed(3)
    obs = venv.reset()
    assert set(obs) == set(venv.observation_space.spaces) and obs["scan"].shape == (2, 720)
    for _ in range(4):
        obs, rewards, dones, infos = venv.step(np.zeros((2, 2)))
        assert not dones.any() and "terminal_observation" not in infos[0]
    obs, rewards, dones, infos = venv.step(np.zeros((2, 2)))
    assert dones.all() and rewards.dtype == np.float32
    for info in infos:
        assert info["terminal_observation"]["step"][0] == 5
        assert info["TimeLimit.truncated"], "5-step tracking episodes end by truncation"
        assert info["world"].startswith("gen:0:")
    np.testing.assert_array_equal(obs["step"][:, 0], 0)
    assert venv.get_attr("num_envs") == [2, 2]
    assert venv.env_is_wrapped(object) == [False, False]
    venv.close()


def test_seed_makes_resets_reproducible():
    venv = make_sb3_vec_env("barn_gym/Tuning-v0", n_envs=2, world_set="gen:0:50")
    venv.seed(5)
    first = venv.reset()["scan"].copy()
    venv.seed(5)
    np.testing.assert_array_equal(venv.reset()["scan"], first)
    venv.close()


@pytest.mark.parametrize("env_id", barn_gym.ENV_IDS)
def test_td3_multi_input_policy_trains_a_few_hundred_steps(env_id):
    venv = make_sb3_vec_env(env_id, n_envs=2, world_set=SMALL_WORLDS)
    n = venv.action_space.shape[0]
    model = TD3("MultiInputPolicy", venv, learning_starts=100, batch_size=64, train_freq=1,
                gradient_steps=1, policy_kwargs={"net_arch": [64, 64]},
                action_noise=NormalActionNoise(np.zeros(n), 0.1 * np.ones(n)), seed=0)
    model.learn(total_timesteps=300)
    assert model.num_timesteps >= 300
    assert model.replay_buffer.size() > 100
    action, _ = model.predict(venv.reset(), deterministic=True)
    assert action.shape == (2, n) and np.all(np.abs(action) <= 1)
    venv.close()


def test_reset_options_and_reset_infos():
    venv = make_sb3_vec_env("barn_gym/Tuning-v0", n_envs=2, world_set=SMALL_WORLDS)
    venv.set_options([{"world_index": 4}, {}])
    venv.reset()
    assert venv.venv.world_ids[0] == "gen:0:4"
    assert set(venv.reset_infos[1]) >= {"success", "time"}
    venv.set_options({"world": 1})
    with pytest.raises(barn_gym.BadRequest, match="unknown reset option 'world'"):
        venv.reset()
    venv.close()
