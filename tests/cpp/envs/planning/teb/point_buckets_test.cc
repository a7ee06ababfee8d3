#include "envs/planning/teb/point_buckets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/random.h"

namespace barn {
namespace {

std::vector<int> Visited(const PointBuckets& buckets, Point2 min, Point2 max) {
  std::vector<int> seen;
  buckets.ForEachNear(min, max, [&](int index, Point2) { seen.push_back(index); });
  return seen;
}

// Every point inside a box is visited exactly once, with its own coordinates, for boxes
// inside, across and beyond the grid.
TEST(PointBucketsTest, VisitsEveryPointInTheBoxOnce) {
  Random random(3);
  std::vector<Point2> points;
  for (int k = 0; k < 400; ++k) points.push_back({6 * random.Uniform() - 1, 4 * random.Uniform()});
  points.push_back(points[7]);  // a duplicate is its own entry
  const PointBuckets buckets(points, 0.5);
  for (int trial = 0; trial < 300; ++trial) {
    const Point2 center{10 * random.Uniform() - 3, 8 * random.Uniform() - 2};
    const double half = 2 * random.Uniform();
    const Point2 min{center.x - half, center.y - half}, max{center.x + half, center.y + half};
    std::vector<int> count(points.size(), 0);
    buckets.ForEachNear(min, max, [&](int index, Point2 p) {
      ASSERT_GE(index, 0);
      ASSERT_LT(index, static_cast<int>(points.size()));
      EXPECT_EQ(p.x, points[static_cast<size_t>(index)].x);
      EXPECT_EQ(p.y, points[static_cast<size_t>(index)].y);
      ++count[static_cast<size_t>(index)];
    });
    for (size_t i = 0; i < points.size(); ++i) {
      EXPECT_LE(count[i], 1);
      const bool inside = points[i].x >= min.x && points[i].x <= max.x && points[i].y >= min.y &&
                          points[i].y <= max.y;
      if (inside) {
        EXPECT_EQ(count[i], 1) << "point " << i << " trial " << trial;
      }
    }
  }
}

TEST(PointBucketsTest, AnyNearStopsAtTheFirstFind) {
  const PointBuckets buckets({{0, 0}, {0.1, 0}, {3, 3}}, 0.5);
  int calls = 0;
  EXPECT_TRUE(buckets.AnyNear({-1, -1}, {1, 1}, [&](int, Point2) { return ++calls > 0; }));
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(buckets.AnyNear({-1, -1}, {1, 1}, [&](int index, Point2) { return index == 2; }));
  EXPECT_TRUE(buckets.AnyNear({2, 2}, {4, 4}, [&](int index, Point2) { return index == 2; }));
}

TEST(PointBucketsTest, FewOrNoPointsAndBadInput) {
  EXPECT_TRUE(Visited(PointBuckets({}, 0.5), {-1, -1}, {1, 1}).empty());
  const PointBuckets one({{2, 3}}, 0.5);
  EXPECT_EQ(Visited(one, {1, 2}, {3, 4}), std::vector<int>{0});
  // A box with a NaN corner visits a subset, without failing.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_LE(Visited(one, {nan, 2}, {3, nan}).size(), 1u);
  EXPECT_THROW(PointBuckets({{0, 0}}, 0), std::invalid_argument);
  // Points that are not finite are in no box; the others keep their indices.
  const double inf = std::numeric_limits<double>::infinity();
  const PointBuckets some({{0, nan}, {inf, 1}, {1, 1}}, 0.5);
  EXPECT_EQ(Visited(some, {-1e300, -1e300}, {1e300, 1e300}), std::vector<int>{2});
  EXPECT_TRUE(Visited(PointBuckets({{nan, nan}}, 0.5), {-1, -1}, {1, 1}).empty());
}

// Points spread over kilometres, or over a double's range, still give every point in a box
// (the grid's cells grow instead of their number).
TEST(PointBucketsTest, WidelySpreadPoints) {
  const std::vector<Point2> far{{0, 0}, {0.2, 0.1}, {5e3, -7e3}, {1e6, 1e6}};
  const PointBuckets buckets(far, 0.5);
  std::vector<int> near = Visited(buckets, {-1, -1}, {1, 1});
  std::sort(near.begin(), near.end());
  ASSERT_GE(near.size(), 2u);
  EXPECT_EQ(near[0], 0);
  EXPECT_EQ(near[1], 1);
  const PointBuckets extreme({{-1e308, 0}, {1e308, 0}, {0, 0}}, 0.5);
  std::vector<int> all = Visited(extreme, {-1, -1}, {1, 1});
  EXPECT_NE(std::find(all.begin(), all.end(), 2), all.end());
}

}  // namespace
}  // namespace barn
