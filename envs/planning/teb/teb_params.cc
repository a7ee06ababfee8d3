#include "envs/planning/teb/teb_params.h"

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

const std::vector<ParamField<TebParams>>& TebParamFields() {
  using P = TebParams;
  static const std::vector<ParamField<TebParams>> fields = {
      {"max_vel_x", "m/s", 0.05, 2.0, "maximum forward velocity", &P::max_vel_x},
      {"max_vel_x_backwards", "m/s", 0.01, 2.0, "maximum backward velocity",
       &P::max_vel_x_backwards},
      {"max_vel_theta", "rad/s", 0.05, 4.0, "maximum angular velocity", &P::max_vel_theta},
      {"acc_lim_x", "m/s^2", 0.05, 20.0, "maximum linear acceleration", &P::acc_lim_x},
      {"acc_lim_theta", "rad/s^2", 0.05, 25.0, "maximum angular acceleration", &P::acc_lim_theta},
      {"dt_ref", "s", 0.01, 1.0, "desired time between band poses", &P::dt_ref},
      {"dt_hysteresis", "s", 0.0, 0.5, "band resize hysteresis", &P::dt_hysteresis},
      {"min_obstacle_dist", "m", 0.0, 1.0, "minimum distance to obstacles", &P::min_obstacle_dist},
      {"inflation_dist", "m", 0.0, 2.0, "distance at which the inflation penalty starts",
       &P::inflation_dist},
      {"max_global_plan_lookahead_dist", "m", 0.3, 10.0,
       "how far along the global plan the local goal lies", &P::max_global_plan_lookahead_dist},
      {"global_plan_viapoint_sep", "m", -1.0, 5.0, "via point spacing (<= 0 disables)",
       &P::global_plan_viapoint_sep},
      {"penalty_epsilon", "m/s", 0.0, 1.0, "safety margin of the penalty functions",
       &P::penalty_epsilon},
      {"weight_max_vel_x", "1", 0.0, 1000.0, "weight of the velocity limit", &P::weight_max_vel_x},
      {"weight_max_vel_theta", "1", 0.0, 1000.0, "weight of the angular velocity limit",
       &P::weight_max_vel_theta},
      {"weight_acc_lim_x", "1", 0.0, 1000.0, "weight of the acceleration limit",
       &P::weight_acc_lim_x},
      {"weight_acc_lim_theta", "1", 0.0, 1000.0, "weight of the angular acceleration limit",
       &P::weight_acc_lim_theta},
      {"weight_kinematics_nh", "1", 0.0, 10000.0, "weight of the non-holonomic constraint",
       &P::weight_kinematics_nh},
      {"weight_kinematics_forward_drive", "1", 0.0, 1000.0, "weight of driving forward",
       &P::weight_kinematics_forward_drive},
      {"weight_optimaltime", "1", 0.0, 1000.0, "weight of the trajectory time",
       &P::weight_optimaltime},
      {"weight_shortest_path", "1", 0.0, 1000.0, "weight of the path length",
       &P::weight_shortest_path},
      {"weight_obstacle", "1", 0.0, 1000.0, "weight of the obstacle distance", &P::weight_obstacle},
      {"weight_inflation", "1", 0.0, 1000.0, "weight of the inflation distance",
       &P::weight_inflation},
      {"weight_viapoint", "1", 0.0, 1000.0, "weight of the via points", &P::weight_viapoint},
      {"weight_adapt_factor", "1", 1.0, 100.0, "obstacle weight growth per outer iteration",
       &P::weight_adapt_factor},
      {"no_inner_iterations", "1", 1, 100, "LM iterations per outer iteration",
       &P::no_inner_iterations},
      {"no_outer_iterations", "1", 1, 100, "outer iterations (resize, association)",
       &P::no_outer_iterations},
      {"feasibility_check_no_poses", "1", 0, 100, "band poses checked for collision",
       &P::feasibility_check_no_poses},
      {"costmap_obstacles_behind_robot_dist", "m", 0.0, 20.0,
       "lethal cells behind the robot kept this far", &P::costmap_obstacles_behind_robot_dist},
      {"shrink_horizon_backup", "0/1", 0, 1, "shorten the horizon after infeasible plans",
       &P::shrink_horizon_backup},
      {"oscillation_recovery", "0/1", 0, 1, "prefer a turning direction when oscillating",
       &P::oscillation_recovery},
      {"enable_homotopy_class_planning", "0/1", 0, 1, "bands in several homotopy classes",
       &P::enable_homotopy_class_planning},
      {"max_number_classes", "1", 1, 100, "most bands (homotopy classes) at once",
       &P::max_number_classes},
      {"selection_cost_hysteresis", "1", 0.0, 2.0, "cost factor of the band followed so far",
       &P::selection_cost_hysteresis},
      {"selection_prefer_initial_plan", "1", 0.0, 1.0,
       "cost factor of the band in the global plan's class", &P::selection_prefer_initial_plan},
      {"selection_obst_cost_scale", "1", 0.0, 1000.0, "obstacle cost factor in the selection",
       &P::selection_obst_cost_scale},
      {"roadmap_graph_no_samples", "1", 1, 100, "roadmap samples exploring homotopy classes",
       &P::roadmap_graph_no_samples},
      {"roadmap_graph_area_width", "m", 0.1, 20.0, "width of the roadmap's sampling area",
       &P::roadmap_graph_area_width},
  };
  return fields;
}

