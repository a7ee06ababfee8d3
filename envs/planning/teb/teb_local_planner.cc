#include "envs/planning/teb/teb_local_planner.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {
namespace {

// getVelocityCommand: the velocity that moves from the band's first pose to its second in
// the first time step (backwards when the second lies behind), each component clamped to
// its limit; marks the result feasible.
void CommandFromFirstSegment(const TimedElasticBand& band, const TebParams& params,
                             TebPlanResult* result) {
  const Pose2& s0 = band.poses[0];
  const Pose2& s1 = band.poses[1];
  const double dt = band.dts[0];
  const double dx = s1.x - s0.x, dy = s1.y - s0.y;
  const double direction = dx * std::cos(s0.yaw) + dy * std::sin(s0.yaw) >= 0 ? 1.0 : -1.0;
  result->linear = std::clamp(direction * std::hypot(dx, dy) / dt, -params.max_vel_x_backwards,
                              params.max_vel_x);
  result->angular =
      std::clamp(WrapAngle(s1.yaw - s0.yaw) / dt, -params.max_vel_theta, params.max_vel_theta);
  result->feasible = true;
}

}  // namespace

TebLocalPlanner::TebLocalPlanner(const TebParams& params, uint64_t seed)
    : params_(params), homotopy_(seed) {
  params_.Validate();
}

void TebLocalPlanner::SetParams(const TebParams& params) {
  params.Validate();
  params_ = params;
}

void TebLocalPlanner::Clear() {
  has_band_ = false;
  homotopy_.Clear();
}

TebOptimizerStats TebLocalPlanner::OptimizeSingleBand(const Pose2& robot,
                                                      const std::vector<Point2>& local_plan,
                                                      const Pose2& goal,
                                                      const TebProblem& problem) {
  // Warm start when the local goal moved little, else re-initialise from the plan.
  const bool goal_close =
      has_band_ &&
      std::hypot(goal.x - last_goal_.x, goal.y - last_goal_.y) <
          params_.force_reinit_new_goal_dist &&
      std::abs(WrapAngle(goal.yaw - last_goal_.yaw)) < params_.force_reinit_new_goal_angular;
  if (goal_close) {
    band_.UpdateAndPrune(robot, goal, params_);
  } else {
    band_.InitFromPlan(robot, local_plan, goal, params_);
  }
  last_goal_ = goal;
  has_band_ = true;
  return OptimizeTeb(band_, problem, params_);
}

bool TebLocalPlanner::FeasibleForTebModel(const TimedElasticBand& band,
                                          const std::vector<Point2>& obstacles,
                                          std::string* failure) const {
  // The footprint of the first poses (and between them, where they are farther apart
  // than the footprint's half-width) must not contain an obstacle.
  const int check = std::min(band.size() - 1, params_.feasibility_check_no_poses);
  const double spacing = params_.footprint == FootprintModel::kRectangle
                             ? params_.footprint_half_width
                             : std::max(0.05, params_.footprint_radius);
  for (int i = 0; i <= check; ++i) {
    std::vector<Pose2> poses{band.poses[i]};
    if (i < check) {
      const Pose2& a = band.poses[i];
      const Pose2& b = band.poses[i + 1];
      const int pieces = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / spacing);
      for (int k = 1; k <= pieces; ++k) {
        const double s = static_cast<double>(k) / (pieces + 1);
        poses.push_back({a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
                         WrapAngle(a.yaw + s * WrapAngle(b.yaw - a.yaw))});
      }
    }
    for (const Pose2& pose : poses) {
      const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
      for (const Point2& o : obstacles) {
        if (FootprintDistance(params_, pose, c, s, o) <= 0) {
          *failure =
              "trajectory not feasible: obstacle in the footprint at pose " + std::to_string(i);
          return false;
        }
      }
    }
  }
  return true;
}

