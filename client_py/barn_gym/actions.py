"""Actions: client-side checks, so that a wrong one fails with the env's words before it
travels (the server checks again: shape, dtype, finiteness); the tuning face's map between
an action and the parameters it sets, written once for the client; the action that leaves the
stack as it is."""

from __future__ import annotations

from collections.abc import Callable, Sequence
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


# The tuning face's parameterisation, the twin of envs/faces/tuning_action.h: action component
# a in [-1, 1] sets parameter i to low + (a + 1) / 2 (high - low), an integer parameter to the
# nearest whole value.


def parameter_values(action: Sequence[float] | np.ndarray, low: Sequence[float], high: Sequence[float],
                     integer: Sequence[bool] | None = None) -> list[float]:
    """The parameters an action sets (-1 -> low, +1 -> high, linearly; integer ones rounded
    half away from zero, as std::round)."""
    values = []
    for i, (a, lo, hi) in enumerate(zip(action, low, high, strict=True)):
        value = float(lo + (a + 1.0) / 2.0 * (hi - lo))
        if integer is not None and integer[i]:
            value = float(np.sign(value) * np.floor(abs(value) + 0.5))
        values.append(value)
    return values


def action_for(values: Sequence[float], low: Sequence[float], high: Sequence[float]) -> list[float]:
    """The action that sets `values` (the inverse map), clipped to [-1, 1]."""
    return [float(np.clip(2.0 * (v - lo) / (hi - lo) - 1.0, -1.0, 1.0))
            for v, lo, hi in zip(values, low, high, strict=True)]


def default_action(venv: Any) -> Callable[[dict[str, Any]], np.ndarray]:
    """A policy for a vector env of either face that leaves the stack as it is: the default
    parameters (the tuning face), no feedback (the compensation face)."""
    n, width = venv.num_envs, venv.single_action_space.shape[0]
    if venv.unwrapped.face == "compensation":
        return lambda obs: np.zeros((n, width), np.float32)
    # info["params"] at reset holds the parameters in force: the defaults. Mapped back into
    # [-1, 1] through the face's ranges.
    config = venv.unwrapped.config
    fields = {f["name"]: f["default"] for f in venv.unwrapped.server_spec["config"]}
    low = np.asarray(config.get("param_low", fields["param_low"]), np.float64)
    high = np.asarray(config.get("param_high", fields["param_high"]), np.float64)
    _, info = venv.reset(seed=0)
    action = np.clip(2 * (info["params"][0] - low) / (high - low) - 1, -1, 1).astype(np.float32)
    return lambda obs: np.tile(action, (n, 1))
