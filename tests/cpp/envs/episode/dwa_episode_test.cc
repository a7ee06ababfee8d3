// Episodes with BARN's baseline local planner: DWA inside move_base, in both profiles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/episode/navigation_episode.h"
#include "envs/episode/parameter_registry.h"
#include "tests/cpp/envs/episode/test_worlds.h"

namespace barn {
namespace {

using test::OpenWorld;

// Two rows of cylinders 1.6 m apart along +y: an open corridor to the goal.
World CorridorWorld() {
  World world = OpenWorld({0, 9});
  world.id = "corridor";
  for (double y = -1; y <= 10; y += 0.25) {
    world.cylinders.push_back({{-0.8, y}, 0.075});
    world.cylinders.push_back({{0.8, y}, 0.075});
  }
  return world;
}

TEST(DwaEpisodeTest, TheConfigurationIsBarnsDwaStack) {
  const NavigationConfig config = ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa);
  EXPECT_EQ(config.planner, LocalPlannerKind::kDwa);
  EXPECT_DOUBLE_EQ(config.planner_rate, 20);
  EXPECT_DOUBLE_EQ(config.costmap_update_rate, 20);
  EXPECT_DOUBLE_EQ(config.local_costmap_size, 10);
  EXPECT_DOUBLE_EQ(config.costmap.resolution, 0.05);
  EXPECT_DOUBLE_EQ(config.costmap.inflation_radius, 0.30);
  EXPECT_DOUBLE_EQ(config.dwa.max_vel_x, 0.5);
  EXPECT_EQ(config.dwa.vtheta_samples, 20);
  EXPECT_EQ(config.fidelity.move_base, 1);
  EXPECT_EQ(ProfileConfig(Profile::kIdeal, LocalPlannerKind::kDwa).fidelity.move_base, 0);
}

TEST(DwaEpisodeTest, ACorridorIsDrivenAtMaxVelX) {
  for (const Profile profile : {Profile::kGazebo, Profile::kIdeal}) {
    NavigationEpisode episode(CorridorWorld(), ProfileConfig(profile, LocalPlannerKind::kDwa), 2);
    double fastest = 0;
    while (!episode.done()) {
      episode.Step();
      fastest = std::max(fastest, episode.robot_twist().forward);
    }
    EXPECT_TRUE(episode.result().success) << ProfileName(profile);
    EXPECT_FALSE(episode.result().collision);
    EXPECT_NEAR(fastest, 0.5, 0.03) << ProfileName(profile);
    // 8 m at 0.5 m/s, with the start and the turn-free corridor: 16 s and a little.
    EXPECT_LT(episode.result().time, 20.0) << ProfileName(profile);
    EXPECT_NEAR(episode.counters().planner_calls, episode.time() * 20, 1.0);
    EXPECT_EQ(episode.counters().lm_iterations, 0);  // TEB does not run
  }
}

// A post a cell beyond the padded footprint's front edge (outside the cells the obstacle
// layer's footprint clearing frees): every rollout forward or turning in place touches it,
// so DWA backs up at escape_vel (the escape), then drives around the post.
TEST(DwaEpisodeTest, AnObstacleAtTheFrontEdgeTriggersTheEscape) {
  World world = OpenWorld({0, 6});
  world.id = "post ahead";
  world.cylinders.push_back({{0.0, 0.38}, 0.01});
  NavigationEpisode episode(world, ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa), 1);
  bool escaped = false;
  double lowest_y = 0;
  while (!episode.done()) {
    episode.Step();
    escaped = escaped || episode.dwa()->planner().escaping();
    lowest_y = std::min(lowest_y, episode.robot_pose().y);
  }
  EXPECT_TRUE(escaped);
  EXPECT_LT(lowest_y, -0.05);  // it backed away from the post
  EXPECT_TRUE(episode.result().success);
}

// A thin post in front of the robot, inside its padded footprint but off its outline: the
// robot's cell is inscribed, so every rollout has no path to the goal (no escape either)
// and DWA fails at every cycle. With BARN's rates move_base's planner thread (20 Hz)
// finishes a plan between any two control cycles and sets CONTROLLING over CLEARING, so
// no recovery runs and the run times out; with the planner slower than the controller,
// CLEARING survives to a control cycle and the recoveries run, then move_base aborts.
// The obstacle layer's footprint clearing would free the post's cell at every update, so
// these runs switch it off: what they test is move_base's answer to failing cycles.
NavigationConfig DwaWithoutFootprintClearing() {
  NavigationConfig config = ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa);
  config.fidelity.footprint_clearing = 0;
  return config;
}

World PostInsideTheFootprint() {
  World world = OpenWorld({0, 6});
  world.id = "post inside";
  world.cylinders.push_back({{0.0, 0.28}, 0.01});
  return world;
}

