#!/usr/bin/env bash
# Each fidelity mechanism switched off alone against every mechanism on, on barn:test x 10
# (seed 0) with --diagnostics, for TEB (fc10) and DWA; then the table of docs/fidelity.md.
#   BARN_DATA_DIR=/path/to/BARN scripts/fidelity_ablation.sh [OUT_DIR]
# OUT_DIR defaults to benchmarks/results/<machine>/fidelity_ablation of the committed runs.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-benchmarks/results/dev-2core-xeon/fidelity_ablation}
EVAL=${BARN_BUILD_DIR:-build}/bin/barn-eval
[ -x "$EVAL" ] || { echo "fidelity_ablation: $EVAL is not built (make build)" >&2; exit 2; }
[ -n "${BARN_DATA_DIR:-}" ] || { echo "fidelity_ablation: set BARN_DATA_DIR to the BARN dataset" >&2; exit 2; }
mkdir -p "$OUT"
run() {  # name planner [param=value ...]
  local name=$1 planner=$2
  shift 2
  local args=()
  for p in "$@"; do args+=(--param "$p"); done
  "$EVAL" --worlds barn:test --runs 10 --seed 0 --planner "$planner" --diagnostics --quiet \
    --out "$OUT/$name.json" "${args[@]}" > "$OUT/$name.txt" 2>&1
  sed -i "s|$OUT/||" "$OUT/$name.txt"
}
run teb_all_on teb
for m in footprint_clearing teb_released move_base_timing costmap_phase move_base \
    teb_failure_handling odometry_frame gazebo_drive ros_rates enable_homotopy_class_planning; do
  run "teb_${m}_off" teb "$m=0"
done
run dwa_all_on dwa
for m in footprint_clearing move_base_timing costmap_phase; do
  run "dwa_${m}_off" dwa "$m=0"
done
python3 scripts/report_table.py --diagnostics "$OUT"/teb_*.json "$OUT"/dwa_*.json
