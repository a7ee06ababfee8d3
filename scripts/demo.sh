#!/usr/bin/env bash
# The main job on the embedded default worlds (no dataset needed): a headless evaluation of
# the default TEB navigation stack (fc10 controller) over the 50 default worlds, with a
# summary table, the JSON report and one picture per world in out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${DEMO_OUT:-out/demo}
mkdir -p "$out"

echo "== the default world set: the first 5 of its 50 worlds =="
"$build/bin/barn-worlds" --worlds gen:0:5 list
echo
echo "== headless evaluation: default TEB, fc10, 50 default worlds =="
"$build/bin/barn-eval" --worlds default --controller fc10 --out "$out/eval_default.json" \
  --render "$out/render" --quiet
echo
echo "demo: report $out/eval_default.json, pictures in $out/render/"
