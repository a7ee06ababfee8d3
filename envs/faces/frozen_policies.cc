#include "envs/faces/frozen_policies.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "envs/faces/compensation_spec.h"
#include "envs/faces/tuning_spec.h"

namespace barn {
namespace {

// Reads the policy's face_config against the face's own config fields (so the defaults and
// the type checks are the face's), rejecting inputs that the face does not observe.
void CheckInputs(const Policy& policy, const FaceSpec& spec) {
  std::set<std::string> keys;
  for (const ArraySpec& a : spec.observation) keys.insert(a.key);
  for (const PolicyInput& input : policy.inputs()) {
    if (!keys.count(input.key)) {
      throw std::invalid_argument("policy input '" + input.key + "' is not an observation of the " +
                                  spec.name + " face");
    }
    for (const ArraySpec& a : spec.observation) {
      if (a.key == input.key && a.size() != input.size) {
        throw std::invalid_argument("policy input '" + input.key + "' has size " +
                                    std::to_string(input.size) + ", the " + spec.name +
                                    " face observes " + std::to_string(a.size()));
      }
    }
  }
}

// A policy whose output is not finite on a plain input (all zeros) would fail every step
// as the client's invalid action: refused at load instead.
void CheckFiniteOutput(const Policy& policy) {
  std::map<std::string, std::vector<float>> observation;
  for (const PolicyInput& input : policy.inputs())
    observation[input.key].assign(static_cast<size_t>(input.size), 0.0f);
  for (const float value : policy.Act(observation)) {
    if (!std::isfinite(value))
      throw std::invalid_argument("the policy's output is not finite (probed on a zero input)");
  }
}

ConfigMap Only(const ConfigMap& config, const std::vector<std::string>& keys) {
  ConfigMap out;
  for (const std::string& key : keys) {
    if (auto it = config.find(key); it != config.end()) out.insert(*it);
  }
  return out;
}

}  // namespace

FrozenCompensator::FrozenCompensator(std::shared_ptr<const Policy> policy)
    : policy_(std::move(policy)) {
  const ConfigMap config =
      Only(policy_->face_config(),
           {"max_feedback_linear", "max_feedback_angular", "laser_clip", "feedback_without_band"});
  const FaceSpec spec = CompensationSpec(config);
  CheckInputs(*policy_, spec);
  if (policy_->output_size() != 2)
    throw std::invalid_argument("a compensation policy must output 2 values (dv, dw)");
  CheckFiniteOutput(*policy_);
  const ConfigReader read(spec.config, config);
  laser_clip_ = read.Float("laser_clip");
  max_dv_ = read.Float("max_feedback_linear");
  max_dw_ = read.Float("max_feedback_angular");
  acts_without_trajectory_ = read.Bool("feedback_without_band");
}

void FrozenCompensator::Feedback(const ControlContext&, double* linear, double* angular) {
  if (!episode_) throw std::logic_error("FrozenCompensator used before Attach");
  // A window also ends when its time is up without a planning tick (the controller was not
  // asked while a recovery turned the robot).
  const bool expired = has_window_ && episode_->time() - window_.start_time >=
                                          kCompensationSteps * kCompensationStepSeconds - 1e-9;
  if (!has_window_ || episode_->IsPlannerTick() || expired) {
    window_ = StartTrackingWindow(*episode_, kCompensationSteps, kCompensationStepSeconds);
    has_window_ = true;
  }
  window_.step =
      TrackingWindowStep(window_, *episode_, kCompensationSteps, kCompensationStepSeconds);
  if (!window_.active && !acts_without_trajectory_) {
    *linear = *angular = 0;
    return;
  }
  const std::map<std::string, std::vector<float>> observation =
      CompensationObservation(*episode_, window_, laser_clip_);
  if (observer_) observer_(episode_->time(), observation);
  const std::vector<float> action = policy_->Act(observation);
  *linear = std::clamp(action[0], -1.0f, 1.0f) * max_dv_;
  *angular = std::clamp(action[1], -1.0f, 1.0f) * max_dw_;
}

FrozenTuner::FrozenTuner(std::shared_ptr<const Policy> policy) : policy_(std::move(policy)) {
  const ConfigMap config = Only(policy_->face_config(), {"planner", "tuned_params", "param_low",
                                                         "param_high", "observe", "laser_clip"});
  const FaceSpec spec = TuningSpec(config);
  CheckInputs(*policy_, spec);
  const ConfigReader read(spec.config, config);
  action_ = TuningActionFor(config);
  planner_ = TuningPlanner(config);
  observe_ = read.StringList("observe");
  laser_clip_ = read.Float("laser_clip");
  if (policy_->output_size() != static_cast<int>(action_.params.size())) {
    throw std::invalid_argument("a tuning policy must output one value per tuned parameter (" +
                                std::to_string(action_.params.size()) + ")");
  }
  CheckFiniteOutput(*policy_);
}

void FrozenTuner::RequirePlanner(LocalPlannerKind planner) const {
  if (planner_ != planner) {
    throw std::invalid_argument(std::string("the tuning policy tunes planner ") +
                                LocalPlannerName(planner_) + ", not " + LocalPlannerName(planner));
  }
}

void FrozenTuner::operator()(NavigationEpisode& episode) const {
  if (!episode.has_scan()) return;  // before the first scan there is nothing to act on
  const std::vector<float> action =
      policy_->Act(TuningObservation(episode, observe_, action_, laser_clip_));
  for (size_t i = 0; i < action_.params.size(); ++i) {
    const double a = std::clamp(static_cast<double>(action[i]), -1.0, 1.0);
    episode.SetParameter(action_.params[i], action_.Value(i, a));
  }
}

}  // namespace barn
