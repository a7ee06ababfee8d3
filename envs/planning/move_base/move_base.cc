#include "envs/planning/move_base/move_base.h"

namespace barn {

MoveBase::MoveBase(const MoveBaseParams& params, double now, std::optional<uint64_t> timed_seed)
    : params_(params), last_valid_control_(now), last_valid_plan_(now), next_plan_time_(now) {
  if (timed_seed) {
    thread_.emplace(*timed_seed);
    thread_->Notify(now);  // executeCb wakes the planner for the goal
  }
  recoveries_.push_back(RecoveryKind::kConservativeReset);
  if (params_.clearing_rotation_allowed) recoveries_.push_back(RecoveryKind::kRotate);
  recoveries_.push_back(RecoveryKind::kAggressiveReset);
  if (params_.clearing_rotation_allowed) recoveries_.push_back(RecoveryKind::kRotate);
}

bool MoveBase::PlannerDue(double now) const {
  return run_planner_ && (planner_woken_ || now >= next_plan_time_ - 1e-9);
}

void MoveBase::WakePlanner(double now) {
  run_planner_ = true;
  planner_woken_ = true;
  if (thread_) thread_->Notify(now);
}

void MoveBase::StopPlanner() {
  run_planner_ = false;
  if (thread_) thread_->Stop();
}

std::optional<double> MoveBase::PlanStart(double now) const {
  if (!thread_ || !run_planner_ || state_ == MoveBaseState::kAborted) return std::nullopt;
  return thread_->DueStart(now);
}

void MoveBase::PlanStarted(double at) { thread_->Start(at, params_.plan_duration); }

std::optional<double> MoveBase::PlanFinish(double now) const {
  return thread_ ? thread_->DueFinish(now) : std::nullopt;
}

bool MoveBase::PlannerFinished(bool got_plan, double now) {
  planner_woken_ = false;
  // The thread's next wait is set up first; giving up below stops it.
  if (thread_ && thread_->planning())
    thread_->Finish(1.0 / params_.planner_frequency, params_.timer_poll);
  // The next regular attempt one period after this one began (no sleep if it overran).
  next_plan_time_ = now + 1.0 / params_.planner_frequency;
  if (got_plan) {
    last_valid_plan_ = now;
    new_global_plan_ = true;
    // Only a planner still asked to plan hands control over (a plan finishing after an
    // abort does not restart it); with planner_frequency > 0 it keeps replanning.
    if (run_planner_) state_ = MoveBaseState::kControlling;
    return false;
  }
  if (state_ == MoveBaseState::kPlanning && run_planner_ &&
      now > last_valid_plan_ + params_.planner_patience) {
    state_ = MoveBaseState::kClearing;
    StopPlanner();
    trigger_ = Trigger::kPlanning;
    return true;  // publishZeroVelocity
  }
  return false;  // a failed replan while controlling changes nothing
}

bool MoveBase::TakeNewPlan() {
  if (!new_global_plan_) return false;
  new_global_plan_ = false;
  if (trigger_ == Trigger::kPlanning) recovery_index_ = 0;
  return true;
}

MoveBaseCommand MoveBase::ControlCycle(double now) {
  MoveBaseCommand command;
  switch (state_) {
    case MoveBaseState::kPlanning:
      WakePlanner(now);
      break;
    case MoveBaseState::kControlling:
      command.run_local_planner = true;
      break;
    case MoveBaseState::kClearing:
      if (params_.recovery_behavior_enabled &&
          recovery_index_ < static_cast<int>(recoveries_.size())) {
        command.start_recovery = true;
        command.recovery = recoveries_[static_cast<size_t>(recovery_index_)];
        ++recoveries_run_;
      } else {
        StopPlanner();
        state_ = MoveBaseState::kAborted;
        command.publish_zero = true;
        command.aborted = true;
      }
      break;
    case MoveBaseState::kAborted:
      break;
  }
  return command;
}

MoveBaseCommand MoveBase::LocalPlannerResult(bool valid_command, double now) {
  MoveBaseCommand command;
  if (valid_command) {
    last_valid_control_ = now;
    if (trigger_ == Trigger::kControlling) recovery_index_ = 0;
    return command;
  }
  ++local_planner_failures_;
  command.publish_zero = true;
  if (now > last_valid_control_ + params_.controller_patience) {
    state_ = MoveBaseState::kClearing;
    trigger_ = Trigger::kControlling;  // the planner thread is not stopped
  } else {
    // Back to planning; the time spent replanning counts against controller_patience.
    last_valid_plan_ = now;
    state_ = MoveBaseState::kPlanning;
    WakePlanner(now);
  }
  return command;
}

void MoveBase::RecoveryFinished(double now) {
  last_valid_plan_ = now;
  state_ = MoveBaseState::kPlanning;
  ++recovery_index_;
}

}  // namespace barn
