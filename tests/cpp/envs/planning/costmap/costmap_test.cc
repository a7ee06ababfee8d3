#include "envs/planning/costmap/costmap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"

namespace barn {
namespace {

CostmapParams SmallMap() {
  CostmapParams params = IdealCostmapParams();  // 0.05 m cells
  params.width = 8;
  params.height = 8;
  return params;
}

// A scan from the origin facing +x where only the beam nearest bearing 0 hits, at `range`.
std::vector<float> OneHit(const LaserParams& laser, double range) {
  std::vector<float> ranges(laser.beams, static_cast<float>(laser.range_max));
  ranges[laser.beams / 2] = static_cast<float>(range);
  return ranges;
}

TEST(CostmapTest, HitsWithinObstacleRangeMarkAndInflate) {
  LaserParams laser;
  laser.beams = 721;  // beam 360 points straight ahead
  Costmap costmap(SmallMap(), {0, 0});
  costmap.UpdateFromScan({0, 0, 0}, laser, OneHit(laser, 1.0));
  int cx, cy;
  ASSERT_TRUE(costmap.WorldToCell(1.0, 0.0, &cx, &cy));
  EXPECT_TRUE(costmap.Lethal(cx, cy));
  EXPECT_EQ(costmap.Cost(cx, cy), kCostLethal);
  EXPECT_EQ(costmap.lethal_count(), 1);
  // Inflation: inscribed within 0.265 m, decaying to the radius, zero beyond.
  const CostmapParams& p = costmap.params();
  EXPECT_EQ(costmap.CostAt(1.0 + 0.2, 0.0), kCostInscribed);
  const double d = 0.4;
  const uint8_t expected = static_cast<uint8_t>(
      252 * std::exp(-p.cost_scaling_factor *
                     (std::round(d / p.resolution) * p.resolution - p.InscribedRadius())));
  EXPECT_NEAR(costmap.CostAt(1.0 + d + 0.01, 0.0), expected, 1);
  EXPECT_EQ(costmap.CostAt(1.0 + 0.6, 0.0), kCostFree);
  // Beyond obstacle_range (2.5 m) nothing is marked.
  Costmap far(SmallMap(), {0, 0});
  far.UpdateFromScan({0, 0, 0}, laser, OneHit(laser, 2.8));
  EXPECT_EQ(far.lethal_count(), 0);
}

TEST(CostmapTest, ABeamPassingThroughClearsAndInflationFollows) {
  LaserParams laser;
  laser.beams = 721;
  Costmap costmap(SmallMap(), {0, 0});
  costmap.UpdateFromScan({0, 0, 0}, laser, OneHit(laser, 1.0));
  EXPECT_EQ(costmap.CostAt(1.1, 0.0), kCostInscribed);
  // The obstacle is gone: the same beam now reaches 2 m and passes through its cell.
  costmap.UpdateFromScan({0, 0, 0}, laser, OneHit(laser, 2.0));
  int cx, cy;
  ASSERT_TRUE(costmap.WorldToCell(1.0, 0.0, &cx, &cy));
  EXPECT_FALSE(costmap.Lethal(cx, cy));
  EXPECT_EQ(costmap.lethal_count(), 1);  // the new hit
  EXPECT_EQ(costmap.CostAt(1.1, 0.0), kCostFree);
  EXPECT_EQ(costmap.CostAt(2.0, 0.0), kCostLethal);
  // Beams that stop short of a cell do not clear it (here all of them end at 1.5 m; in
  // the scans above the beams beside the hit, which reached 30 m, cleared what they crossed).
  const double ahead = laser.angle_min + 360 * laser.angle_increment();  // ~0 rad
  const Point2 far_hit{2.0 * std::cos(ahead), 2.0 * std::sin(ahead)};
  ASSERT_EQ(costmap.CostAt(far_hit.x, far_hit.y), kCostLethal);
  costmap.UpdateFromScan({0, 0, 0}, laser, std::vector<float>(laser.beams, 1.5f));
  EXPECT_EQ(costmap.CostAt(far_hit.x, far_hit.y), kCostLethal);
}

TEST(CostmapTest, ClearingMatchesABruteForceRaytrace) {
  // Random obstacle cells, then a scan that misses them all: every lethal cell that some
  // beam crosses (before 3 m) must go, the others stay.
  LaserParams laser;
  Costmap costmap(SmallMap(), {0, 0});
  Random random(5);
  std::vector<float> ranges(laser.beams);
  for (int k = 0; k < 60; ++k) {
    // The other beams end at 0.3 m, so they neither clear the far cells nor mark far away.
    std::fill(ranges.begin(), ranges.end(), 0.3f);
    const int beam = static_cast<int>(random.Below(laser.beams));
    ranges[beam] = static_cast<float>(0.5 + 2.0 * random.Uniform());
    costmap.UpdateFromScan({0, 0, 0}, laser, ranges);
  }
  const int before = costmap.lethal_count();
  ASSERT_GT(before, 30);
  std::vector<Point2> cells = costmap.LethalCellsIn({-4, -4}, {4, 4});
  std::fill(ranges.begin(), ranges.end(), static_cast<float>(laser.range_max));
  const Pose2 sensor{0.01, -0.02, 0.3};
  costmap.UpdateFromScan(sensor, laser, ranges);
  const double half = costmap.params().resolution / 2;
  for (const Point2& c : cells) {
    bool crossed = false;
    for (int i = 0; i < laser.beams && !crossed; ++i) {
      const double a = sensor.yaw + laser.angle_min + i * laser.angle_increment();
      // March finely along the beam up to 3 m.
      for (double t = 0; t < 3.0 && !crossed; t += 0.002) {
        const double x = sensor.x + t * std::cos(a), y = sensor.y + t * std::sin(a);
        crossed = std::abs(x - c.x) < half - 1e-4 && std::abs(y - c.y) < half - 1e-4;
      }
    }
    int cx, cy;
    ASSERT_TRUE(costmap.WorldToCell(c.x, c.y, &cx, &cy));
    if (crossed) {
      EXPECT_FALSE(costmap.Lethal(cx, cy)) << c.x << ", " << c.y;
    }
  }
  EXPECT_LT(costmap.lethal_count(), before);
}

TEST(CostmapTest, InflationRadiusCanChange) {
  LaserParams laser;
  laser.beams = 721;
  Costmap costmap(SmallMap(), {0, 0});
  costmap.UpdateFromScan({0, 0, 0}, laser, OneHit(laser, 1.0));
  EXPECT_GT(costmap.CostAt(1.4, 0.0), 0);
  const double scaling = costmap.params().cost_scaling_factor;
  costmap.SetInflation(0.3, scaling);
  EXPECT_EQ(costmap.CostAt(1.4, 0.0), kCostFree);
  EXPECT_EQ(costmap.CostAt(1.2, 0.0), kCostInscribed);
  EXPECT_THROW(costmap.SetInflation(-1, scaling), std::invalid_argument);
  // A steeper decay lowers the cost outside the inscribed radius.
  costmap.SetInflation(0.6, scaling);
  const unsigned char before = costmap.CostAt(1.45, 0.0);
  EXPECT_GT(before, kCostFree);
  EXPECT_LT(before, kCostInscribed);
  costmap.SetInflation(0.6, scaling * 4);
  EXPECT_LT(costmap.CostAt(1.45, 0.0), before);
  EXPECT_THROW(costmap.SetInflation(0.3, -1), std::invalid_argument);
}

TEST(CostmapTest, LethalWithinAndWindows) {
  LaserParams laser;
  laser.beams = 721;
  Costmap costmap(SmallMap(), {0, 0});
  costmap.UpdateFromScan({0, 0, 0}, laser, OneHit(laser, 1.0));
  EXPECT_TRUE(costmap.LethalWithin({1.2, 0.0}, 0.25));
  EXPECT_FALSE(costmap.LethalWithin({1.5, 0.0}, 0.25));
  EXPECT_EQ(costmap.LethalCellsIn({0.5, -0.5}, {1.5, 0.5}).size(), 1u);
  EXPECT_TRUE(costmap.LethalCellsIn({-1, -1}, {0.5, 0.5}).empty());
  EXPECT_EQ(costmap.CostAt(100, 100), kCostFree);  // outside: unknown is free
}

// The obstacle layer's footprint clearing: every lethal cell the padded footprint's fill
// covers becomes free (and its inflation goes), cells outside it stay; a polygon with a vertex
// off the grid clears nothing, as setConvexPolygonCost refuses it.
TEST(CostmapTest, ClearingAConvexPolygonFreesItsCellsOnly) {
  Costmap costmap(SmallMap(), {0, 0});
  const double res = costmap.params().resolution;
  // Lethal cells everywhere within 0.6 m of the origin.
  for (double x = -0.6; x <= 0.6; x += res) {
    for (double y = -0.6; y <= 0.6; y += res) costmap.MarkLethalAt(x + res / 2, y + res / 2);
  }
  const int before = costmap.lethal_count();
  const Pose2 robot{0.02, -0.03, 0.7};
  const double half_length = 0.31, half_width = 0.265;
  const std::vector<Point2> polygon = {
      {robot.x + std::cos(robot.yaw) * -half_length - std::sin(robot.yaw) * -half_width,
       robot.y + std::sin(robot.yaw) * -half_length + std::cos(robot.yaw) * -half_width},
      {robot.x + std::cos(robot.yaw) * -half_length - std::sin(robot.yaw) * half_width,
       robot.y + std::sin(robot.yaw) * -half_length + std::cos(robot.yaw) * half_width},
      {robot.x + std::cos(robot.yaw) * half_length - std::sin(robot.yaw) * half_width,
       robot.y + std::sin(robot.yaw) * half_length + std::cos(robot.yaw) * half_width},
      {robot.x + std::cos(robot.yaw) * half_length - std::sin(robot.yaw) * -half_width,
       robot.y + std::sin(robot.yaw) * half_length + std::cos(robot.yaw) * -half_width}};
  const int cleared = costmap.ClearConvexPolygon(polygon);
  EXPECT_GT(cleared, 0);
  EXPECT_EQ(costmap.lethal_count(), before - cleared);
  auto inside = [&](Point2 p, double margin) {
    const double dx = p.x - robot.x, dy = p.y - robot.y;
    const double u = std::cos(robot.yaw) * dx + std::sin(robot.yaw) * dy;
    const double v = -std::sin(robot.yaw) * dx + std::cos(robot.yaw) * dy;
    return std::abs(u) <= half_length + margin && std::abs(v) <= half_width + margin;
  };
  for (int cx = 0; cx < costmap.size_x(); ++cx) {
    for (int cy = 0; cy < costmap.size_y(); ++cy) {
      const Point2 centre = costmap.CellCenter(cx, cy);
      if (std::hypot(centre.x, centre.y) > 0.55) continue;
      // Cells well inside are free; cells more than a cell's diagonal outside kept.
      if (inside(centre, -res)) {
        EXPECT_FALSE(costmap.Lethal(cx, cy)) << centre.x << ", " << centre.y;
      }
      if (!inside(centre, 1.5 * res)) {
        EXPECT_TRUE(costmap.Lethal(cx, cy)) << centre.x << ", " << centre.y;
      }
    }
  }
  // The inflation follows: the robot's centre is no longer lethal.
  EXPECT_LT(costmap.CostAt(robot.x, robot.y), kCostLethal);
  // A vertex off the grid: nothing is cleared.
  std::vector<Point2> off_grid = polygon;
  off_grid[0] = {100, 100};
  costmap.MarkLethalAt(robot.x, robot.y);
  EXPECT_EQ(costmap.ClearConvexPolygon(off_grid), 0);
  EXPECT_EQ(costmap.CostAt(robot.x, robot.y), kCostLethal);
}

TEST(CostmapTest, BadParametersAreRejected) {
  CostmapParams params = IdealCostmapParams();
  params.resolution = 0;
  EXPECT_THROW(Costmap(params, {0, 0}), std::invalid_argument);
  params = IdealCostmapParams();
  params.width = 1e6;
  EXPECT_THROW(Costmap(params, {0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace barn
