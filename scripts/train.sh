#!/usr/bin/env bash
# make train: the seed paper's method at paper scale (client_py/barn_gym/configs/paper.toml)
# on BARN's split, about 75 minutes per seed on 2 cores. SEEDS=0,1,2 runs three seeds and
# reports Table I as mean ± std. A rerun continues where the last one stopped (--resume).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${TRAIN_OUT:-out/paper}
if [ -z "${BARN_DATA_DIR:-}" ]; then
  if [ -d ../shared/barn/worlds ]; then
    BARN_DATA_DIR=$(cd ../shared/barn && pwd)
  else
    echo "train: paper.toml trains on BARN's worlds: set BARN_DATA_DIR to the dataset" \
      "(https://github.com/Daffan/the-barn-challenge)" >&2
    exit 2
  fi
fi
export BARN_DATA_DIR
resume=()
[ -f "$out/config.toml" ] && resume=(--resume)
BARN_SERVER="$build/bin/barn-server" .venv/bin/barn-train client_py/barn_gym/configs/paper.toml \
  --out "$out" --seeds "${SEEDS:-0}" "${resume[@]}"
