#!/usr/bin/env bash
# The main job on the embedded default worlds (no dataset needed). Until the navigation
# stack lands this shows the world pipeline end to end: the default set, one world as text
# and picture, fresh generated worlds written in the BARN layout and read back, and the
# difficulty metrics of the set.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
worlds=$build/bin/barn-worlds
out=${DEMO_OUT:-out/demo}
mkdir -p "$out"

echo "== the default world set: the first 10 of its 50 worlds =="
"$worlds" --worlds gen:0:10 list
echo
echo "== world 0 =="
"$worlds" show 0 --png "$out/world_0.png"
echo
echo "== 5 fresh worlds from seed 2026, written in the BARN layout and read back =="
"$worlds" generate --seed 2026 --count 5 --out "$out/generated"
BARN_DATA_DIR="$out/generated" "$worlds" --worlds barn:0,1,2,3,4 list
echo
echo "== difficulty metrics of the default set (summary) =="
"$worlds" metrics | awk 'NR > 1 { for (k = 2; k <= 6; ++k) { s[k] += $k; if (NR == 2 || $k < lo[k]) lo[k] = $k; if ($k > hi[k]) hi[k] = $k } n++ }
  END { split("closest_obstacle average_visibility dispersion characteristic_dimension tortuosity", name, " ");
        printf "%-26s %8s %8s %8s\n", "metric (cells)", "min", "mean", "max";
        for (k = 2; k <= 6; ++k) printf "%-26s %8.3f %8.3f %8.3f\n", name[k-1], lo[k], s[k] / n, hi[k] }'
echo
echo "demo: pictures and files are in $out"
