// rc50's own settings: how the learned feedback is combined with the planner's feedforward.
// A switch for the ablation that measures what the bound does (barn-eval --param
// rc50_feedback_limits=0): the bound is on in every profile.
#pragma once

#include <vector>

#include "common/param_field.h"

namespace barn {

struct Rc50Params {
  // 1: the feedback moves the command only within the planner's current velocity limits and
  // no faster from the last command than its acceleration limits (the feedforward itself
  // never cut); 0: the sum clamped to the robot's limits alone (2 m/s, 4 rad/s), as before
  // issue 24.
  int feedback_limits = 1;  // 0/1

  void Validate() const;
};

// The settings with their ranges (registry: they take effect at the next episode).
const std::vector<ParamField<Rc50Params>>& Rc50ParamFields();

}  // namespace barn
