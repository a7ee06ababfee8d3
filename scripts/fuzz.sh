#!/usr/bin/env bash
# Builds the libFuzzer target with clang (ASan + UBSan) and runs it for SECONDS on a working
# copy of the seed corpus; a crash leaves its input in BUILD/fuzz/ and fails the run.
#   scripts/fuzz.sh [BUILD_DIR] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-fuzz}
seconds=${2:-120}
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBARN_BUILD_FUZZERS=ON -DBARN_BUILD_TESTS=OFF -DBARN_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target request_handlers_fuzzer
corpus="$build/fuzz/corpus"
mkdir -p "$corpus"
cp -n tests/fuzz/corpus/* "$corpus/"
cd "$build/fuzz"
# -rss_limit_mb: the envs of one input stay far below it; a leak or blow-up does not.
# -timeout: an input (up to 16 requests on real envs, under ASan) takes seconds at most; on
# a loaded CI machine the slowest seen took 23 s, so a hang is what passes 120 s.
ASAN_OPTIONS=detect_leaks=1 ./request_handlers_fuzzer -max_total_time="$seconds" \
  -rss_limit_mb=4096 -timeout=120 -print_final_stats=1 corpus 2>&1 | tee fuzz.log | grep -E "^#|DONE|ERROR|stat::" | tail -20
status=${PIPESTATUS[0]}
echo "fuzz: exit status $status (log: $build/fuzz/fuzz.log)"
exit "$status"
