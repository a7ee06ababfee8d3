"""Type aliases of the client: protocol messages are msgpack maps, arrays numpy arrays."""

from __future__ import annotations

import os
from typing import Any, Union

import numpy as np
import numpy.typing as npt

# A decoded protocol message or a part of one (proto/PROTOCOL.md): a msgpack map.
Message = dict[str, Any]
# A face's spec as the server sends it ("name", "config", "observation", "action", ...).
Spec = dict[str, Any]
# A float32 (or other dtype) array of observations, actions or infos.
Array = npt.NDArray[Any]
# Observations by short key ("scan", "waypoints", ...), one row per env.
Observations = dict[str, Array]
# A frozen policy file (proto/POLICY.md): a path or its bytes.
PolicySource = Union[str, "os.PathLike[str]", bytes, bytearray, memoryview]
FloatArray = npt.NDArray[np.float32]
