"""barn_gym.actions: the checks, the tuning face's action <-> parameter map (the twin of
envs/faces/tuning_action.h) and the action that leaves the stack as it is."""

import numpy as np
import pytest

from barn_gym.actions import action_for, checked_actions, default_action, parameter_values
from barn_gym.errors import InvalidAction


def test_the_map_is_linear_from_low_to_high_and_inverts():
    low, high = [0.2, 0.314, 1.0], [2.0, 3.14, 100.0]
    assert parameter_values([-1, 1, 0], low, high) == pytest.approx([0.2, 3.14, 50.5])
    values = [1.1, 1.0, 60.0]
    assert parameter_values(action_for(values, low, high), low, high) == pytest.approx(values)
    # Values outside the range map to the box's faces.
    assert action_for([5.0, 0.0, 50.5], low, high) == pytest.approx([1.0, -1.0, 0.0])


def test_integer_parameters_take_the_nearest_whole_value_as_std_round():
    low, high = [0.0, -4.0], [4.0, 0.0]
    # Half-way between two whole values rounds away from zero: 2.5 -> 3, -2.5 -> -3.
    assert parameter_values([0.25, -0.25], low, high, [True, True]) == [3.0, -3.0]
    assert parameter_values([-0.25, 0.25], low, high, [True, True]) == [2.0, -2.0]
    assert parameter_values([0.25, 0.25], low, high, [False, True]) == [2.5, -2.0]


def test_checks_name_what_is_wrong():
    assert checked_actions([0.5, -1], (2,)).dtype == np.float32
    with pytest.raises(InvalidAction, match="shape"):
        checked_actions([0.5], (2,))
    with pytest.raises(InvalidAction, match="finite"):
        checked_actions([np.nan, 0], (2,))
    with pytest.raises(InvalidAction, match="real numbers"):
        checked_actions(["a", "b"], (2,))


class _FakeVecEnv:
    """What default_action reads of a vector env of the tuning or compensation face."""

    def __init__(self, face):
        self.num_envs = 3
        self.single_action_space = type("Box", (), {"shape": (2,)})()
        self.face = face
        self.config = {"param_low": [0.0, 10.0]}
        self.server_spec = {"config": [{"name": "param_low", "default": [0.0, 0.0]},
                                       {"name": "param_high", "default": [2.0, 20.0]}]}
        self.unwrapped = self

    def reset(self, seed=None):
        return None, {"params": np.array([[0.5, 15.0]] * self.num_envs)}


def test_the_default_action_sets_the_parameters_in_force_or_no_feedback():
    act = default_action(_FakeVecEnv("tuning"))
    assert act({}).tolist() == [[-0.5, 0.0]] * 3  # the given low, the spec's high
    assert default_action(_FakeVecEnv("compensation"))({}).tolist() == [[0.0, 0.0]] * 3
