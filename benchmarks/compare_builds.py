"""Two builds of barn-bench side by side on one machine: the closed-loop benchmarks taken in
turn, build A then build B, round after round, so that the machine's drift falls on both.

    python3 benchmarks/compare_builds.py BUILD_A BUILD_B [--rounds 3] [--planners teb,dwa]
        [--out FILE]

BUILD_A and BUILD_B are build folders (their bin/barn-bench is run) or barn-bench binaries.
For each round and build: BM_PipelineFc10Episode and BM_PipelineDwaEpisode (one repetition
per world) and BM_TebPlanningCycle and BM_DwaPlanningCycle, of the planners --planners
names. Reports, per planner and profile, the median over worlds of each world's median
realtime factor across rounds (simulated seconds per CPU second of one core, as `make
bench` reports it) and the planning cycle's median and p99 (medians across rounds), with
B's figure over A's. The BARN dataset is found as barn-bench finds it ($BARN_DATA_DIR, else
../shared/barn).
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

from bench_report import emit

PIPELINES = (("BM_PipelineFc10Episode", "teb"), ("BM_PipelineDwaEpisode", "dwa"))
CYCLES = (("BM_TebPlanningCycle", "teb"), ("BM_DwaPlanningCycle", "dwa"))
PROFILES = (("gazebo", "0"), ("ideal", "1"))


def benchmark_filter(planners: set) -> str:
    names = [bench for bench, planner in PIPELINES + CYCLES if planner in planners]
    return "|".join(names)


def binary(path: str) -> pathlib.Path:
    candidate = pathlib.Path(path)
    if candidate.is_dir():
        candidate = candidate / "bin" / "barn-bench"
    if not candidate.is_file():
        sys.exit(f"compare_builds: no barn-bench at {candidate}")
    return candidate


def run(bench: pathlib.Path, planners: set) -> list:
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([str(bench), f"--benchmark_filter={benchmark_filter(planners)}", "--benchmark_repetitions=1",
                        f"--benchmark_out={out.name}", "--benchmark_out_format=json"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return json.load(open(out.name))["benchmarks"]


def profile_of(name: str) -> str:
    # BM_X/world/profile[/...]: the profile argument is the last numeric part before options.
    parts = [p for p in name.split("/")[1:] if p.split("_")[0].isdigit()]
    return parts[-1].split("_")[0]


def summarise(rounds: list) -> dict:
    """(kind, planner, profile) -> figure: pipeline realtime factor, cycle median and p99."""
    figures = {}
    for bench, planner in PIPELINES:
        for profile, arg in PROFILES:
            per_world = {}
            for runs in rounds:
                for b in runs:
                    if b["name"].startswith(bench + "/") and profile_of(b["name"]) == arg:
                        world = b["name"].split("/")[1]
                        per_world.setdefault(world, []).append(b["realtime_factor"])
            if per_world:
                figures[("rtf", planner, profile)] = statistics.median(
                    statistics.median(v) for v in per_world.values())
    for bench, planner in CYCLES:
        for profile, arg in PROFILES:
            medians, p99s = [], []
            for runs in rounds:
                for b in runs:
                    if b["name"].startswith(bench + "/") and b["name"].split("/")[1] == arg:
                        medians.append(b["median_us"])
                        p99s.append(b["p99_us"])
            if medians:
                figures[("median_us", planner, profile)] = statistics.median(medians)
                figures[("p99_us", planner, profile)] = statistics.median(p99s)
    return figures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build_a")
    parser.add_argument("build_b")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--out", help="also write the table here")
    parser.add_argument("--planners", default="teb,dwa",
                        help="comma-separated: whose benchmarks to run (teb, dwa)")
    args = parser.parse_args()
    if args.rounds < 1:
        sys.exit("compare_builds: --rounds must be at least 1")
    planners = set(args.planners.split(","))
    if not planners or not planners <= {"teb", "dwa"}:
        sys.exit(f"compare_builds: --planners takes teb and/or dwa, not {args.planners!r}")
    a, b = binary(args.build_a), binary(args.build_b)
    rounds_a, rounds_b = [], []
    for k in range(args.rounds):
        print(f"round {k + 1}/{args.rounds}: A", flush=True)
        rounds_a.append(run(a, planners))
        print(f"round {k + 1}/{args.rounds}: B", flush=True)
        rounds_b.append(run(b, planners))
    fa, fb = summarise(rounds_a), summarise(rounds_b)
    labels = {"rtf": "pipeline realtime factor per core (median over 10 worlds)",
              "median_us": "planning cycle median (µs)", "p99_us": "planning cycle p99 (µs)"}
    lines = [f"A: {a}", f"B: {b}", f"rounds: {args.rounds}, A and B in turn", "",
             "| figure | planner | profile | A | B | B / A |", "|---|---|---|---|---|---|"]
    for key in fa:
        if key not in fb:
            continue
        kind, planner, profile = key
        lines.append(f"| {labels[kind]} | {planner} | {profile} | {fa[key]:.1f} | {fb[key]:.1f} "
                     f"| {fb[key] / fa[key]:.2f} |")
    emit(lines, args.out)


if __name__ == "__main__":
    main()
