#include "envs/planning/teb/teb_local_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"
#include "envs/planning/costmap/costmap.h"
#include "envs/planning/teb/teb_penalties.h"

namespace barn {
namespace {

std::vector<Point2> StraightPlan(double length, double y = 0.0) {
  std::vector<Point2> plan;
  for (double x = 0; x <= length + 1e-9; x += 0.05) plan.push_back({x, y});
  return plan;
}

// Drives an ideal robot along the command for `cycles` planning cycles of 0.1 s.
TebPlanResult DriveCycles(TebLocalPlanner& planner, Pose2& robot, double& v, double& w,
                          const std::vector<Point2>& plan, const std::vector<Point2>& obstacles,
                          int cycles) {
  TebPlanResult result;
  for (int k = 0; k < cycles; ++k) {
    result = planner.Plan(robot, v, w, plan, obstacles, 0.1 * k);
    v = result.linear;
    w = result.angular;
    for (int s = 0; s < 10; ++s) {  // 0.1 s in 10 ms steps
      robot.x += v * std::cos(robot.yaw) * 0.01;
      robot.y += v * std::sin(robot.yaw) * 0.01;
      robot.yaw = WrapAngle(robot.yaw + w * 0.01);
    }
  }
  return result;
}

TEST(TebLocalPlannerTest, StraightCorridorIsDrivenAtMaxVelX) {
  TebParams params = IdealTebParams();
  TebLocalPlanner planner(params);
  Pose2 robot{0, 0, 0};
  double v = 0, w = 0;
  const std::vector<Point2> corridor = [] {
    std::vector<Point2> walls;
    for (double x = -1; x <= 12; x += 0.05) walls.push_back({x, 0.7}), walls.push_back({x, -0.7});
    return walls;
  }();
  const TebPlanResult result = DriveCycles(planner, robot, v, w, StraightPlan(10), corridor, 30);
  ASSERT_TRUE(result.feasible) << result.failure;
  EXPECT_NEAR(result.linear, params.max_vel_x, 0.02);
  EXPECT_NEAR(result.angular, 0.0, 0.05);
  EXPECT_NEAR(robot.y, 0.0, 0.05);
  EXPECT_GT(robot.x, 1.2);  // 3 s, mostly at 0.5 m/s
}

TEST(TebLocalPlannerTest, FasterLimitIsReachedToo) {
  TebParams params = IdealTebParams();
  params.max_vel_x = 1.5;
  TebLocalPlanner planner(params);
  Pose2 robot{0, 0, 0};
  double v = 0, w = 0;
  const TebPlanResult result = DriveCycles(planner, robot, v, w, StraightPlan(20), {}, 30);
  ASSERT_TRUE(result.feasible) << result.failure;
  EXPECT_NEAR(result.linear, 1.5, 0.06);
}

double MinClearance(const TebParams& params, const TimedElasticBand& band,
                    const std::vector<Point2>& obstacles) {
  double best = 1e9;
  for (int i = 1; i + 1 < band.size(); ++i) {
    for (const Point2& o : obstacles)
      best = std::min(best, FootprintDistance(params, band.poses[i], o));
  }
  return best;
}

TEST(TebLocalPlannerTest, WallOfObstaclesIsPassedKeepingMinObstacleDist) {
  TebParams params = IdealTebParams();
  TebLocalPlanner planner(params);
  // A wall across the left half of the straight path at x = 1.5; the plan goes around it
  // on the right, as a global planner would, and TEB must keep its distance.
  std::vector<Point2> wall;
  for (double y = -0.2; y <= 1.5; y += 0.05) wall.push_back({1.5, y});
  std::vector<Point2> plan;
  for (double x = 0; x <= 3.0; x += 0.05) {
    const double offset = x < 0.5   ? 0
                          : x < 1.0 ? -(x - 0.5) * 1.4
                          : x < 2.0 ? -0.7
                          : x < 2.5 ? -0.7 + (x - 2.0) * 1.4
                                    : 0;
    plan.push_back({x, offset});
  }
  Pose2 robot{0, 0, 0};
  double v = 0, w = 0;
  double closest = 1e9;
  for (int k = 0; k < 60 && robot.x < 2.6; ++k) {
    const TebPlanResult result = DriveCycles(planner, robot, v, w, plan, wall, 1);
    ASSERT_TRUE(result.feasible) << "cycle " << k << ": " << result.failure;
    closest = std::min(closest, MinClearance(params, result.band, wall));
    for (const Point2& o : wall) closest = std::min(closest, FootprintDistance(params, robot, o));
  }
  EXPECT_GT(robot.x, 2.5) << "the robot passed the wall";
  // Obstacle distance is a soft constraint: TEB keeps it up to a few centimetres.
  EXPECT_GT(closest, params.min_obstacle_dist - 0.05);
}

TEST(TebLocalPlannerTest, VelocityAndAccelerationLimitsHoldAlongTheBand) {
  TebParams params = IdealTebParams();
  params.max_vel_x = 0.8;
  params.max_vel_theta = 1.0;
  TebLocalPlanner planner(params);
  // A plan with a 90 degree turn.
  std::vector<Point2> plan;
  for (double x = 0; x <= 1.5; x += 0.05) plan.push_back({x, 0});
  for (double y = 0.05; y <= 2.0; y += 0.05) plan.push_back({1.5, y});
  Pose2 robot{0, 0, 0};
  double v = 0, w = 0;
  for (int cycle = 0; cycle < 15; ++cycle) {
    const TebPlanResult result = DriveCycles(planner, robot, v, w, plan, {}, 1);
    ASSERT_TRUE(result.feasible);
    // The command itself is saturated: the hard limits always hold.
    EXPECT_LE(result.linear, params.max_vel_x);
    EXPECT_LE(std::abs(result.angular), params.max_vel_theta);
    const TimedElasticBand& band = result.band;
    const double eps = params.penalty_epsilon;
    std::vector<double> lin, ang;
    for (int i = 0; i + 1 < band.size(); ++i) {
      const Pose2& a = band.poses[i];
      const Pose2& b = band.poses[i + 1];
      const double dt = band.dts[i];
      lin.push_back(
          std::hypot(b.x - a.x, b.y - a.y) / dt *
          teb::FastSigmoid(100 * ((b.x - a.x) * std::cos(a.yaw) + (b.y - a.y) * std::sin(a.yaw))));
      ang.push_back(WrapAngle(b.yaw - a.yaw) / dt);
      // The limits are soft (quadratic penalties traded against time): with the BARN
      // weights the band may exceed them by a small fraction, never by much.
      EXPECT_LT(lin.back(), params.max_vel_x * 1.15) << "cycle " << cycle << " segment " << i;
      EXPECT_LT(std::abs(ang.back()), params.max_vel_theta * 1.15 + eps)
          << "cycle " << cycle << " segment " << i;
    }
    for (size_t i = 0; i + 1 < lin.size(); ++i) {
      const double dt = (band.dts[i] + band.dts[i + 1]) / 2;
      EXPECT_LT(std::abs(lin[i + 1] - lin[i]) / dt, params.acc_lim_x * 1.1 + eps)
          << "cycle " << cycle;
      EXPECT_LT(std::abs(ang[i + 1] - ang[i]) / dt, params.acc_lim_theta * 1.2 + eps)
          << "cycle " << cycle;
    }
  }
}

TEST(TebLocalPlannerTest, WarmStartKeepsTheBand) {
  TebParams params = IdealTebParams();
  TebLocalPlanner planner(params);
  const std::vector<Point2> plan = StraightPlan(10, 0.0);
  std::vector<Point2> obstacles{{1.2, 0.25}};
  const TebPlanResult first = planner.Plan({0, 0, 0}, 0.3, 0, plan, obstacles, 0.0);
  ASSERT_TRUE(first.feasible);
  const TebPlanResult second = planner.Plan({0.03, 0, 0}, 0.3, 0, plan, obstacles, 0.1);
  ASSERT_TRUE(second.feasible);
  // The band bends away from the obstacle both times; the second is the first continued.
  ASSERT_GE(second.band.size(), 4);
  int matched = 0;
  for (int i = 1; i + 1 < second.band.size(); ++i) {
    double best = 1e9;
    for (const Pose2& p : first.band.poses)
      best = std::min(best, std::hypot(p.x - second.band.poses[i].x, p.y - second.band.poses[i].y));
    matched += best < 0.08;
  }
  EXPECT_GE(matched, (second.band.size() - 2) * 3 / 4);
}

TEST(TebLocalPlannerTest, AutoResizeKeepsDtNearDtRef) {
  TebParams params = IdealTebParams();
  TimedElasticBand band;
  band.InitFromPlan({0, 0, 0}, StraightPlan(3), {3, 0, 0}, params);
  band.AutoResize(params);
  ASSERT_GE(band.size(), params.min_samples);
  for (size_t i = 0; i + 1 < band.dts.size(); ++i) {
    EXPECT_GE(band.dts[i], params.dt_ref - params.dt_hysteresis - 1e-9) << i;
    EXPECT_LE(band.dts[i], params.dt_ref + params.dt_hysteresis + 1e-9) << i;
  }
  EXPECT_NEAR(band.TotalTime(), 3.0 / params.max_vel_x, 1e-9);  // resizing keeps total time
}

TEST(TebLocalPlannerTest, ObstacleOnTheRobotMakesThePlanInfeasible) {
  TebLocalPlanner planner{TebParams{}};
  const TebPlanResult result = planner.Plan({0, 0, 0}, 0, 0, StraightPlan(5), {{0.1, 0.0}}, 0.0);
  EXPECT_FALSE(result.feasible);
  EXPECT_EQ(result.linear, 0.0);
  EXPECT_NE(result.failure.find("not feasible"), std::string::npos);
}

// The ideal loop's cycle with homotopy classes reads the episode's clock: with a selection
// hysteresis that penalises the band followed, the choice changes from cycle to cycle, and
// a switching_blocking_period holds it for that long.
TEST(TebLocalPlannerTest, HomotopySwitchingFollowsTheClock) {
  TebParams params;
  params.enable_homotopy_class_planning = 1;
  params.selection_cost_hysteresis = 2.0;  // the band followed costs double
  const std::vector<Point2> obstacles{{2.0, 0.05}};
  auto switches = [&](double blocking_period) {
    params.switching_blocking_period = blocking_period;
    TebLocalPlanner planner(params, 7);
    int count = 0;
    double side = 0;
    for (int k = 0; k < 6; ++k) {
      const TebPlanResult result =
          planner.Plan({0, 0, 0}, 0, 0, StraightPlan(4), obstacles, 0.1 * k);
      EXPECT_TRUE(result.feasible) << k;
      double widest = 0;
      for (const Pose2& p : result.band.poses) {
        if (std::abs(p.y) > std::abs(widest)) widest = p.y;
      }
      if (k > 0 && (widest > 0) != (side > 0)) ++count;
      side = widest;
    }
    return count;
  };
  EXPECT_GE(switches(0.0), 2);
  EXPECT_EQ(switches(10.0), 1);  // one switch, then held for 10 s
}

TEST(TebLocalPlannerTest, InvalidParametersAreRejected) {
  TebParams params = IdealTebParams();
  params.max_vel_x = -1;
  EXPECT_THROW(TebLocalPlanner{params}, std::invalid_argument);
  TebLocalPlanner planner{TebParams{}};
  params = TebParams{};
  params.weight_obstacle = NAN;
  try {
    planner.SetParams(params);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("weight_obstacle"), std::string::npos);
  }
}

// teb_local_planner_ros checks the first poses with the costmap's padded footprint
// (+-0.31 x +-0.265 m), larger than TEB's own model (+-0.254 x +-0.215): an obstacle between
// the two outlines is fine for the optimiser and infeasible for the check.
class TebRosTest : public ::testing::Test {
 protected:
  TebRosTest() : costmap_(CostmapParams{}, {0, 0}) {
    params_.enable_homotopy_class_planning = 0;
    plan_ = StraightPlan(4);
  }
  TebPlanResult Cycle(TebLocalPlanner& planner, double time, double goal_yaw = 0) {
    std::vector<Point2> obstacles = costmap_.LethalCellsIn({-5, -5}, {5, 5});
    TebPlanInput input;
    input.robot = {0, 0, 0};
    input.goal_yaw = goal_yaw;
    input.global_plan = &plan_;
    input.obstacles = &obstacles;
    input.costmap = &costmap_;
    input.footprint = &footprint_;
    input.time = time;
    return planner.Plan(input);
  }
  TebParams params_;
  Costmap costmap_;
  Footprint footprint_ = BarnCostmapFootprint();
  std::vector<Point2> plan_;
};

TEST_F(TebRosTest, ThePaddedFootprintRejectsWhatTebsModelAccepts) {
  costmap_.MarkLethalAt(0.05, 0.27);  // beside the robot, on the padded outline
  const Point2 cell = costmap_.LethalCellsIn({-5, -5}, {5, 5}).front();
  ASSERT_GT(FootprintDistance(params_, {0, 0, 0}, cell), 0.0);  // clear of TEB's model
  TebLocalPlanner ros(params_);
  const TebPlanResult checked = Cycle(ros, 0.0);
  EXPECT_FALSE(checked.feasible);
  EXPECT_EQ(checked.linear, 0.0);
  EXPECT_EQ(checked.angular, 0.0);
  EXPECT_EQ(ros.infeasible_plans(), 1);
  // The ideal loop's cycle, which checks with TEB's own model, accepts the same situation.
  TebLocalPlanner ideal(params_);
  EXPECT_TRUE(ideal.Plan({0, 0, 0}, 0, 0, plan_, {cell}, 0.0).feasible);
}

TEST_F(TebRosTest, AnInfeasiblePlanClearsThePlannerWhichStartsAgainFromThePlan) {
  TebLocalPlanner planner(params_);
  const TebPlanResult first = Cycle(planner, 0.0);
  ASSERT_TRUE(first.feasible);
  EXPECT_GT(first.linear, 0.0);
  costmap_.MarkLethalAt(0.05, 0.27);
  EXPECT_FALSE(Cycle(planner, 0.1).feasible);
  EXPECT_EQ(planner.infeasible_plans(), 1);
  EXPECT_FALSE(Cycle(planner, 0.2).feasible);
  EXPECT_EQ(planner.infeasible_plans(), 2);     // in a row
  costmap_.ClearLethalOutside({1, 1}, {2, 2});  // the obstacle goes
  const TebPlanResult again = Cycle(planner, 0.3);
  ASSERT_TRUE(again.feasible);
  EXPECT_EQ(planner.infeasible_plans(), 0);
  // A band made afresh from the plan (its poses on the plan's line), not a warm start.
  for (const Pose2& p : again.band.poses) EXPECT_NEAR(p.y, 0.0, 0.05);
}

// A lethal cell under the padded footprint at the robot itself: every band fails the check
// at its first pose, so the cycle fails without running the optimiser, with or without
// homotopy classes (which still explore their bands).
TEST_F(TebRosTest, AStartInCollisionFailsWithoutOptimising) {
  costmap_.MarkLethalAt(0.05, 0.27);
  for (int homotopy : {0, 1}) {
    params_.enable_homotopy_class_planning = homotopy;
    TebLocalPlanner planner(params_);
    const TebPlanResult result = Cycle(planner, 0.0);
    EXPECT_FALSE(result.feasible) << homotopy;
    EXPECT_EQ(result.linear, 0.0);
    EXPECT_EQ(result.stats.lm_iterations, 0) << homotopy;
    EXPECT_GE(result.bands, 1) << homotopy;
    EXPECT_EQ(planner.infeasible_plans(), 1);
  }
  // Off the robot's own footprint the optimiser runs as usual.
  costmap_.ClearLethalOutside({1, 1}, {2, 2});
  costmap_.MarkLethalAt(1.5, 0.6);
  TebLocalPlanner planner(params_);
  const TebPlanResult result = Cycle(planner, 0.0);
  EXPECT_TRUE(result.feasible);
  EXPECT_GT(result.stats.lm_iterations, 0);
}

// Within the last points of the plan the released planner turns the local goal to the
// move_base goal's own heading (estimateLocalGoalOrientation; BARN's goal faces +x while the
// robot drives +y); the earlier port kept the plan's direction.
TEST_F(TebRosTest, NearTheGoalTheReleasedPlannerTakesTheGoalsHeading) {
  plan_ = StraightPlan(2);  // the global goal lies within the 3 m lookahead
  for (bool released : {true, false}) {
    params_.released = released;
    TebLocalPlanner planner(params_);
    const TebPlanResult result = Cycle(planner, 0.0, /*goal_yaw=*/M_PI / 2);
    ASSERT_TRUE(result.feasible) << released;
    EXPECT_NEAR(result.band.poses.back().yaw, released ? M_PI / 2 : 0.0, 1e-9) << released;
  }
}

// transformGlobalPlan as released takes a point before testing it, so the first point past
// the lookahead length is the local goal; the earlier port stopped a point short.
TEST_F(TebRosTest, TheReleasedTransformTakesThePointPastTheLookahead) {
  plan_ = StraightPlan(6);
  double last_x[2];
  for (bool released : {true, false}) {
    params_.released = released;
    TebLocalPlanner planner(params_);
    const TebPlanResult result = Cycle(planner, 0.0);
    ASSERT_TRUE(result.feasible) << released;
    last_x[released] = result.band.poses.back().x;
  }
  EXPECT_NEAR(last_x[1] - last_x[0], 0.05, 1e-9);  // one plan point further
  EXPECT_GT(last_x[1], params_.max_global_plan_lookahead_dist);
}

}  // namespace
}  // namespace barn
