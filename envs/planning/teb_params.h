// Parameters of the Timed-Elastic-Band local planner. Defaults are the BARN TEB settings
// (reference/barn.md, yuanjielu-64/applr) where they exist, else the reference planner's
// (reference/teb.md). Every field can be changed between planning cycles; those in
// TebParamFields() (with their ranges) are the knobs --param and the tuning policy turn.
#pragma once

#include <vector>

#include "common/param_field.h"

namespace barn {

enum class FootprintModel { kPoint, kCircle, kRectangle };

struct TebParams {
  // Trajectory.
  double dt_ref = 0.25;                         // s, desired time between poses
  double dt_hysteresis = 0.05;                  // s, band resizing hysteresis
  int min_samples = 3;                          // poses
  int max_samples = 500;                        // poses
  double max_global_plan_lookahead_dist = 3.0;  // m
  double global_plan_viapoint_sep = 0.6;        // m, <= 0 disables via points
  double force_reinit_new_goal_dist = 1.0;      // m
  double force_reinit_new_goal_angular = 0.78;  // rad
  int feasibility_check_no_poses = 5;           // poses
  bool free_goal_vel = false;                   // false: plan to stop at the local goal
  // Robot.
  double max_vel_x = 0.5;             // m/s
  double max_vel_x_backwards = 0.25;  // m/s
  double max_vel_theta = 1.8;         // rad/s
  double acc_lim_x = 2.5;             // m/s^2
  double acc_lim_theta = 3.5;         // rad/s^2
  FootprintModel footprint = FootprintModel::kRectangle;
  double footprint_radius = 0.25;       // m, for kCircle
  double footprint_half_length = 0.21;  // m, for kRectangle (robot x)
  double footprint_half_width = 0.165;  // m, for kRectangle (robot y)
  // Obstacles.
  double min_obstacle_dist = 0.15;                   // m
  double inflation_dist = 0.25;                      // m
  double costmap_obstacles_behind_robot_dist = 1.5;  // m
  double obstacle_association_force_inclusion_factor = 1.5;
  double obstacle_association_cutoff_factor = 5.0;
  // Optimisation.
  int no_inner_iterations = 4;
  int no_outer_iterations = 2;
  double penalty_epsilon = 0.05;
  double weight_max_vel_x = 2;
  double weight_max_vel_theta = 1;
  double weight_acc_lim_x = 1;
  double weight_acc_lim_theta = 1;
  double weight_kinematics_nh = 100;
  double weight_kinematics_forward_drive = 1;
  double weight_optimaltime = 2;
  double weight_shortest_path = 0;
  double weight_obstacle = 30;
  double weight_inflation = 0.2;
  double weight_viapoint = 10;
  double weight_adapt_factor = 2;

  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The tunable fields with their units and ranges (the only place the ranges are written).
const std::vector<ParamField<TebParams>>& TebParamFields();

}  // namespace barn
