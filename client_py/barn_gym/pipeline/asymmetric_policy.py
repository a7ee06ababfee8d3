"""An asymmetric actor-critic for TD3 (issue 35 item 3): the critics see the whole feature
vector (the actor's state and, after it, what only the critics read: goal, velocity, the
current parameters, how long the plans have been infeasible, the challenge clock), the actor
only its leading part, so the exported actor keeps the paper's state.

Why it can help: an episode's return is decided mostly by what the scan latent does not
show (whether the stack is in its infeasibility loop, how much of the 100 s is left, how far
the goal is), so a critic restricted to the actor's state averages over it; one that sees it
can price an action's consequence, and the actor still acts on the scan alone (the critic
is only used in training). The sizes are a stated choice: the same hidden widths as the
actor's.
"""

from __future__ import annotations

from typing import Any

import torch
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.td3.policies import Actor, TD3Policy


class LeadingFeatures(BaseFeaturesExtractor):
    """The first `width` entries of a flat observation."""

    def __init__(self, observation_space: spaces.Box, width: int) -> None:
        shape = observation_space.shape
        if shape is None or len(shape) != 1 or not 0 < width <= shape[0]:
            raise ValueError(f"the actor's {width} features must be a leading part of the {shape} observation")
        super().__init__(observation_space, width)
        self.width = width

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return observations[..., : self.width]


class AsymmetricTD3Policy(TD3Policy):
    """SB3's TD3 policy whose actor reads the leading `actor_features` entries of the
    observation and whose critics read all of it. The actor's network (`actor.mu`) is the
    same MLP as the symmetric policy's on a smaller input: it exports unchanged."""

    def __init__(self, *args: Any, actor_features: int, **kwargs: Any) -> None:
        self.actor_features = actor_features  # read by make_actor, which the base __init__ calls
        super().__init__(*args, **kwargs)

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Actor:
        assert isinstance(self.observation_space, spaces.Box)
        leading = LeadingFeatures(self.observation_space, self.actor_features)
        actor_kwargs = self._update_features_extractor(self.actor_kwargs, leading)
        return Actor(**actor_kwargs).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data["actor_features"] = self.actor_features
        return data
