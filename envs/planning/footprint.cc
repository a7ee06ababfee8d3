#include "envs/planning/footprint.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "envs/planning/costmap.h"

namespace barn {

Footprint Footprint::PaddedRectangle(double half_length, double half_width, double padding) {
  const double x = half_length + padding, y = half_width + padding;
  return Footprint{{{-x, -y}, {-x, y}, {x, y}, {x, -y}}};
}

double Footprint::InscribedRadius() const {
  double radius = 1e300;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Point2 a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    // Distance from the origin to the segment a-b.
    const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
    const double t = length2 > 0 ? std::clamp(-(a.x * dx + a.y * dy) / length2, 0.0, 1.0) : 0.0;
    radius = std::min(radius, std::hypot(a.x + t * dx, a.y + t * dy));
  }
  return radius;
}

double Footprint::CircumscribedRadius() const {
  double radius = 0;
  for (const Point2& v : vertices) radius = std::max(radius, std::hypot(v.x, v.y));
  return radius;
}

std::vector<Point2> Footprint::At(const Pose2& pose) const {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  std::vector<Point2> out;
  out.reserve(vertices.size());
  for (const Point2& v : vertices)
    out.push_back({pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y});
  return out;
}

Footprint CostmapFootprint(const CostmapParams& params) {
  return Footprint::PaddedRectangle(params.footprint_half_length, params.footprint_half_width,
                                    params.footprint_padding);
}

Footprint BarnCostmapFootprint() { return CostmapFootprint(CostmapParams{}); }

namespace {

// Bresenham's line from (x0, y0) to (x1, y1), both ends included (base_local_planner's
// LineIterator): the highest cost on it, or kFootprintLethal at the first lethal cell.
double LineCost(const Costmap& costmap, int x0, int y0, int x1, int y1) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
  double highest = 0;
  // The longer axis drives; the error term decides the steps of the shorter one.
  const bool x_major = dx >= dy;
  const int steps = x_major ? dx : dy;
  int error = 0, x = x0, y = y0;
  for (int i = 0; i <= steps; ++i) {
    if (costmap.Lethal(x, y)) return kFootprintLethal;
    highest = std::max(highest, static_cast<double>(costmap.Cost(x, y)));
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
  return highest;
}

}  // namespace

double FootprintCost(const Costmap& costmap, const Pose2& pose, const Footprint& footprint) {
  int cx, cy;
  if (!costmap.WorldToCell(pose.x, pose.y, &cx, &cy)) return kFootprintOffMap;
  const std::vector<Point2> corners = footprint.At(pose);
  std::vector<std::pair<int, int>> cells;
  for (const Point2& p : corners) {
    int x, y;
    if (!costmap.WorldToCell(p.x, p.y, &x, &y)) return kFootprintOffMap;
    cells.emplace_back(x, y);
  }
  double highest = 0;
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto [x0, y0] = cells[i];
    const auto [x1, y1] = cells[(i + 1) % cells.size()];
    const double cost = LineCost(costmap, x0, y0, x1, y1);
    if (cost < 0) return cost;
    highest = std::max(highest, cost);
  }
  return highest;
}

}  // namespace barn
