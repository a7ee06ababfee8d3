#!/usr/bin/env python3
"""A barn-eval report beside per-run results from Gazebo, world by world.

The Gazebo file is the BARN challenge's per-run format (`run.py`'s out file, e.g. the
challenge repository's `res/dwa_out.txt`): one line per run, `world_index succeeded
collided timeout time metric`. Prints both summaries over the worlds in common (rates per
world, then averaged; time over successful runs), the Pearson and Spearman correlations
of the per-world success rate and of the per-world mean time with failed runs at the 100 s
timeout, and the worlds whose success rates differ by more than --show.

  scripts/compare_gazebo_runs.py REPORT.json GAZEBO_OUT.txt [--show 0.3]"""
import argparse
import json
import statistics
import sys

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from difficulty_correlation import pearson, spearman  # noqa: E402

FAILURE_TIME = 100.0  # s, BARN's timeout


def read_gazebo(path: str) -> dict[int, list[dict]]:
    runs: dict[int, list[dict]] = {}
    with open(path) as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if len(fields) != 6:
                raise ValueError(f"line {number}: expected 6 fields, got {len(fields)}")
            world, success, collision, timeout = (int(v) for v in fields[:4])
            runs.setdefault(world, []).append({"success": bool(success), "collision": bool(collision),
                                               "timeout": bool(timeout), "time": float(fields[4])})
    return runs


def read_report(path: str) -> dict[int, list[dict]]:
    with open(path) as f:
        report = json.load(f)
    return {int(w["world"].split(":", 1)[1]): w["runs"] for w in report["worlds"]
            if w["world"].startswith("barn:") and w["runs"]}


def summary(runs: dict[int, list[dict]], worlds: list[int]) -> dict[str, float]:
    def rate(key: str) -> float:
        return statistics.mean(statistics.mean(float(r[key]) for r in runs[w]) for w in worlds)
    times = [statistics.mean(r["time"] for r in runs[w] if r["success"])
             for w in worlds if any(r["success"] for r in runs[w])]
    return {"success": rate("success"), "collision": rate("collision"), "timeout": rate("timeout"),
            "time": statistics.mean(times) if times else float("nan")}


def per_world(runs: dict[int, list[dict]], worlds: list[int]) -> tuple[list[float], list[float]]:
    success = [statistics.mean(float(r["success"]) for r in runs[w]) for w in worlds]
    time = [statistics.mean(r["time"] if r["success"] else FAILURE_TIME for r in runs[w])
            for w in worlds]
    return success, time


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report")
    parser.add_argument("gazebo")
    parser.add_argument("--show", type=float, default=0.3,
                        help="list the worlds whose success rates differ by more than this")
    args = parser.parse_args()
    try:
        ours = read_report(args.report)
    except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
        print(f"compare_gazebo_runs: cannot read {args.report}: {error}", file=sys.stderr)
        return 2
    try:
        gazebo = read_gazebo(args.gazebo)
    except (OSError, ValueError) as error:
        print(f"compare_gazebo_runs: cannot read {args.gazebo}: {error}", file=sys.stderr)
        return 2
    worlds = sorted(set(ours) & set(gazebo))
    if len(worlds) < 3:
        print(f"compare_gazebo_runs: {len(worlds)} worlds in common, at least 3 are needed",
              file=sys.stderr)
        return 2
    print(f"worlds in common: {len(worlds)} (runs per world: ours "
          f"{statistics.mean(len(ours[w]) for w in worlds):g}, gazebo "
          f"{statistics.mean(len(gazebo[w]) for w in worlds):g})")
    print(f"{'':8}{'success':>9}{'collision':>11}{'timeout':>9}{'time':>9}")
    for name, runs in (("ours", ours), ("gazebo", gazebo)):
        s = summary(runs, worlds)
        print(f"{name:8}{s['success']:9.3f}{s['collision']:11.3f}{s['timeout']:9.3f}{s['time']:8.2f}s")
    our_success, our_time = per_world(ours, worlds)
    gz_success, gz_time = per_world(gazebo, worlds)
    try:
        for label, a, b in (("success rate", our_success, gz_success),
                            (f"time (failures = {FAILURE_TIME:g} s)", our_time, gz_time)):
            print(f"per-world {label}: pearson {pearson(a, b):.3f}, spearman {spearman(a, b):.3f}")
    except ValueError as error:
        print(f"compare_gazebo_runs: {error}", file=sys.stderr)
        return 2
    for w, a, b in zip(worlds, our_success, gz_success, strict=True):
        if abs(a - b) > args.show:
            print(f"  barn:{w}: success ours {a:.1f}, gazebo {b:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
