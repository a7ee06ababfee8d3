// barn-bench: Google Benchmark over the project's hot paths. Pass the usual
// --benchmark_filter=Laser, --benchmark_repetitions=N, --benchmark_out=FILE flags.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
