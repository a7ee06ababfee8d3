#!/usr/bin/env python3
"""How much a per-world choice of a constant setting gains over the best single one, on a
grid of settings of TEB's four tuned parameters (issue 35's grid: max_vel_x {0.5, 1, 1.5, 2}
x max_vel_theta {1, 3.14} x weight_obstacle {15, 60} x inflation_radius {0.3, 0.6, 0.9}).
Every setting runs on every world of the set with the same seed (the runs pair up); the
estimate is barn_gym.pipeline.headroom's: chosen on half of each world's runs, scored on the
other half, over every split, with and without shrinkage toward the best constant.

  BARN_DATA_DIR=... .venv/bin/python benchmarks/headroom_grid.py [--worlds barn:val] [--runs 4]
      [--seed 11] [--reports DIR] [--out FILE]

The reports are kept in DIR (a rerun reuses them). Choose nothing on barn:test with it."""

from __future__ import annotations

import argparse
import itertools
import json
import pathlib
import sys

import numpy as np

from barn_gym.pipeline.barn_eval import run_barn_eval, run_table
from barn_gym.pipeline.config import RunSettings
from barn_gym.pipeline.headroom import Runs, estimate

GRID = {"max_vel_x": [0.5, 1.0, 1.5, 2.0], "max_vel_theta": [1.0, 3.14], "weight_obstacle": [15.0, 60.0],
        "inflation_radius": [0.3, 0.6, 0.9]}
SHRINKAGE = 0.25  # the pipeline's default: a stated choice


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", default="barn:val")
    parser.add_argument("--runs", type=int, default=4, help="runs per world (even: half choose, half score)")
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--reports", type=pathlib.Path, default=pathlib.Path("out/headroom_grid"))
    parser.add_argument("--out", type=pathlib.Path, help="also write the table here")
    args = parser.parse_args()
    if args.runs < 2:
        parser.error("--runs must be at least 2")
    args.reports.mkdir(parents=True, exist_ok=True)
    names = list(GRID)
    candidates = [dict(zip(names, values, strict=True)) for values in itertools.product(*GRID.values())]
    lines = [f"headroom of {len(candidates)} constant settings on {args.worlds} x {args.runs} runs, seed {args.seed}",
             "", "| # | " + " | ".join(names) + " | success | collision | time | score |",
             "|---|" + "---|" * (len(names) + 4)]
    scores, successes = [], []
    for k, candidate in enumerate(candidates):
        report = args.reports / f"candidate_{k}.json"
        if not report.is_file():
            run_barn_eval(report, RunSettings(), args.worlds, args.runs, args.jobs, args.seed,
                          params=list(candidate.items()), what=f"setting {k}")
        _, table = run_table(report)
        scores.append(table["score"])
        successes.append(table["success"])
        s = json.loads(report.read_text())["summary"]
        time = "–" if s["time"] is None else f"{s['time']:.1f} s"
        lines.append(f"| {k} | " + " | ".join(f"{candidate[n]:g}" for n in names) +
                     f" | {s['success']:.3f} | {s['collision']:.3f} | {time} | {s['score']:.3f} |")
        print(lines[-1], flush=True)
    h = estimate(Runs(np.array(scores), np.array(successes)), SHRINKAGE)
    best = candidates[h.best_constant_index]
    lines += ["", f"held out ({h.splits} splits: chosen on half of each world's runs, scored on the other half):", "",
              "| choice | score | success | vs the best constant (score) |", "|---|---|---|---|"]
    for name, c in (("best constant", h.best_constant), ("per-world choice", h.per_world),
                    (f"per-world choice, shrunk (w = {SHRINKAGE:g})", h.shrunk)):
        lines.append(f"| {name} | {c.score:.3f} | {c.success:.3f} | {c.paired_difference:+.3f} ± {c.paired_se:.3f} |")
    lines.append(f"| per-world best, in sample (an oracle: optimistic) | {h.in_sample_oracle.score:.3f} | "
                 f"{h.in_sample_oracle.success:.3f} | |")
    solved = int((np.array(successes).max(axis=(0, 2)) > 0).sum())
    lines += ["", "best constant on all runs: " + ", ".join(f"{n} {best[n]:g}" for n in names),
              f"worlds solved in at least one run by some setting: {solved} of {np.array(successes).shape[1]}"]
    text = "\n".join(lines) + "\n"
    print("\n".join(lines[-11:]))
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
