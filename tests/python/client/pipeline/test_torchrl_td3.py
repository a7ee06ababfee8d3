"""barn_gym.pipeline.torchrl_td3: the networks it builds (the stage itself runs in test_cli's
torchrl pt stage)."""

import torch
from torch import nn

from barn_gym.pipeline.torchrl_td3 import _Critic, mlp


def test_the_actor_mlp_maps_features_into_the_action_box():
    actor = mlp([6, 16, 16, 2], nn.Tanh)
    assert [type(m) for m in actor] == [nn.Linear, nn.ReLU, nn.Linear, nn.ReLU, nn.Linear, nn.Tanh]
    out = actor(100 * torch.randn(32, 6))
    assert out.shape == (32, 2) and out.abs().max() <= 1.0


def test_the_critic_reads_the_features_and_the_action():
    critic = _Critic(6, 2, [16])
    q = critic(torch.randn(5, 6), torch.randn(5, 2))
    assert q.shape == (5, 1)
    first = [m for m in critic.q if isinstance(m, nn.Linear)][0]
    assert first.in_features == 8
