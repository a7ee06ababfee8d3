// The navigation parameters that can change at runtime (--param, the tuning face, a frozen
// tuner): every tunable field of the parameter structs, each with the one range its struct
// declares, and the part of the stack it lands in, so that a change is applied by that
// part and only there.
#pragma once

#include <string>
#include <vector>

#include "envs/episode/navigation_config.h"

namespace barn {

// Where a parameter takes effect.
enum class ParameterTarget {
  kTeb,            // the local planner TEB (TebLocalPlanner::SetParams)
  kDwa,            // the local planner DWA (DwaLocalPlanner::SetParams)
  kCostmap,        // the costmap's inflation (Costmap::SetInflation)
  kGlobalPlanner,  // the global planner's replanning period
  kMoveBase,       // move_base's patience, rates and recoveries (at once)
  kEpisode,        // the profile's mechanisms: fixed for an episode, set before it starts
};
// "teb", "dwa", "costmap", "global_planner", "move_base", "episode"
const char* ParameterTargetName(ParameterTarget target);

struct ParameterInfo {
  std::string name;
  std::string unit;
  double min;  // inclusive, in `unit`
  double max;
  std::string help;
  ParameterTarget target;
  bool integer;
};

// Every runtime parameter of a stack with `planner`, the planner's first, in a fixed order.
// The planners share names (max_vel_x, acc_lim_x, ...): a name means the field of the
// planner the configuration runs.
const std::vector<ParameterInfo>& NavigationParameters(
    LocalPlannerKind planner = LocalPlannerKind::kTeb);
const ParameterInfo* FindNavigationParameter(const std::string& name,
                                             LocalPlannerKind planner = LocalPlannerKind::kTeb);
// The parameter of config.planner's stack; throws std::invalid_argument for an unknown name.
double GetNavigationParameter(const NavigationConfig& config, const std::string& name);
// Sets a parameter of config.planner's stack and returns where it lands; throws
// std::invalid_argument for an unknown name or a value outside its range (naming both).
// Rules between fields are checked by NavigationConfig::Validate.
ParameterTarget SetNavigationParameter(NavigationConfig& config, const std::string& name,
                                       double value);

}  // namespace barn
