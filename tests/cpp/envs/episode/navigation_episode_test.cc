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
  EXPECT_EQ(tuner_calls, 2);     // its tick, and once more after the first scan (see SetTuner)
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

// A tuner that acts on the scan: at the start the first scan comes after its tick, so it is
// asked once more then, and its setting plans from the second planning cycle on, as the
// tuning face's first action does (the face sets it after the reset's first plan).
TEST(NavigationEpisodeTest, TheTunerActsOnTheFirstScanFromTheSecondCycle) {
  const World world = WorldSet::Parse("gen:1:1", std::nullopt).Load(0);
  NavigationConfig config = ProfileConfig(Profile::kGazebo);
  NavigationEpisode episode(world, config, 2);
  std::vector<double> asked;  // times the tuner found a scan
  episode.SetTuner([&](NavigationEpisode& e) {
    if (!e.has_scan()) return;
    asked.push_back(e.time());
    e.SetParameter("max_vel_x", 1.5);
  });
  episode.BeginStep();
  ASSERT_EQ(asked, std::vector<double>{0.0});
  EXPECT_DOUBLE_EQ(episode.GetParameter("max_vel_x"), 1.5);
  episode.Advance(1.0);
  episode.BeginStep();  // the next tick
  EXPECT_EQ(asked, (std::vector<double>{0.0, 1.0}));
  // The same as setting it by hand after the first plan (what the tuning face does).
  NavigationEpisode by_hand(world, config, 2);
  by_hand.BeginStep();
  by_hand.SetParameter("max_vel_x", 1.5);
  by_hand.Advance(1.0);
  EXPECT_EQ(by_hand.robot_pose().x, episode.robot_pose().x);
  EXPECT_EQ(by_hand.robot_pose().y, episode.robot_pose().y);
}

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

// A feedback far beyond the limits: the command stays within the planner's current velocity
// limits and moves from the last command no faster than its acceleration limits allow,
// except where the feedforward itself lies outside (never cut).
class SaturatingFeedback : public FeedbackPolicy {
 public:
  explicit SaturatingFeedback(const NavigationEpisode* episode) : episode_(episode) {}
  void Feedback(const ControlContext& context, double* linear, double* angular) override {
    feedforward_linear = context.feedforward_linear;
    feedforward_angular = context.feedforward_angular;
    previous_linear = episode_->last_linear_command();
    previous_angular = episode_->last_angular_command();
    const double sign = (calls++ / 25) % 2 == 0 ? 1.0 : -1.0;  // flips every half second
    *linear = 5.0 * sign;
    *angular = -8.0 * sign;
  }
  const NavigationEpisode* episode_;
  int calls = 0;
  double feedforward_linear = 0, feedforward_angular = 0, previous_linear = 0, previous_angular = 0;
};

TEST(NavigationEpisodeTest, Rc50BoundsTheFeedbackByThePlannersLimits) {
  const World world = WorldSet::Parse("gen:1:1", std::nullopt).Load(0);
  NavigationConfig config = ProfileConfig(Profile::kGazebo);
  config.controller = ControllerKind::kRc50;
  NavigationEpisode episode(world, config, 3);
  episode.SetParameter("max_vel_x", 0.8);  // a tuner's slow-down
  SaturatingFeedback feedback(&episode);
  episode.SetFeedbackPolicy(&feedback);
  const double dt = 1.0 / config.controller_rate, tolerance = 1e-12;
  int moved_by_feedback = 0;
  for (int tick = 0; tick < 50 * 20 && !episode.done(); ++tick) {
    const int calls = feedback.calls;
    for (int k = 0; k < 4 && !episode.done(); ++k) episode.Step();  // one 0.02 s tick
    if (feedback.calls == calls) continue;  // the controller was not asked (a recovery)
    const double v = episode.last_linear_command(), w = episode.last_angular_command();
    const double ff_v = feedback.feedforward_linear, ff_w = feedback.feedforward_angular;
    if (v != ff_v) ++moved_by_feedback;
    EXPECT_LE(v, std::max(ff_v, 0.8) + tolerance);
    EXPECT_GE(v, std::min(ff_v, -config.teb.max_vel_x_backwards) - tolerance);
    EXPECT_LE(std::abs(w), std::max(std::abs(ff_w), config.teb.max_vel_theta) + tolerance);
    EXPECT_LE(v, std::max(ff_v, feedback.previous_linear + config.teb.acc_lim_x * dt) + tolerance);
    EXPECT_GE(v, std::min(ff_v, feedback.previous_linear - config.teb.acc_lim_x * dt) - tolerance);
    EXPECT_LE(
        w, std::max(ff_w, feedback.previous_angular + config.teb.acc_lim_theta * dt) + tolerance);
    EXPECT_GE(
        w, std::min(ff_w, feedback.previous_angular - config.teb.acc_lim_theta * dt) - tolerance);
  }
  EXPECT_GT(moved_by_feedback, 100);
}