TebPlanResult TebLocalPlanner::Plan(const Pose2& robot, double linear, double angular,
                                    const std::vector<Point2>& global_plan,
                                    const std::vector<Point2>& obstacles, double time) {
  TebPlanResult result;
  if (global_plan.size() < 2) {
    Clear();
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

  // 4-5. Warm start (or re-initialise) and optimise: one band, or one per homotopy class.
  const TimedElasticBand* chosen = &band_;
  if (params_.enable_homotopy_class_planning) {
    homotopy_.Plan(robot, local_plan, goal, problem, params_, time, &result.stats);
    result.bands = homotopy_.size();
    // 6. The selected band must pass the footprint check, else the next one is tried.
    chosen = nullptr;
    while (const BandCandidate* best = homotopy_.best()) {
      std::string failure;
      if (FeasibleForTebModel(best->band, problem.obstacles, &failure)) {
        chosen = &best->band;
        break;
      }
      result.failure = failure;
      const bool was_followed = homotopy_.best_is_last_best();
      homotopy_.RemoveBestAndReselect(params_, time);
      if (was_followed) break;
    }
    if (!chosen) {
      if (result.failure.empty()) result.failure = "no band";
      homotopy_.Clear();
      return result;
    }
    result.failure.clear();
    result.band = *chosen;
  } else {
    result.stats = OptimizeSingleBand(robot, local_plan, goal, problem);
    result.bands = 1;
    // 6. Feasibility of the first poses with TEB's footprint model.
    FeasibleForTebModel(band_, problem.obstacles, &result.failure);
    result.band = band_;
    if (!result.failure.empty()) {
      has_band_ = false;  // the reference resets the planner after an infeasible band
      return result;
    }
  }
  const TimedElasticBand& planned = *chosen;

  // 7. The command from the first segment, each component saturated to its limit.
  CommandFromFirstSegment(planned, params_, &result);
  return result;
}

namespace {

// The mean of angles (by their unit vectors), as TEB's average_angles.
double AverageAngle(const std::vector<double>& angles) {
  double x = 0, y = 0;
  for (double a : angles) x += std::cos(a), y += std::sin(a);
  return std::atan2(y, x);
}

}  // namespace

bool TebLocalPlanner::FeasibleOnCostmap(const TimedElasticBand& band,
                                        const TebPlanInput& input) const {
  // Poses 0..feasibility_check_no_poses (inclusive), with poses interpolated where two
  // are farther apart than the inscribed radius or turn more than the angular resolution;
  // infeasible only when a lethal cell lies on the footprint's outline.
  const int n = band.size();
  int look_ahead = params_.feasibility_check_no_poses;
  if (look_ahead < 0 || look_ahead >= n) look_ahead = n - 1;
  const double inscribed = input.footprint->InscribedRadius();
  const double angular = params_.min_resolution_collision_check_angular;
  auto lethal = [&](const Pose2& pose) {
    return FootprintCost(*input.costmap, pose, *input.footprint) == kFootprintLethal;
  };
  for (int i = 0; i <= look_ahead; ++i) {
    if (lethal(band.poses[i])) return false;
    if (i == look_ahead) break;
    const Pose2& a = band.poses[i];
    const Pose2& b = band.poses[i + 1];
    const double turn = WrapAngle(WrapAngle(b.yaw) - WrapAngle(a.yaw));
    const double distance = std::hypot(b.x - a.x, b.y - a.y);
    if (std::abs(turn) > angular || distance > inscribed) {
      const int extra = static_cast<int>(std::max(std::ceil(std::abs(turn) / angular),
                                                  std::ceil(distance / inscribed))) -
                        1;
      for (int k = 1; k <= extra; ++k) {
        const double f = static_cast<double>(k) / (extra + 1);
        if (lethal({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), WrapAngle(a.yaw + f * turn)}))
          return false;
      }
    }
  }
  return true;
}

void TebLocalPlanner::UpdateOscillationRecovery(const TebPlanInput& input) {
  if (!params_.oscillation_recovery) return;
  // The failure detector sees the previous cycle's command (zero after a failure).
  const size_t capacity = static_cast<size_t>(std::max(
      1L, std::lround(params_.oscillation_filter_duration * params_.oscillation_filter_rate)));
  if (!failure_detector_) failure_detector_.emplace(capacity);
  failure_detector_->Update(last_cmd_linear_, last_cmd_angular_, params_.max_vel_x,
                            params_.max_vel_x_backwards, params_.max_vel_theta);
  const bool oscillating =
      failure_detector_->IsOscillating(params_.oscillation_v_eps, params_.oscillation_omega_eps);
  const bool recently =
      input.time - time_last_oscillation_ < params_.oscillation_recovery_min_duration;
  if (oscillating) {
    // Keep turning the way the robot turns now, for at least the minimum duration.
    if (!recently) preferred_rotation_ = input.angular > 0 ? 1 : -1;
    time_last_oscillation_ = input.time;
    homotopy_.SetPreferredRotation(preferred_rotation_);
  } else if (!recently && preferred_rotation_ != 0) {
    preferred_rotation_ = 0;
    homotopy_.SetPreferredRotation(0);
  }
}

TebPlanResult TebLocalPlanner::Fail(TebPlanResult result, const std::string& why, double time) {
  result.feasible = false;
  result.failure = why;
  result.linear = result.angular = 0;
  Clear();
  ++no_infeasible_plans_;
  time_last_infeasible_plan_ = time;
  last_cmd_linear_ = last_cmd_angular_ = 0;
  return result;
}

