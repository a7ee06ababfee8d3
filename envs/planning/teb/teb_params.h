// Parameters of the Timed-Elastic-Band local planner. The defaults are the TEB
// configuration of yuanjielu-64/applr (ros_jackal/jackal_helper/configs/params/
// base_local_planner_params.yaml, the seed paper's authors' BARN stack) and, for what that
// file leaves out, TEB's own defaults (cfg/TebLocalPlannerReconfigure.cfg over
// teb_config.h: docs/reference/teb.md, move_base.md). Every field can be changed between
// planning cycles; those in TebParamFields() (with their ranges) are the knobs --param and
// the tuning policy turn.
#pragma once

#include <cmath>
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
  double xy_goal_tolerance = 0.2;      // m: a local goal this close is reached (the .cfg default)
  int feasibility_check_no_poses = 2;  // poses after the first (applr)
  bool free_goal_vel = false;          // false: plan to stop at the local goal
  // Robot.
  double max_vel_x = 0.5;             // m/s
  double max_vel_x_backwards = 0.25;  // m/s
  double max_vel_theta = 1.8;         // rad/s
  double acc_lim_x = 2.5;             // m/s^2
  double acc_lim_theta = 3.5;         // rad/s^2
  FootprintModel footprint = FootprintModel::kRectangle;
  double footprint_radius = 0.25;  // m, for kCircle
  // applr's footprint_model: a polygon of +-0.254 x +-0.215 m (a rectangle).
  double footprint_half_length = 0.254;  // m, for kRectangle (robot x)
  double footprint_half_width = 0.215;   // m, for kRectangle (robot y)
  // Obstacles.
  double min_obstacle_dist = 0.15;                   // m
  double inflation_dist = 0.25;                      // m
  double costmap_obstacles_behind_robot_dist = 0.5;  // m (applr)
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

  // What teb_local_planner_ros does around the optimiser (docs/reference/move_base.md).
  double global_plan_prune_distance = 1.0;  // m of plan kept behind the robot
  // The check of the first poses against the costmap's footprint: interpolated poses where
  // consecutive ones turn more than this (or lie farther apart than the inscribed radius).
  double min_resolution_collision_check_angular = M_PI;  // rad
  // Backup modes (teb_config.h recovery).
  int shrink_horizon_backup = 1;                  // 0/1
  double shrink_horizon_min_duration = 10;        // s
  int oscillation_recovery = 1;                   // 0/1
  double oscillation_v_eps = 0.1;                 // 1, of max_vel_x
  double oscillation_omega_eps = 0.1;             // 1, of max_vel_theta
  double oscillation_recovery_min_duration = 10;  // s
  double oscillation_filter_duration = 10;        // s
  // The oscillation buffer holds filter_duration x this many samples: move_base's
  // controller_frequency as TEB reads it at start (20 in move_base_params.yaml; applr sets
  // 10 later, at runtime, which the buffer does not see).
  double oscillation_filter_rate = 20;  // Hz
  double weight_prefer_rotdir = 50;     // 1, cost of turning against the preferred way

  // Homotopy-class planning (teb_config.h hcp, the .cfg's defaults where it has them).
  int enable_homotopy_class_planning = 1;  // 0/1
  int max_number_classes = 5;
  double selection_cost_hysteresis = 1.0;
  double selection_prefer_initial_plan = 0.95;
  double selection_obst_cost_scale = 2.0;
  double selection_viapoint_cost_scale = 1.0;
  int selection_alternative_time_cost = 0;  // 0/1
  double switching_blocking_period = 0.0;   // s
  int roadmap_graph_no_samples = 15;
  double roadmap_graph_area_width = 5.0;  // m
  double roadmap_graph_area_length_scale = 1.0;
  double h_signature_prescaler = 1.0;
  double h_signature_threshold = 0.1;
  double obstacle_heading_threshold = 0.45;         // cosine
  int viapoints_all_candidates = 1;                 // 0/1
  int delete_detours_backwards = 1;                 // 0/1
  double detours_orientation_tolerance = M_PI / 2;  // rad
  double length_start_orientation_vector = 0.4;     // m
  double max_ratio_detours_duration_best_duration = 3.0;

  // Not a ROS parameter: which teb_local_planner this is (the episode sets it from the
  // fidelity switch teb_released). true: the released 0.8.4 that Melodic's binary is (and
  // Noetic's 0.9.1, the same for everything modelled here): autoResize's single sweep,
  // updateAndPruneTEB's and initTrajectoryToGoal's rules, the obstacle side test against the
  // odom frame's origin, via points tied to the nearest of all poses, transformGlobalPlan's
  // nearest point and loop, the goal's own orientation near the plan's end
  // (docs/reference/teb.md, "Released versions"). false: the earlier port, which followed
  // noetic-devel in the side test and the nearest point and its own rules elsewhere.
  bool released = true;

  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The tunable fields with their units and ranges (the only place the ranges are written).
const std::vector<ParamField<TebParams>>& TebParamFields();

// The TEB the ideal profile runs (the loop before the Gazebo mechanisms): applr's values
// with the costmap's base footprint (+-0.21 x +-0.165 m) as its model, 5 poses checked,
// obstacles kept 1.5 m behind, one band, the earlier port's rules (released false).
TebParams IdealTebParams();
// The second candidate for the seed paper's TEB (docs/reference/move_base.md): TEB's own
// defaults, which BARN's dyna_barn launch loads (point robot model, max_vel_x 0.4 m/s, ...).
TebParams TebDefaultParams();

}  // namespace barn
