"""barn_gym.pipeline.asymmetric_policy: the actor reads the leading features, the critics all
of them, and the model trains, saves and loads like the symmetric one."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3 import TD3
from stable_baselines3.common.vec_env import DummyVecEnv

from barn_gym.pipeline.asymmetric_policy import AsymmetricTD3Policy, LeadingFeatures
from barn_gym.pipeline.learner import OverlappedTD3, StagedReplayBuffer
from barn_gym.pipeline.td3_stage import start_actor_at

ACTOR, CRITIC_ONLY = 2, 3


class Padded(gym.ObservationWrapper):
    """Pendulum with CRITIC_ONLY entries appended: (cos, sin) are the actor's, the angular
    velocity and two constants the critics' alone."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (ACTOR + CRITIC_ONLY,), np.float32)

    def observation(self, observation: np.ndarray) -> np.ndarray:
        return np.concatenate([observation[:ACTOR], observation[ACTOR:], [1.0, -1.0]]).astype(np.float32)


def model(seed: int = 3) -> OverlappedTD3:
    env = DummyVecEnv([lambda: gym.wrappers.TimeLimit(Padded(gym.make("Pendulum-v1")), 20)])
    return OverlappedTD3(AsymmetricTD3Policy, env, learning_starts=8, batch_size=4,
                         replay_buffer_class=StagedReplayBuffer,
                         policy_kwargs={"net_arch": [16, 16], "actor_features": ACTOR}, seed=seed, device="cpu")


def states(count: int = 64) -> torch.Tensor:
    return torch.as_tensor(np.random.default_rng(0).uniform(-2, 2, (count, ACTOR + CRITIC_ONLY)),
                           dtype=torch.float32)


def test_the_actor_reads_the_leading_features_and_the_critics_all():
    m = model()
    assert m.actor.mu[0].in_features == ACTOR
    assert m.actor_target.mu[0].in_features == ACTOR
    assert m.critic.qf0[0].in_features == ACTOR + CRITIC_ONLY + 1
    x = states()
    changed = x.clone()
    changed[:, ACTOR:] += 5.0
    with torch.no_grad():
        torch.testing.assert_close(m.actor(x), m.actor(changed))
        torch.testing.assert_close(m.actor(x), m.actor.mu(x[:, :ACTOR]))  # mu is the exported network
        action = m.actor(x)
        assert not torch.allclose(m.critic.q1_forward(x, action), m.critic.q1_forward(changed, action))


def test_it_trains_starts_at_a_setting_and_loads_back(tmp_path):
    m = model()
    start_actor_at(m, [0.5])
    with torch.no_grad():
        np.testing.assert_allclose(m.actor(states()).numpy(), 0.5, atol=0.1)
    m.learn(total_timesteps=40)
    assert m._n_updates > 0
    m.save(tmp_path / "m.zip")
    loaded = TD3.load(tmp_path / "m.zip", device="cpu")
    assert isinstance(loaded.policy, AsymmetricTD3Policy)
    with torch.no_grad():
        torch.testing.assert_close(loaded.actor(states()), m.actor(states()))
    again = model(seed=9)
    again.set_parameters(str(tmp_path / "m.zip"), exact_match=True, device="cpu")
    with torch.no_grad():
        torch.testing.assert_close(again.critic.q1_forward(states(), m.actor(states())),
                                   m.critic.q1_forward(states(), m.actor(states())))


@pytest.mark.parametrize("width", [0, ACTOR + CRITIC_ONLY + 1])
def test_a_width_that_is_not_a_leading_part_is_refused(width):
    space = gym.spaces.Box(-1, 1, (ACTOR + CRITIC_ONLY,), np.float32)
    with pytest.raises(ValueError, match="leading part"):
        LeadingFeatures(space, width)
