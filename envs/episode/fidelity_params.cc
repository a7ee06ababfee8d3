#include "envs/episode/fidelity_params.h"

#include <stdexcept>

namespace barn {

const char* ProfileName(Profile profile) {
  return profile == Profile::kGazebo ? "gazebo" : "ideal";
}

Profile ParseProfile(const std::string& name) {
  if (name == "gazebo") return Profile::kGazebo;
  if (name == "ideal") return Profile::kIdeal;
  throw std::invalid_argument("unknown profile '" + name + "' (expected gazebo or ideal)");
}

const std::vector<ParamField<FidelityParams>>& FidelityParamFields() {
  using P = FidelityParams;
  static const std::vector<ParamField<FidelityParams>> fields = {
      {"move_base", "0/1", 0, 1, "move_base's state machine, patience and recoveries",
       &P::move_base},
      {"teb_failure_handling", "0/1", 0, 1,
       "padded-footprint feasibility, planner resets and backup modes of teb_local_planner_ros",
       &P::teb_failure_handling},
      {"odometry_frame", "0/1", 0, 1, "navigate on the EKF's odom frame (wheel odometry + IMU)",
       &P::odometry_frame},
      {"gazebo_drive", "0/1", 0, 1, "the Gazebo Jackal's masses and wheel friction (mu 0.5)",
       &P::gazebo_drive},
      {"ros_rates", "0/1", 0, 1,
       "the global planner at planner_frequency (else every global_replan_period)", &P::ros_rates},
      {"footprint_clearing", "0/1", 0, 1,
       "the obstacle layer clears the padded footprint's cells at every costmap update",
       &P::footprint_clearing},
      {"teb_released", "0/1", 0, 1,
       "teb_local_planner as released (0.8.4/0.9.1), else the earlier noetic-devel-like port",
       &P::teb_released},
      {"move_base_timing", "0/1", 0, 1,
       "move_base's planner thread and control loop in time (plan duration, timer lateness)",
       &P::move_base_timing},
      {"costmap_phase", "0/1", 0, 1,
       "costmap updates at their own phase (drawn per episode), not in the control cycle's step",
       &P::costmap_phase},
  };
  return fields;
}

void FidelityParams::Validate() const {
  CheckParamFields(FidelityParamFields(), *this, "mechanism");
}

}  // namespace barn
