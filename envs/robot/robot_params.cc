#include "envs/robot/robot_params.h"

#include <cmath>
#include <stdexcept>

#include "common/number_text.h"

namespace barn {
namespace {

void RequirePositive(double value, const char* name) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("robot parameter ") + name +
                                " must be a positive number, got " + NumberText(value));
  }
}

}  // namespace

double JackalParams::Mass() const {
  if (mass_model == MassModel::kLumped) return mass;
  return chassis_mass + 4 * wheel_mass + laser_mass;
}

Point2 JackalParams::CenterOfMass() const {
  if (mass_model == MassModel::kLumped) return {0, 0};
  // The wheels sit symmetrically about the base origin.
  return {(chassis_mass * chassis_com_x + laser_mass * laser_mass_x) / Mass(),
          chassis_mass * chassis_com_y / Mass()};
}

double JackalParams::YawInertia() const {
  if (mass_model == MassModel::kLumped)
    return mass * (chassis_length * chassis_length + chassis_width * chassis_width) / 12.0;
  // Each link's own inertia about its centre plus the parallel-axis term to the whole centre.
  const Point2 c = CenterOfMass();
  auto offset2 = [&](double x, double y) { return (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y); };
  double inertia =
      chassis_mass * (chassis_length * chassis_length + chassis_width * chassis_width) / 12.0 +
      chassis_mass * offset2(chassis_com_x, chassis_com_y);
  for (double x : {wheelbase / 2, -wheelbase / 2}) {
    for (double y : {track / 2, -track / 2}) {
      // A cylinder about an axis across its own (the wheel spins about y).
      inertia += wheel_mass * (3 * wheel_radius * wheel_radius + wheel_width * wheel_width) / 12.0 +
                 wheel_mass * offset2(x, y);
    }
  }
  inertia += laser_mass * (laser_size_x * laser_size_x + laser_size_y * laser_size_y) / 12.0 +
             laser_mass * offset2(laser_mass_x, 0);
  return inertia;
}

void JackalParams::Validate() const {
  RequirePositive(chassis_length, "chassis_length");
  RequirePositive(chassis_width, "chassis_width");
  RequirePositive(wheel_radius, "wheel_radius");
  RequirePositive(wheel_width, "wheel_width");
  RequirePositive(wheelbase, "wheelbase");
  RequirePositive(track, "track");
  RequirePositive(mass, "mass");
  RequirePositive(chassis_mass, "chassis_mass");
  RequirePositive(wheel_mass, "wheel_mass");
  if (!(laser_mass >= 0) || !std::isfinite(laser_mass))
    throw std::invalid_argument("robot parameter laser_mass must be >= 0 kg");
  const Point2 com = CenterOfMass();
  if (!(std::abs(com.x) < wheelbase / 2) || !(std::abs(com.y) < track / 2))
    throw std::invalid_argument("robot parameter: the centre of mass must lie inside the wheels");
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

JackalParams IdealJackalParams() {
  JackalParams params;
  params.mass_model = MassModel::kLumped;
  params.longitudinal_friction = 1.0;
  params.lateral_friction = 1.0;
  return params;
}

}  // namespace barn
