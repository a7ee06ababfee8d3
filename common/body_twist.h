// The robot's velocity in its own frame: what the physics reports, odometry and the EKF
// estimate, and the planners and controllers read.
#pragma once

namespace barn {

struct BodyTwist {
  double forward = 0;   // m/s
  double lateral = 0;   // m/s, +left (non-zero means the wheels are scrubbing sideways)
  double yaw_rate = 0;  // rad/s
};

}  // namespace barn
