"""Gymnasium spaces from the server's spec (proto/PROTOCOL.md "The spec"); nothing about a
face's arrays is written down on the Python side."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from barn_gym._types import Spec


def short_key(key: str) -> str:
    """"obs:scan" -> "scan", "info:world" -> "world"."""
    return key.split(":", 1)[1] if ":" in key else key


def _box(array_spec: dict[str, Any]) -> spaces.Box:
    return spaces.Box(low=np.float32(array_spec["low"]), high=np.float32(array_spec["high"]),
                      shape=tuple(array_spec["shape"]), dtype=np.float32)


def observation_space(spec: Spec) -> spaces.Dict:
    """A Dict of float32 Boxes, one per observation key of the spec, in its order."""
    return spaces.Dict({short_key(a["key"]): _box(a) for a in spec["observation"]})


def action_space(spec: Spec) -> spaces.Box:
    return _box(spec["action"])


def config_fields(spec: Spec) -> dict[str, dict[str, Any]]:
    """{name: field} of the face's config (name, type, default, unit, help)."""
    return {field["name"]: field for field in spec["config"]}
