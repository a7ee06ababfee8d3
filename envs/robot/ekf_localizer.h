// robot_localization's EKF as the Jackal runs it (ekf_localization_node, world_frame odom):
// a constant-velocity, constant-acceleration model of the planar state (x, y, yaw and the
// body-frame vx, vy, vyaw, ax, ay; the 15-state filter's other states stay at zero on flat
// ground), predicting with the process noise scaled by dt, corrected by the wheel
// odometry's twist (vx, vy, vyaw) and the IMU's absolute yaw and yaw rate, each with the
// variance its message carries. Its estimate is the odom frame the stack navigates in.
#pragma once

#include <Eigen/Dense>

#include "common/geometry.h"
#include "envs/robot/imu.h"
#include "envs/robot/localization_params.h"
#include "envs/robot/wheel_odometry.h"

namespace barn {

class EkfLocalizer {
 public:
  static constexpr int kStates = 8;  // x, y, yaw, vx, vy, vyaw, ax, ay
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;

  EkfLocalizer(const LocalizationParams& params, Pose2 start);

  // One filter cycle: predict dt seconds ahead, then fuse the odometry and the IMU sample.
  void Update(double dt, const OdometryTwist& odometry, const ImuSample& imu);

  Pose2 pose() const { return {state_(0), state_(1), state_(2)}; }  // odom frame
  double forward_velocity() const { return state_(3); }             // m/s, body frame
  double lateral_velocity() const { return state_(4); }             // m/s
  double yaw_rate() const { return state_(5); }                     // rad/s
  const Matrix& covariance() const { return covariance_; }

 private:
  void Predict(double dt);
  // Fuses the measured components `index` (with their variances) of the state.
  template <int kDims>
  void Correct(const int (&index)[kDims], const double (&value)[kDims],
               const double (&variance)[kDims]);

  LocalizationParams params_;
  Vector state_;
  Matrix covariance_;
};

}  // namespace barn
