"""The policy's output side: what the actor's output u in [-1, 1] becomes as the face's action.

The paper's tuner outputs the action itself (`absolute`: a = u). A `residual` tuner outputs
an offset from the fixed stage's setting a0, a = clip(a0 + s u, -1, 1) with s the stage's
residual_scale: the setting a constant tuner would choose is its zero, and one action
moves the parameters by at most s of the box's half-width. The exported policy file holds
the same map (proto/POLICY.md's output_scale and output_offset, then the face's clip), so
the engine acts as training did.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from barn_gym._types import Array


@dataclasses.dataclass(frozen=True)
class ActionMap:
    offset: tuple[float, ...]  # a0, in action units
    scale: float               # s

    @staticmethod
    def residual(setting_action: list[float], scale: float) -> ActionMap:
        if not setting_action:
            raise ValueError("a residual action needs the setting it is around")
        if any(abs(a) > 1.0 for a in setting_action):
            raise ValueError(f"the setting's action {setting_action} is outside [-1, 1]")
        if scale <= 0:
            raise ValueError(f"residual_scale must be positive, got {scale}")
        return ActionMap(tuple(float(a) for a in setting_action), float(scale))

    def __call__(self, policy_actions: Array) -> Array:
        """The face's actions for a batch of policy outputs (n, width), float32 as sent."""
        u = np.asarray(policy_actions, np.float32)
        if u.shape[-1] != len(self.offset):
            raise ValueError(f"the policy outputs {u.shape[-1]} values, the setting has {len(self.offset)}")
        a = np.float32(self.scale) * u + np.asarray(self.offset, np.float32)
        return np.clip(a, -1.0, 1.0).astype(np.float32)

    def raw(self, policy_outputs: Array) -> Array:
        """The exported file's raw outputs (before the face's clip): y * scale + offset."""
        return np.asarray(policy_outputs, np.float64) * self.scale + np.asarray(self.offset, np.float64)