TebParams IdealTebParams() {
  TebParams params;
  params.footprint_half_length = 0.21;
  params.footprint_half_width = 0.165;
  params.feasibility_check_no_poses = 5;
  params.costmap_obstacles_behind_robot_dist = 1.5;
  params.enable_homotopy_class_planning = 0;
  params.shrink_horizon_backup = 0;
  params.oscillation_recovery = 0;
  params.released = false;  // the earlier port, as the ideal loop has always run it
  return params;
}

TebParams TebDefaultParams() {
  TebParams params;  // the homotopy, recovery and selection fields are TEB's defaults already
  params.dt_ref = 0.3;
  params.dt_hysteresis = 0.1;
  params.max_vel_x = 0.4;
  params.max_vel_x_backwards = 0.2;
  params.max_vel_theta = 0.3;
  params.acc_lim_x = 0.5;
  params.acc_lim_theta = 0.5;
  params.footprint = FootprintModel::kPoint;
  params.min_obstacle_dist = 0.5;
  params.inflation_dist = 0.6;
  params.costmap_obstacles_behind_robot_dist = 1.5;
  params.feasibility_check_no_poses = 5;
  params.global_plan_viapoint_sep = -0.1;  // via points off
  params.no_inner_iterations = 5;
  params.no_outer_iterations = 4;
  params.penalty_epsilon = 0.1;
  params.weight_kinematics_nh = 1000;
  params.weight_optimaltime = 1;
  params.weight_obstacle = 50;
  params.weight_inflation = 0.1;
  params.weight_viapoint = 1;
  return params;
}

void TebParams::Validate() const {
  CheckParamFields(TebParamFields(), *this, "TEB parameter");
  // Rules between fields, and the fields that are configured but not tuned.
  Require(dt_hysteresis < dt_ref,
          "dt_hysteresis must be below dt_ref, got " + std::to_string(dt_hysteresis));
  Require(min_samples >= 2 && min_samples <= max_samples,
          "min_samples must be in [2, max_samples]");
  Require(max_samples <= 1000, "max_samples must be <= 1000");
  Require(Finite(footprint_half_length) && footprint_half_length > 0,
          "footprint_half_length must be > 0");
  Require(Finite(footprint_half_width) && footprint_half_width > 0,
          "footprint_half_width must be > 0");
  Require(Finite(costmap_obstacles_behind_robot_dist),
          "costmap_obstacles_behind_robot_dist must be finite");
  // Non-negative, finite fields.
  for (auto [value, name] :
       {std::pair{force_reinit_new_goal_dist, "force_reinit_new_goal_dist"},
        {force_reinit_new_goal_angular, "force_reinit_new_goal_angular"},
        {xy_goal_tolerance, "xy_goal_tolerance"},
        {footprint_radius, "footprint_radius"},
        {obstacle_association_force_inclusion_factor,
         "obstacle_association_force_inclusion_factor"},
        {obstacle_association_cutoff_factor, "obstacle_association_cutoff_factor"},
        {global_plan_prune_distance, "global_plan_prune_distance"},
        {min_resolution_collision_check_angular, "min_resolution_collision_check_angular"},
        {shrink_horizon_min_duration, "shrink_horizon_min_duration"},
        {oscillation_v_eps, "oscillation_v_eps"},
        {oscillation_omega_eps, "oscillation_omega_eps"},
        {oscillation_recovery_min_duration, "oscillation_recovery_min_duration"},
        {weight_prefer_rotdir, "weight_prefer_rotdir"},
        {selection_viapoint_cost_scale, "selection_viapoint_cost_scale"},
        {switching_blocking_period, "switching_blocking_period"},
        {roadmap_graph_area_length_scale, "roadmap_graph_area_length_scale"},
        {h_signature_threshold, "h_signature_threshold"},
        {detours_orientation_tolerance, "detours_orientation_tolerance"},
        {length_start_orientation_vector, "length_start_orientation_vector"},
        {max_ratio_detours_duration_best_duration, "max_ratio_detours_duration_best_duration"}}) {
    Require(Finite(value) && value >= 0, std::string(name) + " must be >= 0");
  }
  Require(Finite(oscillation_filter_duration) && oscillation_filter_duration > 0,
          "oscillation_filter_duration must be > 0 s");
  Require(
      Finite(h_signature_prescaler) && h_signature_prescaler > 0.1 && h_signature_prescaler <= 1,
      "h_signature_prescaler must be in (0.1, 1]");
  Require(Finite(obstacle_heading_threshold) && obstacle_heading_threshold >= 0 &&
              obstacle_heading_threshold <= 1,
          "obstacle_heading_threshold must be in [0, 1]");
}

}  // namespace barn
