#include "envs/planning/teb_planner.h"

#include <algorithm>
#include <cmath>

namespace barn {

TebPlanner::TebPlanner(const TebParams& params) : params_(params) { params_.Validate(); }

void TebPlanner::SetParams(const TebParams& params) {
  params.Validate();
  params_ = params;
}

TebPlanResult TebPlanner::Plan(const Pose2& robot, double linear, double angular,
                               const std::vector<Point2>& global_plan,
                               const std::vector<Point2>& obstacles) {
  TebPlanResult result;
  if (global_plan.size() < 2) {
    has_band_ = false;
    result.failure = "no global plan";
    return result;
  }
  // 1. Prune the plan behind the robot and keep the points within the lookahead distance.
  size_t closest = 0;
  double closest_distance = 1e300;
  for (size_t i = 0; i < global_plan.size(); ++i) {
    const double d = std::hypot(global_plan[i].x - robot.x, global_plan[i].y - robot.y);
    if (d < closest_distance) closest_distance = d, closest = i;
  }
  std::vector<Point2> local_plan{{robot.x, robot.y}};
  size_t last = closest;
  for (size_t i = closest; i < global_plan.size(); ++i) {
    if (std::hypot(global_plan[i].x - robot.x, global_plan[i].y - robot.y) >
        params_.max_global_plan_lookahead_dist) {
      break;
    }
    last = i;
    if (i > closest || closest_distance > 1e-9) local_plan.push_back(global_plan[i]);
  }
  if (local_plan.size() < 2)
    local_plan.push_back(global_plan[std::min(last + 1, global_plan.size() - 1)]);
  // The local goal's heading follows the plan beyond it (or the last segment at the end).
  const Point2 goal_point = local_plan.back();
  Point2 from = local_plan[local_plan.size() - 2], to = goal_point;
  if (last + 1 < global_plan.size()) from = goal_point, to = global_plan[last + 1];
  const double goal_yaw =
      (to.x == from.x && to.y == from.y) ? robot.yaw : std::atan2(to.y - from.y, to.x - from.x);
  const Pose2 goal{goal_point.x, goal_point.y, goal_yaw};

  // 2. Via points along the kept plan, at least global_plan_viapoint_sep apart.
  TebProblem problem;
  problem.start_linear_velocity = linear;
  problem.start_angular_velocity = angular;
  if (params_.global_plan_viapoint_sep > 0) {
    Point2 previous{robot.x, robot.y};
    for (size_t i = 1; i < local_plan.size(); ++i) {
      if (std::hypot(local_plan[i].x - previous.x, local_plan[i].y - previous.y) >=
          params_.global_plan_viapoint_sep) {
        problem.via_points.push_back(local_plan[i]);
        previous = local_plan[i];
      }
    }
  }
  // 3. Obstacles, without those behind the robot beyond costmap_obstacles_behind_robot_dist.
  const double hx = std::cos(robot.yaw), hy = std::sin(robot.yaw);
  for (const Point2& o : obstacles) {
    const double dx = o.x - robot.x, dy = o.y - robot.y;
    if (dx * hx + dy * hy < 0 && std::hypot(dx, dy) > params_.costmap_obstacles_behind_robot_dist)
      continue;
    problem.obstacles.push_back(o);
  }

  // 4. Warm start when the local goal moved little, else re-initialise from the plan.
  const bool goal_close =
      has_band_ &&
      std::hypot(goal.x - last_goal_.x, goal.y - last_goal_.y) <
          params_.force_reinit_new_goal_dist &&
      std::abs(WrapAngle(goal.yaw - last_goal_.yaw)) < params_.force_reinit_new_goal_angular;
  if (goal_close) {
    band_.UpdateAndPrune(robot, goal, params_.min_samples);
  } else {
    band_.InitFromPlan(robot, local_plan, goal, params_);
    damping_ = -1;  // a new band: LM starts from its default damping
  }
  last_goal_ = goal;
  has_band_ = true;

  // 5. Optimise.
  result.stats = OptimizeTeb(band_, problem, params_, &damping_);

  // 6. Feasibility: the footprint of the first poses (and between them, where they are
  // farther apart than the footprint's half-width) must not contain an obstacle.
  const int check = std::min(band_.size() - 1, params_.feasibility_check_no_poses);
  const double spacing = params_.footprint == FootprintModel::kRectangle
                             ? params_.footprint_half_width
                             : std::max(0.05, params_.footprint_radius);
  for (int i = 0; i <= check && result.failure.empty(); ++i) {
    std::vector<Pose2> poses{band_.poses[i]};
    if (i < check) {
      const Pose2& a = band_.poses[i];
      const Pose2& b = band_.poses[i + 1];
      const int pieces = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / spacing);
      for (int k = 1; k <= pieces; ++k) {
        const double s = static_cast<double>(k) / (pieces + 1);
        poses.push_back({a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
                         WrapAngle(a.yaw + s * WrapAngle(b.yaw - a.yaw))});
      }
    }
    for (const Pose2& pose : poses) {
      const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
      for (const Point2& o : problem.obstacles) {
        if (FootprintDistance(params_, pose, c, s, o) <= 0) {
          result.failure =
              "trajectory not feasible: obstacle in the footprint at pose " + std::to_string(i);
          break;
        }
      }
      if (!result.failure.empty()) break;
    }
  }
  result.band = band_;
  if (!result.failure.empty()) {
    has_band_ = false;  // the reference resets the planner after an infeasible band
    return result;
  }

  // 7. The command from the first segment, saturated to the limits.
  const Pose2& s0 = band_.poses[0];
  const Pose2& s1 = band_.poses[1];
  const double dt = band_.dts[0];
  const double dx = s1.x - s0.x, dy = s1.y - s0.y;
  const double direction = dx * std::cos(s0.yaw) + dy * std::sin(s0.yaw) >= 0 ? 1.0 : -1.0;
  result.linear = std::clamp(direction * std::hypot(dx, dy) / dt, -params_.max_vel_x_backwards,
                             params_.max_vel_x);
  result.angular =
      std::clamp(WrapAngle(s1.yaw - s0.yaw) / dt, -params_.max_vel_theta, params_.max_vel_theta);
  result.feasible = true;
  return result;
}

}  // namespace barn
