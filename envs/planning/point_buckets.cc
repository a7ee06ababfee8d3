#include "envs/planning/point_buckets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barn {

PointBuckets::PointBuckets(const std::vector<Point2>& points, double cell_size)
    : cell_size_(cell_size) {
  if (!(cell_size > 0)) throw std::invalid_argument("point buckets: cell_size must be > 0");
  if (points.empty()) return;
  double max_x = points[0].x, max_y = points[0].y;
  min_x_ = max_x, min_y_ = max_y;
  for (const Point2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw std::invalid_argument("point buckets: a point is not finite");
    min_x_ = std::min(min_x_, p.x), max_x = std::max(max_x, p.x);
    min_y_ = std::min(min_y_, p.y), max_y = std::max(max_y, p.y);
  }
  // A grid over the points' bounding box; a query box beyond it is clamped to its edge
  // cells, which is where every point it could hold lies.
  columns_ = static_cast<int>(std::min((max_x - min_x_) / cell_size_, 1e4)) + 1;
  rows_ = static_cast<int>(std::min((max_y - min_y_) / cell_size_, 1e4)) + 1;
  // A counting sort by cell, stable: within a cell the points keep their order.
  const size_t cells = static_cast<size_t>(columns_) * rows_;
  offsets_.assign(cells + 1, 0);
  std::vector<int> cell_of(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    cell_of[i] = Row(points[i].y) * columns_ + Column(points[i].x);
    ++offsets_[static_cast<size_t>(cell_of[i]) + 1];
  }
  for (size_t c = 0; c < cells; ++c) offsets_[c + 1] += offsets_[c];
  std::vector<int> next(offsets_.begin(), offsets_.end() - 1);
  indices_.resize(points.size());
  points_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const int slot = next[static_cast<size_t>(cell_of[i])]++;
    indices_[static_cast<size_t>(slot)] = static_cast<int>(i);
    points_[static_cast<size_t>(slot)] = points[i];
  }
}

namespace {

// Clamped to [0, count - 1]; NaN gives 0.
int ClampedCell(double cell, int count) {
  if (!(cell > 0)) return 0;
  if (cell >= count - 1) return count - 1;
  return static_cast<int>(cell);
}

}  // namespace

int PointBuckets::Column(double x) const {
  return ClampedCell(std::floor((x - min_x_) / cell_size_), columns_);
}

int PointBuckets::Row(double y) const {
  return ClampedCell(std::floor((y - min_y_) / cell_size_), rows_);
}

}  // namespace barn
