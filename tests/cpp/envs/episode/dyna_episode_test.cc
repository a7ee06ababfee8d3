// Episodes in dynamic worlds (the DynaBARN family): the moving obstacles are in the physics,
// seen by the laser as they move, and start their loops at a phase drawn from the episode's
// seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/episode/navigation_episode.h"
#include "tests/cpp/envs/episode/test_worlds.h"
#include "worlds/dyna_generator.h"

namespace barn {
namespace {

using test::OpenWorld;

// An open world whose one moving cylinder crosses the robot's way to the goal, back and
// forth along x at y = 3 (a closed loop: 4 s out, 4 s back).
World CrossingWorld() {
  World world = OpenWorld({0, 9});
  world.id = "crossing";
  world.moving.push_back(
      {0.5, ObstacleTrajectory({0.0, 4.0, 8.0}, {{-4, 3}, {4, 3}, {-4, 3}}, MotionLaw::kLinear)});
  return world;
}

TEST(DynaEpisodeTest, TheObstaclesLoopPhaseComesFromTheSeed) {
  const World world = CrossingWorld();
  const NavigationConfig config = ProfileConfig(Profile::kGazebo);
  NavigationEpisode a(world, config, 1), again(world, config, 1), b(world, config, 2);
  ASSERT_EQ(a.moving_obstacle_positions().size(), 1u);
  EXPECT_EQ(a.moving_obstacle_positions()[0].x, again.moving_obstacle_positions()[0].x);
  EXPECT_NE(a.moving_obstacle_positions()[0].x, b.moving_obstacle_positions()[0].x);
  const double x0 = a.moving_obstacle_positions()[0].x;
  a.Advance(0.5);
  EXPECT_NEAR(std::abs(a.moving_obstacle_positions()[0].x - x0), 1.0, 1e-6);  // 2 m/s
}

// The laser sees the obstacle where it is: the scan's shortest range is the distance from the
// sensor to the obstacle's surface (going up and down 1.5 m beside the robot's way, ahead of
// it) as both move (the scan is up to one 20 ms laser period old).
TEST(DynaEpisodeTest, TheScanSeesTheObstacleMove) {
  World world = OpenWorld({0, 9});
  world.id = "approaching";
  world.moving.push_back(
      {0.5,
       ObstacleTrajectory({0.0, 6.0, 12.0}, {{1.5, 10}, {1.5, 4}, {1.5, 10}}, MotionLaw::kLinear)});
  NavigationConfig config = ProfileConfig(Profile::kIdeal);
  config.laser_noise = false;
  NavigationEpisode episode(world, config, 3);
  int compared = 0;
  Point2 first, last;
  for (int k = 0; k < 12 && !episode.done(); ++k) {
    episode.Advance(0.25);
    const std::vector<float>& scan = episode.scan();
    const Pose2 sensor = config.laser.SensorPose(episode.robot_pose());
    const Point2 obstacle = episode.moving_obstacle_positions()[0];
    const double bearing =
        WrapAngle(std::atan2(obstacle.y - sensor.y, obstacle.x - sensor.x) - sensor.yaw);
    if (std::abs(bearing) > 1.5) continue;  // its nearest point is outside the 270 degrees
    const double surface = Distance({sensor.x, sensor.y}, obstacle) - 0.5;
    const double seen = *std::min_element(scan.begin(), scan.end());
    EXPECT_NEAR(seen, surface, 0.06) << "at " << episode.time() << " s";
    if (compared++ == 0) first = obstacle;
    last = obstacle;
  }
  EXPECT_GE(compared, 3);
  EXPECT_GT(Distance(first, last), 1.0);  // it moved meanwhile
}

// A generated DynaBARN world runs to an end the judge gives, and a contact with a moving
// obstacle ends it as a collision like any other.
TEST(DynaEpisodeTest, ADynaBarnWorldRunsToTheJudgesEnd) {
  const World world = GenerateDynaWorld(DynaLevel::kHard, 0, 0, MotionLaw::kSpline);
  const NavigationConfig config = ProfileConfig(Profile::kGazebo);
  int collisions = 0, ended = 0;
  for (uint64_t seed = 0; seed < 4; ++seed) {
    NavigationEpisode episode(world, config, seed);
    episode.SetParameter("max_vel_x", 2.0);
    while (!episode.done()) episode.Advance(1.0);
    ++ended;
    collisions += episode.result().collision;
    if (episode.result().success) {
      EXPECT_GT(episode.result().score, 0.0);
    }
  }
  EXPECT_EQ(ended, 4);
  EXPECT_GT(collisions, 0);  // 10-20 cylinders at 1-2 m/s do hit a fast robot
}

}  // namespace
}  // namespace barn
