#include "envs/robot/ekf_localizer.h"

#include <algorithm>
#include <cmath>

namespace barn {
namespace {

constexpr int kX = 0, kY = 1, kYaw = 2, kVx = 3, kVy = 4, kVyaw = 5, kAx = 6, kAy = 7;

}  // namespace

EkfLocalizer::EkfLocalizer(const LocalizationParams& params, Pose2 start) : params_(params) {
  state_.setZero();
  state_(kX) = start.x;
  state_(kY) = start.y;
  state_(kYaw) = start.yaw;
  covariance_ = Matrix::Identity() * params_.ekf.initial_variance;
}

void EkfLocalizer::Predict(double dt) {
  const double c = std::cos(state_(kYaw)), s = std::sin(state_(kYaw));
  const double vx = state_(kVx), vy = state_(kVy), ax = state_(kAx), ay = state_(kAy);
  const double half_dt2 = 0.5 * dt * dt;
  // The state transition and its Jacobian.
  Matrix jacobian = Matrix::Identity();
  jacobian(kX, kVx) = c * dt;
  jacobian(kX, kVy) = -s * dt;
  jacobian(kX, kAx) = c * half_dt2;
  jacobian(kX, kAy) = -s * half_dt2;
  jacobian(kX, kYaw) = (-s * vx - c * vy) * dt + (-s * ax - c * ay) * half_dt2;
  jacobian(kY, kVx) = s * dt;
  jacobian(kY, kVy) = c * dt;
  jacobian(kY, kAx) = s * half_dt2;
  jacobian(kY, kAy) = c * half_dt2;
  jacobian(kY, kYaw) = (c * vx - s * vy) * dt + (c * ax - s * ay) * half_dt2;
  jacobian(kYaw, kVyaw) = dt;
  jacobian(kVx, kAx) = dt;
  jacobian(kVy, kAy) = dt;
  state_(kX) += (c * vx - s * vy) * dt + (c * ax - s * ay) * half_dt2;
  state_(kY) += (s * vx + c * vy) * dt + (s * ax + c * ay) * half_dt2;
  state_(kYaw) = WrapAngle(state_(kYaw) + state_(kVyaw) * dt);
  state_(kVx) += ax * dt;
  state_(kVy) += ay * dt;
  const EkfParams& e = params_.ekf;
  Vector noise;
  noise << e.process_noise_x, e.process_noise_y, e.process_noise_yaw, e.process_noise_vx,
      e.process_noise_vy, e.process_noise_vyaw, e.process_noise_ax, e.process_noise_ay;
  covariance_ = jacobian * covariance_ * jacobian.transpose();
  covariance_.diagonal() += dt * noise;
}

template <int kDims>
void EkfLocalizer::Correct(const int (&index)[kDims], const double (&value)[kDims],
                           const double (&variance)[kDims]) {
  Eigen::Matrix<double, kDims, kStates> h = Eigen::Matrix<double, kDims, kStates>::Zero();
  Eigen::Matrix<double, kDims, 1> innovation;
  Eigen::Matrix<double, kDims, kDims> noise = Eigen::Matrix<double, kDims, kDims>::Zero();
  for (int d = 0; d < kDims; ++d) {
    h(d, index[d]) = 1;
    innovation(d) = value[d] - state_(index[d]);
    if (index[d] == kYaw) innovation(d) = WrapAngle(innovation(d));
    noise(d, d) = std::max(std::abs(variance[d]), params_.ekf.min_measurement_variance);
  }
  const Eigen::Matrix<double, kDims, kDims> s = h * covariance_ * h.transpose() + noise;
  const Eigen::Matrix<double, kStates, kDims> gain = covariance_ * h.transpose() * s.inverse();
  state_ += gain * innovation;
  state_(kYaw) = WrapAngle(state_(kYaw));
  // Joseph form, as robot_localization: stays symmetric and positive.
  const Matrix i_kh = Matrix::Identity() - gain * h;
  covariance_ = i_kh * covariance_ * i_kh.transpose() + gain * noise * gain.transpose();
}

void EkfLocalizer::Update(double dt, const OdometryTwist& odometry, const ImuSample& imu) {
  if (dt > 0) Predict(dt);
  const WheelOdometryParams& o = params_.odometry;
  // diff_drive_controller reports no lateral motion: vy = 0, with its variance.
  Correct<3>({kVx, kVy, kVyaw}, {odometry.linear, 0.0, odometry.angular},
             {o.twist_variance_vx, o.twist_variance_vy, o.twist_variance_vyaw});
  const ImuParams& i = params_.imu;
  Correct<2>(
      {kYaw, kVyaw}, {imu.yaw, imu.yaw_rate},
      {i.yaw_gaussian_noise * i.yaw_gaussian_noise, i.rate_gaussian_noise * i.rate_gaussian_noise});
}

}  // namespace barn
