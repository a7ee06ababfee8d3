#include "envs/robot/physics_world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

World EmptyWorld() {
  World world;
  world.id = "empty";
  return world;
}

TEST(PhysicsWorldTest, TimeIsAWholeNumberOfFixedSteps) {
  PhysicsWorld physics(EmptyWorld(), DefaultJackalParams(), {0, 0, 0});
  physics.Advance(1.0);
  EXPECT_EQ(physics.steps(), 200);
  EXPECT_DOUBLE_EQ(physics.time(), 1.0);
}

TEST(PhysicsWorldTest, DrivesStraightAtTheCommandedSpeed) {
  JackalParams params = IdealJackalParams();  // mu 1: at speed within 0.2 s
  PhysicsWorld physics(EmptyWorld(), params, {1.0, 2.0, M_PI / 2});
  for (int i = 0; i < 100; ++i) {  // 2 s of 50 Hz commands
    physics.SetCommand(1.0, 0.0);
    physics.Advance(0.02);
  }
  const Pose2 pose = physics.robot_pose();
  EXPECT_NEAR(pose.x, 1.0, 1e-4);
  // About 0.1 s of traction-limited acceleration, then 1 m/s.
  EXPECT_NEAR(pose.y, 2.0 + 2.0 - 0.05, 0.03);
  EXPECT_NEAR(physics.robot_twist().forward, 1.0, 1e-3);
  EXPECT_FALSE(physics.collided());
}

TEST(PhysicsWorldTest, IdealUnicycleIntegratesAnArc) {
  JackalParams params;
  params.drive = DriveKind::kIdealUnicycle;
  params.max_linear_acceleration = 1e6;
  params.max_angular_acceleration = 1e6;
  PhysicsWorld physics(EmptyWorld(), params, {0, 0, 0});
  for (int i = 0; i < 50; ++i) {
    physics.SetCommand(1.0, 1.0);
    physics.Advance(0.02);
  }
  // A unit circle around (0, 1): after 1 s the robot is at (sin 1, 1 - cos 1).
  const Pose2 pose = physics.robot_pose();
  // Box2D's semi-implicit Euler at 5 ms is first order: a few mm over a metre.
  EXPECT_NEAR(pose.x, std::sin(1.0), 5e-3);
  EXPECT_NEAR(pose.y, 1.0 - std::cos(1.0), 5e-3);
  EXPECT_NEAR(pose.yaw, 1.0, 1e-3);
}

TEST(PhysicsWorldTest, ContactWithACylinderIsACollisionWithTimeAndPlace) {
  World world = EmptyWorld();
  world.cylinders.push_back({{0.0, 2.0}, 0.075});
  JackalParams params;
  params.drive = DriveKind::kIdealUnicycle;
  PhysicsWorld physics(world, params, {0, 0, M_PI / 2});
  double last_free_time = 0;
  while (!physics.collided() && physics.time() < 5) {
    physics.SetCommand(0.5, 0.0);
    last_free_time = physics.time();
    physics.Step();
  }
  ASSERT_TRUE(physics.collided());
  const CollisionEvent& event = physics.collisions().front();
  EXPECT_DOUBLE_EQ(event.time, last_free_time + params.physics_step);
  // The chassis front meets the cylinder's edge (the wheels pass beside it), within the
  // 2.5 mm the robot moves in one step.
  EXPECT_NEAR(physics.robot_pose().y + params.chassis_length / 2, 2.0 - 0.075, 0.003);
  EXPECT_NEAR(event.point.y, 2.0 - 0.075, 0.01);
  EXPECT_NEAR(std::abs(event.point.x), 0.0, 0.21);
}

TEST(PhysicsWorldTest, WallSegmentsCollideToo) {
  World world = EmptyWorld();
  world.walls.push_back({{-5, 1.0}, {5, 1.0}});
  PhysicsWorld physics(world, DefaultJackalParams(), {0, 0, M_PI / 2});
  for (int i = 0; i < 200 && !physics.collided(); ++i) {
    physics.SetCommand(1.0, 0.0);
    physics.Advance(0.02);
  }
  ASSERT_TRUE(physics.collided());
  EXPECT_NEAR(physics.collisions().front().point.y, 1.0, 0.01);
}

TEST(PhysicsWorldTest, SkidSteerPathDepartsFromTheCommandedArc) {
  // The same arc command: the unicycle follows it exactly, the skid-steer base does not.
  JackalParams ideal;
  ideal.drive = DriveKind::kIdealUnicycle;
  PhysicsWorld a(EmptyWorld(), ideal, {0, 0, 0});
  PhysicsWorld b(EmptyWorld(), DefaultJackalParams(), {0, 0, 0});
  for (int i = 0; i < 100; ++i) {
    const double w = i < 50 ? 2.0 : -2.0;
    a.SetCommand(1.5, w);
    b.SetCommand(1.5, w);
    a.Advance(0.02);
    b.Advance(0.02);
  }
  const double gap =
      std::hypot(a.robot_pose().x - b.robot_pose().x, a.robot_pose().y - b.robot_pose().y);
  EXPECT_GT(gap, 0.02);
  EXPECT_LT(gap, 1.0);
}

// A moving obstacle is where its trajectory says at the loop time (origin + simulated time),
// and one that drives into a robot at rest is a collision: the robot is not the one moving.
TEST(PhysicsWorldTest, AMovingObstacleFollowsItsTrajectoryAndHitsTheRobot) {
  World world = EmptyWorld();
  world.moving.push_back(
      {0.5, ObstacleTrajectory({0.0, 10.0}, {{-5, 0}, {5, 0}}, MotionLaw::kLinear)});
  PhysicsWorld physics(world, DefaultJackalParams(), {3.0, 0.0, 0.0}, 2.0);
  ASSERT_EQ(physics.moving_obstacle_positions().size(), 1u);
  EXPECT_DOUBLE_EQ(physics.moving_obstacle_positions()[0].x, -3.0);  // 2 s into its 10 s loop
  EXPECT_DOUBLE_EQ(physics.obstacle_time(), 2.0);
  physics.Advance(1.0);
  EXPECT_NEAR(physics.moving_obstacle_positions()[0].x, -2.0, 1e-9);
  while (!physics.collided() && physics.time() < 8) {
    physics.SetCommand(0.0, 0.0);
    physics.Step();
  }
  ASSERT_TRUE(physics.collided());
  // The obstacle (1 m/s) reaches the chassis' back edge at x = 3 - 0.21 with its 0.5 m radius.
  const double contact = physics.moving_obstacle_positions()[0].x + 0.5;
  EXPECT_NEAR(contact, 3.0 - DefaultJackalParams().chassis_length / 2, 0.02);
  EXPECT_NEAR(physics.robot_pose().x, 3.0, 0.01);
}

TEST(PhysicsWorldTest, AMovingObstacleJumpsBackAtTheEndOfItsLoop) {
  World world = EmptyWorld();
  world.moving.push_back(
      {0.5, ObstacleTrajectory({0.0, 1.0}, {{-5, 5}, {-4, 5}}, MotionLaw::kLinear)});
  PhysicsWorld physics(world, DefaultJackalParams(), {0.0, 0.0, 0.0}, 0.5);
  physics.Advance(0.495);
  EXPECT_NEAR(physics.moving_obstacle_positions()[0].x, -4.005, 1e-9);
  physics.Advance(0.01);
  EXPECT_NEAR(physics.moving_obstacle_positions()[0].x, -4.995, 1e-9);
  EXPECT_FALSE(physics.collided());
}

}  // namespace
}  // namespace barn
