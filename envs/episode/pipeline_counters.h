// What one episode's pipeline did, counted for reports, tests and diagnostics: the episode
// counts its rates' calls, the navigation stack its plans, solver iterations and recoveries.
#pragma once

#include <array>

namespace barn {

struct PipelineCounters {
  long physics_steps = 0, laser_scans = 0, controller_calls = 0, planner_calls = 0, tuner_calls = 0;
  long global_plans = 0, infeasible_plans = 0;
  long lm_iterations = 0, lm_rejected_steps = 0;            // TEB optimiser totals
  long failed_global_plans = 0, recoveries = 0, bands = 0;  // bands: summed over TEB cycles
  bool aborted = false;                                     // move_base gave up on the goal
  // Recoveries started, by kind: conservative reset, rotate, aggressive reset.
  std::array<long, 3> recoveries_by_kind{};
  long global_plan_changes = 0;  // global plans that differed from the plan before them
};

}  // namespace barn
