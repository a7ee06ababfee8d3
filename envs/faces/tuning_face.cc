#include "envs/faces/tuning_face.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "worlds/barn_dataset.h"

namespace barn {

double TuningReward(const TuningRewardWeights& weights, bool success, bool collision,
                    double d_before, double d_after) {
  double reward = weights.step_penalty;                                               // R_f
  reward += success ? weights.r_arrival : weights.w_progress * (d_before - d_after);  // R_g
  if (collision) reward += weights.r_collision;                                       // R_c
  return reward;
}

TuningFace::TuningFace(const ConfigMap& config) : spec_(TuningSpec(config)) {
  const ConfigReader read(spec_.config, config);
  action_ = TuningActionFor(config);
  laser_clip_ = read.Float("laser_clip");
  weights_ = {read.Float("r_arrival"), read.Float("r_collision"), read.Float("w_progress"),
              read.Float("step_penalty")};
  observe_ = read.StringList("observe");
  stuck_seconds_ = read.Float("stuck_seconds");
  timeout_terminates_ = read.Bool("timeout_terminates");
  nav_ = TuningNavigation(config);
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
  stuck_ = false;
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
  if (episode_->done() || stuck_) throw std::invalid_argument("the episode has ended: reset first");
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
  stuck_ = !episode_->done() && stuck_seconds_ > 0 &&
           episode_->infeasible_for() >= stuck_seconds_ - 1e-9 && episode_->at_rest();
  if (stuck_) {
    // The rest of the run would be steps at rest until the time limit: their penalties now.
    const double left = episode_->config().timeout - episode_->judge_elapsed();
    out.reward += weights_.step_penalty * std::ceil(left / spec_.step_seconds - 1e-9);
  }
  out.terminated =
      result.success || result.collision || stuck_ || (result.timeout && timeout_terminates_);
  out.truncated = result.timeout && !timeout_terminates_;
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
  info->emplace_back("stuck", stuck_);
  info->emplace_back("stuck_for", episode_->infeasible_for());
  info->emplace_back("time", episode_->done() ? r.time : episode_->clock_time());
  info->emplace_back("score", r.score);
  info->emplace_back("tracking_error", episode_->mean_tracking_error());
  info->emplace_back("world", episode_->world().id);
  info->emplace_back("params", applied_);
}

}  // namespace barn
