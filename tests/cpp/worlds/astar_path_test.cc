#include "worlds/astar_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/random.h"

namespace barn {
namespace {

constexpr int kMoveR[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kMoveC[8] = {1, 1, 0, -1, -1, -1, 0, 1};

double StepCost(const OccupancyGrid& grid, const std::vector<double>& distance, int r, int c,
                int move) {
  const int nr = r + kMoveR[move], nc = c + kMoveC[move];
  if (!grid.InBounds(nr, nc) || grid.Occupied(nr, nc)) return -1;
  const bool diagonal = kMoveR[move] != 0 && kMoveC[move] != 0;
  if (diagonal && grid.Occupied(nr, c) && grid.Occupied(r, nc)) return -1;
  double cost = diagonal ? std::sqrt(2.0) : 1.0;
  const double d = distance[nr * grid.cols() + nc];
  if (d <= 2.0) cost += 5.0 / d;
  return cost;
}

// Brute force: Bellman-Ford relaxation over (cell, heading) states until nothing changes.
double BruteForceCost(const OccupancyGrid& grid, GridCell start, GridCell goal) {
  const std::vector<double> distance = ObstacleDistanceField(grid);
  const int cells = grid.rows() * grid.cols();
  std::vector<double> cost(cells * 9, std::numeric_limits<double>::infinity());
  cost[(start.r * grid.cols() + start.c) * 9 + 8] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int s = 0; s < cells * 9; ++s) {
      if (!std::isfinite(cost[s])) continue;
      const int r = s / 9 / grid.cols(), c = s / 9 % grid.cols(), heading = s % 9;
      for (int move = 0; move < 8; ++move) {
        const int turn = (move - heading + 8) % 8;
        if (heading != 8 && turn != 0 && turn != 1 && turn != 7) continue;
        const double step = StepCost(grid, distance, r, c, move);
        if (step < 0) continue;
        const int next = ((r + kMoveR[move]) * grid.cols() + c + kMoveC[move]) * 9 + move;
        if (cost[s] + step < cost[next] - 1e-12) {
          cost[next] = cost[s] + step;
          changed = true;
        }
      }
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int h = 0; h < 9; ++h) best = std::min(best, cost[(goal.r * grid.cols() + goal.c) * 9 + h]);
  return best;
}

double PathCost(const OccupancyGrid& grid, const std::vector<GridCell>& path) {
  const std::vector<double> distance = ObstacleDistanceField(grid);
  double total = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    for (int move = 0; move < 8; ++move) {
      if (path[i].r - path[i - 1].r == kMoveR[move] && path[i].c - path[i - 1].c == kMoveC[move]) {
        total += StepCost(grid, distance, path[i - 1].r, path[i - 1].c, move);
      }
    }
  }
  return total;
}

TEST(AStarPathTest, MatchesBruteForceCostOnRandomGrids) {
  Random random(42);
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    OccupancyGrid grid(12, 12);
    for (int r = 0; r < 12; ++r) {
      for (int c = 0; c < 12; ++c) grid.Set(r, c, random.Uniform() < 0.25);
    }
    const GridCell start{static_cast<int>(random.Below(12)), 0};
    const GridCell goal{static_cast<int>(random.Below(12)), 11};
    grid.Set(start.r, start.c, false);
    grid.Set(goal.r, goal.c, false);
    const auto path = BarnAStar(grid, start, goal);
    const double reference = BruteForceCost(grid, start, goal);
    if (!std::isfinite(reference)) {
      EXPECT_FALSE(path.has_value()) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(path.has_value()) << "trial " << trial;
    ++solved;
    EXPECT_EQ(path->front(), start);
    EXPECT_EQ(path->back(), goal);
    EXPECT_NEAR(PathCost(grid, *path), reference, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(solved, 10);
}

TEST(AStarPathTest, HeadingChangesAtMostFortyFiveDegrees) {
  OccupancyGrid grid(10, 10);
  const auto path = BarnAStar(grid, {9, 0}, {0, 9});
  ASSERT_TRUE(path.has_value());
  int previous = -1;
  for (size_t i = 1; i < path->size(); ++i) {
    int move = -1;
    for (int m = 0; m < 8; ++m) {
      if ((*path)[i].r - (*path)[i - 1].r == kMoveR[m] &&
          (*path)[i].c - (*path)[i - 1].c == kMoveC[m])
        move = m;
    }
    ASSERT_GE(move, 0) << "not a king move at " << i;
    if (previous >= 0) {
      const int turn = (move - previous + 8) % 8;
      EXPECT_TRUE(turn == 0 || turn == 1 || turn == 7);
    }
    previous = move;
  }
}

TEST(AStarPathTest, NoSqueezeBetweenDiagonalObstacles) {
  OccupancyGrid grid(2, 2);
  grid.Set(0, 1, true);
  grid.Set(1, 0, true);
  EXPECT_FALSE(BarnAStar(grid, {0, 0}, {1, 1}).has_value());
  grid.Set(1, 0, false);
  EXPECT_TRUE(BarnAStar(grid, {0, 0}, {1, 1}).has_value());
}

TEST(AStarPathTest, BlockedEndpointsFindNothing) {
  OccupancyGrid grid(4, 4);
  grid.Set(0, 0, true);
  EXPECT_FALSE(BarnAStar(grid, {0, 0}, {3, 3}).has_value());
  EXPECT_FALSE(BarnAStar(grid, {1, 1}, {9, 9}).has_value());
}

}  // namespace
}  // namespace barn
