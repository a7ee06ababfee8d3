"""barn_gym.pipeline.tools: the C++ tools found beside the server, then on PATH, else named."""

import os

import pytest

from barn_gym.errors import ServerNotFound
from barn_gym.pipeline import tools


def test_a_tool_is_found_beside_barn_server():
    found = tools.find_tool("barn-eval")
    assert found.name == "barn-eval" and os.access(found, os.X_OK)


def test_a_missing_tool_names_where_it_was_looked_for(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(ServerNotFound, match=r"cannot find barn-nothing; build it .*barn-nothing on PATH"):
        tools.find_tool("barn-nothing")


def test_whole_parameters_are_the_ones_barn_eval_rounds():
    dwa = tools.whole_parameters("dwa")
    assert {"vx_samples", "vtheta_samples"} <= dwa
    assert not {"max_vel_x", "path_distance_bias", "inflation_radius"} & dwa
    assert "weight_obstacle" not in tools.whole_parameters("teb")
