"""barn_gym.env: the single envs through gymnasium.make, checked by gymnasium's and SB3's
env checkers, with spaces from the server's spec, seeding, rendering and policies."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from client_helpers import SMALL_WORLDS
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import barn_gym

REGISTERED = sorted(i for i in gym.registry if i.startswith("barn_gym/"))


def test_both_faces_are_registered_with_vector_entry_points():
    assert REGISTERED == ["barn_gym/Compensation-v0", "barn_gym/Tuning-v0"]
    for env_id in REGISTERED:
        assert gym.spec(env_id).vector_entry_point is not None


@pytest.mark.parametrize("env_id", REGISTERED)
def test_every_registered_id_makes_resets_steps_renders_and_closes(env_id):
    env = gym.make(env_id, render_mode="rgb_array", world_set=SMALL_WORLDS)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    assert info["world"].startswith("gen:0:")
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs)
    assert np.isfinite(reward) and isinstance(terminated, bool) and isinstance(truncated, bool)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    env.close()
    env.close()  # twice is fine


@pytest.mark.parametrize("env_id", REGISTERED)
def test_both_faces_run_dynamic_worlds_and_render_their_arena(env_id):
    env = gym.make(env_id, render_mode="rgb_array", world_set="dyna:medium:4:3")
    obs, info = env.reset(seed=2)
    assert info["world"].startswith("dyna:medium:4:")
    for _ in range(3):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(reward)
        if terminated or truncated:
            obs, info = env.reset()
    frame = env.render()
    assert frame.shape == (440, 470, 3)  # the arena's view, 20 px a metre
    env.close()


@pytest.mark.parametrize("env_id", REGISTERED)
def test_gymnasium_check_env(env_id):
    env = gym.make(env_id, render_mode="rgb_array", world_set=SMALL_WORLDS)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # gymnasium's checker warns about what it dislikes
        check_env(env.unwrapped)
    env.close()


@pytest.mark.parametrize("env_id", REGISTERED)
def test_sb3_check_env(env_id):
    env = gym.make(env_id, world_set=SMALL_WORLDS)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3_check_env(env.unwrapped)
    # The only advice SB3 gives is to flatten the (5, 3) waypoints; its MultiInputPolicy
    # flattens them itself.
    assert all("waypoints" in str(w.message) for w in caught), [str(w.message) for w in caught]
    env.close()


@pytest.mark.parametrize("env_id", REGISTERED)
def test_the_dwa_planner_passes_both_checkers(env_id):
    env = gym.make(env_id, render_mode="rgb_array", world_set=SMALL_WORLDS, planner="dwa")
    if env_id == "barn_gym/Tuning-v0":
        assert env.action_space.shape == (7,)  # APPLR's DWA parameters
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3_check_env(env.unwrapped)
    assert all("waypoints" in str(w.message) for w in caught), [str(w.message) for w in caught]
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert np.isfinite(reward)
    env.close()


def test_spaces_follow_the_config_sent_to_the_server():
    env = gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS, tuned_params=["max_vel_x", "dt_ref"],
                   param_low=[0.3, 0.1], param_high=[1.5, 0.35], laser_clip=4,
                   observe=["goal", "velocity", "params"])
    assert env.action_space.shape == (2,)
    assert set(env.observation_space.spaces) == {"scan", "goal", "velocity", "params"}
    assert env.observation_space["scan"].high.max() == 4.0
    obs, info = env.reset(seed=3)
    obs, *_, info = env.step(np.array([1.0, -1.0]))
    np.testing.assert_allclose(info["params"], [1.5, 0.1])
    assert env.unwrapped.config["laser_clip"] == 4.0
    env.close()


def test_same_seed_same_episode_and_world_index_chooses_the_world():
    env = gym.make("barn_gym/Compensation-v0", world_set=SMALL_WORLDS)
    a, info_a = env.reset(seed=11)
    b, info_b = env.reset(seed=11)
    assert info_a["world"] == info_b["world"]
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    _, info = env.reset(seed=11, options={"world_index": 4})
    assert info["world"] == "gen:0:4"
    env.close()


def test_unseeded_envs_differ():
    worlds = set()
    for _ in range(4):
        env = gym.make("barn_gym/Tuning-v0", world_set="gen:0:50")
        worlds.add(env.reset()[1]["world"])
        env.close()
    assert len(worlds) > 1, "reset() without a seed draws from gymnasium's entropy-seeded generator"


def test_render_fps_and_frames_follow_the_robot():
    env = gym.make("barn_gym/Tuning-v0", render_mode="rgb_array", world_set=SMALL_WORLDS)
    assert env.metadata["render_fps"] == 1.0
    env.reset(seed=2)
    first = env.render()
    env.step(np.zeros(4))
    assert (env.render() != first).any()
    env.close()
    comp = gym.make("barn_gym/Compensation-v0", render_mode="rgb_array", world_set=SMALL_WORLDS)
    assert comp.metadata["render_fps"] == 50.0
    comp.close()


def test_frozen_compensation_policy_drives_rc50(compensation_policy_file):
    env = gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS, controller="rc50",
                   compensation_policy=compensation_policy_file)
    env.reset(seed=1)
    env.step(np.zeros(4))
    env.close()
    # Without a policy rc50 has nothing to run; load_policy supplies one later.
    env = gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS, controller="rc50")
    with pytest.raises(barn_gym.BadRequest, match="policy"):
        env.reset(seed=1)
    env.unwrapped.load_policy("compensation", compensation_policy_file.read_bytes())
    env.reset(seed=1)
    env.close()


def test_bad_policies_are_refused(tmp_path):
    junk = tmp_path / "junk.policy"
    junk.write_bytes(b"junk")
    with pytest.raises(barn_gym.BadPolicy):
        gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS, compensation_policy=junk)
    with pytest.raises(barn_gym.BadConfig, match="missing.policy"):
        gym.make("barn_gym/Tuning-v0", compensation_policy=tmp_path / "missing.policy")
