#include "envs/planning/move_base/move_base.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

// The untimed planner thread throughout (the control cycles' time, 0 here, matters only to
// the timed one: tests at the end).

// Runs the planner thread once (it is due at `now`) with the given result.
void Plan(MoveBase& mb, bool ok, double now) {
  ASSERT_TRUE(mb.PlannerDue(now));
  mb.PlannerFinished(ok, now);
}

TEST(MoveBaseTest, AGoalStartsInPlanningAndAPlanHandsOverToControlling) {
  MoveBase mb(MoveBaseParams{}, 0.0);
  EXPECT_EQ(mb.state(), MoveBaseState::kPlanning);
  EXPECT_FALSE(mb.ControlCycle(0.0).run_local_planner);
  Plan(mb, true, 0.0);
  EXPECT_EQ(mb.state(), MoveBaseState::kControlling);
  EXPECT_TRUE(mb.TakeNewPlan());
  EXPECT_FALSE(mb.TakeNewPlan());
  EXPECT_TRUE(mb.ControlCycle(0.0).run_local_planner);
  // Replanning at planner_frequency (20 Hz) while controlling.
  EXPECT_FALSE(mb.PlannerDue(0.02));
  EXPECT_TRUE(mb.PlannerDue(0.05));
}

TEST(MoveBaseTest, ALocalPlannerFailureStopsAndReplans) {
  MoveBase mb(MoveBaseParams{}, 0.0);
  Plan(mb, true, 0.0);
  ASSERT_TRUE(mb.ControlCycle(0.0).run_local_planner);
  const MoveBaseCommand failed = mb.LocalPlannerResult(false, 0.1);
  EXPECT_TRUE(failed.publish_zero);
  EXPECT_EQ(mb.state(), MoveBaseState::kPlanning);
  EXPECT_TRUE(mb.PlannerDue(0.1));  // woken at once, not at its next period
  // A failed replan while controlling changes nothing.
  Plan(mb, true, 0.105);
  EXPECT_EQ(mb.state(), MoveBaseState::kControlling);
  EXPECT_FALSE(mb.PlannerFinished(false, 0.2));
  EXPECT_EQ(mb.state(), MoveBaseState::kControlling);
}

TEST(MoveBaseTest, ControllerPatienceLeadsToClearing) {
  MoveBaseParams params;  // controller_patience 15 s
  MoveBase mb(params, 0.0);
  Plan(mb, true, 0.0);
  mb.ControlCycle(0.0);
  mb.LocalPlannerResult(true, 0.1);
  double t = 0.2;
  for (; t < 15.1; t += 0.1) {  // fails every cycle; the planner succeeds in between
    if (mb.state() == MoveBaseState::kPlanning) {
      mb.ControlCycle(0.0);
      Plan(mb, true, t + 0.005);
    }
    ASSERT_TRUE(mb.ControlCycle(0.0).run_local_planner) << t;
    mb.LocalPlannerResult(false, t);
    ASSERT_EQ(mb.state(), MoveBaseState::kPlanning) << t;
  }
  mb.ControlCycle(0.0);
  Plan(mb, true, t + 0.005);
  mb.ControlCycle(0.0);
  mb.LocalPlannerResult(false, 15.3);
  EXPECT_EQ(mb.state(), MoveBaseState::kClearing);
  const MoveBaseCommand clear = mb.ControlCycle(0.0);
  EXPECT_TRUE(clear.start_recovery);
  EXPECT_EQ(clear.recovery, RecoveryKind::kConservativeReset);
}

// The planner thread keeps planning while the controller is stuck in CLEARING: a plan that
// arrives before the next control cycle hands control back and the recovery never runs
// (move_base with planner_frequency > 0).
TEST(MoveBaseTest, APlanBeforeTheNextCycleSkipsAControllerTriggeredRecovery) {
  MoveBaseParams params;
  params.controller_patience = 0.0;
  MoveBase mb(params, 0.0);
  Plan(mb, true, 0.0);
  mb.ControlCycle(0.0);
  mb.LocalPlannerResult(false, 0.2);
  ASSERT_EQ(mb.state(), MoveBaseState::kClearing);
  EXPECT_TRUE(mb.PlannerDue(0.25));
  mb.PlannerFinished(true, 0.25);
  EXPECT_EQ(mb.state(), MoveBaseState::kControlling);
  EXPECT_EQ(mb.recoveries_run(), 0);
}

