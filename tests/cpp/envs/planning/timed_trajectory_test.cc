#include "envs/planning/timed_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

// Three poses 1 m apart along x, the second turning a quarter left: 2 s then 1 s.
TimedTrajectory Bent() {
  TimedTrajectory trajectory;
  trajectory.poses = {{0, 0, 0}, {1, 0, M_PI / 2}, {1, 1, M_PI / 2}};
  trajectory.dts = {2.0, 1.0};
  return trajectory;
}

TEST(TimedTrajectoryTest, TotalTimeIsTheSumOfTheSteps) {
  EXPECT_DOUBLE_EQ(Bent().TotalTime(), 3.0);
  EXPECT_DOUBLE_EQ(TimedTrajectory{}.TotalTime(), 0.0);
  EXPECT_TRUE(TimedTrajectory{}.empty());
  EXPECT_EQ(Bent().size(), 3);
}

TEST(TimedTrajectoryTest, PoseAtTimeInterpolatesAndClampsToTheEnds) {
  const TimedTrajectory trajectory = Bent();
  const Pose2 half = trajectory.PoseAtTime(1.0);  // halfway along the first step
  EXPECT_NEAR(half.x, 0.5, 1e-12);
  EXPECT_NEAR(half.y, 0.0, 1e-12);
  EXPECT_NEAR(half.yaw, M_PI / 4, 1e-12);
  const Pose2 second = trajectory.PoseAtTime(2.5);
  EXPECT_NEAR(second.x, 1.0, 1e-12);
  EXPECT_NEAR(second.y, 0.5, 1e-12);
  const Pose2 before = trajectory.PoseAtTime(-1.0), after = trajectory.PoseAtTime(10.0);
  EXPECT_NEAR(before.x, 0.0, 1e-12);
  EXPECT_NEAR(after.y, 1.0, 1e-12);
  EXPECT_NEAR(after.yaw, M_PI / 2, 1e-12);
}

TEST(TimedTrajectoryTest, ClosestPoseSearchesOnlyTheFirstPoses) {
  const TimedTrajectory trajectory = Bent();
  EXPECT_EQ(trajectory.ClosestPose({1.1, 1.2}, 10), 2);
  EXPECT_EQ(trajectory.ClosestPose({1.1, 1.2}, 2), 1);  // the third pose is past the limit
}

}  // namespace
}  // namespace barn
