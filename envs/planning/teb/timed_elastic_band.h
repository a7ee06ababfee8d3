// The state of a Timed Elastic Band, a timed trajectory whose first and last poses (the robot
// and the local goal) stay fixed in optimisation: its initialisation from a plan, its
// auto-resize rule and its warm start.
#pragma once

#include <vector>

#include "common/geometry.h"
#include "envs/planning/teb/teb_params.h"
#include "envs/planning/timed_trajectory.h"

namespace barn {

struct TimedElasticBand : TimedTrajectory {
  // Poses from `start` through the plan points (heading toward the next point) to `goal`;
  // dT = max(distance / max_vel_x, |turn| / max_vel_theta); at least min_samples poses
  // (released: initTrajectoryToGoal, padded with successive midpoints toward the goal).
  void InitFromPlan(const Pose2& start, const std::vector<Point2>& plan, const Pose2& goal,
                    const TebParams& params);
  // Splits intervals longer than dt_ref + dt_hysteresis and merges those shorter than
  // dt_ref - dt_hysteresis (released: autoResize's one sweep, as optimizeTEB calls it
  // without dynamic obstacles).
  void AutoResize(const TebParams& params);
  // Warm start: drops poses behind the new start (those before the closest one within
  // the first few), then overwrites the start and goal poses (released: updateAndPruneTEB).
  void UpdateAndPrune(const Pose2& start, const Pose2& goal, const TebParams& params);
};

}  // namespace barn
