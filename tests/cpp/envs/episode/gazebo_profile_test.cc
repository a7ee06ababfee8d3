// The gazebo profile's episode: what the Gazebo mechanisms do inside a whole run.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "envs/episode/navigation_episode.h"
#include "tests/cpp/envs/episode/test_worlds.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

using test::OpenWorld;

// The robot in a closed ring of cylinders (1.2 m radius): the goal outside cannot be
// reached. (A wall with ends would not do: the costmap knows only what the laser has seen,
// unknown space is free, and the robot would follow the wall looking for its end.)
World WalledWorld() {
  World world = OpenWorld({0, 6});
  world.id = "walled";
  for (int k = 0; k < 56; ++k) {
    const double a = 2 * M_PI * k / 56;
    world.cylinders.push_back({{1.2 * std::cos(a), 1.2 * std::sin(a)}, 0.075});
  }
  return world;
}

TEST(GazeboProfileTest, TheSameSeedGivesTheSameRun) {
  const World world = WorldSet::Parse("gen:0:3", std::nullopt).Load(2);
  struct Run {
    Pose2 pose, estimate;
    std::vector<float> scan;
  };
  auto run = [&](uint64_t seed) {
    NavigationEpisode episode(world, DefaultNavigationConfig(), seed);
    episode.Advance(8.0);
    return Run{episode.robot_pose(), episode.estimated_pose(), episode.scan()};
  };
  const Run a = run(4), b = run(4), c = run(5);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.y, b.pose.y);
  EXPECT_EQ(a.estimate.yaw, b.estimate.yaw);
  EXPECT_EQ(a.scan, b.scan);
  // Another seed draws other laser and IMU noise (what it changes in the run can be little:
  // 1 mm of range noise seldom moves a hit into another 0.1 m cell).
  EXPECT_NE(a.scan, c.scan);
}

// The stack sees the EKF's estimate: the yaw follows the exact IMU, the position drifts from
// the truth by the tyres' slip, which hard acceleration at mu = 0.5 makes visible.
TEST(GazeboProfileTest, TheStackNavigatesOnADriftingOdomFrame) {
  NavigationConfig config = DefaultNavigationConfig();
  config.teb.max_vel_x = 2.0;
  NavigationEpisode episode(OpenWorld({0, 50}), config, 1);
  episode.Advance(6.0);
  const Pose2 truth = episode.robot_pose(), estimate = episode.estimated_pose();
  EXPECT_GT(truth.y, 5.0);
  const double drift = std::hypot(estimate.x - truth.x, estimate.y - truth.y);
  EXPECT_GT(drift, 0.05);  // the odometry ran ahead while the wheels slipped
  EXPECT_LT(drift, 1.0);
  EXPECT_NEAR(WrapAngle(estimate.yaw - truth.yaw), 0.0, 0.01);
  // The ideal profile plans on the truth.
  NavigationEpisode ideal(OpenWorld({0, 50}), ProfileConfig(Profile::kIdeal), 1);
  ideal.Advance(2.0);
  EXPECT_EQ(ideal.estimated_pose().x, ideal.robot_pose().x);
}

// No path through the wall: global planning fails for planner_patience, the recoveries run
// (the clearing ones clear nothing, the rotations turn in place), move_base aborts, and the
// run ends as the timeout BARN records, without simulating the stopped robot to 100 s.
TEST(GazeboProfileTest, AnUnreachableGoalEndsInAbortAndTimeout) {
  NavigationEpisode episode(WalledWorld(), DefaultNavigationConfig(), 3);
  episode.RunToEnd();
  const EpisodeResult& r = episode.result();
  EXPECT_TRUE(r.timeout);
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.time, 100.0);
  EXPECT_TRUE(episode.counters().aborted);
  EXPECT_EQ(episode.counters().recoveries, 4);
  EXPECT_GT(episode.counters().failed_global_plans, 0);
  EXPECT_LT(r.sim_seconds, 60.0);
  EXPECT_EQ(episode.move_base_state(), MoveBaseState::kAborted);
}

TEST(GazeboProfileTest, FixedMechanismsCannotChangeMidEpisode) {
  NavigationEpisode episode(OpenWorld({0, 50}), DefaultNavigationConfig(), 1);
  EXPECT_THROW(episode.SetParameter("move_base", 0), std::invalid_argument);
  EXPECT_NO_THROW(episode.SetParameter("controller_patience", 5));
  NavigationConfig config = DefaultNavigationConfig();
  SetNavigationParameter(config, "move_base", 0);  // before an episode: fine
  NavigationEpisode without(OpenWorld({0, 50}), config, 1);
  without.Advance(1.0);
  EXPECT_EQ(without.move_base_state(), MoveBaseState::kControlling);
}

// move_base's global planner runs at planner_frequency (20 Hz); with ros_rates off it runs
// at the ideal loop's global_replan_period instead, also when that is tuned mid-episode.
TEST(GazeboProfileTest, TheRatesSwitchSetsTheGlobalPlannersRate) {
  NavigationEpisode ros(OpenWorld({0, 50}), DefaultNavigationConfig(), 1);
  ros.Advance(2.0);
  EXPECT_NEAR(ros.counters().global_plans, 40, 1);
  NavigationConfig config = DefaultNavigationConfig();
  SetNavigationParameter(config, "ros_rates", 0);
  NavigationEpisode slow(OpenWorld({0, 50}), config, 1);
  slow.Advance(2.0);
  EXPECT_NEAR(slow.counters().global_plans, 2, 1);
  slow.SetParameter("global_replan_period", 0.5);
  const long before = slow.counters().global_plans;
  slow.Advance(2.0);
  EXPECT_NEAR(slow.counters().global_plans - before, 4, 1);
}

// The costmap's update thread runs at its own phase, drawn per episode (the same for a seed):
// over seeds it falls on many steps of the control period; switched off, on the cycle's.
TEST(GazeboProfileTest, TheCostmapUpdatesAtItsOwnPhase) {
  const World world = OpenWorld({0, 6});
  std::set<long> phases;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    NavigationEpisode episode(world, ProfileConfig(Profile::kGazebo), seed);
    EXPECT_GE(episode.costmap_phase(), 0);
    EXPECT_LT(episode.costmap_phase(), 20);  // 10 Hz updates of 200 Hz physics
    EXPECT_EQ(NavigationEpisode(world, ProfileConfig(Profile::kGazebo), seed).costmap_phase(),
              episode.costmap_phase());
    phases.insert(episode.costmap_phase());
  }
  EXPECT_GE(phases.size(), 10u);
  NavigationConfig off = ProfileConfig(Profile::kGazebo);
  off.fidelity.costmap_phase = 0;
  EXPECT_EQ(NavigationEpisode(world, off, 3).costmap_phase(), 0);
}

}  // namespace
}  // namespace barn
