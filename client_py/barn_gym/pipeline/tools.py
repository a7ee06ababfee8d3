"""The C++ tools the pipeline runs besides the server: barn-eval (Table I) and barn-policy
(the exporter's check). They are built beside barn-server, so they are looked for beside
the barn-server that barn_gym would start (BARN_SERVER, the package, the build folder,
PATH), then on PATH."""

from __future__ import annotations

import os
import pathlib
import shutil

from barn_gym.errors import ServerNotFound
from barn_gym.local_server import find_server_executable


def find_tool(name: str) -> pathlib.Path:
    looked = []
    try:
        beside = find_server_executable().parent / name
        looked.append(str(beside))
        if beside.is_file() and os.access(beside, os.X_OK):
            return beside
    except ServerNotFound:
        looked.append("beside barn-server (not found)")
    on_path = shutil.which(name)
    if on_path:
        return pathlib.Path(on_path)
    looked.append(f"{name} on PATH")
    raise ServerNotFound(f"cannot find {name}; build it (`make build`). Looked at: {', '.join(looked)}")
