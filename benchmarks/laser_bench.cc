// One 720-beam scan at random free poses in the benchmark worlds.
#include <benchmark/benchmark.h>

#include "benchmarks/bench_worlds.h"
#include "envs/robot/laser_scanner.h"

namespace barn::bench {
namespace {

void BM_LaserScan720(benchmark::State& state) {
  std::vector<LaserScanner> scanners;
  std::vector<std::vector<Pose2>> poses;
  for (const World& world : BenchWorlds()) {
    scanners.emplace_back(world, LaserParams{});
    poses.push_back(FreePoses(world, 64, 0.3, 17));
  }
  std::vector<float> ranges;
  size_t k = 0;
  for (auto _ : state) {
    const size_t w = k % scanners.size(), p = (k / scanners.size()) % 64;
    scanners[w].Scan(poses[w][p], ranges);
    benchmark::DoNotOptimize(ranges.data());
    ++k;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 720);  // rays
  state.SetLabel(BenchWorldSetName());
}
BENCHMARK(BM_LaserScan720);

void BM_LaserScan720WithNoise(benchmark::State& state) {
  const World& world = BenchWorlds().front();
  const LaserScanner scanner(world, LaserParams{});
  const std::vector<Pose2> poses = FreePoses(world, 64, 0.3, 18);
  Random random(1);
  std::vector<float> ranges;
  size_t k = 0;
  for (auto _ : state) {
    scanner.ScanWithNoise(poses[k++ % poses.size()], random, ranges);
    benchmark::DoNotOptimize(ranges.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 720);
  state.SetLabel(BenchWorldSetName());
}
BENCHMARK(BM_LaserScan720WithNoise);

}  // namespace
}  // namespace barn::bench
