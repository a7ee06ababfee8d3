#include "envs/planning/global_planner/global_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/random.h"

namespace barn {
namespace {

// Brute force: Bellman-Ford over the same 8-connected graph and step costs.
double ReferenceCost(const Costmap& map, int sx, int sy, int gx, int gy,
                     const GlobalPlannerParams& params) {
  const int nx = map.size_x(), ny = map.size_y();
  std::vector<double> cost(nx * ny, std::numeric_limits<double>::infinity());
  cost[sy * nx + sx] = 0;
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (!std::isfinite(cost[y * nx + x])) continue;
        for (int k = 0; k < 8; ++k) {
          const int tx = x + dx[k], ty = y + dy[k];
          if (tx < 0 || ty < 0 || tx >= nx || ty >= ny || map.Cost(tx, ty) >= kCostInscribed)
            continue;
          const double step = (k < 4 ? 1.0 : std::sqrt(2.0)) *
                              (1.0 + params.cost_factor / params.neutral_cost * map.Cost(tx, ty));
          if (cost[y * nx + x] + step < cost[ty * nx + tx] - 1e-12) {
            cost[ty * nx + tx] = cost[y * nx + x] + step;
            changed = true;
          }
        }
      }
    }
  }
  return cost[gy * nx + gx];
}

double PathCost(const Costmap& map, const std::vector<std::pair<int, int>>& path,
                const GlobalPlannerParams& params) {
  double total = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    const int dx = std::abs(path[i].first - path[i - 1].first),
              dy = std::abs(path[i].second - path[i - 1].second);
    EXPECT_LE(std::max(dx, dy), 1);
    total +=
        (dx + dy == 2 ? std::sqrt(2.0) : 1.0) *
        (1.0 + params.cost_factor / params.neutral_cost * map.Cost(path[i].first, path[i].second));
  }
  return total;
}

TEST(GlobalPlannerTest, AStarMatchesBruteForceDijkstra) {
  CostmapParams params = IdealCostmapParams();  // 0.05 m cells
  params.width = 1.5;
  params.height = 1.5;  // 30 x 30 cells
  params.inflation_radius = 0.3;
  params.footprint_half_width = 0.06;  // inscribed radius 0.06 m
  params.footprint_padding = 0;
  LaserParams laser;
  Random random(11);
  GlobalPlannerParams planner;
  int solved = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Costmap map(params, {0, 0});
    // Random obstacles from scans taken inside the map.
    std::vector<float> ranges(laser.beams, static_cast<float>(laser.range_max));
    for (int k = 0; k < 25; ++k)
      ranges[random.Below(laser.beams)] = static_cast<float>(0.2 + 0.5 * random.Uniform());
    map.UpdateFromScan({0, 0, random.Uniform() * 6.28}, laser, ranges);
    const int sx = 1, sy = static_cast<int>(random.Below(30)), gx = 28,
              gy = static_cast<int>(random.Below(30));
    const auto path = PlanOnCostmap(map, sx, sy, gx, gy, planner);
    const double reference = ReferenceCost(map, sx, sy, gx, gy, planner);
    if (!std::isfinite(reference)) {
      EXPECT_FALSE(path.has_value());
      continue;
    }
    ASSERT_TRUE(path.has_value()) << "trial " << trial;
    ++solved;
    EXPECT_EQ(path->front(), std::make_pair(sx, sy));
    EXPECT_EQ(path->back(), std::make_pair(gx, gy));
    EXPECT_NEAR(PathCost(map, *path, planner), reference, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(solved, 5);
}

TEST(GlobalPlannerTest, UnknownSpaceIsFreeAndEndsAreExact) {
  CostmapParams params = IdealCostmapParams();  // 0.05 m cells
  Costmap map(params, {0, 0});
  const auto path = PlanGlobalPath(map, {-3, -3}, {4, 2}, GlobalPlannerParams{});
  ASSERT_TRUE(path.has_value());
  EXPECT_DOUBLE_EQ(path->front().x, -3);
  EXPECT_DOUBLE_EQ(path->back().y, 2);
  double length = 0;
  for (size_t i = 1; i < path->size(); ++i)
    length += std::hypot((*path)[i].x - (*path)[i - 1].x, (*path)[i].y - (*path)[i - 1].y);
  // An 8-connected path is at most 8% longer than the straight line.
  EXPECT_LT(length, std::hypot(7, 5) * 1.09);
}

TEST(GlobalPlannerTest, GoalOutsideOrBlockedFindsNothing) {
  CostmapParams params = IdealCostmapParams();  // 0.05 m cells
  params.width = 4;
  params.height = 4;
  Costmap map(params, {0, 0});
  EXPECT_FALSE(PlanGlobalPath(map, {0, 0}, {10, 0}, GlobalPlannerParams{}).has_value());
  LaserParams laser;
  laser.beams = 721;
  std::vector<float> ranges(laser.beams, static_cast<float>(laser.range_max));
  ranges[360] = 1.0f;
  map.UpdateFromScan({0, 0, 0}, laser, ranges);
  EXPECT_FALSE(PlanGlobalPath(map, {0, 0}, {1.0, 0.0}, GlobalPlannerParams{}).has_value());
}

// The planner remembers its last search: asked again on the same costmap revision from the
// same cell with the same costs it gives what a search would (the exact start first)
// without searching; any change of cells, start cell, goal or costs searches again.
TEST(GlobalPlannerTest, AnUnchangedQueryIsNotSearchedAgain) {
  CostmapParams params = IdealCostmapParams();
  Costmap map(params, {0, 0});
  map.MarkLethalAt(1.0, 0.0);
  GlobalPlanner planner;
  const GlobalPlannerParams costs;
  const auto first = planner.Plan(map, {-2, 0.01}, {3, 0}, costs);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(planner.searches(), 1);
  const auto same_cell = planner.Plan(map, {-2, 0.02}, {3, 0}, costs);  // one 0.05 m cell
  EXPECT_EQ(planner.searches(), 1);
  ASSERT_TRUE(same_cell.has_value());
  EXPECT_DOUBLE_EQ(same_cell->front().y, 0.02);
  const auto fresh = PlanGlobalPath(map, {-2, 0.02}, {3, 0}, costs);
  ASSERT_TRUE(fresh.has_value());
  ASSERT_EQ(same_cell->size(), fresh->size());
  for (size_t i = 0; i < fresh->size(); ++i) {
    EXPECT_EQ((*same_cell)[i].x, (*fresh)[i].x);
    EXPECT_EQ((*same_cell)[i].y, (*fresh)[i].y);
  }
  planner.Plan(map, {-1, 0.5}, {3, 0}, costs);  // another start cell
  EXPECT_EQ(planner.searches(), 2);
  map.MarkLethalAt(2.0, 0.5);  // the costmap changed
  planner.Plan(map, {-1, 0.5}, {3, 0}, costs);
  EXPECT_EQ(planner.searches(), 3);
  GlobalPlannerParams dearer = costs;
  dearer.cost_factor = 3.0;
  planner.Plan(map, {-1, 0.5}, {3, 0}, dearer);
  EXPECT_EQ(planner.searches(), 4);
  map.MarkLethalAt(2.0, 0.5);  // already lethal: no change, no new search
  planner.Plan(map, {-1, 0.5}, {3, 0}, dearer);
  EXPECT_EQ(planner.searches(), 4);
}

}  // namespace
}  // namespace barn
