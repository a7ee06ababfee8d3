#include "envs/episode/navigation_episode.h"

#include <gtest/gtest.h>

#include "tests/cpp/envs/episode/test_worlds.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

using test::OpenWorld;

TEST(NavigationEpisodeTest, CallsPerSimulatedSecondAreExact) {
  NavigationEpisode episode(OpenWorld({0, 50}), ProfileConfig(Profile::kIdeal), 1);
  int tuner_calls = 0;
  episode.SetTuner([&](NavigationEpisode&) { ++tuner_calls; });
  episode.Advance(1.0);
  const PipelineCounters& c = episode.counters();
  EXPECT_EQ(c.physics_steps, 200);
  EXPECT_EQ(c.laser_scans, 50);
  EXPECT_EQ(c.controller_calls, 50);
  EXPECT_EQ(c.planner_calls, 10);
  EXPECT_EQ(c.tuner_calls, 1);
  EXPECT_EQ(tuner_calls, 1);
  EXPECT_EQ(c.global_plans, 1);  // once a second; nothing blocks the path
  episode.Advance(2.0);
  EXPECT_EQ(episode.counters().physics_steps, 600);
  EXPECT_EQ(episode.counters().planner_calls, 30);
  EXPECT_EQ(episode.counters().tuner_calls, 3);
  EXPECT_EQ(episode.counters().global_plans, 3);
  EXPECT_DOUBLE_EQ(episode.time(), 3.0);
}

TEST(NavigationEpisodeTest, ScansCastWhenReadAreTheScansTakenThen) {
  // Scans are cast when first read, from the pose and noise of the moment they were
  // taken: reading every scan at once, or only the last one long after, gives one run.
  const NavigationConfig config = ProfileConfig(Profile::kGazebo);
  World world = OpenWorld({0, 50});
  for (int k = 1; k <= 8; ++k) world.cylinders.push_back({{k % 2 ? 1.2 : -1.2, 0.8 * k}, 0.15});
  NavigationEpisode eager(world, config, 7), lazy(world, config, 7);
  std::vector<float> taken;
  for (int step = 0; step < 607; ++step) {
    eager.Step();
    taken = eager.scan();
    lazy.Step();
  }
  EXPECT_EQ(eager.counters().laser_scans, 152);
  EXPECT_GT(eager.robot_pose().y, 0.5);  // under way: a scan from a later pose would differ
  EXPECT_EQ(lazy.scan(), taken);  // the scan of step 604 (no costmap update), read 2 steps on
  EXPECT_EQ(lazy.robot_pose().x, eager.robot_pose().x);
  EXPECT_EQ(lazy.robot_pose().y, eager.robot_pose().y);
}

TEST(NavigationEpisodeTest, OtherRatesAreHonouredAndBadRatesRejected) {
  NavigationConfig config = ProfileConfig(Profile::kIdeal);
  config.planner_rate = 20;
  config.controller_rate = 100;
  NavigationEpisode episode(OpenWorld({0, 50}), config, 1);
  episode.Advance(1.0);
  EXPECT_EQ(episode.counters().planner_calls, 20);
  EXPECT_EQ(episode.counters().controller_calls, 100);
  config.planner_rate = 30;  // 200 / 30 is not whole
  EXPECT_THROW(NavigationEpisode(OpenWorld({0, 50}), config, 1), std::invalid_argument);
}

TEST(NavigationEpisodeTest, JudgeFollowsTheChallengeRules) {
  EXPECT_EQ(JudgeEpisode(false, 10, 100, 1.0, 1.0), EpisodeStatus::kSuccess);  // exactly 1 m
  EXPECT_EQ(JudgeEpisode(false, 10, 100, 1.0 + 1e-12, 1.0), EpisodeStatus::kRunning);
  EXPECT_EQ(JudgeEpisode(true, 10, 100, 0.5, 1.0),
            EpisodeStatus::kCollision);  // collision beats the goal
  EXPECT_EQ(JudgeEpisode(false, 100, 100, 0.5, 1.0),
            EpisodeStatus::kTimeout);  // so does the time limit
  EXPECT_EQ(JudgeEpisode(true, 100, 100, 0.5, 1.0), EpisodeStatus::kCollision);
  EXPECT_EQ(JudgeEpisode(false, 99.99, 100, 3, 1.0), EpisodeStatus::kRunning);
}

TEST(NavigationEpisodeTest, ScoreIsClippedBetweenTwoAndEightOptimalTimes) {
  EXPECT_DOUBLE_EQ(BarnScore(true, 5, 5), 0.5);  // faster than 2 T_opt still scores 1/2
  EXPECT_DOUBLE_EQ(BarnScore(true, 20, 5), 0.25);
  EXPECT_DOUBLE_EQ(BarnScore(true, 100, 5), 0.125);
  EXPECT_DOUBLE_EQ(BarnScore(false, 20, 5), 0.0);
}

TEST(NavigationEpisodeTest, ReachesAGoalInOpenSpaceWithTheClockFromFirstMotion) {
  const Point2 goal{0, 6};
  World world = OpenWorld(goal);
  NavigationEpisode episode(world, ProfileConfig(Profile::kIdeal), 3);
  episode.RunToEnd();
  const EpisodeResult& r = episode.result();
  ASSERT_TRUE(r.success) << EpisodeStatusName(r.status);
  // 5 m at up to 0.5 m/s; the clock starts after the first 0.1 m, so T < sim time.
  EXPECT_GT(r.time, 9.5);
  EXPECT_LT(r.time, 12.0);
  EXPECT_LT(r.time, r.sim_seconds);
  EXPECT_NEAR(std::hypot(episode.robot_pose().x - goal.x, episode.robot_pose().y - goal.y), 1.0,
              0.01);
  EXPECT_DOUBLE_EQ(r.score, BarnScore(true, r.time, world.path.optimal_time));
  EXPECT_GT(r.tracking_samples, 50);
  EXPECT_LT(r.tracking_error, 0.05);
}

