// The runs of consecutive infeasible local plans in an episode, and the stuck loops among
// them, for diagnostics (barn-eval --diagnostics, the faces' info:stuck_for): a span starts
// when an infeasible plan takes effect and ends at the next feasible one or at the run's end.
// A span in which an infeasible plan takes effect kLoopSeconds or more after its start is a
// loop: the stack has stopped the robot and keeps failing.
// What ended a loop is named by what changed while it lasted, in this order: a recovery ran
// (any time in the span); the global plan changed; the robot moved; else something else (the
// costmap, or the planner's own sampling) let a plan through; or the run ended in it.
#pragma once

#include <array>
#include <optional>

#include "common/geometry.h"

namespace barn {

enum class LoopEnd { kRecovery, kGlobalPlan, kRobotMoved, kOther, kRunEnd };
inline constexpr int kLoopEndKinds = 5;
// "recovery", "global_plan", "robot_moved", "other", "run_end".
const char* LoopEndName(LoopEnd end);

// What the stack looked like at a moment: the robot's true pose and two running counts.
struct StackMarks {
  Pose2 pose;
  long recoveries = 0;           // recovery behaviours started so far
  long global_plan_changes = 0;  // global plans that differed from the one before
};

struct LoopStats {
  long loops = 0;
  double seconds = 0;                      // s, time spent in loops (from each span's start)
  std::array<long, kLoopEndKinds> ends{};  // by LoopEnd
};

class InfeasibleSpans {
 public:
  // s: a span this long is a loop. A choice: ten planning cycles at TEB's 10 Hz, longer than
  // the stop-and-replan of an ordinary failed cycle and much shorter than the loops that end
  // runs (tens of seconds).
  static constexpr double kLoopSeconds = 1.0;
  // The robot moved: m or rad since the span became a loop (a stopped robot's pose changes
  // by far less; a robot still braking when the span began has stopped a second later).
  static constexpr double kMovedDistance = 0.01, kMovedAngle = 0.01;

  // A plan took effect at `now` (s).
  void Infeasible(double now, const StackMarks& marks);
  void Feasible(double now, const StackMarks& marks);
  // The episode ended at `now`: an open span closes (a loop in it ended with the run).
  void RunEnded(double now);

  // s since the current span began; 0 without one. Once the run has ended, the span it
  // ended in as it stood then (the faces' last info:stuck_for of a run that ends stuck
  // reads how long it had been stuck, not 0).
  double current(double now) const {
    if (at_run_end_) return *at_run_end_;
    return since_ ? now - *since_ : 0.0;
  }
  double longest() const { return longest_; }  // s
  const LoopStats& loops() const { return loops_; }

 private:
  void Close(double now, std::optional<LoopEnd> end);

  std::optional<double> since_;
  std::optional<double> at_run_end_;  // s: current() when the run ended
  long recoveries_at_start_ = 0;
  std::optional<StackMarks> at_loop_;  // taken once the span has lasted kLoopSeconds
  double longest_ = 0;
  LoopStats loops_;
};

}  // namespace barn
