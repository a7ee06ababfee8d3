// Generating a fresh BARN-like world (CA grid, keep rule, A* path) and its metrics.
#include <benchmark/benchmark.h>

#include "worlds/difficulty_metrics.h"
#include "worlds/world_generator.h"

namespace barn::bench {
namespace {

void BM_GenerateBarnWorld(benchmark::State& state) {
  uint64_t index = 0;
  for (auto _ : state) {
    GeneratedWorld world = GenerateBarnWorld(123, index++);
    benchmark::DoNotOptimize(world.path.data());
  }
}
BENCHMARK(BM_GenerateBarnWorld);

void BM_DifficultyMetrics(benchmark::State& state) {
  const GeneratedWorld world = GenerateBarnWorld(123, 0);
  const OccupancyGrid cspace = world.grid.Dilated(2);
  for (auto _ : state) {
    DifficultyMetrics m = ComputeDifficultyMetrics(cspace, world.path);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_DifficultyMetrics);

}  // namespace
}  // namespace barn::bench
