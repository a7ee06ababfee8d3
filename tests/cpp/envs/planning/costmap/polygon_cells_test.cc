#include "envs/planning/costmap/polygon_cells.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace barn {
namespace {

// A line visits one cell per step of its longer axis, both ends included, each cell a
// neighbour (8-connected) of the one before.
TEST(PolygonCellsTest, LinesAreConnectedAndIncludeBothEnds) {
  for (const auto& [x1, y1] : std::vector<GridCell>{{7, 3}, {-4, 9}, {0, 0}, {-6, -6}, {2, -11}}) {
    std::vector<GridCell> cells;
    AppendLineCells(0, 0, x1, y1, &cells);
    ASSERT_EQ(cells.size(), static_cast<size_t>(std::max(std::abs(x1), std::abs(y1)) + 1));
    EXPECT_EQ(cells.front(), GridCell(0, 0));
    EXPECT_EQ(cells.back(), GridCell(x1, y1));
    for (size_t i = 1; i < cells.size(); ++i) {
      EXPECT_LE(std::abs(cells[i].first - cells[i - 1].first), 1);
      EXPECT_LE(std::abs(cells[i].second - cells[i - 1].second), 1);
    }
  }
}

// raytraceLine's error term starts at half the major extent: the minor axis steps when the
// accumulated error reaches half a cell, so a 4 x 1 line steps at its middle.
TEST(PolygonCellsTest, TheMinorAxisStepsAtHalfACell) {
  std::vector<GridCell> cells;
  AppendLineCells(0, 0, 4, 1, &cells);
  const std::vector<GridCell> expected = {{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 1}};
  EXPECT_EQ(cells, expected);
}

// The outline lists every edge's line, the closing one included, so each vertex cell
// appears twice.
TEST(PolygonCellsTest, TheOutlineClosesThePolygon) {
  std::vector<GridCell> cells;
  AppendPolygonOutlineCells({{0, 0}, {0, 3}, {5, 3}, {5, 0}}, &cells);
  EXPECT_EQ(cells.size(), 4u + 6u + 4u + 6u);
  EXPECT_EQ(std::count(cells.begin(), cells.end(), GridCell(0, 0)), 2);
  EXPECT_EQ(std::count(cells.begin(), cells.end(), GridCell(5, 3)), 2);
}

// An axis-aligned rectangle fills to every cell between its vertex cells.
TEST(PolygonCellsTest, ARectangleFillsItsWholeBox) {
  std::vector<GridCell> cells;
  AppendPolygonOutlineCells({{2, 1}, {2, 4}, {6, 4}, {6, 1}}, &cells);
  ConvexFillCells(&cells);
  const std::set<GridCell> covered(cells.begin(), cells.end());
  EXPECT_EQ(covered.size(), 5u * 4u);
  for (int x = 2; x <= 6; ++x) {
    for (int y = 1; y <= 4; ++y) EXPECT_TRUE(covered.count({x, y})) << x << ", " << y;
  }
}

// A turned square: every cell whose centre lies inside is covered, and nothing lies further
// than a cell from the polygon.
TEST(PolygonCellsTest, ATurnedSquareCoversItsInterior) {
  const double angle = 0.4, half = 6.3, cx = 20.5, cy = 20.5;
  std::vector<GridCell> vertices;
  std::vector<std::pair<double, double>> corners;
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{
           {-half, -half}, {-half, half}, {half, half}, {half, -half}}) {
    const double x = cx + std::cos(angle) * u - std::sin(angle) * v;
    const double y = cy + std::sin(angle) * u + std::cos(angle) * v;
    corners.emplace_back(x, y);
    vertices.emplace_back(static_cast<int>(x), static_cast<int>(y));
  }
  std::vector<GridCell> cells;
  AppendPolygonOutlineCells(vertices, &cells);
  ConvexFillCells(&cells);
  const std::set<GridCell> covered(cells.begin(), cells.end());
  auto inside = [&](double x, double y, double margin) {
    const double dx = x - cx, dy = y - cy;
    const double u = std::cos(angle) * dx + std::sin(angle) * dy;
    const double v = -std::sin(angle) * dx + std::cos(angle) * dy;
    return std::abs(u) <= half + margin && std::abs(v) <= half + margin;
  };
  for (int x = 0; x < 42; ++x) {
    for (int y = 0; y < 42; ++y) {
      const bool centre_inside = inside(x + 0.5, y + 0.5, -1.0);  // well inside
      if (centre_inside) {
        EXPECT_TRUE(covered.count({x, y})) << x << ", " << y;
      }
      if (covered.count({x, y})) {
        EXPECT_TRUE(inside(x + 0.5, y + 0.5, 1.5)) << x << ", " << y;
      }
    }
  }
}

}  // namespace
}  // namespace barn
