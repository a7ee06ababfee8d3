// From a velocity command to the motion of the robot's body: the diff_drive_controller's
// limits and timeout, wheel speed targets, and the wheel-ground traction of a skid-steer
// base whose turns make the wheels scrub sideways (or an ideal unicycle for tests).
#pragma once

#include "envs/robot/robot_params.h"

namespace barn {

// The body's velocity in the world frame plus its heading; the drive model changes the
// velocity, the physics engine integrates the pose.
struct PlanarBodyVelocity {
  double vx = 0;     // m/s, world frame
  double vy = 0;     // m/s, world frame
  double omega = 0;  // rad/s
};

class DriveModel {
 public:
  explicit DriveModel(const JackalParams& params);

  // A new (v, w) command received at simulated time `time`. Non-finite values are
  // rejected with std::invalid_argument.
  void SetCommand(double linear, double angular, double time);  // m/s, rad/s, s

  // Advances the controller by one step ending at `time` and applies the wheel traction
  // impulses of that step to `body`, whose heading is `yaw`.
  void Step(double time, double dt, double yaw, PlanarBodyVelocity& body);

  // The controller's rate-limited command (what the wheels are driven to follow).
  double limited_linear() const { return limited_linear_; }    // m/s
  double limited_angular() const { return limited_angular_; }  // rad/s
  // Wheel surface speed targets, left and right.
  double left_wheel_speed() const { return left_speed_; }    // m/s
  double right_wheel_speed() const { return right_speed_; }  // m/s

 private:
  void ApplyTraction(double dt, double yaw, PlanarBodyVelocity& body) const;

  JackalParams params_;
  // Derived from params_ once: the traction solve needs them every step.
  double mass_;         // kg
  Point2 com_;          // m, centre of mass in the base frame
  double yaw_inertia_;  // kg m^2 about the centre of mass
  double command_linear_ = 0, command_angular_ = 0;
  double command_time_ = -1e9;  // s; no command yet means the timeout has passed
  double limited_linear_ = 0, limited_angular_ = 0;
  double left_speed_ = 0, right_speed_ = 0;
};

}  // namespace barn
