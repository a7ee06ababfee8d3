"""Env kwargs into the face config the server reads (the C++ config of envs/faces/*_spec.cc),
checked by name against the server's spec so that a typo fails before any env is made."""

from __future__ import annotations

import numbers
import pathlib
from typing import Any

import numpy as np

from barn_gym._types import PolicySource, Spec
from barn_gym.errors import BadConfig, BadRequest
from barn_gym.spaces import config_fields


def positive_int(what: str, value: Any) -> int:
    """`value` as an int if it is a positive integer (not a bool); BadRequest otherwise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < 1:
        raise BadRequest(f"{what} must be a positive integer, got {value!r}")
    return int(value)


def positive_seconds(what: str, value: Any) -> float:
    """`value` as a float if it is a positive number of seconds; BadRequest otherwise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not float(value) > 0:
        raise BadRequest(f"{what} must be a positive number of seconds, got {value!r}")
    return float(value)


def _plain(name: str, value: Any) -> Any:
    """A msgpack-friendly copy of a kwarg value (numpy scalars and arrays, tuples, paths)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, (str, pathlib.Path)):
        return str(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        items = [_plain(name, v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)]
        if any(isinstance(v, str) for v in items):
            return items
        # Float lists stay floats even when written as integers (param_low=[1, 2]).
        return [float(v) for v in items]
    raise BadConfig(f"{name}: cannot send a {type(value).__name__} ({value!r}) as config")


def policy_kwargs(spec: Spec) -> dict[str, str]:
    """{kwarg: role}: the client-side kwarg of each frozen-policy role the face declares
    ("compensation" -> compensation_policy=)."""
    return {f"{role}_policy": role for role in spec.get("policy_roles", [])}


def face_config(env_id: str, face: str, spec: Spec,
                kwargs: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(config for the server, {role: policy file} for load_policy) from an env's kwargs."""
    config: dict[str, Any] = {}
    policies: dict[str, Any] = {}
    fields = config_fields(spec)
    policy_kwargs_ = policy_kwargs(spec)
    for name, value in kwargs.items():
        if name in policy_kwargs_:
            if value is not None:
                policies[policy_kwargs_[name]] = value
            continue
        if name not in fields:
            known = sorted(list(fields) + list(policy_kwargs_))
            raise BadConfig(f"{env_id}: unknown keyword argument {name!r}; "
                            f"the {face} face takes {', '.join(known)}")
        if value is None:
            continue  # the server's default
        config[name] = _plain(name, value)
    return config, policies


def read_policy(role: str, source: PolicySource) -> bytes:
    """A frozen policy file's bytes (proto/POLICY.md) from a path or the bytes themselves."""
    if isinstance(source, (bytes, bytearray, memoryview)):
        return bytes(source)
    path = pathlib.Path(source)
    try:
        return path.read_bytes()
    except OSError as error:
        raise BadConfig(f"{role} policy: cannot read {path}: {error.strerror}") from error
