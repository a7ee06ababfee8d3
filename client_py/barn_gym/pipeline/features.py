"""The policy's input side, one definition for training and for the exported file: which
observation keys a stage's policy reads, their preprocessing x' = clip((x - offset) * scale)
(proto/POLICY.md), the scan's VAE encoder, and an SB3 VecEnv wrapper that turns the face's
dict observation into the flat feature vector the TD3 networks see.

Training computes the features with exactly the operations the engine applies to the
exported file (float32, same order), so a frozen policy sees in C++ what it saw in training;
barn_gym.pipeline.policy_check verifies it on recorded inputs.
"""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from barn_gym._types import Array
from barn_gym.pipeline.action_map import ActionMap

SCAN = "obs:scan"


def obs_name(key: str) -> str:
    """The client's name of a face observation key ("obs:scan" -> "scan")."""
    return key.split(":", 1)[1] if key.startswith("obs:") else key


@dataclasses.dataclass(frozen=True)
class InputSpec:
    key: str
    size: int
    offset: float = 0.0
    scale: float = 1.0
    clip_low: float = -1e30
    clip_high: float = 1e30
    encoded: bool = False  # the scan: goes through the VAE encoder's mean path


def scan_input(laser_clip: float, beams: int) -> InputSpec:
    """The scan of `beams` ranges (the face's obs:scan), [0, laser_clip] m onto [0, 1]: the
    VAE's input and output scale."""
    return InputSpec(SCAN, beams, 0.0, 1.0 / laser_clip, 0.0, 1.0, encoded=True)


# Scales of the non-scan inputs: each brings its typical magnitude near 1 (units in the
# face specs: velocity m/s and rad/s with the Jackal's 2 m/s and 3.14 rad/s limits; the
# tracking window's poses and waypoints are metres and radians a few tenths in size; goal
# distance up to ~10 m in BARN; step counts 0..5; the infeasible span a few to tens of
# seconds; the challenge clock 0..100 s).
TUNING_EXTRAS = {
    "goal": InputSpec("obs:goal", 2, 0.0, 0.1),
    "velocity": InputSpec("obs:velocity", 2, 0.0, 0.5),
    "params": InputSpec("obs:params", -1, 0.0, 1.0),  # size: the tuned parameter count
    "stuck_for": InputSpec("obs:stuck_for", 1, 0.0, 0.1),
    "time": InputSpec("obs:time", 1, 0.0, 0.01),
}
COMPENSATION_INPUTS = (
    InputSpec("obs:waypoints", 15, 0.0, 1.0),
    InputSpec("obs:step", 1, 0.0, 0.2),
    InputSpec("obs:pose", 3, 0.0, 1.0),
    InputSpec("obs:velocity", 2, 0.0, 0.5),
    InputSpec("obs:feedforward", 2, 0.0, 0.5),
)


def tuning_extras(observe: list[str], tuned_count: int) -> list[InputSpec]:
    """The tuning face's optional inputs named in `observe`, in that order."""
    extras = [TUNING_EXTRAS[k] for k in observe]
    return [dataclasses.replace(e, size=tuned_count) if e.size < 0 else e for e in extras]


def tuning_inputs(laser_clip: float, beams: int, observe: list[str], tuned_count: int) -> list[InputSpec]:
    """The paper's tuning state (the scan's latent) plus the configured extras, in the
    tuning face's observation order."""
    return [scan_input(laser_clip, beams), *tuning_extras(observe, tuned_count)]


def compensation_inputs(laser_clip: float, beams: int) -> list[InputSpec]:
    """The controller's state (paper Fig. 3): scan latent, planned waypoints, time step,
    pose and velocities."""
    return [scan_input(laser_clip, beams), *COMPENSATION_INPUTS]


def preprocess(spec: InputSpec, x: Array) -> Array:
    """x' = clip((x - offset) * scale, clip_low, clip_high) in float32, as the engine does."""
    x = np.asarray(x, np.float32).reshape(len(x), spec.size)
    y = (x - np.float32(spec.offset)) * np.float32(spec.scale)
    return np.clip(y, np.float32(spec.clip_low), np.float32(spec.clip_high)).astype(np.float32)


