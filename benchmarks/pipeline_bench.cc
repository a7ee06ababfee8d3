// The closed loop: whole BARN episodes of the fc10 pipeline (TEB or DWA + costmaps + laser +
// physics, move_base and localisation in the gazebo profile) on one core, for both profiles,
// and each local planner's cycle on its own.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "benchmarks/bench_worlds.h"
#include "envs/episode/navigation_episode.h"

namespace barn::bench {
namespace {

// One full episode of world `position` (every 5th world of the bench set) per iteration, in
// the profile `profile` (0 gazebo, 1 ideal). realtime_factor = simulated seconds per wall
// second. An episode that move_base aborts ends once the robot is at rest (scored as BARN's
// 100 s timeout), so its simulated seconds count only up to there.
void PipelineEpisode(benchmark::State& state, LocalPlannerKind planner) {
  const std::vector<World>& worlds = BenchWorlds();
  const World& world = worlds[static_cast<size_t>(state.range(0)) % worlds.size()];
  const Profile profile = state.range(1) == 0 ? Profile::kGazebo : Profile::kIdeal;
  double sim_seconds = 0;
  for (auto _ : state) {
    NavigationEpisode episode(world, ProfileConfig(profile, planner), 1);
    episode.RunToEnd();
    sim_seconds += episode.result().sim_seconds;
  }
  state.counters["realtime_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.SetLabel(world.id + " " + ProfileName(profile));
}
void BM_PipelineFc10Episode(benchmark::State& state) {
  PipelineEpisode(state, LocalPlannerKind::kTeb);
}
BENCHMARK(BM_PipelineFc10Episode)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 45, 5), {0, 1}})
    ->Unit(benchmark::kMillisecond);
// The same with DWA (BARN's configuration: its 20 Hz control cycle) as the local planner.
void BM_PipelineDwaEpisode(benchmark::State& state) {
  PipelineEpisode(state, LocalPlannerKind::kDwa);
}
BENCHMARK(BM_PipelineDwaEpisode)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 45, 5), {0, 1}})
    ->Unit(benchmark::kMillisecond);

// Wall time of one local-planning cycle inside real episodes (10 worlds), median and p99, in
// the profile `profile` (0 gazebo: all homotopy classes; 1 ideal).
void PlanningCycle(benchmark::State& state, LocalPlannerKind planner) {
  const std::vector<World>& worlds = BenchWorlds();
  const Profile profile = state.range(0) == 0 ? Profile::kGazebo : Profile::kIdeal;
  std::vector<double> times;
  for (auto _ : state) {
    for (size_t w = 0; w < worlds.size(); w += 5) {
      NavigationEpisode episode(worlds[w], ProfileConfig(profile, planner), 1);
      episode.set_record_planning_times(true);
      episode.RunToEnd();
      times.insert(times.end(), episode.planning_times().begin(), episode.planning_times().end());
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["cycles"] = static_cast<double>(times.size());
  state.counters["median_us"] = times[times.size() / 2] * 1e6;
  state.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)] * 1e6;
  state.SetLabel(BenchWorldSetName() + " " + ProfileName(profile));
}
void BM_TebPlanningCycle(benchmark::State& state) { PlanningCycle(state, LocalPlannerKind::kTeb); }
BENCHMARK(BM_TebPlanningCycle)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);
// One TrajectoryPlannerROS cycle (distance grids, ~140 rollouts), median and p99.
void BM_DwaPlanningCycle(benchmark::State& state) { PlanningCycle(state, LocalPlannerKind::kDwa); }
BENCHMARK(BM_DwaPlanningCycle)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace barn::bench
