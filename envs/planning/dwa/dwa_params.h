// Parameters of base_local_planner's TrajectoryPlanner in DWA mode (the BARN challenge's
// baseline local planner). The defaults are BARN's TrajectoryPlannerROS section of
// Daffan/the-barn-challenge jackal_helper/configs/params/base_local_planner_params.yaml
// (docs/reference/move_base.md); the ranges are those of base_local_planner's
// cfg/BaseLocalPlanner.cfg, with a positive floor where the planner divides by the value.
// Every field can change between control cycles (dynamic_reconfigure in ROS).
// Not offered: holonomic_robot (the Jackal is differential drive; BARN sets false),
// heading_scoring and simple_attractor (BARN sets both false).
#pragma once

#include <vector>

#include "common/param_field.h"

namespace barn {

struct DwaParams {
  // Robot.
  double acc_lim_x = 10.0;      // m/s^2
  double acc_lim_theta = 20.0;  // rad/s^2
  // The lateral limit only decays the measured sideways velocity in the rollouts
  // (TrajectoryPlannerROS's default; BARN does not set it).
  double acc_lim_y = 2.5;                 // m/s^2
  double max_vel_x = 0.5;                 // m/s
  double min_vel_x = 0.1;                 // m/s
  double max_vel_theta = 1.57;            // rad/s
  double min_vel_theta = -1.57;           // rad/s
  double min_in_place_vel_theta = 0.314;  // rad/s
  double escape_vel = -0.5;               // m/s, the back-up speed with no valid trajectory
  // Goal tolerance.
  double yaw_goal_tolerance = 0.157;  // rad
  double xy_goal_tolerance = 0.25;    // m
  int latch_xy_goal_tolerance = 0;    // 0/1
  // Forward simulation.
  double sim_time = 2.0;                  // s
  double sim_granularity = 0.02;          // m between checked poses
  double angular_sim_granularity = 0.02;  // rad between checked poses
  int vx_samples = 6;
  int vtheta_samples = 20;
  // Scoring. With meter_scoring the two distance biases are per metre (multiplied by the
  // costmap resolution), otherwise per cell.
  int meter_scoring = 1;             // 0/1
  double occdist_scale = 0.1;        // 1 per cost unit (0..254)
  double path_distance_bias = 0.75;  // BARN's yaml names it pdist_scale
  double goal_distance_bias = 1.0;   // gdist_scale
  double heading_lookahead = 0.325;  // m, ahead of an in-place rotation's end
  int dwa = 1;                       // 0/1: window over one control period, else over sim_time
  // Oscillation prevention and escape.
  double oscillation_reset_dist = 0.05;  // m
  double escape_reset_dist = 0.1;        // m
  double escape_reset_theta = 0.1;       // rad
  int prune_plan = 1;                    // 0/1: drop plan points the robot has passed

  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The settable fields with their units and ranges (the only place the ranges are written).
const std::vector<ParamField<DwaParams>>& DwaParamFields();

}  // namespace barn
