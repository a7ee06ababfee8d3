// move_base's planner thread in time (move_base.cpp planThread; docs/reference/move_base.md,
// "The two threads"): it waits, for its timer or for the control loop's notify, then plans
// for `plan_duration`, and its result takes effect when the plan ends. After a plan it sleeps
// until one planner period after that plan's start, or plans again at once if the plan took
// longer. Under Gazebo's sim time roscpp's timer thread looks at the clock every millisecond,
// so the timer wakes the thread up to `timer_poll` late, and the next period counts from that
// late start: the thread's phase against the control loop drifts. A notify while the thread
// waits starts a plan at once; one while it plans is lost. The times are the episode's clock.
#pragma once

#include <cstdint>
#include <optional>

#include "common/random.h"

namespace barn {

class PlannerThread {
 public:
  // The timer's lateness is drawn from `seed`.
  explicit PlannerThread(uint64_t seed);

  // The control loop notifies at `now` (it asked for a plan).
  void Notify(double now);
  // The thread waits for a notify only (move_base stopped it: runPlanner_ false).
  void Stop();
  // When the next plan starts if it starts by `now`.
  std::optional<double> DueStart(double now) const;
  // A plan starts at `at` and takes `plan_duration` (s).
  void Start(double at, double plan_duration);
  // When the plan in progress ends if it ends by `now`.
  std::optional<double> DueFinish(double now) const;
  // The plan in progress ended; `period` = 1 / planner_frequency (s); the timer that ends
  // the wait fires late by a draw uniform in [0, timer_poll) s.
  void Finish(double period, double timer_poll);
  bool planning() const { return planning_; }
  double start() const { return start_; }  // s, the current (or last) plan's start

 private:
  Random random_;
  bool planning_ = false;
  double start_ = 0, finish_ = 0;
  std::optional<double> timer_at_;     // s, when the timer wakes the waiting thread
  std::optional<double> notified_at_;  // s, the first notify while waiting
  std::optional<double> free_at_;      // s, no wait: the last plan overran its period
};

}  // namespace barn
