#include "envs/robot/drive_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barn {
namespace {

double Clamp(double value, double limit) { return std::clamp(value, -limit, limit); }

// Moves `current` toward `target` by at most `max_change`.
double RateLimit(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}

}  // namespace

DriveModel::DriveModel(const JackalParams& params) : params_(params) {
  params_.Validate();
  mass_ = params_.Mass();
  com_ = params_.CenterOfMass();
  yaw_inertia_ = params_.YawInertia();
}

void DriveModel::SetCommand(double linear, double angular, double time) {
  if (!std::isfinite(linear) || !std::isfinite(angular)) {
    throw std::invalid_argument("velocity command must be finite, got (" + std::to_string(linear) +
                                ", " + std::to_string(angular) + ")");
  }
  command_linear_ = linear;
  command_angular_ = angular;
  command_time_ = time;
}

void DriveModel::Step(double time, double dt, double yaw, PlanarBodyVelocity& body) {
  // diff_drive_controller: a stale command means stop; then velocity and acceleration limits.
  const bool stale = time - command_time_ > params_.cmd_vel_timeout;
  const double target_linear = stale ? 0.0 : Clamp(command_linear_, params_.max_linear_velocity);
  const double target_angular = stale ? 0.0 : Clamp(command_angular_, params_.max_angular_velocity);
  limited_linear_ = RateLimit(limited_linear_, target_linear, params_.max_linear_acceleration * dt);
  limited_angular_ =
      RateLimit(limited_angular_, target_angular, params_.max_angular_acceleration * dt);

  const double separation = params_.track * params_.wheel_separation_multiplier;
  left_speed_ = limited_linear_ - limited_angular_ * separation / 2;
  right_speed_ = limited_linear_ + limited_angular_ * separation / 2;

  if (params_.drive == DriveKind::kIdealUnicycle) {
    body.vx = limited_linear_ * std::cos(yaw);
    body.vy = limited_linear_ * std::sin(yaw);
    body.omega = limited_angular_;
    // The base follows the command; the centre of mass, off the base, moves with
    // omega x (centre of mass - base) on top.
    const Point2 com = com_;
    if (com.x != 0 || com.y != 0) {
      const double rx = std::cos(yaw) * com.x - std::sin(yaw) * com.y;
      const double ry = std::sin(yaw) * com.x + std::cos(yaw) * com.y;
      body.vx -= body.omega * ry;
      body.vy += body.omega * rx;
    }
    return;
  }
  ApplyTraction(dt, yaw, body);
}

// Each wheel's contact patch slides with the body velocity at that point minus the wheel's
// surface speed, and feels regularised Coulomb friction against that slip: magnitude
// (mu_long, mu_lat) x normal load once the slip exceeds traction_slip_velocity, fading
// linearly below it so that rolling is smooth. A skid-steer turn is kinematically
// incompatible with four fixed wheels, so in a turn the wheels keep sliding at full
// friction, and the yaw rate is the torque balance of those forces: the reason the
// controller widens the track by the separation multiplier.
//
// The step is linearly implicit: the friction of wheel k is written F_k = -D_k s_k(x') with
// D_k = N diag(mu_long, mu_lat) / max(|s_k|, v_eps) taken from the current slip and s_k(x')
// the slip at the new body velocity x' = (u, v, omega); then
//   (M + dt sum_k A_k^T D_k A_k) x' = M x + dt sum_k A_k^T D_k w_k,
// with A_k mapping x to the patch velocity and w_k the wheel surface velocity. It is stable
// at any step (the stiff low-slip region is damped implicitly), treats all wheels at once
// so left and right stay exactly symmetric, and is Coulomb friction while the wheels slide.
void DriveModel::ApplyTraction(double dt, double yaw, PlanarBodyVelocity& body) const {
  const double mass = mass_;
  const double c = std::cos(yaw), s = std::sin(yaw);
  // Body-frame velocity of the centre of mass: forward, left, yaw rate.
  const Eigen::Vector3d x(c * body.vx + s * body.vy, -s * body.vx + c * body.vy, body.omega);

  const double half_base = params_.wheelbase / 2, half_track = params_.track / 2;
  // Wheel contact points relative to the centre of mass.
  const Point2 com = com_;
  const double wheel_x[4] = {half_base - com.x, -half_base - com.x, half_base - com.x,
                             -half_base - com.x};
  const double wheel_y[4] = {half_track - com.y, half_track - com.y, -half_track - com.y,
                             -half_track - com.y};
  const double wheel_speed[4] = {left_speed_, left_speed_, right_speed_, right_speed_};
  // Normal loads of four equally stiff wheels carrying the weight at the centre of mass:
  // m g / 4 (1 + x_c x_k / a^2 + y_c y_k / b^2), which balances force and both moments.
  const double corner_x[4] = {half_base, -half_base, half_base, -half_base};
  const double corner_y[4] = {half_track, half_track, -half_track, -half_track};

  Eigen::Matrix3d lhs = Eigen::Vector3d(mass, mass, yaw_inertia_).asDiagonal();
  Eigen::Vector3d rhs = lhs * x;
  for (int k = 0; k < 4; ++k) {
    const double normal_load = mass * params_.gravity / 4.0 *
                               (1.0 + com.x * corner_x[k] / (half_base * half_base) +
                                com.y * corner_y[k] / (half_track * half_track));  // N
    Eigen::Matrix<double, 2, 3> a;
    a << 1, 0, -wheel_y[k],  // patch velocity along the wheel: u - omega * y
        0, 1, wheel_x[k];    // across the wheel: v + omega * x
    const Eigen::Vector2d wheel(wheel_speed[k], 0);
    const Eigen::Vector2d slip = a * x - wheel;
    const double scale = normal_load / std::max(slip.norm(), params_.traction_slip_velocity);
    const Eigen::Vector2d damping(params_.longitudinal_friction * scale,
                                  params_.lateral_friction * scale);
    const Eigen::Matrix<double, 3, 2> a_t_d = a.transpose() * damping.asDiagonal();
    lhs += dt * a_t_d * a;
    rhs += dt * a_t_d * wheel;
  }
  const Eigen::Vector3d next = lhs.ldlt().solve(rhs);
  body.vx = c * next(0) - s * next(1);
  body.vy = s * next(0) + c * next(1);
  body.omega = next(2);
}

}  // namespace barn
