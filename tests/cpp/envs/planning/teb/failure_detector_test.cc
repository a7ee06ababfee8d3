#include "envs/planning/teb/failure_detector.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

TEST(FailureDetectorTest, TurningBackAndForthOnTheSpotIsOscillating) {
  FailureDetector detector(200);  // 10 s at 20 Hz
  for (int k = 0; k < 99; ++k) detector.Update(0.0, k % 2 ? 0.5 : -0.5, 0.5, 0.25, 1.8);
  EXPECT_FALSE(detector.IsOscillating(0.1, 0.1));  // less than half the window yet
  detector.Update(0.0, 0.5, 0.5, 0.25, 1.8);
  EXPECT_TRUE(detector.IsOscillating(0.1, 0.1));
}

TEST(FailureDetectorTest, DrivingOrTurningOneWayIsNot) {
  FailureDetector driving(20), turning(20), stopped(20);
  for (int k = 0; k < 20; ++k) {
    driving.Update(0.3, k % 2 ? 0.2 : -0.2, 0.5, 0.25, 1.8);  // mean v 0.6 of the limit
    turning.Update(0.0, 0.5, 0.5, 0.25, 1.8);                 // one way: no sign change
    stopped.Update(0.0, 0.0, 0.5, 0.25, 1.8);
  }
  EXPECT_FALSE(driving.IsOscillating(0.1, 0.1));
  EXPECT_FALSE(turning.IsOscillating(0.1, 0.1));
  EXPECT_FALSE(stopped.IsOscillating(0.1, 0.1));
}

}  // namespace
}  // namespace barn
