// The state of a Timed Elastic Band: poses s_0..s_{n-1} and the time differences dT_i
// between s_i and s_{i+1}; its initialisation from a plan and its auto-resize rule.
#pragma once

#include <vector>

#include "common/geometry.h"
#include "envs/planning/teb_params.h"

namespace barn {

struct TimedElasticBand {
  std::vector<Pose2> poses;  // s_0 = robot, s_{n-1} = local goal (both fixed in optimisation)
  std::vector<double> dts;   // s, size poses.size() - 1

  int size() const { return static_cast<int>(poses.size()); }
  bool empty() const { return poses.empty(); }
  double TotalTime() const;  // s

  // Poses from `start` through the plan points (heading toward the next point) to `goal`;
  // dT = max(distance / max_vel_x, |turn| / max_vel_theta); at least min_samples poses.
  void InitFromPlan(const Pose2& start, const std::vector<Point2>& plan, const Pose2& goal,
                    const TebParams& params);
  // Splits intervals longer than dt_ref + dt_hysteresis and merges those shorter than
  // dt_ref - dt_hysteresis, repeating until nothing changes (bounded).
  void AutoResize(const TebParams& params);
  // Index of the pose closest to `point` among the first `search_limit` poses.
  int ClosestPose(Point2 point, int search_limit) const;
  // Warm start: drops poses behind the new start (those before the closest one within
  // the first few), then overwrites the start and goal poses.
  void UpdateAndPrune(const Pose2& start, const Pose2& goal, int min_samples);
  // The pose at time `t` after the start, by linear interpolation along the band
  // (clamped to the ends).
  Pose2 PoseAtTime(double t) const;
};

}  // namespace barn
