// Frozen policies standing in for a trained layer inside the engine: a compensation policy
// as rc50's feedback under the tuning face, and a tuning policy as the 1 Hz tuner above
// the compensation face. Each computes the observation of the face it was trained on
// (envs/face_observations.h) and maps its action the way that face does.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "envs/episode/navigation_episode.h"
#include "envs/faces/face_observations.h"
#include "envs/faces/policy.h"
#include "envs/faces/tuning_action.h"
#include "envs/planning/controller.h"

namespace barn {

class FrozenCompensator : public FeedbackPolicy {
 public:
  // Throws std::invalid_argument when the policy's inputs are not compensation-face keys.
  explicit FrozenCompensator(std::shared_ptr<const Policy> policy);
  // The episode it drives (the observations are read from it).
  void Attach(const NavigationEpisode* episode) {
    episode_ = episode;
    has_window_ = false;  // a new episode starts a new tracking window at its first tick
  }
  // The episode calls it at every controller tick (and uses it only while the stack has a
  // valid trajectory, unless the policy was trained with feedback_without_band); a window
  // starts at each planning tick, as the face's episodes do. Withheld (zero, no inference)
  // in a window that started without a trajectory, unless it acts there.
  void Feedback(const ControlContext& context, double* linear, double* angular) override;
  bool ActsWithoutTrajectory() const override { return acts_without_trajectory_; }
  // Called with the simulated time and every observation the policy acts on (tests and
  // diagnostics: what the policy saw).
  using Observer =
      std::function<void(double time, const std::map<std::string, std::vector<float>>& obs)>;
  void set_observer(Observer observer) { observer_ = std::move(observer); }

 private:
  Observer observer_;
  std::shared_ptr<const Policy> policy_;
  const NavigationEpisode* episode_ = nullptr;
  double laser_clip_, max_dv_, max_dw_;
  bool acts_without_trajectory_ = false;  // the policy's face_config feedback_without_band
  TrackingWindow window_;
  bool has_window_ = false;
};

class FrozenTuner {
 public:
  // Throws std::invalid_argument when the policy's inputs or face_config do not fit the
  // tuning face.
  explicit FrozenTuner(std::shared_ptr<const Policy> policy);
  // The tuner hook: sets the tuned parameters from the policy's action.
  void operator()(NavigationEpisode& episode) const;
  // The planner whose parameters the policy tunes (its face_config's).
  LocalPlannerKind planner() const { return planner_; }
  // Throws std::invalid_argument when the policy tunes another planner than `planner`.
  void RequirePlanner(LocalPlannerKind planner) const;

 private:
  std::shared_ptr<const Policy> policy_;
  TuningAction action_;
  LocalPlannerKind planner_ = LocalPlannerKind::kTeb;
  std::vector<std::string> observe_;
  double laser_clip_;
};

}  // namespace barn
