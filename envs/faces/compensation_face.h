// barn_gym/Compensation-v0: the 50 Hz error compensator (the seed paper's lower layer).
// One step = 0.02 s; an episode is 5 steps that track one planner output over 0.1 s, while
// the navigation episode underneath runs on (a reset continues it from the next plan;
// when it ends by goal, collision or timeout the next reset starts a new world). Planning
// cycles without a valid trajectory offer no episode: the stack stops the robot there and
// the feedback is withheld (as under a frozen compensator), and the navigation runs on;
// with feedback_without_band they do offer one, in which the feedback alone moves the
// robot (its waypoints are the window's start pose, and its steps have no tracking term).
// The action (dv, dw) in [-1, 1]^2 is scaled to max_feedback_* and added to the
// feedforward command (rc50), within the planner's velocity and acceleration limits.
// Reward R' = w_tracking ||p_t - p*_t|| + r_collision on a collision (+ w_effort |a|^2 and
// w_progress times the step's progress toward the goal, both 0 by default), with p*_t the
// planned pose at the step's end. A collision terminates; the
// 5th step, or the navigation episode ending otherwise, truncates.
#pragma once

#include <memory>

#include "envs/episode/navigation_episode.h"
#include "envs/faces/compensation_spec.h"
#include "envs/faces/env_face.h"
#include "envs/faces/face_observations.h"
#include "envs/faces/frozen_policies.h"
#include "envs/planning/controller.h"

namespace barn {

class CompensationFace : public EnvFace, private FeedbackPolicy {
 public:
  explicit CompensationFace(const ConfigMap& config);

  const FaceSpec& spec() const override { return spec_; }
  int world_count() const override { return worlds_->size(); }
  void Reset(std::optional<uint64_t> seed, const ResetOptions& options, Observation* obs,
             Info* info) override;
  StepOutcome Step(const std::vector<float>& action, Observation* obs, Info* info) override;

  const NavigationEpisode* episode() const override { return episode_.get(); }
  // The 5 waypoints of the current tracking episode: the band's poses at 0.02 s, ..., 0.1 s
  // after the plan, by linear interpolation, in the frame of the episode's start pose.
  const std::vector<Pose2>& waypoints() const { return window_.waypoints; }
  // Loads a frozen policy: role "tuning" sets the planner parameters at 1 Hz from the next
  // navigation episode on. Throws std::invalid_argument for another role or a misfit.
  void LoadPolicy(const std::string& role, std::shared_ptr<const Policy> policy) override;

 private:
  void Feedback(const ControlContext& context, double* linear, double* angular) override;
  void StartTrackingEpisode();
  void Observe(Observation* obs) const;
  // m, from the true pose to the goal (as the tuning face's progress term measures it).
  double GoalDistance() const;
  void Describe(Info* info, double error, double true_error) const;
  // Navigation episodes a reset may start before one offers a window (see Reset).
  static constexpr int kMaxEpisodesWithoutWindow = 1000;

  FaceSpec spec_;
  NavigationConfig nav_;
  bool ActsWithoutTrajectory() const override { return feedback_without_band_; }
  double laser_clip_, max_dv_, max_dw_, w_tracking_, r_collision_, w_effort_, w_progress_;
  bool feedback_without_band_ = false;
  bool reward_true_pose_ = false;  // reward_pose = true: the tracking term on the true poses
  std::unique_ptr<WorldPicker> worlds_;
  Random random_{0};
  std::unique_ptr<NavigationEpisode> episode_;
  TrackingWindow window_;
  std::shared_ptr<FrozenTuner> tuner_;
  double feedback_linear_ = 0, feedback_angular_ = 0;
};

}  // namespace barn
