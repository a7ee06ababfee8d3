#include "envs/faces/compensation_face.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "worlds/barn_dataset.h"

namespace barn {
CompensationFace::CompensationFace(const ConfigMap& config) : spec_(CompensationSpec(config)) {
  const ConfigReader read(spec_.config, config);
  laser_clip_ = read.Float("laser_clip");
  max_dv_ = read.Float("max_feedback_linear");
  max_dw_ = read.Float("max_feedback_angular");
  w_tracking_ = read.Float("w_tracking");
  r_collision_ = read.Float("r_collision");
  w_effort_ = read.Float("w_effort");
  w_progress_ = read.Float("w_progress");
  feedback_without_band_ = read.Bool("feedback_without_band");
  reward_true_pose_ = read.String("reward_pose") == "true";
  nav_ = CompensationNavigation(config);
  if (std::abs(nav_.planner_rate * spec_.step_seconds * kCompensationSteps - 1.0) > 1e-9 ||
      std::abs(nav_.controller_rate * spec_.step_seconds - 1.0) > 1e-9) {
    throw std::logic_error("the compensation face needs a 10 Hz planner and a 50 Hz controller");
  }
  worlds_ = std::make_unique<WorldPicker>(read.String("world_set"),
                                          BarnDataDirFromEnvironment(read.String("data_dir")));
}

void CompensationFace::Feedback(const ControlContext&, double* linear, double* angular) {
  *linear = feedback_linear_;
  *angular = feedback_angular_;
}

void CompensationFace::LoadPolicy(const std::string& role, std::shared_ptr<const Policy> policy) {
  if (role != "tuning") {
    throw std::invalid_argument(
        "the compensation face takes a 'tuning' policy (the tuner above it), not '" + role + "'");
  }
  auto tuner = std::make_shared<FrozenTuner>(std::move(policy));
  tuner->RequirePlanner(nav_.planner);
  tuner_ = std::move(tuner);
}

// Runs the navigation episode up to its next planning cycle and plans, so that the new
// band is known before the first action of the tracking episode is chosen. A window without
// a valid trajectory is skipped (the feedback is withheld there, as under a frozen
// compensator) unless the feedback acts without one: the navigation runs on to the next cycle.
void CompensationFace::StartTrackingEpisode() {
  feedback_linear_ = feedback_angular_ = 0;
  while (!episode_->done()) {
    while (!episode_->done() && !episode_->IsPlannerTick()) episode_->Step();
    episode_->BeginStep();
    window_ = StartTrackingWindow(*episode_, kCompensationSteps, spec_.step_seconds);
    if (window_.active || feedback_without_band_ || episode_->done()) return;
    episode_->FinishStep();
  }
}

void CompensationFace::Reset(std::optional<uint64_t> seed, const ResetOptions& options,
                             Observation* obs, Info* info) {
  if (seed) random_ = Random(*seed);
  bool fresh = !episode_ || episode_->done() || seed || options.world_index;
  // A navigation episode that ends before offering a window with a trajectory gives way to
  // the next (bounded: a world set in which no episode ever plans is an error).
  for (int attempt = 0;; ++attempt) {
    if (fresh) {
      if (attempt >= kMaxEpisodesWithoutWindow) {
        throw std::runtime_error("no navigation episode of " + std::to_string(attempt) +
                                 " offered a tracking window with a valid trajectory");
      }
      const World& world = worlds_->Pick(random_, attempt == 0 ? options : ResetOptions{});
      episode_ = std::make_unique<NavigationEpisode>(world, nav_, random_.NextU64());
      episode_->SetFeedbackPolicy(this);
      if (tuner_) {
        std::shared_ptr<FrozenTuner> tuner = tuner_;
        episode_->SetTuner([tuner](NavigationEpisode& e) { (*tuner)(e); });
      }
    }
    StartTrackingEpisode();
    if (!episode_->done()) break;
    fresh = true;
  }
  Observe(obs);
  Describe(info, 0.0, 0.0);
}

StepOutcome CompensationFace::Step(const std::vector<float>& action, Observation* obs, Info* info) {
  if (!episode_) throw std::logic_error("step before reset");
  if (window_.step >= kCompensationSteps || episode_->done()) {
    throw std::invalid_argument("the tracking episode has ended: reset first");
  }
  const std::vector<float> a = CheckedAction(action, 2);
  feedback_linear_ = a[0] * max_dv_;
  feedback_angular_ = a[1] * max_dw_;
  const long steps = std::lround(spec_.step_seconds / episode_->config().robot.physics_step);
  const double goal_distance_before = GoalDistance();
  episode_->FinishStep();  // the controller tick that applies this feedback
  for (long i = 1; i < steps && !episode_->done(); ++i) episode_->Step();
  // In the planning frame, as the waypoints (see StartTrackingWindow).
  const double error = TrackingWindowError(window_, *episode_, window_.step, false);
  const double true_error = TrackingWindowError(window_, *episode_, window_.step, true);
  ++window_.step;
  const EpisodeResult& result = episode_->result();
  StepOutcome out;
  // A window without a trajectory has nothing to track: its steps have no tracking term.
  const double tracking = window_.active ? (reward_true_pose_ ? true_error : error) : 0.0;
  out.reward = w_tracking_ * tracking + (result.collision ? r_collision_ : 0.0) +
               w_effort_ * (static_cast<double>(a[0]) * a[0] + static_cast<double>(a[1]) * a[1]) +
               w_progress_ * (goal_distance_before - GoalDistance());
  out.terminated = result.collision;
  out.truncated = !out.terminated && (window_.step == kCompensationSteps || episode_->done());
  if (!episode_->done() && window_.step < kCompensationSteps)
    episode_->BeginStep();  // this instant's scan
  Observe(obs);
  Describe(info, error, true_error);
  return out;
}

double CompensationFace::GoalDistance() const {
  const Pose2 pose = episode_->robot_pose();
  const Point2& goal = episode_->world().goal;
  return std::hypot(goal.x - pose.x, goal.y - pose.y);
}

void CompensationFace::Observe(Observation* obs) const {
  std::map<std::string, std::vector<float>> values =
      CompensationObservation(*episode_, window_, laser_clip_);
  obs->clear();
  for (const ArraySpec& a : spec_.observation) obs->push_back(std::move(values[a.key]));
}

void CompensationFace::Describe(Info* info, double error, double true_error) const {
  const EpisodeResult& r = episode_->result();
  info->clear();
  info->emplace_back("success", r.success);
  info->emplace_back("collision", r.collision);
  info->emplace_back("timeout", r.timeout);
  info->emplace_back("navigation_done", episode_->done());
  info->emplace_back("stuck_for", episode_->infeasible_for());
  info->emplace_back("tracking_error", error);
  info->emplace_back("tracking_error_true", true_error);
  info->emplace_back("time", episode_->done() ? r.time : episode_->clock_time());
  info->emplace_back("world", episode_->world().id);
}

}  // namespace barn
