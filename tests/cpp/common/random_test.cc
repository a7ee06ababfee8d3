#include "common/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace barn {
namespace {

TEST(RandomTest, SameSeedSameSequence) {
  Random a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    EXPECT_NE(x, c.NextU64());
  }
}

TEST(RandomTest, UniformAndBelowStayInRange) {
  Random random(1);
  for (int i = 0; i < 10000; ++i) {
    const double u = random.Uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_LT(random.Below(7), 7u);
  }
}

// Moments and the tail of the ziggurat normal, against the exact values.
TEST(RandomTest, NormalHasTheStandardNormalDistribution) {
  Random random(7);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond_two = 0, beyond_tail = 0;
  std::vector<double> draws(n);
  for (int i = 0; i < n; ++i) {
    const double x = draws[i] = random.Normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond_two += std::abs(x) > 2.0;
    beyond_tail += std::abs(x) > 3.442619855899;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.006);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);
  EXPECT_NEAR(static_cast<double>(beyond_two) / n, 0.0455, 0.002);     // P(|X| > 2)
  EXPECT_NEAR(static_cast<double>(beyond_tail) / n, 5.76e-4, 1.5e-4);  // the tail branch
  // The median of |X| is 0.6745.
  for (double& x : draws) x = std::abs(x);
  std::nth_element(draws.begin(), draws.begin() + n / 2, draws.end());
  EXPECT_NEAR(draws[n / 2], 0.6745, 0.006);
}

TEST(RandomTest, MixSeedSeparatesNeighbours) {
  EXPECT_NE(MixSeed(1, 2), MixSeed(2, 1));
  EXPECT_NE(MixSeed(0, 0), MixSeed(0, 1));
  EXPECT_EQ(MixSeed(5, 9), MixSeed(5, 9));
}

}  // namespace
}  // namespace barn
