"""The faces as single gymnasium envs (barn_gym/Tuning-v0, barn_gym/Compensation-v0, ...): a
group of one env on the server. Spaces come from the server's spec."""

from __future__ import annotations

import operator
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from barn_gym._types import Array, PolicySource, Spec
from barn_gym.actions import checked_actions
from barn_gym.connection import DEFAULT_TIMEOUT
from barn_gym.errors import BadRequest
from barn_gym.group import EnvGroup
from barn_gym.security import KeySource
from barn_gym.spaces import action_space, observation_space

RESET_OPTIONS = ("world_index",)


def world_index_int(index: Any) -> int:
    """A world index as a plain int (numpy integers included); BadRequest otherwise."""
    try:
        return operator.index(index)
    except TypeError:
        raise BadRequest(f"world_index must be an integer, got {index!r}") from None


def check_reset_options(options: Any, vector: bool = False) -> dict[str, Any] | None:
    """The reset options dict; BadRequest names an unknown key. Vector envs also take
    reset_mask."""
    if options is None:
        return None
    if not isinstance(options, dict):
        raise BadRequest(f"reset options must be a dict, got {type(options).__name__}")
    known = RESET_OPTIONS + (("reset_mask",) if vector else ())
    unknown = sorted(set(options) - set(known))
    if unknown:
        raise BadRequest(f"unknown reset option {unknown[0]!r} (known: {', '.join(known)})")
    return options


def check_render_mode(render_mode: str | None) -> str | None:
    if render_mode not in (None, "rgb_array"):
        raise BadRequest(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
    return render_mode


def spec_metadata(spec: Spec) -> dict[str, Any]:
    """The env metadata: render modes, and frames per second from the face's step length."""
    return {"render_modes": ["rgb_array"], "render_fps": 1.0 / spec["step_seconds"]}


def info_row(info: dict[str, Any], j: int) -> dict[str, Any]:
    """The info of env j as plain Python values (arrays stay arrays)."""
    row: dict[str, Any] = {}
    for key, values in info.items():
        v = values[j]
        if key == "episode_lost" and not v:
            continue
        row[key] = v.item() if isinstance(v, np.generic) else (v.copy() if isinstance(v, np.ndarray) else v)
    return row


class BarnEnv(gym.Env[dict[str, Any], Array]):
    """One server-side env of a face ("tuning", "compensation": the registered ids pass it).
    kwargs: the face's config (see `barn-server`'s `spec` op or docs/faces.md), a frozen policy
    file per role the face declares (`compensation_policy=`, `tuning_policy=`), and the
    client's own: `address` (endpoint or list; none = an auto-started local server),
    `timeout` (s), `server_workers`, `server_executable`."""

    # gymnasium.make reads the render modes off the class; render_fps comes from the spec.
    metadata: dict[str, Any] = {"render_modes": ["rgb_array"]}

    def __init__(self, face: str, render_mode: str | None = None,
                 address: str | Sequence[str] | None = None, timeout: float = DEFAULT_TIMEOUT,
                 server_workers: int | None = None, server_executable: str | None = None,
                 server_public_key: KeySource = None, client_secret_key: KeySource = None,
                 **kwargs: Any) -> None:
        self.render_mode = check_render_mode(render_mode)
        self._group = EnvGroup(face, 1, kwargs, address=address, timeout=timeout,
                               server_workers=server_workers, server_executable=server_executable,
                               server_public_key=server_public_key, client_secret_key=client_secret_key)
        self.face = face
        self.server_spec = self._group.spec
        self.observation_space = observation_space(self.server_spec)
        self._action_box = action_space(self.server_spec)
        self.action_space = self._action_box
        self.metadata = spec_metadata(self.server_spec)
        self._seeded = False

    @property
    def config(self) -> dict[str, Any]:
        """The face config sent to the server."""
        return dict(self._group.config)

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, Array], dict[str, Any]]:
        super().reset(seed=seed)
        options = check_reset_options(options)
        per_env = None
        if options and "world_index" in options:
            per_env = [{"world_index": world_index_int(options["world_index"])}]
        if seed is None and not self._seeded:
            seed = int(self.np_random.integers(2**63))  # gymnasium's entropy-seeded generator
        obs, info, _ = self._group.reset(seeds=[seed], options=per_env)
        self._seeded = True
        return {k: v[0].copy() for k, v in obs.items()}, info_row(info, 0)

    def step(self, action: Array) -> tuple[dict[str, Array], float, bool, bool, dict[str, Any]]:
        a = checked_actions(action, self._action_box.shape)[None]
        obs, reward, terminated, truncated, info, _ = self._group.step(a)
        return ({k: v[0].copy() for k, v in obs.items()}, float(reward[0]), bool(terminated[0]),
                bool(truncated[0]), info_row(info, 0))

    def render(self) -> Array | None:
        if self.render_mode != "rgb_array":
            gym.logger.warn("render() needs render_mode='rgb_array' at make time")
            return None
        return self._group.render([0])[0]

    def load_policy(self, role: str, policy: PolicySource) -> None:
        """Loads a frozen policy file (path or bytes; proto/POLICY.md) into the env."""
        self._group.load_policy(role, policy)

    def close(self) -> None:
        group = getattr(self, "_group", None)
        if group is not None:
            group.close()
        super().close()
