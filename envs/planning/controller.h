// The 50 Hz controller's inputs and the feedback interface through which rc50 adds a
// policy's correction to the planner's feedforward command.
#pragma once

#include <vector>

#include "common/body_twist.h"
#include "envs/planning/timed_trajectory.h"

namespace barn {

struct ControlContext {
  double time = 0;             // s, simulated
  double time_since_plan = 0;  // s since the band was planned
  const TimedTrajectory* band =
      nullptr;            // the latest feasible plan's trajectory (null before the first)
  Pose2 plan_start_pose;  // robot pose when the band was planned
  Pose2 robot_pose;
  BodyTwist twist;
  double feedforward_linear = 0;             // m/s
  double feedforward_angular = 0;            // rad/s
  const std::vector<float>* scan = nullptr;  // latest laser ranges (m)
};

// A feedback correction (dv, dw) added to the feedforward command (rc50).
class FeedbackPolicy {
 public:
  virtual ~FeedbackPolicy() = default;
  virtual void Feedback(const ControlContext& context, double* linear, double* angular) = 0;
  // Whether the feedback also moves the robot while there is no valid trajectory (the
  // stack's command is then a stop). The paper's stack withholds it there.
  virtual bool ActsWithoutTrajectory() const { return false; }
};

// The trajectory's velocity at time `t` after its start: the segment containing t gives
// v = |ds| / dT (signed by the heading) and w = dtheta / dT; past the end, zero.
void SampleTrajectoryVelocity(const TimedTrajectory& trajectory, double t, double* linear,
                              double* angular);

}  // namespace barn
