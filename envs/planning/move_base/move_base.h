// move_base's state machine around the planners (move_base.cpp; docs/reference/move_base.md):
//   PLANNING     the global planner is asked for a plan (woken every control cycle)
//   CONTROLLING  the local planner runs at the control rate; the global planner replans at
//                planner_frequency and a failed replan changes nothing
//   CLEARING     the next recovery behaviour runs (blocking the control loop), then PLANNING
// A local-planner failure publishes zero velocity and goes back to PLANNING, unless no
// valid command came for controller_patience: then CLEARING. Global planning that fails in
// PLANNING for planner_patience: CLEARING. When the recovery behaviours are used up the goal
// is aborted: zero velocity, and nothing moves again (BARN's harness does not watch for it,
// so the run ends as a timeout). The class holds the state and the timers; the episode runs
// the planners and the recoveries it names.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "envs/planning/move_base/move_base_params.h"
#include "envs/planning/move_base/planner_thread.h"

namespace barn {

enum class MoveBaseState { kPlanning, kControlling, kClearing, kAborted };

enum class RecoveryKind { kConservativeReset, kRotate, kAggressiveReset };

// What a control cycle asks the caller to do.
struct MoveBaseCommand {
  bool run_local_planner = false;  // CONTROLLING: run it and report with LocalPlannerResult
  bool publish_zero = false;       // publish a zero velocity
  bool start_recovery = false;     // run `recovery`, then report with RecoveryFinished
  RecoveryKind recovery = RecoveryKind::kConservativeReset;
  bool aborted = false;  // the goal was aborted in this cycle
};

class MoveBase {
 public:
  // A new goal at time `now` (executeCb): PLANNING, every timer at now. With `timed_seed` the
  // planner thread runs in time (planner_thread.h: plans take plan_duration, timers fire up
  // to timer_poll late, drawn from the seed): PlanStart / PlanStarted / PlanFinish drive it.
  // Without, it plans in no time when PlannerDue says so.
  MoveBase(const MoveBaseParams& params, double now,
           std::optional<uint64_t> timed_seed = std::nullopt);

  void SetParams(const MoveBaseParams& params) { params_ = params; }
  MoveBaseState state() const { return state_; }
  int recovery_index() const { return recovery_index_; }
  // The recoveries in order (loadDefaultRecoveryBehaviors).
  const std::vector<RecoveryKind>& recoveries() const { return recoveries_; }

  // The planner thread: whether it plans at `now` (asked to plan, and its period is up or
  // it was woken). Untimed only.
  bool PlannerDue(double now) const;
  // The timed planner thread: when a plan starts, if one starts by `now`; that it started;
  // when the plan in progress ends, if it ends by `now` (then report it with PlannerFinished
  // at that time).
  bool timed() const { return thread_.has_value(); }
  std::optional<double> PlanStart(double now) const;
  void PlanStarted(double at);
  std::optional<double> PlanFinish(double now) const;
  // A planning attempt ended at `now`; true when it asks for a zero velocity (it gave up).
  bool PlannerFinished(bool got_plan, double now);
  // executeCycle's hand-over: whether a new global plan waits for the local planner
  // (cleared by the call).
  bool TakeNewPlan();

  // executeCycle at `now` (its timers are read where a result is reported).
  MoveBaseCommand ControlCycle(double now);
  // The local planner's answer to a control cycle that ran it.
  MoveBaseCommand LocalPlannerResult(bool valid_command, double now);
  // The recovery the last cycle started has finished at `now`.
  void RecoveryFinished(double now);

  // Counters for reports and tests.
  int recoveries_run() const { return recoveries_run_; }
  int local_planner_failures() const { return local_planner_failures_; }

 private:
  MoveBaseParams params_;
  std::vector<RecoveryKind> recoveries_;
  MoveBaseState state_ = MoveBaseState::kPlanning;
  enum class Trigger { kPlanning, kControlling } trigger_ = Trigger::kPlanning;
  int recovery_index_ = 0;
  bool run_planner_ = true;
  bool planner_woken_ = true;  // the goal wakes it
  bool new_global_plan_ = false;
  double last_valid_control_, last_valid_plan_;
  double next_plan_time_;  // s, the planner thread's next regular attempt
  int recoveries_run_ = 0, local_planner_failures_ = 0;
  std::optional<PlannerThread> thread_;  // the planner thread in time (timed only)

  // The control loop wakes the planner (runPlanner_ = true, notify_one) at `now`.
  void WakePlanner(double now);
  // runPlanner_ = false.
  void StopPlanner();
};

}  // namespace barn
