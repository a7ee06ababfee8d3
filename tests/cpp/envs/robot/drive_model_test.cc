#include "envs/robot/drive_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

constexpr double kDt = 0.005;  // s

struct Motion {
  double forward = 0;   // m/s
  double yaw_rate = 0;  // rad/s
  double yaw = 0;       // rad
};

// Holds the command (re-sent every step) for `seconds` and returns the final motion.
Motion Drive(const JackalParams& params, double linear, double angular, double seconds) {
  DriveModel drive(params);
  PlanarBodyVelocity body;
  Motion m;
  double time = 0;
  double heading = 0;  // the yaw the last step's velocity was computed for
  for (long i = 0; i < std::lround(seconds / kDt); ++i) {
    drive.SetCommand(linear, angular, time);
    time = (i + 1) * kDt;
    heading = m.yaw;
    drive.Step(time, kDt, m.yaw, body);
    m.yaw += body.omega * kDt;
  }
  m.forward = std::cos(heading) * body.vx + std::sin(heading) * body.vy;
  m.yaw_rate = body.omega;
  return m;
}

TEST(DriveModelTest, StraightDrivingReachesTheCommandedSpeed) {
  const Motion m = Drive(DefaultJackalParams(), 1.2, 0.0, 2.0);
  EXPECT_NEAR(m.forward, 1.2, 1e-3);
  EXPECT_NEAR(m.yaw_rate, 0.0, 1e-9);
}

TEST(DriveModelTest, VelocityLimitsClampTheCommand) {
  JackalParams params = IdealJackalParams();
  params.drive = DriveKind::kIdealUnicycle;
  EXPECT_NEAR(Drive(params, 5.0, 0.0, 1.0).forward, params.max_linear_velocity, 1e-12);
  EXPECT_NEAR(Drive(params, 0.0, -9.0, 1.0).yaw_rate, -params.max_angular_velocity, 1e-12);
}

TEST(DriveModelTest, AccelerationLimitsRateLimitTheController) {
  JackalParams params = IdealJackalParams();
  DriveModel drive(params);
  PlanarBodyVelocity body;
  drive.SetCommand(2.0, 4.0, 0.0);
  drive.Step(kDt, kDt, 0.0, body);
  EXPECT_NEAR(drive.limited_linear(), params.max_linear_acceleration * kDt, 1e-12);
  EXPECT_NEAR(drive.limited_angular(), params.max_angular_acceleration * kDt, 1e-12);
}

TEST(DriveModelTest, WheelTargetsUseTheSeparationMultiplier) {
  JackalParams params = IdealJackalParams();
  params.drive = DriveKind::kIdealUnicycle;
  DriveModel drive(params);
  PlanarBodyVelocity body;
  drive.SetCommand(0.0, 0.1, 0.0);
  drive.Step(kDt, kDt, 0.0, body);
  const double w = drive.limited_angular();
  EXPECT_NEAR(drive.right_wheel_speed(), w * params.track * 1.5 / 2, 1e-12);
  EXPECT_NEAR(drive.left_wheel_speed(), -w * params.track * 1.5 / 2, 1e-12);
}

TEST(DriveModelTest, StaleCommandBrakesAfterTheTimeout) {
  JackalParams params = IdealJackalParams();
  params.drive = DriveKind::kIdealUnicycle;
  DriveModel drive(params);
  PlanarBodyVelocity body;
  drive.SetCommand(1.0, 0.0, 0.0);
  const long steps_in_timeout = std::lround(params.cmd_vel_timeout / kDt);
  long step = 0;
  for (; step < steps_in_timeout; ++step) drive.Step((step + 1) * kDt, kDt, 0.0, body);
  EXPECT_NEAR(drive.limited_linear(), 1.0, 1e-12);  // still driving up to the timeout
  for (int i = 0; i < 40; ++i, ++step) drive.Step((step + 1) * kDt, kDt, 0.0, body);
  EXPECT_EQ(drive.limited_linear(), 0.0);
  EXPECT_EQ(body.vx, 0.0);
}