TebPlanResult TebLocalPlanner::Plan(const TebPlanInput& input) {
  TebPlanResult result;
  const std::vector<Point2>& global_plan = *input.global_plan;
  const Pose2& robot = input.robot;
  if (global_plan.empty()) return Fail(result, "no global plan", input.time);
  // 1. pruneGlobalPlan: drop what lies more than global_plan_prune_distance behind; then
  // transformGlobalPlan: from the pose closest to the robot (the first local minimum once
  // within sqrt(0.05) m), the poses within 0.85 of half the local costmap and within
  // max_global_plan_lookahead_dist of path length.
  size_t begin = 0;
  for (size_t i = 0; i < global_plan.size(); ++i) {
    if (std::hypot(global_plan[i].x - robot.x, global_plan[i].y - robot.y) <
        params_.global_plan_prune_distance) {
      begin = i;
      break;
    }
  }
  const double reach = 0.85 * input.local_costmap_size / 2;
  auto squared_distance = [&](size_t i) {
    const double dx = global_plan[i].x - robot.x, dy = global_plan[i].y - robot.y;
    return dx * dx + dy * dy;
  };
  size_t closest = begin;
  double best = 1e300;
  std::vector<Point2> transformed;
  size_t goal_idx = closest;
  if (params_.released) {
    // 0.8.4's transformGlobalPlan: the nearest point among those up to the first outside
    // the circle; then each point is taken and tested after, so the first one beyond the
    // circle or the lookahead length is the last taken (its segment from the point before
    // counts, the first included, unless the plan begins there).
    for (size_t i = begin; i < global_plan.size(); ++i) {
      const double d2 = squared_distance(i);
      if (d2 > reach * reach) break;
      if (d2 < best) best = d2, closest = i;
    }
    double length = 0;
    size_t i = closest;
    for (double d2 = best; i < global_plan.size() && d2 <= reach * reach &&
                           length <= params_.max_global_plan_lookahead_dist;
         ++i) {
      transformed.push_back(global_plan[i]);
      d2 = squared_distance(i);
      if (i > begin) {
        length += std::hypot(global_plan[i].x - global_plan[i - 1].x,
                             global_plan[i].y - global_plan[i - 1].y);
      }
    }
    if (!transformed.empty()) goal_idx = i - 1;
  } else {
    for (size_t i = begin; i < global_plan.size(); ++i) {
      const double d2 = squared_distance(i);
      if (d2 < best) {
        best = d2, closest = i;
      } else if (best < 0.05) {
        break;
      }
    }
    goal_idx = closest;
    double length = 0;
    for (size_t i = closest; i < global_plan.size(); ++i) {
      if (i > closest) {
        length += std::hypot(global_plan[i].x - global_plan[i - 1].x,
                             global_plan[i].y - global_plan[i - 1].y);
      }
      if (std::hypot(global_plan[i].x - robot.x, global_plan[i].y - robot.y) > reach ||
          length > params_.max_global_plan_lookahead_dist) {
        break;
      }
      transformed.push_back(global_plan[i]);
      goal_idx = i;
    }
  }
  if (transformed.empty()) {  // the global goal is injected
    transformed.push_back(global_plan.back());
    goal_idx = global_plan.size() - 1;
  }
  // 2. Via points along the transformed plan, at least global_plan_viapoint_sep apart.
  TebProblem problem;
  problem.odom_origin = input.odom_origin;
  problem.start_linear_velocity = input.linear;
  problem.start_angular_velocity = input.angular;
  if (params_.global_plan_viapoint_sep > 0) {
    size_t previous = 0;
    for (size_t i = 1; i < transformed.size(); ++i) {
      if (std::hypot(transformed[i].x - transformed[previous].x,
                     transformed[i].y - transformed[previous].y) <
          params_.global_plan_viapoint_sep) {
        continue;
      }
      problem.via_points.push_back(transformed[i]);
      previous = i;
    }
  }
  // 3. configureBackupModes. The shrink-horizon rule asks for goal_idx below the
  // transformed plan's last index; goal_idx counts from the start of the (pruned) global
  // plan and the transformed plan begins at its closest pose, so the rule never holds, in
  // the ROS 1 planner as here (the code of teb_local_planner noetic/melodic-devel).
  const size_t transformed_last = transformed.size() - 1;
  if (params_.shrink_horizon_backup && goal_idx < transformed_last &&
      (no_infeasible_plans_ > 0 ||
       input.time - time_last_infeasible_plan_ < params_.shrink_horizon_min_duration)) {
    size_t reduction = goal_idx / 2;
    if (no_infeasible_plans_ > 9) reduction /= 2;  // (less reduction: the code as it is)
    if (transformed.size() > reduction + 1 && goal_idx >= reduction)
      transformed.erase(transformed.end() - static_cast<long>(reduction), transformed.end());
  }
  UpdateOscillationRecovery(input);
  problem.preferred_rotation = preferred_rotation_;

  // 4. The local goal: the last transformed pose, its heading the mean of the next (up to
  // three) global plan segments' headings; the plan starts at the robot.
  const Point2 goal_point = transformed.back();
  double goal_yaw = robot.yaw;
  const size_t goal_in_plan = goal_idx;
  // estimateLocalGoalOrientation (released): within the last moving-average length + 1
  // points of the (pruned) plan the goal's own heading, the move_base goal's.
  constexpr size_t kMovingAverageLength = 3;
  if (params_.released && goal_in_plan + kMovingAverageLength + 2 > global_plan.size()) {
    goal_yaw = input.goal_yaw;
  } else if (goal_in_plan + 1 < global_plan.size()) {
    std::vector<double> headings;
    const size_t count = std::min<size_t>(3, global_plan.size() - goal_in_plan - 1);
    for (size_t k = 0; k < count; ++k) {
      const Point2 a = global_plan[goal_in_plan + k], b = global_plan[goal_in_plan + k + 1];
      headings.push_back(std::atan2(b.y - a.y, b.x - a.x));
    }
    goal_yaw = AverageAngle(headings);
  } else if (transformed.size() >= 2) {
    const Point2 a = transformed[transformed.size() - 2];
    goal_yaw = std::atan2(goal_point.y - a.y, goal_point.x - a.x);
  }
  const Pose2 goal{goal_point.x, goal_point.y, goal_yaw};
  std::vector<Point2> local_plan = transformed;
  local_plan.front() = {robot.x, robot.y};
  if (local_plan.size() == 1) local_plan.push_back(goal_point);

  // 5. Obstacles: every lethal cell but those behind the robot farther than
  // costmap_obstacles_behind_robot_dist.
  const double hx = std::cos(robot.yaw), hy = std::sin(robot.yaw);
  for (const Point2& o : *input.obstacles) {
    const double dx = o.x - robot.x, dy = o.y - robot.y;
    if (dx * hx + dy * hy < 0 && std::hypot(dx, dy) > params_.costmap_obstacles_behind_robot_dist)
      continue;
    problem.obstacles.push_back(o);
  }

  // 6. Plan and check: one band, or the homotopy classes with their fall-back. Every band
  // starts at the robot's pose, and the check begins there: when the padded footprint at
  // the robot already covers a lethal cell, every band is infeasible whatever the optimiser
  // makes of it, and the cycle fails as TEB's would without optimising (the homotopy
  // exploration still runs: its roadmap draws and band count are the cycle's).
  const bool start_lethal =
      FootprintCost(*input.costmap, robot, *input.footprint) == kFootprintLethal;
  const TimedElasticBand* chosen = nullptr;
  if (params_.enable_homotopy_class_planning) {
    homotopy_.Plan(robot, local_plan, goal, problem, params_, input.time, &result.stats,
                   /*optimize=*/!start_lethal);
    result.bands = homotopy_.size();
    while (const BandCandidate* candidate = start_lethal ? nullptr : homotopy_.best()) {
      if (FeasibleOnCostmap(candidate->band, input)) {
        chosen = &candidate->band;
        break;
      }
      const bool was_followed = homotopy_.best_is_last_best();
      homotopy_.RemoveBestAndReselect(params_, input.time);
      if (was_followed) break;
    }
  } else if (!start_lethal) {
    result.stats = OptimizeSingleBand(robot, local_plan, goal, problem);
    result.bands = 1;
    if (FeasibleOnCostmap(band_, input)) chosen = &band_;
  } else {
    result.bands = 1;
  }
  if (!chosen)
    return Fail(result, "trajectory not feasible (footprint on the costmap)", input.time);
  if (chosen->size() < 2 || !(chosen->dts[0] > 0)) return Fail(result, "no velocity", input.time);
  result.band = *chosen;

  // 7. The command from the first segment, each component saturated to its limit.
  CommandFromFirstSegment(*chosen, params_, &result);
  no_infeasible_plans_ = 0;
  last_cmd_linear_ = result.linear;
  last_cmd_angular_ = result.angular;
  return result;
}

}  // namespace barn
