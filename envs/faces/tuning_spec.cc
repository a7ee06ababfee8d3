#include "envs/faces/tuning_spec.h"

#include <algorithm>
#include <stdexcept>

#include "common/number_text.h"
#include "envs/episode/fidelity_params.h"
#include "envs/episode/parameter_registry.h"

namespace barn {
namespace {

// The tuned set's default: the seed paper's four for TEB; for DWA, APPLR's seven
// (yuanjielu-64/applr ros_jackal/configs/DWA.yaml and DWA/parameter_tuning_envs.py's ranges).
struct TunedDefaults {
  std::vector<std::string> params;
  std::vector<double> low, high;
};
TunedDefaults DefaultTunedParams(LocalPlannerKind planner) {
  if (planner == LocalPlannerKind::kDwa) {
    return {{"max_vel_x", "max_vel_theta", "vx_samples", "vtheta_samples", "path_distance_bias",
             "goal_distance_bias", "inflation_radius"},
            {0.2, 0.314, 4, 8, 0.1, 0.1, 0.1},
            {2.0, 3.14, 12, 40, 1.5, 2.0, 0.6}};
  }
  return {{"max_vel_x", "max_vel_theta", "weight_obstacle", "inflation_radius"},
          {0.2, 0.314, 1.0, 0.1},
          {2.0, 3.14, 100.0, 0.6}};
}

std::vector<ConfigFieldSpec> TuningConfigFields(LocalPlannerKind planner) {
  TunedDefaults tuned = DefaultTunedParams(planner);
  return {
      {"profile", std::string("gazebo"), "",
       "gazebo (BARN in Gazebo, every mechanism on) or ideal (the clean loop)"},
      {"planner", std::string("teb"), "",
       "teb (the seed paper's) or dwa (BARN's baseline); the tuned set's default follows it"},
      {"world_set", std::string("default"), "",
       "worlds sampled at each navigation reset (see barn-worlds)"},
      {"data_dir", std::string(""), "", "the BARN dataset on the server (default $BARN_DATA_DIR)"},
      {"controller", std::string("fc10"), "", "controller under the planner: fc10 or fc50"},
      {"tuned_params", std::move(tuned.params), "",
       "parameters the action sets (any of barn-eval --list-params --planner P; integer ones "
       "are rounded)"},
      {"param_low", std::move(tuned.low), "param units", "value at action -1"},
      {"param_high", std::move(tuned.high), "param units", "value at action +1"},
      {"laser_clip", 2.0, "m", "scan ranges are clipped to this"},
      {"r_arrival", 20.0, "1", "reward on reaching the goal"},
      {"r_collision", -20.0, "1", "reward on a collision"},
      {"w_progress", 1.0, "1/m", "weight of the progress toward the goal"},
      {"step_penalty", -1.0, "1", "reward added every step"},
      {"stuck_seconds", 0.0, "s",
       "end an episode as stuck (terminated) once every local plan has been infeasible for "
       "this long with the robot at rest; it then also gets the step penalties it would have "
       "had until the time limit (0: off, the episode runs to the limit)"},
      {"timeout_terminates", true, "",
       "the time limit ends the episode as terminated (a failed run, as BARN scores it); "
       "false: truncated (bootstrapped by learners)"},
      {"observe", std::vector<std::string>{}, "",
       "extra observation keys: goal, velocity, params, stuck_for, time"},
      {"laser_noise", true, "", "Gaussian laser noise (sigma 1 mm)"},
      {"planner_latency", 0.0, "s", "delay from a plan's state to its command"},
  };
}

// The tuned parameters with their action ranges: param_low / param_high as given, or, when
// the config leaves one out, each parameter's default range (the default set's for its
// members, the parameter table's otherwise), so that tuned_params alone is enough. Throws
// std::invalid_argument naming an unknown parameter before any range is looked at.
TunedDefaults TunedRanges(const ConfigMap& config, LocalPlannerKind planner,
                          const ConfigReader& read) {
  TunedDefaults tuned{read.DistinctStringList("tuned_params"), {}, {}};
  if (tuned.params.empty())
    throw std::invalid_argument("tuned_params must name at least one parameter");
  const TunedDefaults defaults = DefaultTunedParams(planner);
  std::vector<double> default_low, default_high;
  for (const std::string& name : tuned.params) {
    const ParameterInfo* info = FindNavigationParameter(name, planner);
    if (!info) {
      throw std::invalid_argument("tuned_params: unknown parameter '" + name + "' for planner " +
                                  LocalPlannerName(planner) +
                                  " (barn-eval --list-params lists them)");
    }
    const auto it = std::find(defaults.params.begin(), defaults.params.end(), name);
    const size_t at = static_cast<size_t>(it - defaults.params.begin());
    default_low.push_back(it != defaults.params.end() ? defaults.low[at] : info->min);
    default_high.push_back(it != defaults.params.end() ? defaults.high[at] : info->max);
  }
  tuned.low = config.count("param_low") ? read.FloatList("param_low") : default_low;
  tuned.high = config.count("param_high") ? read.FloatList("param_high") : default_high;
  return tuned;
}

}  // namespace

LocalPlannerKind TuningPlanner(const ConfigMap& config) {
  return ParseLocalPlanner(
      ConfigReader(TuningConfigFields(LocalPlannerKind::kTeb), config).String("planner"));
}

TuningAction TuningActionFor(const ConfigMap& config) {
  const LocalPlannerKind planner = TuningPlanner(config);
  const std::vector<ConfigFieldSpec> fields = TuningConfigFields(planner);
  const ConfigReader read(fields, config);
  TunedDefaults tuned = TunedRanges(config, planner, read);
  TuningAction action{std::move(tuned.params), std::move(tuned.low), std::move(tuned.high), {}};
  for (const std::string& name : action.params) {
    const ParameterInfo* info = FindNavigationParameter(name, planner);
    action.integer.push_back(info && info->integer);
  }
  return action;
}

NavigationConfig TuningNavigation(const ConfigMap& config) {
  const LocalPlannerKind planner = TuningPlanner(config);
  const std::vector<ConfigFieldSpec> fields = TuningConfigFields(planner);
  const ConfigReader read(fields, config);
  NavigationConfig nav = ProfileConfig(ParseProfile(read.String("profile")), planner);
  nav.controller = ParseController(read.String("controller"));
  nav.laser_noise = read.Bool("laser_noise");
  nav.planner_latency = read.Float("planner_latency");
  nav.Validate();
  return nav;
}

FaceSpec TuningSpec(const ConfigMap& config) {
  const LocalPlannerKind planner = TuningPlanner(config);
  const std::vector<ConfigFieldSpec> fields = TuningConfigFields(planner);
  const ConfigReader read(fields, config);
  TuningNavigation(config);  // the stack the face will run: a bad value is named at make
  FaceSpec spec;
  spec.name = "tuning";
  spec.step_seconds = 1.0;
  // The episode ends when the judge ends it: 100 s after the clock starts (at the first
  // 0.1 m of motion, within the first 100 s), so never after 200 steps; this bound is for
  // client-side time limits and never cuts an episode short.
  spec.max_episode_steps = 200;
  spec.config = fields;
  spec.policy_roles = {"compensation"};  // drives controller rc50
  const TunedDefaults ranges = TunedRanges(config, planner, read);
  const std::vector<std::string>& tuned = ranges.params;
  const std::vector<double>&low = ranges.low, &high = ranges.high;
  if (low.size() != tuned.size() || high.size() != tuned.size()) {
    throw std::invalid_argument("param_low and param_high need one value per tuned parameter (" +
                                std::to_string(tuned.size()) + "), got " +
                                std::to_string(low.size()) + " and " + std::to_string(high.size()));
  }
  for (size_t i = 0; i < tuned.size(); ++i) {
    const ParameterInfo* info = FindNavigationParameter(tuned[i], planner);  // TunedRanges: known
    if (!(low[i] < high[i]) || low[i] < info->min || high[i] > info->max) {
      throw std::invalid_argument("range of " + tuned[i] + " must satisfy " +
                                  NumberText(info->min) +
                                  " <= low < high <= " + NumberText(info->max) + ", got [" +
                                  NumberText(low[i]) + ", " + NumberText(high[i]) + "]");
    }
  }
  const double clip = read.Float("laser_clip");
  if (!(clip > 0.1) || clip > 30) throw std::invalid_argument("laser_clip must be in (0.1, 30] m");
  const double stuck = read.Float("stuck_seconds");
  if (!(stuck >= 0) || stuck > 100)
    throw std::invalid_argument("stuck_seconds must be in [0, 100] s (0: off)");
  spec.observation.push_back(ScanObservationSpec(clip));
  const std::vector<std::string> observe = read.DistinctStringList("observe");
  for (const std::string& key : observe) {
    if (key == "goal") {
      spec.observation.push_back({"obs:goal",
                                  DType::kFloat32,
                                  {2},
                                  -1e3,
                                  1e3,
                                  "m, rad",
                                  "goal distance and bearing in the robot frame"});
    } else if (key == "velocity") {
      spec.observation.push_back(
          {"obs:velocity", DType::kFloat32, {2}, -10, 10, "m/s, rad/s", "v and w"});
    } else if (key == "params") {
      spec.observation.push_back({"obs:params",
                                  DType::kFloat32,
                                  {static_cast<int64_t>(tuned.size())},
                                  -1,
                                  1,
                                  "1",
                                  "current tuned parameters, normalised to the action range"});
    } else if (key == "stuck_for") {
      spec.observation.push_back(
          {"obs:stuck_for",
           DType::kFloat32,
           {1},
           0,
           1e3,
           "s",
           "how long every local plan has been infeasible (0 while one is feasible)"});
    } else if (key == "time") {
      spec.observation.push_back(
          {"obs:time",
           DType::kFloat32,
           {1},
           0,
           1e3,
           "s",
           "BARN's challenge clock (0 until the robot first moves 0.1 m; the run "
           "fails at 100 s)"});
    } else {
      throw std::invalid_argument("observe: unknown key '" + key +
                                  "' (expected goal, velocity, params, stuck_for, time)");
    }
  }
  spec.action = {"action",
                 DType::kFloat32,
                 {static_cast<int64_t>(tuned.size())},
                 -1,
                 1,
                 "1",
                 "tuned parameters, -1 = param_low, +1 = param_high"};
  spec.info = {
      {"info:success", DType::kBool, {}, 0, 1, "", "reached the goal"},
      {"info:collision", DType::kBool, {}, 0, 1, "", "touched an obstacle"},
      {"info:timeout", DType::kBool, {}, 0, 1, "", "hit the 100 s limit"},
      {"info:stuck", DType::kBool, {}, 0, 1, "", "ended as stuck (stuck_seconds)"},
      {"info:stuck_for",
       DType::kFloat64,
       {},
       0,
       1e9,
       "s",
       "how long every local plan has been infeasible (0 while the plan is feasible)"},
      {"info:time", DType::kFloat64, {}, 0, 1e9, "s", "time since the clock started"},
      {"info:score", DType::kFloat64, {}, 0, 0.5, "1", "BARN score (at the end)"},
      {"info:tracking_error", DType::kFloat64, {}, 0, 1e9, "m", "mean tracking error so far"},
      {"info:world", DType::kString, {}, 0, 0, "", "world id"},
      {"info:params",
       DType::kFloat64,
       {static_cast<int64_t>(tuned.size())},
       -1e9,
       1e9,
       "param units",
       "the applied parameter values"}};
  return spec;
}

}  // namespace barn
