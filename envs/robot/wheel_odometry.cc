#include "envs/robot/wheel_odometry.h"

#include <algorithm>
#include <cmath>

namespace barn {

WheelOdometry::WheelOdometry(const JackalParams& robot, const WheelOdometryParams& params,
                             Pose2 start)
    : separation_(robot.track * robot.wheel_separation_multiplier), pose_(start) {
  // The window is a number of controller updates; at this simulation's step it covers
  // the same time (10 updates of 1 ms = 10 ms: 2 steps of 5 ms).
  window_ = std::max(
      1, static_cast<int>(std::lround(params.velocity_rolling_window_size *
                                      params.controller_update_period / robot.physics_step)));
}

void WheelOdometry::Update(double left_speed, double right_speed, double dt) {
  const double linear = (left_speed + right_speed) / 2;
  const double angular = (right_speed - left_speed) / separation_;
  // Exact arc, or the midpoint rule when nearly straight (the controller's integrateExact).
  const double distance = linear * dt, turn = angular * dt;
  if (std::abs(turn) < 1e-6) {
    const double mid = pose_.yaw + turn / 2;
    pose_.x += distance * std::cos(mid);
    pose_.y += distance * std::sin(mid);
  } else {
    const double radius = distance / turn, start_yaw = pose_.yaw;
    pose_.x += radius * (std::sin(start_yaw + turn) - std::sin(start_yaw));
    pose_.y -= radius * (std::cos(start_yaw + turn) - std::cos(start_yaw));
  }
  pose_.yaw = WrapAngle(pose_.yaw + turn);
  samples_.push_back({linear, angular});
  if (static_cast<int>(samples_.size()) > window_) samples_.pop_front();
}

OdometryTwist WheelOdometry::twist() const {
  if (samples_.empty()) return {};
  const double n = static_cast<double>(samples_.size());
  // Recomputed from the window (not the running sum) so rounding does not accumulate.
  OdometryTwist mean;
  for (const OdometryTwist& s : samples_) mean.linear += s.linear, mean.angular += s.angular;
  mean.linear /= n;
  mean.angular /= n;
  return mean;
}

}  // namespace barn
