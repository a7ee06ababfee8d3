#include "envs/planning/move_base/recovery_behaviors.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {

bool ClearCostmapRecovery(Costmap& costmap, const Pose2& robot, double reset_distance,
                          bool layer_matches) {
  if (!layer_matches) return false;
  const double half = reset_distance / 2;
  return costmap.ClearLethalOutside({robot.x - half, robot.y - half},
                                    {robot.x + half, robot.y + half}) > 0;
}

RotateRecovery::RotateRecovery(const MoveBaseParams& params, const Footprint& footprint,
                               double start_yaw, bool previous_heading_ends)
    : params_(params),
      footprint_(footprint),
      start_yaw_(start_yaw),
      previous_heading_ends_(previous_heading_ends),
      last_heading_(start_yaw) {}

bool RotateRecovery::Tick(const Pose2& pose, const Costmap& costmap, double* angular) {
  const double current = pose.yaw;
  const double tolerance = params_.rotate_yaw_goal_tolerance;
  const double tested = previous_heading_ends_ ? last_heading_ : current;
  if (got_180_ && std::abs(WrapAngle(start_yaw_ - tested)) <= tolerance) return false;
  last_heading_ = current;
  double left;
  if (!got_180_) {
    const double to_180 = std::abs(WrapAngle(start_yaw_ + M_PI - current));
    left = M_PI + to_180;
    if (to_180 < tolerance) got_180_ = true;
  } else {
    left = std::abs(WrapAngle(start_yaw_ - current));
  }
  for (double turned = 0; turned < left; turned += params_.rotate_sim_granularity) {
    if (FootprintCost(costmap, {pose.x, pose.y, current + turned}, footprint_) < 0) {
      gave_up_ =
          true;  // "Rotate recovery can't rotate in place because there is a potential collision"
      return false;
    }
  }
  *angular = std::clamp(std::sqrt(2 * params_.rotate_acc_lim_theta * left),
                        params_.rotate_min_in_place_vel_theta, params_.rotate_max_vel_theta);
  return true;
}

}  // namespace barn
