// Stepping a batch of envs of a face in-process, one after the other on one core: the
// baseline beside which benchmarks/server_bench.py measures the server's transport cost.
#include <benchmark/benchmark.h>

#include <memory>

#include "envs/faces/compensation_face.h"
#include "envs/faces/tuning_face.h"

namespace barn::bench {
namespace {

template <typename Face>
void RunFaceStep(benchmark::State& state, int width) {
  const int batch = static_cast<int>(state.range(0));
  std::vector<std::unique_ptr<Face>> faces;
  Observation obs;
  Info info;
  for (int i = 0; i < batch; ++i) {
    faces.push_back(std::make_unique<Face>(ConfigMap{}));
    faces.back()->Reset(MixSeed(2, static_cast<uint64_t>(i)), {}, &obs, &info);
  }
  const std::vector<float> action(static_cast<size_t>(width), 0.0f);
  for (auto _ : state) {
    for (auto& face : faces) {
      const StepOutcome out = face->Step(action, &obs, &info);
      if (out.terminated || out.truncated) face->Reset(std::nullopt, {}, &obs, &info);
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * batch);
}

void BM_FaceStepInProcess_tuning(benchmark::State& state) { RunFaceStep<TuningFace>(state, 4); }
void BM_FaceStepInProcess_compensation(benchmark::State& state) {
  RunFaceStep<CompensationFace>(state, 2);
}

}  // namespace
}  // namespace barn::bench

// Named BM_FaceStepInProcess/<face>/<batch> for the server benchmark's parser, which expects
// these batch sizes.
static void FaceBatches(benchmark::internal::Benchmark* b) {
  for (int batch : {1, 16, 64, 256}) b->Arg(batch);
  b->Unit(benchmark::kMillisecond)->MinTime(2.0);
}
BENCHMARK(barn::bench::BM_FaceStepInProcess_tuning)
    ->Name("BM_FaceStepInProcess/tuning")
    ->Apply(FaceBatches);
BENCHMARK(barn::bench::BM_FaceStepInProcess_compensation)
    ->Name("BM_FaceStepInProcess/compensation")
    ->Apply(FaceBatches);
