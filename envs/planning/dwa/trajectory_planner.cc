#include "envs/planning/dwa/trajectory_planner.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {
namespace {

// computeNewVelocity: toward the sample at most `acceleration` * dt.
double Accelerate(double sample, double current, double acceleration, double dt) {
  if (sample - current >= 0) return std::min(sample, current + acceleration * dt);
  return std::max(sample, current - acceleration * dt);
}

}  // namespace

TrajectoryPlanner::TrajectoryPlanner(const DwaParams& params, const Footprint& footprint)
    : params_(params), footprint_(footprint) {
  params_.Validate();
}

void TrajectoryPlanner::UpdatePlan(const std::vector<Point2>& plan) { plan_ = plan; }

double TrajectoryPlanner::PathBias(const Costmap& costmap) const {
  return params_.path_distance_bias * (params_.meter_scoring ? costmap.params().resolution : 1.0);
}

double TrajectoryPlanner::GoalBias(const Costmap& costmap) const {
  return params_.goal_distance_bias * (params_.meter_scoring ? costmap.params().resolution : 1.0);
}

void TrajectoryPlanner::GenerateTrajectory(const Costmap& costmap, const Pose2& robot,
                                           double linear, double lateral, double angular,
                                           double sample_linear, double sample_lateral,
                                           double sample_angular, DwaTrajectory* trajectory) const {
  const DwaParams& p = params_;
  // Enough poses that consecutive ones lie sim_granularity / angular_sim_granularity apart
  // (the linear count is in metres, the angular one in radians per second, as written).
  const double speed = std::hypot(sample_linear, sample_lateral);  // |v| without a lateral sample
  int steps = static_cast<int>(std::max(speed * p.sim_time / p.sim_granularity,
                                        std::abs(sample_angular) / p.angular_sim_granularity) +
                               0.5);
  if (steps == 0) steps = 1;  // the current pose is scored even without motion
  const double dt = p.sim_time / steps;
  trajectory->linear = sample_linear;
  trajectory->angular = sample_angular;
  trajectory->cost = kDwaInvalid;
  trajectory->dt = dt;
  trajectory->poses.clear();
  const double impossible = path_grid_.obstacle_distance();
  double x = robot.x, y = robot.y, theta = robot.yaw;
  double vx = linear, vy = lateral, vtheta = angular;
  double path_distance = 0, goal_distance = 0, occupancy = 0;
  for (int i = 0; i < steps; ++i) {
    int cx, cy;
    if (!window().WorldToCell(costmap, {x, y}, &cx, &cy)) return;  // off the known map
    const double c = std::cos(theta), s = std::sin(theta);
    const double footprint_cost =
        FootprintCost(costmap, {x, y, theta}, c, s, footprint_, &window());
    if (footprint_cost < 0) return;
    occupancy = std::max({occupancy, footprint_cost, static_cast<double>(costmap.Cost(cx, cy))});
    path_distance = path_grid_.Distance(cx, cy);
    goal_distance = goal_grid_.Distance(cx, cy);
    if (impossible <= goal_distance || impossible <= path_distance) {
      trajectory->cost = kDwaNoPath;
      return;
    }
    trajectory->poses.push_back({x, y, theta});
    vx = Accelerate(sample_linear, vx, p.acc_lim_x, dt);
    vy = Accelerate(sample_lateral, vy, p.acc_lim_y, dt);
    vtheta = Accelerate(sample_angular, vtheta, p.acc_lim_theta, dt);
    // computeNewX/YPosition; the sideways terms only when there is sideways velocity.
    if (vy == 0) {
      x += (vx * c + 0.0) * dt;
      y += (vx * s + 0.0) * dt;
    } else {
      x += (vx * c + vy * std::cos(M_PI_2 + theta)) * dt;
      y += (vx * s + vy * std::sin(M_PI_2 + theta)) * dt;
    }
    theta += vtheta * dt;
  }
  trajectory->cost = PathBias(costmap) * path_distance + GoalBias(costmap) * goal_distance +
                     p.occdist_scale * occupancy;
}

DwaTrajectory TrajectoryPlanner::FindBestPath(const Costmap& costmap, const CellWindow& window,
                                              const Pose2& robot, const BodyTwist& twist,
                                              double sim_period) {
  path_grid_.Reset(window);
  goal_grid_.Reset(window);
  // Obstacles under the robot's own footprint do not block its path distances.
  for (const auto& [cx, cy] : FootprintCells(costmap, window, robot, footprint_))
    path_grid_.MarkWithinRobot(cx, cy);
  const std::vector<uint8_t> blocked = BlockedCells(costmap, window);
  path_grid_.SetTargetCells(costmap, plan_, blocked);
  goal_grid_.SetLocalGoal(costmap, plan_, blocked);
  return CreateTrajectories(costmap, robot, twist, sim_period);
}

bool TrajectoryPlanner::CheckTrajectory(const Costmap& costmap, const Pose2& robot,
                                        const BodyTwist& twist, double sample_linear,
                                        double sample_angular, double sample_lateral) {
  DwaTrajectory trajectory;
  GenerateTrajectory(costmap, robot, twist.forward, twist.lateral, twist.yaw_rate, sample_linear,
                     sample_lateral, sample_angular, &trajectory);
  return trajectory.cost >= 0;
}

void TrajectoryPlanner::ResetFlagsByMotion(const Pose2& robot) {
  if (std::hypot(robot.x - prev_.x, robot.y - prev_.y) > params_.oscillation_reset_dist) {
    rotating_left_ = rotating_right_ = stuck_left_ = stuck_right_ = false;
  }
}

