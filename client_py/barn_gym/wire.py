"""The wire format of proto/PROTOCOL.md: arrays as {"dtype", "shape", "data"} with raw
little-endian bytes (msgpack-cxx would turn whole-number floats into integers otherwise)."""

from __future__ import annotations

from typing import Any

import msgpack
import numpy as np

_DTYPES = {"float32": "<f4", "float64": "<f8", "int32": "<i4", "bool": "|b1", "uint8": "|u1"}


def pack_array(a: Any) -> dict[str, Any]:
    a = np.ascontiguousarray(a)
    name = a.dtype.name
    if name not in _DTYPES:
        raise TypeError(f"arrays of dtype {name} do not travel (expected one of {sorted(_DTYPES)})")
    return {"dtype": name, "shape": list(a.shape), "data": a.astype(_DTYPES[name], copy=False).tobytes()}


def unpack_array(a: dict[str, Any]) -> np.ndarray:
    """A read-only numpy view of the reply's bytes (callers copy it where they keep it)."""
    dtype = np.dtype(_DTYPES[a["dtype"]])
    return np.frombuffer(a["data"], dtype).reshape(a["shape"])


def encode(message: Any) -> bytes:
    packed: bytes = msgpack.packb(message, use_bin_type=True)
    return packed


def decode(payload: bytes) -> Any:
    return msgpack.unpackb(payload, raw=False)
