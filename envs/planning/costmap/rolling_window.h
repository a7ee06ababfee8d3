// costmap_2d's rolling window on the shared grid: the local costmap's square of cells, as
// it follows the robot. Facts: docs/reference/move_base.md, costmap_2d src/costmap_2d.cpp
// (updateOrigin, worldToMap).
#pragma once

#include "common/geometry.h"

namespace barn {

class Costmap;

// A square of cells of the shared grid standing for costmap_2d's rolling window: size_m on a
// side, its origin snapped to the grid below robot - size_m / 2 (costmap_2d's updateOrigin).
struct CellWindow {
  int x0 = 0, y0 = 0;  // the window's first cell on the shared grid
  int nx = 0, ny = 0;  // cells
  // The window around `robot` on `costmap`, clipped to the grid.
  static CellWindow Around(const Costmap& costmap, Point2 robot, double size_m);
  bool Contains(int cx, int cy) const {
    return cx >= x0 && cy >= y0 && cx < x0 + nx && cy < y0 + ny;
  }
  // The cell holding a world point when it lies in the window (costmap_2d's worldToMap).
  bool WorldToCell(const Costmap& costmap, Point2 p, int* cx, int* cy) const;
  int cells() const { return nx * ny; }
};

// costmap_2d's rolling window as it follows the robot: at every update its origin moves
// toward robot - (cells - 0.5) * resolution / 2 (getSizeInMetersX is (size - 1 + 0.5) cells)
// by whole cells, the offset truncated toward zero (Costmap2D::updateOrigin), so the window
// lags by up to a cell and not symmetrically. Starts at the world origin, as the local
// costmap does.
class RollingWindow {
 public:
  RollingWindow(double size_m, double resolution);
  // The update of the local costmap at the robot's position.
  void Follow(Point2 robot);
  // The window as cells of the shared grid (the grids' origins both lie on multiples of the
  // resolution), clipped to it.
  CellWindow On(const Costmap& costmap) const;
  Point2 origin() const { return origin_; }  // m

 private:
  int cells_ = 0;
  double resolution_ = 0;
  Point2 origin_;
};

}  // namespace barn
