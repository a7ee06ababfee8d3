"""Gymnasium spaces from the server's spec (proto/PROTOCOL.md "The spec"); nothing about a
face's arrays is written down on the Python side."""

import numpy as np
from gymnasium import spaces


def short_key(key):
    """"obs:scan" -> "scan", "info:world" -> "world"."""
    return key.split(":", 1)[1] if ":" in key else key


def _box(array_spec):
    return spaces.Box(low=np.float32(array_spec["low"]), high=np.float32(array_spec["high"]),
                      shape=tuple(array_spec["shape"]), dtype=np.float32)


def observation_space(spec):
    """A Dict of float32 Boxes, one per observation key of the spec, in its order."""
    return spaces.Dict({short_key(a["key"]): _box(a) for a in spec["observation"]})


def action_space(spec):
    return _box(spec["action"])


def config_fields(spec):
    """{name: field} of the face's config (name, type, default, unit, help)."""
    return {field["name"]: field for field in spec["config"]}
