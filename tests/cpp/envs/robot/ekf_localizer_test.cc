#include "envs/robot/ekf_localizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

// The EKF's yaw follows the IMU's absolute yaw (variance 1e-9), its position integrates the
// odometry's twist: when odometry and IMU disagree on the turn, the IMU wins the heading.
TEST(EkfLocalizerTest, YawFollowsTheImuPositionFollowsTheOdometry) {
  const LocalizationParams params;
  EkfLocalizer ekf(params, {0, 0, 0});
  for (int i = 1; i <= 100; ++i) {  // 2 s at 50 Hz
    // Odometry says 1 m/s straight and a turn of 0.3 rad/s; the IMU says no turn.
    ekf.Update(0.02, {1.0, 0.3}, {0.0, 0.0});
  }
  EXPECT_NEAR(ekf.pose().yaw, 0.0, 1e-6);
  EXPECT_NEAR(ekf.pose().x, 2.0, 0.05);
  EXPECT_NEAR(ekf.pose().y, 0.0, 1e-3);
  EXPECT_NEAR(ekf.forward_velocity(), 1.0, 0.01);
  // The rate estimate sides with the IMU (2.5e-5 rad^2/s^2 against the odometry's 0.03).
  EXPECT_LT(std::abs(ekf.yaw_rate()), 0.01);
  EXPECT_TRUE(ekf.covariance().allFinite());
  EXPECT_GT(ekf.covariance()(0, 0), 0.0);
}

TEST(EkfLocalizerTest, ATurnIsIntegratedInTheImusHeading) {
  const LocalizationParams params;
  EkfLocalizer ekf(params, {1, 1, M_PI / 2});
  for (int i = 1; i <= 50; ++i) ekf.Update(0.02, {0.5, 0.0}, {M_PI / 2, 0.0});  // 1 s north
  EXPECT_NEAR(ekf.pose().x, 1.0, 1e-3);
  EXPECT_NEAR(ekf.pose().y, 1.5, 0.03);
}

}  // namespace
}  // namespace barn
