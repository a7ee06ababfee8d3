#!/usr/bin/env python3
"""The default stack on dynamic worlds: TEB and DWA per DynaBARN level (easy, medium, hard:
dyna:LEVEL:SEED:20 x --runs runs, seed 0), beside the DynaBARN paper's reported success
rates (references, read off its bar chart: approximate), and what a simulated second costs
there against the static worlds' (barn:test, or the default generated worlds without the
dataset), measured in the same run, planner by planner, taken in turn.

  .venv/bin/python benchmarks/dyna_bench.py [--runs 10] [--seed 0] [--jobs 2] [--out FILE]

Run it on an otherwise idle machine: the cost ratio is timed."""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from bench_report import emit  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
LEVELS = ("easy", "medium", "hard")
# The DynaBARN paper's success rates (easy / medium / hard), 20 worlds x 10 runs a level, its
# planners tuned on the hard worlds; approximate, read off its bar chart (issue 36's facts).
REPORTED = {"dwa": (0.78, 0.43, 0.17), "teb": (0.40, 0.16, 0.00)}


def evaluate(tool: pathlib.Path, worlds: str, planner: str, runs: int, seed: int, jobs: int,
             out: pathlib.Path) -> dict:
    command = [str(tool), "--worlds", worlds, "--planner", planner, "--runs", str(runs), "--seed", str(seed),
               "--jobs", str(jobs), "--quiet", "--out", str(out)]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"dyna_bench: {' '.join(command)} failed: {result.stderr.strip()}")
    return json.loads(out.read_text())["summary"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--static-runs", type=int, default=2, help="runs per static world for the cost")
    parser.add_argument("--out", help="also write the table here")
    args = parser.parse_args()
    tool = pathlib.Path(os.environ.get("BARN_BUILD_DIR", REPO / "build")) / "bin" / "barn-eval"
    if not tool.is_file():
        raise SystemExit(f"dyna_bench: {tool} is missing: run `make build` first")
    static = "barn:test" if os.environ.get("BARN_DATA_DIR") else "default"
    lines = [f"dyna:LEVEL:{args.seed}:20 x {args.runs} runs, seed {args.seed}, gazebo profile, "
             f"{args.jobs} jobs; cost against {static} x {args.static_runs} in the same run", "",
             "| planner | level | success | collision | timeout | time | score | reported success | "
             "wall ms per simulated s |", "|---|---|---|---|---|---|---|---|---|"]
    costs: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory(prefix="dyna-bench-") as folder:
        root = pathlib.Path(folder)
        for planner in ("teb", "dwa"):
            s = evaluate(tool, static, planner, args.static_runs, args.seed, args.jobs, root / f"{planner}_static.json")
            costs[planner] = {"static": 1e3 * s["wall_seconds"] / s["sim_seconds"]}
            for k, level in enumerate(LEVELS):
                worlds = f"dyna:{level}:{args.seed}:20"
                s = evaluate(tool, worlds, planner, args.runs, args.seed, args.jobs, root / f"{planner}_{level}.json")
                cost = 1e3 * s["wall_seconds"] / s["sim_seconds"]
                costs[planner][level] = cost
                time = "–" if s["time"] is None else f"{s['time']:.1f} s"
                lines.append(f"| {planner} | {level} | {s['success']:.3f} | {s['collision']:.3f} | "
                             f"{s['timeout']:.3f} | {time} | {s['score']:.3f} | ~{REPORTED[planner][k]:.2f} | "
                             f"{cost:.2f} |")
                print(lines[-1], flush=True)
    lines += ["", "| planner | static wall ms per simulated s | dynamic (all levels) / static |", "|---|---|---|"]
    for planner, c in costs.items():
        dynamic = [c[level] for level in LEVELS]
        lines.append(f"| {planner} | {c['static']:.2f} | {min(dynamic) / c['static']:.2f}–"
                     f"{max(dynamic) / c['static']:.2f} |")
    emit(lines, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
