#include "envs/faces/compensation_spec.h"

#include <stdexcept>

#include "envs/episode/fidelity_params.h"
#include "envs/episode/navigation_config.h"
#include "envs/episode/parameter_registry.h"
#include "envs/faces/face_observations.h"

namespace barn {
namespace {

std::vector<ConfigFieldSpec> CompensationConfigFields() {
  return {
      {"profile", std::string("gazebo"), "",
       "gazebo (BARN in Gazebo, every mechanism on) or ideal (the clean loop)"},
      {"planner", std::string("teb"), "",
       "teb or dwa (DWA then runs at the hierarchy's 10 Hz, not BARN's 20 Hz)"},
      {"world_set", std::string("default"), "", "worlds sampled at each navigation reset"},
      {"data_dir", std::string(""), "", "the BARN dataset on the server (default $BARN_DATA_DIR)"},
      {"param_names", std::vector<std::string>{}, "",
       "planner parameters fixed for the tuner above"},
      {"param_values", std::vector<double>{}, "param units", "their values"},
      {"max_feedback_linear", 0.5, "m/s", "dv at action +1"},
      {"max_feedback_angular", 1.0, "rad/s", "dw at action +1"},
      {"w_tracking", -10.0, "1/m", "weight of the tracking distance (negative)"},
      {"r_collision", -10.0, "1", "reward on a collision"},
      {"w_effort", 0.0, "1",
       "weight of the squared normalised feedback |a|^2 (negative; 0: the paper's reward)"},
      {"reward_pose", std::string("estimate"), "",
       "the poses the tracking reward measures: estimate (the stack's localisation, as the "
       "paper's robot knows them) or true (the simulator's, a training-only signal)"},
      {"w_progress", 0.0, "1/m",
       "weight of the progress toward the goal over the step (>= 0; 0: the paper's reward)"},
      {"feedback_without_band", false, "",
       "the feedback also acts while the planner has no valid trajectory (the stack's command "
       "is then a stop, and the feedback alone moves the robot; such steps have no tracking "
       "term); false: the paper's stack, which withholds it there"},
      {"laser_clip", 2.0, "m", "scan ranges are clipped to this"},
      {"laser_noise", true, "", "Gaussian laser noise (sigma 1 mm)"},
      {"planner_latency", 0.0, "s", "delay from a plan's state to its command"},
  };
}

}  // namespace

NavigationConfig CompensationNavigation(const ConfigMap& config) {
  const std::vector<ConfigFieldSpec> fields = CompensationConfigFields();
  const ConfigReader read(fields, config);
  NavigationConfig nav = ProfileConfig(ParseProfile(read.String("profile")),
                                       ParseLocalPlanner(read.String("planner")));
  // The face's tracking episodes are the 10 Hz planner's periods (the seed paper's
  // hierarchy); DWA, which BARN runs at 20 Hz, runs at that 10 Hz here (applr's runtime
  // controller_frequency), its dynamic window spanning 0.1 s.
  nav.planner_rate = 10;
  nav.controller = ControllerKind::kRc50;
  nav.laser_noise = read.Bool("laser_noise");
  nav.planner_latency = read.Float("planner_latency");
  const std::vector<std::string> names = read.DistinctStringList("param_names");
  const std::vector<double> values = read.FloatList("param_values");
  if (names.size() != values.size())
    throw std::invalid_argument("param_names and param_values must have the same length");
  for (size_t i = 0; i < names.size(); ++i)
    SetNavigationParameter(nav, names[i], values[i]);  // validates name and range
  nav.Validate();
  return nav;
}

FaceSpec CompensationSpec(const ConfigMap& config) {
  const std::vector<ConfigFieldSpec> fields = CompensationConfigFields();
  const ConfigReader read(fields, config);
  const double clip = read.Float("laser_clip");
  if (!(clip > 0.1) || clip > 30) throw std::invalid_argument("laser_clip must be in (0.1, 30] m");
  if (!(read.Float("max_feedback_linear") > 0) || !(read.Float("max_feedback_angular") > 0)) {
    throw std::invalid_argument("max_feedback_linear and max_feedback_angular must be > 0");
  }
  if (read.Float("w_tracking") > 0)
    throw std::invalid_argument("w_tracking must be <= 0 (a penalty)");
  if (read.Float("w_effort") > 0) throw std::invalid_argument("w_effort must be <= 0 (a penalty)");
  if (read.Float("w_progress") < 0)
    throw std::invalid_argument("w_progress must be >= 0 (a reward for progress)");
  const std::string reward_pose = read.String("reward_pose");
  if (reward_pose != "estimate" && reward_pose != "true") {
    throw std::invalid_argument("reward_pose must be estimate or true, got '" + reward_pose + "'");
  }
  CompensationNavigation(config);  // the stack the face will run: a bad value is named at make
  FaceSpec spec;
  spec.name = "compensation";
  spec.step_seconds = kCompensationStepSeconds;
  spec.max_episode_steps = kCompensationSteps;
  spec.config = fields;
  spec.policy_roles = {"tuning"};  // the 1 Hz tuner above
  spec.observation = {
      ScanObservationSpec(clip),
      {"obs:waypoints",
       DType::kFloat32,
       {kCompensationSteps, 3},
       -100,
       100,
       "m, m, rad",
       "planned poses at 0.02 .. 0.1 s after the plan, relative to the episode's start pose "
       "(planning frame: the localisation estimate)"},
      {"obs:step",
       DType::kFloat32,
       {1},
       0,
       kCompensationSteps,
       "1",
       "steps taken in this tracking episode (5 only in the final observation)"},
      {"obs:pose",
       DType::kFloat32,
       {3},
       -100,
       100,
       "m, m, rad",
       "estimated pose relative to the episode's start pose (planning frame)"},
      {"obs:velocity", DType::kFloat32, {2}, -10, 10, "m/s, rad/s", "measured v and w"},
      {"obs:feedforward", DType::kFloat32, {2}, -10, 10, "m/s, rad/s", "the planner's command now"},
  };
  spec.action = {"action", DType::kFloat32, {2}, -1, 1, "1", "feedback (dv, dw) / max_feedback_*"};
  spec.info = {
      {"info:success", DType::kBool, {}, 0, 1, "", "the navigation episode reached the goal"},
      {"info:collision", DType::kBool, {}, 0, 1, "", "touched an obstacle"},
      {"info:timeout", DType::kBool, {}, 0, 1, "", "the navigation episode hit its time limit"},
      {"info:navigation_done", DType::kBool, {}, 0, 1, "", "the navigation episode ended"},
      {"info:stuck_for",
       DType::kFloat64,
       {},
       0,
       1e9,
       "s",
       "how long every local plan has been infeasible (0 while the plan is feasible)"},
      {"info:tracking_error", DType::kFloat64, {}, 0, 1e9, "m", "distance to this step's waypoint"},
      {"info:tracking_error_true",
       DType::kFloat64,
       {},
       0,
       1e9,
       "m",
       "the same with the true poses (the waypoint carried onto the true start pose)"},
      {"info:time", DType::kFloat64, {}, 0, 1e9, "s", "navigation clock"},
      {"info:world", DType::kString, {}, 0, 0, "", "world id"}};
  return spec;
}

}  // namespace barn
