"""barn_gym.pipeline.policy_check: the tolerance and what a mismatch names, the reservoir of
check inputs. (The engine's side runs in test_export and every stage of test_cli.)"""

import numpy as np
import pytest

from barn_gym.pipeline import policy_check


def test_outputs_within_the_tolerance_pass_and_others_are_named():
    got = np.array([[0.1, 0.2], [0.3, 0.4]], np.float32)
    assert policy_check.check_outputs(got, got.astype(np.float64) + 1e-6, "pt policy") < policy_check.TOLERANCE
    with pytest.raises(policy_check.PolicyMismatch, match=r"pt policy: .* differ by 0.1 .* at input 1, output 0"):
        policy_check.check_outputs(got, np.array([[0.1, 0.2], [0.2, 0.4]]), "pt policy")
    with pytest.raises(policy_check.PolicyMismatch, match="shape"):
        policy_check.check_outputs(got, np.zeros((2, 3)), "pt policy")
    with pytest.raises(policy_check.PolicyMismatch):
        policy_check.check_outputs(np.array([[np.nan]], np.float32), np.zeros((1, 1)), "rc policy")
    assert policy_check.max_difference(np.zeros((0, 2)), np.zeros((0, 2))) == 0.0


def test_the_reservoir_keeps_a_uniform_sample_of_every_input_seen():
    reservoir = policy_check.InputReservoir(seed=1)
    total = 10 * policy_check.CHECK_INPUTS
    for start in range(0, total, 8):
        batch = np.arange(start, start + 8, dtype=np.float32)
        reservoir.add({"scan": np.repeat(batch[:, None], 3, axis=1), "step": batch[:, None]})
    arrays = reservoir.arrays()
    assert reservoir.seen == total
    assert arrays["scan"].shape == (policy_check.CHECK_INPUTS, 3) and arrays["scan"].dtype == np.float32
    assert np.array_equal(arrays["scan"][:, 0], arrays["step"][:, 0])  # the keys stay together
    kept = arrays["step"][:, 0]
    assert len(set(kept.tolist())) == policy_check.CHECK_INPUTS
    # Spread over the whole stage, not only its start.
    assert kept.mean() == pytest.approx(total / 2, rel=0.15)
