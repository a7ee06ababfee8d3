#include "envs/episode/navigation_config.h"

#include <cmath>
#include <stdexcept>

namespace barn {

const char* LocalPlannerName(LocalPlannerKind kind) {
  return kind == LocalPlannerKind::kDwa ? "dwa" : "teb";
}

LocalPlannerKind ParseLocalPlanner(const std::string& name) {
  if (name == "teb") return LocalPlannerKind::kTeb;
  if (name == "dwa") return LocalPlannerKind::kDwa;
  throw std::invalid_argument("unknown planner '" + name + "' (expected teb or dwa)");
}

const char* ControllerName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kFc10:
      return "fc10";
    case ControllerKind::kFc50:
      return "fc50";
    case ControllerKind::kRc50:
      return "rc50";
  }
  return "?";
}

ControllerKind ParseController(const std::string& name) {
  if (name == "fc10") return ControllerKind::kFc10;
  if (name == "fc50") return ControllerKind::kFc50;
  if (name == "rc50") return ControllerKind::kRc50;
  throw std::invalid_argument("unknown controller '" + name + "' (expected fc10, fc50 or rc50)");
}

void NavigationConfig::Validate() const {
  fidelity.Validate();
  rc50.Validate();
  robot.Validate();
  localization.Validate();
  move_base.Validate();
  laser.Validate();
  costmap.Validate();
  global_planner.Validate();
  teb.Validate();
  dwa.Validate();
  const double physics_rate = 1.0 / robot.physics_step;
  for (auto [rate, name] : {std::pair{laser_rate, "laser_rate"},
                            {controller_rate, "controller_rate"},
                            {planner_rate, "planner_rate"},
                            {costmap_update_rate, "costmap_update_rate"},
                            {tuner_rate, "tuner_rate"}}) {
    const double ratio = physics_rate / rate;
    if (!(rate > 0) || std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1) {
      throw std::invalid_argument(std::string(name) + " must divide the physics rate " +
                                  std::to_string(physics_rate) + " Hz exactly, got " +
                                  std::to_string(rate) + " Hz");
    }
  }
  if (!(timeout > 0) || !std::isfinite(timeout))
    throw std::invalid_argument("timeout must be > 0 s");
  if (!(clock_start_motion >= 0)) throw std::invalid_argument("clock_start_motion must be >= 0 m");
  if (!(tracking_horizon > 0)) throw std::invalid_argument("tracking_horizon must be > 0 s");
  if (!(local_costmap_size > 0)) throw std::invalid_argument("local_costmap_size must be > 0 m");
  if (!(planner_latency >= 0) || !(planner_latency < 1.0 / planner_rate)) {
    throw std::invalid_argument(
        "planner_latency must be in [0, " + std::to_string(1.0 / planner_rate) +
        ") s (shorter than the planner period), got " + std::to_string(planner_latency));
  }
}

NavigationConfig ProfileConfig(Profile profile, LocalPlannerKind planner) {
  NavigationConfig config;
  if (profile == Profile::kIdeal) {
    config.profile = Profile::kIdeal;
    // Every Gazebo mechanism off.
    for (const ParamField<FidelityParams>& field : FidelityParamFields())
      field.Set(config.fidelity, 0);
    config.robot = IdealJackalParams();
    config.costmap = IdealCostmapParams();
    config.teb = IdealTebParams();
    config.local_costmap_size = 10;
  }
  if (planner == LocalPlannerKind::kDwa) {
    config.planner = LocalPlannerKind::kDwa;
    config.costmap = BarnCostmapParams();
    config.planner_rate = 20;         // move_base_params.yaml controller_frequency
    config.costmap_update_rate = 20;  // local_costmap_params.yaml update_frequency
    config.local_costmap_size = 10;   // local_costmap_params.yaml width, height
    // navfn on BARN's 40 x 40 m global costmap at 0.05 m (800 x 800 cells): 1.1-3.5 ms a
    // plan measured (docs/reference/move_base.md, "The two threads"); the lower end, a map
    // with its obstacles seen, is the typical one.
    config.move_base.plan_duration = 0.0015;  // s
  }
  return config;
}

NavigationConfig DefaultNavigationConfig() { return ProfileConfig(Profile::kGazebo); }

}  // namespace barn
