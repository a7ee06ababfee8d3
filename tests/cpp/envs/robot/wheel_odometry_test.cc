#include "envs/robot/wheel_odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/robot/physics_world.h"

namespace barn {
namespace {

TEST(WheelOdometryTest, IntegratesTheWheelsAsTheController) {
  const JackalParams robot = DefaultJackalParams();
  const double separation = robot.track * robot.wheel_separation_multiplier;
  WheelOdometry odometry(robot, WheelOdometryParams{}, {1, 2, 0});
  // A 1 rad/s turn at 0.5 m/s for 1 s: an arc of radius 0.5 m.
  const double left = 0.5 - 1.0 * separation / 2, right = 0.5 + 1.0 * separation / 2;
  for (int i = 0; i < 200; ++i) odometry.Update(left, right, 0.005);
  EXPECT_NEAR(odometry.pose().yaw, 1.0, 1e-9);
  EXPECT_NEAR(odometry.pose().x, 1 + 0.5 * std::sin(1.0), 1e-9);
  EXPECT_NEAR(odometry.pose().y, 2 + 0.5 * (1 - std::cos(1.0)), 1e-9);
  EXPECT_NEAR(odometry.twist().linear, 0.5, 1e-12);
  EXPECT_NEAR(odometry.twist().angular, 1.0, 1e-12);
}

TEST(WheelOdometryTest, TheTwistIsARollingMeanOfTenMilliseconds) {
  WheelOdometry odometry(DefaultJackalParams(), WheelOdometryParams{}, {0, 0, 0});
  odometry.Update(0, 0, 0.005);
  odometry.Update(1, 1, 0.005);
  EXPECT_NEAR(odometry.twist().linear, 0.5, 1e-12);  // two 5 ms samples in the window
  odometry.Update(1, 1, 0.005);
  EXPECT_NEAR(odometry.twist().linear, 1.0, 1e-12);
}

// The wheels report what they were told to do; the body does less when the tyres slip, so
// the odometry runs ahead of the truth when the robot accelerates hard (mu = 0.5 caps the
// body at 4.9 m/s^2, the controller ramps the wheels at 20 m/s^2).
TEST(WheelOdometryTest, DriftsFromTheTruthByTheSlip) {
  World empty;
  const JackalParams robot = DefaultJackalParams();
  PhysicsWorld physics(empty, robot, {0, 0, 0});
  WheelOdometry odometry(robot, WheelOdometryParams{}, {0, 0, 0});
  for (int i = 0; i < 200; ++i) {  // 1 s of 2 m/s from rest
    physics.SetCommand(2.0, 0.0);
    physics.Step();
    odometry.Update(physics.left_wheel_speed(), physics.right_wheel_speed(), 0.005);
  }
  const double truth = physics.robot_pose().x, reported = odometry.pose().x;
  EXPECT_GT(reported - truth, 0.2);  // about 2 (0.41 - 0.1) / 2 m: the slip while speeding up
  EXPECT_LT(reported - truth, 0.4);
}

}  // namespace
}  // namespace barn
