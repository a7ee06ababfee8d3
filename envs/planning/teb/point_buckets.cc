#include "envs/planning/teb/point_buckets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace barn {

PointBuckets::PointBuckets(const std::vector<Point2>& points, double cell_size)
    : cell_size_(cell_size) {
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw std::invalid_argument("point buckets: cell_size must be a positive finite number");
  // Points that are not finite lie in no box (a pass over every point would keep none of
  // them either); they are left out.
  bool any = false;
  double max_x = 0, max_y = 0;
  for (const Point2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    if (!any) min_x_ = max_x = p.x, min_y_ = max_y = p.y, any = true;
    min_x_ = std::min(min_x_, p.x), max_x = std::max(max_x, p.x);
    min_y_ = std::min(min_y_, p.y), max_y = std::max(max_y, p.y);
  }
  if (!any) return;
  // A grid over the points' bounding box, at most kMaxCells a side (widely spread points
  // get larger cells); a query box beyond it is clamped to its edge cells, which is where
  // every point it could hold lies.
  const double extent_x = max_x - min_x_, extent_y = max_y - min_y_;
  if (std::isfinite(extent_x) && std::isfinite(extent_y)) {
    cell_size_ = std::max({cell_size_, extent_x / kMaxCells, extent_y / kMaxCells});
    columns_ = std::min(static_cast<int>(extent_x / cell_size_), kMaxCells - 1) + 1;
    rows_ = std::min(static_cast<int>(extent_y / cell_size_), kMaxCells - 1) + 1;
  } else {  // spread beyond a double's range: one cell
    cell_size_ = std::numeric_limits<double>::infinity();
    columns_ = rows_ = 1;
  }
  // A counting sort by cell, stable: within a cell the points keep their order.
  const size_t cells = static_cast<size_t>(columns_) * rows_;
  offsets_.assign(cells + 1, 0);
  std::vector<int> cell_of(points.size(), -1);
  for (size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) continue;
    cell_of[i] = Row(points[i].y) * columns_ + Column(points[i].x);
    ++offsets_[static_cast<size_t>(cell_of[i]) + 1];
  }
  for (size_t c = 0; c < cells; ++c) offsets_[c + 1] += offsets_[c];
  std::vector<int> next(offsets_.begin(), offsets_.end() - 1);
  const size_t kept = static_cast<size_t>(offsets_[cells]);
  indices_.resize(kept);
  points_.resize(kept);
  for (size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] < 0) continue;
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
