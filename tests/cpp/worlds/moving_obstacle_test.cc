#include "worlds/moving_obstacle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace barn {
namespace {

ObstacleTrajectory ThreeKeyframes(MotionLaw law) {
  return ObstacleTrajectory({0.0, 2.0, 6.0}, {{0, 0}, {2, 0}, {2, 4}}, law);
}

TEST(MovingObstacleTest, TheLinearLawMovesAlongEachSegmentAtItsSpeed) {
  const ObstacleTrajectory path = ThreeKeyframes(MotionLaw::kLinear);
  EXPECT_DOUBLE_EQ(path.period(), 6.0);
  EXPECT_DOUBLE_EQ(path.At(1.0).x, 1.0);
  EXPECT_DOUBLE_EQ(path.At(1.0).y, 0.0);
  EXPECT_DOUBLE_EQ(path.At(3.0).x, 2.0);
  EXPECT_DOUBLE_EQ(path.At(3.0).y, 1.0);
  // At the end of the loop it jumps back to its start, as Gazebo's animation does.
  EXPECT_NEAR(path.At(6.0 - 1e-9).y, 4.0, 1e-6);
  EXPECT_DOUBLE_EQ(path.At(6.0).x, 0.0);
  EXPECT_DOUBLE_EQ(path.At(7.0).x, 1.0);
  EXPECT_DOUBLE_EQ(path.At(-5.0).x, 1.0);  // times wrap both ways
}

// Gazebo's spline (ign-math's Catmull-Rom Hermite, tension 0) passes through every keyframe;
// between them it follows the Hermite basis with tangents half the neighbours' chord (half
// the end chord at open ends), in the keyframe fraction of time.
TEST(MovingObstacleTest, TheSplineLawIsGazebosHermiteSplineThroughTheKeyframes) {
  const ObstacleTrajectory path = ThreeKeyframes(MotionLaw::kSpline);
  EXPECT_DOUBLE_EQ(path.At(2.0).x, 2.0);
  EXPECT_DOUBLE_EQ(path.At(2.0).y, 0.0);
  // Segment 0 at u = 0.5: h00 = h01 = 0.5, h10 = 0.125, h11 = -0.125; tangents (1, 0) at the
  // open start and (1, 2) = half of (2, 4) - (0, 0) at the middle keyframe.
  const Point2 mid = path.At(1.0);
  EXPECT_NEAR(mid.x, 0.5 * 0 + 0.125 * 1 + 0.5 * 2 - 0.125 * 1, 1e-12);
  EXPECT_NEAR(mid.y, 0.125 * 0 - 0.125 * 2, 1e-12);
  // Segment 1 at u = 0.25 (t = 3 s of [2, 6]).
  const double u = 0.25, h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
  const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
  const Point2 p = path.At(3.0);
  EXPECT_NEAR(p.x, h00 * 2 + h10 * 1 + h01 * 2 + h11 * 0, 1e-12);  // end tangent (0, 2)
  EXPECT_NEAR(p.y, h00 * 0 + h10 * 2 + h01 * 4 + h11 * 2, 1e-12);
}

TEST(MovingObstacleTest, AClosedPathTakesTheWrappedNeighboursAtItsEnds) {
  const ObstacleTrajectory closed({0.0, 1.0, 2.0, 3.0}, {{0, 0}, {1, 0}, {1, 1}, {0, 0.0005}},
                                  MotionLaw::kSpline);
  // The start tangent is half of p[1] - p[n-2] = (0, -0.5), shared by the last keyframe.
  const double u = 0.5;
  const double h10 = u * u * u - 2 * u * u + u, h11 = u * u * u - u * u;
  const Point2 p = closed.At(0.5);
  EXPECT_NEAR(p.x, 0.5 * 0 + h10 * 0 + 0.5 * 1 + h11 * 0.5, 1e-12);  // tangent at 1: (0.5, 0.5)
  EXPECT_NEAR(p.y, 0.5 * 0 + h10 * -0.5 + 0.5 * 0 + h11 * 0.5, 1e-12);
}

TEST(MovingObstacleTest, BadTrajectoriesAreRefusedWithWhatIsWrong) {
  EXPECT_THROW(ObstacleTrajectory({0.0}, {{0, 0}}, MotionLaw::kLinear), std::invalid_argument);
  EXPECT_THROW(ObstacleTrajectory({0.0, 1.0}, {{0, 0}}, MotionLaw::kLinear), std::invalid_argument);
  EXPECT_THROW(ObstacleTrajectory({0.5, 1.0}, {{0, 0}, {1, 0}}, MotionLaw::kLinear),
               std::invalid_argument);
  EXPECT_THROW(ObstacleTrajectory({0.0, 1.0, 1.0}, {{0, 0}, {1, 0}, {2, 0}}, MotionLaw::kLinear),
               std::invalid_argument);
  EXPECT_EQ(ParseMotionLaw("linear"), MotionLaw::kLinear);
  EXPECT_STREQ(MotionLawName(MotionLaw::kSpline), "spline");
  try {
    ParseMotionLaw("bezier");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("spline, linear"), std::string::npos);
  }
}

}  // namespace
}  // namespace barn
