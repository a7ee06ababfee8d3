#include "envs/planning/dwa/trajectory_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap/costmap.h"
#include "tests/cpp/envs/planning/test_costmaps.h"

namespace barn {
namespace {

// BARN's costmap, 20 m on a side around the origin.
CostmapParams BarnMap() { return test::BarnCostmapOfSide(20); }

// A straight plan along +x from the robot.
std::vector<Point2> PlanAlongX(double from, double to) {
  std::vector<Point2> plan;
  for (double x = from; x <= to + 1e-9; x += 0.05) plan.push_back({x, 0});
  return plan;
}

// Hand-worked: at rest, BARN's limits (10 m/s^2, 20 rad/s^2) over one 0.05 s period.
TEST(TrajectoryPlannerTest, TheWindowAndItsSamplesAtRest) {
  const DwaParams p;  // BARN's
  const DwaSamples s = SampleVelocities(p, 0.0, 0.0, 0.05, HUGE_VAL);
  EXPECT_DOUBLE_EQ(s.min_vel_x, 0.1);       // min_vel_x (0 - 0.5 is below it)
  EXPECT_DOUBLE_EQ(s.max_vel_x, 0.5);       // min(max_vel_x, 0 + 0.5)
  EXPECT_DOUBLE_EQ(s.min_vel_theta, -1.0);  // 0 - 20 * 0.05
  EXPECT_DOUBLE_EQ(s.max_vel_theta, 1.0);
  EXPECT_DOUBLE_EQ(s.dvtheta, 2.0 / 19);
  // 6 linear values x (w = 0 and 19 angular steps), then 20 in-place rotations.
  ASSERT_EQ(s.forward.size(), 6u * 20u);
  ASSERT_EQ(s.in_place.size(), 20u);
  EXPECT_NEAR(s.forward.front().first, 0.1, 1e-12);
  EXPECT_NEAR(s.forward.back().first, 0.5, 1e-12);
  double top = -1e9;
  int zeros = 0;
  for (const auto& [v, w] : s.forward) {
    top = std::max(top, w);
    zeros += w == 0.0;
  }
  // The top of the window is never sampled: -1 + 18 * 2/19.
  EXPECT_NEAR(top, -1.0 + 18 * 2.0 / 19, 1e-12);
  EXPECT_LT(top, s.max_vel_theta - 0.1);
  EXPECT_EQ(zeros, 6);
  // In-place: the 20 steps from -1, each at least min_in_place_vel_theta in size.
  EXPECT_NEAR(s.in_place.back().first, -1.0 + 19 * 2.0 / 19, 1e-12);
  for (const auto& [sampled, rolled] : s.in_place) EXPECT_GE(std::abs(rolled), 0.314);
}

TEST(TrajectoryPlannerTest, TheWindowFollowsTheVelocityAndThePlansEnd) {
  DwaParams p;
  p.max_vel_x = 2.0;
  const DwaSamples moving = SampleVelocities(p, 1.0, 1.5, 0.05, HUGE_VAL);
  EXPECT_DOUBLE_EQ(moving.min_vel_x, 0.5);  // 1 - 0.5
  EXPECT_DOUBLE_EQ(moving.max_vel_x, 1.5);
  EXPECT_DOUBLE_EQ(moving.max_vel_theta, 1.57);  // capped by max_vel_theta
  EXPECT_DOUBLE_EQ(moving.min_vel_theta, 0.5);
  // 0.6 m from the plan's end: no faster than 0.6 m / sim_time.
  const DwaSamples near = SampleVelocities(p, 1.0, 0.0, 0.05, 0.6);
  EXPECT_DOUBLE_EQ(near.max_vel_x, 0.3);
  // The lower edge stays one period's deceleration below the velocity: the window inverts
  // and the samples run from 0.5 down to 0.3, as in ROS.
  EXPECT_DOUBLE_EQ(near.min_vel_x, 0.5);
  EXPECT_NEAR(near.forward.back().first, 0.3, 1e-12);
  // dwa off: the window spans sim_time of acceleration.
  p.dwa = 0;
  const DwaSamples rollout = SampleVelocities(p, 0.0, 0.0, 0.05, HUGE_VAL);
  EXPECT_DOUBLE_EQ(rollout.max_vel_x, 2.0);
  EXPECT_DOUBLE_EQ(rollout.max_vel_theta, 1.57);
}

struct Scene {
  Costmap costmap{BarnMap(), {0, 0}};
  TrajectoryPlanner planner{DwaParams{}, BarnCostmapFootprint()};
  CellWindow Window(Point2 at) const { return CellWindow::Around(costmap, at, 10.0); }
};

TEST(TrajectoryPlannerTest, AnOpenCorridorIsDrivenAtMaxVelX) {
  Scene t;
  for (double x = -2; x <= 5; x += 0.05) {  // walls 1 m to either side
    t.costmap.MarkLethalAt(x, 1.0);
    t.costmap.MarkLethalAt(x, -1.0);
  }
  t.planner.UpdatePlan(PlanAlongX(0, 4.5));
  const DwaTrajectory best =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {0.5, 0, 0}, 0.05);
  EXPECT_GE(best.cost, 0);
  EXPECT_DOUBLE_EQ(best.linear, 0.5);
  EXPECT_DOUBLE_EQ(best.angular, 0.0);
  // 0.5 m/s for 2 s in 0.02 m steps: 50 poses, 0.04 s apart, 0.98 m along.
  ASSERT_EQ(best.poses.size(), 50u);
  EXPECT_DOUBLE_EQ(best.dt, 0.04);
  EXPECT_NEAR(best.poses.back().x, 0.98, 1e-9);
}

TEST(TrajectoryPlannerTest, ARolloutGrazingALethalCellIsInvalid) {
  Scene t;
  t.planner.UpdatePlan(PlanAlongX(0, 4.5));
  t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  ASSERT_TRUE(t.planner.CheckTrajectory(t.costmap, {0, 0, 0}, {0.5, 0, 0}, 0.5, 0.0));
  // A lethal cell that the padded footprint's side (y = 0.265 m) passes over 0.6 m ahead.
  t.costmap.MarkLethalAt(0.6, 0.27);
  t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  EXPECT_FALSE(t.planner.CheckTrajectory(t.costmap, {0, 0, 0}, {0.5, 0, 0}, 0.5, 0.0));
  // One cell farther out the outline misses it.
  Scene clear;
  clear.costmap.MarkLethalAt(0.6, 0.33);
  clear.planner.UpdatePlan(PlanAlongX(0, 4.5));
  clear.planner.FindBestPath(clear.costmap, clear.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  EXPECT_TRUE(clear.planner.CheckTrajectory(clear.costmap, {0, 0, 0}, {0.5, 0, 0}, 0.5, 0.0));
}

// stopWithAccLimits checks its command with the sideways velocity it keeps: a drift toward a
// wall is caught, the same stop without it is not.
TEST(TrajectoryPlannerTest, ASidewaysSampleIsRolledOutWhenStopping) {
  Scene t;
  t.costmap.MarkLethalAt(0.0, 0.32);  // beside the robot, clear of the outline
  t.planner.UpdatePlan(PlanAlongX(0, 4.5));
  t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  EXPECT_TRUE(t.planner.CheckTrajectory(t.costmap, {0, 0, 0}, {}, 0.0, 0.0));
  EXPECT_FALSE(t.planner.CheckTrajectory(t.costmap, {0, 0, 0}, {}, 0.0, 0.0, 0.5));
}

// An obstacle at the front edge: every rollout is invalid from its first pose, so the
// planner backs up at escape_vel (an invalid rollout, reported as cost 1), then may only
// turn until it has moved escape_reset_dist.
TEST(TrajectoryPlannerTest, ADeadEndTriggersTheEscape) {
  Scene t;
  for (double y = -0.6; y <= 0.6; y += 0.05) t.costmap.MarkLethalAt(0.32, y);
  t.planner.UpdatePlan(PlanAlongX(0, 4.5));
  const DwaTrajectory escape =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  EXPECT_DOUBLE_EQ(escape.linear, -0.5);
  EXPECT_DOUBLE_EQ(escape.angular, 0.0);
  EXPECT_DOUBLE_EQ(escape.cost, 1.0);
  EXPECT_TRUE(escape.poses.empty());
  EXPECT_TRUE(t.planner.escaping());
  // 0.05 m back: still escaping, and no forward sample is considered (only turns or the
  // back-up again).
  const DwaTrajectory during =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {-0.05, 0, 0}, {-0.5, 0, 0}, 0.05);
  EXPECT_LE(during.linear, 0.0);
  EXPECT_TRUE(t.planner.escaping());
  // 0.2 m back the wall is clear of the turning footprint, and the escape ends.
  const DwaTrajectory after =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {-0.2, 0, 0}, {}, 0.05);
  EXPECT_GE(after.cost, 0);
  EXPECT_FALSE(t.planner.escaping());
}

