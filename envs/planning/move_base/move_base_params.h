// move_base around the local planner, as the BARN stacks configure it: the patience timers,
// the global planner's rate and the recovery behaviours (move_base_params.yaml of BARN and
// of yuanjielu-64/applr, which agree; move_base's defaults for the rest; rotate_recovery's
// values read from ~TrajectoryPlannerROS in applr's base_local_planner_params.yaml:
// docs/reference/move_base.md).
#pragma once

#include <vector>

#include "common/param_field.h"

namespace barn {

struct MoveBaseParams {
  double controller_patience = 15;    // s without a valid command before recovery
  double planner_patience = 5;        // s of failed global planning before recovery
  double planner_frequency = 20;      // Hz, the global planner's rate while controlling
  int recovery_behavior_enabled = 1;  // 0/1
  int clearing_rotation_allowed = 1;  // 0/1: rotate_recovery in the sequence
  // ClearCostmapRecovery's reset distances (conservative_reset_dist; 4 x move_base's
  // ~local_costmap/circumscribed_radius default 0.46 m).
  double conservative_reset_dist = 3.0;  // m
  double aggressive_reset_dist = 1.84;   // m
  // Whether ClearCostmapRecovery's layer_names (default "obstacles") names the obstacle
  // layer: BARN's is "obstacles_layer", so in BARN the clearing recoveries clear nothing.
  int clearing_layer_matches = 0;  // 0/1
  // rotate_recovery.
  double rotate_sim_granularity = 0.017;         // rad between collision-checked headings
  double rotate_frequency = 20;                  // Hz of its commands
  double rotate_acc_lim_theta = 20;              // rad/s^2
  double rotate_max_vel_theta = 1.57;            // rad/s
  double rotate_min_in_place_vel_theta = 0.314;  // rad/s
  double rotate_yaw_goal_tolerance = 0.157;      // rad
  // The planner thread in time (the episode's move_base_timing): how long one global plan
  // takes, and the most a ROS timer fires late under sim time (roscpp's timer thread checks
  // the clock every 1 ms: ros_comm clients/roscpp/include/ros/timer_manager.h). The plan's
  // duration is navfn's, measured here on the stack's global costmap (docs/reference/
  // move_base.md, "The two threads"): 0.04-0.15 ms on applr's 8 x 20 m map at 0.1 m, the
  // default; BARN's DWA stack plans on 40 x 40 m at 0.05 m, 1.1-3.5 ms.
  double plan_duration = 0.0001;  // s
  double timer_poll = 0.001;      // s

  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The tunable fields with their units and ranges.
const std::vector<ParamField<MoveBaseParams>>& MoveBaseParamFields();

}  // namespace barn