TEST(MoveBaseTest, PlannerPatienceRecoversInOrderThenAborts) {
  MoveBaseParams params;  // planner_patience 5 s
  MoveBase mb(params, 0.0);
  std::vector<RecoveryKind> ran;
  double t = 0;
  for (int cycle = 0; cycle < 2000 && mb.state() != MoveBaseState::kAborted; ++cycle) {
    t += 0.05;
    if (mb.PlannerDue(t)) mb.PlannerFinished(false, t);  // global planning always fails
    if (cycle % 2 == 0) {
      const MoveBaseCommand c = mb.ControlCycle(0.0);
      if (c.start_recovery) {
        ran.push_back(c.recovery);
        mb.RecoveryFinished(t);
      }
    }
  }
  EXPECT_EQ(mb.state(), MoveBaseState::kAborted);
  EXPECT_EQ(ran,
            (std::vector<RecoveryKind>{RecoveryKind::kConservativeReset, RecoveryKind::kRotate,
                                       RecoveryKind::kAggressiveReset, RecoveryKind::kRotate}));
  // Five seconds of failed planning before each recovery and before the abort.
  EXPECT_NEAR(t, 5 * 5.0, 0.5);
  // After the abort the planner is not asked any more.
  EXPECT_FALSE(mb.PlannerDue(t + 1));
}

TEST(MoveBaseTest, WithoutRotationOnlyTheClearingRecoveriesRun) {
  MoveBaseParams params;
  params.clearing_rotation_allowed = 0;
  MoveBase mb(params, 0.0);
  EXPECT_EQ(mb.recoveries(), (std::vector<RecoveryKind>{RecoveryKind::kConservativeReset,
                                                        RecoveryKind::kAggressiveReset}));
  params.recovery_behavior_enabled = 0;
  MoveBase none(params, 0.0);
  none.PlannerFinished(false, 6.0);  // patience over: CLEARING
  ASSERT_EQ(none.state(), MoveBaseState::kClearing);
  EXPECT_TRUE(none.ControlCycle(0.0).aborted);  // no recovery at all: abort at once
}

TEST(MoveBaseTest, ANewPlanAfterAPlanningRecoveryRestartsTheSequence) {
  MoveBase mb(MoveBaseParams{}, 0.0);
  mb.PlannerFinished(false, 5.5);
  ASSERT_EQ(mb.state(), MoveBaseState::kClearing);
  ASSERT_TRUE(mb.ControlCycle(0.0).start_recovery);
  mb.RecoveryFinished(5.6);
  EXPECT_EQ(mb.recovery_index(), 1);
  EXPECT_FALSE(mb.PlannerDue(5.65));  // PLANNING: the next control cycle wakes the planner
  mb.ControlCycle(0.0);
  Plan(mb, true, 5.7);
  EXPECT_TRUE(mb.TakeNewPlan());
  EXPECT_EQ(mb.recovery_index(), 0);  // the trigger was planning: a plan resets the count
}

// The planner thread in time, BARN's DWA rates (control and planner at 20 Hz): with every
// local cycle failing and every plan succeeding, the plans stay locked to the cycles while the
// failures notify the planner; once controller_patience is over nothing notifies it, its
// timer's lateness moves its plans later each period, and the first CLEARING that no plan
// overwrites before the next cycle comes about (50 ms - plan_duration) / (timer_poll / 2)
// cycles after the patience ran out. Untimed, it never comes.
TEST(MoveBaseTest, InTimeTheRaceResolvesOnceThePlannerHasDrifted) {
  MoveBaseParams params;
  params.controller_patience = 1.0;
  params.plan_duration = 0.0015;
  for (bool timed : {true, false}) {
    MoveBase mb(params, 0.0, timed ? std::optional<uint64_t>(11) : std::nullopt);
    std::optional<double> recovery_at;
    for (int step = 0; step < 4000 && !recovery_at; ++step) {
      const double now = step * 0.005;  // the physics steps
      auto planner = [&] {
        if (!timed) {
          if (mb.PlannerDue(now)) mb.PlannerFinished(true, now);
          return;
        }
        for (;;) {
          if (const auto finish = mb.PlanFinish(now)) {
            mb.PlannerFinished(true, *finish);
          } else if (const auto start = mb.PlanStart(now)) {
            mb.PlanStarted(*start);
          } else {
            return;
          }
        }
      };
      planner();
      if (step % 10 != 0) continue;  // 20 Hz
      const MoveBaseCommand command = mb.ControlCycle(now);
      if (command.start_recovery) recovery_at = now;
      if (command.run_local_planner) mb.LocalPlannerResult(false, now);
      planner();
    }
    if (!timed) {
      EXPECT_FALSE(recovery_at);
      continue;
    }
    ASSERT_TRUE(recovery_at);
    const double expected = 1.0 + (0.05 - params.plan_duration) / (params.timer_poll / 2) * 0.05;
    EXPECT_NEAR(*recovery_at, expected, 1.5);
  }
}

}  // namespace
}  // namespace barn
