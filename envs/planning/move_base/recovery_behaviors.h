// move_base's default recovery behaviours as BARN's stack runs them
// (clear_costmap_recovery, rotate_recovery: docs/reference/move_base.md).
#pragma once

#include "common/geometry.h"
#include "envs/planning/costmap/footprint.h"
#include "envs/planning/move_base/move_base_params.h"

namespace barn {

class Costmap;

// ClearCostmapRecovery: the obstacle layer's cells outside a square of side `reset_distance`
// around the robot become unknown (free here), if its layer_names name the obstacle layer.
// BARN names its layer "obstacles_layer" and the recovery looks for "obstacles", so there
// it clears nothing (clearing_layer_matches = 0). Returns whether it cleared anything.
bool ClearCostmapRecovery(Costmap& costmap, const Pose2& robot, double reset_distance,
                          bool layer_matches);

// RotateRecovery: one turn in place, counter-clockwise, to half a turn past the start and
// back to within yaw_goal_tolerance of the start heading, at
// clamp(sqrt(2 acc_lim_theta * angle left), min_in_place_vel_theta, max_vel_theta), each
// command after checking every heading still to turn (in sim_granularity steps) with the
// padded footprint on the local costmap; it gives up without a word (and without a zero
// command) when one of them would touch a lethal cell or leave the map.
class RotateRecovery {
 public:
  // `previous_heading_ends`: the loop's end test reads the heading of the loop before, as
  // runBehavior's while condition does, so the loop that first finds the robot back within
  // the tolerance still sends its command and the behaviour ends one loop later; otherwise
  // (the earlier model) it ends at that loop, without the command.
  RotateRecovery(const MoveBaseParams& params, const Footprint& footprint, double start_yaw,
                 bool previous_heading_ends = true);

  // One loop of the behaviour at its frequency, the robot at `pose` (in the costmap's
  // frame). Returns false when the behaviour is over (done or given up); otherwise sets
  // *angular to the command (m/s forward is 0).
  bool Tick(const Pose2& pose, const Costmap& costmap, double* angular);
  bool gave_up() const { return gave_up_; }

 private:
  MoveBaseParams params_;
  Footprint footprint_;
  double start_yaw_;
  bool previous_heading_ends_;
  double last_heading_;  // rad, read in the loop before (the start heading at first)
  bool got_180_ = false;
  bool gave_up_ = false;
};

}  // namespace barn
