#include "envs/robot/imu.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/geometry.h"

namespace barn {
namespace {

TEST(ImuTest, TheYawIsExactAndTheRateCarriesABiasAndNoise) {
  Imu imu(ImuParams{}, 3, 0.0);
  double rate_sum = 0;
  const int n = 5000;
  for (int i = 1; i <= n; ++i) {  // turning at 0.5 rad/s, sampled at 50 Hz
    const double yaw = WrapAngle(0.5 * 0.02 * i);
    const ImuSample sample = imu.Sample(yaw, 0.02);
    EXPECT_EQ(sample.yaw, yaw);  // jackal.gazebo's heading noise is never read
    rate_sum += sample.yaw_rate;
  }
  const double mean = rate_sum / n;
  // The mean rate is the truth plus the (slowly drifting) bias, within the noise's reach.
  EXPECT_NEAR(mean, 0.5 + imu.rate_bias(), 4 * 0.005 / std::sqrt(n) + 1e-5);
  EXPECT_NE(imu.rate_bias(), 0.0);
  EXPECT_LT(std::abs(imu.rate_bias()), 5 * 0.005);
}

TEST(ImuTest, TheSameSeedGivesTheSameSamples) {
  Imu a(ImuParams{}, 9, 0.0), b(ImuParams{}, 9, 0.0), c(ImuParams{}, 10, 0.0);
  EXPECT_EQ(a.Sample(0.1, 0.02).yaw_rate, b.Sample(0.1, 0.02).yaw_rate);
  EXPECT_NE(a.Sample(0.2, 0.02).yaw_rate, c.Sample(0.2, 0.02).yaw_rate);
}

}  // namespace
}  // namespace barn
