"""Frozen-policy export (proto/POLICY.md): the inputs' preprocessing, the scan's encoder and
the actor MLP of a trained stage, as one msgpack file the engine runs (barn-eval
--tuning-policy / --compensation-policy, the load_policy op)."""

from __future__ import annotations

from typing import Any

import msgpack
import numpy as np
from torch import nn

from barn_gym.pipeline.action_map import ActionMap
from barn_gym.pipeline.features import InputSpec
from barn_gym.wire import pack_array

ACTIVATIONS: dict[type[nn.Module], str] = {
    nn.ReLU: "relu", nn.Tanh: "tanh", nn.Sigmoid: "sigmoid", nn.ELU: "elu", nn.Identity: "linear",
}


def array(a: Any) -> dict[str, Any]:
    """A float32 array in the wire form (every array of a policy file is float32)."""
    return pack_array(np.asarray(a, np.float32))


def dense_layers(network: nn.Sequential) -> list[dict[str, Any]]:
    """nn.Sequential of Linear layers each followed by at most one supported activation."""
    layers: list[dict[str, Any]] = []
    for module in network:
        if isinstance(module, nn.Linear):
            bias = module.bias.detach().numpy() if module.bias is not None else np.zeros(module.out_features)
            layers.append({"weight": array(module.weight.detach().numpy()), "bias": array(bias),
                           "activation": "linear"})
            continue
        if isinstance(module, nn.LeakyReLU):
            if module.negative_slope != 0.01:
                raise ValueError(f"LeakyReLU(negative_slope={module.negative_slope}): the engine's is 0.01")
            name = "leaky_relu"
        elif isinstance(module, nn.ELU) and module.alpha != 1.0:
            raise ValueError(f"ELU(alpha={module.alpha}): the engine's is 1.0")
        elif type(module) in ACTIVATIONS:
            name = ACTIVATIONS[type(module)]
        else:
            raise ValueError(f"cannot export a {type(module).__name__} (Linear and "
                             f"{', '.join(sorted(set(ACTIVATIONS.values()) | {'leaky_relu'}))} only)")
        if not layers or layers[-1]["activation"] != "linear":
            raise ValueError(f"{type(module).__name__} must follow a Linear layer")
        layers[-1]["activation"] = name
    if not layers:
        raise ValueError("the network has no Linear layer")
    return layers


def input_entry(spec: InputSpec, encoder: nn.Sequential | None) -> dict[str, Any]:
    entry: dict[str, Any] = {"key": spec.key, "size": spec.size, "offset": spec.offset, "scale": spec.scale,
                             "clip_low": spec.clip_low, "clip_high": spec.clip_high}
    if spec.encoded:
        if encoder is None:
            raise ValueError(f"{spec.key} is encoded but there is no encoder")
        entry["encoder"] = dense_layers(encoder)
    return entry


def policy_bytes(face: str, face_config: dict[str, Any], inputs: list[InputSpec], encoder: nn.Sequential | None,
                 actor: nn.Sequential, action_map: ActionMap | None = None) -> bytes:
    """The policy file: inputs in order, then the actor, its output the action as it is or,
    with an action map (a residual tuner's), mapped by it."""
    scale: float = 1.0
    offset: float | dict[str, Any] = 0.0
    if action_map is not None:
        scale, offset = action_map.scale, array(action_map.offset)
    document = {
        "format": "barn-gym-policy", "version": 1, "face": face, "face_config": face_config,
        "inputs": [input_entry(spec, encoder) for spec in inputs],
        "layers": dense_layers(actor), "output_scale": scale, "output_offset": offset,
    }
    return msgpack.packb(document, use_bin_type=True)
