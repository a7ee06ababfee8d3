#!/usr/bin/env bash
# The main job on the embedded default worlds (no dataset needed):
#  1. a headless evaluation of the default navigation stack (gazebo profile, TEB, fc10) over the
#     50 default worlds: summary table, JSON report and one picture per world;
#  2. a short train-and-evaluate run through the Python client: TD3 (stable-baselines3)
#     tunes the TEB parameters at 1 Hz on barn_gym/Tuning-v0 (auto-started barn-server),
#     then the trained policy and the default parameters are evaluated on 10 default worlds.
# Everything lands in out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${DEMO_OUT:-out/demo}
mkdir -p "$out"

echo "== the default world set: the first 5 of its 50 worlds =="
"$build/bin/barn-worlds" --worlds gen:0:5 list
echo
echo "== headless evaluation: default stack (gazebo profile, TEB, fc10), 50 default worlds =="
"$build/bin/barn-eval" --worlds default --controller fc10 --out "$out/eval_default.json" \
  --render "$out/render" --quiet
echo
echo "== train and evaluate: TD3 tuning the planner on barn_gym/Tuning-v0 =="
BARN_SERVER="$build/bin/barn-server" .venv/bin/python -m barn_gym.train --face tuning \
  --steps "${DEMO_TRAIN_STEPS:-1500}" --world-set default --eval-worlds 0:10 --out "$out/train"
echo
echo "demo: report $out/eval_default.json, pictures in $out/render/, training in $out/train/"
