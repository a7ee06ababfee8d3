#include "envs/planning/dwa/dwa_local_planner.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {
namespace {

// TrajectoryPlannerROS's own rotation limit for the turn to the goal: its max_rotational_vel
// parameter (default 1.0 rad/s, not set by BARN), apart from the planner's max_vel_theta.
constexpr double kRotateToGoalMaxVel = 1.0;  // rad/s
// base_local_planner::stopped's thresholds (rot_stopped_velocity, trans_stopped_velocity).
constexpr double kStoppedAngular = 1e-2, kStoppedLinear = 1e-2;  // rad/s, m/s

double Sign(double x) { return x < 0 ? -1.0 : 1.0; }

}  // namespace

std::vector<Point2> PlanWithinRadius(const std::vector<Point2>& plan, Point2 robot, double radius,
                                     size_t* first) {
  const double threshold = radius * radius;
  auto squared = [&](size_t i) {
    const double dx = robot.x - plan[i].x, dy = robot.y - plan[i].y;
    return dx * dx + dy * dy;
  };
  size_t i = 0;
  double distance = 0;
  while (i < plan.size()) {
    distance = squared(i);
    if (distance <= threshold) break;
    ++i;
  }
  *first = i;
  std::vector<Point2> out;
  // Points are taken while the previous one lay inside: the first point beyond is kept.
  while (i < plan.size() && distance <= threshold) {
    out.push_back(plan[i]);
    distance = squared(i);
    ++i;
  }
  return out;
}

DwaLocalPlanner::DwaLocalPlanner(const DwaParams& params, const Footprint& footprint)
    : planner_(params, footprint) {}

void DwaLocalPlanner::SetParams(const DwaParams& params) {
  params.Validate();
  planner_.SetParams(params);
}

void DwaLocalPlanner::SetPlan(const std::vector<Point2>& plan) {
  global_plan_ = plan;
  xy_tolerance_latch_ = false;
}

DwaPlanResult DwaLocalPlanner::ComputeVelocityCommands(const DwaPlanInput& input) {
  DwaPlanResult result;
  const Costmap& costmap = *input.costmap;
  const Point2 robot{input.robot.x, input.robot.y};
  if (global_plan_.empty()) {
    result.failure = "no global plan";
    return result;
  }
  size_t first = 0;
  std::vector<Point2> plan =
      PlanWithinRadius(global_plan_, robot, input.local_costmap_size / 2, &first);
  if (params().prune_plan) {
    // prunePlan: drops points from the front until one lies within 1 m, from both copies.
    size_t drop = 0;
    while (drop < plan.size() && std::hypot(robot.x - plan[drop].x, robot.y - plan[drop].y) >= 1.0)
      ++drop;
    plan.erase(plan.begin(), plan.begin() + static_cast<long>(drop));
    global_plan_.erase(
        global_plan_.begin(),
        global_plan_.begin() + static_cast<long>(std::min(drop, global_plan_.size())));
  }
  if (plan.empty()) {
    result.failure = "global plan outside the local costmap";
    return result;
  }
  const CellWindow window =
      input.window ? *input.window : CellWindow::Around(costmap, robot, input.local_costmap_size);
  planner_.UpdatePlan(plan);
  const Point2 goal = plan.back();
  if (xy_tolerance_latch_ ||
      std::hypot(goal.x - robot.x, goal.y - robot.y) <= params().xy_goal_tolerance) {
    return NearGoal(input, window);
  }
  result.trajectory =
      planner_.FindBestPath(costmap, window, input.robot, input.twist, input.sim_period);
  if (result.trajectory.cost < 0) {
    result.failure = result.trajectory.cost == kDwaNoPath ? "no trajectory reaches the plan"
                                                          : "every trajectory collides";
    return result;
  }
  result.valid = true;
  result.linear = result.trajectory.linear;
  result.angular = result.trajectory.angular;
  return result;
}

DwaPlanResult DwaLocalPlanner::NearGoal(const DwaPlanInput& input, const CellWindow& window) {
  const DwaParams& p = params();
  const Costmap& costmap = *input.costmap;
  DwaPlanResult result;
  if (p.latch_xy_goal_tolerance) xy_tolerance_latch_ = true;
  const double angle = WrapAngle(input.goal_yaw - input.robot.yaw);
  if (std::abs(angle) <= p.yaw_goal_tolerance) {
    rotating_to_goal_ = false;
    xy_tolerance_latch_ = false;
    result.valid = result.goal_reached = true;
    return result;
  }
  // The distance grids are brought up to date for the checks below.
  planner_.FindBestPath(costmap, window, input.robot, input.twist, input.sim_period);
  const BodyTwist& v = input.twist;
  const bool stopped = std::abs(v.yaw_rate) <= kStoppedAngular &&
                       std::abs(v.forward) <= kStoppedLinear &&
                       std::abs(v.lateral) <= kStoppedLinear;
  double linear = 0, angular = 0, lateral = 0;
  if (!rotating_to_goal_ && !stopped) {
    // Slow down as fast as the limits allow (the sideways drift too: stopWithAccLimits
    // checks the trajectory with it).
    linear = Sign(v.forward) * std::max(0.0, std::abs(v.forward) - p.acc_lim_x * input.sim_period);
    lateral = Sign(v.lateral) * std::max(0.0, std::abs(v.lateral) - p.acc_lim_y * input.sim_period);
    angular =
        Sign(v.yaw_rate) * std::max(0.0, std::abs(v.yaw_rate) - p.acc_lim_theta * input.sim_period);
  } else {
    rotating_to_goal_ = true;
    const double max_vel = kRotateToGoalMaxVel, min_in_place = p.min_in_place_vel_theta;
    double w = angle > 0 ? std::min(max_vel, std::max(min_in_place, angle))
                         : std::max(-max_vel, std::min(-min_in_place, angle));
    const double max_acc_vel = std::abs(v.yaw_rate) + p.acc_lim_theta * input.sim_period;
    const double min_acc_vel = std::abs(v.yaw_rate) - p.acc_lim_theta * input.sim_period;
    w = Sign(w) * std::min(std::max(std::abs(w), min_acc_vel), max_acc_vel);
    // Slow enough to stop at the goal heading.
    w = Sign(w) * std::min(std::sqrt(2 * p.acc_lim_theta * std::abs(angle)), std::abs(w));
    // min_in_place_vel_theta outranks the acceleration limits.
    w = w > 0 ? std::min(max_vel, std::max(min_in_place, w))
              : std::max(-max_vel, std::min(-min_in_place, w));
    angular = w;
  }
  if (!planner_.CheckTrajectory(costmap, input.robot, input.twist, linear, angular, lateral)) {
    result.failure = rotating_to_goal_ ? "the turn to the goal heading collides"
                                       : "stopping at the goal collides";
    return result;
  }
  result.valid = true;
  result.linear = linear;
  result.angular = angular;
  return result;
}

}  // namespace barn
