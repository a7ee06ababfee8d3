// teb_local_planner's FailureDetector: a window of the last commands, normalised by the
// velocity limits, that calls the robot oscillating when it neither drives nor turns on
// average and its turning changes sign more than once (docs/reference/move_base.md).
#pragma once

#include <cstddef>
#include <deque>
#include <utility>

namespace barn {

class FailureDetector {
 public:
  explicit FailureDetector(size_t capacity) : capacity_(capacity) {}

  // A command (m/s, rad/s) with the limits it is normalised by.
  void Update(double linear, double angular, double max_vel_x, double max_vel_x_backwards,
              double max_vel_theta);
  // Oscillating iff the window is at least half full, |mean v| < v_eps, |mean omega| <
  // omega_eps and omega changed sign more than once (a change to or from 0 counts).
  bool IsOscillating(double v_eps, double omega_eps) const;
  size_t size() const { return samples_.size(); }

 private:
  size_t capacity_;
  std::deque<std::pair<double, double>> samples_;
};

}  // namespace barn