// With the planner planning in no time and no timer lateness, a plan ends between any two
// control cycles and no recovery ever runs.
TEST(DwaEpisodeTest, NoTrajectoryMeansFailuresAndTheRaceKeepsRecoveriesAway) {
  NavigationConfig config = DwaWithoutFootprintClearing();
  config.fidelity.move_base_timing = 0;
  NavigationEpisode episode(PostInsideTheFootprint(), config, 1);
  episode.Advance(30.0);
  const PipelineCounters& c = episode.counters();
  EXPECT_FALSE(episode.done());
  EXPECT_EQ(c.failed_global_plans, 0);
  EXPECT_GT(c.infeasible_plans, 500);
  EXPECT_EQ(c.recoveries, 0);
  EXPECT_FALSE(episode.dwa()->planner().escaping());
  EXPECT_LT(std::hypot(episode.robot_pose().x, episode.robot_pose().y), 1e-3);
}

// In time, the planner's timer fires up to a millisecond late every period and its next
// period counts from that late start, so its plans drift against BARN's 20 Hz control cycle
// until one ends after the cycle that reads CLEARING: the first recovery runs a few seconds
// after controller_patience (15 s) ran out, each further one a few seconds after the last.
TEST(DwaEpisodeTest, InTimeThePlannersDriftLetsTheRecoveriesRun) {
  NavigationEpisode episode(PostInsideTheFootprint(), DwaWithoutFootprintClearing(), 1);
  std::vector<double> recovery_times;
  while (!episode.done() && episode.time() < 60.0) {
    const long before = episode.counters().recoveries;
    episode.Step();
    if (episode.counters().recoveries > before) recovery_times.push_back(episode.time());
  }
  ASSERT_GE(recovery_times.size(), 2u);
  // (50 ms - plan_duration) / the mean lateness (0.5 ms): about 97 cycles, 4.9 s.
  EXPECT_GT(recovery_times[0], 15.0 + 2.0);
  EXPECT_LT(recovery_times[0], 15.0 + 8.0);
  EXPECT_EQ(episode.counters().recoveries_by_kind[0], 1);  // the conservative reset first
}

TEST(DwaEpisodeTest, NoTrajectoryWithASlowerPlannerEndsInRecoveriesAndAbort) {
  NavigationConfig config = DwaWithoutFootprintClearing();
  config.move_base.planner_frequency = 5;  // Hz, below the 20 Hz control cycle
  NavigationEpisode episode(PostInsideTheFootprint(), config, 1);
  episode.RunToEnd();
  const PipelineCounters& c = episode.counters();
  EXPECT_TRUE(episode.result().timeout);
  EXPECT_FALSE(episode.result().collision);
  EXPECT_GT(c.infeasible_plans, 100);
  EXPECT_EQ(c.recoveries, 4);
  EXPECT_TRUE(c.aborted);
}

TEST(DwaEpisodeTest, ParametersLandInTheDwaPlanner) {
  NavigationEpisode episode(CorridorWorld(),
                            ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa), 2);
  episode.SetParameter("max_vel_x", 1.0);
  episode.SetParameter("vx_samples", 12);
  EXPECT_DOUBLE_EQ(episode.GetParameter("max_vel_x"), 1.0);
  episode.Advance(0.1);
  EXPECT_DOUBLE_EQ(episode.dwa()->params().max_vel_x, 1.0);
  EXPECT_EQ(episode.dwa()->params().vx_samples, 12);
  EXPECT_THROW(episode.SetParameter("weight_obstacle", 10), std::invalid_argument);  // TEB's
  EXPECT_THROW(episode.SetParameter("vx_samples", 6.5), std::invalid_argument);
  EXPECT_THROW(episode.SetParameter("vtheta_samples", 0), std::invalid_argument);
}

TEST(DwaEpisodeTest, EachPlannerHasItsOwnParameterList) {
  const ParameterInfo* dwa = FindNavigationParameter("max_vel_x", LocalPlannerKind::kDwa);
  const ParameterInfo* teb = FindNavigationParameter("max_vel_x", LocalPlannerKind::kTeb);
  ASSERT_TRUE(dwa && teb);
  EXPECT_EQ(dwa->target, ParameterTarget::kDwa);
  EXPECT_EQ(teb->target, ParameterTarget::kTeb);
  EXPECT_TRUE(FindNavigationParameter("vtheta_samples", LocalPlannerKind::kDwa)->integer);
  EXPECT_EQ(FindNavigationParameter("vtheta_samples", LocalPlannerKind::kTeb), nullptr);
  EXPECT_EQ(FindNavigationParameter("dt_ref", LocalPlannerKind::kDwa), nullptr);
  // Shared parts of the stack are in both.
  EXPECT_NE(FindNavigationParameter("inflation_radius", LocalPlannerKind::kDwa), nullptr);
  NavigationConfig config = ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa);
  EXPECT_DOUBLE_EQ(GetNavigationParameter(config, "path_distance_bias"), 0.75);
  EXPECT_EQ(SetNavigationParameter(config, "goal_distance_bias", 2.0), ParameterTarget::kDwa);
  EXPECT_DOUBLE_EQ(config.dwa.goal_distance_bias, 2.0);
}

}  // namespace
}  // namespace barn
