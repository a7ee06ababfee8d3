"""Bad input from Python gets a clear barn_gym exception naming what was wrong, and the
env carries on."""

import gymnasium as gym
import numpy as np
import pytest
from client_helpers import SMALL_WORLDS

import barn_gym
from barn_gym import errors


@pytest.fixture(scope="module")
def tuning():
    env = gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS)
    env.reset(seed=0)
    yield env
    env.close()


@pytest.mark.parametrize("action, needle", [
    (np.zeros(3), "shape (4,)"),
    (np.zeros((1, 4)), "shape (4,)"),
    (np.array(["a", "b", "c", "d"]), "dtype <U1"),
    (np.array([True, False, True, False]), "dtype bool"),
    (np.array([0, np.nan, 0, 0]), "action[1] is nan"),
    (np.array([0, 0, 0, np.inf]), "action[3] is inf"),
    ("fast", "dtype <U4"),
])
def test_bad_actions_raise_invalid_action(tuning, action, needle):
    with pytest.raises(barn_gym.InvalidAction) as caught:
        tuning.unwrapped.step(action)
    assert needle in str(caught.value)
    assert isinstance(caught.value, ValueError)
    tuning.step(np.zeros(4))  # the env is fine afterwards


def test_server_side_checks_back_the_client(tuning):
    group = tuning.unwrapped._group
    with pytest.raises(barn_gym.InvalidAction, match="must be finite"):
        group.step(np.full((1, 4), np.nan, np.float32))
    with pytest.raises(barn_gym.InvalidAction, match="shape"):
        group.step(np.zeros((1, 3), np.float32))


def test_vector_env_checks_the_batch_shape():
    venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=2, world_set=SMALL_WORLDS)
    venv.reset(seed=0)
    with pytest.raises(barn_gym.InvalidAction, match=r"shape \(2, 2\)"):
        venv.step(np.zeros((3, 2)))
    venv.close()


@pytest.mark.parametrize("kwargs, error, needle", [
    ({"wrold_set": "gen:0:3"}, errors.BadConfig, "unknown keyword argument 'wrold_set'"),
    ({"laser_clip": -1.0}, errors.BadConfig, "laser_clip"),
    ({"controller": "pid"}, errors.BadConfig, "pid"),
    ({"world_set": "barn:9999"}, errors.BadConfig, "9999"),
    ({"tuned_params": ["max_vel_x"], "param_low": [0.2, 0.3]}, errors.BadConfig, "one value per tuned parameter"),
    ({"tuned_params": ["max_vel_xx"], "param_low": [0.2, 0.3]}, errors.BadConfig, "unknown parameter 'max_vel_xx'"),
    ({"tuned_params": ["no_such_param"], "param_low": [0], "param_high": [1]}, errors.BadConfig,
     "unknown parameter 'no_such_param'"),
    ({"laser_clip": object()}, errors.BadConfig, "laser_clip"),
    ({"address": "localhost"}, errors.BadRequest, "address"),
    ({"timeout": -1}, errors.BadRequest, "timeout"),
])
def test_bad_kwargs_raise_clear_errors(kwargs, error, needle):
    with pytest.raises(error) as caught:
        gym.make("barn_gym/Tuning-v0", **kwargs)
    assert needle in str(caught.value)


def test_only_rgb_array_rendering():
    from barn_gym.env import BarnEnv
    with pytest.raises(barn_gym.BadRequest, match="render_mode"):
        BarnEnv("tuning", render_mode="human")


def test_unknown_kwarg_lists_the_known_ones():
    with pytest.raises(barn_gym.BadConfig) as caught:
        gym.make_vec("barn_gym/Compensation-v0", num_envs=2, w_trakcing=1.0)
    assert "w_tracking" in str(caught.value) and "tuning_policy" in str(caught.value)


def test_bad_reset_options_and_counts(tuning):
    with pytest.raises(barn_gym.BadRequest, match="unknown reset option 'world'"):
        tuning.reset(options={"world": 3})
    with pytest.raises(barn_gym.BadRequest, match="world_index 60"):
        tuning.reset(options={"world_index": 60})
    with pytest.raises(barn_gym.BadRequest, match="positive integer"):
        gym.make_vec("barn_gym/Tuning-v0", num_envs=0)
    with pytest.raises(barn_gym.BadRequest, match="outside the batch"):
        tuning.unwrapped._group.render([1])


def test_a_closed_env_says_so():
    env = gym.make("barn_gym/Compensation-v0", world_set=SMALL_WORLDS)
    env.reset(seed=0)
    env.close()
    with pytest.raises(barn_gym.BadRequest, match="closed"):
        env.unwrapped.step(np.zeros(2))


def test_reset_options_are_converted_or_refused(tuning):
    _, info = tuning.reset(seed=0, options={"world_index": np.int64(3)})
    assert info["world"] == "gen:0:3"
    with pytest.raises(barn_gym.BadRequest, match="world_index must be an integer"):
        tuning.reset(options={"world_index": 2.5})
    with pytest.raises(barn_gym.BadRequest, match="unknown reset option 'reset_mask'"):
        tuning.reset(options={"reset_mask": np.array([True])})


def test_vector_reset_options_are_checked():
    venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=2, world_set=SMALL_WORLDS)
    venv.reset(seed=0, options={"world_index": [None, 2]})
    assert venv.unwrapped.world_ids[1] == "gen:0:2"
    with pytest.raises(barn_gym.BadRequest, match="one entry"):
        venv.reset(options={"world_index": [1, 2, 3]})
    with pytest.raises(barn_gym.BadRequest, match="resets no env"):
        venv.reset(options={"reset_mask": np.array([False, False])})
    with pytest.raises(barn_gym.BadRequest, match="max_episode_steps"):
        gym.make_vec("barn_gym/Compensation-v0", num_envs=2, max_episode_steps="x")
    with pytest.raises(barn_gym.BadRequest, match="timeout"):
        gym.make_vec("barn_gym/Compensation-v0", num_envs=2, timeout="5")
    venv.close()


def test_a_relative_data_dir_means_the_callers_folder_for_the_local_server(barn_data_dir, monkeypatch):
    monkeypatch.chdir(barn_data_dir.parent)
    env = gym.make("barn_gym/Tuning-v0", world_set="barn:0", data_dir=barn_data_dir.name)
    try:
        assert env.unwrapped.config["data_dir"] == str(barn_data_dir.resolve())
        env.reset(seed=0)
    finally:
        env.close()


def test_a_data_dir_that_is_missing_or_no_dataset_says_which(tmp_path):
    with pytest.raises(errors.BadConfig, match="is not an existing folder"):
        gym.make("barn_gym/Tuning-v0", world_set="barn:0", data_dir=str(tmp_path / "missing"))
    with pytest.raises(errors.BadConfig, match="is not a BARN dataset folder: .*holds no world_0.world"):
        gym.make("barn_gym/Tuning-v0", world_set="barn:0", data_dir=str(tmp_path))
