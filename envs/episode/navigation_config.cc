#include "envs/episode/navigation_config.h"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace barn {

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
  robot.Validate();
  laser.Validate();
  costmap.Validate();
  teb.Validate();
  const double physics_rate = 1.0 / robot.physics_step;
  for (auto [rate, name] : {std::pair{laser_rate, "laser_rate"},
                            {controller_rate, "controller_rate"},
                            {planner_rate, "planner_rate"},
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
  if (!(global_planner.replan_period > 0))
    throw std::invalid_argument("replan_period must be > 0 s");
}

NavigationConfig DefaultNavigationConfig() { return NavigationConfig{}; }

namespace {

struct Accessor {
  ParameterInfo info;
  std::function<double&(NavigationConfig&)> field_double;
  std::function<int&(NavigationConfig&)> field_int;  // integer parameters
};

const std::vector<Accessor>& Accessors() {
  static const std::vector<Accessor> accessors = [] {
    std::vector<Accessor> a;
    auto add = [&](std::string name, std::string unit, double min, double max, std::string help,
                   std::function<double&(NavigationConfig&)> field) {
      a.push_back({{std::move(name), std::move(unit), min, max, std::move(help)},
                   std::move(field),
                   nullptr});
    };
    auto add_int = [&](std::string name, double min, double max, std::string help,
                       std::function<int&(NavigationConfig&)> field) {
      a.push_back({{std::move(name), "1", min, max, std::move(help)}, nullptr, std::move(field)});
    };
#define BARN_TEB(field, unit, lo, hi, help) \
  add(#field, unit, lo, hi, help, [](NavigationConfig& c) -> double& { return c.teb.field; })
    BARN_TEB(max_vel_x, "m/s", 0.05, 2.0, "maximum forward velocity");
    BARN_TEB(max_vel_x_backwards, "m/s", 0.01, 2.0, "maximum backward velocity");
    BARN_TEB(max_vel_theta, "rad/s", 0.05, 4.0, "maximum angular velocity");
    BARN_TEB(acc_lim_x, "m/s^2", 0.05, 20.0, "maximum linear acceleration");
    BARN_TEB(acc_lim_theta, "rad/s^2", 0.05, 25.0, "maximum angular acceleration");
    BARN_TEB(dt_ref, "s", 0.01, 1.0, "desired time between band poses");
    BARN_TEB(dt_hysteresis, "s", 0.0, 0.5, "band resize hysteresis");
    BARN_TEB(min_obstacle_dist, "m", 0.0, 1.0, "minimum distance to obstacles");
    BARN_TEB(inflation_dist, "m", 0.0, 2.0, "distance at which the inflation penalty starts");
    BARN_TEB(max_global_plan_lookahead_dist, "m", 0.3, 10.0,
             "how far along the global plan the local goal lies");
    BARN_TEB(global_plan_viapoint_sep, "m", -1.0, 5.0, "via point spacing (<= 0 disables)");
    BARN_TEB(penalty_epsilon, "m/s", 0.0, 1.0, "safety margin of the penalty functions");
    BARN_TEB(weight_max_vel_x, "1", 0.0, 1000.0, "weight of the velocity limit");
    BARN_TEB(weight_max_vel_theta, "1", 0.0, 1000.0, "weight of the angular velocity limit");
    BARN_TEB(weight_acc_lim_x, "1", 0.0, 1000.0, "weight of the acceleration limit");
    BARN_TEB(weight_acc_lim_theta, "1", 0.0, 1000.0, "weight of the angular acceleration limit");
    BARN_TEB(weight_kinematics_nh, "1", 0.0, 10000.0, "weight of the non-holonomic constraint");
    BARN_TEB(weight_kinematics_forward_drive, "1", 0.0, 1000.0, "weight of driving forward");
    BARN_TEB(weight_optimaltime, "1", 0.0, 1000.0, "weight of the trajectory time");
    BARN_TEB(weight_shortest_path, "1", 0.0, 1000.0, "weight of the path length");
    BARN_TEB(weight_obstacle, "1", 0.0, 1000.0, "weight of the obstacle distance");
    BARN_TEB(weight_inflation, "1", 0.0, 1000.0, "weight of the inflation distance");
    BARN_TEB(weight_viapoint, "1", 0.0, 1000.0, "weight of the via points");
    BARN_TEB(weight_adapt_factor, "1", 1.0, 100.0, "obstacle weight growth per outer iteration");
#undef BARN_TEB
    add_int("no_inner_iterations", 1, 100, "LM iterations per outer iteration",
            [](NavigationConfig& c) -> int& { return c.teb.no_inner_iterations; });
    add_int("no_outer_iterations", 1, 100, "outer iterations (resize, association)",
            [](NavigationConfig& c) -> int& { return c.teb.no_outer_iterations; });
    add_int("feasibility_check_no_poses", 0, 100, "band poses checked for collision",
            [](NavigationConfig& c) -> int& { return c.teb.feasibility_check_no_poses; });
    add("inflation_radius", "m", 0.0, 2.0, "costmap inflation radius",
        [](NavigationConfig& c) -> double& { return c.costmap.inflation_radius; });
    add("cost_scaling_factor", "1/m", 0.1, 100.0, "costmap inflation decay",
        [](NavigationConfig& c) -> double& { return c.costmap.cost_scaling_factor; });
    add("global_replan_period", "s", 0.1, 100.0, "global planner period",
        [](NavigationConfig& c) -> double& { return c.global_planner.replan_period; });
    return a;
  }();
  return accessors;
}

const Accessor* FindAccessor(const std::string& name) {
  for (const Accessor& a : Accessors()) {
    if (a.info.name == name) return &a;
  }
  return nullptr;
}

}  // namespace

const std::vector<ParameterInfo>& NavigationParameters() {
  static const std::vector<ParameterInfo> infos = [] {
    std::vector<ParameterInfo> out;
    for (const Accessor& a : Accessors()) out.push_back(a.info);
    return out;
  }();
  return infos;
}

const ParameterInfo* FindNavigationParameter(const std::string& name) {
  const Accessor* a = FindAccessor(name);
  return a ? &a->info : nullptr;
}

double GetNavigationParameter(const NavigationConfig& config, const std::string& name) {
  const Accessor* a = FindAccessor(name);
  if (!a) throw std::invalid_argument("unknown parameter '" + name + "'");
  NavigationConfig& mutable_config =
      const_cast<NavigationConfig&>(config);  // read through the same accessor
  return a->field_double ? a->field_double(mutable_config) : a->field_int(mutable_config);
}

void SetNavigationParameter(NavigationConfig& config, const std::string& name, double value) {
  const Accessor* a = FindAccessor(name);
  if (!a) throw std::invalid_argument("unknown parameter '" + name + "'");
  if (!std::isfinite(value) || value < a->info.min || value > a->info.max) {
    throw std::invalid_argument("parameter " + name + " = " + std::to_string(value) +
                                " is outside [" + std::to_string(a->info.min) + ", " +
                                std::to_string(a->info.max) + "] " + a->info.unit);
  }
  if (a->field_double) {
    a->field_double(config) = value;
  } else {
    if (value != std::floor(value))
      throw std::invalid_argument("parameter " + name + " must be an integer");
    a->field_int(config) = static_cast<int>(value);
  }
}

}  // namespace barn
