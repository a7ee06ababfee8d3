"""Client-side checks of actions, so that a wrong one fails with the env's words before it
travels (the server checks again: shape, dtype, finiteness)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from barn_gym.errors import InvalidAction


def checked_actions(action: Any, shape: Sequence[int]) -> np.ndarray:
    """`action` as a float32 array of `shape`; InvalidAction names what is wrong."""
    try:
        a = np.asarray(action)
    except (TypeError, ValueError) as error:
        raise InvalidAction(f"action must be an array of shape {shape}: {error}") from error
    if a.dtype.kind not in "fiu":
        raise InvalidAction(f"action must hold real numbers, got dtype {a.dtype}")
    if a.shape != tuple(shape):
        raise InvalidAction(f"action must have shape {tuple(shape)}, got {a.shape}")
    a = a.astype(np.float32)
    bad = ~np.isfinite(a)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise InvalidAction(f"action{list(index)} is {a[index]}: actions must be finite")
    return a