void TrajectoryPlanner::EndEscapeByMotion(const Pose2& robot) {
  if (std::hypot(robot.x - escape_.x, robot.y - escape_.y) > params_.escape_reset_dist ||
      std::abs(WrapAngle(robot.yaw - escape_.yaw)) > params_.escape_reset_theta) {
    escaping_ = false;
  }
}

DwaSamples SampleVelocities(const DwaParams& p, double linear, double angular, double sim_period,
                            double plan_end_distance) {
  DwaSamples s;
  // No faster than reaches the plan's last point within sim_time.
  double max_vel_x = std::min(p.max_vel_x, plan_end_distance / p.sim_time);
  const double window_time = p.dwa ? sim_period : p.sim_time;
  s.max_vel_x = std::max(std::min(max_vel_x, linear + p.acc_lim_x * window_time), p.min_vel_x);
  s.min_vel_x = std::max(p.min_vel_x, linear - p.acc_lim_x * window_time);
  s.max_vel_theta = std::min(p.max_vel_theta, angular + p.acc_lim_theta * window_time);
  s.min_vel_theta = std::max(p.min_vel_theta, angular - p.acc_lim_theta * window_time);
  // Regular steps (one sample divides by zero, as in ROS: each loop then takes only its
  // first value).
  const double dvx = (s.max_vel_x - s.min_vel_x) / (p.vx_samples - 1);
  s.dvtheta = (s.max_vel_theta - s.min_vel_theta) / (p.vtheta_samples - 1);
  double sample_linear = s.min_vel_x;
  for (int i = 0; i < p.vx_samples; ++i) {
    s.forward.emplace_back(sample_linear, 0.0);  // straight first
    double sample_angular = s.min_vel_theta;
    for (int j = 0; j < p.vtheta_samples - 1; ++j) {
      s.forward.emplace_back(sample_linear, sample_angular);
      sample_angular += s.dvtheta;
    }
    sample_linear += dvx;
  }
  double sample_angular = s.min_vel_theta;
  for (int i = 0; i < p.vtheta_samples; ++i) {
    // The base cannot turn slower than min_in_place_vel_theta.
    const double limited = sample_angular > 0 ? std::max(sample_angular, p.min_in_place_vel_theta)
                                              : std::min(sample_angular, -p.min_in_place_vel_theta);
    s.in_place.emplace_back(sample_angular, limited);
    sample_angular += s.dvtheta;
  }
  return s;
}

DwaTrajectory TrajectoryPlanner::CreateTrajectories(const Costmap& costmap, const Pose2& robot,
                                                    const BodyTwist& twist, double sim_period) {
  const DwaParams& p = params_;
  const double vx = twist.forward, vtheta = twist.yaw_rate;
  const double plan_end_distance =
      plan_.empty() ? HUGE_VAL : std::hypot(plan_.back().x - robot.x, plan_.back().y - robot.y);
  const DwaSamples samples = SampleVelocities(p, vx, vtheta, sim_period, plan_end_distance);
  DwaTrajectory best, candidate;
  best.cost = kDwaInvalid;
  auto generate = [&](double sample_linear, double sample_angular) {
    GenerateTrajectory(costmap, robot, vx, twist.lateral, vtheta, sample_linear, 0.0,
                       sample_angular, &candidate);
  };
  // An escape allows no forward motion.
  if (!escaping_) {
    for (const auto& [sample_linear, sample_angular] : samples.forward) {
      generate(sample_linear, sample_angular);
      if (candidate.cost >= 0 && (candidate.cost < best.cost || best.cost < 0))
        std::swap(best, candidate);
    }
  }
  // In-place rotations: ranked by the goal distance heading_lookahead ahead of their end.
  const double dvtheta = samples.dvtheta;
  double heading_distance = DBL_MAX;
  for (const auto& [sample_angular, limited] : samples.in_place) {
    generate(0.0, limited);
    if (candidate.cost >= 0 && (candidate.cost <= best.cost || best.cost < 0) &&
        (sample_angular > dvtheta || sample_angular < -dvtheta)) {
      const Pose2 end = candidate.poses.back();
      const Point2 ahead{end.x + p.heading_lookahead * std::cos(end.yaw),
                         end.y + p.heading_lookahead * std::sin(end.yaw)};
      int cx, cy;
      if (window().WorldToCell(costmap, ahead, &cx, &cy)) {
        const double ahead_distance = goal_grid_.Distance(cx, cy);
        // As written in ROS: a clockwise sample is refused by stuck_left and a
        // counter-clockwise one by stuck_right (the flags below are set the other way).
        if (ahead_distance < heading_distance &&
            ((sample_angular < 0 && !stuck_left_) || (sample_angular > 0 && !stuck_right_))) {
          std::swap(best, candidate);
          heading_distance = ahead_distance;
        }
      }
    }
  }

  if (best.cost >= 0) {
    if (!(best.linear > 0)) {
      // Turning in place in the same direction twice in a row sets its stuck flag.
      if (best.angular < 0) {
        if (rotating_right_) stuck_right_ = true;
        rotating_right_ = true;
      } else if (best.angular > 0) {
        if (rotating_left_) stuck_left_ = true;
        rotating_left_ = true;
      }
      prev_ = {robot.x, robot.y};
    }
    ResetFlagsByMotion(robot);
    EndEscapeByMotion(robot);
    return best;
  }

  // Nothing valid: back up, even when that rollout is invalid itself.
  generate(p.escape_vel, 0.0);
  std::swap(best, candidate);
  ResetFlagsByMotion(robot);
  // An escape starts only where the plan is reachable.
  if (!escaping_ && best.cost > kDwaNoPath) {
    escape_ = robot;
    escaping_ = true;
  }
  EndEscapeByMotion(robot);
  if (best.cost == kDwaInvalid) best.cost = 1.0;
  return best;
}

}  // namespace barn
