"""barn-eval from the pipeline: one headless evaluation of the stack with frozen policies or
fixed parameters, its summary returned (Table I's rows, the validation runs of the TD3
stages, the fixed stage's search)."""

from __future__ import annotations

import json
import pathlib
import subprocess
from collections.abc import Sequence
from typing import Any

from barn_gym.pipeline.config import RunSettings
from barn_gym.pipeline.tools import find_tool

SUMMARY_KEYS = ("success", "collision", "timeout", "time", "score", "tracking_error", "tracking_error_true",
                "wall_seconds", "sim_seconds")


class EvaluationFailed(RuntimeError):
    """barn-eval exited with an error."""


def run_barn_eval(out: pathlib.Path, run: RunSettings, world_set: str, runs: int, jobs: int, seed: int,
                  tuning: pathlib.Path | None = None, compensation: pathlib.Path | None = None,
                  params: Sequence[tuple[str, float]] = (), what: str = "barn-eval") -> dict[str, float]:
    """Runs barn-eval on `world_set` with the run's profile, planner and laser noise; writes
    the report to `out` and returns its summary (a mean time with no successful run is NaN)."""
    command = [str(find_tool("barn-eval")), "--worlds", world_set, "--runs", str(runs), "--jobs", str(jobs),
               "--profile", run.profile, "--planner", run.planner, "--seed", str(seed), "--out", str(out),
               "--quiet"]
    if not run.laser_noise:
        command.append("--no-noise")
    if run.data_dir:
        command += ["--data", run.data_dir]
    if tuning is not None:
        command += ["--tuning-policy", str(tuning)]
    if compensation is not None:
        command += ["--compensation-policy", str(compensation)]
    for name, value in params:
        command += ["--param", f"{name}={value!r}"]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise EvaluationFailed(f"{what} failed: {result.stderr.strip() or result.stdout.strip()}")
    summary = json.loads(out.read_text())["summary"]
    return {k: float("nan") if summary.get(k) is None else float(summary[k]) for k in SUMMARY_KEYS}


def run_table(report: pathlib.Path) -> tuple[list[str], dict[str, Any]]:
    """A report's runs world by world: the worlds' ids and, for success, collision, timeout,
    score and time, an array of worlds x runs (time NaN where the run failed)."""
    import numpy as np

    data = json.loads(report.read_text())
    worlds = [w["world"] for w in data["worlds"]]
    table: dict[str, Any] = {}
    for key in ("success", "collision", "timeout", "score", "time"):
        table[key] = np.array([[float(r[key]) if (key != "time" or r["success"]) else float("nan")
                                for r in w["runs"]] for w in data["worlds"]], np.float64)
    return worlds, table
