"""barn_gym.pipeline.stages.headroom: which settings the stage runs."""

import json

import pytest

from barn_gym.pipeline.config import ConfigError
from barn_gym.pipeline.stages.common import DONE
from barn_gym.pipeline.stages.headroom import fixed_candidates, grid_candidates


@pytest.fixture
def root(tmp_path):
    fixed = tmp_path / "fixed"
    fixed.mkdir()
    (fixed / "setting.json").write_text(json.dumps({"defaults": {"max_vel_x": 0.5, "inflation_radius": 0.5}}))
    (fixed / "search.csv").write_text(
        "generation,action_max_vel_x,action_inflation_radius,max_vel_x,inflation_radius,fitness\n"
        "0,0,0,1.1,0.35,0.30\n0,0,0,2,0.6,0.41\n1,0,0,1.1,0.35,0.33\n1,0,0,1.5,0.2,0.38\n")
    (fixed / DONE).write_text("{}")
    return tmp_path


def test_the_fixed_stages_best_distinct_settings_then_the_untuned_one(root):
    assert fixed_candidates(root, 2) == [{"max_vel_x": 2.0, "inflation_radius": 0.6},
                                         {"max_vel_x": 1.5, "inflation_radius": 0.2},
                                         {"max_vel_x": 0.5, "inflation_radius": 0.5}]
    # A repeated setting counts once.
    assert len(fixed_candidates(root, 10)) == 4


def test_a_grid_varies_what_it_names_and_keeps_the_untuned_rest(root):
    assert grid_candidates(root, ["max_vel_x=1,2"]) == [{"max_vel_x": 1.0, "inflation_radius": 0.5},
                                                        {"max_vel_x": 2.0, "inflation_radius": 0.5}]
    assert len(grid_candidates(root, ["max_vel_x=1,2", "inflation_radius=0.3,0.6,0.9"])) == 6
    with pytest.raises(ConfigError, match="'max_vel_y' is not a tuned parameter"):
        grid_candidates(root, ["max_vel_y=1"])


def test_the_exact_settings_are_read_from_the_search_record(root):
    (root / "fixed" / "search.json").write_text(json.dumps([
        {"params": {"max_vel_x": 1.23456789, "inflation_radius": 0.5}, "fitness": 0.2},
        {"params": {"max_vel_x": 2.0, "inflation_radius": 0.6}, "fitness": 0.4}]))
    assert fixed_candidates(root, 1) == [{"max_vel_x": 2.0, "inflation_radius": 0.6},
                                         {"max_vel_x": 0.5, "inflation_radius": 0.5}]
    assert fixed_candidates(root, 5)[1] == {"max_vel_x": 1.23456789, "inflation_radius": 0.5}
