#include "envs/planning/dwa/dwa_params.h"

#include <cmath>

namespace barn {

const std::vector<ParamField<DwaParams>>& DwaParamFields() {
  using P = DwaParams;
  static const std::vector<ParamField<DwaParams>> fields = {
      {"max_vel_x", "m/s", 0.0, 20.0, "maximum forward velocity", &P::max_vel_x},
      {"min_vel_x", "m/s", 0.0, 20.0, "minimum forward velocity sampled", &P::min_vel_x},
      {"max_vel_theta", "rad/s", 0.0, 20.0, "maximum angular velocity", &P::max_vel_theta},
      {"min_vel_theta", "rad/s", -20.0, 0.0, "minimum (most negative) angular velocity",
       &P::min_vel_theta},
      {"min_in_place_vel_theta", "rad/s", 0.0, 20.0, "slowest in-place rotation",
       &P::min_in_place_vel_theta},
      {"acc_lim_x", "m/s^2", 0.0, 20.0, "linear acceleration limit", &P::acc_lim_x},
      {"acc_lim_theta", "rad/s^2", 0.0, 20.0, "angular acceleration limit", &P::acc_lim_theta},
      {"acc_lim_y", "m/s^2", 0.0, 20.0, "decay of the measured sideways velocity", &P::acc_lim_y},
      {"escape_vel", "m/s", -2.0, 2.0, "back-up velocity when nothing is valid", &P::escape_vel},
      {"sim_time", "s", 0.01, 10.0, "how long each trajectory is simulated", &P::sim_time},
      {"sim_granularity", "m", 0.001, 5.0, "distance between the poses checked",
       &P::sim_granularity},
      {"angular_sim_granularity", "rad", 0.001, M_PI / 2, "rotation between the poses checked",
       &P::angular_sim_granularity},
      {"vx_samples", "1", 1, 300, "forward velocities sampled", &P::vx_samples},
      {"vtheta_samples", "1", 1, 300, "angular velocities sampled", &P::vtheta_samples},
      {"path_distance_bias", "1", 0.0, 5.0, "weight of the distance to the global plan",
       &P::path_distance_bias},
      {"goal_distance_bias", "1", 0.0, 5.0, "weight of the distance to the local goal",
       &P::goal_distance_bias},
      {"occdist_scale", "1", 0.0, 5.0, "weight of the highest costmap cost along a trajectory",
       &P::occdist_scale},
      {"meter_scoring", "0/1", 0, 1, "distance biases per metre (else per cell)",
       &P::meter_scoring},
      {"heading_lookahead", "m", 0.0, 5.0, "look-ahead that ranks in-place rotations",
       &P::heading_lookahead},
      {"dwa", "0/1", 0, 1, "dynamic window over one control period (else over sim_time)", &P::dwa},
      {"oscillation_reset_dist", "m", 0.0, 5.0, "travel that resets the oscillation flags",
       &P::oscillation_reset_dist},
      {"escape_reset_dist", "m", 0.0, 5.0, "travel that ends an escape", &P::escape_reset_dist},
      {"escape_reset_theta", "rad", 0.0, 5.0, "rotation that ends an escape",
       &P::escape_reset_theta},
      {"xy_goal_tolerance", "m", 0.0, 5.0, "distance at which the goal position is reached",
       &P::xy_goal_tolerance},
      {"yaw_goal_tolerance", "rad", 0.0, M_PI, "heading error at which the goal is reached",
       &P::yaw_goal_tolerance},
      {"latch_xy_goal_tolerance", "0/1", 0, 1, "once in position, only rotate",
       &P::latch_xy_goal_tolerance},
      {"prune_plan", "0/1", 0, 1, "drop the plan points more than 1 m behind the robot",
       &P::prune_plan},
  };
  return fields;
}

void DwaParams::Validate() const { CheckParamFields(DwaParamFields(), *this, "DWA parameter"); }

}  // namespace barn
