// A uniform grid over a set of points that lists the points near a box: how TEB's obstacle
// association (every obstacle against every pose of a band, hundreds of costmap cells
// against tens of poses, several bands a cycle) visits only the obstacles around each pose.
#pragma once

#include <vector>

#include "common/geometry.h"

namespace barn {

class PointBuckets {
 public:
  // `cell_size` in m (> 0; larger when the points spread over more than 1024 cells a
  // side). Keeps its own copy of the points; points that are not finite are left out.
  PointBuckets(const std::vector<Point2>& points, double cell_size);

  // Calls visit(index, point) for every point inside the axis-aligned box [min, max], and
  // for some near it (those in the grid cells the box overlaps, the box grown by a
  // thousandth of a cell so that a caller's own test of the same box, rounded differently,
  // keeps no point the query left out), each once, in no particular order.
  template <typename Visit>
  void ForEachNear(Point2 min, Point2 max, Visit&& visit) const {
    AnyNear(min, max, [&](int index, Point2 point) {
      visit(index, point);
      return false;
    });
  }
  // The same, stopping at the first point for which found(index, point) is true; returns
  // whether there was one.
  template <typename Found>
  bool AnyNear(Point2 min, Point2 max, Found&& found) const {
    if (points_.empty()) return false;
    const double pad = kPad * cell_size_;
    const int x0 = Column(min.x - pad), x1 = Column(max.x + pad);
    const int y0 = Row(min.y - pad), y1 = Row(max.y + pad);
    for (int y = y0; y <= y1; ++y) {
      const int first = offsets_[static_cast<size_t>(y * columns_ + x0)];
      const int last = offsets_[static_cast<size_t>(y * columns_ + x1 + 1)];
      for (int k = first; k < last; ++k) {
        if (found(indices_[static_cast<size_t>(k)], points_[static_cast<size_t>(k)])) return true;
      }
    }
    return false;
  }

 private:
  static constexpr double kPad = 1e-3;    // of a cell, see AnyNear
  static constexpr int kMaxCells = 1024;  // a side

  int Column(double x) const;  // clamped to the grid
  int Row(double y) const;

  double cell_size_, min_x_ = 0, min_y_ = 0;
  int columns_ = 0, rows_ = 0;
  // The points sorted by cell (row-major); cell c holds entries offsets_[c] .. offsets_[c+1].
  std::vector<int> offsets_;
  std::vector<int> indices_;    // index into the caller's points
  std::vector<Point2> points_;  // the points in that order
};

}  // namespace barn
