#include "envs/planning/dwa/dwa_local_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/planning/costmap/costmap.h"
#include "tests/cpp/envs/planning/test_costmaps.h"

namespace barn {
namespace {

// BARN's costmap, 20 m on a side around the origin.
CostmapParams BarnMap() { return test::BarnCostmapOfSide(20); }

std::vector<Point2> Line(Point2 from, Point2 to, double step) {
  std::vector<Point2> plan;
  const double length = std::hypot(to.x - from.x, to.y - from.y);
  const int n = static_cast<int>(std::ceil(length / step));
  for (int i = 0; i <= n; ++i)
    plan.push_back({from.x + (to.x - from.x) * i / n, from.y + (to.y - from.y) * i / n});
  return plan;
}

TEST(DwaLocalPlannerTest, ThePlanIsCutToTheLocalCostmap) {
  const std::vector<Point2> plan = Line({-3, 0}, {9, 0}, 0.5);
  size_t first = 0;
  const std::vector<Point2> local = PlanWithinRadius(plan, {0, 0}, 5.0, &first);
  EXPECT_EQ(first, 0u);  // -3 is within 5 m
  EXPECT_DOUBLE_EQ(local.front().x, -3.0);
  EXPECT_DOUBLE_EQ(local.back().x, 5.5);  // the first point beyond 5 m is kept
  PlanWithinRadius(plan, {6, 0}, 2.0, &first);
  EXPECT_EQ(first, 14u);  // x = 4
}

TEST(DwaLocalPlannerTest, PassedPointsArePrunedAndAFreePlanIsFollowed) {
  Costmap costmap(BarnMap(), {0, 0});
  DwaLocalPlanner dwa(DwaParams{}, BarnCostmapFootprint());
  dwa.SetPlan(Line({-2, 0}, {6, 0}, 0.05));
  DwaPlanInput input;
  input.costmap = &costmap;
  const DwaPlanResult result = dwa.ComputeVelocityCommands(input);
  ASSERT_TRUE(result.valid) << result.failure;
  EXPECT_GT(result.linear, 0.09);
  // Points 1 m or more behind the robot are gone from the stored plan.
  EXPECT_GT(dwa.global_plan().front().x, -1.0);
  EXPECT_LT(dwa.global_plan().front().x, -0.9);
}

TEST(DwaLocalPlannerTest, WithoutAPlanOrWithAllBlockedItFails) {
  Costmap costmap(BarnMap(), {0, 0});
  DwaLocalPlanner dwa(DwaParams{}, BarnCostmapFootprint());
  DwaPlanInput input;
  input.costmap = &costmap;
  EXPECT_FALSE(dwa.ComputeVelocityCommands(input).valid);
  costmap.MarkLethalAt(0.0, 0.2);  // the robot's own cell becomes inscribed
  dwa.SetPlan(Line({0, 0}, {6, 0}, 0.05));
  const DwaPlanResult blocked = dwa.ComputeVelocityCommands(input);
  EXPECT_FALSE(blocked.valid);
  EXPECT_EQ(blocked.linear, 0.0);
  EXPECT_EQ(blocked.angular, 0.0);
  EXPECT_EQ(blocked.failure, "no trajectory reaches the plan");
}

// Within xy_goal_tolerance: stop first, then turn to the goal's heading, then done.
TEST(DwaLocalPlannerTest, AtTheGoalItStopsThenTurnsToItsHeading) {
  Costmap costmap(BarnMap(), {0, 0});
  DwaLocalPlanner dwa(DwaParams{}, BarnCostmapFootprint());
  dwa.SetPlan(Line({0, 0}, {0.2, 0}, 0.05));
  DwaPlanInput input;
  input.costmap = &costmap;
  input.goal_yaw = M_PI / 2;
  input.twist = {0.3, 0, 0};
  const DwaPlanResult stopping = dwa.ComputeVelocityCommands(input);
  ASSERT_TRUE(stopping.valid);
  EXPECT_NEAR(stopping.linear, 0.0, 1e-12);  // 0.3 - 10 m/s^2 * 0.05 s, floored at 0
  input.twist = {};
  const DwaPlanResult turning = dwa.ComputeVelocityCommands(input);
  ASSERT_TRUE(turning.valid);
  EXPECT_EQ(turning.linear, 0.0);
  EXPECT_DOUBLE_EQ(turning.angular, 1.0);  // TrajectoryPlannerROS's own max_rotational_vel
  input.robot.yaw = M_PI / 2 - 0.1;
  const DwaPlanResult done = dwa.ComputeVelocityCommands(input);
  EXPECT_TRUE(done.valid && done.goal_reached);
}

}  // namespace
}  // namespace barn
