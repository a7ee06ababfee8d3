#include "envs/planning/move_base/move_base_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace barn {

const std::vector<ParamField<MoveBaseParams>>& MoveBaseParamFields() {
  using P = MoveBaseParams;
  static const std::vector<ParamField<MoveBaseParams>> fields = {
      {"controller_patience", "s", 0.0, 1000.0, "time without a valid command before recovery",
       &P::controller_patience},
      {"planner_patience", "s", 0.0, 1000.0, "time of failed global planning before recovery",
       &P::planner_patience},
      {"planner_frequency", "Hz", 0.1, 100.0, "global planner rate (move_base)",
       &P::planner_frequency},
      {"recovery_behavior_enabled", "0/1", 0, 1, "run move_base's recovery behaviours",
       &P::recovery_behavior_enabled},
      {"clearing_rotation_allowed", "0/1", 0, 1, "rotate_recovery among the recoveries",
       &P::clearing_rotation_allowed},
      {"clearing_layer_matches", "0/1", 0, 1,
       "clearing recoveries find the obstacle layer (not in BARN)", &P::clearing_layer_matches},
      {"plan_duration", "s", 0.0, 1.0, "time one global plan takes (move_base_timing)",
       &P::plan_duration},
      {"timer_poll", "s", 0.0, 0.1, "most a planner timer fires late (move_base_timing)",
       &P::timer_poll},
  };
  return fields;
}

void MoveBaseParams::Validate() const {
  CheckParamFields(MoveBaseParamFields(), *this, "move_base parameter");
  for (auto [value, name] : {std::pair{conservative_reset_dist, "conservative_reset_dist"},
                             {aggressive_reset_dist, "aggressive_reset_dist"},
                             {rotate_sim_granularity, "rotate_sim_granularity"},
                             {rotate_frequency, "rotate_frequency"},
                             {rotate_acc_lim_theta, "rotate_acc_lim_theta"},
                             {rotate_max_vel_theta, "rotate_max_vel_theta"},
                             {rotate_min_in_place_vel_theta, "rotate_min_in_place_vel_theta"},
                             {rotate_yaw_goal_tolerance, "rotate_yaw_goal_tolerance"}}) {
    if (!(value > 0) || !std::isfinite(value))
      throw std::invalid_argument(std::string("move_base parameter ") + name + " must be > 0");
  }
}

}  // namespace barn
