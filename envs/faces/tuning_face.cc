#include "envs/faces/tuning_face.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "worlds/barn_dataset.h"

namespace barn {
namespace {

std::vector<ConfigFieldSpec> TuningConfigFields() {
  return {
      {"world_set", std::string("default"), "",
       "worlds sampled at each navigation reset (see barn-worlds)"},
      {"data_dir", std::string(""), "", "the BARN dataset on the server (default $BARN_DATA_DIR)"},
      {"controller", std::string("fc10"), "", "controller under the planner: fc10 or fc50"},
      {"tuned_params",
       std::vector<std::string>{"max_vel_x", "max_vel_theta", "weight_obstacle",
                                "inflation_radius"},
       "", "parameters the action sets (any of barn-eval --list-params)"},
      {"param_low", std::vector<double>{0.2, 0.314, 1.0, 0.1}, "param units", "value at action -1"},
      {"param_high", std::vector<double>{2.0, 3.14, 100.0, 0.6}, "param units",
       "value at action +1"},
      {"laser_clip", 2.0, "m", "scan ranges are clipped to this"},
      {"r_arrival", 20.0, "1", "reward on reaching the goal"},
      {"r_collision", -20.0, "1", "reward on a collision"},
      {"w_progress", 1.0, "1/m", "weight of the progress toward the goal"},
      {"step_penalty", -1.0, "1", "reward added every step"},
      {"observe", std::vector<std::string>{}, "", "extra observation keys: goal, velocity, params"},
      {"laser_noise", true, "", "Gaussian laser noise (sigma 1 mm)"},
      {"planner_latency", 0.0, "s", "delay from a plan's state to its command"},
  };
}

}  // namespace

double TuningReward(const TuningRewardWeights& weights, bool success, bool collision,
                    double d_before, double d_after) {
  double reward = weights.step_penalty;                                               // R_f
  reward += success ? weights.r_arrival : weights.w_progress * (d_before - d_after);  // R_g
  if (collision) reward += weights.r_collision;                                       // R_c
  return reward;
}

FaceSpec TuningFace::MakeSpec(const ConfigMap& config) {
  const std::vector<ConfigFieldSpec> fields = TuningConfigFields();
  const ConfigReader read(fields, config);
  FaceSpec spec;
  spec.name = "tuning";
  spec.step_seconds = 1.0;
  spec.max_episode_steps = 100;
  spec.config = fields;
  const std::vector<std::string> tuned = read.StringList("tuned_params");
  const std::vector<double> low = read.FloatList("param_low"), high = read.FloatList("param_high");
  if (tuned.empty()) throw std::invalid_argument("tuned_params must name at least one parameter");
  if (low.size() != tuned.size() || high.size() != tuned.size()) {
    throw std::invalid_argument("param_low and param_high need one value per tuned parameter (" +
                                std::to_string(tuned.size()) + "), got " +
                                std::to_string(low.size()) + " and " + std::to_string(high.size()));
  }
  for (size_t i = 0; i < tuned.size(); ++i) {
    const ParameterInfo* info = FindNavigationParameter(tuned[i]);
    if (!info) throw std::invalid_argument("tuned_params: unknown parameter '" + tuned[i] + "'");
    if (!(low[i] < high[i]) || low[i] < info->min || high[i] > info->max) {
      throw std::invalid_argument("range of " + tuned[i] + " must satisfy " +
                                  std::to_string(info->min) +
                                  " <= low < high <= " + std::to_string(info->max) + ", got [" +
                                  std::to_string(low[i]) + ", " + std::to_string(high[i]) + "]");
    }
  }
  const double clip = read.Float("laser_clip");
  if (!(clip > 0.1) || clip > 30) throw std::invalid_argument("laser_clip must be in (0.1, 30] m");
  spec.observation.push_back(
      {"obs:scan", DType::kFloat32, {720}, 0.0, clip, "m", "laser ranges, clipped"});
  for (const std::string& key : read.StringList("observe")) {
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
    } else {
      throw std::invalid_argument("observe: unknown key '" + key +
                                  "' (expected goal, velocity, params)");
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

TuningFace::TuningFace(const ConfigMap& config) : spec_(MakeSpec(config)) {
  const ConfigReader read(spec_.config, config);
  action_ = {read.StringList("tuned_params"), read.FloatList("param_low"),
             read.FloatList("param_high")};
  laser_clip_ = read.Float("laser_clip");
  weights_ = {read.Float("r_arrival"), read.Float("r_collision"), read.Float("w_progress"),
              read.Float("step_penalty")};
  observe_ = read.StringList("observe");
  nav_.controller = ParseController(read.String("controller"));
  nav_.laser_noise = read.Bool("laser_noise");
  nav_.planner_latency = read.Float("planner_latency");
  nav_.Validate();
  worlds_ = std::make_unique<WorldPicker>(read.String("world_set"),
                                          BarnDataDirFromEnvironment(read.String("data_dir")));
}

std::vector<double> TuningFace::ParametersFor(const std::vector<float>& action) const {
  const std::vector<float> a = CheckedAction(action, action_.params.size());
  std::vector<double> values(action_.params.size());
  for (size_t i = 0; i < values.size(); ++i) {
    values[i] = action_.Value(i, a[i]);
  }
  return values;
}

void TuningFace::Reset(std::optional<uint64_t> seed, const ResetOptions& options, Observation* obs,
                       Info* info) {
  if (seed) random_ = Random(*seed);
  if (nav_.controller == ControllerKind::kRc50 && !compensator_) {
    throw std::invalid_argument(
        "controller rc50 needs a frozen compensation policy: load one first");
  }
  const World& world = worlds_->Pick(random_, options);
  episode_ = std::make_unique<NavigationEpisode>(world, nav_, random_.NextU64());
  if (compensator_) {
    compensator_->Attach(episode_.get());
    episode_->SetFeedbackPolicy(compensator_.get());
  }
  applied_.clear();
  for (const std::string& name : action_.params) applied_.push_back(episode_->GetParameter(name));
  const Pose2 pose = episode_->robot_pose();
  goal_distance_ = std::hypot(world.goal.x - pose.x, world.goal.y - pose.y);
  // The first scan (and plan) of the episode, for the first observation.
  episode_->BeginStep();
  Observe(obs);
  Describe(info);
}

StepOutcome TuningFace::Step(const std::vector<float>& action, Observation* obs, Info* info) {
  if (!episode_) throw std::logic_error("step before reset");
  if (episode_->done()) throw std::invalid_argument("the episode has ended: reset first");
  applied_ = ParametersFor(action);
  for (size_t i = 0; i < applied_.size(); ++i)
    episode_->SetParameter(action_.params[i], applied_[i]);
  // Parameters apply from the next planning cycle: the first of this second unless the
  // reset already ran it (the first step of an episode then starts with the defaults).
  const long steps = std::lround(spec_.step_seconds / episode_->config().robot.physics_step);
  for (long i = 0; i < steps && !episode_->done(); ++i) episode_->Step();

  const EpisodeResult& result = episode_->result();
  const Pose2 pose = episode_->robot_pose();
  const double distance =
      std::hypot(episode_->world().goal.x - pose.x, episode_->world().goal.y - pose.y);
  StepOutcome out;
  out.reward = TuningReward(weights_, result.success, result.collision, goal_distance_, distance);
  goal_distance_ = distance;
  out.terminated = result.success || result.collision;
  out.truncated = result.timeout;
  Observe(obs);
  Describe(info);
  return out;
}

void TuningFace::Observe(Observation* obs) const {
  std::map<std::string, std::vector<float>> values =
      TuningObservation(*episode_, observe_, action_, laser_clip_);
  obs->clear();
  for (const ArraySpec& a : spec_.observation) obs->push_back(std::move(values[a.key]));
}

void TuningFace::LoadPolicy(const std::string& role, std::shared_ptr<const Policy> policy) {
  if (role != "compensation") {
    throw std::invalid_argument(
        "the tuning face takes a 'compensation' policy (for controller rc50), not '" + role + "'");
  }
  compensator_ = std::make_shared<FrozenCompensator>(std::move(policy));
}

void TuningFace::Describe(Info* info) const {
  const EpisodeResult& r = episode_->result();
  info->clear();
  info->emplace_back("success", r.success);
  info->emplace_back("collision", r.collision);
  info->emplace_back("timeout", r.timeout);
  info->emplace_back("time", episode_->done() ? r.time : episode_->clock_time());
  info->emplace_back("score", r.score);
  info->emplace_back("tracking_error", episode_->mean_tracking_error());
  info->emplace_back("world", episode_->world().id);
  info->emplace_back("params", applied_);
}

}  // namespace barn
