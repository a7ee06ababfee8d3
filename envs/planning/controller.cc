#include "envs/planning/controller.h"

#include <cmath>

namespace barn {

void SampleBandVelocity(const TimedElasticBand& band, double t, double* linear, double* angular) {
  *linear = 0;
  *angular = 0;
  double elapsed = 0;
  for (size_t i = 0; i < band.dts.size(); ++i) {
    if (t < elapsed + band.dts[i]) {
      const Pose2& a = band.poses[i];
      const Pose2& b = band.poses[i + 1];
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double direction = dx * std::cos(a.yaw) + dy * std::sin(a.yaw) >= 0 ? 1.0 : -1.0;
      *linear = direction * std::hypot(dx, dy) / band.dts[i];
      *angular = WrapAngle(b.yaw - a.yaw) / band.dts[i];
      return;
    }
    elapsed += band.dts[i];
  }
}

}  // namespace barn
