// The profiles of the simulated stack and the Gazebo mechanisms they switch.
//   gazebo  BARN in Gazebo as the seed paper's authors ran TEB there: every mechanism on,
//           the applr TEB and costmap configuration, the Gazebo Jackal (the default)
//   ideal   the clean synchronous loop the project began with, bit for bit (tests, ablations)
// Each mechanism can be switched off alone in the gazebo profile (barn-eval --param NAME=0,
// a face's config), which is what the ablations do. Facts: docs/reference/move_base.md.
#pragma once

#include <string>
#include <vector>

#include "common/param_field.h"

namespace barn {

enum class Profile { kGazebo, kIdeal };
const char* ProfileName(Profile profile);  // "gazebo", "ideal"
// Throws std::invalid_argument naming the value and the profiles there are.
Profile ParseProfile(const std::string& name);

struct FidelityParams {
  // move_base's state machine: zero velocity and replanning on every local-planner failure,
  // controller and planner patience, the recovery sequence, abort.
  int move_base = 1;  // 0/1
  // teb_local_planner_ros around the optimiser: feasibility of the first poses checked with
  // the costmap's padded footprint, a failed or infeasible plan clears the planner and is a
  // failure to move_base, the backup modes.
  int teb_failure_handling = 1;  // 0/1
  // The stack navigates in the odom frame of robot_localization's EKF over wheel odometry
  // and the IMU; the BARN judge keeps the true pose.
  int odometry_frame = 1;  // 0/1
  // The Gazebo Jackal's drive: link masses (laser included), wheel-ground mu 0.5.
  int gazebo_drive = 1;  // 0/1
  // The configured rates: the global planner at move_base's planner_frequency (otherwise at
  // the ideal loop's global_replan_period, and without move_base also whenever the path
  // ahead is blocked, as the ideal loop replans).
  int ros_rates = 1;  // 0/1
  // costmap_2d's obstacle layer clears the robot's padded footprint at every update
  // (footprint_clearing_enabled, true by default and not set by BARN or applr): after the
  // scan's marks, the cells of the footprint polygon at the estimated pose become free.
  int footprint_clearing = 1;  // 0/1
  // teb_local_planner as its released binaries run (0.8.4 in Melodic, BARN's container;
  // Noetic's 0.9.1, applr's, the same for everything modelled): TebParams::released.
  int teb_released = 1;  // 0/1
  // move_base's two threads in time: a global plan takes plan_duration and its result counts
  // when it ends, the planner's timer fires up to timer_poll late (so its phase drifts
  // against the control loop and a controller-triggered CLEARING can outlast a planner
  // period, as in ROS), a notify while it plans is lost; the control loop starts again at
  // once after a rotate recovery; rotate_recovery's loop tests the heading it read the loop
  // before (docs/reference/move_base.md, "The two threads").
  int move_base_timing = 1;  // 0/1
  // The costmap's update thread at its own phase: Costmap2DROS's mapUpdateLoop runs at
  // update_frequency from the node's start, unrelated to move_base's control loop, which
  // starts with the goal; so the update falls anywhere within a control period before the
  // cycle that plans on it (a phase drawn per episode from its seed), and the scan it marks
  // is the latest at that update. Off: every update in the control cycle's step.
  int costmap_phase = 1;  // 0/1
  // (Homotopy-class planning is TEB's own enable_homotopy_class_planning.)

  void Validate() const;
};

// The switches with their ranges (registry: they take effect at the next episode).
const std::vector<ParamField<FidelityParams>>& FidelityParamFields();

}  // namespace barn
