#include "envs/episode/infeasible_spans.h"

#include <algorithm>
#include <cmath>

namespace barn {

const char* LoopEndName(LoopEnd end) {
  switch (end) {
    case LoopEnd::kRecovery:
      return "recovery";
    case LoopEnd::kGlobalPlan:
      return "global_plan";
    case LoopEnd::kRobotMoved:
      return "robot_moved";
    case LoopEnd::kOther:
      return "other";
    case LoopEnd::kRunEnd:
      return "run_end";
  }
  return "?";
}

void InfeasibleSpans::Infeasible(double now, const StackMarks& marks) {
  if (!since_) {
    since_ = now;
    recoveries_at_start_ = marks.recoveries;
    at_loop_.reset();
  }
  if (!at_loop_ && now - *since_ >= kLoopSeconds - 1e-9) at_loop_ = marks;
}

void InfeasibleSpans::Feasible(double now, const StackMarks& marks) {
  if (!since_) return;
  std::optional<LoopEnd> end;
  if (at_loop_) {
    if (marks.recoveries > recoveries_at_start_) {
      end = LoopEnd::kRecovery;
    } else if (marks.global_plan_changes > at_loop_->global_plan_changes) {
      end = LoopEnd::kGlobalPlan;
    } else if (std::hypot(marks.pose.x - at_loop_->pose.x, marks.pose.y - at_loop_->pose.y) >=
                   kMovedDistance ||
               std::abs(WrapAngle(marks.pose.yaw - at_loop_->pose.yaw)) >= kMovedAngle) {
      end = LoopEnd::kRobotMoved;
    } else {
      end = LoopEnd::kOther;
    }
  }
  Close(now, end);
}

void InfeasibleSpans::RunEnded(double now) {
  at_run_end_ = current(now);
  if (!since_) return;
  Close(now, at_loop_ ? std::optional(LoopEnd::kRunEnd) : std::nullopt);
}

void InfeasibleSpans::Close(double now, std::optional<LoopEnd> end) {
  const double span = now - *since_;
  longest_ = std::max(longest_, span);
  if (end) {
    ++loops_.loops;
    loops_.seconds += span;
    ++loops_.ends[static_cast<size_t>(*end)];
  }
  since_.reset();
  at_loop_.reset();
}

}  // namespace barn
