#include "envs/planning/global_planner/global_planner_params.h"

#include <cmath>
#include <stdexcept>

namespace barn {

const std::vector<ParamField<GlobalPlannerParams>>& GlobalPlannerParamFields() {
  static const std::vector<ParamField<GlobalPlannerParams>> fields = {
      {"global_replan_period", "s", 0.1, 100.0, "global planner period",
       &GlobalPlannerParams::replan_period},
  };
  return fields;
}

void GlobalPlannerParams::Validate() const {
  CheckParamFields(GlobalPlannerParamFields(), *this, "global planner parameter");
  if (!(neutral_cost > 0) || !std::isfinite(neutral_cost))
    throw std::invalid_argument("global planner parameter neutral_cost must be > 0");
  if (!(cost_factor >= 0) || !std::isfinite(cost_factor))
    throw std::invalid_argument("global planner parameter cost_factor must be >= 0");
}

}  // namespace barn
