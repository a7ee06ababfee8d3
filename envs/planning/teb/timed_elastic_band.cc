#include "envs/planning/teb/timed_elastic_band.h"

#include <algorithm>
#include <cmath>

namespace barn {

void TimedElasticBand::InitFromPlan(const Pose2& start, const std::vector<Point2>& plan,
                                    const Pose2& goal, const TebParams& params) {
  poses.clear();
  dts.clear();
  poses.push_back(start);
  // Intermediate plan points (the first and last plan points are the start and goal).
  for (size_t i = 1; i + 1 < plan.size(); ++i) {
    const Point2 next = plan[i + 1];
    poses.push_back({plan[i].x, plan[i].y, std::atan2(next.y - plan[i].y, next.x - plan[i].x)});
  }
  poses.push_back(goal);
  // Pad to min_samples by inserting midpoints into the longest segment.
  while (static_cast<int>(poses.size()) < std::max(2, params.min_samples)) {
    size_t longest = 0;
    double best = -1;
    for (size_t i = 0; i + 1 < poses.size(); ++i) {
      const double d = std::hypot(poses[i + 1].x - poses[i].x, poses[i + 1].y - poses[i].y);
      if (d > best) best = d, longest = i;
    }
    const Pose2& a = poses[longest];
    const Pose2& b = poses[longest + 1];
    const Pose2 mid{(a.x + b.x) / 2, (a.y + b.y) / 2,
                    WrapAngle(a.yaw + WrapAngle(b.yaw - a.yaw) / 2)};
    poses.insert(poses.begin() + static_cast<long>(longest) + 1, mid);
  }
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const double distance = std::hypot(poses[i + 1].x - poses[i].x, poses[i + 1].y - poses[i].y);
    const double turn = std::abs(WrapAngle(poses[i + 1].yaw - poses[i].yaw));
    dts.push_back(std::max({distance / params.max_vel_x, turn / params.max_vel_theta, 1e-3}));
  }
}

void TimedElasticBand::AutoResize(const TebParams& params) {
  bool modified = true;
  for (int repetition = 0; repetition < 100 && modified; ++repetition) {
    modified = false;
    for (int i = 0; i < static_cast<int>(dts.size()); ++i) {
      if (dts[i] > params.dt_ref + params.dt_hysteresis && size() < params.max_samples) {
        if (dts[i] > 2 * params.dt_ref) {
          // Insert the mean pose and halve the interval.
          const Pose2& a = poses[i];
          const Pose2& b = poses[i + 1];
          const Pose2 mid{(a.x + b.x) / 2, (a.y + b.y) / 2,
                          WrapAngle(a.yaw + WrapAngle(b.yaw - a.yaw) / 2)};
          const double half = dts[i] / 2;
          dts[i] = half;
          poses.insert(poses.begin() + i + 1, mid);
          dts.insert(dts.begin() + i + 1, half);
          ++i;  // skip the new interval in this pass
        } else if (i + 1 < static_cast<int>(dts.size())) {
          // Move the excess to the next interval.
          dts[i + 1] += dts[i] - params.dt_ref;
          dts[i] = params.dt_ref;
        }
        modified = true;
      } else if (dts[i] < params.dt_ref - params.dt_hysteresis && size() > params.min_samples) {
        if (i + 1 < static_cast<int>(dts.size())) {
          // Merge with the next interval: delete pose i + 1.
          dts[i + 1] += dts[i];
          dts.erase(dts.begin() + i);
          poses.erase(poses.begin() + i + 1);
        } else if (i > 0) {
          // The last interval: merge into the one before, deleting pose i.
          dts[i - 1] += dts[i];
          dts.erase(dts.begin() + i);
          poses.erase(poses.begin() + i);
        } else {
          continue;
        }
        modified = true;
      }
    }
  }
}

void TimedElasticBand::UpdateAndPrune(const Pose2& start, const Pose2& goal, int min_samples) {
  if (empty()) return;
  // Find the closest pose among the first ten; everything before it is behind the robot.
  const int closest = ClosestPose({start.x, start.y}, 10);
  const int removable = std::max(0, std::min(closest, size() - std::max(2, min_samples)));
  if (removable > 0) {
    poses.erase(poses.begin(), poses.begin() + removable);
    dts.erase(dts.begin(), dts.begin() + removable);
  }
  poses.front() = start;
  poses.back() = goal;
}
}  // namespace barn
