#include "envs/planning/move_base/planner_thread.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

constexpr double kPeriod = 0.05, kDuration = 0.002, kPoll = 0.001;  // s

// A notify while the thread waits starts a plan at that moment.
TEST(PlannerThreadTest, ANotifyStartsAPlanAtOnce) {
  PlannerThread thread(1);
  EXPECT_FALSE(thread.DueStart(1.0));
  thread.Notify(0.3);
  EXPECT_FALSE(thread.DueStart(0.2));
  ASSERT_TRUE(thread.DueStart(0.31));
  EXPECT_EQ(*thread.DueStart(0.31), 0.3);
  thread.Start(0.3, kDuration);
  EXPECT_FALSE(thread.DueFinish(0.301));
  ASSERT_TRUE(thread.DueFinish(0.31));
  EXPECT_DOUBLE_EQ(*thread.DueFinish(0.31), 0.3 + kDuration);
}

// After a plan the thread sleeps until a period after that plan's start, and the timer fires
// up to the poll interval late; the next period counts from the late start, so the starts
// drift later, on average by half the poll interval a period.
TEST(PlannerThreadTest, TheTimerFiresLateAndThePhaseDrifts) {
  PlannerThread thread(7);
  thread.Notify(0.0);
  double start = 0.0;
  thread.Start(start, kDuration);
  double drift = 0;
  const int periods = 400;
  for (int i = 0; i < periods; ++i) {
    thread.Finish(kPeriod, kPoll);
    const std::optional<double> next = thread.DueStart(start + 1.0);
    ASSERT_TRUE(next);
    EXPECT_GE(*next, start + kPeriod);
    EXPECT_LT(*next, start + kPeriod + kPoll);
    drift += *next - (start + kPeriod);
    start = *next;
    thread.Start(start, kDuration);
  }
  EXPECT_NEAR(drift / periods, kPoll / 2, kPoll / 10);
}

// A notify while the thread plans is lost: it still waits for its timer afterwards.
TEST(PlannerThreadTest, ANotifyWhilePlanningIsLost) {
  PlannerThread thread(3);
  thread.Notify(0.0);
  thread.Start(0.0, kDuration);
  thread.Notify(0.001);
  thread.Finish(kPeriod, 0.0);
  ASSERT_TRUE(thread.DueStart(1.0));
  EXPECT_DOUBLE_EQ(*thread.DueStart(1.0), kPeriod);  // the timer, not the lost notify
  // One after the plan ends does wake it.
  thread.Notify(0.01);
  EXPECT_DOUBLE_EQ(*thread.DueStart(1.0), 0.01);
}

// A plan longer than the period is followed at once by the next; a stopped thread waits for
// a notify only.
TEST(PlannerThreadTest, AnOverrunPlansAgainAtOnceAndAStopWaitsForANotify) {
  PlannerThread thread(5);
  thread.Notify(0.0);
  thread.Start(0.0, 0.08);
  thread.Finish(kPeriod, kPoll);
  ASSERT_TRUE(thread.DueStart(0.08));
  EXPECT_DOUBLE_EQ(*thread.DueStart(0.08), 0.08);
  thread.Start(0.08, kDuration);
  thread.Finish(kPeriod, kPoll);
  thread.Stop();
  EXPECT_FALSE(thread.DueStart(10.0));
  thread.Notify(2.0);
  EXPECT_DOUBLE_EQ(*thread.DueStart(10.0), 2.0);
}

}  // namespace
}  // namespace barn
