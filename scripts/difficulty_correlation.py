#!/usr/bin/env python3
"""How well a barn-eval report follows the BARN dataset's difficulty order.

The dataset numbers its worlds from easiest to hardest. This prints Spearman's rank
correlation between the world index and the world's mean traversal time, a failed run
(collision or timeout) counting as the 100 s timeout, as the issue tracker's fidelity
figure defines it (the BARN authors' Gazebo runs give 0.84).

  scripts/difficulty_correlation.py REPORT.json [--failure-time SECONDS]

Only worlds named barn:N count; the report must hold at least three of them."""
import argparse
import json
import sys


def ranks(values: list[float]) -> list[float]:
    """Ranks from 1, tied values sharing the mean of their ranks."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    result = [0.0] * len(values)
    start = 0
    while start < len(order):
        end = start
        while end + 1 < len(order) and values[order[end + 1]] == values[order[start]]:
            end += 1
        for k in range(start, end + 1):
            result[order[k]] = (start + end) / 2 + 1
        start = end + 1
    return result


def pearson(x: list[float], y: list[float]) -> float:
    """Pearson's correlation coefficient."""
    mx, my = sum(x) / len(x), sum(y) / len(y)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y, strict=True))
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    if sxx == 0 or syy == 0:
        raise ValueError("one of the two series is constant: no correlation")
    return sxy / (sxx * syy) ** 0.5


def spearman(x: list[float], y: list[float]) -> float:
    """Pearson's correlation of the ranks."""
    return pearson(ranks(x), ranks(y))


def world_times(report: dict, failure_time: float) -> tuple[list[float], list[float]]:
    indices, times = [], []
    for world in report["worlds"]:
        name = world["world"]
        if not name.startswith("barn:"):
            continue
        runs = world["runs"]
        if not runs:
            continue
        run_times = [r["time"] if r["success"] else failure_time for r in runs]
        indices.append(float(name.split(":", 1)[1]))
        times.append(sum(run_times) / len(run_times))
    return indices, times


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report")
    parser.add_argument("--failure-time", type=float, default=100.0,
                        help="seconds a failed run counts as (default: BARN's 100 s timeout)")
    args = parser.parse_args()
    try:
        with open(args.report) as f:
            report = json.load(f)
        indices, times = world_times(report, args.failure_time)
    except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
        print(f"difficulty_correlation: cannot read {args.report}: {error}", file=sys.stderr)
        return 2
    if len(indices) < 3:
        print(f"difficulty_correlation: {args.report} has {len(indices)} BARN worlds, "
              "at least 3 are needed", file=sys.stderr)
        return 2
    try:
        rho = spearman(indices, times)
    except ValueError as error:
        print(f"difficulty_correlation: {error}", file=sys.stderr)
        return 2
    print(f"worlds {len(indices)}  spearman(world index, time; failures = "
          f"{args.failure_time:g} s) = {rho:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
