"""barn_gym.pipeline.headroom: choices made on half the runs and scored on the other half."""

import numpy as np
import pytest

from barn_gym.pipeline.headroom import Runs, estimate, halves


def test_the_runs_split_into_every_choosing_and_scoring_half():
    assert halves(4) == [((0, 1), (2, 3)), ((0, 2), (1, 3)), ((0, 3), (1, 2)), ((1, 2), (0, 3)),
                         ((1, 3), (0, 2)), ((2, 3), (0, 1))]
    assert halves(3)[0] == ((0,), (1, 2))


def test_settings_that_suit_different_worlds_leave_headroom():
    # Candidate 0 succeeds (score 0.4) in worlds 0-4 and fails in 5-9; candidate 1 the other way
    # round: each constant scores 0.2, a per-world choice 0.4.
    score = np.zeros((2, 10, 4))
    score[0, :5] = 0.4
    score[1, 5:] = 0.4
    headroom = estimate(Runs(score, score > 0), shrinkage=0.25)
    assert headroom.best_constant.score == pytest.approx(0.2)
    assert headroom.per_world.score == pytest.approx(0.4)
    assert headroom.per_world.paired_difference == pytest.approx(0.2)
    assert headroom.shrunk.score == pytest.approx(0.4)  # a clear world's choice survives shrinkage
    assert headroom.per_world.success == pytest.approx(1.0)
    assert headroom.in_sample_oracle.score == pytest.approx(0.4)
    assert headroom.splits == 6


def test_noise_alone_leaves_none_held_out_while_the_in_sample_oracle_shows_some():
    rng = np.random.default_rng(5)
    success = rng.random((8, 50, 4)) < 0.7  # eight candidates alike: 70 % everywhere
    score = success * 0.35
    headroom = estimate(Runs(score, success), shrinkage=0.25)
    per_world = headroom.per_world
    assert abs(per_world.paired_difference) < 3 * per_world.paired_se + 1e-12
    assert per_world.paired_difference < 0.02
    assert headroom.in_sample_oracle.score > headroom.best_constant.score + 0.03  # a maximum of noisy means
    # Shrinking toward the best constant gives up less to noise than the plain per-world choice.
    assert headroom.shrunk.score >= per_world.score - 0.01


def test_bad_runs_are_refused():
    with pytest.raises(ValueError, match="at least 2 runs"):
        Runs(np.zeros((2, 3, 1)), np.zeros((2, 3, 1)))
    with pytest.raises(ValueError, match="candidate x world x run"):
        Runs(np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="shrinkage"):
        estimate(Runs(np.zeros((2, 3, 2)), np.zeros((2, 3, 2))), 1.5)
