#include "envs/planning/teb/failure_detector.h"

#include <cmath>

namespace barn {

void FailureDetector::Update(double linear, double angular, double max_vel_x,
                             double max_vel_x_backwards, double max_vel_theta) {
  const double v = linear >= 0 ? linear / max_vel_x : linear / max_vel_x_backwards;
  samples_.emplace_back(v, angular / max_vel_theta);
  while (samples_.size() > capacity_) samples_.pop_front();
}

bool FailureDetector::IsOscillating(double v_eps, double omega_eps) const {
  if (samples_.empty() || samples_.size() < capacity_ / 2) return false;
  double mean_v = 0, mean_w = 0;
  int sign_changes = 0;
  auto sign = [](double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); };
  for (size_t k = 0; k < samples_.size(); ++k) {
    mean_v += samples_[k].first;
    mean_w += samples_[k].second;
    if (k > 0 && sign(samples_[k].second) != sign(samples_[k - 1].second)) ++sign_changes;
  }
  mean_v /= static_cast<double>(samples_.size());
  mean_w /= static_cast<double>(samples_.size());
  return std::abs(mean_v) < v_eps && std::abs(mean_w) < omega_eps && sign_changes > 1;
}

}  // namespace barn
