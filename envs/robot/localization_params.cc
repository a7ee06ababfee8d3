#include "envs/robot/localization_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace barn {

void LocalizationParams::Validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("localisation parameter " + what);
  };
  require(odometry.velocity_rolling_window_size >= 1, "velocity_rolling_window_size must be >= 1");
  require(odometry.controller_update_period > 0, "controller_update_period must be > 0 s");
  require(odometry.publish_rate > 0, "odometry publish_rate must be > 0 Hz");
  for (double v :
       {odometry.twist_variance_vx, odometry.twist_variance_vy, odometry.twist_variance_vyaw,
        imu.rate_gaussian_noise, imu.rate_drift, imu.rate_drift_frequency, imu.yaw_gaussian_noise,
        imu.yaw_drift, ekf.process_noise_x, ekf.process_noise_y, ekf.process_noise_yaw,
        ekf.process_noise_vx, ekf.process_noise_vy, ekf.process_noise_vyaw, ekf.process_noise_ax,
        ekf.process_noise_ay}) {
    require(std::isfinite(v) && v >= 0, "variances, noises and drifts must be >= 0");
  }
  require(imu.update_rate > 0, "IMU update_rate must be > 0 Hz");
  require(ekf.frequency > 0, "EKF frequency must be > 0 Hz");
  require(ekf.initial_variance > 0 && ekf.min_measurement_variance > 0,
          "EKF variances must be > 0");
}

}  // namespace barn
