#include "envs/planning/teb/timed_elastic_band.h"

#include <algorithm>
#include <cmath>

namespace barn {
namespace {

// PoseSE2::average: the midpoint, its heading the mean of the unit vectors' angles (0 when
// they cancel).
Pose2 AveragePose(const Pose2& a, const Pose2& b) {
  const double x = std::cos(a.yaw) + std::cos(b.yaw), y = std::sin(a.yaw) + std::sin(b.yaw);
  return {(a.x + b.x) / 2, (a.y + b.y) / 2, x == 0 && y == 0 ? 0.0 : std::atan2(y, x)};
}

// estimateDeltaT: the time at the velocity limits, the larger of moving and turning.
double EstimateDeltaT(const Pose2& from, const Pose2& to, const TebParams& params) {
  double dt = 0.1;
  if (params.max_vel_x > 0) dt = std::hypot(to.x - from.x, to.y - from.y) / params.max_vel_x;
  if (params.max_vel_theta > 0)
    dt = std::max(dt, std::abs(WrapAngle(to.yaw - from.yaw)) / params.max_vel_theta);
  return dt;
}

// The released planner's rules (teb_local_planner 0.8.4 timed_elastic_band.cpp).
void ReleasedInitFromPlan(const Pose2& start, const std::vector<Point2>& plan, const Pose2& goal,
                          const TebParams& params, TimedElasticBand* band) {
  band->poses = {start};
  band->dts.clear();
  auto add = [&](const Pose2& pose) {
    band->dts.push_back(EstimateDeltaT(band->poses.back(), pose, params));
    band->poses.push_back(pose);
  };
  for (size_t i = 1; i + 1 < plan.size(); ++i) {
    const Point2 next = plan[i + 1];
    add({plan[i].x, plan[i].y, std::atan2(next.y - plan[i].y, next.x - plan[i].x)});
  }
  // Fewer than min_samples: midpoints between the last pose and the goal, then the goal.
  while (static_cast<int>(band->poses.size()) < params.min_samples - 1)
    add(AveragePose(band->poses.back(), goal));
  add(goal);
}

void ReleasedAutoResize(const TebParams& params, TimedElasticBand* band) {
  std::vector<double>& dts = band->dts;
  std::vector<Pose2>& poses = band->poses;
  for (int i = 0; i < static_cast<int>(dts.size()); ++i) {
    const int intervals = static_cast<int>(dts.size());
    if (dts[i] > params.dt_ref + params.dt_hysteresis && intervals < params.max_samples) {
      // Halve the interval around the mean pose; the loop goes on with the second half.
      const double half = dts[i] / 2;
      dts[i] = half;
      poses.insert(poses.begin() + i + 1, AveragePose(poses[i], poses[i + 1]));
      dts.insert(dts.begin() + i + 1, half);
    } else if (dts[i] < params.dt_ref - params.dt_hysteresis && intervals > params.min_samples) {
      if (i < intervals - 1) {
        dts[i + 1] += dts[i];
        dts.erase(dts.begin() + i);
        poses.erase(poses.begin() + i + 1);
      } else {  // the last interval goes into the one before; the goal stays
        dts[i - 1] += dts[i];
        dts.erase(dts.begin() + i);
        poses.erase(poses.begin() + i);
      }
    }
  }
}

void ReleasedUpdateAndPrune(const Pose2& start, const Pose2& goal, int min_samples,
                            TimedElasticBand* band) {
  // The nearest pose to the new start among the next few, the scan stopping as soon as the
  // distance stops falling; the poses before it (not pose 0, which the start overwrites)
  // go with the time steps after pose 0.
  double nearest = std::hypot(start.x - band->poses[0].x, start.y - band->poses[0].y);
  const int lookahead = std::min(band->size() - min_samples, 10);
  int nearest_index = 0;
  for (int i = 1; i <= lookahead; ++i) {
    const double d = std::hypot(start.x - band->poses[i].x, start.y - band->poses[i].y);
    if (!(d < nearest)) break;
    nearest = d;
    nearest_index = i;
  }
  if (nearest_index > 0) {
    band->poses.erase(band->poses.begin() + 1, band->poses.begin() + 1 + nearest_index);
    band->dts.erase(band->dts.begin() + 1, band->dts.begin() + 1 + nearest_index);
  }
  band->poses.front() = start;
  band->poses.back() = goal;
}

}  // namespace

void TimedElasticBand::InitFromPlan(const Pose2& start, const std::vector<Point2>& plan,
                                    const Pose2& goal, const TebParams& params) {
  if (params.released) {
    ReleasedInitFromPlan(start, plan, goal, params, this);
    return;
  }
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
  if (params.released) {
    ReleasedAutoResize(params, this);
    return;
  }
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

void TimedElasticBand::UpdateAndPrune(const Pose2& start, const Pose2& goal,
                                      const TebParams& params) {
  if (empty()) return;
  if (params.released) {
    ReleasedUpdateAndPrune(start, goal, params.min_samples, this);
    return;
  }
  const int min_samples = params.min_samples;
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
