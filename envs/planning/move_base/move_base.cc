#include "envs/planning/move_base/move_base.h"

namespace barn {

MoveBase::MoveBase(const MoveBaseParams& params, double now)
    : params_(params), last_valid_control_(now), last_valid_plan_(now), next_plan_time_(now) {
  recoveries_.push_back(RecoveryKind::kConservativeReset);
  if (params_.clearing_rotation_allowed) recoveries_.push_back(RecoveryKind::kRotate);
  recoveries_.push_back(RecoveryKind::kAggressiveReset);
  if (params_.clearing_rotation_allowed) recoveries_.push_back(RecoveryKind::kRotate);
}

bool MoveBase::PlannerDue(double now) const {
  return run_planner_ && (planner_woken_ || now >= next_plan_time_ - 1e-9);
}

bool MoveBase::PlannerFinished(bool got_plan, double now) {
  planner_woken_ = false;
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
    run_planner_ = false;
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

MoveBaseCommand MoveBase::ControlCycle() {
  MoveBaseCommand command;
  switch (state_) {
    case MoveBaseState::kPlanning:
      run_planner_ = true;
      planner_woken_ = true;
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
        run_planner_ = false;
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
    run_planner_ = true;
    planner_woken_ = true;
  }
  return command;
}

void MoveBase::RecoveryFinished(double now) {
  last_valid_plan_ = now;
  state_ = MoveBaseState::kPlanning;
  ++recovery_index_;
}

}  // namespace barn