TEST(DriveModelTest, IdealUnicycleFollowsTheCommandExactly) {
  JackalParams params = IdealJackalParams();
  params.drive = DriveKind::kIdealUnicycle;
  const Motion m = Drive(params, 0.7, 1.3, 1.0);
  EXPECT_DOUBLE_EQ(m.forward, 0.7);
  EXPECT_DOUBLE_EQ(m.yaw_rate, 1.3);
}

// The skid-steer base under-turns by b^2 / (a^2 + b^2) with the true track, and the
// default 1.5 multiplier compensates, as on the real Jackal.
TEST(DriveModelTest, SkidSteerTurnSlipsAndTheMultiplierCompensates) {
  JackalParams plain = IdealJackalParams();
  plain.wheel_separation_multiplier = 1.0;
  const double a = plain.wheelbase / 2, b = plain.track / 2;
  EXPECT_NEAR(Drive(plain, 0.0, 1.0, 3.0).yaw_rate, b * b / (a * a + b * b), 0.01);
  const JackalParams jackal = IdealJackalParams();
  EXPECT_NEAR(Drive(jackal, 0.0, 1.0, 3.0).yaw_rate, 1.0, 0.05);
  const Motion arc = Drive(jackal, 0.5, 2.0, 3.0);
  EXPECT_NEAR(arc.yaw_rate, 2.0, 0.15);
  EXPECT_NEAR(arc.forward, 0.5, 0.02);
}

TEST(DriveModelTest, AccelerationIsBoundedByTraction) {
  // Friction (mu g = 9.81 m/s^2) limits the body below the controller's 20 m/s^2.
  JackalParams params = IdealJackalParams();
  const Motion m = Drive(params, 2.0, 0.0, 0.1);
  EXPECT_LT(m.forward, 0.1 * params.longitudinal_friction * params.gravity + 0.01);
  EXPECT_GT(m.forward, 0.5);
}

// The Gazebo Jackal: mu = 0.5 halves the traction, so the same 2 m/s command takes at least
// 2 / (0.5 g) = 0.41 s to reach, and in-place turns still slip about as the multiplier
// assumes (the ratio does not depend on mu, only the time to reach it does).
TEST(DriveModelTest, TheGazeboJackalIsFrictionLimited) {
  const JackalParams gazebo = DefaultJackalParams();
  EXPECT_EQ(gazebo.longitudinal_friction, 0.5);
  EXPECT_NEAR(gazebo.Mass(), 16.523 + 4 * 0.477 + 1.1, 1e-12);
  EXPECT_GT(gazebo.CenterOfMass().x, 0.01);  // the laser shifts it forward
  EXPECT_LT(gazebo.CenterOfMass().x, 0.02);
  const Motion early = Drive(gazebo, 2.0, 0.0, 0.1);
  EXPECT_LT(early.forward, 0.1 * 0.5 * gazebo.gravity + 0.01);
  EXPECT_GT(early.forward, 0.3);
  EXPECT_NEAR(Drive(gazebo, 2.0, 0.0, 1.0).forward, 2.0, 1e-3);
  JackalParams plain = gazebo;
  plain.wheel_separation_multiplier = 1.0;
  const double a = plain.wheelbase / 2, b = plain.track / 2;
  // Turning in place with the true track under-turns (the 1.5 multiplier exists for it).
  EXPECT_NEAR(Drive(plain, 0.0, 1.0, 3.0).yaw_rate, b * b / (a * a + b * b), 0.03);
  EXPECT_NEAR(Drive(gazebo, 0.0, 1.0, 3.0).yaw_rate, 1.0, 0.06);
  // Half the friction: the turn builds up more slowly than with mu = 1.
  EXPECT_LT(Drive(gazebo, 0.0, 1.0, 0.05).yaw_rate,
            Drive(IdealJackalParams(), 0.0, 1.0, 0.05).yaw_rate);
}

TEST(DriveModelTest, NonFiniteCommandsAndBadParametersAreRejected) {
  DriveModel drive(DefaultJackalParams());
  EXPECT_THROW(drive.SetCommand(NAN, 0, 0), std::invalid_argument);
  EXPECT_THROW(drive.SetCommand(0, INFINITY, 0), std::invalid_argument);
  JackalParams bad = IdealJackalParams();
  bad.mass = -1;
  try {
    DriveModel model(bad);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("mass"), std::string::npos);
  }
}

}  // namespace
}  // namespace barn
