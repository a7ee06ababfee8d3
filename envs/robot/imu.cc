#include "envs/robot/imu.h"

#include <cmath>

#include "common/geometry.h"

namespace barn {

Imu::Imu(const ImuParams& params, uint64_t seed, double start_yaw)
    : params_(params), random_(seed), last_yaw_(start_yaw) {
  rate_bias_ = params_.rate_drift * random_.Normal();
  yaw_bias_ = params_.yaw_drift * random_.Normal();
}

ImuSample Imu::Sample(double yaw, double dt) {
  // Gauss-Markov drift: decays with the drift frequency, driven to keep its variance.
  auto drift = [&](double bias, double sigma) {
    const double f = params_.rate_drift_frequency;
    return std::exp(-dt * f) * bias + dt * std::sqrt(2 * f) * sigma * random_.Normal();
  };
  rate_bias_ = drift(rate_bias_, params_.rate_drift);
  yaw_bias_ = drift(yaw_bias_, params_.yaw_drift);
  ImuSample sample;
  const double true_rate = dt > 0 ? WrapAngle(yaw - last_yaw_) / dt : 0.0;
  sample.yaw_rate = true_rate + rate_bias_ + params_.rate_gaussian_noise * random_.Normal();
  sample.yaw = WrapAngle(yaw + yaw_bias_ + params_.yaw_gaussian_noise * random_.Normal());
  last_yaw_ = yaw;
  return sample;
}

}  // namespace barn