TEST(NavigationEpisodeTest, TimeoutEndsTheRunAtTheLimit) {
  NavigationConfig config = ProfileConfig(Profile::kIdeal);
  config.timeout = 2.0;
  NavigationEpisode episode(OpenWorld({0, 50}), config, 1);
  episode.RunToEnd();
  EXPECT_TRUE(episode.result().timeout);
  EXPECT_NEAR(episode.result().time, 2.0, 1e-9);
  EXPECT_EQ(episode.result().score, 0.0);
}

TEST(NavigationEpisodeTest, CollisionOnTheLastStepEndsTheRun) {
  // A wall across the way that the planner cannot see in time: the laser sees it, but it
  // starts 0.3 m ahead of the robot, beyond which no plan avoids it at the initial speed.
  World world = OpenWorld({0, 10});
  NavigationConfig config = ProfileConfig(Profile::kIdeal);
  config.robot.drive = DriveKind::kIdealUnicycle;
  config.teb.max_vel_x = 2.0;
  config.costmap.obstacle_range = 0.01;  // the costmap never marks: the robot is blind
  world.walls.push_back({{-5, 3}, {5, 3}});
  NavigationEpisode episode(world, config, 1);
  episode.RunToEnd();
  const EpisodeResult& r = episode.result();
  ASSERT_TRUE(r.collision) << EpisodeStatusName(r.status);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.score, 0.0);
  ASSERT_FALSE(episode.collisions().empty());
  EXPECT_NEAR(episode.collisions().front().point.y, 3.0, 0.01);
  EXPECT_DOUBLE_EQ(r.sim_seconds, episode.collisions().front().time);
  const long steps = episode.counters().physics_steps;
  episode.Step();  // a finished episode does not advance
  EXPECT_EQ(episode.counters().physics_steps, steps);
}

TEST(NavigationEpisodeTest, ParametersChangeBetweenCyclesAndBadOnesAreRejected) {
  NavigationEpisode episode(OpenWorld({0, 50}), ProfileConfig(Profile::kIdeal), 1);
  episode.SetParameter("max_vel_x", 1.5);
  episode.SetParameter("inflation_radius", 0.3);
  EXPECT_DOUBLE_EQ(episode.GetParameter("max_vel_x"), 1.5);
  episode.Advance(3.0);
  EXPECT_GT(episode.robot_twist().forward, 1.0);  // faster than the default 0.5 m/s
  EXPECT_THROW(episode.SetParameter("max_vel_x", 7.0), std::invalid_argument);
  EXPECT_THROW(episode.SetParameter("no_such_parameter", 1.0), std::invalid_argument);
  EXPECT_THROW(episode.SetParameter("dt_hysteresis", 0.4), std::invalid_argument);  // >= dt_ref
  EXPECT_DOUBLE_EQ(episode.GetParameter("dt_hysteresis"), 0.05);  // unchanged after a rejection
}

// Every registered parameter reaching the stack: parameter_registry_test.cc.

TEST(NavigationEpisodeTest, Rc50WithoutAPolicyIsAnError) {
  NavigationConfig config = ProfileConfig(Profile::kIdeal);
  config.controller = ControllerKind::kRc50;
  NavigationEpisode episode(OpenWorld({0, 50}), config, 1);
  EXPECT_THROW(episode.Step(), std::logic_error);
}

class ConstantFeedback : public FeedbackPolicy {
 public:
  void Feedback(const ControlContext& context, double* linear, double* angular) override {
    ++calls;
    EXPECT_TRUE(context.scan != nullptr);
    *linear = 0.0;
    *angular = 0.3;
  }
  int calls = 0;
};

TEST(NavigationEpisodeTest, Rc50AddsTheFeedbackAtFiftyHertz) {
  NavigationConfig config = ProfileConfig(Profile::kIdeal);
  config.controller = ControllerKind::kRc50;
  NavigationEpisode episode(OpenWorld({0, 50}), config, 1);
  ConstantFeedback feedback;
  episode.SetFeedbackPolicy(&feedback);
  episode.Advance(1.0);
  EXPECT_EQ(feedback.calls, 50);
  // Without the feedback (fc50, the same feedforward) the robot drives straight ahead.
  config.controller = ControllerKind::kFc50;
  NavigationEpisode plain(OpenWorld({0, 50}), config, 1);
  plain.Advance(1.0);
  EXPECT_NEAR(plain.robot_pose().yaw, M_PI / 2, 0.05);
  EXPECT_GT(episode.robot_pose().yaw - plain.robot_pose().yaw,
            0.01)  // the correction turned it left
      << episode.robot_pose().yaw << " vs " << plain.robot_pose().yaw;
}

TEST(NavigationEpisodeTest, Fc50AndFc10BothNavigateABarnLikeWorld) {
  const World world = WorldSet::Parse("gen:1:1", std::nullopt).Load(0);
  for (ControllerKind controller : {ControllerKind::kFc10, ControllerKind::kFc50}) {
    NavigationConfig config = ProfileConfig(Profile::kIdeal);
    config.controller = controller;
    NavigationEpisode episode(world, config, 9);
    episode.RunToEnd();
    EXPECT_TRUE(episode.result().success)
        << ControllerName(controller) << ": " << EpisodeStatusName(episode.result().status);
  }
}

}  // namespace
}  // namespace barn
