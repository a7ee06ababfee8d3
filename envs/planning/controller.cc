#include "envs/planning/controller.h"

#include <cmath>

namespace barn {

void SampleTrajectoryVelocity(const TimedTrajectory& trajectory, double t, double* linear,
                              double* angular) {
  *linear = 0;
  *angular = 0;
  double elapsed = 0;
  for (size_t i = 0; i < trajectory.dts.size(); ++i) {
    if (t < elapsed + trajectory.dts[i]) {
      const Pose2& a = trajectory.poses[i];
      const Pose2& b = trajectory.poses[i + 1];
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double direction = dx * std::cos(a.yaw) + dy * std::sin(a.yaw) >= 0 ? 1.0 : -1.0;
      *linear = direction * std::hypot(dx, dy) / trajectory.dts[i];
      *angular = WrapAngle(b.yaw - a.yaw) / trajectory.dts[i];
      return;
    }
    elapsed += trajectory.dts[i];
  }
}

}  // namespace barn
