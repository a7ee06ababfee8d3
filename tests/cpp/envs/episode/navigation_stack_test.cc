#include "envs/episode/navigation_stack.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "tests/cpp/envs/episode/test_worlds.h"

namespace barn {
namespace {

using test::OpenWorld;

// move_base's planner thread from `now` until its plan has ended (with move_base_timing a
// plan takes plan_duration, well under 10 ms); true when it asked for a zero velocity.
bool PlanUntilDone(NavigationStack& stack, double now) {
  const bool zero = stack.RunPlannerThread(now);
  return stack.RunPlannerThread(now + 0.01) || zero;
}

// Without the odometry frame the stack believes the ground truth, read when it is asked; with
// it, its EKF, which starts at the world's start and does not read the ground truth.
TEST(NavigationStackTest, LocalisationIsTheEkfOrTheGroundTruth) {
  const World world = OpenWorld({0, 10});
  PipelineCounters counters;
  const NavigationConfig ideal = ProfileConfig(Profile::kIdeal);
  PhysicsWorld physics(world, ideal.robot, world.start);
  NavigationStack truthful(world, ideal, 1, &counters, &physics);
  EXPECT_FALSE(truthful.has_ekf());
  for (int i = 0; i < 100; ++i) {  // the robot moves: the stack follows
    physics.SetCommand(0.5, 0.3);
    physics.Step();
  }
  EXPECT_EQ(truthful.estimated_pose().x, physics.robot_pose().x);
  EXPECT_EQ(truthful.estimated_pose().yaw, physics.robot_pose().yaw);
  EXPECT_EQ(truthful.estimated_twist().forward, physics.robot_twist().forward);
  EXPECT_GT(truthful.estimated_twist().forward, 0.1);
  EXPECT_THROW(NavigationStack(world, ideal, 1, &counters, nullptr), std::invalid_argument);
  const NavigationConfig gazebo = ProfileConfig(Profile::kGazebo);
  NavigationStack estimated(world, gazebo, 1, &counters, nullptr);
  ASSERT_TRUE(estimated.has_ekf());
  EXPECT_NEAR(estimated.estimated_pose().x, world.start.x, 1e-12);
  EXPECT_NEAR(estimated.estimated_pose().yaw, world.start.yaw, 1e-12);
}

// move_base plans globally first; once it controls, a cycle runs the local planner, and its
// plan comes back with the pose it was planned from.
TEST(NavigationStackTest, MoveBaseRunsTheLocalPlannerOnceItHasAGlobalPlan) {
  const World world = OpenWorld({0, 10});
  PipelineCounters counters;
  const NavigationConfig config = ProfileConfig(Profile::kGazebo);
  NavigationStack stack(world, config, 1, &counters, nullptr);
  EXPECT_EQ(stack.move_base_state(), MoveBaseState::kPlanning);
  EXPECT_FALSE(stack.ControlCycle(0.0).plan);  // planning: no local plan yet
  EXPECT_FALSE(PlanUntilDone(stack, 0.0));     // a plan: no zero velocity asked for
  EXPECT_EQ(counters.global_plans, 1);
  ASSERT_FALSE(stack.global_plan().empty());
  EXPECT_EQ(stack.move_base_state(), MoveBaseState::kControlling);
  const MoveBaseCycle cycle = stack.ControlCycle(0.1);
  ASSERT_TRUE(cycle.plan);
  EXPECT_TRUE(cycle.plan->feasible);
  EXPECT_GE(cycle.plan->trajectory.size(), 2);
  EXPECT_GT(cycle.plan->linear, 0.0);
  EXPECT_NEAR(cycle.planned_from.x, world.start.x, 1e-12);
  EXPECT_FALSE(cycle.publish_zero);
  EXPECT_FALSE(cycle.aborted);
}

// The gazebo profile with the footprint clearing off: scans that mark cells around the robot
// then block it (move_base's tests below need a cycle that fails).
NavigationConfig GazeboWithoutFootprintClearing() {
  NavigationConfig config = ProfileConfig(Profile::kGazebo);
  config.fidelity.footprint_clearing = 0;
  return config;
}

// Hits 0.25 m around the sensor all lie within the padded footprint (+-0.31 x +-0.265 m): the
// obstacle layer clears them at the update that marked them, and the cycle plans; without
// the clearing they stay lethal on the footprint's outline and the cycle fails.
TEST(NavigationStackTest, TheFootprintClearingFreesTheRobotsOwnCells) {
  const World world = OpenWorld({0, 10});
  const std::vector<float> hits_under_the_robot(
      static_cast<size_t>(ProfileConfig(Profile::kGazebo).laser.beams), 0.25f);
  for (const int clearing : {1, 0}) {
    PipelineCounters counters;
    NavigationConfig config = ProfileConfig(Profile::kGazebo);
    config.fidelity.footprint_clearing = clearing;
    NavigationStack stack(world, config, 1, &counters, nullptr);
    ASSERT_FALSE(PlanUntilDone(stack, 0.0));
    stack.UpdateCostmap(hits_under_the_robot);
    const MoveBaseCycle cycle = stack.ControlCycle(0.1);
    ASSERT_TRUE(cycle.plan);
    EXPECT_EQ(cycle.plan->feasible, clearing == 1) << "footprint_clearing " << clearing;
  }
}

// A cycle whose plan fails (obstacles 0.25 m around the sensor: the padded footprint touches
// lethal cells) is answered by move_base with a zero velocity, and the plan that comes back
// is that stop: no command, no trajectory. move_base goes back to planning.
TEST(NavigationStackTest, AFailedCycleComesBackAsMoveBasesStop) {
  const World world = OpenWorld({0, 10});
  PipelineCounters counters;
  const NavigationConfig config = GazeboWithoutFootprintClearing();
  NavigationStack stack(world, config, 1, &counters, nullptr);
  ASSERT_FALSE(PlanUntilDone(stack, 0.0));
  stack.UpdateCostmap(std::vector<float>(static_cast<size_t>(config.laser.beams), 0.25f));
  const MoveBaseCycle cycle = stack.ControlCycle(0.1);
  ASSERT_TRUE(cycle.plan);
  EXPECT_FALSE(cycle.plan->feasible);
  EXPECT_EQ(cycle.plan->linear, 0.0);
  EXPECT_EQ(cycle.plan->angular, 0.0);
  EXPECT_TRUE(cycle.plan->trajectory.empty());
  EXPECT_EQ(stack.move_base_state(), MoveBaseState::kPlanning);
}

// The velocity limits are the running planner's, read when asked (a tuned parameter counts
// at once); DWA backs up only at its escape speed.
TEST(NavigationStackTest, VelocityLimitsAreTheRunningPlannersNow) {
  const World world = OpenWorld({0, 10});
  PipelineCounters counters;
  NavigationConfig teb = ProfileConfig(Profile::kGazebo);
  NavigationStack teb_stack(world, teb, 1, &counters, nullptr);
  teb.teb.max_vel_x = 1.7;
  const PlannerVelocityLimits t = teb_stack.VelocityLimits();
  EXPECT_EQ(t.max_forward, 1.7);
  EXPECT_EQ(t.max_backward, teb.teb.max_vel_x_backwards);
  EXPECT_EQ(t.max_turn, teb.teb.max_vel_theta);
  EXPECT_EQ(t.acc_linear, teb.teb.acc_lim_x);
  EXPECT_EQ(t.acc_angular, teb.teb.acc_lim_theta);
  NavigationConfig dwa = ProfileConfig(Profile::kGazebo, LocalPlannerKind::kDwa);
  dwa.dwa.escape_vel = -0.1;
  dwa.dwa.max_vel_theta = 1.0;
  dwa.dwa.min_vel_theta = -1.2;  // the wider of the two directions bounds the turn
  NavigationStack dwa_stack(world, dwa, 1, &counters, nullptr);
  const PlannerVelocityLimits d = dwa_stack.VelocityLimits();
  EXPECT_EQ(d.max_forward, dwa.dwa.max_vel_x);
  EXPECT_EQ(d.max_backward, 0.1);
  EXPECT_EQ(d.max_turn, 1.2);
  EXPECT_EQ(d.acc_linear, dwa.dwa.acc_lim_x);
  EXPECT_EQ(d.acc_angular, dwa.dwa.acc_lim_theta);
}

// With the obstacles back at every update, move_base runs out of patience, clears (each reset
// runs at once inside the cycle) and, once the recoveries are used up, aborts and asks for a
// zero velocity.
TEST(NavigationStackTest, RecoveriesThenTheAbort) {
  const World world = OpenWorld({0, 10});
  PipelineCounters counters;
  NavigationConfig config = GazeboWithoutFootprintClearing();
  config.move_base.clearing_rotation_allowed = 0;  // the two resets only
  NavigationStack stack(world, config, 1, &counters, nullptr);
  const std::vector<float> blocked(static_cast<size_t>(config.laser.beams), 0.25f);
  bool aborted = false;
  double now = 0.0;
  for (int cycle = 0; cycle < 2000 && !aborted; ++cycle, now += 0.1) {
    stack.UpdateCostmap(blocked);  // the recoveries clear it: the obstacles come back
    stack.RunPlannerThread(now);   // its failures count against planner_patience
    const MoveBaseCycle result = stack.ControlCycle(now);
    EXPECT_FALSE(result.rotation_started);
    aborted = result.aborted;
    if (aborted) {
      EXPECT_TRUE(result.publish_zero);
    }
  }
  ASSERT_TRUE(aborted);
  EXPECT_EQ(counters.recoveries, 2);
  EXPECT_EQ(stack.move_base_state(), MoveBaseState::kAborted);
}

}  // namespace
}  // namespace barn
