#include "envs/planning/teb/h_signature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/random.h"

namespace barn {
namespace {

// Around one obstacle at (2, 0): passing left or right gives two classes; two different
// paths on the same side give one.
TEST(HSignatureTest, LeftAndRightOfAnObstacleAreTwoClasses) {
  const std::vector<Point2> obstacles{{2, 0}};
  const HSignatureContext context(obstacles, {0, 0}, {4, 0}, 1.0);
  const HSignature left = context.Of({{0, 0}, {2, 1}, {4, 0}});
  const HSignature left_too = context.Of({{0, 0}, {1, 0.5}, {3, 2}, {4, 0}});
  const HSignature right = context.Of({{0, 0}, {2, -1}, {4, 0}});
  EXPECT_TRUE(ValidHSignature(left));
  EXPECT_TRUE(SameHomotopyClass(left, left_too, 0.1));
  EXPECT_FALSE(SameHomotopyClass(left, right, 0.1));
  // No obstacles: every path is the one class H = 0.
  const HSignatureContext empty({}, {0, 0}, {4, 0}, 1.0);
  EXPECT_EQ(empty.Of({{0, 0}, {2, 1}, {4, 0}}), HSignature(0, 0));
}

// TEB's weights are a polynomial over all obstacle pairs; with many point obstacles spread
// over metres they shrink, so that TEB's absolute threshold no longer tells the sides apart
// (the behaviour of teb_local_planner's 2-D H-signature with costmap cells as obstacles).
TEST(HSignatureTest, ManySpreadObstaclesShrinkTheSignaturesBelowTheThreshold) {
  std::vector<Point2> obstacles{{2, 0}};
  for (int k = 0; k < 40; ++k) obstacles.push_back({0.5 + 0.1 * k, 2.5 + 0.05 * k});
  const HSignatureContext context(obstacles, {0, 0}, {4, 0}, 1.0);
  const HSignature left = context.Of({{0, 0}, {2, 1}, {4, 0}});
  const HSignature right = context.Of({{0, 0}, {2, -1}, {4, 0}});
  EXPECT_TRUE(ValidHSignature(left));
  EXPECT_TRUE(SameHomotopyClass(left, right, 0.1));
}

// calculateHSignature as h_signature.h writes it: long double throughout, each weight
// divided obstacle by obstacle, the angle's candidates compared by magnitude. `magnitude`
// gets the sum of the terms' magnitudes, the scale of the rounding in any evaluation (the
// terms mostly cancel: the log-distances telescope).
HSignature TebHSignature(const std::vector<Point2>& path, const std::vector<Point2>& obstacles,
                         double prescaler, long double* magnitude) {
  *magnitude = 0;
  using C = std::complex<long double>;
  const int m = std::max(static_cast<int>(obstacles.size()) - 1, 5);
  const int a = static_cast<int>(std::ceil(m / 2.0)), b = m - a;
  const C start(path.front().x, path.front().y), end(path.back().x, path.back().y);
  const C delta = end - start, normal(-delta.imag(), delta.real());
  const C bottom_left = std::abs(delta) < 3.0 ? start + C(0, -3) : start - normal;
  const C top_right = std::abs(delta) < 3.0 ? start + C(3, 3) : start + delta + normal;
  C h(0, 0);
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const C z1(path[k].x, path[k].y), z2(path[k + 1].x, path[k + 1].y);
    for (size_t l = 0; l < obstacles.size(); ++l) {
      const C o(obstacles[l].x, obstacles[l].y);
      C al = static_cast<long double>(prescaler) * static_cast<long double>(a) * (o - bottom_left) *
             static_cast<long double>(b) * (o - top_right);
      for (size_t j = 0; j < obstacles.size(); ++j) {
        if (j == l) continue;
        const C diff = o - C(obstacles[j].x, obstacles[j].y);
        if (std::abs(diff) < 0.05) continue;
        al /= diff;
      }
      const double d2 = static_cast<double>(std::abs(z2 - o)),
                   d1 = static_cast<double>(std::abs(z1 - o));
      if (d1 == 0 || d2 == 0) continue;
      const double arg = static_cast<double>(std::arg(z2 - o) - std::arg(z1 - o));
      double best = arg;
      for (double candidate : {arg + 2 * M_PI, arg - 2 * M_PI, arg + 4 * M_PI, arg - 4 * M_PI}) {
        if (std::abs(candidate) < std::abs(best)) best = candidate;
      }
      h += al * C(std::log(d2) - std::log(d1), best);
      *magnitude += std::abs(al) * (std::abs(std::log(d2) - std::log(d1)) + std::abs(best));
    }
  }
  return h;
}

// The fast evaluation (weights multiplied in double with the exponent kept apart, terms per
// point in double, four partial sums) gives TEB's value up to rounding, for few obstacles
// and for so many that the weights leave a double's range.
TEST(HSignatureTest, EqualsTebsFormula) {
  Random random(11);
  // (count, extent in m): 300 obstacles over 60 m give weights near 1e-390.
  for (auto [obstacle_count, extent] :
       {std::pair{1, 8.0}, {3, 8.0}, {12, 8.0}, {80, 8.0}, {300, 60.0}}) {
    std::vector<Point2> obstacles;
    for (int k = 0; k < obstacle_count; ++k)
      obstacles.push_back({extent * random.Uniform() - 2, extent * random.Uniform() - extent / 2});
    std::vector<Point2> path{{0, 0}};
    for (int k = 1; k < 12; ++k) path.push_back({0.4 * k, 2 * random.Uniform() - 1});
    path.push_back({5, 0});
    long double magnitude;
    const HSignature expected = TebHSignature(path, obstacles, 1.0, &magnitude);
    const HSignature fast = HSignatureContext(obstacles, path.front(), path.back(), 1.0).Of(path);
    ASSERT_TRUE(ValidHSignature(expected)) << obstacle_count;
    if (obstacle_count == 300) {
      EXPECT_LT(magnitude, 1e-308L);  // beyond a double's range
    }
    EXPECT_LT(std::abs(fast - expected), 1e-12L * magnitude) << obstacle_count << " obstacles";
  }
}

// Paths that wind around obstacles (the per-segment angle wraps), that run along the
// obstacles' row (points with dy = 0 exactly, where atan2 is at +-pi) and that pass through
// an obstacle (its segments skipped, as TEB skips them) all give TEB's value, and each
// winding is its own class.
TEST(HSignatureTest, WindingsAndPointsOnObstaclesGiveTebsValue) {
  const std::vector<Point2> obstacles{{2, 0}, {2.5, 0.0}, {1.0, 1.0}, {3.2, -0.7}};
  auto spiral = [](double turns) {
    std::vector<Point2> path{{0, 0}};
    const int steps = static_cast<int>(24 * turns);
    for (int k = 1; k < steps; ++k) {
      const double angle = M_PI - 2 * M_PI * turns * k / steps;  // clockwise from the left
      const double radius = 1.1 + 0.1 * std::sin(k);             // around (2, 0) and (2.5, 0) only
      path.push_back({2 + radius * std::cos(angle), radius * std::sin(angle)});
    }
    path.push_back({4, 0});
    return path;
  };
  const HSignatureContext context(obstacles, {0, 0}, {4, 0}, 1.0);
  std::vector<std::vector<Point2>> paths{
      spiral(1.5),
      spiral(2.5),
      spiral(0.5),
      // along the obstacles' row: points with dy = 0 exactly, left and right of them
      {{0, 0}, {1, 0}, {1.5, 0}, {2, 0.5}, {2.25, 0}, {2.25, -0.5}, {3, 0}, {4, 0}},
      // through the obstacle at (2, 0)
      {{0, 0}, {1, -0.5}, {2, 0}, {3, 0.5}, {4, 0}}};
  std::vector<HSignature> values;
  for (const std::vector<Point2>& path : paths) {
    long double magnitude;
    const HSignature expected = TebHSignature(path, obstacles, 1.0, &magnitude);
    const HSignature fast = context.Of(path);
    ASSERT_TRUE(ValidHSignature(fast));
    EXPECT_LT(std::abs(fast - expected), 1e-12L * magnitude) << values.size();
    values.push_back(fast);
  }
  EXPECT_FALSE(SameHomotopyClass(values[0], values[1], 0.1));  // one more turn
  EXPECT_FALSE(SameHomotopyClass(values[0], values[2], 0.1));
}

}  // namespace
}  // namespace barn
