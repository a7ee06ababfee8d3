// diff_drive_controller's odometry as the Jackal publishes it: integrated from the wheels'
// joint motion, which the ideal velocity motors of gazebo_ros_control keep equal to the
// commanded wheel speeds whatever the ground does. Linear motion is the mean of the two
// sides, turning their difference over the multiplied separation (the 1.5 multiplier), so
// the odometry reports the commanded motion and drifts from the true one exactly by the
// slip of the tyres. The twist is a rolling mean over the controller's last updates.
#pragma once

#include <deque>

#include "common/geometry.h"
#include "envs/robot/localization_params.h"
#include "envs/robot/robot_params.h"

namespace barn {

struct OdometryTwist {
  double linear = 0;   // m/s, forward
  double angular = 0;  // rad/s
};

class WheelOdometry {
 public:
  WheelOdometry(const JackalParams& robot, const WheelOdometryParams& params, Pose2 start);

  // The wheels turned at these surface speeds (m/s, left and right) for dt seconds.
  void Update(double left_speed, double right_speed, double dt);

  const Pose2& pose() const { return pose_; }  // exact-arc integration, as the controller's
  OdometryTwist twist() const;                 // the rolling mean

 private:
  double separation_;  // m, track x multiplier
  int window_;         // samples of the rolling mean
  Pose2 pose_;
  std::deque<OdometryTwist> samples_;
};

}  // namespace barn
