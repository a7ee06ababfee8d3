"""The C++ tools the pipeline runs besides the server: barn-eval (Table I) and barn-policy
(the exporter's check). They are built beside barn-server, so they are looked for beside
the barn-server that barn_gym would start (BARN_SERVER, the package, the build folder,
PATH), then on PATH."""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess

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


def whole_parameters(planner: str) -> set[str]:
    """The navigation parameters that take whole values only (vx_samples, ...), as
    `barn-eval --list-params` lists them: the tuning face rounds an action's value for them,
    and barn-eval's --param refuses a fraction."""
    command = [str(find_tool("barn-eval")), "--list-params", "--planner", planner]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed: {result.stderr.strip()}")
    lines = result.stdout.splitlines()
    header = lines[0].split() if lines else []
    if header[:7] != ["name", "unit", "gazebo", "ideal", "min", "max", "values"]:
        raise RuntimeError(f"{' '.join(command)}: unexpected listing header {lines[:1]!r}")
    return {fields[0] for fields in (line.split() for line in lines[1:]) if len(fields) > 6 and fields[6] == "whole"}
