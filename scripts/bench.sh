#!/usr/bin/env bash
# Runs barn-bench (5 repetitions, medians reported) and writes the results with a
# description of the machine to benchmarks/results/${BENCH_LABEL:-local}/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=benchmarks/results/${BENCH_LABEL:-local}
mkdir -p "$out"
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
  echo "cores: $(nproc)"
  echo "memory: $(free -g | awk '/Mem:/ {print $2}') GiB"
  echo "os: $(. /etc/os-release && echo "$PRETTY_NAME")"
  echo "compiler: $(c++ --version | head -n1)"
} > "$out/machine.txt"
"$build/bin/barn-bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/barn-bench.json" --benchmark_out_format=json "${@:2}" 2>&1 | tee "$out/barn-bench.txt"
echo "bench: results in $out"
# The closed-loop speed as the issue asks for it, per profile: the median over worlds of each
# world's median realtime factor (simulated seconds per wall second, one core).
python3 - "$out/barn-bench.json" <<'PY' | tee -a "$out/barn-bench.txt"
import json, statistics, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
for bench, planner in (("BM_PipelineFc10Episode", "teb"), ("BM_PipelineDwaEpisode", "dwa")):
    for profile, arg in (("gazebo", "0"), ("ideal", "1")):
        factors = [b["realtime_factor"] for b in runs
                   if b["name"].startswith(bench + "/")
                   and b["name"].split("/")[2].split("_")[0] == arg
                   and b.get("aggregate_name") == "median"]
        if factors:
            print(f"pipeline fc10 realtime factor, {planner}, {profile} profile, median over "
                  f"{len(factors)} worlds: {statistics.median(factors):.0f}x "
                  f"(min {min(factors):.0f}x, max {max(factors):.0f}x)")
PY
