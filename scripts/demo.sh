#!/usr/bin/env bash
# The main job on the embedded default worlds (no dataset needed):
#  1. a headless evaluation of the default navigation stack (gazebo profile, TEB, fc10) over the
#     50 default worlds: summary table, JSON report and one picture per world;
#  2. the seed paper's method end to end on a few minutes' budget (barn-train with
#     client_py/barn_gym/configs/demo.toml): the scan VAE, the best constant setting (fixed),
#     TD3 parameter tuning (PT), the RL
#     compensation controller (RC), PT again over RC (2PT), each policy exported and checked
#     against the engine's inference, then Table I through barn-eval on generated worlds
#     none of the stages trained on.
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
echo "== the seed paper's method: VAE -> fixed -> PT -> RC -> 2PT -> Table I (barn-train demo.toml) =="
echo "The seed paper: W. Lu, Y. Wei, J. Xu, W. Jia, L. Li, R. Xiong and Y. Wang, \"Reinforcement Learning"
echo "for Adaptive Planner Parameter Tuning: A Perspective on Hierarchical Architecture\" (Zhejiang"
echo "University). Table I's rows: TEB+FC the untuned stack (TEB, 10 Hz feedforward controller);"
echo "Fixed+FC the best constant setting of the tuned parameters found on the training worlds (not in"
echo "the paper: the floor a tuner must beat); PT+FC the learned 1 Hz parameter tuner; PT+RC the tuner"
echo "with the learned 50 Hz feedback controller; 2PT+RC the tuner trained again over that controller."
echo "This demo's budget (minutes, generated worlds) shows every stage working; it is not meant to"
echo "reproduce the paper's figures: configs/paper.toml on the BARN dataset (make train) is."
# --force: a demo starts from scratch each time (barn-train --resume continues a run instead).
BARN_SERVER="$build/bin/barn-server" .venv/bin/barn-train client_py/barn_gym/configs/demo.toml \
  --out "$out/train" --force
echo
echo "demo: report $out/eval_default.json, pictures in $out/render/, training in $out/train/" \
  "(Table I: $out/train/eval/table1.md and .png; learning curves: $out/train/*/curve.png)"
