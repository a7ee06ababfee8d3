#include "envs/episode/infeasible_spans.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

long Ends(const InfeasibleSpans& spans, LoopEnd end) {
  return spans.loops().ends[static_cast<size_t>(end)];
}

// Infeasible plans at 10 Hz from `from` to `to` (s), the stack as `marks` says.
void FailFrom(InfeasibleSpans& spans, double from, double to, const StackMarks& marks) {
  for (double t = from; t < to - 1e-9; t += 0.1) spans.Infeasible(t, marks);
}

TEST(InfeasibleSpansTest, AShortSpanIsNoLoopButCountsForTheLongest) {
  InfeasibleSpans spans;
  EXPECT_EQ(spans.current(3.0), 0.0);
  FailFrom(spans, 1.0, 1.5, {});
  EXPECT_NEAR(spans.current(1.45), 0.45, 1e-12);
  spans.Feasible(1.5, {});
  EXPECT_EQ(spans.current(1.6), 0.0);
  EXPECT_NEAR(spans.longest(), 0.5, 1e-12);
  EXPECT_EQ(spans.loops().loops, 0);
  spans.Feasible(1.6, {});  // a feasible plan without a span changes nothing
  EXPECT_NEAR(spans.longest(), 0.5, 1e-12);
}

// What ended a loop is what changed while it lasted, the first of: a recovery, a new global
// plan, the robot's motion, else something else.
TEST(InfeasibleSpansTest, EachLoopIsNamedByWhatEndedIt) {
  InfeasibleSpans spans;
  const StackMarks rest{{1, 2, 0.5}, 0, 0};
  FailFrom(spans, 0.0, 3.0, rest);
  spans.Feasible(3.0, {{1, 2, 0.5}, 1, 4});  // a recovery ran (and the plan changed)
  EXPECT_EQ(Ends(spans, LoopEnd::kRecovery), 1);
  FailFrom(spans, 5.0, 8.0, {{1, 2, 0.5}, 1, 4});
  spans.Feasible(8.0, {{1, 2, 0.5}, 1, 5});  // a new global plan
  EXPECT_EQ(Ends(spans, LoopEnd::kGlobalPlan), 1);
  FailFrom(spans, 9.0, 11.0, {{1, 2, 0.5}, 1, 5});
  spans.Feasible(11.0, {{1.02, 2, 0.5}, 1, 5});  // the robot moved 2 cm
  EXPECT_EQ(Ends(spans, LoopEnd::kRobotMoved), 1);
  FailFrom(spans, 12.0, 14.0, {{1.02, 2, 0.5}, 1, 5});
  spans.Feasible(14.0, {{1.02, 2, 0.52}, 1, 5});  // it turned 0.02 rad
  EXPECT_EQ(Ends(spans, LoopEnd::kRobotMoved), 2);
  FailFrom(spans, 15.0, 17.0, {{1.02, 2, 0.52}, 1, 5});
  spans.Feasible(17.0, {{1.02, 2, 0.52}, 1, 5});  // nothing the marks see
  EXPECT_EQ(Ends(spans, LoopEnd::kOther), 1);
  EXPECT_EQ(spans.loops().loops, 5);
  EXPECT_NEAR(spans.loops().seconds, 3 + 3 + 2 + 2 + 2, 1e-9);
  EXPECT_NEAR(spans.longest(), 3.0, 1e-9);
}

// The robot still braking when the span begins is not "moved": the pose is marked once the
// span has become a loop; the plan changing while it brakes is not a new plan either.
TEST(InfeasibleSpansTest, MotionAndPlansBeforeTheLoopDoNotCount) {
  InfeasibleSpans spans;
  spans.Infeasible(0.0, {{0.0, 0, 0}, 0, 0});
  spans.Infeasible(0.1, {{0.05, 0, 0}, 0, 1});  // still braking, the plan follows
  FailFrom(spans, 0.2, 2.0, {{0.06, 0, 0}, 0, 1});
  spans.Feasible(2.0, {{0.06, 0, 0}, 0, 1});
  EXPECT_EQ(Ends(spans, LoopEnd::kOther), 1);
}

TEST(InfeasibleSpansTest, ALoopOpenAtTheEndEndedWithTheRun) {
  InfeasibleSpans spans;
  FailFrom(spans, 10.0, 100.0, {});
  spans.RunEnded(100.0);
  EXPECT_EQ(Ends(spans, LoopEnd::kRunEnd), 1);
  EXPECT_NEAR(spans.longest(), 90.0, 1e-9);
  EXPECT_NEAR(spans.current(100.0), 90.0, 1e-9);  // how long the run had been stuck at its end
  EXPECT_NEAR(spans.current(101.0), 90.0, 1e-9);
  InfeasibleSpans short_one;
  FailFrom(short_one, 99.5, 100.0, {});
  short_one.RunEnded(100.0);
  EXPECT_EQ(short_one.loops().loops, 0);
  InfeasibleSpans feasible_at_end;
  FailFrom(feasible_at_end, 10.0, 20.0, {});
  feasible_at_end.Feasible(20.0, {});
  feasible_at_end.RunEnded(30.0);
  EXPECT_EQ(feasible_at_end.current(30.0), 0.0);
  EXPECT_NEAR(short_one.longest(), 0.5, 1e-9);
  EXPECT_STREQ(LoopEndName(LoopEnd::kRunEnd), "run_end");
  EXPECT_STREQ(LoopEndName(LoopEnd::kGlobalPlan), "global_plan");
}

}  // namespace
}  // namespace barn
