#include "envs/planning/dwa/distance_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "envs/planning/costmap/costmap.h"
#include "tests/cpp/envs/planning/test_costmaps.h"

namespace barn {
namespace {

// BARN's costmap, 6 m on a side around the origin.
CostmapParams BarnMap() { return test::BarnCostmapOfSide(6); }

TEST(DistanceGridTest, APlanIsDensifiedToOnePointPerCell) {
  const std::vector<Point2> dense = DensifyPlan({{0, 0}, {0.5, 0}, {0.52, 0}}, 0.05);
  ASSERT_EQ(dense.size(), 12u);  // 10 steps of 0.05 m, then the close point as it is
  for (size_t i = 1; i < dense.size(); ++i)
    EXPECT_LE(std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y), 0.05 + 1e-12);
}

// Brute force: relax 4-neighbour distances until nothing changes; obstacles (inscribed or
// lethal cells) get the obstacle distance when a reached cell touches them.
std::vector<double> BruteForce(const Costmap& costmap, const CellWindow& w,
                               const std::vector<std::pair<int, int>>& sources, double obstacle,
                               double unreachable) {
  std::vector<double> d(static_cast<size_t>(w.cells()), unreachable);
  auto index = [&](int x, int y) { return (y - w.y0) * w.nx + (x - w.x0); };
  for (auto [x, y] : sources) d[index(x, y)] = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = w.y0; y < w.y0 + w.ny; ++y) {
      for (int x = w.x0; x < w.x0 + w.nx; ++x) {
        const double here = d[index(x, y)];
        if (here >= obstacle) continue;
        const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4; ++k) {
          if (!w.Contains(nx[k], ny[k])) continue;
          double& there = d[index(nx[k], ny[k])];
          if (there == 0) continue;
          if (costmap.Cost(nx[k], ny[k]) >= kCostInscribed) {
            if (there != obstacle) there = obstacle, changed = true;
          } else if (here + 1 < there) {
            there = here + 1, changed = true;
          }
        }
      }
    }
  }
  return d;
}

TEST(DistanceGridTest, PathAndGoalDistancesMatchABruteForce) {
  Costmap costmap(BarnMap(), {0, 0});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int i = 0; i < 25; ++i) costmap.MarkLethalAt(u(rng), u(rng) * 0.5 + 0.7);
  const CellWindow w = CellWindow::Around(costmap, {0, 0}, 3.0);
  const std::vector<Point2> plan = {{0, -1.2}, {0.1, 0.0}, {-0.2, 1.0}, {0.0, 2.5}};

  DistanceGrid path, goal;
  path.Reset(w);
  ASSERT_TRUE(path.SetTargetCells(costmap, plan, BlockedCells(costmap, w)));
  goal.Reset(w);
  ASSERT_TRUE(goal.SetLocalGoal(costmap, plan, BlockedCells(costmap, w)));
  // Sources: the densified plan's cells until it leaves the window; the goal is the last.
  std::vector<std::pair<int, int>> sources;
  for (const Point2& p : DensifyPlan(plan, 0.05)) {
    int cx, cy;
    if (!w.WorldToCell(costmap, p, &cx, &cy)) break;
    sources.emplace_back(cx, cy);
  }
  const std::vector<double> want_path =
      BruteForce(costmap, w, sources, path.obstacle_distance(), path.unreachable_distance());
  const std::vector<double> want_goal = BruteForce(
      costmap, w, {sources.back()}, goal.obstacle_distance(), goal.unreachable_distance());
  int checked_obstacles = 0;
  for (int y = w.y0; y < w.y0 + w.ny; ++y) {
    for (int x = w.x0; x < w.x0 + w.nx; ++x) {
      const size_t i = static_cast<size_t>((y - w.y0) * w.nx + (x - w.x0));
      ASSERT_EQ(path.Distance(x, y), want_path[i]) << x << "," << y;
      ASSERT_EQ(goal.Distance(x, y), want_goal[i]) << x << "," << y;
      checked_obstacles += path.Distance(x, y) == path.obstacle_distance();
    }
  }
  EXPECT_GT(checked_obstacles, 100);
  // The local goal is the last plan point inside the window.
  int gx, gy;
  ASSERT_TRUE(costmap.WorldToCell(goal.local_goal().x, goal.local_goal().y, &gx, &gy));
  EXPECT_EQ(std::make_pair(gx, gy), sources.back());
}

TEST(DistanceGridTest, ObstaclesUnderTheRobotDoNotBlockThePathGrid) {
  Costmap costmap(BarnMap(), {0, 0});
  // A wall across the corridor at y = 0.
  for (double x = -1.5; x <= 1.5; x += 0.05) costmap.MarkLethalAt(x, 0.0);
  const CellWindow w = CellWindow::Around(costmap, {0, 0}, 3.0);
  DistanceGrid path;
  path.Reset(w);
  int cx, cy;
  ASSERT_TRUE(costmap.WorldToCell(0.0, 1.0, &cx, &cy));
  ASSERT_TRUE(path.SetTargetCells(costmap, {{0, -1.0}}, BlockedCells(costmap, w)));
  EXPECT_EQ(path.Distance(cx, cy), path.unreachable_distance());  // behind the wall
  // With the wall's cells around x = 0 inside the robot, the search passes through them.
  path.Reset(w);
  for (int dx = -8; dx <= 8; ++dx) {
    for (int dy = -8; dy <= 8; ++dy) {
      int wx, wy;
      ASSERT_TRUE(costmap.WorldToCell(0.0, 0.0, &wx, &wy));
      path.MarkWithinRobot(wx + dx, wy + dy);
    }
  }
  ASSERT_TRUE(path.SetTargetCells(costmap, {{0, -1.0}}, BlockedCells(costmap, w)));
  EXPECT_LT(path.Distance(cx, cy), path.obstacle_distance());
}

}  // namespace
}  // namespace barn
