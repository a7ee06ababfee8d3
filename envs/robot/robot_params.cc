#include "envs/robot/robot_params.h"

#include <cmath>
#include <stdexcept>

namespace barn {
namespace {

void RequirePositive(double value, const char* name) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("robot parameter ") + name +
                                " must be a positive number, got " + std::to_string(value));
  }
}

}  // namespace

double JackalParams::YawInertia() const {
  return mass * (chassis_length * chassis_length + chassis_width * chassis_width) / 12.0;
}

void JackalParams::Validate() const {
  RequirePositive(chassis_length, "chassis_length");
  RequirePositive(chassis_width, "chassis_width");
  RequirePositive(wheel_radius, "wheel_radius");
  RequirePositive(wheel_width, "wheel_width");
  RequirePositive(wheelbase, "wheelbase");
  RequirePositive(track, "track");
  RequirePositive(mass, "mass");
  RequirePositive(wheel_separation_multiplier, "wheel_separation_multiplier");
  RequirePositive(max_linear_velocity, "max_linear_velocity");
  RequirePositive(max_linear_acceleration, "max_linear_acceleration");
  RequirePositive(max_angular_velocity, "max_angular_velocity");
  RequirePositive(max_angular_acceleration, "max_angular_acceleration");
  RequirePositive(cmd_vel_timeout, "cmd_vel_timeout");
  RequirePositive(longitudinal_friction, "longitudinal_friction");
  RequirePositive(lateral_friction, "lateral_friction");
  RequirePositive(traction_slip_velocity, "traction_slip_velocity");
  RequirePositive(gravity, "gravity");
  RequirePositive(physics_step, "physics_step");
  if (physics_step > 0.05) {
    throw std::invalid_argument("robot parameter physics_step must be <= 0.05 s, got " +
                                std::to_string(physics_step));
  }
}

JackalParams DefaultJackalParams() { return JackalParams{}; }

}  // namespace barn
