#include "envs/planning/costmap/rolling_window.h"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/planning/costmap/costmap.h"
#include "tests/cpp/envs/planning/test_costmaps.h"

namespace barn {
namespace {

// BARN's costmap, 6 m on a side around the origin.
CostmapParams BarnMap() { return test::BarnCostmapOfSide(6); }

TEST(RollingWindowTest, TheWindowIsSnappedToTheGridBelowTheRobot) {
  const Costmap costmap(BarnMap(), {0, 0});
  const CellWindow w = CellWindow::Around(costmap, {0.012, -0.013}, 2.0);
  EXPECT_EQ(w.nx, 40);
  EXPECT_EQ(w.ny, 40);
  // The origin is the grid line at or below robot - 1 m.
  EXPECT_EQ(w.x0, static_cast<int>(std::floor((0.012 - 1.0 + 3.0) / 0.05)));
  EXPECT_EQ(w.y0, static_cast<int>(std::floor((-0.013 - 1.0 + 3.0) / 0.05)));
  // Near the grid's edge the window is clipped.
  const CellWindow edge = CellWindow::Around(costmap, {2.8, 0}, 2.0);
  EXPECT_EQ(edge.x0 + edge.nx, costmap.size_x());
  int cx, cy;
  EXPECT_FALSE(w.WorldToCell(costmap, {1.2, 0}, &cx, &cy));
  EXPECT_TRUE(w.WorldToCell(costmap, {0.9, 0}, &cx, &cy));
}

// costmap_2d's updateOrigin: the origin moves by the offset to robot - 4.9875 m in whole
// cells, truncated toward zero, so it trails the robot on one side by up to a cell.
TEST(RollingWindowTest, TheRollingWindowMovesInWholeCellsTruncated) {
  const Costmap costmap(BarnMap(), {0, 0});
  RollingWindow window(2.0, 0.05);  // 40 cells: the target origin is robot - 0.9875 m
  window.Follow({0.0, 0.0});
  EXPECT_NEAR(window.origin().x, -0.95, 1e-12);  // -0.9875 / 0.05 = -19.75 -> -19 cells
  window.Follow({0.03, 0.0});                    // offset (-0.9575 + 0.95) / 0.05 = -0.15 -> 0
  EXPECT_NEAR(window.origin().x, -0.95, 1e-12);
  window.Follow({0.06, 0.0});  // offset 0.45 cells -> 0: the window lags the robot
  EXPECT_NEAR(window.origin().x, -0.95, 1e-12);
  window.Follow({0.1, 0.0});  // 1.25 cells -> 1
  EXPECT_NEAR(window.origin().x, -0.90, 1e-12);
  const CellWindow cells = window.On(costmap);
  EXPECT_EQ(cells.nx, 40);
  EXPECT_EQ(cells.x0, static_cast<int>(std::lround((-0.90 + 3.0) / 0.05)));
}

}  // namespace
}  // namespace barn
