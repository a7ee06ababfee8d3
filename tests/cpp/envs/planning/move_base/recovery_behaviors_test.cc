#include "envs/planning/move_base/recovery_behaviors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {
namespace {

Costmap SmallMap() {
  CostmapParams params;
  params.width = params.height = 8;
  return Costmap(params, {0, 0});
}

TEST(RecoveryBehaviorsTest, BarnsClearingRecoveriesClearNothingByName) {
  Costmap costmap = SmallMap();
  costmap.MarkLethalAt(3.0, 0.0);  // outside a 3 m square around the robot at the origin
  costmap.MarkLethalAt(0.5, 0.0);  // inside it
  EXPECT_FALSE(ClearCostmapRecovery(costmap, {0, 0, 0}, 3.0, /*layer_matches=*/false));
  EXPECT_EQ(costmap.lethal_count(), 2);
  // Had the layer names matched, the cells outside the square would go.
  EXPECT_TRUE(ClearCostmapRecovery(costmap, {0, 0, 0}, 3.0, /*layer_matches=*/true));
  EXPECT_EQ(costmap.lethal_count(), 1);
}

// Turning with an ideal robot: a whole turn, counter-clockwise, back to the start heading.
TEST(RecoveryBehaviorsTest, RotateRecoveryTurnsOnceAroundAndStops) {
  Costmap costmap = SmallMap();
  const MoveBaseParams params;
  RotateRecovery rotate(params, BarnCostmapFootprint(), 0.3);
  Pose2 pose{0, 0, 0.3};
  double turned = 0, angular = 0, fastest = 0;
  int ticks = 0;
  while (rotate.Tick(pose, costmap, &angular) && ticks < 1000) {
    EXPECT_GT(angular, 0);  // always to the left
    EXPECT_LE(angular, params.rotate_max_vel_theta + 1e-12);
    EXPECT_GE(angular, params.rotate_min_in_place_vel_theta - 1e-12);
    fastest = std::max(fastest, angular);
    const double step = angular / params.rotate_frequency;
    turned += step;
    pose.yaw = WrapAngle(pose.yaw + step);
    ++ticks;
  }
  EXPECT_FALSE(rotate.gave_up());
  EXPECT_NEAR(turned, 2 * M_PI, params.rotate_yaw_goal_tolerance + 0.1);
  EXPECT_EQ(fastest, params.rotate_max_vel_theta);
}

// runBehavior's loop tests the heading read in the loop before: the loop that finds the
// robot back within the tolerance still turns it once more, and the behaviour ends a loop
// later; the earlier model ended at that loop without the command.
TEST(RecoveryBehaviorsTest, RotateRecoveryEndsALoopAfterItIsBack) {
  Costmap costmap = SmallMap();
  const MoveBaseParams params;
  int ticks[2];
  for (bool previous : {true, false}) {
    RotateRecovery rotate(params, BarnCostmapFootprint(), 0.3, previous);
    Pose2 pose{0, 0, 0.3};
    double angular = 0;
    int n = 0;
    while (rotate.Tick(pose, costmap, &angular) && n < 1000) {
      pose.yaw = WrapAngle(pose.yaw + angular / params.rotate_frequency);
      ++n;
    }
    ticks[previous] = n;
  }
  EXPECT_EQ(ticks[1], ticks[0] + 1);
}

TEST(RecoveryBehaviorsTest, RotateRecoveryGivesUpWhenTheFootprintWouldCollide) {
  Costmap costmap = SmallMap();
  // A lethal cell 0.35 m to the left: clear of the padded footprint (+-0.31 x +-0.265) facing
  // +x, on its outline once the robot has turned.
  costmap.MarkLethalAt(0.0, 0.35);
  double angular = 0;
  ASSERT_GT(FootprintCost(costmap, {0, 0, 0}, BarnCostmapFootprint()), -1);
  RotateRecovery rotate(MoveBaseParams{}, BarnCostmapFootprint(), 0.0);
  EXPECT_FALSE(rotate.Tick({0, 0, 0}, costmap, &angular));
  EXPECT_TRUE(rotate.gave_up());
}

}  // namespace
}  // namespace barn
