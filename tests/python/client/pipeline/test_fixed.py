"""barn_gym.pipeline.fixed: CMA-ES over the action box, and the search's record."""

import csv

import numpy as np
import pytest

from barn_gym.pipeline.fixed import Candidate, cma_es, write_search


def test_cma_es_climbs_to_the_maximum_inside_the_box():
    target = np.array([0.3, -0.6, 0.1])

    def evaluate(x, generation):
        return -float(((x - target) ** 2).sum()), {"distance": float(np.linalg.norm(x - target))}

    candidates = cma_es(evaluate, [0.0, 0.0, 0.0], 0.5, 8, 25, seed=3)
    assert len(candidates) == 8 * 25
    assert [c.generation for c in candidates[:9]] == [0] * 8 + [1]
    best = max(candidates, key=lambda c: c.fitness)
    assert np.linalg.norm(best.x - target) < 0.05
    # The last generation sits near the optimum (the search converged, not just sampled it).
    last = [c for c in candidates if c.generation == 24]
    assert np.mean([c.details["distance"] for c in last]) < 0.1


def test_candidates_are_clipped_to_the_box_and_the_search_repeats_for_a_seed():
    def evaluate(x, generation):
        return float(x.sum()), {}  # best at the corner (1, 1)

    first = cma_es(evaluate, [0.9, 0.9], 1.0, 6, 5, seed=11)
    assert all(np.all(np.abs(c.x) <= 1.0) for c in first)
    assert max(c.fitness for c in first) == pytest.approx(2.0)
    again = cma_es(evaluate, [0.9, 0.9], 1.0, 6, 5, seed=11)
    assert [c.x.tolist() for c in again] == [c.x.tolist() for c in first]


def test_the_search_is_written_with_actions_parameters_and_details(tmp_path):
    candidates = [Candidate(0, np.array([-1.0, 1.0]), 0.25, {"success": 0.5}),
                  Candidate(1, np.array([0.0, 0.0]), 0.3, {"time": 9.0})]
    path = tmp_path / "search.csv"
    write_search(candidates, ["max_vel_x", "weight_obstacle"], [0.2, 1.0], [2.0, 100.0], path)
    rows = list(csv.reader(path.open()))
    assert rows[0] == ["generation", "action_max_vel_x", "action_weight_obstacle", "max_vel_x", "weight_obstacle",
                       "fitness", "success", "time"]
    assert rows[1][3:5] == ["0.2", "100"] and rows[1][7] == "nan"
    assert rows[2][3:6] == ["1.1", "50.5", "0.3"]
