"""barn_gym.pipeline.action_map: a residual tuner's outputs become the face's actions
around the fixed setting, clipped to the box; the exported file's raw outputs are the same
map before the clip."""

import numpy as np
import pytest

from barn_gym.pipeline.action_map import ActionMap


def test_a_residual_moves_at_most_its_scale_around_the_setting_and_stays_in_the_box():
    m = ActionMap.residual([0.5, -0.2, 0.9], 0.25)
    got = m(np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 1.0], [-0.4, 0.8, -1.0]], np.float32))
    assert got.dtype == np.float32
    np.testing.assert_allclose(got, [[0.5, -0.2, 0.9], [0.75, -0.45, 1.0], [0.4, 0.0, 0.65]], atol=1e-7)
    np.testing.assert_allclose(m.raw(np.array([[1.0, -1.0, 1.0]])), [[0.75, -0.45, 1.15]])


def test_a_bad_residual_is_refused_with_what_was_wrong():
    with pytest.raises(ValueError, match="outside"):
        ActionMap.residual([1.5], 0.25)
    with pytest.raises(ValueError, match="positive"):
        ActionMap.residual([0.0], 0.0)
    with pytest.raises(ValueError, match="needs the setting"):
        ActionMap.residual([], 0.25)
    with pytest.raises(ValueError, match="outputs 2 values, the setting has 1"):
        ActionMap.residual([0.0], 0.5)(np.zeros((3, 2)))
