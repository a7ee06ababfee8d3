"""barn_gym.vector_env: gymnasium.make_vec's server-side batch, SAME_STEP autoreset with
final obs and info, masked and seeded resets, rendering."""

import gymnasium as gym
import numpy as np
import pytest
from client_helpers import SMALL_WORLDS
from gymnasium.vector import AutoresetMode

import barn_gym  # noqa: F401  (registers the ids)


@pytest.fixture
def compensation():
    venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=3, world_set=SMALL_WORLDS)
    yield venv
    venv.close()


def test_make_vec_uses_the_server_batch_and_declares_same_step(compensation):
    assert type(compensation).__name__ == "BarnVectorEnv" and compensation.face == "compensation"
    assert compensation.num_envs == 3
    assert compensation.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert compensation.single_action_space.shape == (2,)
    assert compensation.action_space.shape == (3, 2)
    assert compensation.single_observation_space["waypoints"].shape == (5, 3)
    assert compensation.observation_space["waypoints"].shape == (3, 5, 3)


def test_same_step_autoreset_reports_final_obs_and_info(compensation):
    obs, info = compensation.reset(seed=4)
    assert compensation.observation_space.contains(obs)
    assert info["_success"].all()
    zeros = np.zeros((3, 2), np.float32)
    for k in range(4):  # a compensation episode is 5 steps of 0.02 s
        obs, reward, terminated, truncated, info = compensation.step(zeros)
        assert not (terminated | truncated).any() and "final_obs" not in info
        np.testing.assert_array_equal(obs["step"][:, 0], k + 1)
    obs, reward, terminated, truncated, info = compensation.step(zeros)
    assert truncated.all() and not terminated.any()
    assert info["_final_obs"].all() and info["_final_info"].all()
    for j in range(3):
        assert info["final_obs"][j]["step"][0] == 5  # the episode's last observation ...
    np.testing.assert_array_equal(obs["step"][:, 0], 0)  # ... and the next one's first
    final = info["final_info"]
    assert final["_tracking_error"].all() and np.isfinite(final["tracking_error"]).all()
    assert all(w.startswith("gen:0:") for w in final["world"])
    assert list(final["episode_lost"]) == ["", "", ""]
    assert compensation.observation_space.contains(obs)


def test_only_ended_envs_are_reset_in_the_same_step():
    venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=2, world_set=SMALL_WORLDS, max_episode_steps=2)
    venv.reset(seed=1)
    _, _, _, truncated, info = venv.step(np.zeros((2, 4)))
    assert not truncated.any()
    obs, _, terminated, truncated, info = venv.step(np.zeros((2, 4)))
    assert truncated.all(), "the client-side time limit cut both episodes"
    assert info["_final_obs"].all()
    assert (info["final_obs"][0]["scan"] != obs["scan"][0]).any()
    venv.close()


def test_seeded_resets_are_reproducible_and_match_single_envs():
    venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=3, world_set="gen:0:50")
    first, _ = venv.reset(seed=7)
    worlds = venv.unwrapped.world_ids
    again, _ = venv.reset(seed=7)
    np.testing.assert_array_equal(first["scan"], again["scan"])
    assert venv.unwrapped.world_ids == worlds
    venv.close()
    # Env j of a batch reset with seed s is the single env reset with seed s + j.
    env = gym.make("barn_gym/Tuning-v0", world_set="gen:0:50")
    obs, info = env.reset(seed=9)
    np.testing.assert_array_equal(obs["scan"], first["scan"][2])
    assert info["world"] == worlds[2]
    env.close()


def test_reset_mask_resets_only_those_envs(compensation):
    compensation.reset(seed=1)
    stepped, *_ = compensation.step(np.zeros((3, 2)))
    obs, info = compensation.reset(options={"reset_mask": np.array([True, False, True])})
    np.testing.assert_array_equal(obs["step"][:, 0], [0, 1, 0])
    np.testing.assert_array_equal(obs["pose"][1], stepped["pose"][1])
    with pytest.raises(ValueError, match="reset_mask"):
        compensation.reset(options={"reset_mask": np.array([True, False])})


def test_world_index_per_env(compensation):
    compensation.reset(seed=0, options={"world_index": [5, 0, 2]})
    assert compensation.unwrapped.world_ids == ("gen:0:5", "gen:0:0", "gen:0:2")


def test_render_gives_one_frame_per_env():
    venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=2, render_mode="rgb_array", world_set=SMALL_WORLDS)
    venv.reset(seed=3)
    frames = venv.render()
    assert len(frames) == 2 and frames[0].shape == frames[1].shape and frames[0].dtype == np.uint8
    venv.close()


def test_returned_arrays_are_not_overwritten_by_later_steps(compensation):
    obs, _ = compensation.reset(seed=2)
    kept = obs["pose"].copy()
    compensation.step(np.zeros((3, 2)))
    np.testing.assert_array_equal(obs["pose"], kept)
