#include "envs/planning/costmap/costmap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "envs/planning/costmap/polygon_cells.h"

namespace barn {

Costmap::Costmap(const CostmapParams& params, Point2 center) : params_(params) {
  params_.Validate();
  size_x_ = static_cast<int>(std::ceil(params_.width / params_.resolution));
  size_y_ = static_cast<int>(std::ceil(params_.height / params_.resolution));
  origin_x_ = center.x - size_x_ * params_.resolution / 2;
  origin_y_ = center.y - size_y_ * params_.resolution / 2;
  obstacle_.assign(static_cast<size_t>(size_x_) * size_y_, 0);
  cost_.assign(obstacle_.size(), kCostFree);
  lethal_slot_.assign(obstacle_.size(), -1);
  BuildKernel();
}

bool Costmap::WorldToCell(double x, double y, int* cx, int* cy) const {
  const double fx = (x - origin_x_) / params_.resolution, fy = (y - origin_y_) / params_.resolution;
  if (!(fx >= 0) || !(fy >= 0) || fx >= size_x_ || fy >= size_y_) return false;
  *cx = static_cast<int>(fx);
  *cy = static_cast<int>(fy);
  return true;
}

Point2 Costmap::CellCenter(int cx, int cy) const {
  return {origin_x_ + (cx + 0.5) * params_.resolution, origin_y_ + (cy + 0.5) * params_.resolution};
}

uint8_t Costmap::CostAt(double x, double y) const {
  int cx, cy;
  return WorldToCell(x, y, &cx, &cy) ? Cost(cx, cy) : kCostFree;
}

void Costmap::BuildKernel() {
  const double res = params_.resolution;
  kernel_radius_cells_ = static_cast<int>(std::ceil(params_.inflation_radius / res));
  const int width = 2 * kernel_radius_cells_ + 1;
  kernel_.assign(static_cast<size_t>(width) * width, 0);
  const double inscribed = params_.InscribedRadius();
  for (int dy = -kernel_radius_cells_; dy <= kernel_radius_cells_; ++dy) {
    for (int dx = -kernel_radius_cells_; dx <= kernel_radius_cells_; ++dx) {
      const double distance = std::hypot(dx, dy) * res;
      uint8_t cost;
      if (dx == 0 && dy == 0)
        cost = kCostLethal;
      else if (distance <= inscribed)
        cost = kCostInscribed;
      else if (distance <= params_.inflation_radius) {
        // costmap_2d's InflationLayer: 252 e^(-k (d - r_inscribed)).
        cost = static_cast<uint8_t>(
            (kCostInscribed - 1) * std::exp(-params_.cost_scaling_factor * (distance - inscribed)));
      } else {
        continue;
      }
      kernel_[static_cast<size_t>(dy + kernel_radius_cells_) * width + dx + kernel_radius_cells_] =
          cost;
    }
  }
}

void Costmap::MarkDirty(int cx, int cy) {
  ++revision_;
  if (!dirty_) {
    dirty_ = true;
    dirty_min_x_ = dirty_max_x_ = cx;
    dirty_min_y_ = dirty_max_y_ = cy;
    return;
  }
  dirty_min_x_ = std::min(dirty_min_x_, cx);
  dirty_max_x_ = std::max(dirty_max_x_, cx);
  dirty_min_y_ = std::min(dirty_min_y_, cy);
  dirty_max_y_ = std::max(dirty_max_y_, cy);
}

// Rebuilds the inflated costs of the dirty box grown by the kernel radius, from the lethal
// cells within the box grown by twice the radius (the only ones that reach into it).
void Costmap::UpdateInflation() const {
  const int r = kernel_radius_cells_;
  const int x0 = std::max(0, dirty_min_x_ - r), x1 = std::min(size_x_ - 1, dirty_max_x_ + r);
  const int y0 = std::max(0, dirty_min_y_ - r), y1 = std::min(size_y_ - 1, dirty_max_y_ + r);
  for (int y = y0; y <= y1; ++y)
    std::fill(&cost_[Index(x0, y)], &cost_[Index(x1, y)] + 1, kCostFree);
  // Each lethal cell near the region raises the costs its kernel covers inside the region
  // (the maximum over the lethal cells, whatever their order), one kernel row at a time.
  const int width = 2 * r + 1;
  auto inflate_from = [&](int x, int y) {
    const int first_x = std::max(x - r, x0), last_x = std::min(x + r, x1);
    for (int ty = std::max(y - r, y0); ty <= std::min(y + r, y1); ++ty) {
      const uint8_t* kernel_row =
          &kernel_[static_cast<size_t>(ty - y + r) * width + (first_x - x + r)];
      uint8_t* cost_row = &cost_[Index(first_x, ty)];
      for (int k = 0; k <= last_x - first_x; ++k)
        cost_row[k] = std::max(cost_row[k], kernel_row[k]);
    }
  };
  const int sx0 = std::max(0, x0 - r), sx1 = std::min(size_x_ - 1, x1 + r);
  const int sy0 = std::max(0, y0 - r), sy1 = std::min(size_y_ - 1, y1 + r);
  // The lethal cells near the region: from the list of lethal cells when it is the shorter
  // walk, else by scanning the region's cells.
  const long area = static_cast<long>(sx1 - sx0 + 1) * (sy1 - sy0 + 1);
  if (static_cast<long>(lethal_cells_.size()) < area) {
    for (int index : lethal_cells_) {
      const int x = index % size_x_, y = index / size_x_;
      if (x >= sx0 && x <= sx1 && y >= sy0 && y <= sy1) inflate_from(x, y);
    }
  } else {
    for (int y = sy0; y <= sy1; ++y) {
      for (int x = sx0; x <= sx1; ++x) {
        if (obstacle_[Index(x, y)]) inflate_from(x, y);
      }
    }
  }
  dirty_ = false;
}

void Costmap::MarkLethalAt(double x, double y) {
  int cx, cy;
  if (WorldToCell(x, y, &cx, &cy)) MarkLethal(Index(cx, cy));
}

int Costmap::ClearConvexPolygon(const std::vector<Point2>& polygon) {
  std::vector<GridCell> vertex_cells(polygon.size());
  for (size_t i = 0; i < polygon.size(); ++i) {
    if (!WorldToCell(polygon[i].x, polygon[i].y, &vertex_cells[i].first, &vertex_cells[i].second))
      return 0;
  }
  if (vertex_cells.size() < 3) return 0;  // convexFillCells needs a triangle at least
  std::vector<GridCell> cells;
  AppendPolygonOutlineCells(vertex_cells, &cells);
  ConvexFillCells(&cells);
  int cleared = 0;
  for (const auto& [x, y] : cells) {
    const int index = Index(x, y);
    if (!obstacle_[index]) continue;
    ClearLethal(index);
    ++cleared;
  }
  return cleared;
}

int Costmap::ClearLethalOutside(Point2 min, Point2 max) {
  std::vector<int> outside;
  for (int index : lethal_cells_) {
    const Point2 p = CellCenter(index % size_x_, index / size_x_);
    if (p.x < min.x || p.x > max.x || p.y < min.y || p.y > max.y) outside.push_back(index);
  }
  for (int index : outside) ClearLethal(index);
  return static_cast<int>(outside.size());
}

void Costmap::MarkLethal(int index) {
  if (obstacle_[index]) return;
  obstacle_[index] = 1;
  lethal_slot_[index] = static_cast<int>(lethal_cells_.size());
  lethal_cells_.push_back(index);
  MarkDirty(index % size_x_, index / size_x_);
}

void Costmap::ClearLethal(int index) {
  if (!obstacle_[index]) return;
  obstacle_[index] = 0;
  // Swap-remove: O(1), and the order stays a deterministic function of the updates.
  const int slot = lethal_slot_[index];
  lethal_cells_[slot] = lethal_cells_.back();
  lethal_slot_[lethal_cells_[slot]] = slot;
  lethal_cells_.pop_back();
  lethal_slot_[index] = -1;
  MarkDirty(index % size_x_, index / size_x_);
}

bool Costmap::LethalWithin(Point2 p, double radius) const {
  const double res = params_.resolution;
  const int r = static_cast<int>(std::ceil(radius / res)) + 1;
  int cx, cy;
  const double fx = (p.x - origin_x_) / res, fy = (p.y - origin_y_) / res;
  cx = static_cast<int>(std::floor(fx));
  cy = static_cast<int>(std::floor(fy));
  for (int y = std::max(0, cy - r); y <= std::min(size_y_ - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(size_x_ - 1, cx + r); ++x) {
      if (!obstacle_[Index(x, y)]) continue;
      const Point2 c = CellCenter(x, y);
      if (std::hypot(c.x - p.x, c.y - p.y) <= radius) return true;
    }
  }
  return false;
}

void Costmap::UpdateFromScan(const Pose2& sensor, const LaserParams& laser,
                             const std::vector<float>& ranges) {
  const double res = params_.resolution;
  const double increment = laser.angle_increment();
  int sx, sy;
  if (!WorldToCell(sensor.x, sensor.y, &sx, &sy)) return;  // the robot left the map
  std::vector<int> marks;
  // Beam directions: the sensor-frame ones (computed once per laser layout) rotated by yaw.
  if (beam_cos_.size() != ranges.size() || beam_angle_min_ != laser.angle_min ||
      beam_increment_ != increment) {
    beam_cos_.resize(ranges.size());
    beam_sin_.resize(ranges.size());
    for (size_t i = 0; i < ranges.size(); ++i) {
      beam_cos_[i] = std::cos(laser.angle_min + static_cast<double>(i) * increment);
      beam_sin_[i] = std::sin(laser.angle_min + static_cast<double>(i) * increment);
    }
    beam_angle_min_ = laser.angle_min;
    beam_increment_ = increment;
  }
  const double cos_yaw = std::cos(sensor.yaw), sin_yaw = std::sin(sensor.yaw);
  const int beams = static_cast<int>(ranges.size());
  // The cell each marking beam hits: that beam does not clear it.
  hit_cell_.assign(beams, -1);
  for (int i = 0; i < beams; ++i) {
    const double range = ranges[i];
    if (!(range < laser.range_max) || range > params_.obstacle_range) continue;
    const double ux = cos_yaw * beam_cos_[i] - sin_yaw * beam_sin_[i];
    const double uy = sin_yaw * beam_cos_[i] + cos_yaw * beam_sin_[i];
    int hx, hy;
    if (WorldToCell(sensor.x + ux * range, sensor.y + uy * range, &hx, &hy)) {
      hit_cell_[i] = Index(hx, hy);
      marks.push_back(hit_cell_[i]);
    }
  }
  // Clearing, as a raytrace would do it: a cell is cleared when a beam passes through it
  // before the beam's hit and within raytrace_range. Only lethal cells can change, so
  // instead of walking every beam through ~60 cells, each lethal cell in reach is tested
  // against the few beams whose bearings cross it (ray-box slab test).
  const double half = res / 2;
  const double half_diagonal = half * std::sqrt(2.0);
  const double reach = params_.raytrace_range + half_diagonal;
  const int sensor_cell = Index(sx, sy);
  clear_.clear();
  for (int index : lethal_cells_) {
    const Point2 center = CellCenter(index % size_x_, index / size_x_);
    const double dx = center.x - sensor.x, dy = center.y - sensor.y;
    const double distance2 = dx * dx + dy * dy;
    if (distance2 > reach * reach) continue;
    if (index == sensor_cell) {  // every beam starts in it
      clear_.push_back(index);
      continue;
    }
    // Bearing interval of the cell (sensor frame) and the beams in it.
    double bearing = std::atan2(dy, dx) - sensor.yaw;
    bearing -= 2 * M_PI * std::floor((bearing + M_PI) / (2 * M_PI));
    const double width =
        distance2 > half_diagonal * half_diagonal
            ? half_diagonal / std::sqrt(distance2 - half_diagonal * half_diagonal) + 1e-6
            : M_PI;
    bool cleared = false;
    for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
      const double lo = (bearing + shift - width - laser.angle_min) / increment;
      const double hi = (bearing + shift + width - laser.angle_min) / increment;
      if (hi < 0 || lo > beams - 1) continue;
      const int first = std::max(0, static_cast<int>(std::ceil(lo)));
      const int last = std::min(beams - 1, static_cast<int>(std::floor(hi)));
      for (int i = first; i <= last && !cleared; ++i) {
        if (hit_cell_[i] == index) continue;
        const double ux = cos_yaw * beam_cos_[i] - sin_yaw * beam_sin_[i];
        const double uy = sin_yaw * beam_cos_[i] + cos_yaw * beam_sin_[i];
        // Slab test of the ray against the cell's box.
        double enter = 0, exit = 1e300;
        for (auto [u, offset] : {std::pair{ux, dx}, {uy, dy}}) {
          if (u == 0) {
            if (std::abs(offset) > half) enter = 1e300;
            continue;
          }
          const double t1 = (offset - half) / u, t2 = (offset + half) / u;
          enter = std::max(enter, std::min(t1, t2));
          exit = std::min(exit, std::max(t1, t2));
        }
        const double length =
            std::min(ranges[i] < laser.range_max ? static_cast<double>(ranges[i]) : laser.range_max,
                     params_.raytrace_range);
        cleared = enter <= exit && enter < length;
      }
      if (cleared) break;
    }
    if (cleared) clear_.push_back(index);
  }
  for (int index : clear_) ClearLethal(index);
  // Marking after clearing, as costmap_2d's obstacle layer does for one observation.
  for (int index : marks) MarkLethal(index);
}

std::vector<Point2> Costmap::LethalCellsIn(Point2 min, Point2 max) const {
  std::vector<Point2> cells;
  for (int index : lethal_cells_) {
    const Point2 p = CellCenter(index % size_x_, index / size_x_);
    if (p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y) cells.push_back(p);
  }
  return cells;
}

void Costmap::SetInflation(double radius, double cost_scaling_factor) {
  if (radius == params_.inflation_radius && cost_scaling_factor == params_.cost_scaling_factor)
    return;
  CostmapParams changed = params_;
  changed.inflation_radius = radius;
  changed.cost_scaling_factor = cost_scaling_factor;
  changed.Validate();
  params_ = changed;
  BuildKernel();
  MarkDirty(0, 0);
  MarkDirty(size_x_ - 1, size_y_ - 1);
}

}  // namespace barn
