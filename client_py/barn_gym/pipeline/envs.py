"""The stages' envs: the server-backed vector envs of the two faces with the run's world
set and profile, frozen policies loaded, as SB3 VecEnvs of feature vectors."""

from __future__ import annotations

from typing import Any

import numpy as np

from barn_gym.pipeline.config import RunSettings
from barn_gym.sb3 import BarnSB3VecEnv, make_sb3_vec_env

TUNING_ID = "barn_gym/Tuning-v0"
COMPENSATION_ID = "barn_gym/Compensation-v0"


def env_kwargs(run: RunSettings, world_set: str | None = None) -> dict[str, Any]:
    kwargs: dict[str, Any] = {"world_set": world_set or run.world_set, "profile": run.profile,
                              "planner": run.planner, "laser_noise": run.laser_noise,
                              "server_workers": run.workers}
    if run.data_dir:
        kwargs["data_dir"] = run.data_dir
    return kwargs


def make_env(env_id: str, envs: int, run: RunSettings, policies: dict[str, bytes] | None = None,
             world_set: str | None = None, **config: Any) -> BarnSB3VecEnv:
    """`envs` envs of `env_id`, the frozen `policies` (role -> file bytes) loaded before the
    first reset."""
    venv = make_sb3_vec_env(env_id, n_envs=envs, **env_kwargs(run, world_set), **config)
    for role, data in (policies or {}).items():
        venv.venv.load_policy(role, data)
    return venv


def scan_spec_of(env: Any) -> tuple[int, float]:
    """The face's scan: its beam count (obs:scan's shape) and its laser clip (m, the face's
    config, given or the server's default), read from a client env's server spec."""
    spec = env.server_spec
    shape = next(a["shape"] for a in spec["observation"] if a["key"] == "obs:scan")
    defaults = {f["name"]: f["default"] for f in spec["config"]}
    return int(shape[0]), float(env.config.get("laser_clip", defaults["laser_clip"]))


def face_config(venv: BarnSB3VecEnv, keys: tuple[str, ...]) -> dict[str, Any]:
    """The face config values (given or the server's defaults) a frozen policy records."""
    defaults = {f["name"]: f["default"] for f in venv.venv.server_spec["config"]}
    given = venv.venv.config
    out: dict[str, Any] = {}
    for key in keys:
        value = given.get(key, defaults[key])
        if isinstance(value, (list, tuple)):
            if not value:
                continue  # an empty list is the face's default (and carries no element type)
            value = [float(v) if isinstance(v, (int, float, np.floating)) else v for v in value]
        elif isinstance(value, (int, float, np.floating)) and not isinstance(value, bool):
            value = float(value)
        out[key] = value
    return out


TUNING_POLICY_KEYS = ("planner", "tuned_params", "param_low", "param_high", "observe", "laser_clip")
COMPENSATION_POLICY_KEYS = ("max_feedback_linear", "max_feedback_angular", "laser_clip", "feedback_without_band")