// rc50_feedback_limits=0 (the ablation): the sum clamped to the robot's limits alone, past
// the tuner's 0.8 m/s.
TEST(NavigationEpisodeTest, Rc50FeedbackLimitsOffClampsToTheRobotAlone) {
  const World world = WorldSet::Parse("gen:1:1", std::nullopt).Load(0);
  NavigationConfig config = ProfileConfig(Profile::kGazebo);
  config.controller = ControllerKind::kRc50;
  SetNavigationParameter(config, "rc50_feedback_limits", 0);
  NavigationEpisode episode(world, config, 3);
  episode.SetParameter("max_vel_x", 0.8);
  SaturatingFeedback feedback(&episode);
  episode.SetFeedbackPolicy(&feedback);
  double fastest = 0;
  for (int k = 0; k < 200 * 2 && !episode.done(); ++k) {
    episode.Step();
    fastest = std::max(fastest, episode.last_linear_command());
  }
  EXPECT_DOUBLE_EQ(fastest, config.robot.max_linear_velocity);
  EXPECT_THROW(SetNavigationParameter(config, "rc50_feedback_limits", 2), std::invalid_argument);
}

// Without a valid trajectory the stack stops the robot, and rc50 adds nothing to the stop.
TEST(NavigationEpisodeTest, Rc50WithholdsTheFeedbackWithoutATrajectory) {
  const World world = WorldSet::Parse("gen:2:3", std::nullopt).Load(1);
  NavigationConfig config = ProfileConfig(Profile::kGazebo);
  config.controller = ControllerKind::kRc50;
  NavigationEpisode episode(world, config, 5);
  // Full speed, weight_obstacle 1, inflation 0.1: the stack runs into a place where every
  // plan is infeasible.
  episode.SetParameter("max_vel_x", 2.0);
  episode.SetParameter("weight_obstacle", 1.0);
  episode.SetParameter("inflation_radius", 0.1);
  ConstantFeedback feedback;
  episode.SetFeedbackPolicy(&feedback);
  int without_band = 0;
  while (!episode.done()) {
    episode.Step();
    if (!episode.band()) {
      ++without_band;
      EXPECT_EQ(episode.last_linear_command(), 0.0);
      EXPECT_EQ(episode.last_angular_command(), 0.0);
    }
  }
  EXPECT_GT(without_band, 1000);
  EXPECT_TRUE(episode.at_rest());
  EXPECT_GT(episode.infeasible_spans().longest(), 20.0);  // stuck for tens of seconds
  // The run ended in a stuck loop, which the diagnostics name.
  const LoopStats& loops = episode.infeasible_spans().loops();
  EXPECT_GE(loops.loops, 1);
  EXPECT_EQ(loops.ends[static_cast<size_t>(LoopEnd::kRunEnd)], 1);
  EXPECT_GT(loops.seconds, 50.0);
  EXPECT_TRUE(episode.result().timeout);
}

// The tracking error with the true poses: the same as the estimated one where the stack plans
// with the true pose (ideal), apart from it under the EKF's estimate (gazebo).
TEST(NavigationEpisodeTest, TrueTrackingErrorIsTheEstimatedOneWithoutAnEstimator) {
  const World world = WorldSet::Parse("gen:1:1", std::nullopt).Load(0);
  NavigationEpisode ideal(world, ProfileConfig(Profile::kIdeal), 9);
  ideal.RunToEnd();
  EXPECT_GT(ideal.result().tracking_samples, 50);
  EXPECT_NEAR(ideal.result().true_tracking_error, ideal.result().tracking_error, 1e-12);
  NavigationEpisode gazebo(world, ProfileConfig(Profile::kGazebo), 9);
  gazebo.RunToEnd();
  EXPECT_GT(gazebo.result().true_tracking_error, 0.0);
  EXPECT_NE(gazebo.result().true_tracking_error, gazebo.result().tracking_error);
  EXPECT_LT(std::abs(gazebo.result().true_tracking_error - gazebo.result().tracking_error), 0.05);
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
