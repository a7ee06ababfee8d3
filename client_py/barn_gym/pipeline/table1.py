"""Table I: the four rows of the paper's alternating-training table, each a headless
barn-eval over the eval world set, beside the paper's figures; written as markdown, JSON
and a PNG chart. Several seeds: every cell as mean ± std over them."""

from __future__ import annotations

import json
import pathlib
import subprocess
from typing import Any

import numpy as np

from barn_gym.pipeline.tools import find_tool

# Table I of the seed paper (success rate %, completion time s), BARN test set in Gazebo.
PAPER = {"TEB+FC": (70.0, 26.7), "PT+FC": (84.0, 13.2), "PT+RC": (90.0, 12.9), "2PT+RC": (98.0, 10.2)}
# Which frozen policies each row runs (stage whose policy.msgpack it is).
ROWS = (("TEB+FC", None, None), ("PT+FC", "pt", None), ("PT+RC", "pt", "rc"), ("2PT+RC", "pt2", "rc"))
METRICS = ("success", "collision", "timeout", "time", "score", "tracking_error")


def evaluate_row(method: str, tuning: pathlib.Path | None, compensation: pathlib.Path | None,
                 out: pathlib.Path, run: dict[str, Any], settings: dict[str, Any], seed: int) -> dict[str, Any]:
    command = [str(find_tool("barn-eval")), "--worlds", settings["world_set"], "--runs", str(settings["runs"]),
               "--jobs", str(settings["jobs"]), "--profile", run["profile"], "--planner", run["planner"],
               "--seed", str(seed), "--out", str(out), "--quiet"]
    if not run["laser_noise"]:
        command.append("--no-noise")
    if run["data_dir"]:
        command += ["--data", run["data_dir"]]
    if tuning is not None:
        command += ["--tuning-policy", str(tuning)]
    if compensation is not None:
        command += ["--compensation-policy", str(compensation)]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"barn-eval for {method} failed: {result.stderr.strip() or result.stdout.strip()}")
    report = json.loads(out.read_text())
    return {k: float(report["summary"][k]) for k in (*METRICS, "wall_seconds", "sim_seconds")}


def combine(per_seed: list[dict[str, dict[str, float]]], run: dict[str, Any], settings: dict[str, Any],
            seeds: list[int]) -> dict[str, Any]:
    """Rows of mean and std (population, over seeds) of every metric."""
    rows = []
    for method, _, _ in ROWS:
        measured = {}
        for metric in METRICS:
            values = np.array([s[method][metric] for s in per_seed], float)
            measured[metric] = {"mean": float(values.mean()), "std": float(values.std()),
                                "per_seed": values.tolist()}
        rows.append({"method": method, "measured": measured,
                     "paper": {"success": PAPER[method][0], "time": PAPER[method][1]}})
    return {"world_set": settings["world_set"], "runs": settings["runs"], "profile": run["profile"],
            "planner": run["planner"], "seeds": seeds, "seeds_count": len(seeds), "rows": rows}


def markdown(table: dict[str, Any]) -> str:
    def cell(m: dict[str, Any], scale: float = 1.0, digits: int = 1) -> str:
        if len(m["per_seed"]) > 1:
            return f"{m['mean'] * scale:.{digits}f} ± {m['std'] * scale:.{digits}f}"
        return f"{m['mean'] * scale:.{digits}f}"
    lines = [
        f"Table I on {table['world_set']} ({table['runs']} runs per world, profile {table['profile']}, "
        f"planner {table['planner']}, seeds {', '.join(map(str, table['seeds']))}); paper: Gazebo, BARN test set.",
        "",
        "| Method | Success (%) | Collision (%) | Timeout (%) | Time (s) | Score "
        "| Tracking error (m) | Paper success (%) | Paper time (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for row in table["rows"]:
        m = row["measured"]
        lines.append(f"| {row['method']} | {cell(m['success'], 100)} | {cell(m['collision'], 100)} | "
                     f"{cell(m['timeout'], 100)} | {cell(m['time'])} | {cell(m['score'], 1, 3)} | "
                     f"{cell(m['tracking_error'], 1, 4)} | {row['paper']['success']:.0f} | "
                     f"{row['paper']['time']:.1f} |")
    return "\n".join(lines) + "\n"


def write_table(table: dict[str, Any], folder: pathlib.Path) -> None:
    from barn_gym.pipeline.plots import table_chart

    (folder / "table1.json").write_text(json.dumps(table, indent=2) + "\n")
    (folder / "table1.md").write_text(markdown(table))
    table_chart(table, folder / "table1.png")
