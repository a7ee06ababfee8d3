"""Every exported policy is checked before use: the engine's inference (barn-policy) and
PyTorch must agree on recorded inputs within 1e-5 (max abs difference of the outputs).

The reference is PyTorch's forward pass of the exported modules in float64: the function
the file's weights define. The engine computes in float32, and so does training; PyTorch's
float32 pass has its own rounding (its kernels sum in another order), of the same size as
the engine's, so the two float32 passes can differ by the sum of both. That difference is
reported too, not checked."""

from __future__ import annotations

import pathlib
import subprocess
import tempfile
from collections.abc import Callable

import msgpack
import numpy as np

from barn_gym._types import Array
from barn_gym.pipeline.tools import find_tool
from barn_gym.wire import pack_array, unpack_array

TOLERANCE = 1e-5
CHECK_INPUTS = 256  # raw observations recorded for the check


class PolicyMismatch(RuntimeError):
    """The C++ inference of an exported policy differs from PyTorch's."""


def engine_outputs(policy: bytes, inputs: dict[str, Array]) -> Array:
    """barn-policy's outputs for a batch of raw observations (key -> (N, ...))."""
    with tempfile.TemporaryDirectory(prefix="barn-policy-check-") as folder:
        root = pathlib.Path(folder)
        (root / "policy.msgpack").write_bytes(policy)
        # The client names observations without the "obs:" of the face's (and the file's) keys.
        batch = {(k if k.startswith("obs:") else f"obs:{k}"):
                 pack_array(np.asarray(v, np.float32).reshape(len(v), -1)) for k, v in inputs.items()}
        (root / "inputs.msgpack").write_bytes(msgpack.packb(batch, use_bin_type=True))
        result = subprocess.run([str(find_tool("barn-policy")), str(root / "policy.msgpack"),
                                 "--inputs", str(root / "inputs.msgpack"), "--out", str(root / "out.msgpack")],
                                capture_output=True, text=True)
        if result.returncode != 0:
            raise PolicyMismatch(f"barn-policy refused the exported policy: {result.stderr.strip()}")
        return unpack_array(msgpack.unpackb((root / "out.msgpack").read_bytes(), raw=False))


Forward = Callable[[dict[str, Array]], Array]


def max_difference(a: Array, b: Array) -> float:
    difference = np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64))
    return float(difference.max()) if difference.size else 0.0


def check_outputs(got: Array, reference: Array, what: str) -> float:
    """The max abs difference between the engine's outputs and the reference's; raises
    PolicyMismatch naming it (and where) when it exceeds TOLERANCE."""
    expected = np.asarray(reference, np.float64)
    if got.shape != expected.shape:
        raise PolicyMismatch(f"{what}: the engine gives outputs of shape {got.shape}, PyTorch {expected.shape}")
    difference = np.abs(got.astype(np.float64) - expected)
    worst = float(difference.max()) if difference.size else 0.0
    if not np.isfinite(worst) or worst > TOLERANCE:
        # The worst place: a non-finite output first (NaN compares as nothing).
        flat = np.where(np.isfinite(difference), difference, np.inf)
        row, column = np.unravel_index(int(np.argmax(flat)), difference.shape)
        raise PolicyMismatch(f"{what}: PyTorch and the C++ inference differ by {worst:.3g} (> {TOLERANCE:g}) "
                             f"at input {row}, output {column} (PyTorch {expected[row, column]:.7g}, "
                             f"C++ {got[row, column]:.7g})")
    return worst


def check_policy(policy: bytes, inputs: dict[str, Array], torch_forward: Forward, what: str) -> float:
    """check_outputs of the engine on `inputs` against `torch_forward` (the float64
    reference)."""
    return check_outputs(engine_outputs(policy, inputs), torch_forward(inputs), what)


class InputReservoir:
    """A uniform sample of CHECK_INPUTS raw observations out of every one a stage's policy
    acted on (reservoir sampling), so that the check covers the whole stage, whatever its
    length."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.columns: dict[str, list[Array]] = {}
        self.seen = 0

    def add(self, raw: dict[str, Array]) -> None:
        """A batch of observations (key -> (N, ...))."""
        for j in range(len(next(iter(raw.values())))):
            self.seen += 1
            slot = self.seen - 1 if self.seen <= CHECK_INPUTS else int(self.rng.integers(self.seen))
            if slot >= CHECK_INPUTS:
                continue
            for key, value in raw.items():
                column = self.columns.setdefault(key, [])
                if slot < len(column):
                    column[slot] = np.array(value[j])
                else:
                    column.append(np.array(value[j]))

    def arrays(self) -> dict[str, Array]:
        return {k: np.stack(v).astype(np.float32) for k, v in self.columns.items()}
