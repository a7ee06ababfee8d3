#include "envs/planning/teb_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace barn {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("TEB parameter " + what);
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

void TebParams::Validate() const {
  Require(Finite(dt_ref) && dt_ref >= 0.01 && dt_ref <= 1.0,
          "dt_ref must be in [0.01, 1] s, got " + std::to_string(dt_ref));
  Require(Finite(dt_hysteresis) && dt_hysteresis >= 0 && dt_hysteresis < dt_ref,
          "dt_hysteresis must be in [0, dt_ref), got " + std::to_string(dt_hysteresis));
  Require(min_samples >= 2 && min_samples <= max_samples,
          "min_samples must be in [2, max_samples]");
  Require(max_samples <= 1000, "max_samples must be <= 1000");
  Require(Finite(max_global_plan_lookahead_dist) && max_global_plan_lookahead_dist > 0,
          "max_global_plan_lookahead_dist must be > 0");
  Require(Finite(global_plan_viapoint_sep), "global_plan_viapoint_sep must be finite");
  Require(feasibility_check_no_poses >= 0, "feasibility_check_no_poses must be >= 0");
  Require(Finite(max_vel_x) && max_vel_x > 0,
          "max_vel_x must be > 0 m/s, got " + std::to_string(max_vel_x));
  Require(Finite(max_vel_x_backwards) && max_vel_x_backwards > 0,
          "max_vel_x_backwards must be > 0 m/s");
  Require(Finite(max_vel_theta) && max_vel_theta > 0,
          "max_vel_theta must be > 0 rad/s, got " + std::to_string(max_vel_theta));
  Require(Finite(acc_lim_x) && acc_lim_x > 0, "acc_lim_x must be > 0 m/s^2");
  Require(Finite(acc_lim_theta) && acc_lim_theta > 0, "acc_lim_theta must be > 0 rad/s^2");
  Require(Finite(footprint_radius) && footprint_radius >= 0, "footprint_radius must be >= 0");
  Require(Finite(footprint_half_length) && footprint_half_length > 0,
          "footprint_half_length must be > 0");
  Require(Finite(footprint_half_width) && footprint_half_width > 0,
          "footprint_half_width must be > 0");
  Require(Finite(min_obstacle_dist) && min_obstacle_dist >= 0,
          "min_obstacle_dist must be >= 0 m, got " + std::to_string(min_obstacle_dist));
  Require(Finite(inflation_dist) && inflation_dist >= 0, "inflation_dist must be >= 0 m");
  Require(Finite(costmap_obstacles_behind_robot_dist),
          "costmap_obstacles_behind_robot_dist must be finite");
  Require(no_inner_iterations >= 1 && no_inner_iterations <= 100,
          "no_inner_iterations must be in [1, 100]");
  Require(no_outer_iterations >= 1 && no_outer_iterations <= 100,
          "no_outer_iterations must be in [1, 100]");
  Require(Finite(penalty_epsilon) && penalty_epsilon >= 0, "penalty_epsilon must be >= 0");
  for (auto [value, name] : {std::pair{weight_max_vel_x, "weight_max_vel_x"},
                             {weight_max_vel_theta, "weight_max_vel_theta"},
                             {weight_acc_lim_x, "weight_acc_lim_x"},
                             {weight_acc_lim_theta, "weight_acc_lim_theta"},
                             {weight_kinematics_nh, "weight_kinematics_nh"},
                             {weight_kinematics_forward_drive, "weight_kinematics_forward_drive"},
                             {weight_optimaltime, "weight_optimaltime"},
                             {weight_shortest_path, "weight_shortest_path"},
                             {weight_obstacle, "weight_obstacle"},
                             {weight_inflation, "weight_inflation"},
                             {weight_viapoint, "weight_viapoint"},
                             {weight_adapt_factor, "weight_adapt_factor"}}) {
    Require(Finite(value) && value >= 0 && value <= 1e6,
            std::string(name) + " must be in [0, 1e6], got " + std::to_string(value));
  }
}

}  // namespace barn
