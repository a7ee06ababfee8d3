// base_local_planner's TrajectoryPlannerROS: what move_base calls at controller_frequency
// around the TrajectoryPlanner. Each cycle (ComputeVelocityCommands):
//   - the global plan from the first point within half the local costmap of the robot to
//     the first point beyond it (transformGlobalPlan), then, with prune_plan, the points
//     1 m or more from the robot dropped from its front (and from the stored plan);
//   - within xy_goal_tolerance of the plan's end: stop with the acceleration limits, then
//     rotate to the goal's heading (capped at TrajectoryPlannerROS's max_rotational_vel,
//     which BARN leaves at 1 rad/s), each checked as a trajectory; done within
//     yaw_goal_tolerance;
//   - otherwise the TrajectoryPlanner's best trajectory; a negative cost is a failure
//     (zero command), which move_base answers with replanning and its recoveries.
// Facts: docs/reference/move_base.md, base_local_planner src/trajectory_planner_ros.cpp and
// src/goal_functions.cpp.
#pragma once

#include <string>
#include <vector>

#include "envs/planning/dwa/trajectory_planner.h"

namespace barn {

struct DwaPlanInput {
  Pose2 robot;      // the robot in the planning frame
  BodyTwist twist;  // the odometry's twist
  const Costmap* costmap = nullptr;
  double local_costmap_size = 10;  // m, the rolling window's side
  // The rolling local costmap where it is (RollingWindow); null: centred on the robot now.
  const CellWindow* window = nullptr;
  double sim_period = 0.05;  // s, 1 / move_base's controller_frequency
  double goal_yaw = 0;       // rad, the goal's heading (BARN sends the identity)
};

struct DwaPlanResult {
  bool valid = false;        // false: move_base sees a failure (and publishes zero)
  std::string failure;       // why not, when not valid
  double linear = 0;         // m/s, the command
  double angular = 0;        // rad/s
  DwaTrajectory trajectory;  // the chosen rollout (empty while stopping or turning to goal)
  bool goal_reached = false;
};

class DwaLocalPlanner {
 public:
  DwaLocalPlanner(const DwaParams& params, const Footprint& footprint);
  void SetParams(const DwaParams& params);
  const DwaParams& params() const { return planner_.params(); }
  // move_base's setPlan: the newest global plan; clears the goal latch.
  void SetPlan(const std::vector<Point2>& plan);
  DwaPlanResult ComputeVelocityCommands(const DwaPlanInput& input);

  const TrajectoryPlanner& planner() const { return planner_; }
  const std::vector<Point2>& global_plan() const { return global_plan_; }

 private:
  // The stop and the turn to the goal's heading near the goal.
  DwaPlanResult NearGoal(const DwaPlanInput& input, const CellWindow& window);

  TrajectoryPlanner planner_;
  std::vector<Point2> global_plan_;
  bool xy_tolerance_latch_ = false, rotating_to_goal_ = false;
};

// The plan in the local window: from the first point within `radius` of the robot up to and
// including the first one beyond it (transformGlobalPlan); `first` receives the index of
// the first point taken.
std::vector<Point2> PlanWithinRadius(const std::vector<Point2>& plan, Point2 robot, double radius,
                                     size_t* first);

}  // namespace barn