// The robot's centre within the inscribed radius of an obstacle inside its footprint: its
// own cell is an obstacle on the goal grid, so every rollout has no path (-2): no escape,
// a failure.
TEST(TrajectoryPlannerTest, ACentreInAnInscribedCellHasNoTrajectory) {
  Scene t;
  t.costmap.MarkLethalAt(0.0, 0.2);  // inside the padded footprint, off its outline
  t.planner.UpdatePlan(PlanAlongX(0, 4.5));
  const DwaTrajectory best =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  EXPECT_EQ(best.cost, kDwaNoPath);
  EXPECT_FALSE(t.planner.escaping());
}

// In-place rotations chosen twice in one direction set that direction's stuck flag; 0.05 m
// of travel clears it.
TEST(TrajectoryPlannerTest, TurningInPlaceTwiceSetsAStuckFlag) {
  Scene t;
  // The plan leads straight behind the robot, and a wall just ahead leaves room to turn
  // but not to drive forward for 2 s.
  for (double y = -1.0; y <= 1.0; y += 0.05) t.costmap.MarkLethalAt(0.55, y);
  t.planner.UpdatePlan({{0, 0}, {-0.5, 0}, {-1.0, 0}, {-2.0, 0}});
  const DwaTrajectory first =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  ASSERT_GE(first.cost, 0);
  ASSERT_EQ(first.linear, 0.0);
  ASSERT_NE(first.angular, 0.0);
  EXPECT_FALSE(t.planner.stuck_left() || t.planner.stuck_right());
  const DwaTrajectory second =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {0, 0, 0}, {}, 0.05);
  ASSERT_EQ(second.linear, 0.0);
  if (second.angular * first.angular > 0) {
    EXPECT_TRUE(first.angular < 0 ? t.planner.stuck_right() : t.planner.stuck_left());
  }
  EXPECT_TRUE(t.planner.stuck_left() || t.planner.stuck_right());
  // Another in-place choice would restart the count where it is chosen; a forward one,
  // more than oscillation_reset_dist from the last turn, clears the flags.
  t.planner.UpdatePlan(PlanAlongX(-0.06, 4.5));
  const DwaTrajectory forward =
      t.planner.FindBestPath(t.costmap, t.Window({0, 0}), {-0.06, 0, 0}, {}, 0.05);
  ASSERT_GT(forward.linear, 0.0);
  EXPECT_FALSE(t.planner.stuck_left() || t.planner.stuck_right());
}

TEST(TrajectoryPlannerTest, FootprintCellsCoverTheOutlineAndTheInterior) {
  const Costmap costmap(BarnMap(), {0, 0});
  const CellWindow w = CellWindow::Around(costmap, {0, 0}, 10.0);
  const auto cells = FootprintCells(costmap, w, {0, 0, 0}, BarnCostmapFootprint());
  int cx, cy;
  ASSERT_TRUE(costmap.WorldToCell(0.0, 0.0, &cx, &cy));
  EXPECT_NE(std::find(cells.begin(), cells.end(), std::make_pair(cx, cy)), cells.end());
  ASSERT_TRUE(costmap.WorldToCell(0.31, 0.0, &cx, &cy));  // the front edge
  EXPECT_NE(std::find(cells.begin(), cells.end(), std::make_pair(cx, cy)), cells.end());
  ASSERT_TRUE(costmap.WorldToCell(0.5, 0.0, &cx, &cy));  // beyond it
  EXPECT_EQ(std::find(cells.begin(), cells.end(), std::make_pair(cx, cy)), cells.end());
}

}  // namespace
}  // namespace barn
