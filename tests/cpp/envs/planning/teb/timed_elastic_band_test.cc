#include "envs/planning/teb/timed_elastic_band.h"

#include <gtest/gtest.h>

#include <cmath>

namespace barn {
namespace {

TebParams Released() {
  TebParams params;  // dt_ref 0.25 s, dt_hysteresis 0.05 s, min_samples 3
  params.released = true;
  return params;
}

// The time steps, each to rounding.
void ExpectSteps(const TimedElasticBand& band, const std::vector<double>& expected) {
  ASSERT_EQ(band.dts.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(band.dts[i], expected[i], 1e-12) << i;
}

TimedElasticBand StraightBand(const std::vector<double>& dts) {
  TimedElasticBand band;
  band.poses = {{0, 0, 0}};
  for (size_t i = 0; i < dts.size(); ++i) band.poses.push_back({0.1 * (i + 1.0), 0, 0});
  band.dts = dts;
  return band;
}

// 0.8.4's autoResize as optimizeTEB calls it: one sweep; a long step is halved around the
// mean pose and the sweep goes on with its second half (the first half is not looked at
// again), with no rule that pushes an excess forward.
TEST(TimedElasticBandTest, TheReleasedResizeHalvesInOneSweep) {
  TimedElasticBand band = StraightBand({1.0, 0.25, 0.25});
  band.AutoResize(Released());
  ExpectSteps(band, {0.5, 0.25, 0.25, 0.25, 0.25});
  ASSERT_EQ(band.size(), 6);
  EXPECT_NEAR(band.poses[1].x, 0.05, 1e-12);   // the mean of poses 0 and 1
  EXPECT_NEAR(band.poses[2].x, 0.075, 1e-12);  // the second half halved again
  // A step between dt_ref + hysteresis and 2 dt_ref is halved too (noetic-devel would set it
  // to dt_ref and push the rest on).
  TimedElasticBand mid = StraightBand({0.4, 0.25, 0.25});
  mid.AutoResize(Released());
  ExpectSteps(mid, {0.2, 0.2, 0.25, 0.25});
  // The earlier port swept until nothing changed, and ends elsewhere.
  TimedElasticBand earlier = StraightBand({1.0, 0.25, 0.25});
  TebParams old = Released();
  old.released = false;
  earlier.AutoResize(old);
  EXPECT_NE(earlier.dts, band.dts);
}

// Merging counts time steps: only while there are more than min_samples of them; a short
// last step goes into the one before, so the goal stays.
TEST(TimedElasticBandTest, TheReleasedResizeMergesWhileAboveMinSamples) {
  TimedElasticBand band = StraightBand({0.1, 0.1, 0.1, 0.1});
  band.AutoResize(Released());
  ExpectSteps(band, {0.2, 0.1, 0.1});
  EXPECT_EQ(band.size(), 4);
  TimedElasticBand last = StraightBand({0.25, 0.25, 0.25, 0.25, 0.1});
  last.AutoResize(Released());
  ExpectSteps(last, {0.25, 0.25, 0.25, 0.35});
  EXPECT_NEAR(last.poses.back().x, 0.5, 1e-12);  // the goal kept
}

// updateAndPruneTEB: the nearest pose to the new start among the next ten, the scan ending
// where the distance stops falling; poses 1..k go with time steps 1..k (the first kept).
TEST(TimedElasticBandTest, TheReleasedWarmStartPrunesAsUpdateAndPruneTeb) {
  TimedElasticBand band;
  band.poses = {{0, 0, 0},   {0.1, 0, 0}, {0.2, 0, 0}, {0.15, 0.3, 0},
                {0.3, 0, 0}, {0.4, 0, 0}, {0.5, 0, 0}};
  band.dts = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const Pose2 start{0.21, 0, 0.1}, goal{0.6, 0, 0};
  band.UpdateAndPrune(start, goal, Released());
  // Poses 1 and 2 were nearer each time; pose 3 is farther, so the scan stopped there (the
  // nearer pose 4 beyond it is not looked at).
  ASSERT_EQ(band.size(), 5);
  EXPECT_EQ(band.poses[0].x, start.x);
  EXPECT_EQ(band.poses[0].yaw, start.yaw);
  EXPECT_EQ(band.poses[1].y, 0.3);
  EXPECT_EQ(band.poses.back().x, goal.x);
  ExpectSteps(band, {0.1, 0.4, 0.5, 0.6});
}

// initTrajectoryToGoal: a pose per interior plan point heading to the next, then midpoints
// toward the goal while there are fewer than min_samples - 1 poses, then the goal; each
// step the time at the velocity limits, with no floor.
TEST(TimedElasticBandTest, TheReleasedInitialisationPadsTowardTheGoal) {
  TebParams params = Released();
  params.min_samples = 5;
  params.max_vel_x = 0.5;
  params.max_vel_theta = 1.0;
  TimedElasticBand band;
  band.InitFromPlan({0, 0, 0}, {{0, 0}, {1, 0}}, {1, 0, 0}, params);
  // start, two midpoints (0.5, 0.75), then the goal.
  ASSERT_EQ(band.size(), 5);
  EXPECT_NEAR(band.poses[1].x, 0.5, 1e-12);
  EXPECT_NEAR(band.poses[2].x, 0.75, 1e-12);
  EXPECT_NEAR(band.poses[3].x, 0.875, 1e-12);
  EXPECT_NEAR(band.dts[0], 1.0, 1e-12);
  EXPECT_NEAR(band.dts[3], 0.25, 1e-12);
  // A goal on the start: zero time steps (the earlier port floored them at 1 ms).
  TimedElasticBand still;
  still.InitFromPlan({0, 0, 0}, {{0, 0}, {0, 0}}, {0, 0, 0}, params);
  for (double dt : still.dts) EXPECT_EQ(dt, 0.0);
}

}  // namespace
}  // namespace barn