class FeatureEncoder:
    """Observation dict -> flat features: each input preprocessed (float32, as the engine
    does), the scan through the frozen encoder (mean path), concatenated in order. Training
    runs it in float32; `exact()` is the same function in float64, the reference that the
    exported file's inference is checked against."""

    def __init__(self, inputs: list[InputSpec], encoder: torch.nn.Sequential | None,
                 dtype: torch.dtype = torch.float32) -> None:
        if any(i.encoded for i in inputs) and encoder is None:
            raise ValueError("the scan input needs the VAE encoder")
        self.inputs = inputs
        self.dtype = dtype
        self.encoder = encoder.eval() if encoder is not None else None
        self.size = sum(self._width(i) for i in inputs)

    def exact(self) -> FeatureEncoder:
        encoder = copy.deepcopy(self.encoder).double() if self.encoder is not None else None
        return FeatureEncoder(self.inputs, encoder, torch.float64)

    def _width(self, spec: InputSpec) -> int:
        if spec.encoded:
            assert self.encoder is not None
            last = [m for m in self.encoder if isinstance(m, torch.nn.Linear)][-1]
            return int(last.out_features)
        return spec.size

    @torch.no_grad()
    def __call__(self, obs: dict[str, Array]) -> Array:
        parts = []
        for spec in self.inputs:
            x: Array = preprocess(spec, obs[obs_name(spec.key)]).astype(self.numpy_dtype)
            if spec.encoded:
                assert self.encoder is not None
                x = self.encoder(torch.from_numpy(x)).numpy()
            parts.append(x)
        return np.concatenate(parts, axis=1).astype(self.numpy_dtype)

    @property
    def numpy_dtype(self) -> type:
        return np.float64 if self.dtype == torch.float64 else np.float32


class FeatureVecEnv(VecEnvWrapper):
    """An SB3 VecEnv whose observations are the FeatureEncoder's vectors. Keeps the last
    raw observations (for recording the exporter's check inputs).

    `fixed_length_episodes`: every episode end is terminal for the learner (no bootstrap
    from the final observation). The paper formulates the controller as a fixed-length MDP
    of 5 steps with the time step in the state; the compensation face reports the end of a
    0.1 s window as a truncation (the navigation goes on), but the window's final state
    (step 5) is one the policy never acts in, so a critic bootstrapping from it reads a
    value it was never trained on.

    `action_map`: the policy's outputs become the face's actions through it (a residual
    tuner's, action_map.py); None: they are the actions."""

    def __init__(self, venv: VecEnv, features: FeatureEncoder, fixed_length_episodes: bool = False,
                 action_map: ActionMap | None = None) -> None:
        import gymnasium as gym

        self.features = features
        self.fixed_length_episodes = fixed_length_episodes
        self.action_map = action_map
        space = gym.spaces.Box(-np.inf, np.inf, (features.size,), np.float32)
        super().__init__(venv, observation_space=space)
        self.last_raw: dict[str, Array] | None = None

    def reset(self) -> Array:
        obs = self.venv.reset()
        assert isinstance(obs, dict)
        self.last_raw = obs
        return self.features(obs)

    def step_async(self, actions: Array) -> None:
        self.venv.step_async(actions if self.action_map is None else self.action_map(actions))

    def step_wait(self) -> Any:
        obs, reward, done, infos = self.venv.step_wait()
        assert isinstance(obs, dict)
        self.last_raw = obs
        for info in infos:
            if self.fixed_length_episodes and "TimeLimit.truncated" in info:
                info["TimeLimit.truncated"] = False
            if "terminal_observation" in info:
                terminal = {k: v[None] for k, v in info["terminal_observation"].items()}
                info["terminal_observation"] = self.features(terminal)[0]
        return self.features(obs), reward, done, infos
