// One damped-system solve of TEB's optimiser: copy the banded matrix, factorise it and solve
// one right-hand side, at TEB's bandwidth (10) for bands of n = 60, 150 and 300 variables
// (20 to 100 poses). The matrix is diagonally dominant with random off-diagonal entries, so
// the work is that of any positive-definite system of the size.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "common/random.h"
#include "envs/planning/teb/banded_cholesky.h"

namespace barn::bench {
namespace {

constexpr int kTebBandwidth = 10;

void BM_BandedCholeskyFactorizeSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Random random(1);
  BandedMatrix system(n, kTebBandwidth);
  for (int i = 0; i < n; ++i) {
    system.AddSymmetric(i, i, 12.0);
    for (int j = std::max(0, i - kTebBandwidth); j < i; ++j)
      system.AddSymmetric(i, j, 0.5 * (random.Uniform() - 0.5));
  }
  std::vector<double> rhs(static_cast<size_t>(n));
  for (double& b : rhs) b = random.Uniform() - 0.5;
  BandedMatrix factor(n, kTebBandwidth);
  std::vector<double> x(rhs.size());
  for (auto _ : state) {
    factor = system;
    if (!factor.Factorize()) state.SkipWithError("not positive definite");
    x = rhs;
    factor.Solve(x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BandedCholeskyFactorizeSolve)->Arg(60)->Arg(150)->Arg(300);

}  // namespace
}  // namespace barn::bench
