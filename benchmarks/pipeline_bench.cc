// The closed loop: whole BARN episodes of the fc10 pipeline (TEB + costmaps + laser +
// physics) on one core, and the TEB planning cycle on its own.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "benchmarks/bench_worlds.h"
#include "envs/episode/navigation_episode.h"

namespace barn::bench {
namespace {

// One full episode of world `position` (every 5th world of the bench set) per iteration.
// realtime_factor = simulated seconds per wall second.
void BM_PipelineFc10Episode(benchmark::State& state) {
  const std::vector<World>& worlds = BenchWorlds();
  const World& world = worlds[static_cast<size_t>(state.range(0)) % worlds.size()];
  double sim_seconds = 0;
  for (auto _ : state) {
    NavigationEpisode episode(world, DefaultNavigationConfig(), 1);
    episode.RunToEnd();
    sim_seconds += episode.result().sim_seconds;
  }
  state.counters["realtime_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.SetLabel(world.id);
}
BENCHMARK(BM_PipelineFc10Episode)->DenseRange(0, 45, 5)->Unit(benchmark::kMillisecond);

// Wall time of one TEB planning cycle inside real episodes (10 worlds), median and p99.
void BM_TebPlanningCycle(benchmark::State& state) {
  const std::vector<World>& worlds = BenchWorlds();
  std::vector<double> times;
  for (auto _ : state) {
    for (size_t w = 0; w < worlds.size(); w += 5) {
      NavigationEpisode episode(worlds[w], DefaultNavigationConfig(), 1);
      episode.set_record_planning_times(true);
      episode.RunToEnd();
      times.insert(times.end(), episode.planning_times().begin(), episode.planning_times().end());
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["cycles"] = static_cast<double>(times.size());
  state.counters["median_us"] = times[times.size() / 2] * 1e6;
  state.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)] * 1e6;
  state.SetLabel(BenchWorldSetName());
}
BENCHMARK(BM_TebPlanningCycle)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace barn::bench
