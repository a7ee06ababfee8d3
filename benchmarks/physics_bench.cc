// One fixed physics step (5 ms) of the skid-steer Jackal driving among BARN's cylinders.
#include <benchmark/benchmark.h>

#include <memory>

#include "benchmarks/bench_worlds.h"
#include "envs/robot/physics_world.h"

namespace barn::bench {
namespace {

void RunPhysicsStep(benchmark::State& state, DriveKind drive) {
  const World& world = BenchWorlds().front();
  JackalParams params;
  params.drive = drive;
  auto physics = std::make_unique<PhysicsWorld>(world, params, world.start);
  long step = 0;
  for (auto _ : state) {
    // A gentle slalom at 1 m/s from the start; restart before it leaves the approach area.
    if (step % 10 == 0) physics->SetCommand(1.0, (step / 200) % 2 ? 0.5 : -0.5);
    physics->Step();
    if (++step == 400) {
      state.PauseTiming();
      physics = std::make_unique<PhysicsWorld>(world, params, world.start);
      step = 0;
      state.ResumeTiming();
    }
  }
  state.SetLabel(BenchWorldSetName());
}

void BM_PhysicsStepSkidSteer(benchmark::State& state) {
  RunPhysicsStep(state, DriveKind::kSkidSteer);
}
void BM_PhysicsStepIdealUnicycle(benchmark::State& state) {
  RunPhysicsStep(state, DriveKind::kIdealUnicycle);
}
BENCHMARK(BM_PhysicsStepSkidSteer);
BENCHMARK(BM_PhysicsStepIdealUnicycle);

void BM_PhysicsWorldConstruction(benchmark::State& state) {
  const World& world = BenchWorlds().front();
  for (auto _ : state) {
    PhysicsWorld physics(world, JackalParams{}, world.start);
    benchmark::DoNotOptimize(&physics);
  }
}
BENCHMARK(BM_PhysicsWorldConstruction);

}  // namespace
}  // namespace barn::bench
