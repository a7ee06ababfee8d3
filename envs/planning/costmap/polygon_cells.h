// costmap_2d's rasterisation of a polygon on the grid, which base_local_planner's
// FootprintHelper repeats cell for cell: Bresenham lines between consecutive vertex cells
// (Costmap2D::raytraceLine, polygonOutlineCells; the closing edge included), and the convex
// fill built from that outline (Costmap2D::convexFillCells, FootprintHelper::getFillCells).
// The footprint's cost walks the outline; the obstacle layer's footprint clearing and DWA's
// filled footprint use the fill. Facts: docs/reference/move_base.md.
#pragma once

#include <cstdlib>
#include <utility>
#include <vector>

namespace barn {

using GridCell = std::pair<int, int>;  // (x, y) cell indices

// Visits the cells of Bresenham's line from (x0, y0) to (x1, y1), both ends included, in
// order from (x0, y0), until `visit` returns false. The error term starts at half the major
// extent, so the cells are raytraceLine's (and base_local_planner's LineIterator's).
template <class Visit>
void ForEachLineCell(int x0, int y0, int x1, int y1, Visit visit) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
  // The longer axis drives; the error term decides the steps of the shorter one.
  const bool x_major = dx >= dy;
  const int steps = x_major ? dx : dy;
  int error = 0, x = x0, y = y0;
  for (int i = 0; i <= steps; ++i) {
    if (!visit(x, y)) return;
    if (x_major) {
      x += sx;
      error += dy;
      if (2 * error >= dx) y += sy, error -= dx;
    } else {
      y += sy;
      error += dx;
      if (2 * error >= dy) x += sx, error -= dy;
    }
  }
}

// Appends the cells of the line from (x0, y0) to (x1, y1), both ends included.
void AppendLineCells(int x0, int y0, int x1, int y1, std::vector<GridCell>* cells);

// Appends the polygon's outline: the line from each vertex cell to the next, and from the
// last back to the first (shared vertex cells appear twice, as upstream lists them).
void AppendPolygonOutlineCells(const std::vector<GridCell>& vertex_cells,
                               std::vector<GridCell>* cells);

// Turns an outline (as AppendPolygonOutlineCells lists it) into the filled polygon, step for
// step as upstream does: the outline sorted by x (stably), then for each column from the
// lowest x a pair of cells (with the further cells of that column when they follow) gives the
// span [low y, high y) that is appended. The list grows while it is walked, so appended cells
// can be read as later pairs, as upstream reads them; repeats stay in the list.
void ConvexFillCells(std::vector<GridCell>* cells);

}  // namespace barn
