#include "envs/planning/move_base/planner_thread.h"

#include <algorithm>

namespace barn {

PlannerThread::PlannerThread(uint64_t seed) : random_(seed) {}

void PlannerThread::Notify(double now) {
  if (planning_) return;  // nobody waits on the condition: the notify is lost
  if (!notified_at_) notified_at_ = now;
}

void PlannerThread::Stop() {
  timer_at_.reset();
  free_at_.reset();
}

std::optional<double> PlannerThread::DueStart(double now) const {
  if (planning_) return std::nullopt;
  std::optional<double> start;
  for (const std::optional<double>& at : {timer_at_, notified_at_, free_at_}) {
    if (at && (!start || *at < *start)) start = at;
  }
  if (start && *start <= now) return start;
  return std::nullopt;
}

void PlannerThread::Start(double at, double plan_duration) {
  planning_ = true;
  start_ = at;
  finish_ = at + plan_duration;
  timer_at_.reset();
  notified_at_.reset();
  free_at_.reset();
}

std::optional<double> PlannerThread::DueFinish(double now) const {
  if (planning_ && finish_ <= now) return finish_;
  return std::nullopt;
}

void PlannerThread::Finish(double period, double timer_poll) {
  planning_ = false;
  const double deadline = start_ + period;
  if (deadline > finish_) {
    timer_at_ = deadline + timer_poll * random_.Uniform();
  } else {
    free_at_ = finish_;
  }
}

}  // namespace barn
