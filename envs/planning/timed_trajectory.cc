#include "envs/planning/timed_trajectory.h"

#include <algorithm>
#include <cmath>

namespace barn {

double TimedTrajectory::TotalTime() const {
  double total = 0;
  for (double dt : dts) total += dt;
  return total;
}

int TimedTrajectory::ClosestPose(Point2 point, int search_limit) const {
  int best = 0;
  double best_distance = 1e300;
  for (int i = 0; i < std::min(size(), search_limit); ++i) {
    const double d = std::hypot(poses[i].x - point.x, poses[i].y - point.y);
    if (d < best_distance) best_distance = d, best = i;
  }
  return best;
}

Pose2 TimedTrajectory::PoseAtTime(double t) const {
  if (empty()) return {};
  double elapsed = 0;
  for (size_t i = 0; i < dts.size(); ++i) {
    if (t <= elapsed + dts[i]) {
      const double s = dts[i] > 0 ? std::clamp((t - elapsed) / dts[i], 0.0, 1.0) : 0.0;
      const Pose2& a = poses[i];
      const Pose2& b = poses[i + 1];
      return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
              WrapAngle(a.yaw + s * WrapAngle(b.yaw - a.yaw))};
    }
    elapsed += dts[i];
  }
  return poses.back();
}

}  // namespace barn
