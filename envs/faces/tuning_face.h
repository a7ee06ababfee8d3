// barn_gym/Tuning-v0: 1 Hz planner-parameter tuning (the seed paper's upper layer).
// One step = 1 s of simulated time. The action in [-1, 1]^k maps linearly onto the ranges
// of the tuned parameters, applied at the start of the second. Reward R = R_g + R_c + R_f:
// R_f = step_penalty each step; R_g = r_arrival on reaching the goal, else
// w_progress (d_{t-1} - d_t) with d the distance to the goal; R_c = r_collision on a
// collision. The episode ends when BARN's judge ends the run (goal, collision, the 100 s
// limit: terminated, or truncated with timeout_terminates off) or, with stuck_seconds set,
// when the stack has been stuck that long (terminated, with the step penalties the rest of
// the run would have had).
#pragma once

#include <memory>

#include "envs/episode/navigation_episode.h"
#include "envs/faces/env_face.h"
#include "envs/faces/face_observations.h"
#include "envs/faces/frozen_policies.h"
#include "envs/faces/tuning_spec.h"

namespace barn {

struct TuningRewardWeights {
  double r_arrival = 20, r_collision = -20, w_progress = 1, step_penalty = -1;
};
// R = R_g + R_c + R_f for one step that moved the robot from d_before to d_after (m) from
// the goal.
double TuningReward(const TuningRewardWeights& weights, bool success, bool collision,
                    double d_before, double d_after);

class TuningFace : public EnvFace {
 public:
  explicit TuningFace(const ConfigMap& config);

  const FaceSpec& spec() const override { return spec_; }
  int world_count() const override { return worlds_->size(); }
  void Reset(std::optional<uint64_t> seed, const ResetOptions& options, Observation* obs,
             Info* info) override;
  StepOutcome Step(const std::vector<float>& action, Observation* obs, Info* info) override;

  const NavigationEpisode* episode() const override { return episode_.get(); }
  // Loads a frozen policy into the face: role "compensation" drives controller rc50 (it
  // takes effect at the next reset). Throws std::invalid_argument for another role or a
  // policy that does not fit.
  void LoadPolicy(const std::string& role, std::shared_ptr<const Policy> policy) override;
  // The physical parameter values for an action (after clipping).
  std::vector<double> ParametersFor(const std::vector<float>& action) const;

 private:
  void Observe(Observation* obs) const;
  void Describe(Info* info) const;

  FaceSpec spec_;
  NavigationConfig nav_;
  TuningAction action_;
  double laser_clip_;
  TuningRewardWeights weights_;
  std::vector<std::string> observe_;
  double stuck_seconds_ = 0;  // s, 0: off
  bool timeout_terminates_ = true;
  bool stuck_ = false;  // the episode ended as stuck
  std::unique_ptr<WorldPicker> worlds_;
  Random random_{0};
  std::unique_ptr<NavigationEpisode> episode_;
  double goal_distance_ = 0;
  std::vector<double> applied_;
  std::shared_ptr<FrozenCompensator> compensator_;
};

}  // namespace barn
