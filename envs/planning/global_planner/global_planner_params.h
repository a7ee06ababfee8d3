// The global planner's configuration (navfn's cost model), apart from the planner.
#pragma once

#include <vector>

#include "common/param_field.h"

namespace barn {

struct GlobalPlannerParams {
  // navfn's step cost: neutral_cost + cost_factor * cell cost, per cell moved (x sqrt 2 on
  // diagonals), in units of neutral_cost.
  double neutral_cost = 50;
  double cost_factor = 0.8;
  double replan_period = 1.0;  // s, and whenever the path ahead is blocked

  void Validate() const;  // throws std::invalid_argument naming the bad field
};

// The tunable fields (the replanning period, as "global_replan_period") with their ranges.
const std::vector<ParamField<GlobalPlannerParams>>& GlobalPlannerParamFields();

}  // namespace barn
