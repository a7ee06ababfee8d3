#include "envs/planning/controller.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

TEST(ControllerTest, TheSampledVelocityIsTheCurrentSegments) {
  TimedTrajectory trajectory;
  // 0.5 m forward in 1 s turning 0.2 rad, then 0.3 m backward (against the heading) in 1 s.
  trajectory.poses = {
      {0, 0, 0}, {0.5, 0, 0.2}, {0.5 - 0.3 * std::cos(0.2), -0.3 * std::sin(0.2), 0.2}};
  trajectory.dts = {1.0, 1.0};
  double linear = 0, angular = 0;
  SampleTrajectoryVelocity(trajectory, 0.5, &linear, &angular);
  EXPECT_NEAR(linear, 0.5, 1e-12);
  EXPECT_NEAR(angular, 0.2, 1e-12);
  SampleTrajectoryVelocity(trajectory, 1.5, &linear, &angular);
  EXPECT_NEAR(linear, -0.3, 1e-12);  // signed by the heading of the segment's start
  EXPECT_NEAR(angular, 0.0, 1e-12);
  SampleTrajectoryVelocity(trajectory, 2.5, &linear, &angular);  // past the end: zero
  EXPECT_EQ(linear, 0.0);
  EXPECT_EQ(angular, 0.0);
}

}  // namespace
}  // namespace barn
