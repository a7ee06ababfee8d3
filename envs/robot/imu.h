// The Jackal's IMU in Gazebo (hector_gazebo_plugins' gazebo_ros_imu with jackal.gazebo's
// settings): the orientation is the link's true world orientation (its yaw error model is
// unset, so the yaw is exact), the angular rate is the rotation since the last sample over
// the sample interval, plus a slowly drifting bias (first-order Gauss-Markov, started from
// N(0, rate_drift)) and white noise.
#pragma once

#include "common/random.h"
#include "envs/robot/localization_params.h"

namespace barn {

struct ImuSample {
  double yaw = 0;       // rad, absolute (world frame)
  double yaw_rate = 0;  // rad/s
};

class Imu {
 public:
  // `seed` draws the bias and the noise (a generator of its own, so that the other noise
  // streams of an episode do not depend on whether the IMU runs).
  Imu(const ImuParams& params, uint64_t seed, double start_yaw);

  // A sample at the true yaw `yaw`, `dt` seconds after the previous one.
  ImuSample Sample(double yaw, double dt);

  double rate_bias() const { return rate_bias_; }  // rad/s, the current drift

 private:
  ImuParams params_;
  Random random_;
  double rate_bias_ = 0;
  double yaw_bias_ = 0;
  double last_yaw_;
};

}  // namespace barn
