#include "envs/planning/teb/h_signature_term_cache.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "common/random.h"

namespace barn {
namespace {

std::vector<Point2> RandomPoints(Random& random, int count) {
  std::vector<Point2> points;
  for (int k = 0; k < count; ++k)
    points.push_back({4 * random.Uniform(), 3 * random.Uniform() - 1.5});
  return points;
}

// Cycle after cycle the obstacles change in part (some go, some come, the order shifts) and
// the path keeps some points, drops others and gains new ones (one of them on an obstacle,
// one twice): the cache's signature is the context's, bit for bit, and after the first cycle
// it does take terms from the last one.
TEST(HSignatureTermCacheTest, SignaturesAreTheContextsBitForBitAsObstaclesAndPointsChange) {
  Random random(11);
  std::vector<Point2> obstacles = RandomPoints(random, 30);
  std::vector<Point2> path{{0, 0}};
  for (Point2 p : RandomPoints(random, 25)) path.push_back(p);
  path.push_back({4, 0});
  HSignatureTermCache cache;
  for (int cycle = 0; cycle < 6; ++cycle) {
    const HSignatureContext context(obstacles, path.front(), path.back(), 1.0);
    cache.BeginCycle(context);
    const HSignature expected = context.Of(path);
    const HSignature cached = cache.Of(context, path);
    EXPECT_EQ(cached.real(), expected.real()) << cycle;
    EXPECT_EQ(cached.imag(), expected.imag()) << cycle;
    if (cycle == 1) {
      EXPECT_GT(cache.reused_terms(), 0);
    }
    // Next cycle: a third of the obstacles replaced, the rest rotated in order, their number
    // up or down by a few, one of them twice; the start moves, a few points are replaced,
    // one lies on an obstacle and one repeats.
    for (size_t l = 0; l < obstacles.size(); l += 3) obstacles[l] = RandomPoints(random, 1)[0];
    std::rotate(obstacles.begin(), obstacles.begin() + 4, obstacles.end());
    if (cycle % 2 == 0) {
      for (Point2 p : RandomPoints(random, 5)) obstacles.push_back(p);
      obstacles.push_back(obstacles[2]);
    } else {
      obstacles.resize(obstacles.size() - 3);
    }
    path.front() = {0.01 * (cycle + 1), 0};
    path[3] = RandomPoints(random, 1)[0];
    path[5] = obstacles[7];
    path[9] = path[8];
  }
}

// A point is known by its coordinates' bits: (1, +0) and (1, -0) lie on either side of
// atan2's branch cut as seen from an obstacle at (2, 0), and are two points to the cache.
TEST(HSignatureTermCacheTest, SignedZerosAreDifferentPoints) {
  const std::vector<Point2> obstacles{{2, 0}, {3, 1}};
  HSignatureTermCache cache;
  for (double zero : {0.0, -0.0, 0.0}) {
    const std::vector<Point2> path{{0, 0.5}, {1, zero}, {4, -0.5}};
    const HSignatureContext context(obstacles, path.front(), path.back(), 1.0);
    cache.BeginCycle(context);
    const HSignature expected = context.Of(path), cached = cache.Of(context, path);
    EXPECT_EQ(cached.real(), expected.real()) << zero;
    EXPECT_EQ(cached.imag(), expected.imag()) << zero;
  }
}

// Of is asked with the context BeginCycle was given; another one (other obstacles) is a
// programming error, not a wrong signature.
TEST(HSignatureTermCacheTest, AContextOtherThanTheCyclesIsAnError) {
  HSignatureTermCache cache;
  const HSignatureContext begun({{2, 0}}, {0, 0}, {4, 0}, 1.0);
  const HSignatureContext other({{2, 0}, {3, 1}}, {0, 0}, {4, 0}, 1.0);
  cache.BeginCycle(begun);
  EXPECT_THROW(cache.Of(other, {{0, 0}, {2, 1}, {4, 0}}), std::logic_error);
}

TEST(HSignatureTermCacheTest, NoObstaclesOrAShortPathGiveZero) {
  HSignatureTermCache cache;
  const HSignatureContext empty({}, {0, 0}, {4, 0}, 1.0);
  cache.BeginCycle(empty);
  EXPECT_EQ(cache.Of(empty, {{0, 0}, {2, 1}, {4, 0}}), HSignature(0, 0));
  const HSignatureContext one({{2, 0}}, {0, 0}, {4, 0}, 1.0);
  cache.BeginCycle(one);
  EXPECT_EQ(cache.Of(one, {{0, 0}}), HSignature(0, 0));
  EXPECT_EQ(cache.Of(one, {{0, 0}, {2, 1}, {4, 0}}), one.Of({{0, 0}, {2, 1}, {4, 0}}));
}

}  // namespace
}  // namespace barn
