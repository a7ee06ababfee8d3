#include "envs/planning/costmap/rolling_window.h"

#include <algorithm>
#include <cmath>

#include "envs/planning/costmap/costmap.h"

namespace barn {

namespace {

// The square of `cells` from (x0, y0) on the shared grid, clipped to it: beyond it there is
// no map.
CellWindow Clipped(const Costmap& costmap, int x0, int y0, int cells) {
  CellWindow w;
  const int x1 = std::min(x0 + cells, costmap.size_x()),
            y1 = std::min(y0 + cells, costmap.size_y());
  w.x0 = std::max(x0, 0);
  w.y0 = std::max(y0, 0);
  w.nx = std::max(0, x1 - w.x0);
  w.ny = std::max(0, y1 - w.y0);
  return w;
}

}  // namespace

CellWindow CellWindow::Around(const Costmap& costmap, Point2 robot, double size_m) {
  const double res = costmap.params().resolution;
  return Clipped(costmap,
                 static_cast<int>(std::floor((robot.x - size_m / 2 - costmap.origin_x()) / res)),
                 static_cast<int>(std::floor((robot.y - size_m / 2 - costmap.origin_y()) / res)),
                 static_cast<int>(std::lround(size_m / res)));
}

RollingWindow::RollingWindow(double size_m, double resolution)
    : cells_(static_cast<int>(std::lround(size_m / resolution))), resolution_(resolution) {}

void RollingWindow::Follow(Point2 robot) {
  const double half = (cells_ - 1 + 0.5) * resolution_ / 2;
  const int dx = static_cast<int>((robot.x - half - origin_.x) / resolution_);
  const int dy = static_cast<int>((robot.y - half - origin_.y) / resolution_);
  origin_.x += dx * resolution_;
  origin_.y += dy * resolution_;
}

CellWindow RollingWindow::On(const Costmap& costmap) const {
  const double res = costmap.params().resolution;
  return Clipped(costmap, static_cast<int>(std::lround((origin_.x - costmap.origin_x()) / res)),
                 static_cast<int>(std::lround((origin_.y - costmap.origin_y()) / res)), cells_);
}

bool CellWindow::WorldToCell(const Costmap& costmap, Point2 p, int* cx, int* cy) const {
  return costmap.WorldToCell(p.x, p.y, cx, cy) && Contains(*cx, *cy);
}

}  // namespace barn
