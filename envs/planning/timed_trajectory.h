// A timed trajectory, the planners' common output: poses s_0..s_{n-1} and the time
// differences dT_i between s_i and s_{i+1}. TEB's band is one (teb/timed_elastic_band.h),
// DWA's chosen rollout becomes one; the controller samples it, the faces observe it and the
// renderer draws it.
#pragma once

#include <vector>

#include "common/geometry.h"

namespace barn {

struct TimedTrajectory {
  std::vector<Pose2> poses;  // s_0 = robot
  std::vector<double> dts;   // s, size poses.size() - 1

  int size() const { return static_cast<int>(poses.size()); }
  bool empty() const { return poses.empty(); }
  double TotalTime() const;  // s
  // Index of the pose closest to `point` among the first `search_limit` poses.
  int ClosestPose(Point2 point, int search_limit) const;
  // The pose at time `t` after the start, by linear interpolation along the trajectory
  // (clamped to the ends).
  Pose2 PoseAtTime(double t) const;
};

}  // namespace barn
